// Per-vertex thickness, angle of incidence, colours and ΔE00 of `plateau view`
// (render/vertex_colours.h), without a display.
#include "render/vertex_colours.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "colour/delta_e.h"
#include "common/error.h"
#include "geometry/cluster.h"
#include "geometry/cluster_factory.h"
#include "spectral/chart.h"
#include "thickness/thickness_field.h"

using namespace plateau;
using namespace plateau::render;

namespace {

ThicknessMesh hypercube_mesh(int resolution = 3) {
    const auto c = geometry::make_cluster("hypercube");
    const thickness::ThicknessField field;
    return tessellate_with_thickness(*c, resolution, field);
}

}  // namespace

TEST(VertexColours, ThicknessIsTheFieldAtEveryVertexInItsBubblesFrame) {
    // The renderer evaluates thickness_nm(film, p, bubble_frame(film_bubble_bounds(film), up))
    // at a hit (render/scene.cpp); the viewer must show the same value at a vertex.
    const auto c = geometry::make_cluster("hypercube");
    thickness::ThicknessParams p;
    p.seed = 7;
    const thickness::ThicknessField field(p);
    const ThicknessMesh tm = tessellate_with_thickness(*c, 3, field);
    ASSERT_EQ(tm.thickness_nm.size(), tm.mesh.vertex_count());
    ASSERT_GT(tm.mesh.vertex_count(), 100u);
    for (size_t i = 0; i < tm.mesh.vertex_count(); i += 7) {
        const int film = tm.mesh.vertex_film[i];
        const auto frame = thickness::bubble_frame(c->film_bubble_bounds(film), p.up);
        EXPECT_EQ(tm.thickness_nm[i], field.thickness_nm(film, tm.mesh.positions[i], frame));
        EXPECT_GE(tm.thickness_nm[i], field.min_nm());
        EXPECT_LE(tm.thickness_nm[i], field.max_nm());
    }
}

TEST(VertexColours, CosIncidenceIsOneFacingTheEyeAndZeroAtTheSilhouette) {
    // A unit sphere seen from far along +z: the vertex nearest +z faces the eye (cos θ → 1); the
    // equator is the silhouette (cos θ → 0). Films are two-sided: |n · v| does not depend on
    // the normal's orientation.
    const auto c = geometry::make_cluster("bubble");
    const geometry::TriangleMesh m = c->tessellate(16);
    const Imath::V3d eye(0, 0, 1e6);
    const auto cos_i = cos_incidence_from(m, eye);
    ASSERT_EQ(cos_i.size(), m.vertex_count());
    double best_z = -2, cos_at_best = 0, min_abs_z = 2, cos_at_equator = 1;
    for (size_t i = 0; i < m.vertex_count(); ++i) {
        EXPECT_GE(cos_i[i], 0.0);
        EXPECT_LE(cos_i[i], 1.0);
        const double z = m.normals[i].z;
        if (z > best_z) best_z = z, cos_at_best = cos_i[i];
        if (std::abs(z) < min_abs_z) min_abs_z = std::abs(z), cos_at_equator = cos_i[i];
    }
    EXPECT_NEAR(cos_at_best, best_z, 1e-5);
    EXPECT_NEAR(cos_at_equator, min_abs_z, 1e-5);

    geometry::TriangleMesh flipped = m;
    for (auto& n : flipped.normals) n = -n;
    EXPECT_EQ(cos_incidence_from(flipped, eye), cos_i);
}

TEST(VertexColours, NormalIncidenceReproducesTheChartAtZeroDegrees) {
    // `plateau chart` (spectral/chart.h) computes the reflected colour of full and rgb2 and their
    // ΔE00 at a thickness and angle; at normal incidence every vertex must agree with it.
    const ThicknessMesh tm = hypercube_mesh();
    spectral::SchemeOptions o;
    VertexColouring vc(o, {"rgb2"});
    vc.update(tm, Imath::V3d(3, 2, 4), true);
    for (double c : vc.cos_incidence()) ASSERT_EQ(c, 1.0);
    std::vector<double> d;
    for (size_t i = 0; i < tm.thickness_nm.size(); i += 97) d.push_back(tm.thickness_nm[i]);
    const spectral::Chart chart = spectral::compute_chart({"rgb2"}, d, {0}, o);
    for (size_t k = 0; k < d.size(); ++k) {
        const size_t i = 97 * k;
        const auto& s = chart.rows[0].samples[k];
        EXPECT_NEAR(vc.schemes()[0].dE00[i], s.dE00_vs_full, 1e-9) << "thickness " << d[k];
        EXPECT_NEAR(vc.reference_xyz()[i].y, spectral::make_scheme("full", o)->film(d[k], 1.0).R.y, 1e-15);
    }
    EXPECT_EQ(vc.white(), chart.white);
}

