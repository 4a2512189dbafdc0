#include "spectral/design_study.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <span>

#include "common/error.h"
#include "common/parse.h"
#include "common/statistics.h"
#include "spectral/study.h"

namespace plateau::spectral {

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::string fmt(const char* f, double v) {
    char b[64];
    std::snprintf(b, sizeof b, f, v);
    return b;
}

/// The N sequence of the fixed-family scan: every N to 64, every 2nd to 128, every 4th beyond.
int next_n(int n) { return n < 64 ? n + 1 : n < 128 ? n + 2 : n + 4; }

}  // namespace

// ---- the minimal-N curve ------------------------------------------------------------------

CurveResult run_design_curve(const CurveConfig& c, const DesignProgress& progress, const CurveRangeDone& range_done) {
    const auto t0 = std::chrono::steady_clock::now();
    CurveResult res;
    res.config = c;
    std::vector<double> targets = c.targets;
    std::sort(targets.begin(), targets.end(), std::greater<>());
    SchemeOptions options = c.base.options;
    options.incoherent_above_nm = -1;
    std::vector<double> ranges = c.ranges_nm;
    std::sort(ranges.begin(), ranges.end());
    std::map<double, int> designed_at_previous_range;  // target → N found at the last range
    for (double D : ranges) {
        DesignSpec spec = c.base;
        spec.thickness_min_nm = 0;
        spec.thickness_max_nm = D;
        spec.nodes = 8;
        validate(spec);
        const DesignGrid held(spec, true);
        if (progress)
            progress("range 0-" + format_shortest(D) + " nm: " + std::to_string(held.size()) + " held-out points");
        // Fixed families.
        std::map<double, int> best_fixed;  // target → smallest N over the families
        for (const auto& fam : c.families) {
            std::map<double, CurvePoint> found;
            std::map<int, double> tried;
            const auto max_at = [&](int n) {
                if (auto it = tried.find(n); it != tried.end()) return it->second;
                const auto scheme = make_scheme(fam + std::to_string(n), options);
                return tried[n] = held.evaluate(*scheme).max_R;
            };
            int prev = 0;
            for (int n = 3; n <= c.max_fixed_nodes && found.size() < targets.size(); prev = n, n = next_n(n)) {
                const double e = max_at(n);
                for (double t : targets) {
                    if (found.count(t) || !(e <= t)) continue;
                    int hit = n;
                    for (int m = prev + 1; m < n && prev > 0; ++m)  // the skipped N below the hit
                        if (max_at(m) <= t) {
                            hit = m;
                            break;
                        }
                    found[t] = {D, t, fam, hit, max_at(hit)};
                }
            }
            for (double t : targets) {
                CurvePoint p = found.count(t) ? found[t] : CurvePoint{D, t, fam, -1, max_at(prev)};
                if (p.nodes > 0 && (!best_fixed.count(t) || p.nodes < best_fixed[t])) best_fixed[t] = p.nodes;
                if (progress)
                    progress("  " + fam + ": dE00 <= " + format_shortest(t) + " from N = " +
                             (p.nodes > 0 ? std::to_string(p.nodes) : "(none to " + std::to_string(prev) + ")") +
                             " (max " + fmt("%.3g", p.max_dE00) + ")");
                res.points.push_back(p);
            }
        }
        // The designer, by bisection on N (cached across targets).
        struct Tried {
            double held = 0, design = 0;
            bool complete = false;
        };
        std::map<int, Tried> cache;
        const auto reached = [&](int n, double t) {
            if (auto it = cache.find(n); it != cache.end()) {
                if (it->second.held <= t) return true;
                if (it->second.complete) return false;
            }
            DesignSpec s = spec;
            s.nodes = n;
            s.min_spacing_nm = std::min(c.base.min_spacing_nm, 200.0 / n);
            s.target_dE00 = 0.95 * t;  // stop early once clearly under (the held-out grid judges)
            const auto ts = std::chrono::steady_clock::now();
            const DesignResult r = design_nodes(s);
            const bool complete = !(r.design_grid.objective <= s.target_dE00);
            cache[n] = {r.held_out.max_R, r.design_grid.objective, complete};
            res.designs.push_back({D, n, r.design_grid.max_R, r.held_out.max_R, seconds_since(ts), r.start});
            if (progress)
                progress("  designed " + std::to_string(n) + " nodes: held-out max " + fmt("%.4g", r.held_out.max_R) +
                         " (design grid " + fmt("%.4g", r.design_grid.max_R) + ", " + fmt("%.0f s", seconds_since(ts)) +
                         ")");
            return r.held_out.max_R <= t;
        };
        // The smallest N is non-decreasing as the target shrinks and as the range grows: the
        // search for (D, t) starts at the larger of the N found for the previous (larger) target
        // at this D and for t at the previous (smaller) D, grows by 30 % until the held-out grid
        // holds the target (at most the best fixed family's N, or the limit), then bisects.
        int lo = 3;
        for (double t : targets) {
            if (auto it = designed_at_previous_range.find(t); it != designed_at_previous_range.end())
                lo = std::max(lo, it->second);
            const int cap = best_fixed.count(t) ? std::max(lo, best_fixed[t]) : c.max_designed_nodes;
            int hi = lo, below = lo - 1;
            bool ok = reached(hi, t);
            while (!ok && hi < cap) {
                below = hi;
                hi = std::min(cap, std::max(hi + 1, static_cast<int>(std::ceil(hi * 1.3))));
                ok = reached(hi, t);
            }
            CurvePoint p{D, t, "designed", -1, cache.count(hi) ? cache[hi].held : 0};
            if (ok) {
                int a = below + 1;
                while (a < hi) {
                    const int mid = (a + hi) / 2;
                    if (reached(mid, t))
                        hi = mid;
                    else
                        a = mid + 1;
                }
                p.nodes = hi;
                p.max_dE00 = cache[hi].held;
                lo = hi;
                designed_at_previous_range[t] = hi;
            }
            if (progress)
                progress("  designed: dE00 <= " + format_shortest(t) + " from N = " +
                         (p.nodes > 0 ? std::to_string(p.nodes) : "(none)") + " (max " + fmt("%.3g", p.max_dE00) + ")");
            res.points.push_back(p);
        }
        res.seconds = seconds_since(t0);
        if (range_done) range_done(res);
    }
    res.seconds = seconds_since(t0);
    return res;
}

