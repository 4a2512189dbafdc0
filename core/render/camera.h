// Plateau — the pinhole camera.
#pragma once

#include <Imath/ImathVec.h>

namespace plateau::render {

struct CameraSettings {
    Imath::V3d position{3.1, 1.7, 4.3};
    Imath::V3d look_at{0, 0, 0};
    Imath::V3d up{0, 1, 0};
    double fov_deg = 40;  ///< vertical field of view
    int width = 960, height = 540;
    /// Stereo eyes (render/stereo.h): the centre of projection moves by `eye_offset` world units
    /// along the camera's right axis, the viewing direction stays parallel, and the image window
    /// shifts by `sensor_shift` (horizontal, in units of the image plane at distance 1) — the
    /// off-axis (parallel-axis, shifted-sensor) stereo camera. Both 0 for a mono camera.
    double eye_offset = 0;
    double sensor_shift = 0;
};

/// Generates primary rays through pixel positions; (0, 0) is the top-left corner of the image.
class PinholeCamera {
public:
    explicit PinholeCamera(const CameraSettings& s);
    /// Unit direction through the image position (px, py) in pixels (pixel centres at +0.5).
    Imath::V3d direction(double px, double py) const;
    const Imath::V3d& origin() const { return m_origin; }
    const Imath::V3d& forward() const { return m_forward; }
    const Imath::V3d& right() const { return m_right; }
    const Imath::V3d& up() const { return m_up; }
    int width() const { return m_width; }
    int height() const { return m_height; }

private:
    Imath::V3d m_origin, m_forward, m_right, m_up;
    double m_tan_half = 0, m_aspect = 1, m_shift = 0;
    int m_width = 1, m_height = 1;
};

}  // namespace plateau::render
