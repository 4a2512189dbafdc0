// Drainage: the vertical film against the similarity solution, conservation, the black-film
// floor under the step rule, forbidden steps, determinism, the lookup on the mesh.
#include "thickness/drainage.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <numbers>
#include <random>

#include "common/error.h"
#include "geometry/cluster.h"
#include "geometry/cluster_factory.h"
#include "support/error_of.h"

using namespace plateau;
using namespace plateau::thickness;
using plateau::test::error_of;

namespace {

/// A flat vertical film of width W and height H (world units) in the plane z = 0, nx × ny
/// cells, each split into two triangles along alternating diagonals; `jitter` moves the interior
/// vertices at random by up to that fraction of a cell (an irregular mesh).
geometry::TriangleMesh vertical_film(double W, double H, int nx, int ny, double jitter = 0, unsigned seed = 1) {
    geometry::TriangleMesh m;
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-jitter, jitter);
    for (int j = 0; j <= ny; ++j)
        for (int i = 0; i <= nx; ++i) {
            double x = W * i / nx, y = H * j / ny;
            if (i > 0 && i < nx && j > 0 && j < ny) {
                x += u(rng) * W / nx;
                y += u(rng) * H / ny;
            }
            m.positions.push_back({x, y, 0});
            m.normals.push_back({0, 0, 1});
            m.vertex_film.push_back(0);
        }
    const auto id = [&](int i, int j) { return j * (nx + 1) + i; };
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
            if ((i + j) % 2 == 0) {
                m.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
                m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
            } else {
                m.triangles.push_back({id(i, j), id(i + 1, j), id(i, j + 1)});
                m.triangles.push_back({id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
            }
        }
    m.triangle_film.assign(m.triangles.size(), 0);
    m.triangle_front.assign(m.triangles.size(), 1);
    m.triangle_back.assign(m.triangles.size(), 0);
    return m;
}

ThicknessParams drainage_params() {
    ThicknessParams p;
    p.model = ThicknessModel::Drainage;
    p.up = {0, 1, 0};
    p.drainage.unit_m = 0.001;  // world units are millimetres
    return p;
}

/// K = ρ g / (12 μ), the immobile film's flux coefficient (Mysels, Shinoda & Frankel 1959).
double flux_K(const ThicknessParams& p) {
    return p.drainage.density_kg_m3 * p.drainage.gravity_m_s2 / (12 * p.drainage.viscosity_mPa_s * 1e-3);
}

std::unique_ptr<DrainageField> uniform_field(const geometry::TriangleMesh& mesh, const ThicknessParams& p) {
    return std::make_unique<DrainageField>(mesh, p, std::vector<double>(mesh.positions.size(), p.drainage.initial_nm));
}

}  // namespace

// h_t + (K h³)_z = 0 with z downward from the film's top, h = h0 at t = 0 and no inflow at the
// top: a centred rarefaction from the top corner, h = sqrt(z / (3 K t)) wherever z < 3 K h0² t
// (the characteristics dz/dt = 3 K h² leave the top with every thickness below h0). This is the
// similarity solution of rigid-film drainage (Mysels, Shinoda & Frankel 1959; Schwartz & Roy
// 1999, §3). Late time: 3 K h0² t ≫ H, so the whole film is in the fan.
TEST(Drainage, VerticalFilmMatchesTheSimilaritySolution) {
    ThicknessParams p = drainage_params();
    p.drainage.initial_nm = 2000;
    p.drainage.floor_nm = 5;
    const double H = 10;  // mm
    const auto mesh = vertical_film(2, H, 6, 100, 0.25);
    const auto field = uniform_field(mesh, p);
    const double K = flux_K(p);
    for (double t : {4000.0, 40000.0}) {
        ASSERT_GT(3 * K * 4e-12 * t, 3 * H * 1e-3);  // late: the whole film is in the fan
        const auto s = field->solve(t);
        double worst = 0;
        int compared = 0;
        for (size_t v = 0; v < mesh.positions.size(); ++v) {
            const double z = (H - mesh.positions[v].y) * 1e-3;  // metres below the top
            if (z < 0.2 * H * 1e-3) continue;                   // "far from the top"
            const double exact_nm = std::sqrt(z / (3 * K * t)) * 1e9;
            worst = std::max(worst, std::abs(s->thickness_nm[v] / exact_nm - 1));
            ++compared;
        }
        EXPECT_GT(compared, 500);
        EXPECT_LT(worst, 0.01) << "t = " << t;
    }
}

