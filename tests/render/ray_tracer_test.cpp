#include "render/ray_tracer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

using namespace plateau::render;
using Imath::V3d;

namespace {
// Full spheres as "films", intersected in closed form, as an AnalyticFilms for the tracer.
class Spheres : public AnalyticFilms {
public:
    std::vector<std::pair<V3d, double>> s;
    size_t count() const override { return s.size(); }
    Imath::Box3d bounds(size_t i) const override {
        const V3d r(s[i].second, s[i].second, s[i].second);
        return {s[i].first - r, s[i].first + r};
    }
    int intersect(size_t i, const V3d& o, const V3d& d, double tmin, double tmax, SurfaceHit out[2]) const override {
        const V3d oc = o - s[i].first;
        const double b = oc.dot(d), c = oc.dot(oc) - s[i].second * s[i].second, disc = b * b - c;
        if (disc < 0) return 0;
        int n = 0;
        for (double t : {-b - std::sqrt(disc), -b + std::sqrt(disc)})
            if (t > tmin && t < tmax) {
                out[n].t = t;
                out[n].position = o + d * t;
                out[n].normal = (out[n].position - s[i].first) / s[i].second;
                out[n].film = int(i);
                ++n;
            }
        return n;
    }
};
}  // namespace

TEST(RayTracer, FindsEveryAnalyticHitSortedByDistance) {
    Spheres sp;
    sp.s = {{{0, 0, 0}, 1.0}, {{0, 0, 0}, 0.5}, {{0.2, 0, 0}, 0.2}};
    RayTracer rt(&sp, nullptr);
    std::vector<SurfaceHit> hits;
    rt.all_hits({-5, 0, 0}, {1, 0, 0}, 0, 1e30, hits);
    ASSERT_EQ(hits.size(), 6u);
    const double expect[6] = {4.0, 4.5, 5.0, 5.4, 5.5, 6.0};
    for (int i = 0; i < 6; ++i) EXPECT_NEAR(hits[i].t, expect[i], 1e-12) << i;
    // A ray that misses everything reports nothing.
    rt.all_hits({-5, 3, 0}, {1, 0, 0}, 0, 1e30, hits);
    EXPECT_TRUE(hits.empty());
    // tmax cuts the list.
    rt.all_hits({-5, 0, 0}, {1, 0, 0}, 0, 5.2, hits);
    EXPECT_EQ(hits.size(), 3u);
}

TEST(RayTracer, AgreesWithBruteForceOnRandomRays) {
    Spheres sp;
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int i = 0; i < 40; ++i) sp.s.push_back({{u(rng), u(rng), u(rng)}, 0.1 + 0.4 * std::abs(u(rng))});
    RayTracer rt(&sp, nullptr);
    std::vector<SurfaceHit> hits;
    for (int k = 0; k < 500; ++k) {
        const V3d o(u(rng) * 4, u(rng) * 4, 4);
        const V3d d = (V3d(u(rng), u(rng), u(rng)) - o).normalized();
        rt.all_hits(o, d, 0, 1e30, hits);
        size_t brute = 0;
        SurfaceHit tmp[2];
        for (size_t i = 0; i < sp.count(); ++i) brute += size_t(sp.intersect(i, o, d, 0, 1e30, tmp));
        EXPECT_EQ(hits.size(), brute);
        for (size_t i = 1; i < hits.size(); ++i) EXPECT_LE(hits[i - 1].t, hits[i].t);
    }
}

TEST(RayTracer, MeshHitsCarryFilmIdsAndSharedEdgesCountOnce) {
    // Two unit squares at z = 0 (film 7) and z = 1 (film 9), each two triangles sharing the
    // diagonal; a ray exactly through the diagonal must see each film once.
    FilmMesh m;
    for (float z : {0.0f, 1.0f})
        for (auto [x, y] : {std::pair{0.f, 0.f}, {1.f, 0.f}, {1.f, 1.f}, {0.f, 1.f}}) {
            m.positions.push_back({x, y, z});
            m.normals.push_back({0, 0, 1});
        }
    m.indices = {0, 1, 2, 0, 2, 3, 4, 5, 6, 4, 6, 7};
    m.film_of_triangle = {7, 7, 9, 9};
    RayTracer rt(nullptr, &m);
    std::vector<SurfaceHit> hits;
    rt.all_hits({0.5, 0.5, -1}, {0, 0, 1}, 0, 1e30, hits);
    ASSERT_EQ(hits.size(), 2u);
    EXPECT_EQ(hits[0].film, 7);
    EXPECT_EQ(hits[1].film, 9);
    EXPECT_NEAR(hits[0].t, 1.0, 1e-6);
    EXPECT_NEAR(hits[1].t, 2.0, 1e-6);
    EXPECT_NEAR(hits[0].normal.z, 1.0, 1e-12);
    rt.all_hits({0.25, 0.75, -1}, {0, 0, 1}, 0, 1e30, hits);
    EXPECT_EQ(hits.size(), 2u);
}

// Embree asserts that a ray's origin is below 1.844e18 in magnitude (RayK::valid); the tracer
// must answer "no hit" for such a ray instead of letting the process abort.
TEST(RayTracer, RaysEmbreeWouldRejectSeeNothing) {
    Spheres s;
    s.s = {{V3d(0, 0, 0), 1.0}};
    RayTracer rt(&s, nullptr);
    std::vector<SurfaceHit> hits;
    rt.all_hits(V3d(0, 0, 1e19), V3d(0, 0, -1), 0, std::numeric_limits<double>::infinity(), hits);
    EXPECT_TRUE(hits.empty());
    rt.all_hits(V3d(0, 0, 5), V3d(0, 0, std::nan("")), 0, 1e30, hits);
    EXPECT_TRUE(hits.empty());
    rt.all_hits(V3d(0, 0, 5), V3d(0, 0, -1), 0, std::numeric_limits<double>::infinity(), hits);
    EXPECT_EQ(hits.size(), 2u);  // the same tracer still sees the sphere from a valid origin
}
