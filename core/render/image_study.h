// Plateau — time against error on whole images: a scene rendered with each scheme and with
// `full` (the 1 nm reference), per-pixel CIEDE2000 between them, and the render times.
//
// ΔE00 per pixel is computed on what a viewer sees: XYZ scaled by the scene's PNG exposure and
// converted to CIELAB against the display white (D65, Y = 1), so a pixel shown as white has
// L* = 100. Pixels brighter than white (windows) keep L* > 100; CIEDE2000 is defined there too.
#pragma once

#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "common/statistics.h"
#include "io/ocio.h"
#include "render/scene.h"

namespace plateau::render {

struct ImageStudyEntry {
    std::string scheme;
    size_t nodes = 0;
    std::vector<double> times_s;  ///< render time of every repeat
    double median_time_s = 0;
    DeltaEStats dE00;             ///< per-pixel ΔE00 (common/statistics.h); count = pixels
    std::vector<float> dE00_map;  ///< per pixel
};

/// One shortcut on one scheme: the scene rendered with its shortcuts (as the scheme's entry was)
/// and with all of them but this one, alternately `repeats` times each.
struct ShortcutStudyEntry {
    std::string scheme, shortcut;
    double time_with_s = 0, time_without_s = 0;  ///< medians of the repeats
    double saved_s() const { return time_without_s - time_with_s; }
    /// Per-pixel ΔE00 that the shortcut adds: the image with it against the image without it.
    DeltaEStats dE00;
    size_t pixels_changed = 0;      ///< pixels whose XYZ differ in any bit
    double max_abs_dY = 0;          ///< largest |ΔY| of a pixel (environment units: D65 of scale 1 has Y = 1)
    long long terminated_rays = 0;  ///< rays stopped early with the shortcut on
};

struct ImageStudy {
    std::string scene;
    int width = 0, height = 0;
    double exposure_stops = 0;
    ImageStudyEntry reference;  ///< `full` (its dE00 is 0)
    std::vector<ImageStudyEntry> entries;
    std::vector<ShortcutStudyEntry> shortcuts;  ///< per scheme (full first), per studied shortcut
};

/// How a study renders: render_image by default; the command line passes a distributed render
/// when it runs under MPI.
using RenderFunction = std::function<RenderResult(const CameraSettings&, const FilmScene&, const spectral::Scheme&,
                                                  const RenderSettings&)>;

/// Renders the scene with `full` and each scheme (`repeats` times each, median time), and
/// measures each of `shortcuts` (names of shortcut_table()) on `full` and on each scheme.
ImageStudy run_image_study(const SceneSettings& s, const BuiltScene& b, const std::vector<std::string>& schemes,
                           int repeats, const RenderFunction& render = {},
                           const std::vector<std::string>& shortcuts = {});

/// Parses `--shortcuts`: "all", "none" or a comma-separated list of shortcut names.
std::vector<std::string> parse_shortcut_list(std::string_view text, std::string_view what = "--shortcuts");

/// Per-pixel ΔE00 between two renders at the given exposure (see above).
std::vector<float> delta_e_map(const RenderResult& a, const RenderResult& b, double exposure_stops);

/// Per-pixel ΔE00 between two renders as a viewer sees them: each shown through the image
/// display of output.h (the exposure and gamut compression of `look`, then the sRGB display's
/// `view`, unquantised), decoded from the sRGB curve (IEC 61966-2-1) to display-linear Rec.709,
/// and compared in CIELAB against the display white. Highlights far above the scene's white are
/// compared as the display rolls them off, not as the L* of a radiance 40 times white.
std::vector<float> display_delta_e_map(const RenderResult& a, const RenderResult& b, const io::ImageLook& look,
                                       const std::string& ocio_view);

/// A heat map of a ΔE00 map: 0 → black through the "inferno"-like ramp to `max_dE` → pale
/// yellow; 8-bit RGB rows top to bottom.
std::vector<std::uint8_t> heat_map_rgb(const std::vector<float>& dE, double max_dE);

}  // namespace plateau::render