// With interfacial slip b the flux is K (h³ + 6 b h²) (Poiseuille flow with slip at both
// interfaces, drainage.h), so the fan is f'(h) = K (3 h² + 12 b h) = z / t:
// h = (−12 b K + sqrt(144 b² K² + 12 K z / t)) / (6 K). The black film h_b = the floor fills
// z < f'(h_b) t: its front moves down at the constant speed f'(h_b).
TEST(Drainage, PartiallyMobileFilmMatchesItsSimilaritySolution) {
    ThicknessParams p = drainage_params();
    p.drainage.initial_nm = 5000;
    p.drainage.floor_nm = 5;
    p.drainage.slip_nm = 2000;
    const double H = 10;
    const auto mesh = vertical_film(2, H, 6, 100, 0.25);
    const auto field = uniform_field(mesh, p);
    const double K = flux_K(p), b = 2000e-9, hb = 5e-9, t = 20000, Hm = H * 1e-3;
    const double front = K * (3 * hb * hb + 12 * b * hb) * t;  // metres below the top
    ASSERT_GT(front, 0.1 * Hm);
    ASSERT_LT(front, 0.5 * Hm);
    const auto s = field->solve(t);
    double worst = 0;
    for (size_t v = 0; v < mesh.positions.size(); ++v) {
        const double z = (H - mesh.positions[v].y) * 1e-3;
        if (z < front - 0.05 * Hm) {
            EXPECT_NEAR(s->thickness_nm[v], 5.0, 0.05) << "z = " << z;  // the black film, to 1 %
        }
        // The kink at the front is smeared over a few cells, as a limited scheme smears any kink.
        if (z < front + 0.1 * Hm) continue;
        const double exact = (-12 * b * K + std::sqrt(144 * b * b * K * K + 12 * K * z / t)) / (6 * K);
        worst = std::max(worst, std::abs(s->thickness_nm[v] * 1e-9 / exact - 1));
    }
    EXPECT_LT(worst, 0.01);
    // Mobile interfaces drain faster: thinner everywhere than the immobile film at the same time.
    ThicknessParams q = p;
    q.drainage.slip_nm = 0;
    const auto rigid = uniform_field(mesh, q)->solve(t);
    for (size_t v = 0; v < mesh.positions.size(); v += 37) EXPECT_LE(s->thickness_nm[v], rigid->thickness_nm[v]);
}

// The bottom border takes exactly what the film loses (the scheme only moves liquid between
// cells); the similarity solution's volume per width is ∫₀ᴴ sqrt(z/(3Kt)) dz = (2/3) H^{3/2} /
// sqrt(3Kt).
TEST(Drainage, BorderTakesWhatTheFilmLoses) {
    ThicknessParams p = drainage_params();
    p.drainage.initial_nm = 2000;
    p.drainage.floor_nm = 5;
    p.drainage.evaporation_nm_s = 0.01;
    const double W = 2, H = 10;
    const auto mesh = vertical_film(W, H, 6, 100);
    const auto field = uniform_field(mesh, p);
    const auto s = field->solve(20000);
    EXPECT_GT(s->drained_m3, 0.5 * field->initial_volume_m3());
    EXPECT_GT(s->evaporated_m3, 0);
    EXPECT_NEAR(field->initial_volume_m3() - s->volume_m3 - s->drained_m3 - s->evaporated_m3 - s->dripped_m3, 0,
                1e-12 * field->initial_volume_m3());
    p.drainage.evaporation_nm_s = 0;
    const double K = flux_K(p), t = 40000, Hm = H * 1e-3;
    const auto s2 = uniform_field(mesh, p)->solve(t);
    const double expected = W * 1e-3 * (2.0 / 3.0) * std::pow(Hm, 1.5) / std::sqrt(3 * K * t);
    EXPECT_NEAR(s2->volume_m3 / expected, 1, 0.01);
}

