// Notebook 7 — films that drain: the drainage model against the similarity solutions of
// vertical films and the closed form at the top of a bubble, and a draining bubble's colours.
// Run: build/bin/nb_07_drainage --out DIR
#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "figure.h"
#include "geometry/cluster.h"
#include "geometry/cluster_factory.h"
#include "nb_colour.h"
#include "notebook.h"
#include "spectral/chart.h"
#include "thickness/drainage.h"

using namespace plateau;

namespace {

/// A flat vertical film W × H (world units) in the plane z = 0, nx × ny cells of two triangles
/// each; interior vertices jittered by up to `jitter` of a cell (an irregular mesh).
geometry::TriangleMesh vertical_film(double W, double H, int nx, int ny, double jitter) {
    geometry::TriangleMesh m;
    std::mt19937 rng(1);
    std::uniform_real_distribution<double> u(-jitter, jitter);
    for (int j = 0; j <= ny; ++j)
        for (int i = 0; i <= nx; ++i) {
            double x = W * i / nx, y = H * j / ny;
            if (i > 0 && i < nx && j > 0 && j < ny) x += u(rng) * W / nx, y += u(rng) * H / ny;
            m.positions.push_back({x, y, 0});
            m.normals.push_back({0, 0, 1});
            m.vertex_film.push_back(0);
        }
    const auto id = [&](int i, int j) { return j * (nx + 1) + i; };
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
            m.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
            m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
        }
    m.triangle_film.assign(m.triangles.size(), 0);
    m.triangle_front.assign(m.triangles.size(), 1);
    m.triangle_back.assign(m.triangles.size(), 0);
    return m;
}

}  // namespace

