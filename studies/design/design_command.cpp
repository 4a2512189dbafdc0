// plateau design — designed node sets for thin films: `design nodes` runs the designer
// (core/spectral/designer.h) and writes a designed set (core/spectral/designed.h) that any
// command takes as `designed:FILE.json`; `design curve` measures the minimal-N curve (the
// smallest N that keeps ΔE00 under a target, designed against the fixed families).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>

#include "cli/commands.h"
#include "cli/options.h"
#include "common/error.h"
#include "common/parse.h"
#include "common/thread_limit.h"
#include "common/version.h"
#include "figure.h"
#include "io/atomic_file.h"
#include "spectral/design_study.h"
#include "spectral/designed.h"
#include "spectral/designer.h"

namespace plateau::cli {

namespace {

struct DesignOptionText {
    std::string nodes = "8", thickness = "0:1000", angles = "0:60";
    std::string illuminant = "D65", observer = "1931", ior = "1.33";
    std::string target = "0", seed = "1", starts = "6", percentile = "100";
    std::string min_spacing = "4", weight_bound = "1", thickness_step = "0", angle_step = "10";
    std::string threads = "0", description;
    bool no_polish = false;
    std::string out;
    std::string command_line;
};

std::pair<double, double> parse_min_max(const std::string& text, const std::string& what, double lo, double hi,
                                        const char* unit) {
    const auto parts = split_list(text, what, ':');
    if (parts.size() != 2) throw Error(what + ": '" + text + "': expected MIN:MAX in " + unit);
    const double a = parse_double(parts[0], what), b = parse_double(parts[1], what);
    if (!(a >= lo && b > a && b <= hi))
        throw Error(what + ": '" + text + "': expected " + format_shortest(lo) +
                    " <= MIN < MAX <= " + format_shortest(hi) + " " + unit);
    return {a, b};
}

double number(const std::string& text, const std::string& what, double lo, double hi) {
    const double v = parse_double(text, what);
    if (!(v >= lo && v <= hi))
        throw Error(what + ": '" + text + "': must be in [" + format_shortest(lo) + ", " + format_shortest(hi) + "]");
    return v;
}

spectral::DesignSpec parse_spec(const DesignOptionText& o) {
    spectral::DesignSpec s;
    s.nodes = static_cast<int>(parse_int(o.nodes, "--nodes", 3, 256));
    std::tie(s.thickness_min_nm, s.thickness_max_nm) = parse_min_max(o.thickness, "--thickness", 0, 1e5, "nm");
    const auto parts = split_list(o.angles, "--angles", ':');
    if (parts.size() == 1) {
        s.angle_min_deg = s.angle_max_deg = number(parts[0], "--angles", 0, 89);
    } else {
        std::tie(s.angle_min_deg, s.angle_max_deg) = parse_min_max(o.angles, "--angles", 0, 89, "degrees");
    }
    s.options.illuminant = colour::Illuminant::parse(o.illuminant, "--illuminant");
    s.options.observer = colour::parse_observer(o.observer, "--observer");
    s.options.ior = optics::IorModel::parse(o.ior, "--ior");
    s.target_dE00 = number(o.target, "--target", 0, 100);
    s.seed = static_cast<std::uint64_t>(parse_int(o.seed, "--seed", 0, 9'000'000'000'000'000'000L));
    s.starts = static_cast<int>(parse_int(o.starts, "--starts", 1, 1000));
    s.percentile = number(o.percentile, "--percentile", 50, 100);
    s.min_spacing_nm = number(o.min_spacing, "--min-spacing", 0.1, 100);
    s.weight_bound = number(o.weight_bound, "--weight-bound", 0.05, 100);
    s.thickness_step_nm = number(o.thickness_step, "--thickness-step", 0, 100);
    s.angle_step_deg = number(o.angle_step, "--angle-step", 0.1, 90);
    s.polish = !o.no_polish;
    spectral::validate(s);
    return s;
}

void print_stats(const char* what, const spectral::DesignStats& s) {
    std::printf("  %-34s max %.4g (at %.4g nm, %.3g deg), p99 %.4g, mean %.4g; transmitted max %.4g  [%zu points]\n",
                what, s.max_R, s.max_at_nm, s.max_at_deg, s.p99_R, s.mean_R, s.max_T, s.count);
}

int run_design_nodes(const DesignOptionText& o) {
    const spectral::DesignSpec spec = parse_spec(o);
    const long threads = parse_int(o.threads, "--threads", 0, 4096);
    if (o.out.empty()) throw Error("--out: a file name is required (e.g. --out d1um.json)");
    check_output_path(o.out, "--out");
    const ThreadLimit limit(threads);
    const auto progress = [](const std::string& line) {
        std::printf("%s\n", line.c_str());
        std::fflush(stdout);
    };
    const spectral::DesignResult r = spectral::design_nodes(spec, progress);

    spectral::DesignedSet set;
    set.nodes_nm = r.nodes_nm;
    set.weights = r.weights;
    set.illuminant = spec.options.illuminant.name();
    set.observer = spec.options.observer == colour::Observer::CIE1931_2deg ? "1931" : "1964";
    set.ior = spec.options.ior.to_string();
    set.thickness_min_nm = spec.thickness_min_nm;
    set.thickness_max_nm = spec.thickness_max_nm;
    set.angle_min_deg = spec.angle_min_deg;
    set.angle_max_deg = spec.angle_max_deg;
    set.thickness_step_nm = spectral::design_thickness_step(spec);
    set.angle_step_deg = spec.angle_step_deg;
    set.min_spacing_nm = spec.min_spacing_nm;
    set.weight_bound = spec.weight_bound;
    set.percentile = spec.percentile;
    set.seed = spec.seed;
    set.starts = spec.starts;
    set.optimiser = spectral::designer_method();
    const auto to_stats = [](const spectral::DesignStats& s) {
        spectral::DesignedStats d;
        d.count = s.count;
        d.max_R = s.max_R;
        d.p99_R = s.p99_R;
        d.mean_R = s.mean_R;
        d.max_T = s.max_T;
        d.max_at_nm = s.max_at_nm;
        d.max_at_deg = s.max_at_deg;
        return d;
    };
    set.design_grid = to_stats(r.design_grid);
    set.held_out = to_stats(r.held_out);
    set.description = !o.description.empty()
                          ? o.description
                          : std::to_string(spec.nodes) + " nodes for films of " +
                                format_shortest(spec.thickness_min_nm) + "-" + format_shortest(spec.thickness_max_nm) +
                                " nm at " + format_shortest(spec.angle_min_deg) + "-" +
                                format_shortest(spec.angle_max_deg) + " deg, " + set.illuminant + ", CIE " +
                                set.observer + ", n = " + set.ior;
    set.command = o.command_line;
    set.plateau_version = PLATEAU_VERSION_STRING;
    // What a reader gets back is what was written (and it passes the file's own checks).
    const std::string text = spectral::designed_set_json(set);
    spectral::parse_designed_set(text, o.out);
    io::write_text_file(o.out, text);

    std::printf("design: best start %s, %ld evaluations, %.1f s\n", r.start.c_str(), r.evaluations, r.seconds);
    std::printf("  nodes (nm) and weights X, Y, Z:\n");
    for (size_t k = 0; k < r.nodes_nm.size(); ++k)
        std::printf("    %10.4f  %12.6g %12.6g %12.6g\n", r.nodes_nm[k], r.weights[k].x, r.weights[k].y,
                    r.weights[k].z);
    print_stats("dE00 on the design grid:", r.design_grid);
    print_stats("dE00 on the held-out grid:", r.held_out);
    // The fixed families at the same N on the held-out grid, for comparison.
    double best_fixed = 1e300;
    std::string best_name;
    for (const char* fam : {"uniform", "wavenumber", "gauss"}) {
        const auto s = spectral::evaluate_scheme_on_design(fam + std::to_string(spec.nodes), spec, true);
        std::printf("  %-34s max %.4g, p99 %.4g\n", (fam + std::to_string(spec.nodes) + " (held-out):").c_str(),
                    s.max_R, s.p99_R);
        if (s.max_R < best_fixed) {
            best_fixed = s.max_R;
            best_name = fam + std::to_string(spec.nodes);
        }
    }
    std::printf("  at N = %d the best fixed family is %s (max %.4g): the designed set is %.3gx lower\n", spec.nodes,
                best_name.c_str(), best_fixed, best_fixed / std::max(r.held_out.max_R, 1e-300));
    if (spec.target_dE00 > 0)
        std::printf("  target %.4g dE00: %s on the held-out grid\n", spec.target_dE00,
                    r.held_out.max_R <= spec.target_dE00 ? "reached" : "NOT reached");
    std::printf("  wrote %s (use it as --schemes designed:%s)\n", o.out.c_str(), o.out.c_str());
    return 0;
}

void add_design_options(CLI::App* sub, DesignOptionText& o) {
    sub->add_option("--angles", o.angles, "design range of incidence MIN:MAX (degrees, <= 89)")->capture_default_str();
    sub->add_option("--illuminant", o.illuminant, "light source: D65, A, E or blackbody:K")->capture_default_str();
    sub->add_option("--observer", o.observer, "colour-matching functions: 1931 (2 deg) or 1964 (10 deg)")
        ->capture_default_str();
    sub->add_option("--ior", o.ior, "film index: a number, water or cauchy:A,B")->capture_default_str();
    sub->add_option("--seed", o.seed, "seed of the random starts")->capture_default_str();
    sub->add_option("--starts", o.starts, "starts of the multistart (wavenumber, Gauss, uniform, then random)")
        ->capture_default_str();
    sub->add_option("--percentile", o.percentile, "minimise this percentile of dE00 (100 = the maximum)")
        ->capture_default_str();
    sub->add_option("--min-spacing", o.min_spacing, "minimum distance between nodes (nm)")->capture_default_str();
    sub->add_option("--weight-bound", o.weight_bound, "|weight| <= BOUND x white per channel")->capture_default_str();
    sub->add_option("--thickness-step", o.thickness_step, "design grid step in thickness (nm; 0 = range/400 in [1, 5])")
        ->capture_default_str();
    sub->add_option("--angle-step", o.angle_step, "design grid step in angle (degrees)")->capture_default_str();
    sub->add_option("--threads", o.threads, "worker threads (0 = all cores; the result does not depend on it)")
        ->capture_default_str();
    sub->add_flag("--no-polish", o.no_polish, "skip the minimax polish (p-norm continuation only)");
}

struct CurveOptionText {
    DesignOptionText design;
    std::string targets = "0.5,1,2", ranges = "500,1000,2000,5000,10000", families = "uniform,wavenumber,gauss";
    std::string max_fixed = "512", max_designed = "160";
    std::string json, csv, md, png, size = "1400x1500";
};

void write_curve_png(const spectral::CurveResult& r, const std::string& path, int width, int height) {
    viz::Figure fig;
    fig.width = width;
    fig.height = height;
    const auto& b = r.config.base;
    fig.title = "Minimal N for a dE00 target over films 0-D (" + b.options.illuminant.name() + ", " +
                colour::to_string(b.options.observer) + ", n = " + b.options.ior.to_string() + ", " +
                format_shortest(b.angle_min_deg) + "-" + format_shortest(b.angle_max_deg) + " deg, held-out grid)";
    std::vector<double> targets = r.config.targets;
    std::sort(targets.begin(), targets.end());
    std::vector<std::string> methods = {"designed"};
    for (const auto& f : r.config.families) methods.push_back(f);
    double dmin = 1e300, dmax = 0;
    for (double d : r.config.ranges_nm) {
        dmin = std::min(dmin, d / 1000);
        dmax = std::max(dmax, d / 1000);
    }
    for (double t : targets) {
        viz::XYPanel p;
        p.title = "max dE00 <= " + format_shortest(t);
        p.x_label = "design range: film thickness 0-D (D in um, log)";
        p.y_label = "smallest N (log)";
        p.log_x = true;
        p.log_y = true;
        p.x_range = std::pair{dmin / 1.3, dmax * 1.3};
        p.y_range = std::pair{2.0, 600.0};
        p.legend_corner = viz::XYPanel::Corner::BottomRight;
        for (size_t m = 0; m < methods.size(); ++m) {
            viz::Series line;
            line.label = methods[m] + (methods[m] == "designed" ? "" : "N");
            line.colour = viz::palette_colour(m);
            line.width = methods[m] == "designed" ? 3.5f : 2.0f;
            viz::Series pts = line;
            pts.style = viz::Series::Style::Points;
            pts.width = 9.0f;
            pts.label = "";
            for (const auto& q : r.points)
                if (q.target == t && q.method == methods[m] && q.nodes > 0) {
                    line.x.push_back(q.range_nm / 1000);
                    line.y.push_back(q.nodes);
                }
            pts.x = line.x;
            pts.y = line.y;
            if (line.x.size() >= 2) {
                p.series.push_back(std::move(line));
            } else {
                pts.label = line.label;  // one range: a point, no line
            }
            if (!pts.x.empty()) p.series.push_back(std::move(pts));
        }
        p.notes.push_back("a missing point: no N up to the limit reaches the target");
        fig.panels.push_back(std::move(p));
    }
    viz::save_figure_png(fig, path);
}

int run_design_curve(const CurveOptionText& o) {
    spectral::CurveConfig c;
    DesignOptionText d = o.design;
    d.nodes = "8";
    c.base = parse_spec(d);
    c.targets.clear();
    for (double t : parse_double_list(o.targets, "--targets")) {
        if (!(t > 0 && t <= 100)) throw Error("--targets: '" + o.targets + "': each target must be in (0, 100] dE00");
        c.targets.push_back(t);
    }
    c.ranges_nm.clear();
    for (double r : parse_double_list(o.ranges, "--ranges")) {
        if (!(r > 0 && r <= 1e5)) throw Error("--ranges: '" + o.ranges + "': each D must be in (0, 100000] nm");
        c.ranges_nm.push_back(r);
    }
    c.families = split_list(o.families, "--families");
    for (const auto& f : c.families)
        if (f != "uniform" && f != "wavenumber" && f != "gauss")
            throw Error("--families: '" + f + "': expected uniform, wavenumber or gauss");
    c.max_fixed_nodes = static_cast<int>(parse_int(o.max_fixed, "--max-fixed", 3, 4001));
    c.max_designed_nodes = static_cast<int>(parse_int(o.max_designed, "--max-designed", 3, 256));
    const auto size = parse_size(o.size, "--size", {400, 400}, {8000, 8000});
    const int width = size.first, height = size.second;  // not a structured binding: lambdas capture it (clang 14)
    for (auto [path, what] :
         {std::pair{o.csv, "--csv"}, std::pair{o.png, "--png"}, std::pair{o.json, "--json"}, std::pair{o.md, "--md"}})
        if (!path.empty()) check_output_path(path, what);
    const long threads = parse_int(d.threads, "--threads", 0, 4096);
    const ThreadLimit limit(threads);
    const auto progress = [](const std::string& line) {
        std::printf("%s\n", line.c_str());
        std::fflush(stdout);
    };
    // Every output is rewritten (atomically) after each range, so a long run that is stopped
    // leaves the complete ranges behind.
    const auto write_all = [&](const spectral::CurveResult& r) {
        if (!o.json.empty()) io::write_text_file(o.json, spectral::curve_json(r));
        if (!o.csv.empty()) io::write_text_file(o.csv, spectral::curve_csv(r));
        if (!o.md.empty()) io::write_text_file(o.md, spectral::curve_markdown(r));
        if (!o.png.empty()) write_curve_png(r, o.png, width, height);
    };
    const auto r = spectral::run_design_curve(c, progress, write_all);
    std::printf("minimal N (held-out max dE00 at that N), %.0f s:\n%s", r.seconds, spectral::curve_markdown(r).c_str());
    for (const auto& [path, what] :
         {std::pair{o.json, "JSON"}, std::pair{o.csv, "CSV"}, std::pair{o.md, "Markdown"}, std::pair{o.png, "PNG"}})
        if (!path.empty()) std::printf("  wrote %s %s\n", what, path.c_str());
    return 0;
}

struct ValidateOptionText {
    std::string set, target = "0.5", threads = "0", json, text;
};

int run_design_validate(const ValidateOptionText& o) {
    const double target = number(o.target, "--target", 1e-6, 100);
    const long threads = parse_int(o.threads, "--threads", 0, 4096);
    for (auto [path, what] : {std::pair{o.json, "--json"}, std::pair{o.text, "--text"}})
        if (!path.empty()) check_output_path(path, what);
    const std::string spec = o.set.starts_with("designed:") ? o.set : "designed:" + o.set;
    spectral::load_designed_set(std::string_view(spec).substr(9), "SET");  // fail early on a bad set
    const ThreadLimit limit(threads);
    const auto r = spectral::validate_designed_set(spec, target, [](const std::string& line) {
        std::printf("%s\n", line.c_str());
        std::fflush(stdout);
    });
    const std::string text = spectral::validation_text(r);
    std::printf("%s", text.c_str());
    if (!o.json.empty()) {
        io::write_text_file(o.json, spectral::validation_json(r));
        std::printf("  wrote JSON %s\n", o.json.c_str());
    }
    if (!o.text.empty()) {
        io::write_text_file(o.text, text);
        std::printf("  wrote text %s\n", o.text.c_str());
    }
    return 0;
}

}  // namespace

void register_design(CLI::App& root, Action& chosen) {
    auto* design = root.add_subcommand("design", "designed node sets for thin films: optimise, measure the minimal N");
    design->require_subcommand(1, 1);

    auto* nodes = design->add_subcommand(
        "nodes", "optimise N wavelength nodes and XYZ weights for a range of films; writes a designed:FILE.json set");
    auto o = std::make_shared<DesignOptionText>();
    nodes->add_option("--nodes", o->nodes, "number of wavelength nodes N (3..256)")->capture_default_str();
    nodes->add_option("--thickness", o->thickness, "design range of film thickness MIN:MAX (nm)")
        ->capture_default_str();
    add_design_options(nodes, *o);
    nodes->add_option("--target", o->target, "stop the multistart once max dE00 <= TARGET (0 = run every start)")
        ->capture_default_str();
    nodes->add_option("--description", o->description, "a description stored in the file");
    nodes->add_option("--out", o->out, "the designed set to write (JSON)")->required();
    nodes->callback([&chosen, o, nodes] {
        std::string cmd = "plateau design nodes";
        for (const auto* opt : nodes->get_options())
            if (opt->count() > 0 && opt->get_name() != "--out" && opt->get_name() != "--help")
                for (const auto& r : opt->results())
                    cmd += " " + opt->get_name() + (opt->get_expected_min() > 0 ? " " + r : "");
        o->command_line = cmd;
        chosen = [o] { return run_design_nodes(*o); };
    });

    auto* curve = design->add_subcommand(
        "curve", "the minimal-N curve: smallest N reaching each dE00 target over 0-D, designed vs fixed families");
    auto c = std::make_shared<CurveOptionText>();
    curve->add_option("--targets", c->targets, "dE00 targets, comma-separated")->capture_default_str();
    curve->add_option("--ranges", c->ranges, "design ranges: the largest thickness D in nm, comma-separated")
        ->capture_default_str();
    curve->add_option("--families", c->families, "fixed families to compare (uniform, wavenumber, gauss)")
        ->capture_default_str();
    curve->add_option("--max-fixed", c->max_fixed, "largest N tried for a fixed family")->capture_default_str();
    curve->add_option("--max-designed", c->max_designed, "largest N tried for the designer")->capture_default_str();
    add_design_options(curve, c->design);
    curve->add_option("--json", c->json, "write the curve as JSON");
    curve->add_option("--csv", c->csv, "write the curve as CSV (range_nm,target_dE00,method,nodes,max_dE00)");
    curve->add_option("--md", c->md, "write the table as Markdown");
    curve->add_option("--png", c->png, "write the chart as PNG");
    curve->add_option("--size", c->size, "PNG size WIDTHxHEIGHT")->capture_default_str();
    curve->callback([&chosen, c] { chosen = [c] { return run_design_curve(*c); }; });

    auto* validate = design->add_subcommand(
        "validate",
        "a designed set on what its design did not see: held-out grid, angles to 85 deg, thicker films, "
        "other illuminant/observer, water, stacks of 4");
    auto v = std::make_shared<ValidateOptionText>();
    validate->add_option("SET", v->set, "designed:NAME, designed:FILE.json, NAME or FILE.json")->required();
    validate->add_option("--target", v->target, "the dE00 bound whose extent is reported")->capture_default_str();
    validate->add_option("--threads", v->threads, "worker threads (0 = all cores)")->capture_default_str();
    validate->add_option("--json", v->json, "write the validation as JSON");
    validate->add_option("--text", v->text, "write the table as text");
    validate->callback([&chosen, v] { chosen = [v] { return run_design_validate(*v); }; });
}

}  // namespace plateau::cli