TEST(VertexColours, DeltaEIsZeroForTheReferenceItselfAndNonNegativeOtherwise) {
    // CIEDE2000 is a distance: 0 for identical colours, ≥ 0 otherwise (Sharma, Wu & Dalal 2005).
    const ThicknessMesh tm = hypercube_mesh();
    VertexColouring vc({}, {"full", "rgb2", "uniform16"});
    vc.update(tm, Imath::V3d(3.1, 1.7, 4.3), false);
    ASSERT_EQ(vc.schemes().size(), 3u);
    for (const auto& s : vc.schemes()) {
        ASSERT_EQ(s.xyz.size(), tm.mesh.vertex_count());
        ASSERT_EQ(s.dE00.size(), tm.mesh.vertex_count());
        EXPECT_EQ(s.stats.count, tm.mesh.vertex_count());
        for (double e : s.dE00) ASSERT_GE(e, 0.0);
    }
    for (double e : vc.schemes()[0].dE00) ASSERT_EQ(e, 0.0);
    EXPECT_GT(vc.schemes()[1].stats.mean, vc.schemes()[2].stats.mean);  // 6 nodes worse than 16
    EXPECT_GT(vc.schemes()[1].stats.max, 1.0);
    // Per vertex, the stored value is CIEDE2000 of the two stored colours against the white.
    const auto& s = vc.schemes()[1];
    for (size_t i = 0; i < s.dE00.size(); i += 31)
        EXPECT_DOUBLE_EQ(s.dE00[i], colour::delta_E_CIE2000(colour::XYZ_to_Lab(vc.reference_xyz()[i], vc.white()),
                                                            colour::XYZ_to_Lab(s.xyz[i], vc.white())));
}

TEST(VertexColours, ColoursFollowTheViewpoint) {
    // The angle of incidence changes the optical path (φ ∝ d cos θt), so moving the eye changes
    // the colours, and the same eye gives the same colours again (deterministic).
    const ThicknessMesh tm = hypercube_mesh();
    VertexColouring vc({}, {"rgb2"});
    vc.update(tm, Imath::V3d(3, 2, 4), false);
    const auto ref_a = vc.reference_xyz();
    const auto dE_a = vc.schemes()[0].dE00;
    vc.update(tm, Imath::V3d(-4, 1, 2), false);
    const auto ref_b = vc.reference_xyz();
    vc.update(tm, Imath::V3d(3, 2, 4), false);
    EXPECT_EQ(vc.reference_xyz(), ref_a);
    EXPECT_EQ(vc.schemes()[0].dE00, dE_a);
    size_t changed = 0;
    for (size_t i = 0; i < ref_a.size(); ++i) changed += (ref_a[i] - ref_b[i]).length() > 1e-6;
    EXPECT_GT(changed, ref_a.size() / 2);
}

TEST(VertexColours, TableOfFullStaysBelowOneTwentiethOfDeltaE00) {
    // The optional table of `full` (the `lut` scheme: 2 nm in u = 2 n d cos θt × 1/64 in
    // √cos θi, Catmull–Rom in both) must not add visible error to the reference (a
    // just-noticeable difference is ΔE00 ≈ 1): measured over random (d, cos θi) in
    // [0, 1500 nm] × [0.01, 1] (θi up to 89.4°).
    const auto full = spectral::make_scheme("full", {});
    const TabulatedReference table(*full, 1500);
    const colour::XYZ white = colour::Colorimeter(colour::Observer::CIE1931_2deg, colour::Illuminant::D65()).white();
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> ud(0, 1500), uc(0.01, 1);
    double worst = 0, sum = 0;
    const int n = 4000;
    for (int k = 0; k < n; ++k) {
        const double d = ud(rng), c = uc(rng);
        const double e = colour::delta_E_CIE2000(colour::XYZ_to_Lab(full->film(d, c).R, white),
                                                 colour::XYZ_to_Lab(table(d, c), white));
        worst = std::max(worst, e);
        sum += e;
    }
    EXPECT_LT(sum / n, 0.02);
    EXPECT_LT(worst, 0.05);
    // Beyond the table, and for nearly black films (u < 20 nm), the scheme is evaluated directly.
    EXPECT_EQ(table(2000.0, 0.3), full->film(2000.0, 0.3).R);
    EXPECT_EQ(table(5.0, 0.7), full->film(5.0, 0.7).R);
}

