// Plateau — stereo pairs: two eye cameras and the side-by-side or anaglyph image made of them.
//
// The eyes are the off-axis (parallel-axis, shifted-sensor) stereo camera: both centres of
// projection lie on the camera's right axis, ±s/2 from the mono camera's position, their optical
// axes stay parallel to the mono camera's, and each image window is shifted horizontally so that
// the two views coincide on the convergence plane (distance c along the viewing direction):
// points there have zero parallax (they appear on the screen), nearer points come out of it,
// farther points lie behind it. Toed-in eyes (rotated towards the subject) would add vertical
// parallax away from the image centre; shifting the sensor does not.
// Reference: Lipton, "Foundations of the Stereoscopic Cinema" (1982), ch. 4 (the shifted-sensor
// camera); Woods, Docherty & Koch, "Image distortions in stereoscopic video systems", Proc. SPIE
// 1915 (1993) (the vertical parallax of toed-in cameras).
#pragma once

#include <optional>
#include <string>

#include "render/camera.h"
#include "render/renderer.h"

namespace plateau::render {

struct StereoSettings {
    std::string mode = "off";                    ///< off, side-by-side, anaglyph
    std::optional<double> eye_separation;        ///< world units; default: convergence distance / 30
    std::optional<double> convergence_distance;  ///< world units; default: |look_at − position|
    bool on() const { return mode != "off"; }
};

enum class Eye { Left, Right };

/// The convergence distance and eye separation a stereo setting resolves to for a camera (the
/// defaults: converge on the look-at point; separate the eyes by 1/30 of that distance, the
/// stereographers' rule of thumb for comfortable depth).
double convergence_distance(const CameraSettings& camera, const StereoSettings& stereo);
double eye_separation(const CameraSettings& camera, const StereoSettings& stereo);

/// The camera of one eye: the mono camera moved by ∓s/2 along its right axis (left: −), with the
/// image window shifted by ±(s/2)/c so that the convergence plane has zero parallax.
CameraSettings eye_camera(const CameraSettings& camera, const StereoSettings& stereo, Eye eye);

/// The stereo image of two eye renders of equal size: "side-by-side" puts the left eye's image in
/// the left half and the right eye's in the right half (width 2W, for parallel viewing and 3D
/// displays; AOVs and spectral channels likewise); "anaglyph" takes red from the left eye and
/// green and blue from the right eye in linear Rec.709 (red-cyan glasses; AOVs of the left eye).
/// The eyes' planes are consumed: each is released as soon as it has been used, which keeps the
/// peak at both eyes and one joined plane (render_memory_bytes counts it so).
RenderResult combine_stereo(RenderResult&& left, RenderResult&& right, const std::string& mode);

}  // namespace plateau::render
