// Plateau — display colours of scene-linear colours: the one recipe every PNG chart and view
// uses (`plateau chart`, `plateau view`), so that a colour looks the same everywhere.
//
//   XYZ (D65, Y = 1 for a perfect reflector) → linear Rec.709 through OpenColorIO
//   → exposure (2^stops) → hue-preserving compression of values above 1 (the pixel is scaled so
//   its largest channel is 1) → the OCIO sRGB display transform → 8-bit.
//
// Reflected soap-film colour peaks near 8 % reflectance, so an unexposed chart would be nearly
// black: auto exposure maps a high percentile of the brightest channel to 1.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace plateau::io {

/// Converts packed XYZ (D65) floats to linear Rec.709 through OCIO (returns a new buffer).
std::vector<float> xyz_to_linear_rec709(std::span<const float> xyz);

/// Exposure in stops that maps the `percentile` (in [0, 1]; nearest rank, common/statistics.h) of
/// the brightest channel of packed linear RGB to 1; 0 when there is no colour brighter than 1e-6.
double auto_exposure_to_unit(std::span<const float> linear_rgb, double percentile = 0.995);

/// Exposure, hue-preserving compression above 1, the OCIO sRGB display transform and 8-bit
/// quantisation of packed linear Rec.709 RGB; 3 bytes per colour.
std::vector<std::uint8_t> display_rgb8(std::vector<float> linear_rgb, double exposure_stops);

}  // namespace plateau::io
