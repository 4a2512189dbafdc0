#include "render/renderer.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>

#include "colour/colorimetry.h"
#include "common/error.h"
#include "common/random.h"
#include "render/aov.h"
#include "render/progress.h"
#include "spectral/film_stack.h"

namespace plateau::render {

using Imath::V3d;

const std::vector<ShortcutInfo>& shortcut_table() {
    static const std::vector<ShortcutInfo> t = {
        {"skip_misses", &Shortcuts::skip_misses,
         "exact to float rounding (deterministic schemes); a stochastic scheme's miss gets its expected value"},
        {"early_termination", &Shortcuts::early_termination,
         "drops at most throughput_cutoff times the brightest light per node (spectral-path schemes)"},
        {"single_polarisation", &Shortcuts::single_polarisation, "bit-identical"},
        {"recurrence", &Shortcuts::recurrence, "within a few float roundings of the direct phase (more accurate)"},
        {"skip_unused_aovs", &Shortcuts::skip_unused_aovs, "bit-identical colour and requested AOVs"},
    };
    return t;
}

namespace {

// Per-pixel random numbers: a stateless hash of (seed, pixel, sample).
std::uint64_t mix64(std::uint64_t z) { return splitmix64(z); }

struct Scratch {
    std::unique_ptr<spectral::FilmStack> stack;  // this thread's accumulator
    std::vector<SurfaceHit> hits;
    double first_thickness_nm = 0;  // of hits.front(), for the thickness AOV
};

struct Counters {
    std::atomic<long long> hits{0}, early{0};
};

/// How a render composes films: the scheme's accumulator lit by the environment's emitters,
/// with the render's polarisation mode and shortcuts.
std::unique_ptr<spectral::FilmStack> make_render_stack(const spectral::Scheme& scheme, const Environment& env,
                                                       const RenderSettings& rs) {
    spectral::StackSettings st;
    st.polarisation = rs.polarisation_tracked ? spectral::Polarisation::Tracked : spectral::Polarisation::Averaged;
    st.precision = spectral::Precision::Float;
    st.single_polarisation = rs.shortcuts.single_polarisation;
    st.recurrence = rs.shortcuts.recurrence;
    st.throughput_cutoff = rs.shortcuts.early_termination ? rs.throughput_cutoff : 0.0;
    std::vector<colour::TabulatedSpectrum> emitters;
    for (const auto& e : env.emitters()) emitters.push_back(e.radiance);
    return scheme.film_stack(st, emitters);
}

/// One camera ray through its films, front to back: each film reflects what the environment
/// shows in its mirror direction and filters what lies behind it; the background last.
void trace(const FilmScene& scene, Scratch& s, const V3d& o, const V3d& d, std::uint64_t stream, colour::XYZ& sum,
           float* spectral_out, Counters& counters) {
    spectral::FilmStack& stack = *s.stack;
    stack.begin(stream);
    V3d last = o;
    for (const SurfaceHit& h : s.hits) {
        V3d n = h.normal;
        double dn = d.dot(n);
        if (dn > 0) n = -n, dn = -dn;
        const double cos_i = std::min(1.0, -dn);
        const double thick = scene.thickness_nm(h.film, h.position);
        if (&h == &s.hits.front()) s.first_thickness_nm = thick;
        const bool going = stack.add_film(thick, cos_i, scene.environment->lookup(h.position, d - n * (2.0 * dn)));
        counters.hits.fetch_add(1, std::memory_order_relaxed);
        last = h.position;
        if (!going) {
            counters.early.fetch_add(1, std::memory_order_relaxed);
            break;
        }
    }
    stack.finish(scene.environment->lookup(last, d), sum);
    if (spectral_out) stack.add_spectral_radiance(spectral_out);
}

}  // namespace

RenderResult render_image(const CameraSettings& cam_settings, const FilmScene& scene, const spectral::Scheme& scheme,
                          const RenderSettings& rs) {
    const auto t0 = std::chrono::steady_clock::now();
    PLATEAU_CHECK(scene.tracer && scene.environment && scene.thickness_nm);
    // The AOVs computed, in channel order: those asked for, or every one (skip_unused_aovs off).
    std::vector<Aov> aovs;
    for (const auto& a : rs.aovs)
        if (!find_aov(a)) throw Error("output.aovs: unknown AOV '" + a + "' (known: " + aov_name_list() + ")");
    for (Aov a : all_aovs())
        if (!rs.shortcuts.skip_unused_aovs ||
            std::find(rs.aovs.begin(), rs.aovs.end(), evaluate_aov(a, {}).name) != rs.aovs.end())
            aovs.push_back(a);
    if (rs.samples_per_pixel < 1) throw Error("render.samples_per_pixel must be >= 1");
    const PinholeCamera camera(cam_settings);
    const auto stack = make_render_stack(scheme, *scene.environment, rs);
    const std::span<const double> spectral_nodes = stack->spectral_nodes_nm();
    if (rs.spectral && spectral_nodes.empty())
        throw Error("output.spectral needs a deterministic spectral-path scheme (got " + scheme.name() + ")");
    const size_t N = spectral_nodes.size();

    RenderResult res;
    res.width = camera.width();
    res.height = camera.height();
    res.scheme = scheme.name();
    res.environment = scene.environment->describe();
    res.nodes = scheme.nodes_per_evaluation();
    const size_t npix = size_t(res.width) * size_t(res.height);
    res.xyz.assign(npix * 3, 0.0f);
    // One plane per AOV channel, in channel order.
    for (Aov a : aovs)
        for (const auto& name : aov_channel_names(a)) res.aovs.emplace_back(name, std::vector<float>(npix, 0.0f));
    if (rs.spectral) {
        res.spectral_lambda_nm.assign(spectral_nodes.begin(), spectral_nodes.end());
        res.spectral.assign(npix * N, 0.0f);
    }

    const TileGrid grid(res.width, res.height);
    const long ntiles = grid.count();
    if (rs.tile_ranks < 1 || rs.tile_rank < 0 || rs.tile_rank >= rs.tile_ranks) throw Error("render: bad tile rank");
    Progress progress("render " + scheme.name(), (ntiles + rs.tile_ranks - 1 - rs.tile_rank) / rs.tile_ranks,
                      rs.progress);
    Counters counters;
    tbb::enumerable_thread_specific<Scratch> scratch;
    const auto t1 = std::chrono::steady_clock::now();
    res.timings.setup_s = std::chrono::duration<double>(t1 - t0).count();

    const auto body = [&](const tbb::blocked_range<long>& range) {
        Scratch& s = scratch.local();
        if (!s.stack) s.stack = stack->clone();
        for (long tile = range.begin(); tile != range.end(); ++tile) {
            if (tile % rs.tile_ranks != rs.tile_rank) continue;
            grid.for_each_pixel(tile, [&](size_t p) {
                const int x = int(p % size_t(res.width)), y = int(p / size_t(res.width));
                colour::XYZ out(0, 0, 0);
                float* spec = rs.spectral ? res.spectral.data() + p * N : nullptr;
                for (int smp = 0; smp < rs.samples_per_pixel; ++smp) {
                    const std::uint64_t h = mix64(rs.seed ^ mix64(p * 0x10001ull + std::uint64_t(smp)));
                    double jx = 0.5, jy = 0.5;
                    if (rs.samples_per_pixel > 1) jx = uniform01(mix64(h + 1)), jy = uniform01(mix64(h + 2));
                    const V3d d = camera.direction(x + jx, y + jy);
                    scene.tracer->all_hits(camera.origin(), d, 1e-9, std::numeric_limits<double>::infinity(), s.hits);
                    if (int(s.hits.size()) > rs.max_hits) s.hits.resize(size_t(rs.max_hits));
                    if (s.hits.empty() && rs.shortcuts.skip_misses && !spec)
                        s.stack->add_unfiltered(scene.environment->lookup(camera.origin(), d), out);
                    else
                        trace(scene, s, camera.origin(), d, h, out, spec, counters);
                    if (smp == 0 && !aovs.empty()) {
                        FirstHit first;
                        first.hits = int(s.hits.size());
                        if (!s.hits.empty()) {
                            const SurfaceHit& f = s.hits.front();
                            first.any = true;
                            first.depth = f.t;
                            first.film = f.film;
                            first.normal = f.normal;
                            // trace() evaluated the first film's thickness already: no second noise lookup.
                            first.thickness_nm = s.first_thickness_nm;
                        }
                        size_t plane = 0;
                        for (Aov a : aovs) {
                            const AovValues v = evaluate_aov(a, first);
                            for (int c = 0; c < v.channels; ++c) res.aovs[plane++].second[p] = v.value[size_t(c)];
                        }
                    }
                }
                const double inv = 1.0 / rs.samples_per_pixel;
                for (int c = 0; c < 3; ++c) res.xyz[3 * p + c] = float(out[c] * inv);
                if (spec && rs.samples_per_pixel > 1)
                    for (size_t k = 0; k < N; ++k) spec[k] *= float(inv);
            });
            progress.advance();
        }
    };
    tbb::task_arena arena(rs.threads > 0 ? rs.threads : tbb::task_arena::automatic);
    arena.execute([&] { tbb::parallel_for(tbb::blocked_range<long>(0, ntiles, 1), body); });
    progress.finish();
    res.timings.render_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
    res.timings.rays = (long long)npix * rs.samples_per_pixel;
    res.timings.film_hits = counters.hits.load();
    res.timings.terminated_early = counters.early.load();

    return res;
}

}  // namespace plateau::render
