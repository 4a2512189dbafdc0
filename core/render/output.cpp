#include "render/output.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <thread>
#include <utility>

#include "common/error.h"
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

namespace {
/// f(first, n) for the blocks [first, first + n) of 16384 RGB pixels (3 floats each) of an image
/// of `floats` values, on all cores: blocks that stay in cache, a 1080p frame being 2 million
/// pixels.
template <class F>
void in_pixel_blocks(size_t floats, F&& f) {
    constexpr size_t kBlock = 3 * 16384;
    tbb::parallel_for(size_t(0), (floats + kBlock - 1) / kBlock, [&](size_t b) {
        const size_t first = b * kBlock;
        f(first, std::min(kBlock, floats - first));
    });
}
/// XYZ (3 floats per pixel) to `colorspace` in place, through OCIO, on all cores.
void xyz_to_colorspace(std::vector<float>& pixels, const std::string& colorspace) {
    in_pixel_blocks(pixels.size(), [&](size_t first, size_t n) {
        io::ocio_convert(std::span<float>(pixels).subspan(first, n), io::kXYZ_D65, colorspace);
    });
}
}  // namespace

std::vector<float> render_rgb(const RenderResult& r, const std::string& colorspace) {
    std::vector<float> rgb = r.xyz;
    xyz_to_colorspace(rgb, colorspace);
    return rgb;
}

namespace {
/// The EXR header of a render: the metadata, its colour space, the spectral layout's attributes.
std::vector<io::ImageAttribute> exr_attributes(const RenderResult& r, const std::string& colorspace,
                                               const std::vector<io::ImageAttribute>& metadata) {
    std::vector<io::ImageAttribute> a = metadata;
    a.push_back({"oiio:ColorSpace", colorspace});
    a.push_back(
        {"plateau:colorspace",
         colorspace + (colorspace == "lin_rec709" ? " (linear, Rec.709/sRGB primaries, D65)" : " (ACES AP1 linear)")});
    if (!r.spectral_lambda_nm.empty()) {
        a.push_back({"spectralLayoutVersion", std::string("1.0")});
        a.push_back({"emissiveUnits", std::string("W.m^-2.sr^-1")});
        a.push_back(
            {"plateau:spectral_units", std::string("relative: a D65 emitter of luminance Y = 1 has S0(560 nm) = 100")});
    }
    return a;
}
}  // namespace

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
    img.attributes = exr_attributes(r, colorspace, metadata);
    return img;
}

double auto_exposure_stops(const RenderResult& r) {
    // δ keeps black pixels from sending the mean to −∞ (Reinhard et al. 2002, eq. 1).
    constexpr double delta = 1e-4;
    double sum = 0;
    size_t n = 0;
    for (size_t i = 1; i < r.xyz.size(); i += 3) {
        const double y = std::max(0.0f, r.xyz[i]);
        if (!std::isfinite(y)) continue;
        sum += std::log(delta + y);
        ++n;
    }
    if (n == 0) return 0;
    const double mean = std::exp(sum / double(n));
    return mean > 1e-6 ? std::log2(0.18 / mean) : 0.0;
}

std::string ocio_view_name(const std::string& view) {
    if (view == "aces") return io::kViewACES;
    if (view == "standard") return io::kViewStandard;
    throw Error("output.view: '" + view + "': expected \"aces\" or \"standard\"");
}

io::ImageLook display_look(const RenderResult& r, const OutputSettings& o) {
    io::ImageLook look;
    look.exposure_stops = o.exposure_auto ? auto_exposure_stops(r) : o.exposure_stops;
    look.gamut_compress = o.gamut_compress;
    return look;
}

std::vector<std::string> default_half_channels(const std::vector<std::string>& channels, bool film_ids_fit_half) {
    static const char* const half[] = {"R", "G", "B", "hits", "normal.X", "normal.Y", "normal.Z"};
    std::vector<std::string> out;
    for (const auto& c : channels)
        if (std::find(std::begin(half), std::end(half), c) != std::end(half) || (film_ids_fit_half && c == "film_id"))
            out.push_back(c);
    return out;
}

bool whole_numbers_fit_half(const std::vector<float>& plane) {
    // binary16 has an 11-bit significand: every integer up to 2^11 is exact.
    return std::all_of(plane.begin(), plane.end(),
                       [](float v) { return std::abs(v) <= 2048.0f && std::nearbyint(v) == v; });
}

