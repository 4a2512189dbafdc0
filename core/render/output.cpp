#include "render/output.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "common/error.h"
#include "common/statistics.h"
#include "io/atomic_file.h"
#include "io/ocio.h"

namespace plateau::render {

std::string spectral_channel_name(double lambda_nm) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "S0.%.6fnm", lambda_nm);
    std::string s = buf;
    std::replace(s.begin(), s.end(), '.', ',');
    s[2] = '.';  // "S0." keeps its dot: it separates the layer from the wavelength
    return s;
}

std::vector<float> render_rgb(const RenderResult& r, const std::string& colorspace) {
    std::vector<float> rgb = r.xyz;
    io::ocio_convert(rgb, io::kXYZ_D65, colorspace);
    return rgb;
}

io::FloatImage render_exr_image(const RenderResult& r, const std::string& colorspace,
                                const std::vector<io::ImageAttribute>& metadata) {
    std::vector<std::string> names = {"R", "G", "B"};
    for (const auto& [name, plane] : r.aovs) names.push_back(name);
    for (double l : r.spectral_lambda_nm) names.push_back(spectral_channel_name(l));
    io::FloatImage img(r.width, r.height, names);
    const std::vector<float> rgb = render_rgb(r, colorspace);
    const size_t npix = size_t(r.width) * r.height, nc = names.size(), ns = r.spectral_lambda_nm.size();
    for (size_t p = 0; p < npix; ++p) {
        float* px = img.pixels.data() + p * nc;
        px[0] = rgb[3 * p], px[1] = rgb[3 * p + 1], px[2] = rgb[3 * p + 2];
        size_t c = 3;
        for (const auto& a : r.aovs) px[c++] = a.second[p];
        for (size_t k = 0; k < ns; ++k) px[c++] = r.spectral[p * ns + k];
    }
    img.attributes = metadata;
    img.attributes.push_back({"oiio:ColorSpace", colorspace});
    img.attributes.push_back(
        {"plateau:colorspace",
         colorspace + (colorspace == "lin_rec709" ? " (linear, Rec.709/sRGB primaries, D65)" : " (ACES AP1 linear)")});
    if (ns) {
        img.attributes.push_back({"spectralLayoutVersion", std::string("1.0")});
        img.attributes.push_back({"emissiveUnits", std::string("W.m^-2.sr^-1")});
        img.attributes.push_back(
            {"plateau:spectral_units", std::string("relative: a D65 emitter of luminance Y = 1 has S0(560 nm) = 100")});
    }
    return img;
}

double auto_exposure_stops(const RenderResult& r) {
    std::vector<float> y;
    y.reserve(r.xyz.size() / 3);
    for (size_t i = 1; i < r.xyz.size(); i += 3) y.push_back(r.xyz[i]);
    if (y.empty()) return 0;
    const double p = select_percentile(std::span<float>(y), 0.99);
    return p > 1e-6 ? std::log2(0.8 / p) : 0.0;
}

double write_render_outputs(const RenderResult& r, const OutputSettings& o,
                            const std::vector<io::ImageAttribute>& metadata) {
    double exposure = o.exposure_stops;
    // The EXR, the PNG and the OCIO config appear together or not at all.
    io::OutputGroup group;
    if (!o.exr.empty()) io::write_exr(o.exr, render_exr_image(r, o.colorspace, metadata), o.compression);
    if (!o.png.empty()) {
        if (o.exposure_auto) exposure = auto_exposure_stops(r);
        std::vector<float> rgb = render_rgb(r, io::kLinearRec709);
        io::ocio_display(rgb, exposure);
        std::vector<std::uint8_t> px(rgb.size());
        for (size_t i = 0; i < rgb.size(); ++i)
            px[i] = static_cast<std::uint8_t>(std::lround(std::clamp(rgb[i], 0.0f, 1.0f) * 255.0f));
        auto attrs = metadata;
        char buf[64];
        std::snprintf(buf, sizeof buf, "%+.3f", exposure);
        attrs.push_back({"plateau:exposure_stops", std::string(buf)});
        io::write_png(o.png, r.width, r.height, 3, px, attrs);
    }
    if (!o.ocio.empty()) io::write_ocio_config(o.ocio);
    group.commit();
    return exposure;
}

double render_memory_bytes(int width, int height, const RenderSettings& rs, size_t spectral_nodes, bool gathered) {
    const bool any_aov = !rs.aovs.empty() || !rs.shortcuts.skip_unused_aovs;
    // The renderer keeps all seven AOV planes while rendering when any is asked for.
    const double channels = 3.0 + (any_aov ? 7.0 : 0.0) + (rs.spectral ? double(spectral_nodes) : 0.0);
    const double pixels = double(width) * double(height);
    // Result + EXR image (+ the gather buffer), then RGB for the EXR, RGB and bytes for the PNG.
    return pixels * sizeof(float) * (channels * (gathered ? 3.0 : 2.0) + 3.0 + 3.0 + 1.0);
}

}  // namespace plateau::render
