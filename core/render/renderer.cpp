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
#include "render/progress.h"
#include "spectral/film_kernel.h"

namespace plateau::render {

using Imath::V3d;

const std::vector<std::string>& known_aovs() {
    static const std::vector<std::string> k = {"thickness_nm", "hits", "depth", "film_id", "normal"};
    return k;
}

namespace {

// Per-pixel random numbers: a stateless hash of (seed, pixel, sample).
std::uint64_t mix64(std::uint64_t z) { return splitmix64(z); }

/// Everything precomputed once per render.
struct Setup {
    const spectral::SpectralPathScheme* path = nullptr;
    const spectral::PerFilmScheme* per_film = nullptr;
    bool stochastic = false;
    size_t N = 0;                        // nodes of the table (fixed schemes: per evaluation too)
    std::vector<float> wx, wy, wz;       // weights per node
    std::vector<float> table;            // emitter × node: E(λ_k)/S(λ_k)
    std::vector<float> s_at_node;        // S(λ_k), to output absolute spectral radiance
    std::vector<colour::RGB> class_rgb;  // per-film: white-balanced RGB per emitter
    std::vector<colour::XYZ> class_xyz;  // what a miss sees through the scheme, per emitter
    double scale = 1;                    // K_S / K_D65: scheme units → environment units
    spectral::KernelSettings kernel;
    size_t classes = 0;
};

struct Scratch {
    std::vector<float> R, T, Rs, Rp, Ts, Tp, tau, tau_s, tau_p, L, E;
    std::vector<float> wx, wy, wz, table;  // gathered (stochastic schemes)
    std::vector<std::uint32_t> idx;
    spectral::FilmNodes sub;
    std::vector<SurfaceHit> hits;
    double first_thickness_nm = 0;  // of hits.front(), for the thickness AOV
    void size(size_t n) {
        for (auto* v : {&R, &T, &Rs, &Rp, &Ts, &Tp, &tau, &tau_s, &tau_p, &L, &E})
            if (v->size() < n) v->resize(n);
    }
};

struct Counters {
    std::atomic<long long> hits{0}, early{0};
};

/// Env radiance at the nodes for one lookup: E[k] = Σ_j w_j table[class_j][k].
void env_nodes(const EnvSample& e, const float* table, size_t N, float* E) {
    const float w0 = e.weight[0];
    const float* t0 = table + e.emitter[0] * N;
    if (e.count == 1) {
        for (size_t k = 0; k < N; ++k) E[k] = w0 * t0[k];
        return;
    }
    for (size_t k = 0; k < N; ++k) E[k] = 0;
    for (int j = 0; j < e.count; ++j) {
        const float w = e.weight[j];
        const float* t = table + e.emitter[j] * N;
        for (size_t k = 0; k < N; ++k) E[k] += w * t[k];
    }
}

struct PixelOut {
    double xyz[3] = {0, 0, 0};
};

/// One camera ray through the films, spectral-path family.
void trace_path(const Setup& S, const FilmScene& scene, const RenderSettings& rs, Scratch& s, const V3d& o,
                const V3d& d, std::uint64_t stream, PixelOut& out, float* spectral_out, Counters& counters) {
    const spectral::FilmNodes* nodes = &S.path->nodes();
    const float *wx = S.wx.data(), *wy = S.wy.data(), *wz = S.wz.data(), *table = S.table.data();
    size_t N = S.N;
    double factor = 1.0;
    if (S.stochastic) {
        factor = S.path->draw_nodes(stream, s.idx);
        S.path->nodes().gather(s.idx, s.sub);
        nodes = &s.sub;
        N = s.idx.size();
        s.wx.resize(N), s.wy.resize(N), s.wz.resize(N), s.table.resize(S.classes * N);
        for (size_t k = 0; k < N; ++k) {
            s.wx[k] = S.wx[s.idx[k]], s.wy[k] = S.wy[s.idx[k]], s.wz[k] = S.wz[s.idx[k]];
            for (size_t c = 0; c < S.classes; ++c) s.table[c * N + k] = S.table[c * S.N + s.idx[k]];
        }
        wx = s.wx.data(), wy = s.wy.data(), wz = s.wz.data(), table = s.table.data();
    }
    s.size(N);
    float *tau = s.tau.data(), *ts = s.tau_s.data(), *tp = s.tau_p.data(), *L = s.L.data(), *E = s.E.data();
    const bool tracked = rs.polarisation_tracked;
    const bool both = tracked || !rs.shortcuts.single_polarisation;
    for (size_t k = 0; k < N; ++k) tau[k] = ts[k] = tp[k] = 1.0f, L[k] = 0.0f;
    V3d last = o;
    for (const SurfaceHit& h : s.hits) {
        V3d n = h.normal;
        double dn = d.dot(n);
        if (dn > 0) n = -n, dn = -dn;
        const float cos_i = static_cast<float>(std::min(1.0, -dn));
        const double thick = scene.thickness_nm(h.film, h.position);
        if (&h == &s.hits.front()) s.first_thickness_nm = thick;
        const V3d r = d - n * (2.0 * dn);
        env_nodes(scene.environment->lookup(h.position, r), table, N, E);
        float maxtau = 0;
        if (!both) {
            float *R = s.R.data(), *T = s.T.data();
            spectral::film_kernel<float>(*nodes, thick, cos_i, R, T, S.kernel);
            for (size_t k = 0; k < N; ++k) {
                L[k] += tau[k] * R[k] * E[k];
                tau[k] *= T[k];
                maxtau = std::max(maxtau, tau[k]);
            }
        } else {
            spectral::FilmRTArrays<float> a{s.Rs.data(), s.Rp.data(), s.Ts.data(), s.Tp.data()};
            spectral::film_kernel_sp<float>(*nodes, thick, cos_i, a, S.kernel);
            if (tracked) {
                for (size_t k = 0; k < N; ++k) {
                    L[k] += 0.5f * (ts[k] * a.Rs[k] + tp[k] * a.Rp[k]) * E[k];
                    ts[k] *= a.Ts[k];
                    tp[k] *= a.Tp[k];
                    maxtau = std::max(maxtau, std::max(ts[k], tp[k]));
                }
            } else {
                for (size_t k = 0; k < N; ++k) {
                    L[k] += tau[k] * 0.5f * (a.Rs[k] + a.Rp[k]) * E[k];
                    tau[k] *= 0.5f * (a.Ts[k] + a.Tp[k]);
                    maxtau = std::max(maxtau, tau[k]);
                }
            }
        }
        counters.hits.fetch_add(1, std::memory_order_relaxed);
        last = h.position;
        if (rs.shortcuts.early_termination && maxtau < rs.throughput_cutoff) {
            counters.early.fetch_add(1, std::memory_order_relaxed);
            maxtau = 0;
            for (size_t k = 0; k < N; ++k) tau[k] = ts[k] = tp[k] = 0;
            break;
        }
    }
    env_nodes(scene.environment->lookup(last, d), table, N, E);
    double X = 0, Y = 0, Z = 0;
    for (size_t k = 0; k < N; ++k) {
        const float t = tracked ? 0.5f * (ts[k] + tp[k]) : tau[k];
        L[k] += t * E[k];
        X += double(wx[k]) * L[k];
        Y += double(wy[k]) * L[k];
        Z += double(wz[k]) * L[k];
    }
    out.xyz[0] += factor * S.scale * X;
    out.xyz[1] += factor * S.scale * Y;
    out.xyz[2] += factor * S.scale * Z;
    if (spectral_out)
        for (size_t k = 0; k < N; ++k) spectral_out[k] += L[k] * S.s_at_node[k];
}

/// One camera ray through the films, per-film family (RGB compositing).
void trace_rgb(const Setup& S, const FilmScene& scene, const RenderSettings& rs, Scratch& s, const V3d& o, const V3d& d,
               PixelOut& out, Counters& counters) {
    colour::RGB tau(1, 1, 1), ts(1, 1, 1), tp(1, 1, 1), L(0, 0, 0);
    const bool tracked = rs.polarisation_tracked;
    const auto env_rgb = [&](const EnvSample& e) {
        colour::RGB c(0, 0, 0);
        for (int j = 0; j < e.count; ++j) c += S.class_rgb[e.emitter[j]] * double(e.weight[j]);
        return c;
    };
    V3d last = o;
    for (const SurfaceHit& h : s.hits) {
        V3d n = h.normal;
        double dn = d.dot(n);
        if (dn > 0) n = -n, dn = -dn;
        const double cos_i = std::min(1.0, -dn);
        const double thick = scene.thickness_nm(h.film, h.position);
        if (&h == &s.hits.front()) s.first_thickness_nm = thick;
        const colour::RGB E = env_rgb(scene.environment->lookup(h.position, d - n * (2.0 * dn)));
        double maxtau = 0;
        if (tracked) {
            const auto f = S.per_film->film_rgb_sp(thick, cos_i);
            for (int c = 0; c < 3; ++c) {
                L[c] += 0.5 * (ts[c] * f.s.R[c] + tp[c] * f.p.R[c]) * E[c];
                ts[c] *= f.s.T[c];
                tp[c] *= f.p.T[c];
                maxtau = std::max({maxtau, ts[c], tp[c]});
            }
        } else {
            const auto f = S.per_film->film_rgb(thick, cos_i);
            for (int c = 0; c < 3; ++c) {
                L[c] += tau[c] * f.R[c] * E[c];
                tau[c] *= f.T[c];
                maxtau = std::max(maxtau, tau[c]);
            }
        }
        counters.hits.fetch_add(1, std::memory_order_relaxed);
        last = h.position;
        if (rs.shortcuts.early_termination && maxtau < rs.throughput_cutoff) {
            counters.early.fetch_add(1, std::memory_order_relaxed);
            tau = ts = tp = colour::RGB(0, 0, 0);
            break;
        }
    }
    const colour::RGB E = env_rgb(scene.environment->lookup(last, d));
    for (int c = 0; c < 3; ++c) L[c] += (tracked ? 0.5 * (ts[c] + tp[c]) : tau[c]) * E[c];
    const colour::XYZ xyz = S.per_film->from_rgb(L) * S.scale;
    out.xyz[0] += xyz.x, out.xyz[1] += xyz.y, out.xyz[2] += xyz.z;
}

Setup make_setup(const spectral::Scheme& scheme, const Environment& env, const RenderSettings& rs) {
    Setup S;
    const auto& opt = scheme.options();
    const colour::Colorimeter ref_s(opt.observer, opt.illuminant);
    const colour::Colorimeter ref_d65(opt.observer, colour::Illuminant::D65());
    S.scale = ref_s.normalisation() / ref_d65.normalisation();
    S.kernel = scheme.kernel_settings();
    S.kernel.recurrence = S.kernel.recurrence && rs.shortcuts.recurrence;
    S.classes = env.emitters().size();
    S.class_xyz.resize(S.classes);
    if (S.classes > 65535) throw Error("environment has too many emitter classes");
    // Every emitter as white-balanced linear sRGB of the scheme's illuminant (XYZ in scheme units,
    // a perfect white = (1, 1, 1)): what RGB-scheme nodes and per-film schemes see of a light.
    std::vector<colour::RGB> emitter_rgb;
    {
        const auto& cmf = colour::Cmfs::get(opt.observer);
        const colour::RGB white_rgb = colour::XYZ_to_linear_sRGB(ref_s.white());
        for (size_t c = 0; c < S.classes; ++c) {
            colour::XYZ x(0, 0, 0);
            for (double l = 360; l <= 830; l += 1) x += cmf(l) * env.emitters()[c].radiance(l);
            emitter_rgb.push_back(spectral::white_balanced_rgb(x / ref_s.normalisation(), white_rgb));
        }
    }
    if ((S.path = dynamic_cast<const spectral::SpectralPathScheme*>(&scheme))) {
        S.stochastic = S.path->stochastic();
        S.N = S.path->node_count();
        const auto& lam = S.path->nodes_nm();
        const auto& w = S.path->weights();
        S.wx.resize(S.N), S.wy.resize(S.N), S.wz.resize(S.N), S.s_at_node.resize(S.N);
        S.table.resize(S.classes * S.N);
        // RGB schemes see each light as its white-balanced RGB (the paper's RGB lights).
        for (size_t k = 0; k < S.N; ++k) {
            S.wx[k] = float(w[k].x), S.wy[k] = float(w[k].y), S.wz[k] = float(w[k].z);
            const double s = opt.illuminant(lam[k]);
            if (!(s > 0))
                throw Error("scheme " + scheme.name() + ": illuminant " + opt.illuminant.name() + " is zero at " +
                            std::to_string(lam[k]) + " nm; the renderer carries light relative to it");
            S.s_at_node[k] = float(s);
            const int ch = S.path->node_channel(k);
            for (size_t c = 0; c < S.classes; ++c)
                S.table[c * S.N + k] =
                    ch >= 0 ? float(emitter_rgb[c][ch]) : float(env.emitters()[c].radiance(lam[k]) / s);
        }
        // What a miss sees: the scheme's own integration of each emitter (the expected value
        // for stochastic schemes), so skipping misses changes nothing but the time.
        for (size_t c = 0; c < S.classes; ++c) {
            colour::XYZ x(0, 0, 0);
            for (size_t k = 0; k < S.N; ++k) x += w[k] * double(S.table[c * S.N + k]);
            S.class_xyz[c] = x * S.scale;
        }
    } else if ((S.per_film = dynamic_cast<const spectral::PerFilmScheme*>(&scheme))) {
        S.class_rgb = emitter_rgb;
        for (size_t c = 0; c < S.classes; ++c) S.class_xyz[c] = S.per_film->from_rgb(S.class_rgb[c]) * S.scale;
    } else {
        throw Error("scheme " + scheme.name() + " cannot be rendered (unknown family)");
    }
    return S;
}

}  // namespace

RenderResult render_image(const CameraSettings& cam_settings, const FilmScene& scene, const spectral::Scheme& scheme,
                          const RenderSettings& rs) {
    const auto t0 = std::chrono::steady_clock::now();
    PLATEAU_CHECK(scene.tracer && scene.environment && scene.thickness_nm);
    for (const auto& a : rs.aovs)
        if (std::find(known_aovs().begin(), known_aovs().end(), a) == known_aovs().end())
            throw Error("output.aovs: unknown AOV '" + a + "' (known: thickness_nm, hits, depth, film_id, normal)");
    if (rs.samples_per_pixel < 1) throw Error("render.samples_per_pixel must be >= 1");
    const PinholeCamera camera(cam_settings);
    const Setup S = make_setup(scheme, *scene.environment, rs);
    if (rs.spectral && (!S.path || S.stochastic))
        throw Error("output.spectral needs a deterministic spectral-path scheme (got " + scheme.name() + ")");

    RenderResult res;
    res.width = camera.width();
    res.height = camera.height();
    res.scheme = scheme.name();
    res.environment = scene.environment->describe();
    res.nodes = S.path ? (S.stochastic ? S.path->nodes_per_evaluation() : S.N) : 0;
    const size_t npix = size_t(res.width) * size_t(res.height);
    res.xyz.assign(npix * 3, 0.0f);
    const auto wants = [&](const char* a) { return std::find(rs.aovs.begin(), rs.aovs.end(), a) != rs.aovs.end(); };
    const bool aov_t = wants("thickness_nm"), aov_h = wants("hits"), aov_d = wants("depth"), aov_f = wants("film_id"),
               aov_n = wants("normal");
    const bool any_aov = !rs.shortcuts.skip_unused_aovs || aov_t || aov_h || aov_d || aov_f || aov_n;
    // Only the planes that are kept (each is npix floats of fresh memory).
    std::vector<float> a_t, a_h, a_d, a_f, a_nx, a_ny, a_nz;
    const bool all_aovs = !rs.shortcuts.skip_unused_aovs;
    for (auto [v, on] : {std::pair{&a_t, aov_t},
                         {&a_h, aov_h},
                         {&a_d, aov_d},
                         {&a_f, aov_f},
                         {&a_nx, aov_n},
                         {&a_ny, aov_n},
                         {&a_nz, aov_n}})
        if (on || all_aovs) v->assign(npix, 0.0f);
    if (rs.spectral) {
        res.spectral_lambda_nm = S.path->nodes_nm();
        res.spectral.assign(npix * S.N, 0.0f);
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
        for (long tile = range.begin(); tile != range.end(); ++tile) {
            if (tile % rs.tile_ranks != rs.tile_rank) continue;
            grid.for_each_pixel(tile, [&](size_t p) {
                const int x = int(p % size_t(res.width)), y = int(p / size_t(res.width));
                PixelOut out;
                float* spec = rs.spectral ? res.spectral.data() + p * S.N : nullptr;
                for (int smp = 0; smp < rs.samples_per_pixel; ++smp) {
                    const std::uint64_t h = mix64(rs.seed ^ mix64(p * 0x10001ull + std::uint64_t(smp)));
                    double jx = 0.5, jy = 0.5;
                    if (rs.samples_per_pixel > 1) jx = uniform01(mix64(h + 1)), jy = uniform01(mix64(h + 2));
                    const V3d d = camera.direction(x + jx, y + jy);
                    scene.tracer->all_hits(camera.origin(), d, 1e-9, std::numeric_limits<double>::infinity(), s.hits);
                    if (int(s.hits.size()) > rs.max_hits) s.hits.resize(size_t(rs.max_hits));
                    const bool aov_sample = smp == 0 && any_aov;
                    if (aov_sample) {
                        if (!a_h.empty()) a_h[p] = float(s.hits.size());
                        if (!a_f.empty()) a_f[p] = -1.0f;
                        if (!s.hits.empty()) {
                            const SurfaceHit& f = s.hits.front();
                            if (!a_d.empty()) a_d[p] = float(f.t);
                            if (!a_f.empty()) a_f[p] = float(f.film);
                            if (!a_nx.empty())
                                a_nx[p] = float(f.normal.x), a_ny[p] = float(f.normal.y), a_nz[p] = float(f.normal.z);
                        }
                    }
                    if (s.hits.empty() && rs.shortcuts.skip_misses && !spec) {
                        const EnvSample e = scene.environment->lookup(camera.origin(), d);
                        for (int j = 0; j < e.count; ++j)
                            for (int c = 0; c < 3; ++c)
                                out.xyz[c] += double(e.weight[j]) * S.class_xyz[e.emitter[j]][c];
                        continue;
                    }
                    if (S.path)
                        trace_path(S, scene, rs, s, camera.origin(), d, h, out, spec, counters);
                    else
                        trace_rgb(S, scene, rs, s, camera.origin(), d, out, counters);
                    // The tracer evaluated the first film's thickness already: no second noise lookup.
                    if (aov_sample && !s.hits.empty() && !a_t.empty()) a_t[p] = float(s.first_thickness_nm);
                }
                const double inv = 1.0 / rs.samples_per_pixel;
                for (int c = 0; c < 3; ++c) res.xyz[3 * p + c] = float(out.xyz[c] * inv);
                if (spec && rs.samples_per_pixel > 1)
                    for (size_t k = 0; k < S.N; ++k) spec[k] *= float(inv);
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

    if (any_aov) {
        const auto keep = [&](const char* name, bool on, std::vector<float>& v) {
            if (on || !rs.shortcuts.skip_unused_aovs) res.aovs.emplace_back(name, std::move(v));
        };
        keep("thickness_nm", aov_t, a_t);
        keep("hits", aov_h, a_h);
        keep("depth", aov_d, a_d);
        keep("film_id", aov_f, a_f);
        keep("normal.X", aov_n, a_nx);
        keep("normal.Y", aov_n, a_ny);
        keep("normal.Z", aov_n, a_nz);
    }
    return res;
}

}  // namespace plateau::render
