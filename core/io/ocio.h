// Plateau — colour management through OpenColorIO.
//
// Debian's OCIO 2.1 ships no configs and no built-in "ocio://" configs, so Plateau builds its
// config in code (recipe: docs/design.md §9.3) from OCIO's built-in transforms:
//   reference space ACES2065-1; colour spaces
//     "lin_rec709"     scene-linear Rec.709 / sRGB primaries, D65 (role scene_linear) — the
//                      space of every Plateau EXR unless ACEScg is asked for
//     "ACEScg"         ACES AP1 linear
//     "CIE-XYZ-D65"    CIE XYZ, D65 white (Bradford-adapted from AP0)
//     "sRGB - Texture" lin_rec709 with the IEC 61966-2-1 transfer curve
//     "raw"            data, never converted
//   display "sRGB" with views "Standard" (un-tone-mapped, DISPLAY - CIE-XYZ-D65_to_sRGB),
//   "ACES 1.0 - SDR Video" (the ACES 1.0 output transform for SDR video: a filmic tone scale
//   whose highlights roll off to white instead of clipping per channel) and "Raw".
// A rendered image's config adds the look "plateau_image" — the image's exposure and the gamut
// compression of out-of-gamut colours into Rec.709 — and its Standard and ACES views apply it,
// so `oiiotool --colorconfig IMAGE.ocio IMAGE.exr --ociodisplay sRGB VIEW` reproduces the PNG.
// Every config can be written as a .ocio file that ociocheck, oiiotool and ocioconvert accept,
// so users can reproduce every conversion outside Plateau.
#pragma once

#include <span>
#include <string>
#include <string_view>

namespace plateau::io {

inline constexpr const char* kLinearRec709 = "lin_rec709";
inline constexpr const char* kACEScg = "ACEScg";
inline constexpr const char* kXYZ_D65 = "CIE-XYZ-D65";
inline constexpr const char* kSRGBTexture = "sRGB - Texture";
inline constexpr const char* kDisplaySRGB = "sRGB";
inline constexpr const char* kViewStandard = "Standard";
inline constexpr const char* kViewACES = "ACES 1.0 - SDR Video";
inline constexpr const char* kImageLook = "plateau_image";

/// Gamut compression of out-of-gamut colours into Rec.709, the ACES 1.3 reference gamut
/// compression algorithm (OCIO's FixedFunctionTransform ACES_GAMUT_COMP_13) applied in linear
/// Rec.709 instead of ACEScg: per channel, the distance d = (max(r,g,b) − c)/max(r,g,b) from the
/// achromatic axis (d > 1 is a negative channel) is kept below `threshold` and compressed above
/// it so that `limit` maps onto the gamut boundary d = 1. Hue is kept; in-gamut colours nearer the
/// axis than the threshold are untouched. The limits are the largest distances of the film
/// colours in the 120cell and hypercube presets (99.99th percentile, docs/render.md).
/// Reference: ACES Technical Bulletin TB-2020-001 / S-2020-001 (Reference Gamut Compression, 2020).
struct GamutCompression {
    double limit[3] = {1.30, 1.10, 1.10};         ///< cyan, magenta, yellow (distances of R, G, B)
    double threshold[3] = {0.815, 0.803, 0.880};  ///< the ACES reference thresholds
    double power = 1.2;                           ///< the ACES reference power
};

/// What a rendered image's display applies before the view transform (the look "plateau_image"):
/// the exposure (a scale by 2^stops) and, when on, the gamut compression.
struct ImageLook {
    double exposure_stops = 0;
    bool gamut_compress = true;
};

/// The serialized Plateau OCIO config (YAML text).
std::string ocio_config_text();
/// Writes the config to `path` (through a temporary file).
void write_ocio_config(const std::string& path);

/// Converts packed RGB float pixels in place between two colour spaces of the config.
void ocio_convert(std::span<float> rgb, std::string_view from, std::string_view to);

/// Applies exposure (in stops, 2^stops scale, OCIO ExposureContrastTransform) followed by the
/// display/view transform, in place, on packed RGB float pixels in `from` space. The result is
/// display-referred in [0, 1] (values outside are clipped by the caller when quantising).
void ocio_display(std::span<float> rgb, double exposure_stops, std::string_view from = kLinearRec709,
                  std::string_view display = kDisplaySRGB, std::string_view view = kViewStandard);

/// The config of one rendered image (YAML text): the Plateau config plus the look "plateau_image"
/// (exposure, gamut compression) applied by its Standard and ACES views.
std::string ocio_image_config_text(const ImageLook& look);
/// Writes the image config to `path` (through a temporary file).
void write_ocio_image_config(const std::string& path, const ImageLook& look);

/// The display transform of a rendered image, in place on packed RGB float pixels in `from`:
/// the image config's display sRGB, `view` (kViewStandard or kViewACES, both through the look).
/// Display-referred in [0, 1] (the caller clips when quantising).
void ocio_display_image(std::span<float> rgb, const ImageLook& look, std::string_view view,
                        std::string_view from = kLinearRec709);

/// "OpenColorIO <version>, Plateau built-in config" — for metadata.
std::string ocio_description();

}  // namespace plateau::io
