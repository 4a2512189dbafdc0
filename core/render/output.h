// Plateau — writing renders: OpenEXR (scene-linear RGB + AOVs + optional spectral channels in
// the layout of Fichet, Pacanowski & Wilkie, "An OpenEXR Layout for Spectral Images", JCGT
// 10(3), 2021) and PNG through the OpenColorIO display transform. Both go through a temporary
// file and a rename.
#pragma once

#include <string>
#include <vector>

#include "io/image_io.h"
#include "render/renderer.h"

namespace plateau::render {

struct OutputSettings {
    std::string exr, png, ocio;             ///< paths ("" = not written)
    std::string colorspace = "lin_rec709";  ///< or "ACEScg"
    std::string compression = "zip";        ///< EXR compression as OIIO names it (zip, zips, piz, dwaa, none)
    double exposure_stops = 0;              ///< PNG exposure
    bool exposure_auto = false;             ///< PNG: map the 99th percentile of luminance to 0.8
};

/// Converts the render's XYZ to the working colour space through OCIO; 3 floats per pixel.
std::vector<float> render_rgb(const RenderResult& r, const std::string& colorspace);

/// The EXR image: R, G, B in `colorspace`, the AOVs by name, spectral channels "S0.<λ>nm"
/// (comma as decimal separator) when kept, and metadata (plateau:* attributes).
io::FloatImage render_exr_image(const RenderResult& r, const std::string& colorspace,
                                const std::vector<io::ImageAttribute>& metadata);

/// The exposure (stops) that auto-exposure would choose: the 99th percentile of Y (nearest rank,
/// common/statistics.h) maps to 0.8.
double auto_exposure_stops(const RenderResult& r);

/// Writes the requested files; returns the PNG exposure used.
double write_render_outputs(const RenderResult& r, const OutputSettings& o,
                            const std::vector<io::ImageAttribute>& metadata);

/// The memory a render needs at its peak, in bytes: the result (XYZ, the AOV planes, the
/// spectral channels), the EXR image built from it and the colour-converted copies for EXR and
/// PNG; `gathered` adds rank 0's receive buffer of a distributed render. Compared with
/// limits::check_memory before rendering, so an impossible job fails at once.
double render_memory_bytes(int width, int height, const RenderSettings& settings, size_t spectral_nodes, bool gathered);

/// "S0.550,000000nm" — the spectral channel name of Fichet et al. 2021 for λ = 550 nm.
std::string spectral_channel_name(double lambda_nm);

}  // namespace plateau::render
