// Speed of the renderer's per-ray work: the 120cell and hypercube presets at 320 × 180 on one
// thread (so that the figure is the cost per ray, not the machine's parallelism), per scheme and
// polarisation mode. Items are camera rays; the scene is built once, outside the timed loop.
#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <string>

#include "render/scene.h"

using namespace plateau;

namespace {

struct Prepared {
    render::SceneSettings settings;
    render::BuiltScene built;
    explicit Prepared(const std::string& preset)
        : settings(render::load_preset(preset, {"camera.width=320", "camera.height=180"})),
          built(render::build_scene(settings)) {}
};

const Prepared& prepared(const std::string& preset) {
    static std::map<std::string, std::unique_ptr<Prepared>> cache;
    auto& p = cache[preset];
    if (!p) p = std::make_unique<Prepared>(preset);
    return *p;
}

void BM_Render(benchmark::State& state, const std::string& preset, const std::string& scheme, bool tracked) {
    const Prepared& p = prepared(preset);
    const auto sc = render::make_scene_scheme(p.settings, scheme);
    render::RenderSettings rs = p.settings.render;
    rs.threads = 1;
    rs.progress = false;
    rs.aovs.clear();
    rs.polarisation_tracked = tracked;
    long long hits = 0;
    for (auto _ : state) {
        const auto r = render::render_image(p.settings.camera, p.built.scene(), *sc, rs);
        hits = r.timings.film_hits;
        benchmark::DoNotOptimize(r.xyz.data());
    }
    const double rays = double(p.settings.camera.width) * p.settings.camera.height;
    state.SetItemsProcessed(state.iterations() * (long long)rays);
    state.counters["hits_per_ray"] = double(hits) / rays;
}

#define PLATEAU_RENDER_BENCH(preset, scheme, tag)                                                           \
    BENCHMARK_CAPTURE(BM_Render, preset##_##tag, std::string(#preset), std::string(scheme), false)          \
        ->Unit(benchmark::kMillisecond);                                                                    \
    BENCHMARK_CAPTURE(BM_Render, preset##_##tag##_tracked, std::string(#preset), std::string(scheme), true) \
        ->Unit(benchmark::kMillisecond)

PLATEAU_RENDER_BENCH(120cell, "full", full);
PLATEAU_RENDER_BENCH(120cell, "uniform16", uniform16);
PLATEAU_RENDER_BENCH(120cell, "rgb2", rgb2);
PLATEAU_RENDER_BENCH(120cell, "hero8", hero8);
PLATEAU_RENDER_BENCH(120cell, "wavenumber200", wavenumber200);
PLATEAU_RENDER_BENCH(120cell, "lut", lut);
PLATEAU_RENDER_BENCH(120cell, "fourier-table", fourier_table);
PLATEAU_RENDER_BENCH(hypercube, "full", full);
PLATEAU_RENDER_BENCH(hypercube, "uniform16", uniform16);

}  // namespace
