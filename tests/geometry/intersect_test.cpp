// Ray queries: every hit and the first hit through the Embree tracer (render/cluster_tracer.h,
// which calls the clusters' exact per-film routines) against brute force over every film's whole
// sphere or plane with the nearest-cell-centre test over all cells.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "geometry/bubbles.h"
#include "geometry/cluster_factory.h"
#include "geometry/polytope.h"
#include "render/cluster_tracer.h"

using namespace plateau::geometry;
using plateau::render::ClusterTracer;
using plateau::render::SurfaceHit;

namespace {

struct BruteHit {
    double t;
    int film;
};

/// Roots of |o + t d − c|² = r² by the textbook quadratic formula.
std::vector<double> sphere_roots(const Vec3& o, const Vec3& d, const Vec3& c, double r) {
    const double a = d.dot(d), b = 2 * d.dot(o - c), cc = (o - c).dot(o - c) - r * r;
    const double disc = b * b - 4 * a * cc;
    if (disc < 0) return {};
    return {(-b - std::sqrt(disc)) / (2 * a), (-b + std::sqrt(disc)) / (2 * a)};
}

/// All hits by brute force; false if some candidate point is too close to a border to decide.
bool brute_force(const PolytopeCluster& c, const Ray& ray, std::vector<BruteHit>& out) {
    out.clear();
    const auto& centres = c.region_centres();
    for (const auto& f : c.films()) {
        const FilmSurface& s = c.film_surface(f.id);
        std::vector<double> ts;
        if (s.kind == FilmSurface::Kind::Sphere) {
            ts = sphere_roots(ray.origin, ray.direction, s.centre, s.radius);
        } else {
            const double den = s.normal.dot(ray.direction);
            if (den != 0) ts = {s.normal.dot(s.point - ray.origin) / den};
        }
        for (double t : ts) {
            if (t < 0) continue;
            const Vec4 x = inverse_stereographic(c.placement().to_local(ray.origin + t * ray.direction));
            // On the film iff its two (equidistant) cells are nearer than every other cell.
            const double di = x.dot(centres[f.region_front]);
            double other = -2;
            for (size_t r = 0; r < centres.size(); ++r)
                if (static_cast<int>(r) != f.region_front && static_cast<int>(r) != f.region_back)
                    other = std::max(other, x.dot(centres[r]));
            if (std::abs(di - other) < 1e-7) return false;  // too near a border to decide
            const bool pair = di > other;
            if (pair) out.push_back({t, f.id});
        }
    }
    std::sort(out.begin(), out.end(), [](const BruteHit& a, const BruteHit& b) { return a.t < b.t; });
    return true;
}

void check_against_brute_force(const PolytopeCluster& c, int rays, unsigned seed, int& decided, size_t& total_hits) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-1, 1);
    const Vec3 centre = c.bounds().center();
    const double R = 0.5 * c.bounds().size().length();
    const ClusterTracer tracer(c);
    std::vector<SurfaceHit> hits;
    std::vector<BruteHit> brute;
    for (int i = 0; i < rays; ++i) {
        Vec3 dir;
        do dir = {u(rng), u(rng), u(rng)};
        while (dir.length2() > 1 || dir.length2() < 1e-3);
        const Vec3 origin = centre + 2.5 * R * dir.normalized();
        const Vec3 target = centre + 0.8 * R * Vec3(u(rng), u(rng), u(rng));
        const Ray ray{origin, 0.37 * (target - origin)};  // not unit length on purpose
        if (!brute_force(c, ray, brute)) continue;
        ++decided;
        tracer.all_hits(ray.origin, ray.direction, 0, 1e30, hits);
        ASSERT_EQ(hits.size(), brute.size()) << "ray " << i;
        for (size_t k = 0; k < hits.size(); ++k) {
            EXPECT_EQ(hits[k].film, brute[k].film) << "ray " << i << " hit " << k;
            EXPECT_NEAR(hits[k].t, brute[k].t, 1e-9 * (1 + brute[k].t));
            EXPECT_NEAR(hits[k].normal.length(), 1, 1e-12);
            EXPECT_NEAR((hits[k].position - (ray.origin + hits[k].t * ray.direction)).length(), 0, 1e-12);
            // The normal is the film's, pointing from its front region into its back region.
            const Vec3 n = c.film_surface(hits[k].film).normal_at(hits[k].position).normalized();
            EXPECT_NEAR((hits[k].normal - n).length(), 0, 1e-12);
            EXPECT_EQ(hits[k].geometric_normal, hits[k].normal);
        }
        total_hits += hits.size();
        SurfaceHit first;
        ASSERT_EQ(tracer.first_hit(ray.origin, ray.direction, 0, 1e30, first), !brute.empty());
        if (!brute.empty()) {
            EXPECT_EQ(first.film, brute[0].film);
            EXPECT_NEAR(first.t, brute[0].t, 1e-9 * (1 + brute[0].t));
        }
        // The per-film routine the renderer's user geometry calls agrees too.
        for (const auto& b : brute) {
            const auto h = c.intersect_film(b.film, ray, b.t * (1 - 1e-9) - 1e-12, b.t * (1 + 1e-9) + 1e-12);
            ASSERT_TRUE(h.has_value());
            EXPECT_TRUE(c.film_bounds(b.film).intersects(h->position));
        }
    }
}

}  // namespace

