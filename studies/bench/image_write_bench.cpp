// Speed and size of writing renders (`plateau render`'s outputs at 1920x1080): OpenEXR with each
// compression, every channel float or half where half is enough (docs/render.md, "EXR storage"),
// and PNG with each zlib level and row filter, and both as `plateau render` writes them. Images:
// the hypercube and 120cell presets with their outputs (R, G, B + AOVs), rendered once.
// Wall-clock times (UseRealTime): OpenEXR compresses line blocks on every core. Counter "MB" is
// the size of the file written; CPU time is the whole process's (every thread).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "io/image_io.h"
#include "io/ocio.h"
#include "render/output.h"
#include "render/scene.h"

using namespace plateau;
namespace fs = std::filesystem;

namespace {

struct Render {
    render::RenderResult result;
    io::FloatImage exr;
    std::vector<std::uint8_t> png;
};

Render make(const char* preset, const std::vector<std::string>& sets) {
    std::vector<std::string> all = {"camera.width=1920", "camera.height=1080", "render.progress=false"};
    all.insert(all.end(), sets.begin(), sets.end());
    const auto s = render::load_preset(preset, all);
    const auto built = render::build_scene(s);
    const auto scheme = render::make_scene_scheme(s, s.scheme);
    Render r;
    r.result = render::render_image(s.camera, built.scene(), *scheme, s.render);
    r.exr = render::render_exr_image(r.result, "lin_rec709", render::render_metadata(s, r.result));
    r.png = render::render_png_pixels(r.result, io::ImageLook{0.0, true}, io::kViewACES);
    return r;
}

const Render& hypercube() {
    static const Render r = make("hypercube", {});
    return r;
}
const Render& cell120() {
    static const Render r = make("120cell", {});
    return r;
}

fs::path scratch(const std::string& name) {
    static const fs::path dir = [] {
        fs::path d = fs::temp_directory_path() / ("plateau_bench_write_" + std::to_string(::getpid()));
        fs::create_directories(d);
        return d;
    }();
    return dir / name;
}

double megabytes(const fs::path& p) { return double(fs::file_size(p)) / 1e6; }

/// Channel precision: every channel float, or half where 11 bits are enough (render::
/// default_half_channels: colour and normals half; thickness, depth, film id, spectra float).
std::vector<std::string> halves(const io::FloatImage& img, int precision) {
    if (precision == 0) return {};
    if (precision == 2) return img.channels;
    return render::default_half_channels(img.channels);
}

void BM_ExrWrite(benchmark::State& state, const Render& (*image)(), const char* compression) {
    const auto& img = image().exr;
    io::ExrStorage storage;
    storage.compression = compression;
    storage.half_channels = halves(img, int(state.range(0)));
    const auto path = scratch(std::string("w_") + compression + ".exr");
    for (auto _ : state) io::write_exr(path.string(), img, storage);
    state.counters["MB"] = megabytes(path);
    state.SetLabel(state.range(0) == 0 ? "all float" : state.range(0) == 1 ? "half where enough" : "all half");
}

void BM_PngWrite(benchmark::State& state) {
    const auto& r = hypercube();
    io::PngStorage storage;
    storage.level = int(state.range(0));
    static const char* filters[] = {"adaptive", "none", "sub", "up", "paeth"};
    storage.filter = filters[state.range(1)];
    const auto path = scratch("w.png");
    for (auto _ : state) io::write_png(path.string(), r.result.width, r.result.height, 3, r.png, {}, storage);
    state.counters["MB"] = megabytes(path);
    state.SetLabel(storage.filter);
}

void BM_PngPixels(benchmark::State& state) {
    const auto& r = hypercube();
    for (auto _ : state)
        benchmark::DoNotOptimize(render::render_png_pixels(r.result, io::ImageLook{0.0, true}, io::kViewACES).data());
}

void BM_ExrImage(benchmark::State& state) {
    const auto& r = cell120();
    for (auto _ : state) benchmark::DoNotOptimize(render::render_exr_image(r.result, "lin_rec709", {}).pixels.data());
}

/// What `plateau render` does after rendering (render::write_render_outputs: EXR and PNG at
/// once), with the preset's outputs and the given EXR compression, channels "half where enough".
void BM_RenderOutputs(benchmark::State& state, const Render& (*image)(), const char* compression) {
    const auto& r = image();
    render::OutputSettings o;
    o.exr = scratch("out.exr").string();
    o.png = scratch("out.png").string();
    o.compression = compression;
    for (auto _ : state) render::write_render_outputs(r.result, o, r.exr.attributes);
    state.counters["MB"] = megabytes(o.exr) + megabytes(o.png);
}

}  // namespace

#define PLATEAU_OUTPUTS_BENCH(img, c)                        \
    BENCHMARK_CAPTURE(BM_RenderOutputs, img##_##c, &img, #c) \
        ->Unit(benchmark::kMillisecond)                      \
        ->MeasureProcessCPUTime()                            \
        ->UseRealTime()
BENCHMARK_CAPTURE(BM_RenderOutputs, hypercube_zips_level1, &hypercube, "zips:1")
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();
PLATEAU_OUTPUTS_BENCH(hypercube, zips);
PLATEAU_OUTPUTS_BENCH(hypercube, zip);
PLATEAU_OUTPUTS_BENCH(hypercube, rle);
PLATEAU_OUTPUTS_BENCH(hypercube, piz);
BENCHMARK_CAPTURE(BM_RenderOutputs, cell120_zips_level1, &cell120, "zips:1")
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();
PLATEAU_OUTPUTS_BENCH(cell120, zips);
PLATEAU_OUTPUTS_BENCH(cell120, zip);
PLATEAU_OUTPUTS_BENCH(cell120, rle);
PLATEAU_OUTPUTS_BENCH(cell120, piz);

#define PLATEAU_EXR_BENCH(img, c)                       \
    BENCHMARK_CAPTURE(BM_ExrWrite, img##_##c, &img, #c) \
        ->DenseRange(0, 2)                              \
        ->Unit(benchmark::kMillisecond)                 \
        ->MeasureProcessCPUTime()                       \
        ->UseRealTime()
PLATEAU_EXR_BENCH(hypercube, none);
PLATEAU_EXR_BENCH(hypercube, zips);
PLATEAU_EXR_BENCH(hypercube, zip);
PLATEAU_EXR_BENCH(hypercube, piz);
PLATEAU_EXR_BENCH(hypercube, pxr24);
PLATEAU_EXR_BENCH(hypercube, b44);
PLATEAU_EXR_BENCH(hypercube, dwaa);
PLATEAU_EXR_BENCH(hypercube, dwab);
PLATEAU_EXR_BENCH(hypercube, rle);
BENCHMARK_CAPTURE(BM_ExrWrite, hypercube_zips_level1, &hypercube, "zips:1")
    ->DenseRange(0, 2)
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();
PLATEAU_EXR_BENCH(cell120, zips);
BENCHMARK_CAPTURE(BM_ExrWrite, cell120_zips_level1, &cell120, "zips:1")
    ->DenseRange(0, 2)
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();
PLATEAU_EXR_BENCH(cell120, rle);
PLATEAU_EXR_BENCH(cell120, zip);
PLATEAU_EXR_BENCH(cell120, piz);
PLATEAU_EXR_BENCH(cell120, dwaa);
PLATEAU_EXR_BENCH(cell120, b44);
BENCHMARK(BM_PngWrite)
    ->ArgsProduct({{1, 2, 3, 6, 9}, {0, 1, 2, 3, 4}})
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();
BENCHMARK(BM_PngPixels)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ExrImage)->Unit(benchmark::kMillisecond)->UseRealTime();
