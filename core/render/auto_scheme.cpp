#include "render/auto_scheme.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include "common/error.h"
#include "common/parse.h"
#include "render/ray_tracer.h"
#include "spectral/designed.h"
#include "spectral/designer.h"

namespace plateau::render {

namespace {
constexpr double kCoverage = 0.99;

std::string fmt(const char* f, double v) {
    char b[64];
    std::snprintf(b, sizeof b, f, v);
    return b;
}
}  // namespace

bool is_auto_scheme(std::string_view spec) { return spec.starts_with("auto:") || spec == "auto"; }

double parse_auto_tolerance(std::string_view spec, std::string_view what) {
    if (!spec.starts_with("auto:"))
        throw Error(std::string(what) + ": '" + std::string(spec) + "': expected auto:TOL (a dE00 bound, e.g. auto:1)");
    const double tol = parse_double(spec.substr(5), std::string(what) + " (auto:TOL)");
    if (!(tol >= 0.01 && tol <= 50))
        throw Error(std::string(what) + ": '" + std::string(spec) + "': TOL must be in [0.01, 50] dE00");
    return tol;
}

SceneFilmRange probe_film_range(const CameraSettings& camera, const FilmScene& scene, double field_min_nm,
                                double field_max_nm, int probe_width) {
    SceneFilmRange r;
    CameraSettings c = camera;
    c.width = std::max(8, probe_width);
    c.height = std::max(8, static_cast<int>(std::lround(double(c.width) * camera.height / camera.width)));
    r.probe_width = c.width;
    r.probe_height = c.height;
    const PinholeCamera cam(c);
    // Per row: (angle, thickness) of every film hit; rows joined in order (deterministic).
    std::vector<std::vector<std::pair<double, double>>> rows(static_cast<size_t>(c.height));
    tbb::parallel_for(0, c.height, [&](int y) {
        std::vector<SurfaceHit> hits;
        auto& out = rows[static_cast<size_t>(y)];
        for (int x = 0; x < c.width; ++x) {
            const Imath::V3d d = cam.direction(x + 0.5, y + 0.5);
            scene.tracer->all_hits(cam.origin(), d, 1e-9, std::numeric_limits<double>::infinity(), hits);
            for (const auto& h : hits) {
                const double cos_i = std::min(1.0, std::abs(d.dot(h.normal)));
                out.push_back({std::acos(cos_i) * 180.0 / std::numbers::pi, scene.thickness_nm(h.film, h.position)});
            }
        }
    });
    std::vector<double> angles;
    r.probe_min_nm = std::numeric_limits<double>::infinity();
    r.probe_max_nm = 0;
    for (const auto& row : rows)
        for (const auto& [a, t] : row) {
            angles.push_back(a);
            r.probe_min_nm = std::min(r.probe_min_nm, t);
            r.probe_max_nm = std::max(r.probe_max_nm, t);
        }
    r.hits = static_cast<long>(angles.size());
    r.field_min_nm = field_min_nm;
    r.field_max_nm = field_max_nm;
    if (angles.empty()) {
        // Nothing in view: the field's bounds at normal incidence (any scheme renders nothing).
        r.probe_min_nm = r.probe_max_nm = 0;
        r.thickness_min_nm = field_min_nm;
        r.thickness_max_nm = field_max_nm;
        return r;
    }
    std::sort(angles.begin(), angles.end());
    const size_t rank = static_cast<size_t>(std::ceil(kCoverage * static_cast<double>(angles.size())));
    r.angle_max_deg = std::min(89.0, angles[std::clamp<size_t>(rank, 1, angles.size()) - 1]);
    r.angle_largest_deg = angles.back();
    r.share_beyond = static_cast<double>(angles.end() - std::upper_bound(angles.begin(), angles.end(), r.angle_max_deg)) /
                     static_cast<double>(angles.size());
    const double span = r.probe_max_nm - r.probe_min_nm;
    r.thickness_min_nm = std::max(field_min_nm, r.probe_min_nm - 0.02 * span);
    r.thickness_max_nm = std::min(field_max_nm, r.probe_max_nm + 0.02 * span);
    if (!(r.thickness_max_nm > r.thickness_min_nm)) r.thickness_max_nm = r.thickness_min_nm + 1;
    return r;
}

AutoChoice choose_scheme_for_range(const SceneFilmRange& range, double tol, const spectral::SchemeOptions& options) {
    // Candidates by node count; at equal N: designed, wavenumber, uniform, gauss.
    struct Candidate {
        size_t nodes;
        int order;
        std::string spec;
    };
    std::vector<Candidate> cands;
    for (const auto& name : spectral::shipped_designed_sets()) {
        const auto set = spectral::load_designed_set(name, "render.scheme");
        if (colour::Illuminant::parse(set.illuminant).name() != options.illuminant.name() ||
            colour::parse_observer(set.observer) != options.observer)
            continue;  // a refit costs seconds; the fixed families cover other settings
        cands.push_back({set.nodes_nm.size(), 0, "designed:" + name});
    }
    for (int n : {4, 5, 6, 8, 10, 12, 14, 16, 20, 24, 28, 32, 40, 48, 56, 64, 80, 96, 128, 160, 200, 256}) {
        cands.push_back({size_t(n), 1, "wavenumber" + std::to_string(n)});
        cands.push_back({size_t(n), 2, "uniform" + std::to_string(n)});
        cands.push_back({size_t(n), 3, "gauss" + std::to_string(n)});
    }
    std::stable_sort(cands.begin(), cands.end(),
                     [](const Candidate& a, const Candidate& b) { return std::tie(a.nodes, a.order) < std::tie(b.nodes, b.order); });
    cands.push_back({401, 4, "full"});

    spectral::DesignSpec grid_spec;
    grid_spec.thickness_min_nm = range.thickness_min_nm;
    grid_spec.thickness_max_nm = range.thickness_max_nm;
    grid_spec.angle_min_deg = 0;
    grid_spec.angle_max_deg = range.angle_max_deg;
    grid_spec.angle_step_deg = 5;
    grid_spec.thickness_step_nm = 2.5;
    grid_spec.options = options;
    const spectral::DesignGrid grid(grid_spec, false);

    AutoChoice out;
    for (const auto& c : cands) {
        ++out.candidates_tried;
        if (c.spec == "full") {
            out.spec = "full";
            out.nodes = 401;
            out.max_dE00 = 0;
            break;
        }
        const auto scheme = spectral::make_scheme(c.spec, options, "render.scheme");
        const spectral::DesignStats st = grid.evaluate(*scheme);
        const double e = std::max(st.max_R, st.max_T);
        if (e <= tol) {
            out.spec = c.spec;
            out.nodes = c.nodes;
            out.max_dE00 = e;
            break;
        }
        out.rejected.push_back({c.spec, e});
    }
    // The explanation: the range, the choice, the nearest cheaper candidates.
    std::string why = "auto:" + format_shortest(tol) + " chose " + out.spec + " (" + std::to_string(out.nodes) +
                      " nodes): max dE00 " + fmt("%.3g", out.max_dE00) + " <= " + format_shortest(tol) +
                      " against the 1 nm reference over films " + fmt("%.0f", range.thickness_min_nm) + "-" +
                      fmt("%.0f", range.thickness_max_nm) + " nm at 0-" + fmt("%.1f", range.angle_max_deg) +
                      " deg (" + std::to_string(grid.size()) + " checks)";
    why += "; the range: a " + std::to_string(range.probe_width) + "x" + std::to_string(range.probe_height) +
           " probe met " + std::to_string(range.hits) + " film hits, " + fmt("%.0f", range.probe_min_nm) + "-" +
           fmt("%.0f", range.probe_max_nm) + " nm (thickness field bounds " + fmt("%.0f", range.field_min_nm) + "-" +
           fmt("%.0f", range.field_max_nm) + " nm), 99 % of them at most " + fmt("%.1f", range.angle_max_deg) +
           " deg (" + fmt("%.2g", 100 * range.share_beyond) + " % beyond, up to " +
           fmt("%.1f", range.angle_largest_deg) + " deg)";
    if (!out.rejected.empty()) {
        why += "; cheaper candidates fail:";
        const size_t from = out.rejected.size() > 4 ? out.rejected.size() - 4 : 0;
        for (size_t i = from; i < out.rejected.size(); ++i)
            why += " " + out.rejected[i].first + " " + fmt("%.3g", out.rejected[i].second) +
                   (i + 1 < out.rejected.size() ? "," : "");
    }
    out.explanation = why;
    return out;
}

}  // namespace plateau::render
