#include "render/renderer.h"

#include <malloc.h>
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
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

const char* adaptive_test_name(AdaptiveTest t) { return t == AdaptiveTest::Contrast ? "contrast" : "curvature"; }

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

// Per thread (Scratch), summed after the render: shared atomics cost a cache-line transfer
// between cores on every ray (and on every refined pixel).
struct Counters {
    long long hits = 0, early = 0, rays = 0;
    long long refined = 0, refined_to_max = 0;  // pixels refined, and those that went on to adaptive_spp
};

/// A refined pixel's sample kept for pooled reconstruction: its image-plane position and its
/// radiance.
struct PooledSample {
    float x, y;
    float xyz[3];
};

/// A refined pixel of a tile and its samples [first, first + count) in the tile's pool.
struct RefinedPixel {
    std::uint32_t pixel, first, count;
};

/// Refined pixels' samples, one pixel's after another, and their spectra (N per sample); for a
/// tile, its refined pixels in pixel order.
struct SamplePool {
    std::vector<PooledSample> samples;
    std::vector<float> spectra;
    std::vector<RefinedPixel> pixels;
};

struct Scratch {
    std::unique_ptr<spectral::FilmStack> stack;  // this thread's accumulator
    std::vector<SurfaceHit> hits;
    std::vector<float> spec;  // one sample's spectral radiance (weighted into the pixel's)
    // trace(): at each of the ray's hits, the thickness, the cosine of incidence and the light
    // seen in the mirror direction.
    std::vector<double> thickness, cos_i;
    std::vector<spectral::LightMix> reflected;
    double first_thickness_nm = 0;  // of hits.front(), for the thickness AOV
    Counters counters, uncounted;   // this thread's rays and hits; `uncounted` for other ranks' pixels
    // Pass 2: the pixels of the tile at hand that are refined.
    std::vector<size_t> to_refine;
    // Pooling: where sample_pixel keeps each sample (indexed by sample number), and its spectrum.
    PooledSample* record = nullptr;
    float* record_spectra = nullptr;
    // Pass 3: the refined pixels of another rank near this tile, re-traced, and a spectral sum
    // for them.
    SamplePool halo;
    std::vector<float> halo_sum;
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
    // Every film's thickness and the light its mirror direction sees first: these are
    // independent of each other and of the films' composition, and back to back the core overlaps
    // them (each noise alone is a chain of dependent steps). A ray that ends early has evaluated
    // the films behind it for nothing: 2 in 10 000 rays of the 120cell and hypercube presets.
    const size_t nh = s.hits.size();
    s.thickness.resize(nh);
    s.cos_i.resize(nh);
    s.reflected.resize(nh);
    for (size_t i = 0; i < nh; ++i) s.thickness[i] = scene.thickness_nm(s.hits[i].film, s.hits[i].position);
    for (size_t i = 0; i < nh; ++i) {
        const SurfaceHit& h = s.hits[i];
        V3d n = h.normal;
        double dn = d.dot(n);
        if (dn > 0) n = -n, dn = -dn;
        s.cos_i[i] = std::min(1.0, -dn);
        s.reflected[i] = scene.environment->lookup(h.position, d - n * (2.0 * dn));
    }
    if (nh > 0) s.first_thickness_nm = s.thickness[0];
    V3d last = o;
    for (size_t i = 0; i < nh; ++i) {
        const bool going = stack.add_film(s.thickness[i], s.cos_i[i], s.reflected[i]);
        ++counters.hits;
        last = s.hits[i].position;
        if (!going) {
            ++counters.early;
            break;
        }
    }
    stack.finish(scene.environment->lookup(last, d), sum);
    if (spectral_out) stack.add_spectral_radiance(spectral_out);
}

}  // namespace

std::vector<Aov> computed_aovs(const RenderSettings& rs) {
    std::vector<Aov> aovs;
    for (Aov a : all_aovs())
        if (!rs.shortcuts.skip_unused_aovs ||
            std::find(rs.aovs.begin(), rs.aovs.end(), evaluate_aov(a, {}).name) != rs.aovs.end())
            aovs.push_back(a);
    return aovs;
}

