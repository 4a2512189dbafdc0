#include "render/image_study.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "colour/colorimetry.h"
#include "colour/delta_e.h"
#include "common/error.h"
#include "common/json_reader.h"
#include "common/parse.h"
#include "render/output.h"

namespace plateau::render {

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

std::vector<float> display_delta_e_map(const RenderResult& a, const RenderResult& b, const io::ImageLook& look,
                                       const std::string& ocio_view) {
    PLATEAU_CHECK(a.xyz.size() == b.xyz.size());
    std::vector<float> da = render_rgb(a, io::kLinearRec709), db = render_rgb(b, io::kLinearRec709);
    io::ocio_display_image(da, look, ocio_view);
    io::ocio_display_image(db, look, ocio_view);
    const auto decode = [](float v) {
        const double c = std::clamp(double(v), 0.0, 1.0);
        return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
    };
    const colour::XYZ white = colour::linear_sRGB_to_XYZ({1, 1, 1});
    std::vector<float> out(a.xyz.size() / 3);
    for (size_t p = 0; p < out.size(); ++p) {
        const colour::XYZ xa =
            colour::linear_sRGB_to_XYZ({decode(da[3 * p]), decode(da[3 * p + 1]), decode(da[3 * p + 2])});
        const colour::XYZ xb =
            colour::linear_sRGB_to_XYZ({decode(db[3 * p]), decode(db[3 * p + 1]), decode(db[3 * p + 2])});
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

std::vector<std::string> parse_shortcut_list(std::string_view text, std::string_view what) {
    std::vector<std::string> all;
    for (const auto& sh : shortcut_table()) all.emplace_back(sh.name);
    if (text == "all") return all;
    if (text == "none" || text.empty()) return {};
    std::vector<std::string> out;
    for (const auto& item : split_list(text, what)) {
        if (std::find(all.begin(), all.end(), item) == all.end()) {
            std::string known;
            for (const auto& n : all) known += (known.empty() ? "" : ", ") + n;
            const auto [best, bd] = nearest_name(item, all);
            throw Error(std::string(what) + ": '" + item + "': unknown shortcut" +
                        (bd <= 3 ? " (did you mean '" + best + "'?)" : "") + "; known: " + known + ", or all, none");
        }
        if (std::find(out.begin(), out.end(), item) == out.end()) out.push_back(item);
    }
    return out;
}

namespace {

/// `repeats` renders of the scene with `spec` and `shortcuts`; the last image and the median time.
ImageStudyEntry timed(const SceneSettings& s, const BuiltScene& b, const spectral::Scheme& scheme, int repeats,
                      const Shortcuts& shortcuts, RenderResult& last, const RenderFunction& render) {
    ImageStudyEntry e;
    e.scheme = scheme.name();
    RenderSettings rs = s.render;
    rs.progress = false;
    rs.aovs.clear();
    rs.spectral = false;
    rs.shortcuts = shortcuts;
    for (int r = 0; r < repeats; ++r) {
        last = render ? render(s.camera, b.scene(), scheme, rs) : render_image(s.camera, b.scene(), scheme, rs);
        e.times_s.push_back(last.timings.render_s);
    }
    e.nodes = last.nodes;
    std::vector<double> t = e.times_s;
    std::sort(t.begin(), t.end());
    e.median_time_s = t[t.size() / 2];
    return e;
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

/// Each shortcut of `names` switched off alone, against the render `with` (the scene's shortcuts).
/// The renders with and without it alternate, so that both see the same machine.
void study_shortcuts(const SceneSettings& s, const BuiltScene& b, const spectral::Scheme& scheme, int repeats,
                     const RenderResult& with, const std::vector<std::string>& names, double exposure,
                     const RenderFunction& render, std::vector<ShortcutStudyEntry>& out) {
    for (const auto& name : names) {
        const auto it = std::find_if(shortcut_table().begin(), shortcut_table().end(),
                                     [&](const ShortcutInfo& sh) { return name == sh.name; });
        PLATEAU_CHECK(it != shortcut_table().end());
        Shortcuts without = s.render.shortcuts;
        without.*it->flag = false;
        RenderResult r, again;
        std::vector<double> t_with, t_without;
        for (int k = 0; k < repeats; ++k) {
            t_with.push_back(timed(s, b, scheme, 1, s.render.shortcuts, again, render).median_time_s);
            t_without.push_back(timed(s, b, scheme, 1, without, r, render).median_time_s);
        }
        ShortcutStudyEntry e;
        e.scheme = scheme.name();
        e.shortcut = name;
        e.time_with_s = median(t_with);
        e.time_without_s = median(t_without);
        e.dE00 = delta_e_stats(delta_e_map(r, with, exposure));
        for (size_t p = 0; p < with.xyz.size() / 3; ++p) {
            bool differs = false;
            for (int c = 0; c < 3; ++c)
                differs = differs || std::memcmp(&with.xyz[3 * p + c], &r.xyz[3 * p + c], 4) != 0;
            e.pixels_changed += differs;
            e.max_abs_dY = std::max(e.max_abs_dY, std::abs(double(with.xyz[3 * p + 1]) - double(r.xyz[3 * p + 1])));
        }
        e.terminated_rays = with.timings.terminated_early;
        out.push_back(std::move(e));
    }
}

}  // namespace

ImageStudy run_image_study(const SceneSettings& s, const BuiltScene& b, const std::vector<std::string>& schemes,
                           int repeats, const RenderFunction& render, const std::vector<std::string>& shortcuts) {
    if (repeats < 1) throw Error("--repeats must be >= 1");
    ImageStudy st;
    st.scene = s.source;
    st.width = s.camera.width;
    st.height = s.camera.height;
    st.exposure_stops = s.output.exposure_auto ? 0.0 : s.output.exposure_stops;
    RenderResult ref;
    const auto full = make_scene_scheme(s, "full");
    st.reference = timed(s, b, *full, repeats, s.render.shortcuts, ref, render);
    st.reference.dE00 = delta_e_stats(std::vector<float>(ref.xyz.size() / 3, 0.0f));
    study_shortcuts(s, b, *full, repeats, ref, shortcuts, st.exposure_stops, render, st.shortcuts);
    for (const auto& spec : schemes) {
        RenderResult r;
        std::string why;
        const auto scheme = make_scene_scheme(s, b, spec, &why);  // auto:TOL chooses from the built scene
        ImageStudyEntry e = timed(s, b, *scheme, repeats, s.render.shortcuts, r, render);
        if (!why.empty()) e.scheme = spec + "=" + scheme->name();
        e.dE00_map = delta_e_map(ref, r, st.exposure_stops);
        e.dE00 = delta_e_stats(e.dE00_map);
        study_shortcuts(s, b, *scheme, repeats, r, shortcuts, st.exposure_stops, render, st.shortcuts);
        st.entries.push_back(std::move(e));
    }
    return st;
}

}  // namespace plateau::render
