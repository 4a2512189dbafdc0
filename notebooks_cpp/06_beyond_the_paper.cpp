// Notebook 6 — beyond the paper: polarisation tracked against averaged through nested films,
// the dispersion of water, coherence and thick films.
// Run: build/bin/nb_06_beyond_the_paper --out DIR
#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include "colour/delta_e.h"
#include "figure.h"
#include "notebook.h"
#include "optics/ior.h"
#include "optics/thin_film.h"
#include "spectral/chart.h"
#include "spectral/study.h"

using namespace plateau;

int main(int argc, char** argv) {
    notebook::Notebook nb("06_beyond_the_paper", PLATEAU_NOTEBOOK_SOURCE, argc, argv);
    const double pi = std::numbers::pi;

    // %% [markdown]
    // # 6. Beyond the paper
    //
    // Almgren & Sullivan made three simplifications that a renderer of 1990 needed and one of
    // today can drop: they averaged the two polarisations at every film, gave water one
    // refractive index, and treated every film as coherent however thick. This notebook
    // measures what each costs.
    //
    // ## 1. Polarisation through nested films
    //
    // Reflection depends on polarisation: R_s ≠ R_p except at normal incidence. The paper
    // averages them at every film — the light leaving a film is treated as unpolarised again.
    // But light that passed one film obliquely *is* partly polarised (the p part is transmitted
    // better), and the next film treats it differently. Plateau can carry τ_s and τ_p separately
    // along a ray (`Polarisation::Tracked`) or average them (`Averaged`, the paper).
    //
    // A case with a closed form: **Brewster's angle**, θB = atan(n) = 53.06° for n = 1.33, where
    // R_p = 0 and T_p = 1 for every film. Take K = 4 films in the incoherent limit (no
    // interference, so thickness does not matter) with T_s = 2ab/(a² + b²) (a = cos θi,
    // b = n cos θt; notebook 1). Tracked, the p half passes untouched and the s half is
    // attenuated four times: **T = (1 + T_s⁴)/2**. Averaged, each film transmits (1 + T_s)/2 of
    // whatever arrives: **T = ((1 + T_s)/2)⁴**. `spectral::run_sampling_study` composes a stack
    // of `--stack K` films in a white environment; with the `incoherent` scheme both modes should
    // reproduce these formulas to rounding (1e-12).

    // %%
    NB_CELL(nb);
    const double n = 1.33, brewster_deg = std::atan(n) * 180 / pi;
    const auto inc = optics::thin_film_incoherent(std::cos(brewster_deg * pi / 180), n);
    nb.printf("Brewster angle %.4f deg: incoherent Ts = %.12f, Tp = %.3g\n", brewster_deg, inc.Ts, inc.Tp);
    const auto stack_T = [&](spectral::Polarisation mode) {
        spectral::StudyConfig c;
        c.schemes = {"incoherent"};
        c.thicknesses_nm = {500};
        c.angles_deg = {brewster_deg};
        c.stack = 4;
        c.polarisation = mode;
        c.measure_time = false;
        return spectral::run_sampling_study(c).schemes[0].points[0].T.y;
    };
    nb.expect_near("4 films at Brewster, tracked: Y_T", stack_T(spectral::Polarisation::Tracked),
                   (1 + std::pow(inc.Ts, 4)) / 2, 1e-12);
    nb.expect_near("4 films at Brewster, averaged: Y_T", stack_T(spectral::Polarisation::Averaged),
                   std::pow((1 + inc.Ts) / 2, 4), 1e-12);

    // %% [markdown]
    // Now real, interfering films. The study reports `polarisation_difference`: the ΔE00 between
    // `full` tracked and `full` averaged, over a thickness × angle grid (the first film at the
    // grid thickness, the others drawn uniformly in 0–1500 nm from a fixed seed). Expect:
    //
    // * one film: no difference at all (the unpolarised colour of one film is the mean of s
    //   and p either way) — below 1e-9;
    // * normal incidence: none for any stack (R_s = R_p) — below 1e-9;
    // * four films over 0–5000 nm × 0°, 45°, 70°: the values measured in `docs/schemes.md`
    //   ("Stacks and polarisation"): mean 1.42, p95 2.94, max 3.38, p95 2.11 at 45° and 3.09 at
    //   70° — deterministic, so within 1 % (the table's rounding);
    // * more films, more difference: the mean should grow with K, since every oblique film
    //   polarises the light a little more and the averaged model forgets it each time.

    // %%
    NB_CELL(nb);
    std::map<int, spectral::StudyResult> pol;  // by number of films
    for (int K : {1, 2, 4, 8}) {
        spectral::StudyConfig c;
        c.schemes = {"uniform41"};
        for (int d = 0; d <= 5000; d += 10) c.thicknesses_nm.push_back(d);
        c.angles_deg = {0, 45, 70};
        c.stack = K;
        c.polarisation = spectral::Polarisation::Tracked;
        c.measure_time = false;
        pol.emplace(K, spectral::run_sampling_study(c));
        const auto& d = pol.at(K).polarisation_difference;
        nb.printf(
            "K = %d films: tracked vs averaged dE00 mean %.3f, p95 %.3f, max %.3f (p95 at 45 deg %.3f, 70 deg %.3f)\n",
            K, d.all.mean, d.all.p95, d.all.max, d.angles.at(45).p95, d.angles.at(70).p95);
    }
    nb.expect_near("one film: max difference", pol.at(1).polarisation_difference.all.max, 0, 1e-9);
    nb.expect_near("normal incidence, 8 films: max difference", pol.at(8).polarisation_difference.angles.at(0).max, 0,
                   1e-9);
    const auto& d4 = pol.at(4).polarisation_difference;
    nb.expect_near("4 films: mean", d4.all.mean, 1.42, 0.0142);
    nb.expect_near("4 films: p95", d4.all.p95, 2.94, 0.0294);
    nb.expect_near("4 films: max", d4.all.max, 3.38, 0.0338);
    nb.expect_near("4 films: p95 at 45 deg", d4.angles.at(45).p95, 2.11, 0.0211);
    nb.expect_near("4 films: p95 at 70 deg", d4.angles.at(70).p95, 3.09, 0.0309);
    nb.expect_true("the mean difference grows with the number of films (1 < 2 < 4 < 8)",
                   pol.at(1).polarisation_difference.all.mean < pol.at(2).polarisation_difference.all.mean &&
                       pol.at(2).polarisation_difference.all.mean < d4.all.mean &&
                       d4.all.mean < pol.at(8).polarisation_difference.all.mean);

    // %% [markdown]
    // The difference point by point, for four films: we run the study once more with the
    // paper's averaging and compare the two references (`StudyResult::reference`, `full` in
    // each mode) ourselves — which must reproduce the study's own mean. Up to 3 ΔE00 is a
    // visible change of colour, made by nothing but the bookkeeping of polarisation.

    // %%
    NB_CELL(nb);
    spectral::StudyConfig avg = pol.at(4).config;
    avg.polarisation = spectral::Polarisation::Averaged;
    const auto averaged = spectral::run_sampling_study(avg);
    const auto& tracked = pol.at(4);
    viz::XYPanel pd;
    pd.title = "Polarisation tracked against averaged: 4 films in series, reflected colour";
    pd.x_label = "thickness of the first film (nm); the other three uniform in 0-1500 nm";
    pd.y_label = "dE00 (tracked vs averaged)";
    std::map<double, viz::Series> by_angle;
    double mean = 0;
    for (size_t i = 0; i < tracked.reference.size(); ++i) {
        const auto& t = tracked.reference[i];
        const auto& a = averaged.reference[i];
        const double de =
            colour::delta_E_CIE2000(colour::XYZ_to_Lab(t.R, tracked.white), colour::XYZ_to_Lab(a.R, averaged.white));
        mean += de / double(tracked.reference.size());
        by_angle[t.angle_deg].x.push_back(t.thickness_nm);
        by_angle[t.angle_deg].y.push_back(de);
    }
    nb.expect_near("mean of our own point-by-point dE00 (= the study's)", mean, d4.all.mean, 1e-9);
    size_t k = 0;
    for (auto& [angle, s] : by_angle) {
        if (angle == 0) continue;
        s.label = std::to_string(int(angle)) + " deg";
        viz::series_style(k++, s);
        s.width = 1.5f;
        pd.series.push_back(s);
    }
    viz::Figure pf;
    pf.width = 1400;
    pf.height = 440;
    pf.panels = {pd};
    nb.figure(pf, "06_polarisation.png");

    // %% [markdown]
    // ## 2. The dispersion of water
    //
    // Water's index falls through the visible spectrum. Plateau's `water` model is the Sellmeier
    // fit of Daimon & Masumura (Appl. Opt. 46, 3811, 2007) at 20 °C,
    // `optics::water_ior_Daimon2007(λ)`. Expect the values refractiveindex.info lists for that
    // fit: n = 1.3334 at the helium d line (587.56 nm) and an Abbe number
    // V_d = (n_d − 1)/(n_F − n_C) = 55.76 (F = 486.13 nm, C = 656.27 nm). (The textbook
    // n_D = 1.33299 is relative to air; the fit is relative to vacuum, larger by n_air ≈ 1.0003.)

    // %%
    NB_CELL(nb);
    const auto nw = optics::water_ior_Daimon2007;
    nb.expect_near("n(587.56 nm)", nw(587.56), 1.3334, 1e-4);
    nb.expect_near("Abbe number V_d", (nw(587.56) - 1) / (nw(486.13) - nw(656.27)), 55.76, 0.05);
    nb.printf("n(400) = %.5f, n(550) = %.5f, n(700) = %.5f\n", nw(400), nw(550), nw(700));

    // %% [markdown]
    // What does dispersion do to the colours? Compare the chart of dispersive water with that
    // of a constant index n_D = n(589.3 nm), the usual "1.333". Two effects:
    //
    // * the **amplitude**: r = (n − 1)/(n + 1) is larger in the blue, so even a thick film's
    //   washed-out grey is slightly bluish. The incoherent limit of water should have b* < 0,
    //   and thick films (3–5 µm) should differ from the constant-index chart by about the ΔE00
    //   between the two incoherent greys (within 20 %);
    // * the **phase** 4π n(λ) d/λ: at 1 µm the blue fringes are displaced by
    //   4π · 1000 · (n(400) − n_D)/400 ≈ 0.3 rad, so between 300 and 1000 nm expect differences
    //   above 1 ΔE00 somewhere — visible.

    // %%
    NB_CELL(nb);
    spectral::SchemeOptions water, constant;
    water.ior = optics::IorModel::water();
    constant.ior = optics::IorModel::constant(nw(589.3));
    std::vector<double> th;
    for (int d = 0; d <= 5000; d += 5) th.push_back(d);
    const auto cw = spectral::compute_chart({"full"}, th, {0}, water);
    const auto cc = spectral::compute_chart({"full"}, th, {0}, constant);
    const auto gw = spectral::compute_chart({"incoherent"}, {1000.0}, {0}, water).rows[0].samples[0].lab_R;
    const auto gc = spectral::compute_chart({"incoherent"}, {1000.0}, {0}, constant).rows[0].samples[0].lab_R;
    const double grey_de = colour::delta_E_CIE2000(gw, gc);
    nb.expect_between("b* of water's incoherent grey", gw.b, -100, 0);
    viz::Series dseries;
    double thick_mean = 0, mid_max = 0;
    int thick_n = 0;
    for (size_t i = 0; i < th.size(); ++i) {
        const double de = colour::delta_E_CIE2000(cw.rows[0].samples[i].lab_R, cc.rows[0].samples[i].lab_R);
        dseries.x.push_back(th[i]);
        dseries.y.push_back(de);
        if (th[i] >= 3000) {
            thick_mean += de;
            ++thick_n;
        }
        if (th[i] >= 300 && th[i] <= 1000) mid_max = std::max(mid_max, de);
    }
    thick_mean /= thick_n;
    nb.printf("dE00 between the incoherent greys of water and of n_D: %.3f\n", grey_de);
    nb.expect_near("mean dE00 water vs n_D, 3-5 um", thick_mean, grey_de, 0.2 * grey_de);
    nb.expect_between("max dE00 water vs n_D, 300-1000 nm", mid_max, 1, 100);
    viz::XYPanel np;
    np.title = "Refractive index of water, 20 C (Daimon & Masumura 2007)";
    np.x_label = "wavelength (nm)";
    np.y_label = "n";
    viz::Series ns;
    ns.label = "water_ior_Daimon2007";
    for (int l = 380; l <= 780; ++l) {
        ns.x.push_back(l);
        ns.y.push_back(nw(l));
    }
    ns.colour = std::array<double, 3>{0.1, 0.3, 0.8};
    np.series = {ns};
    viz::XYPanel dp;
    dp.title = "Colour difference: dispersive water against a constant n_D (normal incidence, full)";
    dp.x_label = "film thickness (nm)";
    dp.y_label = "dE00";
    dseries.label = "water vs n = " + std::to_string(nw(589.3)).substr(0, 6);
    dseries.colour = std::array<double, 3>{0.8, 0.3, 0.1};
    viz::Series grey;
    grey.label = "dE00 between the two incoherent greys";
    grey.x = {0, 5000};
    grey.y = {grey_de, grey_de};
    grey.dash = viz::Series::Dash::Dash;
    grey.colour = std::array<double, 3>{0, 0, 0};
    grey.width = 1;
    dp.series = {dseries, grey};
    viz::Figure wf;
    wf.width = 1400;
    wf.height = 700;
    wf.panels = {np, dp};
    nb.figure(wf, "06_water.png");

    // %% [markdown]
    // Dispersion also tests the schemes. Path schemes evaluate n(λ_k) at each node and stay
    // exact; `lut` tabulates the exact integrals, so it should stay as accurate as with a
    // constant index; the Fourier schemes need one index per colour channel (their series are in
    // the phase), an approximation. Expect the measurements of `docs/schemes.md` (`--ior water`,
    // 0–5000 nm × 0°, 30°, 60°): `fourier` p95 1.4 and max 3.2, `fourier-table` p95 0.86 and
    // max 2.1 (within 5 %: the document rounds to two digits), `adaptive:1` below its bound of 1,
    // and `lut` p95 0.00015. (With `--fast` the `lut` row is skipped: building its table with a
    // dispersive index takes about 5 s.)

    // %%
    NB_CELL(nb);
    spectral::StudyConfig ws;
    ws.schemes = {"fourier", "fourier-table", "adaptive:1"};
    if (!nb.fast()) ws.schemes.push_back("lut");
    ws.thicknesses_nm = th;
    ws.angles_deg = {0, 30, 60};
    ws.options = water;
    ws.measure_time = false;
    const auto wr = spectral::run_sampling_study(ws);
    std::map<std::string, const spectral::SchemeResult*> w;
    for (const auto& s : wr.schemes) {
        w[s.name] = &s;
        nb.printf("%-14s water: p95 %.4g, max %.4g\n", s.name.c_str(), s.dE00_R.all.p95, s.dE00_R.all.max);
    }
    nb.expect_near("fourier p95", w.at("fourier")->dE00_R.all.p95, 1.4, 0.05 * 1.4);
    nb.expect_near("fourier max", w.at("fourier")->dE00_R.all.max, 3.2, 0.05 * 3.2);
    nb.expect_near("fourier-table p95", w.at("fourier-table")->dE00_R.all.p95, 0.86, 0.05 * 0.86);
    nb.expect_near("fourier-table max", w.at("fourier-table")->dE00_R.all.max, 2.1, 0.05 * 2.1);
    nb.expect_between("adaptive:1 max (bound 1)", w.at("adaptive:1")->dE00_R.all.max, 0, 1);
    if (!nb.fast()) nb.expect_near("lut p95", w.at("lut")->dE00_R.all.p95, 0.000155, 0.05 * 0.000155);

    // %% [markdown]
    // ## 3. Coherence and thick films
    //
    // White light is a mixture of wavelengths, and a colour is an average over them weighted
    // by the colour-matching functions, which are about 100 nm wide. A film's fringes in
    // wavenumber have period 1/(2 n d); once many fringes fit under one colour-matching
    // function (Δσ ≈ 100 nm/(555 nm)² = 3·10⁻⁴ nm⁻¹, one fringe at d ≈ 1.2 µm), the colour is the
    // phase average: the incoherent limit of notebook 1. Notebook 3 found that at normal
    // incidence `full` stays within 0.5 ΔE00 of `incoherent` from 2.4 µm on, and that
    // `uniform41` (10 nm steps) starts to alias at 3.6 µm. So a shortcut should be safe: take the
    // incoherent limit above 3 µm (`SchemeOptions::incoherent_above_nm`, `--incoherent-above`)
    // and sample below. **Expect `uniform41` with the shortcut at 3000 nm to stay below 0.5
    // ΔE00 everywhere from 0 to 20 µm at normal incidence** — where without it, it reaches 20.
    //
    // At 60° the path in the film is shorter (cos θt = 0.759), so the colour washes out later
    // — at least 2.4 µm/0.759 = 3.2 µm, and later still because the reflection is stronger
    // (larger r², more visible fringes). Expect the last thickness where `full` and `incoherent`
    // differ by 0.5 beyond 3.2 µm at 60°, and therefore the same 3000 nm shortcut to *fail*
    // there (max above 0.5): a threshold in thickness must depend on the angle. (In the figure,
    // above 3 µm the shortcut's curves lie on the incoherent ones: they are the same colour.)

    // %%
    NB_CELL(nb);
    spectral::StudyConfig tc;
    tc.schemes = {"uniform41", "incoherent"};
    for (int d = 0; d <= 20000; d += nb.fast() ? 2 : 1) tc.thicknesses_nm.push_back(d);
    tc.angles_deg = {0, 60};
    tc.options.incoherent_above_nm = 3000;
    tc.measure_time = false;
    const auto tr = spectral::run_sampling_study(tc);
    const auto& u41 = tr.schemes[0];
    const auto& incoh = tr.schemes[1];
    nb.expect_between("uniform41 + incoherent above 3 um: max dE00 at 0 deg, 0-20 um", u41.dE00_R.angles.at(0).max, 0,
                      0.5);
    const double last60 = incoh.thresholds.at(60).last_above_nm.at(0.5);
    const double cos_t60 = optics::cos_refracted(std::cos(60 * pi / 180), 1.33);
    nb.expect_between("60 deg: last thickness where full and incoherent differ by 0.5 (nm)", last60, 2413 / cos_t60,
                      20000);
    nb.expect_between("uniform41 + incoherent above 3 um: max dE00 at 60 deg", u41.dE00_R.angles.at(60).max, 0.5, 100);
    viz::XYPanel tp;
    tp.title = "Thick films: full against the incoherent limit, and uniform41 with the shortcut above 3000 nm";
    tp.x_label = "film thickness (nm)";
    tp.y_label = "dE00 vs full (log)";
    tp.log_y = true;
    tp.y_range = std::pair{1e-3, 100.0};
    k = 0;
    for (const auto* s : {&incoh, &u41})
        for (double angle : {0.0, 60.0}) {
            viz::Series line;
            line.label = (s == &u41 ? std::string("uniform41 + incoherent above 3000 nm") : std::string("incoherent")) +
                         ", " + std::to_string(int(angle)) + " deg";
            for (const auto& p : s->points)
                if (p.angle_deg == angle && int(p.thickness_nm) % 10 == 0) {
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
    viz::Figure tf;
    tf.width = 1400;
    tf.height = 500;
    tf.panels = {tp};
    nb.figure(tf, "06_thick.png");

    // %% [markdown]
    // Finally, even the reference has a limit. `full` samples every 1 nm, so it too aliases once
    // the phase advances by 2π between neighbouring nodes: Δφ = 4π n d Δλ/λ² = 2π, i.e.
    // d = λ²/(2 n Δλ) — 54 µm at 380 nm, 114 µm at 550 nm (`docs/schemes.md`, Limitations).
    // There `full` shows a false revival of colour, while a 0.1 nm sampling (`uniform4001`)
    // still sees the incoherent grey. Expect at 40 µm all three to agree (ΔE00 < 0.1), and at
    // d = 550²/(2 · 1.33) = 113.7 µm `full` to be off by more than 1 ΔE00 from both.

    // %%
    NB_CELL(nb);
    for (double d : {40000.0, 550.0 * 550.0 / (2 * 1.33)}) {
        const auto ch = spectral::compute_chart({"uniform4001", "incoherent"}, {d}, {0}, spectral::SchemeOptions{});
        const double fine = ch.rows[0].samples[0].dE00_vs_full, grey_full = ch.rows[1].samples[0].dE00_vs_full;
        char label[80];
        std::snprintf(label, sizeof label, "d = %.1f um: dE00(full, uniform4001)", d / 1000);
        if (d < 50000) {
            nb.expect_between(label, fine, 0, 0.1);
            nb.expect_between("             dE00(full, incoherent)", grey_full, 0, 0.1);
        } else {
            nb.expect_between(label, fine, 1, 100);
            nb.expect_between("             dE00(full, incoherent)", grey_full, 1, 100);
        }
    }
    // %% [end]
    return nb.finish();
}