std::string curve_json(const CurveResult& r) {
    nlohmann::ordered_json j;
    const DesignSpec& b = r.config.base;
    j["study"] = "minimal-N curve";
    j["criterion"] = "smallest N whose max dE00 (reflected, CIEDE2000 against full) on the held-out grid is <= target";
    j["settings"] = {{"illuminant", b.options.illuminant.name()},
                     {"observer", colour::to_string(b.options.observer)},
                     {"ior", b.options.ior.to_string()},
                     {"polarisation", "averaged"},
                     {"angles_deg", {b.angle_min_deg, b.angle_max_deg}},
                     {"angle_step_deg", b.angle_step_deg},
                     {"thickness_step_nm", b.thickness_step_nm},
                     {"starts", b.starts},
                     {"seed", b.seed}};
    j["targets"] = r.config.targets;
    j["ranges_nm"] = r.config.ranges_nm;
    for (const auto& p : r.points)
        j["points"].push_back({{"range_nm", p.range_nm},
                               {"target", p.target},
                               {"method", p.method},
                               {"nodes", p.nodes},
                               {"max_dE00", p.max_dE00}});
    for (const auto& d : r.designs)
        j["designs"].push_back({{"range_nm", d.range_nm},
                                {"nodes", d.nodes},
                                {"design_grid_max_dE00", d.design_max},
                                {"held_out_max_dE00", d.held_out_max},
                                {"start", d.start},
                                {"seconds", d.seconds}});
    j["seconds"] = r.seconds;
    return j.dump(2) + "\n";
}

