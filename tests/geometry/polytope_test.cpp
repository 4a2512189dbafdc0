// Polytope clusters: counts, layers, exact 120° borders, flat walls, volumes, tessellation.
#include "geometry/polytope.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <thread>
#include <vector>

#include "common/error.h"
#include "common/parse.h"

using namespace plateau;
using namespace plateau::geometry;

namespace {

std::vector<int> layer_counts(const Cluster& c) {
    std::vector<int> counts;
    for (const auto& r : c.regions()) {
        if (r.layer >= static_cast<int>(counts.size())) counts.resize(r.layer + 1, 0);
        ++counts[r.layer];
    }
    return counts;
}

double max_border_angle_error_deg(const Cluster& c) {
    double worst = 0;
    for (const auto& b : c.borders())
        for (const auto& s : b.sector_angles_deg)
            for (double a : s) worst = std::max(worst, std::isfinite(a) ? std::abs(a - 120.0) : 1e9);
    return worst;
}

}  // namespace

// The 600-cell (dual of the 120-cell) has 120 vertices, 720 edges, 1200 triangles, 600
// tetrahedra (Coxeter, Regular Polytopes, Table I), i.e. the 120-cell cluster has 120 regions,
// 720 films, 1200 Plateau borders and 600 four-fold vertices.
TEST(Polytope, AreasAndVolumesAreTheSameWhicheverFirstUseMeasuresThem) {
    // Areas and volumes are measured on the first call of films() or regions(); a render reads
    // neither. Whichever call comes first, and from several threads at once, the numbers are
    // those of one measurement.
    const auto by_films = PolytopeCluster::build(Polytope::Cell8, {});
    const auto& films = by_films->films();
    const auto by_regions = PolytopeCluster::build(Polytope::Cell8, {});
    EXPECT_EQ(by_regions->film_count(), films.size());
    std::vector<std::thread> threads;
    std::vector<double> volume_sums(4, 0.0);
    for (size_t i = 0; i < volume_sums.size(); ++i)
        threads.emplace_back([&, i] {
            for (const auto& r : by_regions->regions())
                if (r.id != 0) volume_sums[i] += r.volume;
        });
    for (auto& t : threads) t.join();
    for (double v : volume_sums) EXPECT_EQ(v, volume_sums[0]);
    for (size_t r = 1; r < by_films->regions().size(); ++r)
        EXPECT_EQ(by_films->regions()[r].volume, by_regions->regions()[r].volume) << r;
    for (size_t f = 0; f < films.size(); ++f) {
        EXPECT_EQ(films[f].area, by_regions->films()[f].area) << f;
        EXPECT_GT(films[f].area, 0) << f;
        const auto [front, back] = by_regions->film_regions(int(f));
        EXPECT_EQ(front, films[f].region_front);
        EXPECT_EQ(back, films[f].region_back);
    }
}

TEST(Polytope, Cell120CountsMatchThe600CellDual) {
    const auto c = PolytopeCluster::build(Polytope::Cell120);
    EXPECT_EQ(c->regions().size(), 120u);
    EXPECT_EQ(c->bounded_region_count(), 119);
    EXPECT_EQ(c->films().size(), 720u);
    EXPECT_EQ(c->borders().size(), 1200u);
    EXPECT_EQ(c->junctions().size(), 600u);
    for (size_t f = 0; f < c->films().size(); ++f)
        EXPECT_EQ(c->film_polygon(static_cast<int>(f)).size(), 5u);  // pentagons
    for (const auto& j : c->junctions()) EXPECT_EQ(j.borders.size(), 4u);
}

// Layers from the outer region inward: 1, 12, 20, 12, 30, 12, 20, 12, 1 (the 600-cell's
// vertices by angular distance 0°, 36°, 60°, 72°, 90°, ... from one vertex; docs/design.md §4).
TEST(Polytope, Cell120LayersFromTheOuterRegionInward) {
    const auto c = PolytopeCluster::build(Polytope::Cell120);
    EXPECT_EQ(layer_counts(*c), (std::vector<int>{1, 12, 20, 12, 30, 12, 20, 12, 1}));
    EXPECT_FALSE(c->regions()[0].bounded);
    EXPECT_TRUE(std::isinf(c->regions()[0].volume));
    const double expected_deg[] = {0, 36, 60, 72, 90, 108, 120, 144, 180};
    for (const auto& r : c->regions()) EXPECT_NEAR(r.pole_angle_deg, expected_deg[r.layer], 1e-9) << r.id;
}