// A closed film (a single bubble) has no border: the liquid only moves, downhill, and the volume
// is conserved to rounding (the scheme's fluxes cancel edge by edge).
TEST(Drainage, ClosedFilmConservesItsLiquid) {
    const auto bubble = geometry::make_cluster("bubble", {});
    for (const auto initial : {DrainageParams::Initial::Uniform, DrainageParams::Initial::Noise}) {
        ThicknessParams p = drainage_params();
        p.drainage.unit_m = 0.01;
        p.drainage.mesh_resolution = 16;
        p.drainage.initial = initial;
        p.drainage.drip_nm = 0;  // no drops either: nothing leaves the film
        const auto field = make_drainage_field(*bubble, p);
        EXPECT_LT(field->cell_count(), field->mesh().vertex_count());  // the polar slivers are merged
        const double v0 = field->initial_volume_m3();
        for (double t : {100.0, 3000.0, 30000.0}) {
            const auto s = field->solve(t);
            EXPECT_EQ(s->drained_m3, 0);
            EXPECT_LT(std::abs(s->volume_m3 - v0) / v0, 1e-9) << "t = " << t;
        }
        // And it did drain: the top thinned, the bottom thickened.
        const auto s = field->solve(30000);
        EXPECT_GT(s->steps, 10);
        double top = 0, bottom = 0, ytop = -1e9, ybot = 1e9;
        const auto& mesh = field->mesh();
        for (size_t v = 0; v < mesh.positions.size(); ++v) {
            if (mesh.positions[v].y > ytop) ytop = mesh.positions[v].y, top = s->thickness_nm[v];
            if (mesh.positions[v].y < ybot) ybot = mesh.positions[v].y, bottom = s->thickness_nm[v];
        }
        EXPECT_LT(top, 0.5 * p.drainage.initial_nm);
        EXPECT_GT(bottom, 2 * p.drainage.initial_nm);
    }
}

// A sphere drained from a uniform thickness stays symmetric about the vertical: the thickness
// depends only on the height. The tessellation is not symmetric (its ring poles lie on the
// horizontal x axis, where slivers are merged into larger cells), so this checks that merged
// cells and the reconstruction around them do not distort the solution.
TEST(Drainage, UniformSphereStaysSymmetricAboutTheVertical) {
    const auto bubble = geometry::make_cluster("bubble", {});
    ThicknessParams p = drainage_params();
    p.drainage.unit_m = 0.01;
    p.drainage.slip_nm = 20000;
    p.drainage.mesh_resolution = 32;
    const auto field = make_drainage_field(*bubble, p);
    EXPECT_LT(field->cell_count(), field->mesh().vertex_count());
    const auto s = field->solve(300);
    for (double y : {0.6, 0.3, 0.0, -0.3, -0.6}) {
        double lo = 1e300, hi = 0;
        for (int k = 0; k < 72; ++k) {
            const double a = k * std::numbers::pi / 36, r = std::sqrt(1 - y * y);
            const double h = field->thickness_nm(0, {r * std::cos(a), y, r * std::sin(a)}, *s);
            lo = std::min(lo, h);
            hi = std::max(hi, h);
        }
        // Within 2 %, and 5 % at the height of the merged cells (their faces are reconstructed
        // less accurately than a vertex cell's).
        EXPECT_LT(hi / lo - 1, y == 0 ? 0.05 : 0.02) << "height " << y << ": " << lo << " .. " << hi << " nm";
    }
}

