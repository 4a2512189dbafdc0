// Plateau — writing renders: OpenEXR (scene-linear RGB + AOVs + optional spectral channels in
// the layout of Fichet, Pacanowski & Wilkie, "An OpenEXR Layout for Spectral Images", JCGT
// 10(3), 2021) and PNG through the OpenColorIO display transform. Both go through a temporary
// file and a rename.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "io/image_io.h"
#include "io/ocio.h"
#include "render/renderer.h"

namespace plateau::render {

struct OutputSettings {
    std::string exr, png, ocio;             ///< paths ("" = not written)
    std::string colorspace = "lin_rec709";  ///< or "ACEScg"
    /// EXR compression (io::exr_compressions(); zip/zips/dwaa/dwab may carry a level, "zip:4").
    /// The defaults are measured in docs/render.md ("EXR storage").
    std::string compression = "zips:1";
    /// EXR channel precision: "auto" (half where 11 bits suffice: default_half_channels),
    /// "float" (every channel 32-bit) or "half" (every channel 16-bit).
    std::string precision = "auto";
    int png_level = 3;           ///< PNG zlib level 0..9 (pixels are the same at every level; filter "sub")
    double exposure_stops = 0;   ///< PNG exposure (the fixed default: 0)
    bool exposure_auto = false;  ///< PNG: meter the image (auto_exposure_stops) instead
    std::string view = "aces";   ///< PNG view: "aces" (ACES 1.0 SDR video) or "standard"
    bool gamut_compress = true;  ///< PNG: compress out-of-gamut colours into Rec.709
};

/// The OCIO view name of OutputSettings::view ("aces" → "ACES 1.0 - SDR Video", "standard" → "Standard").
std::string ocio_view_name(const std::string& view);

/// The EXR channels stored as half floats under precision "auto": R, G, B (scene-linear colour:
/// 11 significant bits, relative error ≤ 2^-11, far below a visible difference), normal.X/Y/Z
/// (unit vectors, error ≤ 5e-4), hits (whole numbers up to 2048 are exact) and, when
/// `film_ids_fit_half` (every id a whole number of magnitude ≤ 2048, whole_numbers_fit_half),
/// film_id. thickness_nm, depth and the spectral channels stay float: they need more than 11
/// bits (1 nm at 2 µm); so do the film ids of clusters with more than 2048 films.
std::vector<std::string> default_half_channels(const std::vector<std::string>& channels,
                                               bool film_ids_fit_half = false);
/// True when every value is a whole number of magnitude ≤ 2048, which binary16 stores exactly.
bool whole_numbers_fit_half(const std::vector<float>& plane);

/// The PNG's 8-bit sRGB pixels: linear Rec.709 (`linear_rec709`, 3 floats per pixel) through
/// the image's look (exposure, gamut compression) and the OCIO sRGB display's `view`
/// (io::kViewACES, io::kViewStandard) — what `oiiotool --ociodisplay` does with the written config.
std::vector<std::uint8_t> render_png_pixels(const std::vector<float>& linear_rec709, const io::ImageLook& look,
                                            const std::string& view);
/// The same from the render's XYZ.
std::vector<std::uint8_t> render_png_pixels(const RenderResult& r, const io::ImageLook& look, const std::string& view);

/// Converts the render's XYZ to the working colour space through OCIO; 3 floats per pixel.
std::vector<float> render_rgb(const RenderResult& r, const std::string& colorspace);

/// The EXR image: R, G, B in `colorspace`, the AOVs by name, spectral channels "S0.<λ>nm"
/// (comma as decimal separator) when kept, and metadata (plateau:* attributes).
io::FloatImage render_exr_image(const RenderResult& r, const std::string& colorspace,
                                const std::vector<io::ImageAttribute>& metadata);

/// The exposure (stops) that auto-exposure chooses: an averaging light meter — the log-average
/// (geometric mean) luminance of the image is placed at 0.18, mid grey.
/// Reference: Reinhard, Stark, Shirley & Ferwerda, "Photographic tone reproduction for digital
/// images", SIGGRAPH 2002 (log-average luminance, key value 0.18).
double auto_exposure_stops(const RenderResult& r);

/// The look of the PNG of `r` (its exposure, auto-metered when asked, and gamut compression).
io::ImageLook display_look(const RenderResult& r, const OutputSettings& o);

/// Writes the requested files — the PNG's pixels on every core, then its zlib stream on its own
/// thread while OpenEXR converts and compresses the EXR on the others; returns the PNG exposure
/// used.
double write_render_outputs(const RenderResult& r, const OutputSettings& o,
                            const std::vector<io::ImageAttribute>& metadata);
/// The same files from a result that is not needed afterwards: its XYZ plane is converted in
/// place (r.xyz is left empty) when linear Rec.709 is the only colour space written.
double write_render_outputs(RenderResult&& r, const OutputSettings& o, const std::vector<io::ImageAttribute>& metadata);

/// What a render's peak memory depends on besides its size and settings.
struct RenderMemoryPlan {
    /// render.stereo: "off", or two eye renders joined "side-by-side" (twice as wide) or as an
    /// "anaglyph".
    std::string stereo = "off";
    /// Rank 0 of a distributed render, which receives every other rank's tiles.
    bool gathered = false;
    /// Other results of the same size and settings held while this one is made (a study keeps
    /// its reference render, and the one it compares).
    int held_results = 0;
    /// The files written at the end (the PNG's bytes, colour-converted copies); null: none.
    const OutputSettings* output = nullptr;
};

/// The memory a render needs beyond what the process holds before it starts, in bytes: the
/// largest of its phases.
/// - Rendering: the result's planes (XYZ, the AOV channels computed, the spectral channels),
///   the anti-aliasing's per-pixel decisions and, when refined samples are pooled, their samples
///   (counted for a tenth of the pixels refined: the presets refine 4–8 %; a scene that refines
///   more needs more).
/// - Stereo: the first eye's planes beside the second eye's render, then both eyes and one
///   joined plane (combine_stereo releases each pair as it goes).
/// - Gathering (rank 0): the planes, this rank's tiles packed, and every rank's received.
/// - Writing: the planes, the PNG's bytes and any colour copy the EXR or the PNG needs.
/// Then results held meanwhile, 2 % for the allocator's slack and 16 MB that do not grow with
/// the image (threads' scratch, the libraries' buffers). `plateau render` prints it beside the
/// memory it used.
/// Compared with limits::check_memory before rendering, so an impossible job fails at once.
double render_memory_bytes(int width, int height, const RenderSettings& settings, size_t spectral_nodes,
                           const RenderMemoryPlan& plan = {});

/// "S0.550,000000nm" — the spectral channel name of Fichet et al. 2021 for λ = 550 nm.
std::string spectral_channel_name(double lambda_nm);

}  // namespace plateau::render
