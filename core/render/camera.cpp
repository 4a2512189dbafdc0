#include "render/camera.h"

#include <cmath>
#include <numbers>

#include "common/error.h"

namespace plateau::render {

PinholeCamera::PinholeCamera(const CameraSettings& s) : m_origin(s.position), m_width(s.width), m_height(s.height) {
    const Imath::V3d f = s.look_at - s.position;
    if (f.length() == 0) throw Error("camera: position and look_at coincide");
    m_forward = f.normalized();
    Imath::V3d r = m_forward.cross(s.up);
    if (r.length() < 1e-9 * s.up.length() || s.up.length() == 0)
        throw Error("camera: up is parallel to the viewing direction (or zero)");
    m_right = r.normalized();
    m_up = m_right.cross(m_forward);
    m_tan_half = std::tan(0.5 * s.fov_deg * std::numbers::pi / 180.0);
    m_aspect = double(s.width) / double(s.height);
    m_origin = s.position + m_right * s.eye_offset;
    m_shift = s.sensor_shift;
}

Imath::V3d PinholeCamera::direction(double px, double py) const {
    const double sx = (2.0 * px / m_width - 1.0) * m_tan_half * m_aspect + m_shift;
    const double sy = (1.0 - 2.0 * py / m_height) * m_tan_half;
    return (m_forward + m_right * sx + m_up * sy).normalized();
}

}  // namespace plateau::render