int main(int argc, char** argv) {
    notebook::Notebook nb("07_drainage", PLATEAU_NOTEBOOK_SOURCE, argc, argv);

    // %% [markdown]
    // # 7. Films that drain
    //
    // The paper gave its films noise for a thickness, "since we know of no good physical model
    // for expecting particular thicknesses at particular points of the film". Such a model is
    // classical: a soap film is a thin sheet of liquid that gravity pulls down between its two
    // surfactant-laden interfaces. In the lubrication approximation the thickness h obeys
    //
    //     ∂h/∂t + ∇_s · ( M(h) ρ g_t ) = −E,   M(h) = (h³ + 6 b h²) / (12 μ),   h ≥ h_black
    //
    // on each film, g_t the part of gravity along the film, b the interfacial slip (b = 0: the
    // immobile, "rigid" interfaces of Mysels, Shinoda & Frankel, *Soap Films: Studies of Their
    // Thinning*, 1959; b > 0 partially mobile ones, Schwartz & Roy, J. Colloid Interface Sci.
    // 218, 1999), E evaporation, Plateau borders as sinks at the films' edges, and the black film
    // h_black (common black film ≈ 30 nm, Newton black film ≈ 5 nm) where thinning stops.
    // `thickness::DrainageField` solves it on the films' own meshes with vertex-centred finite
    // volumes, limited MUSCL fluxes and SSP Runge–Kutta 2 under a step rule (docs/design.md §5.1).
    //
    // This notebook holds the solver against what is known exactly — the similarity solutions
    // of a vertical film, the thinning law at the top of a bubble, the liquid balance — and then
    // looks at the colours of a draining bubble.
    //
    // ## 1. The vertical film: rigid interfaces
    //
    // A film 10 mm tall, uniform h0 = 2 µm at t = 0, nothing entering at the top, a Plateau
    // border at the bottom. With z measured down from the top, h_t + (K h³)_z = 0, K = ρg/(12μ)
    // = 8.18·10⁵ m⁻¹s⁻¹ for water. Characteristics dz/dt = 3Kh² leave the top corner with every
    // thickness below h0: **h = sqrt(z / (3Kt))** wherever z < 3Kh0²t — the classical rigid-film
    // profile (Mysels et al. 1959; Schwartz & Roy 1999). Expect the solver within 1 % of it
    // below the top fifth of the film once the whole film is in the fan (t ≥ 4000 s here), on a
    // mesh whose vertices are jittered by a quarter of a cell.

    // %%
    NB_CELL(nb);
    thickness::ThicknessParams flat;
    flat.model = thickness::ThicknessModel::Drainage;
    flat.drainage.unit_m = 0.001;  // world units: millimetres
    flat.drainage.initial_nm = 2000;
    flat.drainage.floor_nm = 5;
    const double H = 10;
    const auto film_mesh = vertical_film(2, H, 6, 100, 0.25);
    const double K =
        flat.drainage.density_kg_m3 * flat.drainage.gravity_m_s2 / (12 * flat.drainage.viscosity_mPa_s * 1e-3);
    nb.printf("K = rho g / (12 mu) = %.4g 1/(m s); %zu vertices\n", K, film_mesh.vertex_count());
    viz::XYPanel fp;
    fp.title = "A vertical film with rigid interfaces: the solver (points) and sqrt(z / (3 K t)) (lines)";
    fp.x_label = "depth below the top z (mm)";
    fp.y_label = "thickness (nm)";
    fp.log_y = true;
    {
        const thickness::DrainageField field(film_mesh, flat, std::vector<double>(film_mesh.vertex_count(), 2000));
        size_t k = 0;
        for (double t : {400.0, 4000.0, 40000.0}) {
            const auto s = field.solve(t);
            viz::Series pts, exact;
            double worst = 0;
            for (size_t v = 0; v < film_mesh.vertex_count(); ++v) {
                const double z = H - film_mesh.positions[v].y;  // mm
                if (std::abs(film_mesh.positions[v].x - 1) < 0.2) {
                    pts.x.push_back(z);
                    pts.y.push_back(s->thickness_nm[v]);
                }
                if (z >= 0.2 * H)
                    worst =
                        std::max(worst, std::abs(s->thickness_nm[v] / (std::sqrt(z * 1e-3 / (3 * K * t)) * 1e9) - 1));
            }
            for (int i = 1; i <= 200; ++i) {
                const double z = H * i / 200;
                exact.x.push_back(z);
                exact.y.push_back(std::min(2000.0, std::sqrt(z * 1e-3 / (3 * K * t)) * 1e9));
            }
            pts.label = "t = " + std::to_string(int(t)) + " s";
            pts.style = viz::Series::Style::Points;
            viz::series_style(k, pts);
            pts.width = 4;
            viz::series_style(k++, exact);
            exact.label = "";
            exact.width = 1.5f;
            fp.series.push_back(pts);
            fp.series.push_back(exact);
            const bool late = 3 * K * 4e-12 * t > 3 * H * 1e-3;
            nb.printf("t = %6.0f s: %ld steps, worst relative error below 0.2 H: %.4f%s\n", t, s->steps, worst,
                      late ? "" : " (early: the top of the film is still in the fan's corner)");
            if (late) nb.expect_between("t = " + std::to_string(int(t)) + " s: worst relative error", worst, 0, 0.01);
        }
    }
    viz::Figure ff;
    ff.width = 1400;
    ff.height = 480;
    ff.panels = {fp};
    nb.figure(ff, "07_rigid_film.png");

    // %% [markdown]
    // ## 2. The vertical film: mobile interfaces and the black film
    //
    // With slip b the flux is K(h³ + 6bh²), and the fan is f'(h) = K(3h² + 12bh) = z/t:
    // **h = (−12bK + sqrt(144b²K² + 12Kz/t)) / (6K)**. The floor h_b cuts it: the black film
    // fills z < f'(h_b) t, a front moving down at the constant speed K(3h_b² + 12bh_b). Mobile
    // films drain far faster than rigid ones (the rigid film's profile at the same time is drawn
    // for comparison) — Mysels' "mobile" films, whose black film grows from the top within
    // minutes, against the "rigid" films that stay coloured for hours. Expect the profile within
    // 1 % ahead of the front, the black film at the floor to 1 %, and the front where the closed
    // form puts it (within 5 % of the film's height: a limited scheme smears a kink over a few
    // cells).

    // %%
    NB_CELL(nb);
    thickness::ThicknessParams mobile = flat;
    mobile.drainage.initial_nm = 5000;
    mobile.drainage.slip_nm = 2000;
    const double b = 2000e-9, hb = 5e-9, tm = 20000, Hm = H * 1e-3;
    const double front_mm = K * (3 * hb * hb + 12 * b * hb) * tm * 1e3;
    viz::XYPanel mp;
    mp.title = "Slip b = 2 um, t = 20000 s: the solver (points), the similarity solution (line), the rigid film";
    mp.x_label = "depth below the top z (mm)";
    mp.y_label = "thickness (nm)";
    mp.log_y = true;
    {
        const thickness::DrainageField field(film_mesh, mobile, std::vector<double>(film_mesh.vertex_count(), 5000));
        thickness::ThicknessParams rigid_p = mobile;
        rigid_p.drainage.slip_nm = 0;
        const thickness::DrainageField rigid(film_mesh, rigid_p, std::vector<double>(film_mesh.vertex_count(), 5000));
        const auto s = field.solve(tm);
        const auto r = rigid.solve(tm);
        viz::Series pts, exact, rpts;
        double worst = 0, black_worst = 0, front_seen = 0;
        for (size_t v = 0; v < film_mesh.vertex_count(); ++v) {
            const double z = H - film_mesh.positions[v].y;
            const double h = s->thickness_nm[v];
            if (std::abs(film_mesh.positions[v].x - 1) < 0.2) {
                pts.x.push_back(z);
                pts.y.push_back(h);
                rpts.x.push_back(z);
                rpts.y.push_back(r->thickness_nm[v]);
            }
            if (h < 5.05) front_seen = std::max(front_seen, z);
            if (z < front_mm - 0.05 * H) black_worst = std::max(black_worst, std::abs(h / 5 - 1));
            if (z > front_mm + 0.1 * H) {
                const double zm = z * 1e-3;
                const double ex = (-12 * b * K + std::sqrt(144 * b * b * K * K + 12 * K * zm / tm)) / (6 * K);
                worst = std::max(worst, std::abs(h * 1e-9 / ex - 1));
            }
        }
        for (int i = 1; i <= 200; ++i) {
            const double zm = Hm * i / 200;
            const double ex = (-12 * b * K + std::sqrt(144 * b * b * K * K + 12 * K * zm / tm)) / (6 * K);
            exact.x.push_back(zm * 1e3);
            exact.y.push_back(std::max(5.0, ex * 1e9));
        }
        pts.label = "slip 2 um (solver)";
        exact.label = "slip 2 um (similarity solution, floored)";
        rpts.label = "rigid, same time (solver)";
        viz::series_style(0, pts);
        pts.style = viz::Series::Style::Points;
        pts.width = 4;
        viz::series_style(0, exact);
        exact.width = 1.5f;
        viz::series_style(1, rpts);
        rpts.style = viz::Series::Style::Points;
        rpts.width = 4;
        mp.series = {pts, exact, rpts};
        mp.legend_corner = viz::XYPanel::Corner::BottomRight;
        nb.printf("%ld steps; black front: closed form %.3f mm, solver %.3f mm below the top\n", s->steps, front_mm,
                  front_seen);
        nb.expect_between("worst relative error ahead of the front", worst, 0, 0.01);
        nb.expect_between("black film: worst relative departure from the floor", black_worst, 0, 0.01);
        nb.expect_near("black front position (mm)", front_seen, front_mm, 0.05 * H);
    }
    viz::Figure mf;
    mf.width = 1400;
    mf.height = 480;
    mf.panels = {mp};
    nb.figure(mf, "07_mobile_film.png");

    // %% [markdown]
    // ## 3. A bubble: the liquid balance and the thinning of its top
    //
    // On a sphere of radius R drained from a uniform thickness, h depends on the polar angle θ
    // only, and at the top (θ = 0, where h_θ = 0) the equation reduces exactly to an ordinary
    // differential equation: **dh/dt = −2 f(h) / R**, f(h) = K(h³ + 6bh²) − f(h_black) — for
    // rigid interfaces without a floor, h_top = h0 / sqrt(1 + 4Kh0²t/R). We integrate the ODE
    // with a fine fourth-order Runge–Kutta and compare the solver's top vertex for a bubble 2 cm
    // across (the tessellation's own poles lie on the horizontal axis, so the top is an ordinary
    // cell). Expect agreement within 1 % (the top cell's average over its area is the only
    // departure). A closed bubble has no border: with drops disabled its liquid must stay the
    // same to rounding, 1e-9 relative.

    // %%
    NB_CELL(nb);
    const auto bubble = geometry::make_cluster("bubble", {});
    const double R = 0.01;
    for (double slip : {0.0, 5000.0}) {
        thickness::ThicknessParams p;
        p.model = thickness::ThicknessModel::Drainage;
        p.drainage.unit_m = R;
        p.drainage.initial_nm = slip > 0 ? 1000 : 2000;
        p.drainage.slip_nm = slip;
        p.drainage.drip_nm = 0;
        p.drainage.mesh_resolution = nb.fast() ? 24 : 0;
        const auto field = thickness::make_drainage_field(*bubble, p);
        const auto& mesh = field->mesh();
        size_t top = 0;
        for (size_t v = 0; v < mesh.vertex_count(); ++v)
            if (mesh.positions[v].y > mesh.positions[top].y) top = v;
        const double bs = slip * 1e-9, floor = p.drainage.floor_nm * 1e-9;
        const auto F = [&](double h) { return K * h * h * (h + 6 * bs); };
        const auto rate = [&](double h) { return -2 * (F(h) - F(floor)) / R; };
        double h = p.drainage.initial_nm * 1e-9, t = 0;
        const double dt = 0.01;
        nb.printf("%s, h0 = %.0f nm, %zu vertices:\n", slip > 0 ? "slip 5 um" : "rigid", p.drainage.initial_nm,
                  mesh.vertex_count());
        for (double at : slip > 0 ? std::vector<double>{60, 300, 1000} : std::vector<double>{1000, 3000, 10000}) {
            while (t < at - 1e-9) {
                const double k1 = rate(h), k2 = rate(h + 0.5 * dt * k1), k3 = rate(h + 0.5 * dt * k2),
                             k4 = rate(h + dt * k3);
                h += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
                t += dt;
            }
            const auto s = field->solve(at);
            const double got = s->thickness_nm[top], want = h * 1e9;
            nb.printf("  t = %5.0f s: top %.2f nm, ODE %.2f nm (relative %.2e); liquid %.12g of %.12g mm3\n", at, got,
                      want, got / want - 1, s->volume_m3 * 1e9, field->initial_volume_m3() * 1e9);
            nb.expect_between("top thickness / ODE - 1", std::abs(got / want - 1), 0, 0.01);
            nb.expect_between("liquid kept (relative change)", std::abs(s->volume_m3 / field->initial_volume_m3() - 1),
                              0, 1e-9);
        }
    }

    // %% [markdown]
    // The two laws show why Mysels' rigid films and mobile films look so different: at the
    // top of a 2 cm bubble the rigid law h = sqrt(R/(4Kt)) reaches 100 nm (first-order white)
    // after R/(4K h²) ≈ 3·10⁵ s — days — while with a slip of 5 µm the h² term dominates,
    // dh/dt ≈ −12Kbh²/R, and 100 nm comes after about R/(12Kbh) ≈ 2000 s. Real bubbles blow
    // black within minutes: their interfaces are mobile, and marginal regeneration (thin film
    // pulled out of the borders) speeds them further, which this model does not include.

    // %%
    NB_CELL(nb);
    const double t_rigid = R / (4 * K * 1e-14), t_mobile = R / (12 * K * 5e-6 * 1e-7);
    nb.printf("100 nm at the top: rigid after %.3g s (%.1f days), slip 5 um after about %.0f s\n", t_rigid,
              t_rigid / 86400, t_mobile);
    nb.expect_near("rigid: R / (4 K h^2) in days", t_rigid / 86400, 3.54, 0.01);

    // %% [markdown]
    // ## 4. A draining bubble's colours
    //
    // The `draining-bubble` preset starts from the noise field of the paper (swirls of
    // 200–900 nm, thicker below), with a slip of 5 µm, slow evaporation (0.1 nm/s) and the common
    // black film (30 nm) as the floor. Along the front meridian, from the top to the bottom, we
    // read the thickness at the three times of the README's renders and colour it with the 1 nm
    // reference at normal incidence. What photographs of draining bubbles and films show
    // (Mysels et al. 1959; the horizontal fringes that descend in Monier et al., "Self-similar
    // and universal dynamics in drainage of mobile soap films", 2024), and what to expect here:
    //
    // * the colour bands become horizontal and move down: the depth at which the film first
    //   exceeds 250 nm (first-order magenta) grows with time;
    // * the top thins to the black film, which then grows downward: the share of the meridian
    //   at the floor is 0 at first and grows once the top has reached the floor;
    // * the liquid is accounted for: what the film holds plus what evaporated and dripped off
    //   the bottom equals the initial liquid, to 1e-9.

    // %%
    NB_CELL(nb);
    thickness::ThicknessParams dp = thickness::parse_thickness_params(
        "model=drainage,initial=noise,seed=3,slip_nm=5000,floor_nm=30,evaporation_nm_s=0.1,unit_m=0.01", "preset");
    if (nb.fast()) dp.drainage.mesh_resolution = 24;
    const auto drain = thickness::make_drainage_field(*bubble, dp);
    const std::vector<double> times{60, 780, 1500};
    const int samples = 400;
    std::vector<std::vector<double>> meridian;
    std::vector<double> black_share, depth250;
    viz::XYPanel tp;
    tp.title = "Thickness along the front meridian of the draining bubble";
    tp.x_label = "arc from the top (fraction of the meridian)";
    tp.y_label = "thickness (nm)";
    tp.log_y = true;
    for (size_t k = 0; k < times.size(); ++k) {
        const auto s = drain->solve(times[k]);
        std::vector<double> h(samples);
        viz::Series line;
        int at_floor = 0;
        double d250 = -1;
        for (int i = 0; i < samples; ++i) {
            const double theta = std::numbers::pi * (i + 0.5) / samples;  // from the top
            h[size_t(i)] = drain->thickness_nm(0, {0, std::cos(theta), std::sin(theta)}, *s);
            line.x.push_back((i + 0.5) / samples);
            line.y.push_back(h[size_t(i)]);
            if (h[size_t(i)] < dp.drainage.floor_nm + 1) ++at_floor;
            if (d250 < 0 && h[size_t(i)] > 250) d250 = (i + 0.5) / samples;
        }
        const double balance =
            (s->volume_m3 + s->evaporated_m3 + s->dripped_m3 + s->drained_m3) / drain->initial_volume_m3() - 1;
        nb.printf("%s\n  black film over %.1f %% of the meridian; first above 250 nm at %.3f of it\n",
                  thickness::describe_state(*s, drain->initial_volume_m3()).c_str(), 100.0 * at_floor / samples, d250);
        nb.expect_between("liquid balance (relative)", std::abs(balance), 0, 1e-9);
        black_share.push_back(double(at_floor) / samples);
        depth250.push_back(d250);
        meridian.push_back(std::move(h));
        line.label = "t = " + std::to_string(int(times[k])) + " s";
        viz::series_style(k, line);
        tp.series.push_back(line);
    }
    nb.expect_near("no black film at 60 s (share of the meridian)", black_share[0], 0, 0);
    nb.expect_true("the top thins to the black film (top at 60 s > 780 s > 1500 s = the floor)",
                   meridian[0][0] > meridian[1][0] && meridian[1][0] > meridian[2][0] &&
                       meridian[2][0] < dp.drainage.floor_nm + 1);
    // Once it has appeared, the black film grows downward.
    std::vector<double> grow;
    for (double t : {1200.0, 1350.0, 1500.0}) {
        const auto s = drain->solve(t);
        int at_floor = 0;
        for (int i = 0; i < samples; ++i) {
            const double theta = std::numbers::pi * (i + 0.5) / samples;
            if (drain->thickness_nm(0, {0, std::cos(theta), std::sin(theta)}, *s) < dp.drainage.floor_nm + 1)
                ++at_floor;
        }
        grow.push_back(double(at_floor) / samples);
        nb.printf("t = %.0f s: black film over %.1f %% of the meridian\n", t, 100 * grow.back());
    }
    nb.expect_true("the black film grows (1200 s < 1350 s < 1500 s)", grow[0] < grow[1] && grow[1] < grow[2]);
    nb.expect_true("the 250 nm band moves down (60 s < 780 s < 1500 s)",
                   depth250[0] < depth250[1] && depth250[1] < depth250[2]);

    // %% [markdown]
    // The colours: each strip is the meridian from the top (left) to the bottom (right), the
    // reflected colour of its thickness at normal incidence under D65 (`full`), all three
    // exposed alike. The bands of the first strip still carry the noise; by 780 s they are
    // horizontal and the top is the silver-white of the first order; by 1500 s the top third
    // is black film and the coloured bands are crowded near the bottom, as in the photographs.

    // %%
    NB_CELL(nb);
    std::vector<double> all_h;
    for (const auto& m : meridian) all_h.insert(all_h.end(), m.begin(), m.end());
    spectral::SchemeOptions d65;
    const auto chart = spectral::compute_chart({"full"}, all_h, {0}, d65);
    std::vector<colour::XYZ> xyz;
    for (const auto& smp : chart.rows[0].samples) xyz.push_back(smp.R);
    const auto rgb = notebook::adapted_linear_rgb(xyz, chart.white);
    const double exposure = notebook::auto_exposure_stops(rgb);
    const auto colours = notebook::display_colours(rgb, exposure);
    viz::StripPanel strips;
    strips.title = "The front meridian's colour, top (left) to bottom (right)";
    strips.x_label = "arc from the top (fraction of the meridian)";
    for (size_t k = 0; k < times.size(); ++k)
        strips.strips.push_back(
            {"t = " + std::to_string(int(times[k])) + " s",
             std::vector<viz::Rgb8>(colours.begin() + long(k * samples), colours.begin() + long((k + 1) * samples))});
    char note[160];
    std::snprintf(note, sizeof note, "full (1 nm), water n = 1.33, 0 deg, D65; exposure %+.2f stops", exposure);
    strips.note = note;
    viz::Figure cf;
    cf.width = 1400;
    cf.height = 820;
    cf.panels = {tp, strips};
    cf.weights = {1.3, 1};
    nb.figure(cf, "07_draining_bubble.png");

    // %% [end]
    return nb.finish();
}
