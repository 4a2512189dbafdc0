// Speed of re-colouring a cluster when the camera moves (`plateau view`): the 120-cell at the
// viewer's default resolution (6), the 120cell preset's thickness field. Items are vertices.
// Wall-clock times (UseRealTime): the per-vertex loops run in parallel through TBB.
#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

#include "geometry/cluster_factory.h"
#include "io/display_colour.h"
#include "render/scene.h"
#include "render/vertex_colours.h"
#include "thickness/thickness_field.h"

using namespace plateau;

namespace {

struct Setup {
    render::ThicknessMesh mesh;
    std::vector<double> cos_i;
    std::unique_ptr<spectral::Scheme> full, rgb2;
    Imath::V3d eye{2.3, 0.9, 3.3};  // the 120cell preset's camera
    Setup() {
        const auto s = render::load_preset("120cell", {});
        const auto cluster = geometry::make_cluster("120cell");
        const thickness::ThicknessField field(s.thickness);
        mesh = render::tessellate_with_thickness(*cluster, 6, field);
        cos_i = render::cos_incidence_from(mesh.mesh, eye);
        full = spectral::make_scheme("full", {});
        rgb2 = spectral::make_scheme("rgb2", {});
    }
};
const Setup& setup() {
    static const Setup s;
    return s;
}

void BM_Reference_Direct(benchmark::State& state) {
    const auto& s = setup();
    for (auto _ : state) benchmark::DoNotOptimize(render::reflected_xyz(*s.full, s.mesh.thickness_nm, s.cos_i));
    state.SetItemsProcessed(state.iterations() * static_cast<long>(s.cos_i.size()));
}
BENCHMARK(BM_Reference_Direct)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Reference_TableBuild(benchmark::State& state) {
    const auto& s = setup();
    for (auto _ : state) {
        const render::TabulatedReference table(*s.full, 1100);
        benchmark::DoNotOptimize(&table.table());
    }
}
BENCHMARK(BM_Reference_TableBuild)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Reference_TableLookup(benchmark::State& state) {
    const auto& s = setup();
    const render::TabulatedReference table(*s.full, 1100);
    std::vector<colour::XYZ> out(s.cos_i.size());
    for (auto _ : state) {
        for (size_t i = 0; i < out.size(); ++i) out[i] = table(s.mesh.thickness_nm[i], s.cos_i[i]);
        benchmark::DoNotOptimize(out.data());
    }
    state.SetItemsProcessed(state.iterations() * static_cast<long>(s.cos_i.size()));
}
BENCHMARK(BM_Reference_TableLookup)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Scheme_rgb2(benchmark::State& state) {
    const auto& s = setup();
    for (auto _ : state) benchmark::DoNotOptimize(render::reflected_xyz(*s.rgb2, s.mesh.thickness_nm, s.cos_i));
    state.SetItemsProcessed(state.iterations() * static_cast<long>(s.cos_i.size()));
}
BENCHMARK(BM_Scheme_rgb2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_DeltaE00(benchmark::State& state) {
    const auto& s = setup();
    const auto a = render::reflected_xyz(*s.full, s.mesh.thickness_nm, s.cos_i);
    const auto b = render::reflected_xyz(*s.rgb2, s.mesh.thickness_nm, s.cos_i);
    const colour::XYZ white = colour::Colorimeter(colour::Observer::CIE1931_2deg, colour::Illuminant::D65()).white();
    for (auto _ : state) benchmark::DoNotOptimize(render::delta_e00(a, b, white));
    state.SetItemsProcessed(state.iterations() * static_cast<long>(s.cos_i.size()));
}
BENCHMARK(BM_DeltaE00)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_DisplayColours(benchmark::State& state) {
    const auto& s = setup();
    const auto a = render::reflected_xyz(*s.full, s.mesh.thickness_nm, s.cos_i);
    std::vector<float> xyz;
    for (const auto& c : a)
        for (double v : {c.x, c.y, c.z}) xyz.push_back(static_cast<float>(v));
    for (auto _ : state) benchmark::DoNotOptimize(io::display_rgb8(io::xyz_to_linear_rec709(xyz), 3.0));
    state.SetItemsProcessed(state.iterations() * static_cast<long>(s.cos_i.size()));
}
BENCHMARK(BM_DisplayColours)->Unit(benchmark::kMillisecond)->UseRealTime();

/// The whole per-camera-move update with the default scheme list (rgb2), reference direct or table.
void BM_Update(benchmark::State& state) {
    const auto& s = setup();
    const auto mode = state.range(0) ? render::ReferenceEvaluation::Table : render::ReferenceEvaluation::Direct;
    render::VertexColouring c({}, {"rgb2"}, mode);
    c.update(s.mesh, s.eye, false);  // builds the table once
    double angle = 0;
    for (auto _ : state) {
        angle += 0.01;
        c.update(s.mesh, s.eye + Imath::V3d(angle, 0, 0), false);
    }
    state.SetItemsProcessed(state.iterations() * static_cast<long>(s.cos_i.size()));
    state.SetLabel(std::to_string(s.cos_i.size()) + " vertices");
}
BENCHMARK(BM_Update)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