// Plateau's law: three films meet at 120° along every border. Stereographic projection is
// conformal, and the bisecting great spheres of the regular polytopes meet at 120°; evaluated
// from the projected spheres and planes, the angles are 120° to rounding.
TEST(Polytope, EveryBorderAngleIs120DegreesOnExactGeometry) {
    for (Polytope p : {Polytope::Cell5, Polytope::Cell8, Polytope::Cell120}) {
        const auto c = PolytopeCluster::build(p);
        const double err = max_border_angle_error_deg(*c);
        EXPECT_LT(err, 1e-9) << polytope_name(p);
        RecordProperty(std::string("max_angle_error_deg_") + polytope_name(p), format_g17(err));
        for (const auto& b : c->borders()) ASSERT_EQ(b.sector_angles_deg.size(), 3u);
    }
    // Also after a swirl, with an off-default pole and a placement: conformality keeps 120°.
    PolytopeOptions o;
    o.pole_cell = 17;
    o.rotate4d_deg = {10, 20, 33, -12, 7, 41};
    o.placement.scale = 2.5;
    o.placement.translation = {1, -2, 3};
    const auto c = PolytopeCluster::build(Polytope::Cell120, o);
    EXPECT_LT(max_border_angle_error_deg(*c), 1e-9);
}

TEST(Polytope, HypercubeHasSevenBubblesAndFlatWallsBetweenTheSixOuterOnes) {
    const auto c = PolytopeCluster::build(Polytope::Cell8);
    EXPECT_EQ(c->films().size(), 24u);
    EXPECT_EQ(c->bounded_region_count(), 7);
    EXPECT_EQ(c->borders().size(), 32u);    // the tesseract's 32 edges
    EXPECT_EQ(c->junctions().size(), 16u);  // and 16 vertices
    EXPECT_EQ(layer_counts(*c), (std::vector<int>{1, 6, 1}));
    int planes = 0;
    for (const auto& f : c->films()) {
        const bool outer_pair = c->regions()[f.region_front].layer == 1 && c->regions()[f.region_back].layer == 1;
        const bool plane = c->film_surface(f.id).kind == FilmSurface::Kind::Plane;
        EXPECT_EQ(outer_pair, plane) << "film " << f.id;
        planes += plane;
    }
    EXPECT_EQ(planes, 12);
    // The central cube and the six outer bubbles: the six are congruent (rotations fixing the pole).
    const double v1 = c->regions()[1].volume;
    for (int r = 1; r <= 6; ++r) EXPECT_NEAR(c->regions()[r].volume, v1, 1e-12 * v1);
}

TEST(Polytope, FiveCellHasFourBubblesAndTenFilms) {
    const auto c = PolytopeCluster::build(Polytope::Cell5);
    EXPECT_EQ(c->films().size(), 10u);
    EXPECT_EQ(c->bounded_region_count(), 4);
    EXPECT_EQ(c->borders().size(), 10u);
    EXPECT_EQ(c->junctions().size(), 5u);
    for (const auto& f : c->films()) EXPECT_EQ(c->film_polygon(f.id).size(), 3u);
}

TEST(Polytope, FilmsFollowTheOrientationConvention) {
    const auto c = PolytopeCluster::build(Polytope::Cell120);
    for (const auto& f : c->films()) {
        EXPECT_GT(f.region_front, f.region_back);
        // Stepping along the normal from a film point leaves region_front for region_back.
        const auto poly = c->film_polygon(f.id);
        Vec4 m;
        for (int j : poly) m = m + c->junction_points()[j];
        const Vec3 p = c->placement().to_world(stereographic(m.normalized()));
        const Vec3 n = c->film_surface(f.id).normal_at(p);
        auto region_at = [&](const Vec3& q) {
            const Vec4 x = inverse_stereographic(c->placement().to_local(q));
            int best = 0;
            for (size_t r = 0; r < c->region_centres().size(); ++r)
                if (x.dot(c->region_centres()[r]) > x.dot(c->region_centres()[best])) best = static_cast<int>(r);
            return best;
        };
        const double h = 1e-6 * c->bounds().size().length();
        EXPECT_EQ(region_at(p - h * n), f.region_front);
        EXPECT_EQ(region_at(p + h * n), f.region_back);
    }
}