std::vector<std::uint8_t> render_png_pixels(const std::vector<float>& rgb, const io::ImageLook& look,
                                            const std::string& view) {
    std::vector<std::uint8_t> px(rgb.size());
    // In blocks, instead of a display copy of the whole image.
    in_pixel_blocks(rgb.size(), [&](size_t first, size_t n) {
        std::vector<float> block(rgb.begin() + long(first), rgb.begin() + long(first + n));
        io::ocio_display_image(block, look, view);
        // floor(v + 0.5) in double is lround(v) for v >= 0, and vectorises.
        for (size_t i = 0; i < n; ++i)
            px[first + i] =
                static_cast<std::uint8_t>(std::floor(double(std::clamp(block[i], 0.0f, 1.0f) * 255.0f) + 0.5));
    });
    return px;
}

std::vector<std::uint8_t> render_png_pixels(const RenderResult& r, const io::ImageLook& look, const std::string& view) {
    return render_png_pixels(render_rgb(r, io::kLinearRec709), look, view);
}

namespace {
/// write_render_outputs with the image's linear Rec.709 colour `lin` (3 floats per pixel; empty
/// when neither the PNG nor an EXR in lin_rec709 is asked for) and the PNG's look.
void write_outputs(const RenderResult& r, const std::vector<float>& lin, const io::ImageLook& look,
                   const OutputSettings& o, const std::vector<io::ImageAttribute>& metadata) {
    const std::string view = ocio_view_name(o.view);
    // The EXR, the PNG and the OCIO config appear together or not at all.
    io::OutputGroup group;
    // The PNG's pixels first, on every core (the display transform). Its zlib stream is one
    // serial job: it runs on its own thread while OpenEXR converts and compresses the EXR on the
    // others, instead of being left alone on one core after the EXR is done.
    std::vector<std::uint8_t> png_pixels;
    if (!o.png.empty()) png_pixels = render_png_pixels(lin, look, view);
    std::exception_ptr png_error, exr_error;
    std::thread png_thread;
    if (!o.png.empty())
        png_thread = std::thread([&] {
            try {
                auto attrs = metadata;
                char buf[64];
                std::snprintf(buf, sizeof buf, "%+.3f", look.exposure_stops);
                attrs.push_back({"plateau:exposure_stops", std::string(buf)});
                attrs.push_back({"plateau:view", "sRGB / " + view});
                attrs.push_back({"plateau:gamut_compression", std::string(o.gamut_compress ? "on" : "off")});
                io::PngStorage storage;
                storage.level = o.png_level;
                io::write_png(o.png, r.width, r.height, 3, png_pixels, attrs, storage);
            } catch (...) {
                png_error = std::current_exception();
            }
        });
    try {
        if (!o.exr.empty()) {
            // Written straight from the render's planes: no interleaved copy of the image.
            const bool exr_709 = o.colorspace == io::kLinearRec709;
            const std::vector<float> other = exr_709 ? std::vector<float>{} : render_rgb(r, o.colorspace);
            const std::vector<float>& rgb = exr_709 ? lin : other;
            std::vector<io::ImageChannel> channels = {
                {"R", rgb.data(), 3}, {"G", rgb.data() + 1, 3}, {"B", rgb.data() + 2, 3}};
            for (const auto& [name, plane] : r.aovs) channels.push_back({name, plane.data(), 1});
            const size_t ns = r.spectral_lambda_nm.size();
            for (size_t k = 0; k < ns; ++k)
                channels.push_back({spectral_channel_name(r.spectral_lambda_nm[k]), r.spectral.data() + k, ns});
            std::vector<std::string> names;
            for (const auto& c : channels) names.push_back(c.name);
            io::ExrStorage storage;
            storage.compression = o.compression;
            if (o.precision == "half")
                storage.half_channels = names;
            else if (o.precision != "float") {
                const auto film_id = std::find_if(r.aovs.begin(), r.aovs.end(),
                                                  [](const auto& plane) { return plane.first == "film_id"; });
                storage.half_channels =
                    default_half_channels(names, film_id != r.aovs.end() && whole_numbers_fit_half(film_id->second));
            }
            io::write_exr(o.exr, r.width, r.height, channels, exr_attributes(r, o.colorspace, metadata), storage);
        }
    } catch (...) {
        exr_error = std::current_exception();
    }
    if (png_thread.joinable()) png_thread.join();
    if (exr_error) std::rethrow_exception(exr_error);
    if (png_error) std::rethrow_exception(png_error);
    if (!o.ocio.empty()) io::write_ocio_image_config(o.ocio, look);
    group.commit();
}

bool needs_linear_rec709(const OutputSettings& o) {
    return !o.png.empty() || (!o.exr.empty() && o.colorspace == io::kLinearRec709);
}
}  // namespace

double write_render_outputs(const RenderResult& r, const OutputSettings& o,
                            const std::vector<io::ImageAttribute>& metadata) {
    const io::ImageLook look = display_look(r, o);
    write_outputs(r, needs_linear_rec709(o) ? render_rgb(r, io::kLinearRec709) : std::vector<float>{}, look, o,
                  metadata);
    return look.exposure_stops;
}