std::string curve_csv(const CurveResult& r) {
    std::string out = "range_nm,target_dE00,method,nodes,max_dE00\n";
    for (const auto& p : r.points)
        out += format_shortest(p.range_nm) + "," + format_shortest(p.target) + "," + p.method + "," +
               std::to_string(p.nodes) + "," + fmt("%.6g", p.max_dE00) + "\n";
    return out;
}

std::string curve_markdown(const CurveResult& r) {
    std::vector<std::string> methods = {"designed"};
    for (const auto& f : r.config.families) methods.push_back(f);
    std::string out = "| range | dE00 target |";
    std::string rule = "|---|---:|";
    for (const auto& m : methods) {
        out += " " + m + " |";
        rule += "---:|";
    }
    out += " fixed / designed |\n" + rule + "---:|\n";
    std::vector<double> targets = r.config.targets;
    std::sort(targets.begin(), targets.end());
    for (double D : r.config.ranges_nm)
        for (double t : targets) {
            if (std::none_of(r.points.begin(), r.points.end(), [&](const CurvePoint& p) { return p.range_nm == D; }))
                continue;  // not measured (yet)
            out += "| 0–" + format_shortest(D) + " nm | " + format_shortest(t) + " |";
            int designed = -1, best = -1;
            for (const auto& m : methods)
                for (const auto& p : r.points)
                    if (p.range_nm == D && p.target == t && p.method == m) {
                        char cell[64];
                        if (p.nodes > 0)
                            std::snprintf(cell, sizeof cell, " %d (%.2g) |", p.nodes, p.max_dE00);
                        else
                            std::snprintf(cell, sizeof cell, " – |");
                        out += cell;
                        if (m == "designed") designed = p.nodes;
                        if (m != "designed" && p.nodes > 0 && (best < 0 || p.nodes < best)) best = p.nodes;
                    }
            char cell[64];
            if (designed > 0 && best > 0)
                std::snprintf(cell, sizeof cell, " %.2g× |\n", double(best) / designed);
            else
                std::snprintf(cell, sizeof cell, " – |\n");
            out += cell;
        }
    return out;
}

// ---- validation ---------------------------------------------------------------------------