namespace {

/// The render itself; render_image hands its scratch memory back afterwards.
RenderResult render_passes(const CameraSettings& cam_settings, const FilmScene& scene, const spectral::Scheme& scheme,
                           const RenderSettings& rs) {
    const auto t0 = std::chrono::steady_clock::now();
    PLATEAU_CHECK(scene.tracer && scene.environment && scene.thickness_nm);
    for (const auto& a : rs.aovs)
        if (!find_aov(a)) throw Error("output.aovs: unknown AOV '" + a + "' (known: " + aov_name_list() + ")");
    const std::vector<Aov> aovs = computed_aovs(rs);
    if (rs.samples_per_pixel < 1) throw Error("render.spp must be >= 1");
    if (rs.adaptive_spp < 0) throw Error("render.adaptive_spp must be >= 0");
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
    // The image's planes, zeroed on all cores at once (fresh pages cost a fault and a clear each,
    // ~100 MB for a 1080p frame with its AOVs): colour, one plane per AOV channel in channel
    // order, and the spectra.
    for (Aov a : aovs)
        for (const auto& name : aov_channel_names(a)) res.aovs.emplace_back(name, std::vector<float>{});
    if (rs.spectral) res.spectral_lambda_nm.assign(spectral_nodes.begin(), spectral_nodes.end());
    // Every parallel step runs in this arena: render.threads threads (0 = all cores).
    tbb::task_arena arena(rs.threads > 0 ? rs.threads : tbb::task_arena::automatic);
    arena.execute([&] {
        tbb::parallel_for(size_t(0), res.aovs.size() + 2, [&](size_t k) {
            if (k == 0)
                res.xyz.assign(npix * 3, 0.0f);
            else if (k == 1)
                res.spectral.assign(rs.spectral ? npix * N : 0, 0.0f);
            else
                res.aovs[k - 2].second.assign(npix, 0.0f);
        });
    });

    const TileGrid grid(res.width, res.height);
    const long ntiles = grid.count();
    if (rs.tile_ranks < 1 || rs.tile_rank < 0 || rs.tile_rank >= rs.tile_ranks) throw Error("render: bad tile rank");
    // Anti-aliasing: every pixel's samples are a pure function of (seed, pixel, index), drawn
    // through the reconstruction filter (render/pixel_samples.h); a first pass of
    // samples_per_pixel samples everywhere, then, where the pixel's own samples or its first-pass
    // colour and a neighbour's differ, more samples up to adaptive_spp. The decisions depend only
    // on first-pass values, so the image is the same for any thread count and any MPI ranks.
    const int n0 = rs.samples_per_pixel;
    const bool adaptive = rs.adaptive_spp > n0;
    // One first-pass sample is the pixel centre: an unrefined pixel is its centre (sharp, and
    // without the jitter of a single filter sample, which would itself trigger refinement).
    const bool centre_first = n0 == 1;
    // A refined pixel that started from the centre drops it and takes adaptive_spp filter
    // samples (a stratified Sobol prefix); from n0 > 1 it keeps its first pass and adds to it.
    // With adaptive_step S (n0 < S < adaptive_spp) refinement stops at S samples unless those
    // differ from each other by more than the threshold.
    const int step = rs.active_adaptive_step();
    // Pooling (render.adaptive_pool; with a centre first pass): refined pixels keep their
    // samples, per tile, and pass 3 estimates each refined pixel from the samples of every
    // refined pixel within reach, weighted by the balance heuristic.
    const bool pooled = adaptive && centre_first && rs.adaptive_pool;
    long own_tiles = 0;
    for (long t = 0; t < ntiles; ++t) own_tiles += grid.owner(t, rs.tile_ranks) == rs.tile_rank;
    Progress progress("render " + scheme.name(), own_tiles * (pooled ? 3 : adaptive ? 2 : 1), rs.progress);
    tbb::enumerable_thread_specific<Scratch> scratch;
    const auto t1 = std::chrono::steady_clock::now();
    res.timings.setup_s = std::chrono::duration<double>(t1 - t0).count();

    const FilterSampler filter(rs.filter);
    // Filter importance sampling: offsets drawn as |f| carry weight sign(f) · ∫|f| / ∫f per
    // dimension, and a pixel is the plain mean of its weighted samples (an unbiased estimate of
    // the filtered image, finite even when negative lobes cancel a few samples' weights).
    double lobe_ratio = 1;
    {
        double abs_sum = 0, sum = 0;
        const int n = 4096;
        for (int i = 0; i < n; ++i) {
            const double v = rs.filter.eval(-rs.filter.radius + (i + 0.5) * 2 * rs.filter.radius / n);
            abs_sum += std::abs(v), sum += v;
        }
        if (sum > 0) lobe_ratio = abs_sum / sum;
    }
    const double weight_scale = lobe_ratio * lobe_ratio;
    struct Acc {
        colour::XYZ xyz{0, 0, 0};
        double w = 0;      // samples taken
        float spread = 0;  // largest lab_distance (display_lab) of a sample from the first sample
    };
    // What pass 2 decides from, per pixel: the first pass's display_lab mean and spread.
    struct Decision {
        float lab[3];
        float spread;
    };
    // Samples [first, first + count) of pixel p into `acc` (and, weighted, into `spec`); the
    // first-hit AOVs from sample 0 when `aov`.
    // `tally`: the counters the rays add to (a neighbour re-traced for another rank's decision
    // counts nowhere, so the counters summed over ranks equal one process's).
    // `centre`: sample 0 is the pixel centre (the first pass with one sample).
    // `spread`: track the samples' spread (only where a decision reads it).
    const auto sample_pixel = [&](Scratch& s, size_t p, int first, int count, Acc& acc, float* spec, bool aov,
                                  Counters& tally, bool centre = false, bool spread = false) {
        const int x = int(p % size_t(res.width)), y = int(p / size_t(res.width));
        const std::uint64_t pixel_seed = mix64(rs.seed ^ mix64(p * 0x10001ull + 0x5bd1e995ull));
        double first_lab[3] = {0, 0, 0};
        tally.rays += count;
        for (int smp = first; smp < first + count; ++smp) {
            const std::uint64_t h = mix64(rs.seed ^ mix64(p * 0x10001ull + std::uint64_t(smp)));
            double jx = 0.5, jy = 0.5, w = 1;
            if (!(centre && smp == 0)) {
                double u, v, sx, sy;
                sobol_owen_2d(pixel_seed, std::uint32_t(smp), u, v);
                jx += filter.offset(u, sx);
                jy += filter.offset(v, sy);
                w = sx * sy * weight_scale;
            }
            const V3d d = camera.direction(x + jx, y + jy);
            scene.tracer->all_hits(camera.origin(), d, 1e-9, std::numeric_limits<double>::infinity(), s.hits);
            if (int(s.hits.size()) > rs.max_hits) s.hits.resize(size_t(rs.max_hits));
            colour::XYZ out(0, 0, 0);
            // The same path for a pixel whether or not its spectrum is kept here (a neighbour
            // re-rendered for the adaptive decision), so the decision never depends on the rank.
            if (s.hits.empty() && rs.shortcuts.skip_misses && !rs.spectral) {
                s.stack->add_unfiltered(scene.environment->lookup(camera.origin(), d), out);
            } else {
                float* sp = nullptr;
                if (spec) {
                    s.spec.assign(N, 0.0f);
                    sp = s.spec.data();
                }
                trace(scene, s, camera.origin(), d, h, out, sp, tally);
                if (spec)
                    for (size_t k = 0; k < N; ++k) spec[k] += float(w) * s.spec[k];
            }
            if (aov && smp == 0 && !aovs.empty()) {
                FirstHit fh;
                fh.hits = int(s.hits.size());
                if (!s.hits.empty()) {
                    const SurfaceHit& f = s.hits.front();
                    fh.any = true;
                    fh.depth = f.t;
                    fh.film = f.film;
                    fh.normal = f.normal;
                    // trace() evaluated the first film's thickness already: no second noise lookup.
                    fh.thickness_nm = s.first_thickness_nm;
                }
                size_t plane = 0;
                for (Aov a : aovs) {
                    const AovValues v = evaluate_aov(a, fh);
                    for (int c = 0; c < v.channels; ++c) res.aovs[plane++].second[p] = v.value[size_t(c)];
                }
            }
            for (int c = 0; c < 3; ++c) acc.xyz[c] += w * out[c];
            if (s.record) {
                PooledSample& k = s.record[smp];
                k.x = float(x + jx), k.y = float(y + jy);
                for (int c = 0; c < 3; ++c) k.xyz[c] = float(out[c]);
                if (s.record_spectra) std::copy(s.spec.begin(), s.spec.end(), s.record_spectra + size_t(smp) * N);
            }
            acc.w += 1;
            // The spread of the samples since `first`, for the adaptive decisions.
            if (spread && count > 1) {
                const double o3[3] = {out[0], out[1], out[2]};
                if (smp == first)
                    display_lab(o3, first_lab);
                else {
                    double lab[3];
                    display_lab(o3, lab);
                    acc.spread = std::max(acc.spread, float(lab_distance(lab, first_lab)));
                }
            }
        }
    };
    const auto mean_of = [](const Acc& a, double m[3]) {
        for (int c = 0; c < 3; ++c) m[c] = a.w != 0 ? a.xyz[c] / a.w : 0.0;
    };
    // The first-pass mean's display Lab, computed once per pixel for the neighbour comparisons.
    const auto decision_of = [&](const Acc& a) {
        double m[3], lab[3];
        mean_of(a, m);
        display_lab(m, lab);
        Decision d;
        for (int c = 0; c < 3; ++c) d.lab[c] = float(lab[c]);
        d.spread = a.spread;
        return d;
    };
    const auto store = [&](size_t p, const Acc& acc, float* spec) {
        double m[3];
        mean_of(acc, m);
        for (int c = 0; c < 3; ++c) res.xyz[3 * p + c] = float(m[c]);
        if (spec)
            for (size_t k = 0; k < N; ++k) spec[k] = float(spec[k] / acc.w);
    };
    // Pass 1 stores a centre-first pixel at once (a refined one starts afresh); a pixel whose
    // first pass has several samples keeps its sums for pass 2 to add to.
    // Every own pixel's Decision, as a Lab plane and, when the first pass has several samples, a
    // spread plane (one centre sample has no spread: it is 0). Not cleared before the passes:
    // their pages are first touched in parallel by pass 1, which writes every own pixel. Fresh
    // pages are the dearest memory of a render (a fault and a clear each), so nothing is kept per
    // pixel that pass 2 does not read.
    const std::unique_ptr<float[]> first_lab(adaptive ? new float[3 * npix] : nullptr);
    const std::unique_ptr<float[]> first_spread(adaptive && !centre_first ? new float[npix] : nullptr);
    const auto keep_decision = [&](size_t p, const Decision& d) {
        for (int c = 0; c < 3; ++c) first_lab[3 * p + size_t(c)] = d.lab[c];
        if (first_spread) first_spread[p] = d.spread;
    };
    std::vector<Acc> kept(adaptive && !centre_first ? npix : 0);
    // Per own tile: its refined pixels and their samples.
    std::vector<SamplePool> tile_pool(pooled ? size_t(ntiles) : 0);
    const auto pass1 = [&](const tbb::blocked_range<long>& range) {
        Scratch& s = scratch.local();
        if (!s.stack) s.stack = stack->clone();
        for (long tile = range.begin(); tile != range.end(); ++tile) {
            if (grid.owner(tile, rs.tile_ranks) != rs.tile_rank) continue;
            grid.for_each_pixel(tile, [&](size_t p) {
                Acc acc;
                float* spec = rs.spectral ? res.spectral.data() + p * N : nullptr;
                sample_pixel(s, p, 0, n0, acc, spec, true, s.counters, centre_first, adaptive);
                if (adaptive) keep_decision(p, decision_of(acc));
                if (adaptive && !centre_first)
                    kept[p] = acc;
                else
                    store(p, acc, spec);
            });
            progress.advance();
        }
    };
    const auto rendered_here = [&](size_t p) { return grid.owner(grid.tile_of(p), rs.tile_ranks) == rs.tile_rank; };
    // A pixel's first-pass decision values (re-traced when another rank renders it).
    const auto first_pass_of = [&](Scratch& s, size_t q) {
        if (rendered_here(q)) {
            Decision d;
            for (int c = 0; c < 3; ++c) d.lab[c] = first_lab[3 * q + size_t(c)];
            d.spread = first_spread ? first_spread[q] : 0.0f;
            return d;
        }
        Acc a;
        sample_pixel(s, q, 0, n0, a, nullptr, false, s.uncounted, centre_first, true);
        return decision_of(a);
    };
    // The adaptive test of pixel p.
    const auto needs_refinement = [&](Scratch& s, size_t p) {
        const Decision here = first_pass_of(s, p);
        if (here.spread > rs.adaptive_threshold) return true;
        const int x = int(p % size_t(res.width)), y = int(p / size_t(res.width));
        const auto at = [&](int qx, int qy) { return first_pass_of(s, size_t(qy) * size_t(res.width) + size_t(qx)); };
        if (rs.adaptive_test == AdaptiveTest::Contrast) {
            const int nx[4] = {x - 1, x + 1, x, x}, ny[4] = {y, y, y - 1, y + 1};
            for (int k = 0; k < 4; ++k) {
                if (nx[k] < 0 || ny[k] < 0 || nx[k] >= res.width || ny[k] >= res.height) continue;
                if (lab_distance(here.lab, at(nx[k], ny[k]).lab) > rs.adaptive_threshold) return true;
            }
            return false;
        }
        // Curvature: the second difference along the row and the column, centred, or one-sided
        // at the image's border. A step between two pixels gives both the step's size, as the
        // contrast test does; a linear ramp gives 0 (its filtered value is its centre's for any
        // symmetric filter), so ramps stay unrefined.
        for (int axis = 0; axis < 2; ++axis) {
            const int c = axis ? y : x, n = axis ? res.height : res.width;
            if (n < 3) continue;
            const int first = std::clamp(c - 1, 0, n - 3);
            Decision d[3];
            for (int i = 0; i < 3; ++i) d[i] = first + i == c ? here : axis ? at(x, first + i) : at(first + i, y);
            double second[3];
            for (int k = 0; k < 3; ++k)
                second[k] = double(d[0].lab[k]) - 2.0 * double(d[1].lab[k]) + double(d[2].lab[k]);
            const double zero[3] = {0, 0, 0};
            if (lab_distance(second, zero) > rs.adaptive_threshold) return true;
        }
        return false;
    };
    // A refined pixel's further samples, into `acc` (holding the first pass's unless centre-first)
    // and `spec`; true when it went on to adaptive_spp.
    const auto refine_pixel = [&](Scratch& s, size_t p, Acc& acc, float* spec, Counters& tally) {
        int have = centre_first ? 0 : n0;
        if (centre_first) acc = Acc{};
        if (spec && centre_first) std::fill(spec, spec + N, 0.0f);
        if (step) {
            // The pixel's own first `step` filter samples decide whether it goes on.
            acc.spread = 0;
            sample_pixel(s, p, have, step - have, acc, spec, false, tally, false, true);
            have = step;
            if (!(acc.spread > rs.adaptive_threshold)) return false;
        }
        sample_pixel(s, p, have, rs.adaptive_spp - have, acc, spec, false, tally);
        return true;
    };
    // refine_pixel (centre-first), keeping the samples at the end of `pool`; true when it went on
    // to adaptive_spp.
    const auto refine_into_pool = [&](Scratch& s, SamplePool& pool, size_t p, Acc& acc, float* spec, Counters& tally) {
        const size_t first = pool.samples.size();
        pool.samples.resize(first + size_t(rs.adaptive_spp));
        s.record = pool.samples.data() + first;
        if (rs.spectral) {
            pool.spectra.resize(pool.samples.size() * N);
            s.record_spectra = pool.spectra.data() + first * N;
        }
        const bool to_max = refine_pixel(s, p, acc, spec, tally);
        s.record = nullptr, s.record_spectra = nullptr;
        pool.samples.resize(first + size_t(acc.w));
        if (rs.spectral) pool.spectra.resize(pool.samples.size() * N);
        return to_max;
    };
    const auto pass2 = [&](const tbb::blocked_range<long>& range) {
        Scratch& s = scratch.local();
        if (!s.stack) s.stack = stack->clone();
        for (long tile = range.begin(); tile != range.end(); ++tile) {
            if (grid.owner(tile, rs.tile_ranks) != rs.tile_rank) continue;
            // The tile's decisions first (they read only first-pass values), so that its pool
            // is allocated once, at its final size: no growing vectors copied into fresh pages.
            s.to_refine.clear();
            grid.for_each_pixel(tile, [&](size_t p) {
                if (needs_refinement(s, p))
                    s.to_refine.push_back(p);
                else if (!centre_first)
                    store(p, kept[p], rs.spectral ? res.spectral.data() + p * N : nullptr);
            });
            if (pooled && !s.to_refine.empty()) {
                SamplePool& pool = tile_pool[size_t(tile)];
                pool.samples.reserve(s.to_refine.size() * size_t(rs.adaptive_spp));
                if (rs.spectral) pool.spectra.reserve(pool.samples.capacity() * N);
                pool.pixels.reserve(s.to_refine.size());
            }
            for (const size_t p : s.to_refine) {
                float* spec = rs.spectral ? res.spectral.data() + p * N : nullptr;
                Acc acc = centre_first ? Acc{} : kept[p];
                bool to_max;
                if (pooled) {
                    SamplePool& pool = tile_pool[size_t(tile)];
                    const auto first = std::uint32_t(pool.samples.size());
                    to_max = refine_into_pool(s, pool, p, acc, spec, s.counters);
                    pool.pixels.push_back({std::uint32_t(p), first, std::uint32_t(acc.w)});
                } else {
                    to_max = refine_pixel(s, p, acc, spec, s.counters);
                }
                s.counters.refined_to_max += to_max;
                ++s.counters.refined;
                store(p, acc, spec);  // the pixel's own estimate (pass 3 replaces it when pooling)
            }
            progress.advance();
        }
    };
    // Pass 3: each refined pixel p from the samples x of every refined pixel q with
    // |q − p| < 2 r (the filter radius; no other pixel's samples reach p's filter), weighted by
    // f_p(x) / Σ_q n_q pdf_q(x), the balance heuristic over the refined pixels as sampling
    // techniques (Veach & Guibas, "Optimally combining sampling techniques for Monte Carlo
    // rendering", SIGGRAPH 1995), normalised by the weights' sum. With no refined neighbour this is
    // the pixel's own estimate.
    const int reach = int(std::ceil(2 * rs.filter.radius)) - 1;
    // Pass 3 runs over the ranks' blocks of kOwnerBlockTiles² tiles (64×64 pixels), not single
    // tiles: a window of reach pixels around 64×64 re-reads 13 % of its samples, around 16×16 56 %.
    constexpr int kBlock = kOwnerBlockTiles * kRenderTile;
    const auto pass3 = [&](const tbb::blocked_range<long>& range) {
        Scratch& s = scratch.local();
        if (!s.stack) s.stack = stack->clone();
        struct Source {
            const PooledSample* samples = nullptr;
            const float* spectra = nullptr;
            std::uint32_t count = 0;
        };
        std::vector<Source> window;
        std::vector<double> acc_xyz, acc_w, acc_spec;  // this block's pooled sums
        for (long block = range.begin(); block != range.end(); ++block) {
            // The block's owner (every tile of a block has it), its pixels [tx, tx_end) ×
            // [ty, ty_end) and its tiles.
            if (grid.block_owner(block, rs.tile_ranks) != rs.tile_rank) continue;
            const int tx = int(block % grid.blocks_x()) * kBlock, ty = int(block / grid.blocks_x()) * kBlock;
            const int tx_end = std::min(res.width, tx + kBlock), ty_end = std::min(res.height, ty + kBlock);
            const int block_tiles =
                ((tx_end - tx + kRenderTile - 1) / kRenderTile) * ((ty_end - ty + kRenderTile - 1) / kRenderTile);
            const auto for_each_block_pixel = [&](auto&& f) {
                for (int y = ty; y < ty_end; ++y)
                    for (int x = tx; x < tx_end; ++x) f(size_t(y) * size_t(res.width) + size_t(x));
            };
            const int x0 = std::max(0, tx - reach), x1 = std::min(res.width, tx_end + reach);
            const int y0 = std::max(0, ty - reach), y1 = std::min(res.height, ty_end + reach);
            // The own tiles overlapping [x0, x1) × [y0, y1), whose refined pixels the window takes.
            const int wtx0 = x0 / kRenderTile, wtx1 = (x1 - 1) / kRenderTile;
            const int wty0 = y0 / kRenderTile, wty1 = (y1 - 1) / kRenderTile;
            bool any = false;
            for (int ty2 = ty / kRenderTile; ty2 * kRenderTile < ty_end; ++ty2)
                for (int tx2 = tx / kRenderTile; tx2 * kRenderTile < tx_end; ++tx2)
                    any = any || !tile_pool[size_t(ty2) * size_t(grid.tiles_x) + size_t(tx2)].pixels.empty();
            if (!any) {
                for (int t = 0; t < block_tiles; ++t) progress.advance();
                continue;
            }
            const int ww = x1 - x0;
            window.assign(size_t(ww) * size_t(y1 - y0), Source{});
            // Another rank's refined pixels within reach: re-traced (their samples are the same
            // pure functions of the seed, the pixel and the sample number).
            s.halo.samples.clear(), s.halo.spectra.clear();
            std::vector<std::pair<size_t, std::uint32_t>> halo_at;  // window index, first halo sample
            for (int wty = wty0; wty <= wty1; ++wty)
                for (int wtx = wtx0; wtx <= wtx1; ++wtx) {
                    const long t = long(wty) * grid.tiles_x + wtx;
                    if (grid.owner(t, rs.tile_ranks) != rs.tile_rank) continue;
                    const SamplePool& tp = tile_pool[size_t(t)];
                    for (const RefinedPixel& rp : tp.pixels) {
                        const int x = int(rp.pixel % std::uint32_t(res.width)),
                                  y = int(rp.pixel / std::uint32_t(res.width));
                        if (x < x0 || x >= x1 || y < y0 || y >= y1) continue;
                        window[size_t(y - y0) * size_t(ww) + size_t(x - x0)] = {
                            tp.samples.data() + rp.first,
                            rs.spectral ? tp.spectra.data() + size_t(rp.first) * N : nullptr, rp.count};
                    }
                }
            for (int y = y0; rs.tile_ranks > 1 && y < y1; ++y)
                for (int x = x0; x < x1; ++x) {
                    const size_t q = size_t(y) * size_t(res.width) + size_t(x),
                                 wi = size_t(y - y0) * size_t(ww) + size_t(x - x0);
                    if (rendered_here(q)) continue;
                    if (needs_refinement(s, q)) {
                        const size_t first = s.halo.samples.size();
                        if (rs.spectral) s.halo_sum.assign(N, 0.0f);
                        Acc acc;
                        refine_into_pool(s, s.halo, q, acc, rs.spectral ? s.halo_sum.data() : nullptr, s.uncounted);
                        halo_at.emplace_back(wi, std::uint32_t(first));
                        window[wi].count = std::uint32_t(acc.w);
                    }
                }
            for (const auto& [wi, first] : halo_at) {  // pointers once the halo has stopped growing
                window[wi].samples = s.halo.samples.data() + first;
                if (rs.spectral) window[wi].spectra = s.halo.spectra.data() + size_t(first) * N;
            }
            // Scatter each window sample into the refined pixels of this block whose filters hold
            // it: its 1D densities towards the (at most ⌈2r⌉) pixel centres per axis around it give
            // both its density Σ_q n_q |pdf_q| over the window's refined pixels q (complete for a
            // sample in the filter of a pixel of this block: all its techniques lie in the window)
            // and its weights f_p / density. Window order, so the sums are deterministic, and each
            // pixel's the same for any block size (its sources come in the same row-major order).
            const double r = rs.filter.radius;
            const int span = int(std::ceil(2 * r)) + 1;
            const size_t bw = size_t(tx_end - tx), bh = size_t(ty_end - ty);
            acc_xyz.assign(bw * bh * 3, 0.0);
            acc_w.assign(bw * bh, 0.0);
            if (rs.spectral) acc_spec.assign(bw * bh * N, 0.0);
            double fx[12], fy[12];  // span ≤ 9 for the largest radius, 4
            for (size_t wi = 0; wi < window.size(); ++wi)
                for (std::uint32_t i = 0; i < window[wi].count; ++i) {
                    const PooledSample& k = window[wi].samples[i];
                    // Only samples in the filter support [c − r, c + r) of a centre c of this block
                    // count here (the support signed_pdf gives: a sample counts for a pixel whatever
                    // block the pixel is in).
                    if (!(k.x >= tx + 0.5 - r && k.x < tx_end - 0.5 + r && k.y >= ty + 0.5 - r &&
                          k.y < ty_end - 0.5 + r))
                        continue;
                    const int bx = int(std::ceil(k.x - 0.5 - r)), by = int(std::ceil(k.y - 0.5 - r));
                    for (int j = 0; j < span; ++j) {
                        fx[j] = filter.signed_pdf(k.x - (bx + j + 0.5));
                        fy[j] = filter.signed_pdf(k.y - (by + j + 0.5));
                    }
                    double density = 0;
                    bool reaches_tile = false;
                    for (int jy = 0; jy < span; ++jy) {
                        const int qy = by + jy;
                        if (qy < y0 || qy >= y1 || fy[jy] == 0) continue;
                        for (int jx = 0; jx < span; ++jx) {
                            const int qx = bx + jx;
                            if (qx < x0 || qx >= x1 || fx[jx] == 0) continue;
                            const std::uint32_t n = window[size_t(qy - y0) * size_t(ww) + size_t(qx - x0)].count;
                            if (!n) continue;
                            density += n * std::abs(fx[jx] * fy[jy]);
                            reaches_tile = reaches_tile || (qx >= tx && qx < tx_end && qy >= ty && qy < ty_end);
                        }
                    }
                    if (!reaches_tile) continue;
                    const double inv = 1 / density;
                    for (int jy = 0; jy < span; ++jy) {
                        const int qy = by + jy;
                        if (qy < ty || qy >= ty_end || fy[jy] == 0) continue;
                        for (int jx = 0; jx < span; ++jx) {
                            const int qx = bx + jx;
                            if (qx < tx || qx >= tx_end || fx[jx] == 0) continue;
                            if (!window[size_t(qy - y0) * size_t(ww) + size_t(qx - x0)].count) continue;
                            const double wq = fx[jx] * fy[jy] * inv;
                            const size_t li = size_t(qy - ty) * bw + size_t(qx - tx);
                            for (int c = 0; c < 3; ++c) acc_xyz[3 * li + size_t(c)] += wq * k.xyz[c];
                            acc_w[li] += wq;
                            if (window[wi].spectra)
                                for (size_t j = 0; j < N; ++j)
                                    acc_spec[li * N + j] += wq * window[wi].spectra[size_t(i) * N + j];
                        }
                    }
                }
            for_each_block_pixel([&](size_t p) {
                const int x = int(p % size_t(res.width)), y = int(p / size_t(res.width));
                if (!window[size_t(y - y0) * size_t(ww) + size_t(x - x0)].count) return;
                const size_t li = size_t(y - ty) * bw + size_t(x - tx);
                const double den = acc_w[li];
                // A filter with negative lobes can cancel the weights: keep the own estimate then.
                if (!(den > 0)) return;
                for (int c = 0; c < 3; ++c) res.xyz[3 * p + c] = float(acc_xyz[3 * li + size_t(c)] / den);
                if (rs.spectral)
                    for (size_t j = 0; j < N; ++j) res.spectral[p * N + j] = float(acc_spec[li * N + j] / den);
            });
            for (int t = 0; t < block_tiles; ++t) progress.advance();
        }
    };
    arena.execute([&] { tbb::parallel_for(tbb::blocked_range<long>(0, ntiles, 1), pass1); });
    if (adaptive) arena.execute([&] { tbb::parallel_for(tbb::blocked_range<long>(0, ntiles, 1), pass2); });
    if (pooled) arena.execute([&] { tbb::parallel_for(tbb::blocked_range<long>(0, grid.block_count(), 1), pass3); });
    progress.finish();
    res.timings.render_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
    for (const Scratch& s : scratch) {
        res.timings.refined_pixels += s.counters.refined;
        res.timings.refined_to_max += s.counters.refined_to_max;
        res.timings.rays += s.counters.rays;
        res.timings.film_hits += s.counters.hits;
        res.timings.terminated_early += s.counters.early;
        res.timings.halo_rays += s.uncounted.rays;
    }

    return res;
}

}  // namespace

RenderResult render_image(const CameraSettings& cam_settings, const FilmScene& scene, const spectral::Scheme& scheme,
                          const RenderSettings& rs) {
    RenderResult res = render_passes(cam_settings, scene, scheme, rs);
    // The passes' scratch (the refinement pools, thousands of small blocks) is freed by now, but
    // the allocator keeps it: hand it back, so that what follows (writing, a second eye, the next
    // render of a study) does not sit beside it. The next render's pools take fresh pages: a few ms.
    malloc_trim(0);
    return res;
}

}  // namespace plateau::render