// Beyond drip_nm the liquid drips off, and the balance still closes: what the film lost is what
// dripped (a closed bubble has no border).
TEST(Drainage, DripsBeyondTheDripThicknessAndKeepsTheBalance) {
    const auto bubble = geometry::make_cluster("bubble", {});
    ThicknessParams p = drainage_params();
    p.drainage.unit_m = 0.01;
    p.drainage.mesh_resolution = 16;
    p.drainage.slip_nm = 10000;
    p.drainage.drip_nm = 3000;
    const auto field = make_drainage_field(*bubble, p);
    const auto s = field->solve(600);
    EXPECT_GT(s->dripped_m3, 0.01 * field->initial_volume_m3());
    EXPECT_LE(s->max_nm, 3000 * (1 + 1e-12));
    EXPECT_EQ(s->drained_m3, 0);
    EXPECT_NEAR(field->initial_volume_m3() - s->volume_m3 - s->dripped_m3, 0, 1e-12 * field->initial_volume_m3());
}

// The black film (Exerowa & Kruglyakov, "Foam and Foam Films", 1998: common black films ≈ 30 nm,
// Newton black films ≈ 5 nm) is the floor: no time step the step rule allows takes a cell below
// it or makes anything NaN — with evaporation driving every cell down to it.
TEST(Drainage, NeverBelowTheFloorForAnyAllowedStep) {
    const auto bubble = geometry::make_cluster("double-bubble:0.6", {});
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(0.05, 1.0);
    for (int trial = 0; trial < 6; ++trial) {
        ThicknessParams p = drainage_params();
        p.drainage.unit_m = 0.01;
        p.drainage.mesh_resolution = 8;
        p.drainage.initial = DrainageParams::Initial::Noise;
        p.drainage.floor_nm = trial % 2 ? 30 : 5;
        p.drainage.evaporation_nm_s = trial < 3 ? 0.0 : 0.5;
        p.drainage.slip_nm = trial == 2 ? 500 : 0;
        p.drainage.cfl = trial == 0 ? 1.0 : u(rng);
        const auto field = make_drainage_field(*bubble, p);
        for (double t : {10.0, 300.0, 3000.0, 20000.0}) {
            const auto s = field->solve(t);
            EXPECT_GE(s->min_nm, p.drainage.floor_nm) << "trial " << trial << " t " << t;
            for (double h : s->thickness_nm) ASSERT_TRUE(std::isfinite(h));
        }
    }
}

// A fixed step larger than the step rule allows is a clear error naming the key and the limit;
// one within it runs.
TEST(Drainage, ForbiddenStepIsAClearError) {
    ThicknessParams p = drainage_params();
    const auto mesh = vertical_film(2, 10, 4, 40);
    const std::vector<double> h0(mesh.positions.size(), p.drainage.initial_nm);
    const double limit = uniform_field(mesh, p)->step_limit_s(0, h0);
    ASSERT_TRUE(std::isfinite(limit));
    p.drainage.step_s = 0.5 * limit;  // the film only thins, so the limit only grows
    EXPECT_GE(uniform_field(mesh, p)->solve(100 * limit)->min_nm, p.drainage.floor_nm);
    p.drainage.step_s = 2 * limit;
    const std::string e = error_of([&] { uniform_field(mesh, p)->solve(10 * limit); });
    EXPECT_NE(e.find("step_s="), std::string::npos) << e;
    EXPECT_NE(e.find("step rule"), std::string::npos) << e;
    EXPECT_NE(error_of([] { parse_thickness_params("model=drainage,cfl=1.5", "--thickness-field"); }).find("cfl=1.5"),
              std::string::npos);
}