ValidationResult validate_designed_set(const std::string& spec_text, double target, const DesignProgress& progress) {
    const auto t0 = std::chrono::steady_clock::now();
    if (!spec_text.starts_with("designed:"))
        throw Error("validate: '" + spec_text + "': expected a designed set, designed:NAME or designed:FILE.json");
    if (!(target > 0 && target <= 100)) throw Error("--target: '" + format_shortest(target) + "': must be in (0, 100]");
    ValidationResult res;
    res.spec = spec_text;
    res.set = load_designed_set(std::string_view(spec_text).substr(9), "designed set");
    res.target = target;
    const DesignSpec base = design_spec_of(res.set);
    const std::string N = std::to_string(res.set.nodes_nm.size());
    res.compared = {"wavenumber" + N, "uniform" + N, "gauss" + N};
    std::vector<std::string> schemes = {spec_text};
    for (const auto& s : res.compared) schemes.push_back(s);
    const auto note = [&](const std::string& s) {
        if (progress) progress(s + fmt("  [%.1f s]", seconds_since(t0)));
    };

    const auto on_grid = [&](const std::string& condition, const DesignSpec& spec) {
        const DesignGrid grid(spec, true);
        SchemeOptions o = spec.options;
        o.incoherent_above_nm = -1;
        for (const auto& s : schemes) {
            const auto scheme = make_scheme(s, o);
            const DesignStats st = grid.evaluate(*scheme);
            res.rows.push_back({condition, scheme->name(), st.max_R, st.p99_R, st.max_at_nm, st.max_at_deg});
        }
        note("  " + condition + ": " + schemes.front() + " max " + fmt("%.3g", res.rows[res.rows.size() - 4].max_dE00));
    };

    on_grid("held-out grid", base);
    // Angles beyond the range, each on its own.
    res.holds_to_deg = base.angle_max_deg;
    bool holding = true;
    for (double a = std::floor(base.angle_max_deg / 5) * 5 + 5; a <= 85 + 1e-9; a += 5) {
        DesignSpec s = base;
        s.angle_min_deg = s.angle_max_deg = std::min(a, 89.0);
        on_grid("angle " + format_shortest(a) + " deg", s);
        const double e = res.rows[res.rows.size() - 4].max_dE00;
        if (holding && e <= target)
            res.holds_to_deg = a;
        else
            holding = false;
    }
    // Thicknesses beyond the range (design angles), the designed set only.
    {
        DesignSpec s = base;
        s.thickness_min_nm = base.thickness_max_nm;
        s.thickness_max_nm = 2 * base.thickness_max_nm;
        const DesignGrid grid(s, true);
        SchemeOptions o = s.options;
        o.incoherent_above_nm = -1;
        const auto scheme = make_scheme(spec_text, o);
        std::map<double, double> by_d;
        for (const auto& p : grid.point_errors(*scheme))
            by_d[p.thickness_nm] = std::max(by_d[p.thickness_nm], p.dE00_R);
        res.holds_to_nm = base.thickness_max_nm;
        holding = true;
        for (const auto& [d, e] : by_d) {
            res.beyond_thickness.push_back({d, e});
            if (holding && e <= target)
                res.holds_to_nm = d;
            else
                holding = false;
        }
        note("  thickness " + format_shortest(s.thickness_min_nm) + "-" + format_shortest(s.thickness_max_nm) +
             " nm: holds to " + format_shortest(res.holds_to_nm) + " nm");
    }
    // Other illuminants and observers (weights refitted), water dispersion.
    for (const auto& [ill, obs, label] :
         {std::tuple{"A", "1931", "illuminant A, CIE 1931 (weights refitted)"},
          std::tuple{"D65", "1964", "D65, CIE 1964 10 deg (weights refitted)"},
          std::tuple{"A", "1964", "illuminant A, CIE 1964 10 deg (weights refitted)"}}) {
        DesignSpec s = base;
        s.options.illuminant = colour::Illuminant::parse(ill);
        s.options.observer = colour::parse_observer(obs);
        on_grid(label, s);
    }
    {
        DesignSpec s = base;
        s.options.ior = optics::IorModel::water();
        on_grid("water (dispersive index, Daimon & Masumura 2007)", s);
    }
    // Stacks of 4 films: the first on the held-out grid (every second point), the other three
    // uniform in the design range; averaged and tracked polarisation.
    for (const auto pol : {Polarisation::Averaged, Polarisation::Tracked}) {
        StudyConfig c;
        c.schemes = schemes;
        const double step = 2 * design_thickness_step(base);
        for (double d = base.thickness_min_nm + 0.5 * step; d < base.thickness_max_nm; d += step)
            c.thicknesses_nm.push_back(d);
        for (double a = base.angle_min_deg + 0.5 * base.angle_step_deg; a < base.angle_max_deg;
             a += base.angle_step_deg)
            c.angles_deg.push_back(a);
        if (c.angles_deg.empty()) c.angles_deg.push_back(base.angle_min_deg);
        c.stack = 4;
        c.polarisation = pol;
        c.options = base.options;
        c.stack_min_nm = base.thickness_min_nm;
        c.stack_max_nm = base.thickness_max_nm;
        c.measure_time = false;
        const StudyResult r = run_sampling_study(c);
        const std::string label = "stack of 4 films, polarisation " + to_string(pol);
        for (const auto& s : r.schemes) {
            res.rows.push_back({label, s.name, s.dE00_R.all.max, s.dE00_R.all.p99, s.dE00_R.all.max_at, 0.0});
        }
        note("  " + label + ": " + schemes.front() + " max " + fmt("%.3g", res.rows[res.rows.size() - 4].max_dE00));
    }
    res.seconds = seconds_since(t0);
    return res;
}

