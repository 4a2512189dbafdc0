// Speed of the renderer's per-ray work: the 120cell and hypercube presets at 320 × 180 on one
// thread (so that the figure is the cost per ray, not the machine's parallelism), per scheme and
// polarisation mode. Items are camera rays; the scene is built once, outside the timed loop.
// BM_Shortcut: the same renders with all shortcuts on (`all`) and with each one switched off alone
// (`no_NAME`), on the presets and on data/stack/grazing-stack.json, where early termination
// triggers: the CPU time a shortcut saves is the difference (docs/render.md). The ΔE00 each one
// adds is measured by `plateau study images --shortcuts`.
#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "render/scene.h"

using namespace plateau;

namespace {

struct Prepared {
    render::SceneSettings settings;
    render::BuiltScene built;
    explicit Prepared(const std::string& preset)
        : settings(preset.ends_with(".json") ? render::load_scene_file(std::string(PLATEAU_DATA_DIR) + "/" + preset,
                                                                       {"camera.width=320", "camera.height=180"})
                                             : render::load_preset(preset, {"camera.width=320", "camera.height=180"})),
          built(render::build_scene(settings)) {}
};

const Prepared& prepared(const std::string& preset) {
    // Never destroyed: the scenes' Embree devices must not be released by static destructors at
    // exit, after Embree's own statics are gone (rtcReleaseDevice then throws and terminates).
    static auto* const cache = new std::map<std::string, std::unique_ptr<Prepared>>;
    auto& p = (*cache)[preset];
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

void BM_Shortcut(benchmark::State& state, const std::string& scene, const std::string& scheme, const std::string& off) {
    const Prepared& p = prepared(scene);
    const auto sc = render::make_scene_scheme(p.settings, scheme);
    render::RenderSettings rs = p.settings.render;
    rs.threads = 1;
    rs.progress = false;
    rs.aovs.clear();
    for (const auto& sh : render::shortcut_table()) rs.shortcuts.*sh.flag = off != sh.name;
    long long stopped = 0;
    for (auto _ : state) {
        const auto r = render::render_image(p.settings.camera, p.built.scene(), *sc, rs);
        stopped = r.timings.terminated_early;
        benchmark::DoNotOptimize(r.xyz.data());
    }
    const double rays = double(p.settings.camera.width) * p.settings.camera.height;
    state.SetItemsProcessed(state.iterations() * (long long)rays);
    state.counters["stopped_per_ray"] = double(stopped) / rays;
}

const bool registered_shortcuts = [] {
    const std::pair<const char*, std::vector<const char*>> cases[] = {
        {"120cell", {"full", "uniform16", "wavenumber200", "rgb2", "lut"}},
        {"hypercube", {"full", "uniform16", "wavenumber200", "rgb2", "lut"}},
        {"stack/grazing-stack.json", {"full", "uniform16", "lut"}},
    };
    for (const auto& [scene, schemes] : cases)
        for (const char* scheme : schemes) {
            std::vector<std::string> offs = {""};
            for (const auto& sh : render::shortcut_table()) offs.emplace_back(sh.name);
            for (const auto& off : offs) {
                const std::string tag = off.empty() ? "all" : "no_" + off;
                benchmark::RegisterBenchmark(("BM_Shortcut/" + std::string(scene) + "/" + scheme + "/" + tag).c_str(),
                                             BM_Shortcut, std::string(scene), std::string(scheme), off)
                    ->Unit(benchmark::kMillisecond);
            }
        }
    return true;
}();

}  // namespace