// The films are solved in parallel; each in a fixed order, along a step sequence that depends
// only on its initial state: the same bits for any thread count and any order of requests.
TEST(Drainage, IsDeterministicForAnyThreadCountAndRequestOrder) {
    const auto cluster = geometry::make_cluster("hypercube", {});
    ThicknessParams p = drainage_params();
    p.drainage.unit_m = 0.01;
    p.drainage.mesh_resolution = 4;
    p.drainage.initial = DrainageParams::Initial::Noise;
    p.drainage.evaporation_nm_s = 0.05;
    std::vector<double> reference;
    for (int threads : {1, 2, 3}) {
        const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(threads));
        const auto field = make_drainage_field(*cluster, p);
        if (threads == 2) field->solve(777);  // an earlier request must not change later results
        const auto s = field->solve(2000);
        if (reference.empty())
            reference = s->thickness_nm;
        else
            EXPECT_EQ(s->thickness_nm, reference) << threads << " threads";  // bit-identical
    }
    const auto field = make_drainage_field(*cluster, p);
    field->solve(5000);
    EXPECT_EQ(field->solve(2000)->thickness_nm, reference);  // going back restarts the sequence
}

// The lookup is the linear interpolant on the nearest triangle: vertex values at vertices, the
// mean at an edge midpoint, and points off the film take the nearest point's value.
TEST(Drainage, LookupInterpolatesOnTheNearestTriangle) {
    ThicknessParams p = drainage_params();
    const auto mesh = vertical_film(2, 10, 4, 20, 0.2);
    std::vector<double> h(mesh.positions.size());
    for (size_t v = 0; v < h.size(); ++v) h[v] = 100 + 30 * mesh.positions[v].x + 7 * mesh.positions[v].y;
    const DrainageField field(mesh, p, h);
    const auto s = field.solve(0);
    for (size_t v = 0; v < h.size(); v += 7) EXPECT_NEAR(field.thickness_nm(0, mesh.positions[v], *s), h[v], 1e-9);
    // A linear field is reproduced exactly anywhere on the film, and off it in the normal direction.
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> ux(0, 2), uy(0, 10), uz(-0.3, 0.3);
    for (int k = 0; k < 200; ++k) {
        const Vec3 q(ux(rng), uy(rng), uz(rng));
        EXPECT_NEAR(field.thickness_nm(0, q, *s), 100 + 30 * q.x + 7 * q.y, 1e-9);
    }
    // Beyond the film's edge: the value at the nearest edge point.
    EXPECT_NEAR(field.thickness_nm(0, {-1, 5, 0}, *s), 100 + 7 * 5, 1e-9);
}

TEST(Drainage, ParametersRoundTripAndValidate) {
    ThicknessParams p = parse_thickness_params(
        "model=drainage,time_s=60,initial=noise,slip_nm=250,floor_nm=newton,evaporation_nm_s=0.2,unit_m=0.02,"
        "mesh_resolution=12,cfl=0.5",
        "t");
    EXPECT_EQ(p.model, ThicknessModel::Drainage);
    EXPECT_EQ(p.time_s, 60);
    EXPECT_EQ(p.drainage.floor_nm, 5);  // Newton black film
    EXPECT_EQ(parse_thickness_params("floor_nm=common", "t").drainage.floor_nm, 30);
    const ThicknessParams q = parse_thickness_params(format_thickness_params(p), "t");
    EXPECT_EQ(format_thickness_params(q), format_thickness_params(p));
    // The noise model's text is what it was (no drainage keys).
    EXPECT_EQ(format_thickness_params(ThicknessParams{}).find("model"), std::string::npos);
    EXPECT_NE(error_of([] { parse_thickness_params("time_s=5", "f"); }).find("model=drainage"), std::string::npos);
    EXPECT_NE(error_of([] { parse_thickness_params("model=rain", "f"); }).find("model=rain"), std::string::npos);
    EXPECT_NE(error_of([] { parse_thickness_params("model=drainage,initial_nm=10", "f"); }).find("floor_nm"),
              std::string::npos);
    EXPECT_NE(error_of([] { parse_thickness_params("model=drainage,viscosity_mPa_s=0", "f"); }).find("viscosity"),
              std::string::npos);
}
