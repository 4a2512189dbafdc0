// Speed of the cluster queries the renderer and the thickness tools make: building a cluster and
// its Embree tracer (render/cluster_tracer.h), all hits / the first hit along a ray, one film's
// intersection, one thickness evaluation. (These benchmarks also measured the hand-written
// bounding-volume hierarchy beside Embree for rays; it was slower and answers only nearest-point
// queries now: docs/cluster.md, "Ray queries: Embree only".)
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "geometry/cluster_factory.h"
#include "geometry/polytope.h"
#include "render/cluster_tracer.h"
#include "thickness/thickness_field.h"

using namespace plateau;
using namespace plateau::geometry;

namespace {

/// Rays from a sphere of radius 3 towards random points of the unit box (clusters are fitted
/// into it): most of them cross the cluster.
std::vector<Ray> random_rays(size_t n) {
    std::mt19937_64 rng(1);
    std::uniform_real_distribution<double> u(-1, 1);
    std::vector<Ray> rays;
    while (rays.size() < n) {
        const Vec3 d{u(rng), u(rng), u(rng)};
        if (d.length2() > 1 || d.length2() < 1e-2) continue;
        const Vec3 o = 3.0 * d.normalized();
        const Vec3 target = 0.8 * Vec3(u(rng), u(rng), u(rng));
        rays.push_back({o, (target - o).normalized()});
    }
    return rays;
}

/// Rays from one point, as a camera's are: from the 120cell preset's camera position towards
/// random points of the unit box.
std::vector<Ray> camera_rays(size_t n) {
    std::mt19937_64 rng(2);
    std::uniform_real_distribution<double> u(-1, 1);
    const Vec3 o{2.3, 0.9, 3.3};
    std::vector<Ray> rays;
    while (rays.size() < n) rays.push_back({o, (0.8 * Vec3(u(rng), u(rng), u(rng)) - o).normalized()});
    return rays;
}

void BM_BuildCluster(benchmark::State& state, const char* name) {
    for (auto _ : state) benchmark::DoNotOptimize(make_cluster(name));
}

void BM_BuildTracer(benchmark::State& state, const char* name) {
    const auto c = make_cluster(name);
    for (auto _ : state) {
        const render::ClusterTracer tracer(*c);
        benchmark::DoNotOptimize(tracer.tracer().bounds());
    }
}

/// All hits along each of `rays` in turn (a power of two of them: the index is masked, no
/// division in the timed loop), and the hits per ray.
void all_hits_loop(benchmark::State& state, const char* name, const std::vector<Ray>& rays) {
    const auto c = make_cluster(name);
    const render::ClusterTracer tracer(*c);
    std::vector<render::SurfaceHit> hits;
    size_t i = 0, total = 0;
    for (auto _ : state) {
        const Ray& r = rays[i++ & (rays.size() - 1)];
        tracer.all_hits(r.origin, r.direction, 0, 1e30, hits);
        total += hits.size();
        benchmark::DoNotOptimize(hits.data());
    }
    state.counters["hits_per_ray"] =
        benchmark::Counter(static_cast<double>(total) / static_cast<double>(state.iterations()));
}

void BM_AllHits(benchmark::State& state, const char* name) { all_hits_loop(state, name, random_rays(4096)); }

/// BM_AllHits for rays from one point (what a render traces).
void BM_CameraRayHits(benchmark::State& state, const char* name) { all_hits_loop(state, name, camera_rays(4096)); }

void BM_FirstHit(benchmark::State& state, const char* name) {
    const auto c = make_cluster(name);
    const render::ClusterTracer tracer(*c);
    const auto rays = random_rays(4096);
    render::SurfaceHit hit;
    size_t i = 0;
    for (auto _ : state) {
        const Ray& r = rays[i++ & 4095];
        benchmark::DoNotOptimize(tracer.first_hit(r.origin, r.direction, 0, 1e30, hit));
    }
}

// One film's routine, as an Embree user-geometry callback would call it for a candidate film.
void BM_IntersectOneFilm(benchmark::State& state) {
    const auto c = PolytopeCluster::build(Polytope::Cell120);
    const auto rays = random_rays(4096);
    size_t i = 0;
    std::array<Hit, 2> out;
    for (auto _ : state) {
        benchmark::DoNotOptimize(c->intersect_film_all(static_cast<int>(i % 720), rays[i & 4095], 0, 1e30, out));
        ++i;
    }
}

void BM_ThicknessAtHit(benchmark::State& state) {
    const thickness::ThicknessField f;
    const thickness::BubbleFrame frame{{0.1, 0.2, 0.3}, 0.4};
    std::mt19937_64 rng(2);
    std::uniform_real_distribution<double> u(-0.4, 0.4);
    std::vector<Vec3> pts(4096);
    for (auto& p : pts) p = frame.centre + Vec3(u(rng), u(rng), u(rng));
    size_t i = 0;
    for (auto _ : state) {
        benchmark::DoNotOptimize(f.thickness_nm(static_cast<int>(i & 31), pts[i & 4095], frame));
        ++i;
    }
}

}  // namespace

BENCHMARK_CAPTURE(BM_BuildCluster, 120cell, "120cell")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_BuildCluster, evolver, PLATEAU_DATA_DIR "/evolver/double_bubble_equal.off")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_BuildTracer, 120cell, "120cell")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_BuildTracer, evolver, PLATEAU_DATA_DIR "/evolver/double_bubble_equal.off")
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_AllHits, 120cell, "120cell");
BENCHMARK_CAPTURE(BM_AllHits, hypercube, "8cell");
BENCHMARK_CAPTURE(BM_AllHits, double_bubble, "double-bubble:0.5");
BENCHMARK_CAPTURE(BM_AllHits, evolver, PLATEAU_DATA_DIR "/evolver/double_bubble_equal.off");
BENCHMARK_CAPTURE(BM_CameraRayHits, 120cell, "120cell");
BENCHMARK_CAPTURE(BM_CameraRayHits, hypercube, "8cell");
BENCHMARK_CAPTURE(BM_FirstHit, 120cell, "120cell");
BENCHMARK_CAPTURE(BM_FirstHit, evolver, PLATEAU_DATA_DIR "/evolver/double_bubble_equal.off");
BENCHMARK(BM_IntersectOneFilm);
BENCHMARK(BM_ThicknessAtHit);