std::string validation_json(const ValidationResult& r) {
    nlohmann::ordered_json j;
    j["study"] = "validation of a designed set";
    j["set"] = r.spec;
    j["nodes"] = r.set.nodes_nm.size();
    j["design"] = {{"thickness_nm", {r.set.thickness_min_nm, r.set.thickness_max_nm}},
                   {"angles_deg", {r.set.angle_min_deg, r.set.angle_max_deg}},
                   {"illuminant", r.set.illuminant},
                   {"observer", r.set.observer},
                   {"ior", r.set.ior}};
    j["target_dE00"] = r.target;
    j["criterion"] = "max dE00 of the reflected colour (CIEDE2000 against full, 1 nm)";
    j["compared"] = r.compared;
    j["holds_to_deg"] = r.holds_to_deg;
    j["holds_to_nm"] = r.holds_to_nm;
    for (const auto& row : r.rows)
        j["rows"].push_back({{"condition", row.condition},
                             {"scheme", row.scheme},
                             {"max_dE00", row.max_dE00},
                             {"p99_dE00", row.p99_dE00},
                             {"max_at_nm", row.max_at_nm},
                             {"max_at_deg", row.max_at_deg}});
    for (const auto& [d, e] : r.beyond_thickness) j["beyond_thickness"].push_back({d, e});
    j["seconds"] = r.seconds;
    return j.dump(2) + "\n";
}

std::string validation_text(const ValidationResult& r) {
    std::string out = "validation of " + r.spec + " (" + std::to_string(r.set.nodes_nm.size()) +
                      " nodes, designed for " + format_shortest(r.set.thickness_min_nm) + "-" +
                      format_shortest(r.set.thickness_max_nm) + " nm, " + format_shortest(r.set.angle_min_deg) + "-" +
                      format_shortest(r.set.angle_max_deg) + " deg, " + r.set.illuminant + ", CIE " + r.set.observer +
                      ", n = " + r.set.ior + "); max dE00 (p99), reflected, against full:\n";
    char buf[512];
    std::snprintf(buf, sizeof buf, "  %-52s", "condition");
    out += buf;
    std::vector<std::string> names;
    for (const auto& row : r.rows)
        if (std::find(names.begin(), names.end(), row.scheme) == names.end()) names.push_back(row.scheme);
    for (const auto& n : names) {
        std::snprintf(buf, sizeof buf, " %20s", n.c_str());
        out += buf;
    }
    out += "\n";
    std::vector<std::string> conditions;
    for (const auto& row : r.rows)
        if (std::find(conditions.begin(), conditions.end(), row.condition) == conditions.end())
            conditions.push_back(row.condition);
    for (const auto& c : conditions) {
        std::snprintf(buf, sizeof buf, "  %-52s", c.c_str());
        out += buf;
        for (const auto& n : names)
            for (const auto& row : r.rows)
                if (row.condition == c && row.scheme == n) {
                    std::snprintf(buf, sizeof buf, " %20s",
                                  (fmt("%.3g", row.max_dE00) + " (" + fmt("%.3g", row.p99_dE00) + ")").c_str());
                    out += buf;
                }
        out += "\n";
    }
    std::snprintf(buf, sizeof buf,
                  "  dE00 <= %g holds at every angle up to %g deg (checked every 5 deg to 85) and at every thickness "
                  "up to %g nm (checked to %g nm)\n",
                  r.target, r.holds_to_deg, r.holds_to_nm, 2 * r.set.thickness_max_nm);
    out += buf;
    return out;
}

}  // namespace plateau::spectral
