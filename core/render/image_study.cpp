#include "render/image_study.h"

#include <algorithm>
#include <cmath>

#include "colour/colorimetry.h"
#include "colour/delta_e.h"
#include "common/error.h"

namespace plateau::render {

ImageErrorStats image_error_stats(std::vector<float> v) {
    ImageErrorStats s;
    s.pixels = v.size();
    if (v.empty()) return s;
    double sum = 0;
    for (float x : v) sum += x;
    s.mean = sum / double(v.size());
    std::sort(v.begin(), v.end());
    const auto q = [&](double f) { return double(v[size_t(std::lround(f * double(v.size() - 1)))]); };
    s.p95 = q(0.95);
    s.p99 = q(0.99);
    s.max = v.back();
    return s;
}

std::vector<float> delta_e_map(const RenderResult& a, const RenderResult& b, double exposure_stops) {
    PLATEAU_CHECK(a.xyz.size() == b.xyz.size());
    const double g = std::exp2(exposure_stops);
    const colour::XYZ white = colour::linear_sRGB_to_XYZ({1, 1, 1});
    std::vector<float> out(a.xyz.size() / 3);
    for (size_t p = 0; p < out.size(); ++p) {
        const colour::XYZ xa(a.xyz[3 * p] * g, a.xyz[3 * p + 1] * g, a.xyz[3 * p + 2] * g);
        const colour::XYZ xb(b.xyz[3 * p] * g, b.xyz[3 * p + 1] * g, b.xyz[3 * p + 2] * g);
        out[p] = float(colour::delta_E_CIE2000(colour::XYZ_to_Lab(xa, white), colour::XYZ_to_Lab(xb, white)));
    }
    return out;
}

std::vector<std::uint8_t> heat_map_rgb(const std::vector<float>& dE, double max_dE) {
    // Control points of a perceptually ordered dark-to-bright ramp (approximating matplotlib's
    // "inferno"): black, purple, red-orange, yellow, pale yellow.
    static const double stops[5][3] = {
        {0, 0, 0.02}, {0.34, 0.06, 0.43}, {0.85, 0.27, 0.17}, {0.99, 0.71, 0.09}, {0.99, 1.0, 0.64}};
    std::vector<std::uint8_t> out(dE.size() * 3);
    for (size_t i = 0; i < dE.size(); ++i) {
        const double t = std::clamp(double(dE[i]) / max_dE, 0.0, 1.0) * 4.0;
        const int k = std::min(3, int(t));
        const double f = t - k;
        for (int c = 0; c < 3; ++c)
            out[3 * i + c] = std::uint8_t(std::lround(255.0 * ((1 - f) * stops[k][c] + f * stops[k + 1][c])));
    }
    return out;
}

namespace {
ImageStudyEntry timed(const SceneSettings& s, const BuiltScene& b, const std::string& spec, int repeats,
                      RenderResult& last, const RenderFunction& render) {
    ImageStudyEntry e;
    std::string why;
    const auto scheme = make_scene_scheme(s, b, spec, &why);
    e.scheme = why.empty() ? scheme->name() : spec + "=" + scheme->name();
    RenderSettings rs = s.render;
    rs.progress = false;
    rs.aovs.clear();
    rs.spectral = false;
    for (int r = 0; r < repeats; ++r) {
        last = render ? render(s.camera, b.scene(), *scheme, rs) : render_image(s.camera, b.scene(), *scheme, rs);
        e.times_s.push_back(last.timings.render_s);
    }
    e.nodes = last.nodes;
    std::vector<double> t = e.times_s;
    std::sort(t.begin(), t.end());
    e.median_time_s = t[t.size() / 2];
    return e;
}
}  // namespace

ImageStudy run_image_study(const SceneSettings& s, const BuiltScene& b, const std::vector<std::string>& schemes,
                           int repeats, const RenderFunction& render) {
    if (repeats < 1) throw Error("--repeats must be >= 1");
    ImageStudy st;
    st.scene = s.source;
    st.width = s.camera.width;
    st.height = s.camera.height;
    st.exposure_stops = s.output.exposure_auto ? 0.0 : s.output.exposure_stops;
    RenderResult ref;
    st.reference = timed(s, b, "full", repeats, ref, render);
    st.reference.dE00 = image_error_stats(std::vector<float>(ref.xyz.size() / 3, 0.0f));
    for (const auto& spec : schemes) {
        RenderResult r;
        ImageStudyEntry e = timed(s, b, spec, repeats, r, render);
        e.dE00_map = delta_e_map(ref, r, st.exposure_stops);
        e.dE00 = image_error_stats(e.dE00_map);
        st.entries.push_back(std::move(e));
    }
    return st;
}

}  // namespace plateau::render
