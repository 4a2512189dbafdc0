// Notebook 3 — spectral sampling schemes: ΔE00 against thickness for rgb1, rgb2, uniformN,
// fourier, lut, heroN and adaptive, and the time–error Pareto chart.
// Run: build/bin/nb_03_sampling_schemes --out DIR
#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "figure.h"
#include "nb_colour.h"
#include "notebook.h"
#include "spectral/chart.h"
#include "spectral/scheme.h"
#include "spectral/study.h"

using namespace plateau;

int main(int argc, char** argv) {
    notebook::Notebook nb("03_sampling_schemes", PLATEAU_NOTEBOOK_SOURCE, argc, argv);

    // %% [markdown]
    // # 3. Spectral sampling schemes
    //
    // A film's colour is an integral over the spectrum: XYZ = Σ_λ S(λ) x̄ȳz̄(λ) R(λ) / K. The
    // exact reference, `full`, sums it every nanometre from 380 to 780 nm (401 wavelengths). A
    // renderer cannot afford 401 evaluations per film hit, so it *samples*; the question of this
    // notebook is what each sampling scheme costs in colour error (CIEDE2000 against `full`)
    // and what it saves in time.
    //
    // Plateau has two families behind one interface, `spectral::Scheme`
    // (`core/spectral/scheme.h`), built by `spectral::make_scheme(spec, options)`:
    //
    // * **spectral-path schemes** — a set of wavelength nodes with XYZ weights; every film is
    //   evaluated at every node and nested films compose exactly per wavelength: `rgb1` (one
    //   wavelength per sRGB channel), `rgb2` (the 1990 paper's two per channel: 650/610,
    //   550/510, 470/430 nm), `uniformN` (N nodes evenly spaced, `uniform41` = every 10 nm),
    //   `heroN[:SPP]` (N random "hero" wavelengths per draw, SPP draws; Wilkie et al. 2014);
    // * **per-film schemes** — each film's reflectance is integrated to a colour first:
    //   `fourier` (Belcour & Barla 2017's Fourier series of the Airy sum against Gaussian fits of
    //   the colour-matching functions), `fourier-table` (the same series with exact transforms),
    //   `lut` (exact 1 nm integrals tabulated over optical path and angle), and `adaptive:TOL`
    //   (per film, the cheapest node set that keeps ΔE00 ≤ TOL).
    //
    // Every scheme is normalised so that a perfect reflector has the white of the 1 nm
    // integral (Y = 1). So expect, for every scheme, a film of zero thickness to reflect nothing
    // (Y_R = 0) and transmit the white exactly (Y_T = 1): a scheme's error is then its sampling
    // error, never a white-point shift. The one exception is the stochastic `hero8:16`: it is an
    // *unbiased random estimate* of `full`'s sum (401/8 × the weights of 8 random nodes, averaged
    // over 16 stratified draws), exact only on average — expect its Y_T within 1 % of 1.

    // %%
    NB_CELL(nb);
    const std::vector<std::string> specs = {"full",     "rgb1",    "rgb2",          "uniform41", "uniform81",
                                            "hero8:16", "fourier", "fourier-table", "lut",       "adaptive:1"};
    spectral::SchemeOptions options;  // D65, CIE 1931 2°, n = 1.33
    double worst_R = 0, worst_T = 0, hero_T = 0;
    for (const auto& spec : specs) {
        const auto s = spectral::make_scheme(spec, options);
        const auto c = s->film(0.0, 1.0);
        nb.printf("%-14s %-13s nodes %3zu   d = 0: Y_R = %.3g, Y_T = %.15f\n", s->name().c_str(),
                  s->family() == spectral::Family::SpectralPath ? "spectral-path" : "per-film", s->node_count(), c.R.y,
                  c.T.y);
        worst_R = std::max(worst_R, std::abs(c.R.y));
        if (spec.rfind("hero", 0) == 0)
            hero_T = c.T.y;
        else
            worst_T = std::max(worst_T, std::abs(c.T.y - 1));
    }
    nb.expect_near("largest |Y_R| of a zero-thickness film over all schemes", worst_R, 0, 1e-6);
    nb.expect_near("largest |Y_T - 1| of a zero-thickness film, deterministic schemes", worst_T, 0, 1e-6);
    nb.expect_near("Y_T of a zero-thickness film, hero8:16", hero_T, 1, 0.01);
    const auto rgb2 = spectral::make_scheme("rgb2", options);
    const auto* rgb2_path = spectral::as_spectral_path(*rgb2);
    nb.expect_true("rgb2's nodes are the paper's 650, 610, 550, 510, 470, 430 nm",
                   rgb2_path && rgb2_path->nodes_nm() == std::vector<double>{650, 610, 550, 510, 470, 430});

    // %% [markdown]
    // ## What the schemes see
    //
    // First the colours themselves: the interference chart of notebook 2 (here n = 1.33) drawn by
    // a few schemes, 0–3000 nm at normal incidence. `rgb2` keeps the first orders recognisable
    // but its six wavelengths cannot follow the fringes of a thick film: past about 1 µm it shows
    // saturated colours where the true film has faded to pastel. `uniform41` and `lut` should
    // be indistinguishable from `full` here (their errors, below, are far under one ΔE00).

    // %%
    NB_CELL(nb);
    std::vector<double> th;
    for (int d = 0; d <= 3000; d += 2) th.push_back(d);
    const std::vector<std::string> shown = {"full", "rgb1", "rgb2", "uniform41", "hero8:16", "lut"};
    const auto chart = spectral::compute_chart(shown, th, {0}, options);
    std::vector<colour::XYZ> ref;
    for (const auto& row : chart.rows)
        if (row.scheme == "full")
            for (const auto& p : row.samples) ref.push_back(p.R);
    const double exposure = notebook::auto_exposure_stops(notebook::adapted_linear_rgb(ref, chart.white));
    viz::StripPanel strips;
    strips.title = "Reflected colour against thickness, per scheme (n = 1.33, normal incidence, D65)";
    strips.x_label = "film thickness (nm)";
    strips.x_max = 3000;
    for (const auto& row : chart.rows) {
        std::vector<colour::XYZ> xyz;
        for (const auto& p : row.samples) xyz.push_back(p.R);
        strips.strips.push_back(
            {row.scheme, notebook::display_colours(notebook::adapted_linear_rgb(xyz, chart.white), exposure)});
    }
    viz::Figure sf;
    sf.width = 1400;
    sf.height = 480;
    sf.panels = {strips};
    nb.figure(sf, "03_strips.png");
    for (const auto& row : chart.rows) {
        double mx = 0;
        for (const auto& p : row.samples) mx = std::max(mx, p.dE00_vs_full);
        nb.printf("%-10s max dE00 over 0-3000 nm: %.3g\n", row.scheme.c_str(), mx);
    }

    // %% [markdown]
    // ## The sampling study
    //
    // `spectral::run_sampling_study(config)` evaluates every scheme and `full` over a thickness ×
    // angle grid, computes ΔE00 of the reflected colour against `full` at every point,
    // summarises it per thickness band (mean, 95th percentile, max), and times each scheme
    // (one thread, median of repeats). We use the grid of the measurements in `docs/schemes.md`
    // — 0 to 5000 nm every 5 nm, at 0°, 30° and 60°, one film, D65, n = 1.33 — so its table is
    // what to expect. The study is deterministic (`hero8:16` draws from a fixed seed), so the
    // values should agree to the three significant digits the table prints: expect each within
    // 1 % (or 2·10⁻⁶ for the tiniest). Two expectations are independent of that table: `rgb2`
    // reaches ≈ 25 below 5 µm at normal incidence (stated before the study existed), and
    // `adaptive:1` guarantees ΔE00 ≤ 1 by construction.
    // (`--fast` only takes fewer timing repeats.)

    // %%
    NB_CELL(nb);
    spectral::StudyConfig config;
    config.schemes = specs;
    for (int d = 0; d <= 5000; d += 5) config.thicknesses_nm.push_back(d);
    config.angles_deg = {0, 30, 60};
    config.timing_repeats = nb.fast() ? 3 : 7;
    const spectral::StudyResult study = spectral::run_sampling_study(config);
    std::map<std::string, const spectral::SchemeResult*> by_name;
    nb.printf("%-14s %6s %9s | %-22s | %-22s | %-22s | %-22s | %8s\n", "scheme", "nodes", "ns/eval",
              "0-300 nm mean/p95/max", "300-1000 nm", "1000-2000 nm", "2000-5000 nm", "p95 all");
    for (const auto& s : study.schemes) {
        by_name[s.name] = &s;
        nb.printf("%-14s %6.1f %9.0f", s.name.c_str(), s.nodes_per_evaluation, s.time_ns_per_evaluation);
        for (const char* band : {"0-300", "300-1000", "1000-2000", "2000-5000"}) {
            const auto& b = s.dE00_R.bands.at(band);
            nb.printf(" | %6.3g %6.3g %7.3g", b.mean, b.p95, b.max);
        }
        nb.printf(" | %8.3g\n", s.dE00_R.all.p95);
    }

    // %% [markdown]
    // The table in `docs/schemes.md` ("ΔE00 per band at the default settings") gives the 95th
    // percentiles below; each printed value should match it.

    // %%
    NB_CELL(nb);
    const auto doc = [&](const std::string& scheme, const std::string& band, double expected) {
        const auto& s = *by_name.at(scheme);
        const double v = band == "all" ? s.dE00_R.all.p95 : s.dE00_R.bands.at(band).p95;
        nb.expect_near("p95 dE00 of " + scheme + " (" + band + ")", v, expected, std::max(0.01 * expected, 2e-6));
    };
    doc("rgb1", "all", 25.7);
    doc("rgb2", "0-300", 5.09);
    doc("rgb2", "300-1000", 11.9);
    doc("rgb2", "1000-2000", 19.7);
    doc("rgb2", "2000-5000", 23.6);
    doc("uniform41", "all", 0.58);
    doc("uniform41", "2000-5000", 1.17);
    doc("uniform81", "all", 0.0337);
    doc("hero8:16", "all", 9.85);
    doc("fourier", "all", 0.873);
    doc("fourier-table", "all", 4.1e-5);
    doc("lut", "all", 0.000154);
    doc("adaptive:1", "all", 0.373);
    nb.expect_between("max dE00 of rgb2 below 5 um at 0 deg (expected ~25)",
                      by_name.at("rgb2")->dE00_R.angles.at(0).max, 22, 28);
    nb.expect_between("max dE00 of adaptive:1 (its bound: 1)", by_name.at("adaptive:1")->dE00_R.all.max, 0, 1);

    // %% [markdown]
    // ## ΔE00 against thickness
    //
    // The same numbers as curves, at normal incidence. Read it from the bottom: `fourier-table`
    // and `lut` lie on the floor of the plot, below 10⁻⁴ almost everywhere (at 60°, between
    // its tabulated angles, `lut` rises to 4·10⁻⁴ — the table above); `uniform81` stays under 0.06;
    // `uniform41` is fine until a few µm and then starts to alias; `adaptive:1` is flat between
    // 0.1 and 0.5, under half its bound (each cell of its calibration is accepted at 0.5·TOL,
    // to cover the points between the calibration samples); `fourier`'s
    // Gaussian fits cost it about one ΔE00; `hero8:16` is noisy (128 random nodes per film);
    // `rgb1` and `rgb2` are wrong by 5–30 everywhere past the first order. A ΔE00 of 1 is about
    // the smallest difference an observer notices side by side.

    // %%
    NB_CELL(nb);
    viz::XYPanel de;
    de.title = "Colour error of each scheme against the 1 nm reference (normal incidence, n = 1.33, D65)";
    de.x_label = "film thickness (nm)";
    de.y_label = "dE00 vs full (log; values below 1e-4 drawn at 1e-4)";
    de.log_y = true;
    de.y_range = std::pair{1e-4, 100.0};
    de.legend_outside = true;
    size_t k = 0;
    for (const auto& s : study.schemes) {
        if (s.name == "full") continue;
        viz::Series line;
        line.label = s.name;
        for (const auto& p : s.points)
            if (p.angle_deg == 0) {
                line.x.push_back(p.thickness_nm);
                line.y.push_back(std::max(p.dE00_R, 1e-4));
            }
        viz::series_style(k++, line);
        line.width = 1.5f;
        de.series.push_back(line);
    }
    viz::Figure df;
    df.width = 1400;
    df.height = 600;
    df.panels = {de};
    nb.figure(df, "03_delta_e.png");

    // %% [markdown]
    // ## Time against error: the Pareto chart
    //
    // Each scheme is one point: its time per film evaluation (double precision, one thread, this
    // machine) against its 95th-percentile ΔE00 over the whole grid. The schemes worth having
    // lie on the lower-left front. Times depend on the machine and its load, so they are
    // printed, not checked (speed is measured by the benchmarks, `bench_schemes`):
    // `docs/schemes.md` measured `lut` and `fourier-table` at 46 and 70 ns against 1117 ns for
    // `full`, i.e. 16–24× faster. What is checked is accuracy: expect `hero8:16` to be far less
    // accurate than `uniform81` although it evaluates more nodes (128 against 81): random nodes
    // are noisy, and its 16 draws per film cost about as much as `full`.

    // %%
    NB_CELL(nb);
    const double t_full = by_name.at("full")->time_ns_per_evaluation;
    nb.printf("measured here: full / lut %.1fx, full / fourier-table %.1fx, full / rgb2 %.1fx\n",
              t_full / by_name.at("lut")->time_ns_per_evaluation,
              t_full / by_name.at("fourier-table")->time_ns_per_evaluation,
              t_full / by_name.at("rgb2")->time_ns_per_evaluation);
    nb.expect_between("p95 of hero8:16 / p95 of uniform81",
                      by_name.at("hero8:16")->dE00_R.all.p95 / by_name.at("uniform81")->dE00_R.all.p95, 10, 1e6);
    viz::XYPanel pareto;
    pareto.title = "Time against error (one film, 0-5000 nm x 0, 30, 60 deg)";
    pareto.x_label = "p95 dE00 against full (log; full drawn at 1e-4)";
    pareto.y_label = "time per evaluation (ns, log)";
    pareto.log_x = pareto.log_y = true;
    pareto.legend_outside = true;
    k = 0;
    for (const auto& s : study.schemes) {
        viz::Series pt;
        char label[96];
        std::snprintf(label, sizeof label, "%s: %.3g dE00, %.0f ns", s.name.c_str(), s.dE00_R.all.p95,
                      s.time_ns_per_evaluation);
        pt.label = label;
        pt.x = {std::max(s.dE00_R.all.p95, 1e-4)};
        pt.y = {s.time_ns_per_evaluation};
        pt.style = viz::Series::Style::Points;
        viz::series_style(k++, pt);
        pt.width = 10;
        pareto.series.push_back(pt);
    }
    pareto.notes = {"times: median of " + std::to_string(config.timing_repeats) +
                    " repeats, one thread, double precision"};
    viz::Figure pf;
    pf.width = 1200;
    pf.height = 640;
    pf.panels = {pareto};
    nb.figure(pf, "03_pareto.png");

    // %% [markdown]
    // ## Thick films: where each scheme breaks
    //
    // The design document makes four claims about thick films at normal incidence, which we
    // now check on a 1 nm grid from 0 to 20 µm (the criterion is the first thickness where
    // ΔE00 ≥ 0.5, the level of the `rgb2` claim):
    //
    // * `rgb2` exceeds 0.5 from about **14 nm** — its six wavelengths miss the colour of even
    //   the black film;
    // * sampling every 10 nm (`uniform41`) aliases from about **3.5 µm**, every 5 nm
    //   (`uniform81`) from about **10.6 µm**: the fringes in wavenumber get finer than the node
    //   spacing;
    // * the true colour itself washes out to the incoherent grey (`incoherent`, the phase
    //   average of notebook 1) from about **2.4 µm**: the last thickness where the two differ by
    //   0.5.
    //
    // The claims are round numbers, so expect each within ±15 % (the same tolerance as the
    // test `Study.IndependentClaimsAtNormalIncidenceReproduce`).

    // %%
    NB_CELL(nb);
    spectral::StudyConfig thick;
    thick.schemes = {"rgb2", "uniform41", "uniform81", "incoherent"};
    for (int d = 0; d <= 20000; ++d) thick.thicknesses_nm.push_back(d);
    thick.angles_deg = {0};
    thick.measure_time = false;
    const auto claims = spectral::run_sampling_study(thick);
    std::map<std::string, const spectral::SchemeResult*> c;
    for (const auto& s : claims.schemes) c[s.name] = &s;
    const auto first = [&](const std::string& s) { return c.at(s)->thresholds.at(0).first_above_nm.at(0.5); };
    nb.expect_near("rgb2: first dE00 >= 0.5 (nm)", first("rgb2"), 14, 0.15 * 14);
    nb.expect_near("uniform41: first dE00 >= 0.5 (nm)", first("uniform41"), 3500, 0.15 * 3500);
    nb.expect_near("uniform81: first dE00 >= 0.5 (nm)", first("uniform81"), 10600, 0.15 * 10600);
    nb.expect_near("incoherent: last dE00 >= 0.5 (nm)", c.at("incoherent")->thresholds.at(0).last_above_nm.at(0.5),
                   2400, 0.15 * 2400);
    viz::XYPanel tp;
    tp.title = "Thick films at normal incidence: aliasing of coarse sampling, wash-out to the incoherent grey";
    tp.x_label = "film thickness (nm)";
    tp.y_label = "dE00 vs full (log)";
    tp.log_y = true;
    tp.y_range = std::pair{1e-3, 100.0};
    k = 0;
    for (const auto& s : claims.schemes) {
        viz::Series line;
        line.label = s.name;
        for (const auto& p : s.points)
            if (int(p.thickness_nm) % 10 == 0) {
                line.x.push_back(p.thickness_nm);
                line.y.push_back(std::max(p.dE00_R, 1e-3));
            }
        viz::series_style(k++, line);
        line.width = 1.5f;
        tp.series.push_back(line);
    }
    viz::Series level;
    level.label = "dE00 = 0.5";
    level.x = {0, 20000};
    level.y = {0.5, 0.5};
    level.colour = std::array<double, 3>{0, 0, 0};
    level.dash = viz::Series::Dash::Dash;
    level.width = 1;
    tp.series.push_back(level);
    tp.legend_corner = viz::XYPanel::Corner::BottomRight;
    viz::Figure tf;
    tf.width = 1400;
    tf.height = 520;
    tf.panels = {tp};
    nb.figure(tf, "03_thick.png");
    // %% [end]
    return nb.finish();
}