TEST(VertexColours, StatisticsUseNearestRankPercentiles) {
    std::vector<double> v;
    for (int i = 1; i <= 100; ++i) v.push_back(i);
    const DeltaEStats s = delta_e_stats(v);
    EXPECT_EQ(s.count, 100u);
    EXPECT_DOUBLE_EQ(s.mean, 50.5);
    EXPECT_EQ(s.p50, 50);
    EXPECT_EQ(s.p95, 95);
    EXPECT_EQ(s.p99, 99);
    EXPECT_EQ(s.max, 100);
    EXPECT_EQ(delta_e_stats(std::vector<double>{}).count, 0u);
}

TEST(VertexColours, HistogramCountsEveryValueOnceAndClampsTheTail) {
    const std::vector<double> v = {0, 0.1, 0.99, 1.0, 1.5, 2.0, 7.0, 100.0};
    const Histogram h = histogram(v, 4, 2.0);
    ASSERT_EQ(h.counts.size(), 4u);
    EXPECT_DOUBLE_EQ(h.bin_width(), 0.5);
    EXPECT_EQ(h.counts[0], 2u);  // 0, 0.1
    EXPECT_EQ(h.counts[1], 1u);  // 0.99
    EXPECT_EQ(h.counts[2], 1u);  // 1.0
    EXPECT_EQ(h.counts[3], 4u);  // 1.5, 2.0 and the tail 7, 100
    EXPECT_THROW(histogram(v, 0, 1.0), Error);
}

TEST(VertexColours, SubdivisionSharesEdgesWithinAFilmAndKeepsAreaAndWinding) {
    // Two triangles of one film sharing the edge (1, 2), split n = 4: 4 corners, 5 edges × 3
    // edge points, 2 × 3 interior points = 25 vertices; 2 × 16 triangles. The pieces tile each
    // triangle exactly (same total area) and keep its orientation.
    geometry::TriangleMesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0.5}};
    m.normals = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}, geometry::Vec3(0, -0.4, 0.9).normalized()};
    m.vertex_film = {0, 0, 0, 0};
    m.triangles = {{0, 1, 2}, {2, 1, 3}};
    m.triangle_film = {0, 0};
    m.triangle_front = {1, 1};
    m.triangle_back = {0, 0};
    const geometry::TriangleMesh s = subdivide_triangles(m, 4);
    EXPECT_EQ(s.vertex_count(), 25u);
    ASSERT_EQ(s.triangle_count(), 32u);
    EXPECT_EQ(s.vertex_film.size(), s.vertex_count());
    EXPECT_EQ(s.triangle_front.size(), s.triangle_count());
    auto area = [](const geometry::TriangleMesh& mm, size_t t) {
        const auto& tr = mm.triangles[t];
        return (mm.positions[tr[1]] - mm.positions[tr[0]]).cross(mm.positions[tr[2]] - mm.positions[tr[0]]);
    };
    geometry::Vec3 total_in = area(m, 0) + area(m, 1), total_out(0, 0, 0);
    for (size_t t = 0; t < s.triangle_count(); ++t) {
        const geometry::Vec3 a = area(s, t);
        EXPECT_GT(a.dot(area(m, t < 16 ? 0 : 1)), 0.0) << "triangle " << t << " flipped";
        total_out += a;
    }
    EXPECT_NEAR((total_out - total_in).length(), 0.0, 1e-12);
    for (const auto& nrm : s.normals) EXPECT_NEAR(nrm.length(), 1.0, 1e-12);
    EXPECT_EQ(subdivide_triangles(m, 1).triangles, m.triangles);
}

TEST(VertexColours, MeshClustersAreSubdividedForViewing) {
    // The Evolver double bubble shipped in data/evolver: resolution r splits each triangle in r².
    const auto c = geometry::make_cluster(std::string(PLATEAU_DATA_DIR) + "/evolver/double_bubble_equal.off");
    const thickness::ThicknessField field;
    const ThicknessMesh a = tessellate_with_thickness(*c, 1, field), b = tessellate_with_thickness(*c, 3, field);
    EXPECT_EQ(b.mesh.triangle_count(), 9 * a.mesh.triangle_count());
    EXPECT_EQ(b.thickness_nm.size(), b.mesh.vertex_count());
    EXPECT_GT(b.mesh.vertex_count(), 4 * a.mesh.vertex_count());
}
