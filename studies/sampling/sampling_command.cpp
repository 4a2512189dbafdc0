// plateau study sampling — every sampling scheme against the 1 nm reference over thickness ×
// angle (optionally through a stack of films), with ΔE00 summaries per band and angle, measured
// time per evaluation, CSV/JSON outputs and the VTK charts (ΔE00 against thickness; the Pareto
// chart of time against error). The computation is core/spectral/study.h.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include "cli/commands.h"
#include "cli/mpi_session.h"
#include "cli/options.h"
#include "common/error.h"
#include "common/parse.h"
#include "figure.h"
#include "io/atomic_file.h"
#include "spectral/study.h"

namespace plateau::cli {

namespace {

struct SamplingOptions {
    std::string schemes = "rgb2,uniform41,uniform81,wavenumber32,gauss16,hero8:16,fourier,fourier-table,lut,adaptive:1";
    std::string thickness = "0:5000:5", angles = "0,30,60", stack = "1", polarisation = "averaged";
    std::string seed = "1", stack_seed = "1", stack_range = "0:1500", repeats = "5";
    SchemeOptionText scheme;
    std::string csv, json, png, size = "1600x1300";
};

std::string fmt(const char* f, double v) {
    char b[64];
    std::snprintf(b, sizeof b, f, v);
    return b;
}

void write_png(const spectral::StudyResult& res, const std::string& path, int width, int height) {
    const double first_angle = res.config.angles_deg.front();
    const double floor = 1e-4;
    viz::XYPanel de;
    de.title = "Colour error of each scheme against the 1 nm reference (reflected colour, " + fmt("%g", first_angle) +
               "\xC2\xB0 incidence" +
               (res.config.stack > 1 ? ", " + std::to_string(res.config.stack) + " films in series" : std::string()) +
               ")";
    de.x_label = "film thickness d (nm)";
    de.y_label = "CIEDE2000 dE00 vs full (log)";
    de.log_y = true;
    de.y_range = std::pair{floor, 100.0};
    de.x_range = std::pair{res.config.thicknesses_nm.front(), res.config.thicknesses_nm.back()};
    for (const auto& s : res.schemes) {
        viz::Series ser;
        ser.label = s.name;
        ser.width = 1.5f;
        viz::series_style(de.series.size(), ser);
        for (const auto& p : s.points)
            if (p.angle_deg == first_angle) {
                ser.x.push_back(p.thickness_nm);
                ser.y.push_back(std::max(p.dE00_R, floor));
            }
        de.series.push_back(std::move(ser));
    }
    de.notes.push_back("values below " + fmt("%g", floor) + " are drawn at " + fmt("%g", floor) +
                       "; dE00 = 1 is about one just-noticeable difference");
    de.legend_outside = res.schemes.size() > 6;
    de.notes.push_back("illuminant " + res.config.options.illuminant.name() + ", film index " +
                       res.config.options.ior.to_string() + ", polarisation " + to_string(res.config.polarisation));

    constexpr double kP95Floor = 1e-5;
    viz::XYPanel pareto;
    pareto.title = "Run time against colour error (Pareto chart; lower left is better; legend: p95 dE00, ns)";
    pareto.x_label = "p95 of dE00 vs full over the whole grid (log; below 1e-5, e.g. full itself, drawn at 1e-5)";
    pareto.y_label = "time per evaluation (ns, log, median of repeats, 1 thread)";
    pareto.log_x = true;
    pareto.log_y = true;
    double tmin = 1e300, tmax = 0;
    for (const auto& s : res.schemes) {
        viz::Series ser;
        ser.label =
            s.name + "  (" + fmt("%.3g", s.dE00_R.all.p95) + ", " + fmt("%.3g ns", s.time_ns_per_evaluation) + ")";
        ser.style = viz::Series::Style::Points;
        ser.width = 12.0f;
        viz::series_style(pareto.series.size(), ser);
        ser.x.push_back(std::max(s.dE00_R.all.p95, kP95Floor));
        ser.y.push_back(s.time_ns_per_evaluation);
        tmin = std::min(tmin, s.time_ns_per_evaluation);
        tmax = std::max(tmax, s.time_ns_per_evaluation);
        pareto.series.push_back(std::move(ser));
    }
    pareto.x_range = std::pair{kP95Floor, 100.0};
    pareto.y_range = std::pair{std::pow(10.0, std::floor(std::log10(std::max(tmin, 1e-3)) - 0.2)),
                               std::pow(10.0, std::log10(std::max(tmax, 1e-3)) + 0.3)};
    pareto.legend_outside = true;  // the points may be anywhere: keep the legend off the plot

    viz::Figure fig;
    fig.width = width;
    fig.height = height;
    fig.title = "plateau study sampling: " + std::to_string(res.config.thicknesses_nm.size()) + " thicknesses x " +
                std::to_string(res.config.angles_deg.size()) + " angles";
    fig.panels = {de, pareto};
    fig.weights = {0.55, 0.45};
    viz::save_figure_png(fig, path);
}

void print_summary(const spectral::StudyResult& res) {
    std::printf("study sampling: %zu thicknesses x %zu angles, %d film%s, polarisation %s (%s)\n",
                res.config.thicknesses_nm.size(), res.config.angles_deg.size(), res.config.stack,
                res.config.stack > 1 ? "s" : "", to_string(res.config.polarisation).c_str(), res.method.c_str());
    std::printf("  %-18s %6s %9s  %-28s %-28s %-28s %-28s %8s\n", "scheme", "nodes", "ns/eval",
                "dE00 0-300 mean/p95/max", "300-1000", "1000-2000", "2000-5000", "p95 all");
    for (const auto& s : res.schemes) {
        std::printf("  %-18s %6.1f %9.1f ", s.name.c_str(), s.nodes_per_evaluation, s.time_ns_per_evaluation);
        for (const auto& b : spectral::study_bands()) {
            auto it = s.dE00_R.bands.find(b.name);
            if (it == s.dE00_R.bands.end()) {
                std::printf(" %-28s", "-");
                continue;
            }
            char cell[64];
            std::snprintf(cell, sizeof cell, "%.3g/%.3g/%.3g", it->second.mean, it->second.p95, it->second.max);
            std::printf(" %-28s", cell);
        }
        std::printf(" %8.3g", s.dE00_R.all.p95);
        if (s.tolerance >= 0 && res.config.stack == 1)
            std::printf("  bound %s (max %.3g <= %g)", s.dE00_R.all.max <= s.tolerance ? "holds" : "VIOLATED",
                        s.dE00_R.all.max, s.tolerance);
        else if (s.tolerance >= 0)
            std::printf("  (bound %g is per film; a stack adds the RGB compositing error)", s.tolerance);
        std::printf("\n");
    }
    const auto& pd = res.polarisation_difference.all;
    std::printf("  polarisation tracked vs averaged (full): dE00 mean %.3g, p95 %.3g, max %.3g\n", pd.mean, pd.p95,
                pd.max);
}

int run_sampling(const SamplingOptions& o) {
    spectral::StudyConfig c;
    c.thicknesses_nm = parse_thickness_range(o.thickness, "--thickness", 2'000'000);
    c.angles_deg = parse_angles_deg(o.angles, "--angles");
    c.schemes = spectral::split_scheme_list(o.schemes, "--schemes");
    c.stack = static_cast<int>(parse_int(o.stack, "--stack", 1, 64));
    c.polarisation = spectral::parse_polarisation(o.polarisation, "--polarisation");
    c.options = parse_scheme_options(o.scheme);
    c.options.seed = static_cast<unsigned long long>(parse_int(o.seed, "--seed", 0, 9'000'000'000'000'000'000L));
    c.stack_seed = static_cast<std::uint64_t>(parse_int(o.stack_seed, "--stack-seed", 0, 9'000'000'000'000'000'000L));
    const auto sr = parse_range(o.stack_range, "--stack-thickness");
    if (sr.start < 0 || sr.stop > 1e6)
        throw Error("--stack-thickness: '" + o.stack_range + "': must be inside [0, 1e6] nm");
    c.stack_min_nm = sr.start;
    c.stack_max_nm = sr.stop;
    c.timing_repeats = static_cast<int>(parse_int(o.repeats, "--repeats", 1, 101));
    if (c.thicknesses_nm.size() * c.angles_deg.size() > 2'000'000)
        throw Error("--thickness/--angles: more than 2e6 grid points");
    const auto [width, height] = parse_size(o.size, "--size", {400, 400}, {8000, 8000});
    for (auto [path, what] : {std::pair{o.csv, "--csv"}, std::pair{o.png, "--png"}, std::pair{o.json, "--json"}})
        if (!path.empty()) check_output_path(path, what);
    for (const auto& s : c.schemes) {
        // Validate every spec before the (possibly long) run; cheap ones are built, the rest parsed.
        if (s.starts_with("adaptive") || s.starts_with("lut")) {
            if (s.starts_with("adaptive:")) {
                const double tol = parse_double(std::string_view(s).substr(9), "--schemes (adaptive:TOL)");
                if (!(tol >= 0.01 && tol <= 50)) throw Error("--schemes: '" + s + "': TOL must be in [0.01, 50] dE00");
                continue;
            }
            if (s == "lut") continue;
        }
        spectral::make_scheme(s, c.options, "--schemes");
    }

    // Under MPI the grid is split across the ranks (point i on rank i mod K) and gathered on
    // rank 0, which also measures the times and writes everything.
    if (mpi::active() && mpi::size() > 1) {
        c.part = mpi::rank();
        c.parts = mpi::size();
        c.measure_time = mpi::is_root();
        c.combine = [](std::vector<spectral::StudyPoint>& pts) {
            const size_t K = size_t(mpi::size());
            std::vector<double> mine;
            for (size_t i = size_t(mpi::rank()); i < pts.size(); i += K)
                for (double v : {pts[i].R.x, pts[i].R.y, pts[i].R.z, pts[i].T.x, pts[i].T.y, pts[i].T.z})
                    mine.push_back(v);
            const std::vector<double> all = mpi::gather_doubles(mine);
            if (!mpi::is_root()) return;
            size_t j = 0;
            for (size_t r = 0; r < K; ++r)
                for (size_t i = r; i < pts.size(); i += K) {
                    pts[i].R = colour::XYZ(all[j], all[j + 1], all[j + 2]);
                    pts[i].T = colour::XYZ(all[j + 3], all[j + 4], all[j + 5]);
                    j += 6;
                }
        };
    }
    const auto res = spectral::run_sampling_study(c);
    if (!mpi::is_root()) return 0;
    print_summary(res);
    if (!o.csv.empty()) {
        io::write_text_file(o.csv, spectral::study_csv(res));
        std::printf("  wrote CSV %s\n", o.csv.c_str());
    }
    if (!o.json.empty()) {
        io::write_text_file(o.json, spectral::study_json(res));
        std::printf("  wrote JSON %s\n", o.json.c_str());
    }
    if (!o.png.empty()) {
        write_png(res, o.png, width, height);
        std::printf("  wrote PNG %s\n", o.png.c_str());
    }
    return 0;
}

}  // namespace

void register_study_sampling(CLI::App& study, Action& chosen) {
    auto* sub = study.add_subcommand(
        "sampling", "every sampling scheme against the 1 nm reference over thickness x angle: dE00 and time");
    auto o = std::make_shared<SamplingOptions>();
    sub->add_option("--schemes", o->schemes, "sampling schemes, comma-separated (see 'plateau schemes')")
        ->capture_default_str();
    sub->add_option("--thickness", o->thickness, "thicknesses START:STOP:STEP in nm")->capture_default_str();
    sub->add_option("--angles", o->angles, "angles of incidence in degrees, comma-separated")->capture_default_str();
    sub->add_option("--stack", o->stack, "films in series along the ray (1..64)")->capture_default_str();
    sub->add_option("--stack-thickness", o->stack_range, "thickness range MIN:MAX (nm) of the other films of a stack")
        ->capture_default_str();
    sub->add_option("--stack-seed", o->stack_seed, "seed of the other films' thicknesses")->capture_default_str();
    sub->add_option("--polarisation", o->polarisation,
                    "averaged (the paper: at every film) or tracked (s and p carried)")
        ->capture_default_str();
    add_scheme_options(sub, o->scheme);
    sub->add_option("--seed", o->seed, "seed of stochastic schemes (heroN)")->capture_default_str();
    sub->add_option("--repeats", o->repeats, "timing repeats (the median is reported)")->capture_default_str();
    sub->add_option("--csv", o->csv, "write every point as CSV");
    sub->add_option("--json", o->json, "write the summary as JSON");
    sub->add_option("--png", o->png, "write the charts as PNG (VTK)");
    sub->add_option("--size", o->size, "PNG size WIDTHxHEIGHT in pixels")->capture_default_str();
    sub->callback([&chosen, o] { chosen = [o] { return run_sampling(*o); }; });
}

}  // namespace plateau::cli
