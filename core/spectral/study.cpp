#include "spectral/study.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <numbers>

#include "colour/delta_e.h"
#include "common/error.h"
#include "common/parse.h"
#include "common/random.h"

namespace plateau::spectral {

using colour::XYZ;

const std::vector<Band>& study_bands() {
    static const std::vector<Band> b = {
        {"0-300", 0, 300}, {"300-1000", 300, 1000}, {"1000-2000", 1000, 2000}, {"2000-5000", 2000, 5000.000001}};
    return b;
}

const std::vector<double>& threshold_levels() {
    static const std::vector<double> v = {0.5, 1, 2, 5, 10};
    return v;
}

namespace {

double cos_deg(double a) { return std::max(0.0, std::sin((90.0 - a) * std::numbers::pi / 180.0)); }

std::uint64_t mix(std::uint64_t x) { return splitmix64(x); }

/// The thicknesses of the films of grid point `index` (the first is d).
void stack_thicknesses(const StudyConfig& c, size_t index, double d, std::vector<double>& out) {
    out.assign(1, d);
    std::uint64_t s = mix(c.stack_seed ^ mix(index));
    for (int f = 1; f < c.stack; ++f) {
        s = mix(s);
        const double u = static_cast<double>(s >> 11) * 0x1.0p-53;
        out.push_back(c.stack_min_nm + (c.stack_max_nm - c.stack_min_nm) * u);
    }
}

/// The accumulator of the study: lit by the scheme's white, in the study's polarisation mode.
std::unique_ptr<FilmStack> study_stack(const Scheme& scheme, const StudyConfig& c) {
    StackSettings st;
    st.polarisation = c.polarisation;
    return scheme.film_stack(st);
}

/// Evaluates one grid point through the stack of films.
FilmColour evaluate(FilmStack& stack, const std::vector<double>& films, double ci, std::uint64_t stream) {
    stack.begin(stream);
    for (double d : films) stack.add_film(d, ci);
    return stack.finish();
}

struct Grid {
    std::vector<double> d, ci, angle;
    std::vector<std::vector<double>> films;
};

Grid make_grid(const StudyConfig& c) {
    Grid g;
    for (double a : c.angles_deg)
        for (double d : c.thicknesses_nm) {
            g.d.push_back(d);
            g.angle.push_back(a);
            g.ci.push_back(cos_deg(a));
            std::vector<double> f;
            stack_thicknesses(c, g.films.size() % c.thicknesses_nm.size(), d, f);
            g.films.push_back(std::move(f));
        }
    return g;
}

std::vector<StudyPoint> evaluate_all(const Scheme& s, const StudyConfig& c, const Grid& g) {
    std::vector<StudyPoint> pts(g.d.size());
    const auto prototype = study_stack(s, c);
    tbb::enumerable_thread_specific<std::unique_ptr<FilmStack>> stacks([&] { return prototype->clone(); });
    tbb::parallel_for(size_t(0), g.d.size(), [&](size_t i) {
        pts[i].thickness_nm = g.d[i];
        pts[i].angle_deg = g.angle[i];
        if (c.parts > 1 && int(i % size_t(c.parts)) != c.part) return;
        const FilmColour f = evaluate(*stacks.local(), g.films[i], g.ci[i], mix(i) ^ c.options.seed);
        pts[i].R = f.R;
        pts[i].T = f.T;
    });
    if (c.combine) c.combine(pts);
    return pts;
}

SchemeSummary summarise(const std::vector<StudyPoint>& pts, bool reflected) {
    SchemeSummary S;
    std::vector<double> all, alld;
    std::map<std::string, std::pair<std::vector<double>, std::vector<double>>> bands;
    std::map<double, std::pair<std::vector<double>, std::vector<double>>> angles;
    for (const auto& p : pts) {
        const double e = reflected ? p.dE00_R : p.dE00_T;
        all.push_back(e);
        alld.push_back(p.thickness_nm);
        std::string band = ">5000";
        for (const auto& b : study_bands())
            if (p.thickness_nm >= b.lo_nm && p.thickness_nm < b.hi_nm) band = b.name;
        bands[band].first.push_back(e);
        bands[band].second.push_back(p.thickness_nm);
        angles[p.angle_deg].first.push_back(e);
        angles[p.angle_deg].second.push_back(p.thickness_nm);
    }
    S.all = delta_e_stats(all, alld);
    for (auto& [k, v] : bands) S.bands[k] = delta_e_stats(v.first, v.second);
    for (auto& [k, v] : angles) S.angles[k] = delta_e_stats(v.first, v.second);
    return S;
}

}  // namespace

StudyResult run_sampling_study(const StudyConfig& c) {
    PLATEAU_CHECK(c.stack >= 1 && !c.thicknesses_nm.empty() && !c.angles_deg.empty());
    StudyResult res;
    res.config = c;
    const colour::Colorimeter ref(c.options.observer, c.options.illuminant);
    res.white = ref.white();
    res.method = ref.method();
    SchemeOptions plain = c.options;
    plain.incoherent_above_nm = -1;
    const auto full = make_scheme("full", plain);
    const Grid g = make_grid(c);
    res.reference = evaluate_all(*full, c, g);
    std::vector<colour::Lab> lab_R(g.d.size()), lab_T(g.d.size());
    for (size_t i = 0; i < g.d.size(); ++i) {
        lab_R[i] = colour::XYZ_to_Lab(res.reference[i].R, res.white);
        lab_T[i] = colour::XYZ_to_Lab(res.reference[i].T, res.white);
    }
    // full tracked against full averaged.
    {
        StudyConfig other = c;
        other.polarisation = c.polarisation == Polarisation::Averaged ? Polarisation::Tracked : Polarisation::Averaged;
        auto pts = evaluate_all(*full, other, g);
        for (size_t i = 0; i < pts.size(); ++i) {
            pts[i].dE00_R = colour::delta_E_CIE2000(lab_R[i], colour::XYZ_to_Lab(pts[i].R, res.white));
            pts[i].dE00_T = colour::delta_E_CIE2000(lab_T[i], colour::XYZ_to_Lab(pts[i].T, res.white));
        }
        res.polarisation_difference = summarise(pts, true);
    }

    for (const auto& spec : c.schemes) {
        const auto scheme = make_scheme(spec, c.options);
        SchemeResult r;
        r.name = scheme->name();
        r.family = scheme->family();
        r.node_count = scheme->node_count();
        r.points = evaluate_all(*scheme, c, g);
        for (size_t i = 0; i < g.d.size(); ++i) {
            r.points[i].dE00_R = colour::delta_E_CIE2000(lab_R[i], colour::XYZ_to_Lab(r.points[i].R, res.white));
            r.points[i].dE00_T = colour::delta_E_CIE2000(lab_T[i], colour::XYZ_to_Lab(r.points[i].T, res.white));
        }
        r.dE00_R = summarise(r.points, true);
        r.dE00_T = summarise(r.points, false);
        for (const auto& p : r.points) {
            Thresholds& t = r.thresholds[p.angle_deg];
            for (double level : threshold_levels())
                if (p.dE00_R >= level) {
                    if (!t.first_above_nm.count(level)) t.first_above_nm[level] = p.thickness_nm;
                    t.last_above_nm[level] = p.thickness_nm;
                }
        }
        r.tolerance = scheme->dE00_bound().value_or(-1.0);
        {
            double sum = 0;
            for (size_t i = 0; i < g.d.size(); ++i)
                for (double d : g.films[i]) sum += scheme->nodes_for(d, g.ci[i]);
            r.nodes_per_evaluation = sum / static_cast<double>(g.d.size() * static_cast<size_t>(c.stack));
        }
        // Timing: the same evaluations, one thread, median of the repeats. At least ~20 ms of
        // work per repeat (the grid is cycled when it is small).
        if (!c.measure_time) {
            res.schemes.push_back(std::move(r));
            continue;
        }
        const size_t n = g.d.size();
        double sink = 0;
        const auto stack = study_stack(*scheme, c);
        const auto timed = [&](size_t passes) {
            const auto t0 = std::chrono::steady_clock::now();
            for (size_t p = 0; p < passes; ++p)
                for (size_t i = 0; i < n; ++i) sink += evaluate(*stack, g.films[i], g.ci[i], mix(i)).R.y;
            return std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count();
        };
        const double warm = timed(1);  // warm-up pass, also sizes the repeats
        const size_t passes = warm < 2e7 ? static_cast<size_t>(std::ceil(2e7 / std::max(warm, 1.0))) : 1;
        for (int rep = 0; rep < std::max(1, c.timing_repeats); ++rep)
            r.time_ns_repeats.push_back(timed(passes) / static_cast<double>(n * passes));
        std::vector<double> t = r.time_ns_repeats;
        std::sort(t.begin(), t.end());
        r.time_ns_per_evaluation = t[t.size() / 2];
        if (sink == 12345.678) std::puts("");  // keep the timed work observable
        res.schemes.push_back(std::move(r));
    }
    return res;
}

std::string study_csv(const StudyResult& res) {
    std::string out = "scheme,family,thickness_nm,angle_deg,X_R,Y_R,Z_R,X_T,Y_T,Z_T,dE00_R,dE00_T\n";
    char buf[512];
    for (const auto& s : res.schemes) {
        const bool quote = s.name.find(',') != std::string::npos;
        const std::string name = quote ? "\"" + s.name + "\"" : s.name;
        const char* fam = s.family == Family::SpectralPath ? "spectral-path" : "per-film";
        for (const auto& p : s.points) {
            std::snprintf(buf, sizeof buf, "%s,%s,%.10g,%.10g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.8g,%.8g\n",
                          name.c_str(), fam, p.thickness_nm, p.angle_deg, p.R.x, p.R.y, p.R.z, p.T.x, p.T.y, p.T.z,
                          p.dE00_R, p.dE00_T);
            out += buf;
        }
    }
    return out;
}

namespace {
nlohmann::json stats_json(const DeltaEStats& s) {
    return {{"count", s.count}, {"mean", s.mean}, {"p95", s.p95}, {"max", s.max}, {"max_at_nm", s.max_at}};
}
nlohmann::json summary_json(const SchemeSummary& S) {
    nlohmann::json j;
    j["all"] = stats_json(S.all);
    for (const auto& [k, v] : S.bands) j["bands"][k] = stats_json(v);
    for (const auto& [k, v] : S.angles) j["angles"][format_shortest(k)] = stats_json(v);
    return j;
}
}  // namespace

std::string study_json(const StudyResult& res) {
    const StudyConfig& c = res.config;
    nlohmann::json j;
    j["study"] = "sampling";
    j["reference"] = "full";
    j["method"] = res.method;
    j["white"] = {res.white.x, res.white.y, res.white.z};
    j["options"] = {{"illuminant", c.options.illuminant.name()},
                    {"observer", colour::to_string(c.options.observer)},
                    {"ior", c.options.ior.to_string()},
                    {"incoherent_above_nm", c.options.incoherent_above_nm},
                    {"seed", c.options.seed}};
    j["grid"] = {
        {"thickness_nm",
         {{"first", c.thicknesses_nm.front()}, {"last", c.thicknesses_nm.back()}, {"count", c.thicknesses_nm.size()}}},
        {"angles_deg", c.angles_deg}};
    j["stack"] = {
        {"films", c.stack}, {"other_films_thickness_nm", {c.stack_min_nm, c.stack_max_nm}}, {"seed", c.stack_seed}};
    j["polarisation"] = to_string(c.polarisation);
    j["timing"] = {
        {"repeats", c.timing_repeats}, {"statistic", "median"}, {"unit", "ns per evaluation"}, {"threads", 1}};
    j["polarisation_difference"] = {{"what", "dE00 of full with polarisation tracked vs averaged (reflected)"},
                                    {"dE00_R", summary_json(res.polarisation_difference)}};
    for (const auto& s : res.schemes) {
        nlohmann::json e;
        e["name"] = s.name;
        e["family"] = s.family == Family::SpectralPath ? "spectral-path" : "per-film";
        e["node_count"] = s.node_count;
        e["nodes_per_evaluation"] = s.nodes_per_evaluation;
        e["time_ns_per_evaluation"] = s.time_ns_per_evaluation;
        e["time_ns_repeats"] = s.time_ns_repeats;
        e["dE00_R"] = summary_json(s.dE00_R);
        e["dE00_T"] = summary_json(s.dE00_T);
        for (const auto& [angle, t] : s.thresholds) {
            nlohmann::json tj = {{"first_above_nm", nlohmann::json::object()},
                                 {"last_above_nm", nlohmann::json::object()}};
            for (const auto& [lvl, d] : t.first_above_nm) tj["first_above_nm"][format_shortest(lvl)] = d;
            for (const auto& [lvl, d] : t.last_above_nm) tj["last_above_nm"][format_shortest(lvl)] = d;
            e["thresholds"][format_shortest(angle)] = tj;
        }
        if (s.tolerance >= 0) {
            // The bound is per film; through a stack the films are composited in RGB.
            e["tolerance"] = s.tolerance;
            e["bound_applies"] = c.stack == 1;
            if (c.stack == 1) e["bound_holds"] = s.dE00_R.all.max <= s.tolerance && s.dE00_T.all.max <= s.tolerance;
        }
        j["schemes"].push_back(e);
    }
    return j.dump(2) + "\n";
}

}  // namespace plateau::spectral
