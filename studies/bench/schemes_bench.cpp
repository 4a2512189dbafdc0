// Speed of the batched film kernel and of every scheme's film() (Google Benchmark).
// Items are (node, s+p) evaluations for the kernel and (d, θ) evaluations for schemes.
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "spectral/film_kernel.h"
#include "spectral/scheme.h"

using namespace plateau;
using namespace plateau::spectral;

namespace {

std::vector<double> nodes_1nm() {
    std::vector<double> l;
    for (int i = 380; i <= 780; ++i) l.push_back(i);
    return l;
}

/// The thickness sweep every benchmark uses: 250 nm … 5 µm, stepping 0.37 nm.
struct Sweep {
    double d = 250;
    double next() {
        d += 0.37;
        if (d > 5000) d = 250;
        return d;
    }
};

/// Times film_kernel_sp over the sweep on `nodes`; items = nodes.
template <class Real>
void time_kernel_sp(benchmark::State& state, const FilmNodes& nodes, const KernelSettings& settings = {}) {
    std::vector<Real> rs(nodes.size()), rp(nodes.size()), ts(nodes.size()), tp(nodes.size());
    Sweep sw;
    for (auto _ : state) {
        film_kernel_sp<Real>(nodes, sw.next(), Real(0.8), {rs.data(), rp.data(), ts.data(), tp.data()}, settings);
        benchmark::DoNotOptimize(rs.data());
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(nodes.size()));
}

// Kernel: 401 nodes at 1 nm, constant index (per-hit Fresnel terms), R and T for s and p.
template <class Real>
void BM_Kernel_sp(benchmark::State& state) {
    time_kernel_sp<Real>(state, FilmNodes::make(nodes_1nm(), optics::IorModel::constant(1.33)));
    state.SetLabel("items = nodes (Rs,Rp,Ts,Tp)");
}

// Kernel, unpolarised outputs (R, T).
template <class Real>
void BM_Kernel_RT(benchmark::State& state) {
    const auto l = nodes_1nm();
    const FilmNodes nodes = FilmNodes::make(l, optics::IorModel::constant(1.33));
    std::vector<Real> r(l.size()), t(l.size());
    Sweep sw;
    for (auto _ : state) {
        film_kernel<Real>(nodes, sw.next(), Real(0.8), r.data(), t.data());
        benchmark::DoNotOptimize(r.data());
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(l.size()));
}

// Kernel on nodes even in wavenumber (cosine recurrence on/off).
template <class Real, bool Recurrence>
void BM_Kernel_wavenumber(benchmark::State& state) {
    std::vector<double> l;
    const int N = static_cast<int>(state.range(0));
    for (int i = N - 1; i >= 0; --i) l.push_back(1.0 / (1.0 / 780 + (1.0 / 380 - 1.0 / 780) * i / (N - 1)));
    KernelSettings st;
    st.recurrence = Recurrence;
    time_kernel_sp<Real>(state, FilmNodes::make(l, optics::IorModel::constant(1.33)), st);
}

// Kernel with a dispersive index (per-node Fresnel terms).
template <class Real>
void BM_Kernel_dispersive(benchmark::State& state) {
    time_kernel_sp<Real>(state, FilmNodes::make(nodes_1nm(), optics::IorModel::water()));
}

// A scheme's film(d, cos θi): XYZ of R and T (the unit the study times).
void BM_SchemeFilm(benchmark::State& state, const std::string& spec) {
    SchemeOptions o;
    const auto s = make_scheme(spec, o);
    Sweep sw;
    double ci = 0.8, sum = 0;
    for (auto _ : state) {
        const FilmColour f = s->film(sw.next(), ci);
        sum += f.R.y;
        benchmark::DoNotOptimize(sum);
    }
    state.SetItemsProcessed(static_cast<int64_t>(state.iterations()));
    state.SetLabel(std::to_string(s->node_count()) + " nodes");
}

}  // namespace

BENCHMARK(BM_Kernel_sp<float>);
BENCHMARK(BM_Kernel_sp<double>);
BENCHMARK(BM_Kernel_RT<float>);
BENCHMARK(BM_Kernel_RT<double>);
BENCHMARK(BM_Kernel_wavenumber<float, true>)->Arg(32)->Arg(128)->Arg(401);
BENCHMARK(BM_Kernel_wavenumber<float, false>)->Arg(32)->Arg(128)->Arg(401);
BENCHMARK(BM_Kernel_wavenumber<double, true>)->Arg(401);
BENCHMARK(BM_Kernel_wavenumber<double, false>)->Arg(401);
BENCHMARK(BM_Kernel_dispersive<float>);
BENCHMARK(BM_Kernel_dispersive<double>);
BENCHMARK_CAPTURE(BM_SchemeFilm, full, std::string("full"));
BENCHMARK_CAPTURE(BM_SchemeFilm, rgb1, std::string("rgb1"));
BENCHMARK_CAPTURE(BM_SchemeFilm, rgb2, std::string("rgb2"));
BENCHMARK_CAPTURE(BM_SchemeFilm, rgbK_4, std::string("rgbK:4"));
BENCHMARK_CAPTURE(BM_SchemeFilm, uniform41, std::string("uniform41"));
BENCHMARK_CAPTURE(BM_SchemeFilm, uniform81, std::string("uniform81"));
BENCHMARK_CAPTURE(BM_SchemeFilm, wavenumber32, std::string("wavenumber32"));
BENCHMARK_CAPTURE(BM_SchemeFilm, gauss16, std::string("gauss16"));
BENCHMARK_CAPTURE(BM_SchemeFilm, hero8, std::string("hero8"));
BENCHMARK_CAPTURE(BM_SchemeFilm, hero8_16, std::string("hero8:16"));
BENCHMARK_CAPTURE(BM_SchemeFilm, incoherent, std::string("incoherent"));
BENCHMARK_CAPTURE(BM_SchemeFilm, fourier, std::string("fourier"));
BENCHMARK_CAPTURE(BM_SchemeFilm, fourier_table, std::string("fourier-table"));
BENCHMARK_CAPTURE(BM_SchemeFilm, lut, std::string("lut"));
BENCHMARK_CAPTURE(BM_SchemeFilm, adaptive_1, std::string("adaptive:1"));

namespace {
// `full` per (d, θ) through the float kernel and float weights (the renderer's path).
void BM_FullFilmFloat(benchmark::State& state) {
    SchemeOptions o;
    const auto s = make_scheme("full", o);
    const auto* p = as_spectral_path(*s);
    Sweep sw;
    double sum = 0;
    for (auto _ : state) {
        sum += p->film_float(sw.next(), 0.8).R.y;
        benchmark::DoNotOptimize(sum);
    }
    state.SetItemsProcessed(static_cast<int64_t>(state.iterations()));
}
}  // namespace
BENCHMARK(BM_FullFilmFloat);
