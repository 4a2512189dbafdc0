#include "render/stereo.h"

#include <malloc.h>

#include <utility>
#include <vector>

#include "colour/colorimetry.h"
#include "common/error.h"

namespace plateau::render {

double convergence_distance(const CameraSettings& camera, const StereoSettings& stereo) {
    const double c = stereo.convergence_distance.value_or((camera.look_at - camera.position).length());
    if (!(c > 0) || !std::isfinite(c))
        throw Error("render.convergence_distance: must be > 0 (the camera's look_at coincides with its position?)");
    return c;
}

double eye_separation(const CameraSettings& camera, const StereoSettings& stereo) {
    const double s = stereo.eye_separation.value_or(convergence_distance(camera, stereo) / 30.0);
    if (!(s >= 0) || !std::isfinite(s)) throw Error("render.eye_separation: must be >= 0");
    return s;
}

CameraSettings eye_camera(const CameraSettings& camera, const StereoSettings& stereo, Eye eye) {
    const double half = 0.5 * eye_separation(camera, stereo), c = convergence_distance(camera, stereo);
    const double sign = eye == Eye::Left ? -1.0 : 1.0;
    CameraSettings e = camera;
    e.eye_offset = camera.eye_offset + sign * half;
    // The eye at +h along the right axis sees the point c·forward at tan = −h/c: shifting its window
    // by −h/c brings that point back to the image centre.
    e.sensor_shift = camera.sensor_shift - sign * half / c;
    return e;
}

namespace {
/// Frees a plane's memory now (clear() keeps the capacity), and hands it back to the system: a
/// plane the allocator placed in its heap (below its mmap threshold, which grows with the
/// blocks freed) would otherwise stay resident beside the joined planes made next.
void release(std::vector<float>& v) {
    std::vector<float>().swap(v);
    malloc_trim(0);
}
}  // namespace

RenderResult combine_stereo(RenderResult&& left, RenderResult&& right, const std::string& mode) {
    PLATEAU_CHECK(left.width == right.width && left.height == right.height);
    PLATEAU_CHECK(left.aovs.size() == right.aovs.size() && left.spectral.size() == right.spectral.size());
    const size_t w = size_t(left.width), h = size_t(left.height), npix = w * h;
    RenderResult out;
    out.scheme = left.scheme;
    out.environment = left.environment;
    out.nodes = left.nodes;
    out.spectral_lambda_nm = left.spectral_lambda_nm;
    out.timings = left.timings;
    out.timings.setup_s += right.timings.setup_s;
    out.timings.render_s += right.timings.render_s;
    for (auto count : RenderTimings::kCounts) out.timings.*count += right.timings.*count;
    if (mode == "side-by-side") {
        out.width = 2 * left.width;
        out.height = left.height;
        // Rows of `k` values per pixel: left row, then right row. Each pair of eye planes is
        // released once joined, so the peak is both eyes and one joined plane, not twice both eyes.
        const auto join = [&](std::vector<float>& a, std::vector<float>& b, size_t k) {
            std::vector<float> v(2 * npix * k);
            for (size_t y = 0; y < h; ++y) {
                std::copy_n(a.begin() + long(y * w * k), w * k, v.begin() + long(2 * y * w * k));
                std::copy_n(b.begin() + long(y * w * k), w * k, v.begin() + long((2 * y + 1) * w * k));
            }
            release(a);
            release(b);
            return v;
        };
        out.xyz = join(left.xyz, right.xyz, 3);
        for (size_t i = 0; i < left.aovs.size(); ++i)
            out.aovs.emplace_back(left.aovs[i].first, join(left.aovs[i].second, right.aovs[i].second, 1));
        if (!left.spectral.empty()) out.spectral = join(left.spectral, right.spectral, left.spectral_lambda_nm.size());
        return out;
    }
    if (mode != "anaglyph") throw Error("render.stereo: '" + mode + "': expected off, side-by-side or anaglyph");
    if (!left.spectral.empty()) throw Error("render.stereo: an anaglyph has no spectral channels (output.spectral)");
    out.width = left.width;
    out.height = left.height;
    out.aovs = std::move(left.aovs);
    for (auto& [name, plane] : right.aovs) release(plane);
    out.xyz.resize(3 * npix);
    for (size_t p = 0; p < npix; ++p) {
        const colour::RGB l = colour::XYZ_to_linear_sRGB({left.xyz[3 * p], left.xyz[3 * p + 1], left.xyz[3 * p + 2]});
        const colour::RGB r =
            colour::XYZ_to_linear_sRGB({right.xyz[3 * p], right.xyz[3 * p + 1], right.xyz[3 * p + 2]});
        const colour::XYZ x = colour::linear_sRGB_to_XYZ({l[0], r[1], r[2]});
        out.xyz[3 * p] = float(x.x), out.xyz[3 * p + 1] = float(x.y), out.xyz[3 * p + 2] = float(x.z);
    }
    return out;
}

}  // namespace plateau::render