TEST(Intersect, PolytopeHitsMatchBruteForceOverAllFilmSpheres) {
    for (Polytope p : {Polytope::Cell5, Polytope::Cell8, Polytope::Cell120}) {
        const auto c = PolytopeCluster::build(p);
        int decided = 0;
        size_t hits = 0;
        check_against_brute_force(*c, p == Polytope::Cell120 ? 400 : 300, 7, decided, hits);
        EXPECT_GT(decided, 250) << polytope_name(p);
        EXPECT_GT(hits, static_cast<size_t>(decided)) << polytope_name(p);  // rays cross several films
    }
}

TEST(Intersect, SwirledAndPlacedPolytopeMatchesBruteForce) {
    PolytopeOptions o;
    o.rotate4d_deg = {5, 0, 23, 11, -17, 31};
    o.pole_cell = 3;
    o.placement.scale = 0.7;
    o.placement.translation = {0.3, -0.2, 1.0};
    const auto c = PolytopeCluster::build(Polytope::Cell120, o);
    int decided = 0;
    size_t hits = 0;
    check_against_brute_force(*c, 300, 11, decided, hits);
    EXPECT_GT(decided, 250);
}

TEST(Intersect, FilmBoundsContainTheirFilms) {
    const auto c = PolytopeCluster::build(Polytope::Cell120);
    const TriangleMesh m = c->tessellate(6);
    for (size_t v = 0; v < m.positions.size(); ++v)
        ASSERT_TRUE(c->film_bounds(m.vertex_film[v]).intersects(m.positions[v]));
    // ... and are tight: every face of each film box is touched by the film (to 1e-3 of its size).
    std::vector<Box3> seen(c->films().size());
    const TriangleMesh fine = c->tessellate(24);
    for (size_t v = 0; v < fine.positions.size(); ++v) seen[fine.vertex_film[v]].extendBy(fine.positions[v]);
    for (size_t f = 0; f < seen.size(); ++f) {
        const Box3& b = c->film_bounds(static_cast<int>(f));
        const double tol = 1e-3 * b.size().length() + 1e-9;
        for (int k = 0; k < 3; ++k) {
            EXPECT_NEAR(b.min[k], seen[f].min[k], tol) << "film " << f;
            EXPECT_NEAR(b.max[k], seen[f].max[k], tol) << "film " << f;
        }
    }
}