double write_render_outputs(RenderResult&& r, const OutputSettings& o,
                            const std::vector<io::ImageAttribute>& metadata) {
    // In place only when linear Rec.709 is the one colour space written (an ACEScg EXR with a
    // PNG needs both conversions of the XYZ).
    if (!needs_linear_rec709(o) || (!o.exr.empty() && o.colorspace != io::kLinearRec709))
        return write_render_outputs(std::as_const(r), o, metadata);
    const io::ImageLook look = display_look(r, o);  // meters the XYZ: before it is converted
    // The XYZ plane becomes the linear Rec.709 one: no second 3-float plane, whose fresh pages
    // would cost as much as converting it (25 MB at 1080p).
    std::vector<float> lin = std::move(r.xyz);
    r.xyz.clear();
    xyz_to_colorspace(lin, io::kLinearRec709);
    write_outputs(r, lin, look, o, metadata);
    return look.exposure_stops;
}

double render_memory_bytes(int width, int height, const RenderSettings& rs, size_t spectral_nodes,
                           const RenderMemoryPlan& plan) {
    const double pixels = double(width) * double(height), f = sizeof(float);
    // The planes of one result, per pixel: XYZ, the AOV channels the renderer computes (those
    // asked for, or all of them without skip_unused_aovs) and the spectral channels.
    double aov_channels = 0;
    for (Aov a : computed_aovs(rs)) aov_channels += double(aov_channel_names(a).size());
    const double nodes = rs.spectral ? double(spectral_nodes) : 0.0;
    const double planes = f * (3 + aov_channels + nodes);
    // While rendering: the first pass's display Lab (3 floats) per pixel and, when the first pass
    // has several samples, its spread (a float) and its sums (4 doubles, padded: 40 bytes).
    // Pooling keeps each refined pixel's list entry (12 bytes) and adaptive_spp samples (20 bytes
    // and a spectrum each), counted for a tenth of the pixels.
    const bool adaptive = rs.adaptive_spp > rs.samples_per_pixel;
    double passes = adaptive ? 3 * f + (rs.samples_per_pixel > 1 ? f + 40.0 : 0.0) : 0.0;
    if (adaptive && rs.samples_per_pixel == 1 && rs.adaptive_pool)
        passes += 0.1 * (12.0 + rs.adaptive_spp * (20.0 + f * nodes));
    const bool side_by_side = plan.stereo == "side-by-side", anaglyph = plan.stereo == "anaglyph";
    const bool stereo = side_by_side || anaglyph;
    const double eyes = stereo ? 2.0 : 1.0;
    // Rendering (the second eye's beside the first's), then gathering the ranks' tiles on rank 0:
    // the planes, this rank's packed and everyone's received (at most a whole image each).
    double peak = (eyes - 1) * planes + planes + passes;
    if (plan.gathered) peak = std::max(peak, (eyes - 1) * planes + 3 * planes);
    // Joining the eyes: both, and the joined plane at hand (the widest: XYZ or the spectra,
    // twice as wide) or the anaglyph's colour.
    if (side_by_side) peak = std::max(peak, 2 * planes + 2 * f * std::max(3.0, nodes));
    if (anaglyph) peak = std::max(peak, 2 * planes + 3 * f);
    // Writing: the image's planes, the PNG's bytes (3 per pixel) and the colour copies. The
    // linear Rec.709 colour replaces the XYZ in place when it is the one colour space written;
    // otherwise it and the EXR's colour (ACEScg) are copies. The EXR's half channels are
    // converted 128 rows at a time.
    const double out_pixels = side_by_side ? 2 : 1;
    const double out_planes = anaglyph ? f * (3 + aov_channels) : planes;
    double writing = out_planes;
    if (const OutputSettings* o = plan.output) {
        const bool png = !o->png.empty(), exr = !o->exr.empty();
        const bool exr_other = exr && o->colorspace != io::kLinearRec709, needs_lin = png || (exr && !exr_other);
        writing += (png ? 3.0 : 0.0) + (needs_lin && exr_other ? 3 * f : 0.0) + (exr_other ? 3 * f : 0.0);
        if (exr) writing += 2.0 * (out_planes / f) * std::min(1.0, 128.0 / std::max(1, height));
    }
    peak = std::max(peak, out_pixels * writing);
    // Results held meanwhile, in every phase. Then what the phases leave out: 2 % for the
    // allocator's slack, and 16 MB that do not grow with the image (the threads' scratch, the
    // libraries' buffers: 6–8 MB measured at any size).
    return 1.02 * pixels * (peak + plan.held_results * planes) + 16e6;
}

}  // namespace plateau::render