// Bubbles of one layer are images of each other under rotations fixing the pole, which act on
// R³ as rotations: equal volumes. The quadrature converges (two rules agree to 1e-10).
TEST(Polytope, VolumesAreEqualWithinALayerAndTheQuadratureHasConverged) {
    const auto c = PolytopeCluster::build(Polytope::Cell120);
    std::map<int, double> first;
    for (const auto& r : c->regions()) {
        if (!r.bounded) continue;
        EXPECT_GT(r.volume, 0);
        auto [it, fresh] = first.emplace(r.layer, r.volume);
        if (!fresh) {
            EXPECT_NEAR(r.volume, it->second, 1e-10 * it->second) << "region " << r.id;
        }
    }
    const double s3 = std::pow(c->placement().scale, 3);
    for (int r : {1, 33, 119}) {
        const double fine = c->local_volume(r, 2, 16) * s3;
        EXPECT_NEAR(c->regions()[r].volume, fine, 1e-10 * fine) << "region " << r;
    }
    // Inner bubbles are smaller (the projection shrinks towards the antipode of the pole).
    EXPECT_GT(first[1], first[8]);
}

TEST(Polytope, DefaultPlacementFitsTheUnitBoxAtTheOrigin) {
    for (Polytope p : {Polytope::Cell5, Polytope::Cell8, Polytope::Cell120}) {
        const auto c = PolytopeCluster::build(p);
        const Box3 b = c->bounds();
        EXPECT_NEAR(std::max({-b.min.x, -b.min.y, -b.min.z, b.max.x, b.max.y, b.max.z}), 1.0, 1e-9);
        EXPECT_NEAR(b.center().length(), 0, 1e-9);
    }
}

TEST(Polytope, BadOptionsAreErrors) {
    PolytopeOptions o;
    o.pole_cell = 120;
    EXPECT_THROW(PolytopeCluster::build(Polytope::Cell120, o), Error);
    o.pole_cell = -1;
    o.rotate4d_deg[2] = std::nan("");
    EXPECT_THROW(PolytopeCluster::build(Polytope::Cell120, o), Error);
    o.rotate4d_deg[2] = 0;
    o.placement.scale = -1;
    EXPECT_THROW(PolytopeCluster::build(Polytope::Cell120, o), Error);
    // A 45° turn in the xw plane brings the pole onto the film between the cells at ±e_x... of
    // the hypercube: (0,0,0,1) and (1,0,0,0) become equidistant from N.
    PolytopeOptions h;
    h.rotate4d_deg = {0, 0, 45, 0, 0, 0};
    try {
        PolytopeCluster::build(Polytope::Cell8, h);
        FAIL() << "expected an error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("pole lies on the film"), std::string::npos) << e.what();
    }
}

// Tessellation vertices lie on the film surfaces; the flat triangles' distance from the exact
// sphere (measured at triangle centroids) falls as resolution⁻² (×4 per doubling).
TEST(Polytope, TessellationApproachesTheExactSpheres) {
    const auto c = PolytopeCluster::build(Polytope::Cell120);
    std::vector<double> errors;
    for (int n : {2, 4, 8}) {
        const TriangleMesh m = c->tessellate(n);
        EXPECT_EQ(m.triangle_count(), 720u * 5 * n * n);
        double vertex_error = 0, centroid_error = 0;
        for (size_t v = 0; v < m.positions.size(); ++v) {
            const auto& s = c->film_surface(m.vertex_film[v]);
            if (s.kind == FilmSurface::Kind::Sphere)
                vertex_error =
                    std::max(vertex_error, std::abs((m.positions[v] - s.centre).length() - s.radius) / s.radius);
            else
                vertex_error = std::max(vertex_error, std::abs((m.positions[v] - s.point).dot(s.normal)));
            EXPECT_TRUE(c->film_contains(m.vertex_film[v], m.positions[v]));
        }
        for (size_t t = 0; t < m.triangles.size(); ++t) {
            const auto& s = c->film_surface(m.triangle_film[t]);
            const auto& T = m.triangles[t];
            const Vec3 g = (m.positions[T[0]] + m.positions[T[1]] + m.positions[T[2]]) / 3;
            const double e = s.kind == FilmSurface::Kind::Sphere ? std::abs((g - s.centre).length() - s.radius)
                                                                 : std::abs((g - s.point).dot(s.normal));
            centroid_error = std::max(centroid_error, e);
            // Winding: right-hand normal along the film's front → back normal.
            const Vec3 nt = (m.positions[T[1]] - m.positions[T[0]]).cross(m.positions[T[2]] - m.positions[T[0]]);
            EXPECT_GT(nt.dot(m.normals[T[0]]), 0);
        }
        EXPECT_LT(vertex_error, 1e-12);
        errors.push_back(centroid_error);
    }
    EXPECT_GT(errors[0] / errors[1], 3.0);
    EXPECT_GT(errors[1] / errors[2], 3.0);
    EXPECT_LT(errors[2], 5e-3);  // world units, cluster in the unit box
    RecordProperty("centroid_error_n2_n4_n8",
                   std::to_string(errors[0]) + " " + std::to_string(errors[1]) + " " + std::to_string(errors[2]));
}