// A ray along the axis of the equal double bubble (unit box fit: x from −1 to 1): outer cap of
// bubble 1, the flat interface at the middle, outer cap of bubble 2.
TEST(Intersect, RayAlongTheDoubleBubbleAxisCrossesThreeFilms) {
    const auto c = BubbleCluster::double_bubble(1.0);
    const ClusterTracer tracer(*c);
    std::vector<SurfaceHit> hits;
    tracer.all_hits({-5, 0, 0}, {1, 0, 0}, 0, 100, hits);
    ASSERT_EQ(hits.size(), 3u);
    EXPECT_NEAR(hits[0].t, 4, 1e-12);
    EXPECT_NEAR(hits[1].t, 5, 1e-12);
    EXPECT_NEAR(hits[2].t, 6, 1e-12);
    EXPECT_EQ(hits[0].film, 0);
    EXPECT_EQ(hits[1].film, 2);
    EXPECT_EQ(hits[2].film, 1);
    // Normals point out of region_front: outward on the outer caps; region 2 → 1 (−x) inside.
    EXPECT_NEAR(hits[0].normal.x, -1, 1e-12);
    EXPECT_NEAR(hits[1].normal.x, -1, 1e-12);
    EXPECT_EQ(c->films()[static_cast<size_t>(hits[1].film)].region_front, 2);
    EXPECT_NEAR(hits[2].normal.x, 1, 1e-12);
    SurfaceHit first;
    ASSERT_TRUE(tracer.first_hit({-5, 0, 0}, {1, 0, 0}, 4.5, 100, first));
    EXPECT_EQ(first.film, 2);
    // A ray that passes the junction ring outside misses.
    EXPECT_FALSE(tracer.first_hit({-5, 2, 0}, {1, 0, 0}, 0, 100, first));
}

TEST(Intersect, SingleBubbleIsHitTwice) {
    const auto c = BubbleCluster::single();
    const ClusterTracer tracer(*c);
    std::vector<SurfaceHit> hits;
    tracer.all_hits({0, 0, -3}, {0, 0, 2}, 0, 10, hits);
    ASSERT_EQ(hits.size(), 2u);
    EXPECT_NEAR(hits[0].t, 1, 1e-15);
    EXPECT_NEAR(hits[1].t, 2, 1e-15);
    EXPECT_NEAR(hits[0].normal.z, -1, 1e-15);
    EXPECT_NEAR(hits[1].normal.z, 1, 1e-15);
    std::array<Hit, 2> two;
    EXPECT_EQ(c->intersect_film_all(0, {{0, 0, -3}, {0, 0, 2}}, 0, 10, two), 2);
    EXPECT_EQ(c->intersect_film_all(0, {{0, 0, -3}, {0, 0, 2}}, 0, 1.5, two), 1);
    EXPECT_EQ(c->intersect_film_all(0, {{0, 0, -3}, {0, 0, -2}}, 0, 10, two), 0);
}

// A ray prepared once (unit direction and 1/|d| worked out beforehand, as a traversal does for
// all its candidate films) meets a film exactly where the plain ray does; a zero direction meets
// nothing rather than dividing by zero.
TEST(Intersect, PreparedRayHitsWhereThePlainRayHits) {
    const auto c = BubbleCluster::single();
    const Ray ray{{0.1, -0.2, -3}, {0.05, 0.02, 1.7}};
    std::array<Hit, 2> plain, prepared;
    const int n = c->intersect_film_all(0, ray, 0, 10, plain);
    ASSERT_EQ(n, 2);
    ASSERT_EQ(c->intersect_film_all(0, PreparedRay(ray), 0, 10, prepared), n);
    for (int i = 0; i < n; ++i) {
        EXPECT_EQ(plain[size_t(i)].t, prepared[size_t(i)].t);
        EXPECT_EQ(plain[size_t(i)].position, prepared[size_t(i)].position);
    }
    EXPECT_EQ(c->intersect_film_all(0, PreparedRay(Ray{{0, 0, -3}, {0, 0, 0}}), 0, 10, prepared), 0);
}
