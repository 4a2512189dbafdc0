#include "optics/stress.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <mutex>
#include <nlohmann/json.hpp>
#include <numbers>
#include <vector>

#include "common/random.h"
#include "optics/thin_film.h"
#include "spectral/film_kernel.h"

namespace plateau::optics {

namespace {

using LD = long double;

/// The SplitMix64 generator: the finaliser of a counter advanced by the golden-ratio increment.
struct Rng {
    std::uint64_t s;
    std::uint64_t next() {
        const std::uint64_t h = splitmix64(s);  // finalises s + 0x9E3779B97F4A7C15
        s += 0x9E3779B97F4A7C15ull;
        return h;
    }
    double uniform() { return uniform01(next()); }
    bool chance(double p) { return uniform() < p; }
};

double draw_angle(Rng& r) {
    const double u = r.uniform();
    if (u < 0.04) return 0.0;
    if (u < 0.08) return 90.0;
    if (u < 0.12) return 90.0 - 1e-12 * r.uniform();                // within 1e-12 of 90°
    if (u < 0.20) return 90.0 - std::pow(10.0, -12 * r.uniform());  // 1° … 1e-12° below 90°
    if (u < 0.30) return 80.0 + 10.0 * r.uniform();
    if (u < 0.34) return 89.0;
    return 90.0 * r.uniform();
}
double draw_thickness(Rng& r) {
    const double u = r.uniform();
    if (u < 0.03) return 0.0;
    if (u < 0.05) return std::numeric_limits<double>::denorm_min();
    if (u < 0.07) return 1e-310 * (1 + r.uniform());  // subnormal
    if (u < 0.09) return 1e6;
    if (u < 0.40) return std::pow(10.0, -3 + 9 * r.uniform());  // log-uniform 1e-3 … 1e6
    if (u < 0.70) return 5000.0 * r.uniform();
    return 1e6 * r.uniform();
}
double draw_lambda(Rng& r) {
    const double u = r.uniform();
    if (u < 0.03) return 200.0;
    if (u < 0.06) return 2500.0;
    return 200.0 + 2300.0 * r.uniform();
}
double draw_n(Rng& r) {
    const double u = r.uniform();
    if (u < 0.05) return 1.0;
    if (u < 0.07) return std::nextafter(1.0, 2.0);
    if (u < 0.09) return 1.0 + 1e-9 * r.uniform();
    if (u < 0.11) return 3.0;
    if (u < 0.20) return 1.33;
    return 1.0 + 2.0 * r.uniform();
}

/// cos θ from degrees as sin(90° − θ): exact 0 at 90°, and full relative precision near it.
template <class T>
T cos_from_deg(double angle_deg) {
    const T a = static_cast<T>(90.0 - angle_deg);  // exact for θ ∈ [45, 90] (Sterbenz)
    if constexpr (std::is_same_v<T, LD>)
        return std::max<LD>(0, sinl(a * std::numbers::pi_v<LD> / 180));
    else
        return std::max<T>(0, std::sin(a * std::numbers::pi_v<T> / 180));
}

struct RT4 {
    LD v[4];  // Rs, Rp, Ts, Tp
};

/// Long-double evaluation of the stable Airy form (optics/thin_film.h) at the given phase x
/// (fringes, x = 2 n cos θt d / λ, given exactly or in long double).
RT4 reference_at_phase(LD ci, LD n, LD x) {
    const LD n2m1 = (n - 1) * (n + 1), ci2 = ci * ci, n2 = n * n;
    const LD A = 4 * ci2 * (n2m1 + ci2);
    const LD Bs = n2m1 * n2m1;
    const LD dp = n2m1 * ((n2 + 1) * ci2 - 1) / n2;
    const LD Bp = dp * dp;
    const LD f = x - nearbyintl(x);
    const LD s = sinl(std::numbers::pi_v<LD> * f);
    const LD s2 = s * s;
    RT4 o;
    const LD bs = Bs * s2, bp = Bp * s2, ds = A + bs, dq = A + bp;
    o.v[0] = ds > 0 ? bs / ds : 0;
    o.v[1] = dq > 0 ? bp / dq : 0;
    o.v[2] = ds > 0 ? A / ds : 1;
    o.v[3] = dq > 0 ? A / dq : 1;
    return o;
}
RT4 reference(LD ci, LD n, LD d, LD lambda) {
    const LD x = 2 * sqrtl((n - 1) * (n + 1) + ci * ci) * d / lambda;
    return reference_at_phase(ci, n, x);
}

int region_of(double angle_deg, double d) {
    if (angle_deg > 89.0) return 2;
    if (d >= 1e4) return 3;
    return angle_deg < 30.0 ? 0 : 1;
}

struct Local {
    std::array<StressRegion, 4> r;
};

template <class T>
bool finite4(const T* v) {
    return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]) && std::isfinite(v[3]);
}
template <class T>
bool in_range4(const T* v) {
    for (int i = 0; i < 4; ++i)
        if (!(v[i] >= T(0) && v[i] <= T(1))) return false;
    return true;
}
template <class T>
double max_err(const T* v, const RT4& ref) {
    double m = 0;
    for (int i = 0; i < 4; ++i) m = std::max(m, static_cast<double>(std::abs(static_cast<LD>(v[i]) - ref.v[i])));
    return std::isfinite(m) ? m : std::numeric_limits<double>::infinity();
}

void record(StressRegion& R, const StressInput& in, const double* vd, const float* vf, const RT4& ref_d,
            const RT4& ref_f) {
    ++R.samples;
    if (!finite4(vd) || !finite4(vf)) ++R.non_finite;
    if (!in_range4(vd) || !in_range4(vf)) ++R.out_of_range;
    const double ed = max_err(vd, ref_d), ef = max_err(vf, ref_f);
    double diff = 0;
    for (int i = 0; i < 4; ++i) diff = std::max(diff, std::abs(vd[i] - static_cast<double>(vf[i])));
    if (!std::isfinite(diff)) diff = std::numeric_limits<double>::infinity();
    if (ed > R.max_error_double) {
        R.max_error_double = ed;
        R.worst_double = in;
    }
    if (ef > R.max_error_float) {
        R.max_error_float = ef;
        R.worst_float = in;
    }
    if (diff > R.max_diff_float_double) {
        R.max_diff_float_double = diff;
        R.worst_diff = in;
    }
}

void run_chunk(std::uint64_t seed, std::uint64_t chunk, std::uint64_t count, Local& L) {
    Rng rng{seed * 0x2545F4914F6CDD1Dull + chunk * 0x9E3779B97F4A7C15ull + 1};
    std::uint64_t done = 0;
    std::vector<double> lam, nn;
    double od[4][spectral::kRecurrenceMinNodes];
    float of[4][spectral::kRecurrenceMinNodes];
    while (done < count) {
        const double angle = draw_angle(rng), d = draw_thickness(rng);
        const double ci = cos_from_deg<double>(angle);
        const float cf = static_cast<float>(ci);
        // Batch kinds, weighted so that each contributes a similar share of samples:
        // 0 constant index (8 nodes), 1 dispersive (8), 2 even in wavenumber (128 nodes: the
        // cosine recurrence), 3 the scalar thin_film (8 independent evaluations).
        const int r64 = static_cast<int>(rng.next() % 64);
        const int kind = r64 < 2 ? 2 : r64 < 23 ? 0 : r64 < 44 ? 1 : 3;
        const int region = region_of(angle, d);
        if (kind == 3) {
            for (int k = 0; k < 8 && done < count; ++k, ++done) {
                const double l = draw_lambda(rng), n = draw_n(rng);
                const auto rd = thin_film<double>(d, ci, n, l);
                const float dfl = static_cast<float>(d), lf = static_cast<float>(l), nf = static_cast<float>(n);
                const auto rf = thin_film<float>(dfl, cf, nf, lf);
                const double vd[4] = {rd.Rs, rd.Rp, rd.Ts, rd.Tp};
                const float vf[4] = {rf.Rs, rf.Rp, rf.Ts, rf.Tp};
                record(L.r[region], {angle, d, l, n, "scalar"}, vd, vf, reference(ci, n, d, l),
                       reference(cf, nf, dfl, lf));
            }
            continue;
        }
        const size_t K = kind == 2 ? spectral::kRecurrenceMinNodes : 8;
        lam.resize(K);
        nn.resize(K);
        const double n0 = draw_n(rng);
        if (kind == 2) {
            // Even in wavenumber over a random sub-range of [1/2500, 1/200] nm⁻¹.
            const double a = 1.0 / 2500 + (1.0 / 200 - 1.0 / 2500) * rng.uniform();
            const double b = 1.0 / 2500 + (1.0 / 200 - 1.0 / 2500) * rng.uniform();
            const double lo = std::min(a, b), hi = std::max(a, b) + 1e-5;
            for (size_t k = 0; k < K; ++k) {
                lam[k] = 1.0 / std::min(1.0 / 200, lo + (hi - lo) * static_cast<double>(k) / (K - 1));
                nn[k] = n0;
            }
        } else {
            for (size_t k = 0; k < K; ++k) {
                lam[k] = draw_lambda(rng);
                nn[k] = kind == 1 ? draw_n(rng) : n0;
            }
        }
        spectral::FilmNodes nodes = spectral::FilmNodes::make(lam, nn);
        spectral::film_kernel_sp<double>(nodes, d, ci, {od[0], od[1], od[2], od[3]});
        spectral::film_kernel_sp<float>(nodes, d, cf, {of[0], of[1], of[2], of[3]});
        const bool rec = kind == 2 && nodes.even_wavenumber && nodes.constant_ior();
        const char* path = rec ? "kernel-recurrence" : (nodes.constant_ior() ? "kernel-constant" : "kernel-dispersive");
        for (size_t k = 0; k < K && done < count; ++k, ++done) {
            RT4 ref_d, ref_f;
            if (rec) {
                // The recurrence evaluates at σ_k = σ₀ + kΔσ exactly: so does the reference.
                const LD sig = static_cast<LD>(nodes.sigma0_per_nm) + static_cast<LD>(k) * nodes.dsigma_per_nm;
                const LD n = nn[k];
                ref_d = reference_at_phase(ci, n, 2 * sqrtl((n - 1) * (n + 1) + LD(ci) * ci) * d * sig);
                ref_f = reference_at_phase(cf, n, 2 * sqrtl((n - 1) * (n + 1) + LD(cf) * cf) * d * sig);
            } else {
                ref_d = reference(ci, nn[k], d, lam[k]);
                ref_f = reference(cf, nn[k], d, lam[k]);
            }
            const double vd[4] = {od[0][k], od[1][k], od[2][k], od[3][k]};
            const float vf[4] = {of[0][k], of[1][k], of[2][k], of[3][k]};
            record(L.r[region], {angle, d, lam[k], nn[k], path}, vd, vf, ref_d, ref_f);
        }
    }
}

void merge(StressRegion& into, const StressRegion& r) {
    into.samples += r.samples;
    into.non_finite += r.non_finite;
    into.out_of_range += r.out_of_range;
    if (r.max_error_double > into.max_error_double) {
        into.max_error_double = r.max_error_double;
        into.worst_double = r.worst_double;
    }
    if (r.max_error_float > into.max_error_float) {
        into.max_error_float = r.max_error_float;
        into.worst_float = r.worst_float;
    }
    if (r.max_diff_float_double > into.max_diff_float_double) {
        into.max_diff_float_double = r.max_diff_float_double;
        into.worst_diff = r.worst_diff;
    }
}

nlohmann::json input_json(const StressInput& in) {
    return {{"angle_deg", in.angle_deg},
            {"thickness_nm", in.thickness_nm},
            {"lambda_nm", in.lambda_nm},
            {"n", in.n},
            {"path", in.path}};
}

}  // namespace

std::uint64_t StressReport::non_finite() const {
    std::uint64_t s = 0;
    for (const auto& r : regions) s += r.non_finite;
    return s;
}
std::uint64_t StressReport::out_of_range() const {
    std::uint64_t s = 0;
    for (const auto& r : regions) s += r.out_of_range;
    return s;
}
bool StressReport::accurate() const {
    for (const auto& r : regions)
        if (r.accuracy_targets && (r.max_error_double > kTargetDouble || r.max_error_float > kTargetFloat))
            return false;
    return true;
}

StressReport run_stress(const StressConfig& cfg, const std::function<void(double)>& progress) {
    const auto t0 = std::chrono::steady_clock::now();
    StressReport rep;
    rep.config = cfg;
    const char* names[4] = {"normal", "oblique", "grazing", "thick"};
    for (int i = 0; i < 4; ++i) {
        rep.regions[i].name = names[i];
        rep.regions[i].accuracy_targets = i != 2;
    }
    constexpr std::uint64_t kChunkSamples = 1 << 16;
    const std::uint64_t chunks = (cfg.samples + kChunkSamples - 1) / kChunkSamples;
    std::mutex mutex;
    std::atomic<std::uint64_t> finished{0};
    tbb::parallel_for(std::uint64_t(0), chunks, [&](std::uint64_t c) {
        Local L;
        const std::uint64_t count = std::min(kChunkSamples, cfg.samples - c * kChunkSamples);
        run_chunk(cfg.seed, c, count, L);
        std::lock_guard<std::mutex> lock(mutex);
        for (int i = 0; i < 4; ++i) merge(rep.regions[i], L.r[i]);
        const std::uint64_t f = ++finished;
        if (progress && (f % 64 == 0 || f == chunks)) progress(static_cast<double>(f) / static_cast<double>(chunks));
    });
    rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return rep;
}

std::string stress_json(const StressReport& rep) {
    nlohmann::json j;
    j["samples"] = rep.config.samples;
    j["seed"] = rep.config.seed;
    j["seconds"] = rep.seconds;
    j["non_finite"] = rep.non_finite();
    j["out_of_range"] = rep.out_of_range();
    j["stable"] = rep.stable();
    j["accurate"] = rep.accurate();
    j["targets"] = {{"double_max_error", StressReport::kTargetDouble},
                    {"float_max_error", StressReport::kTargetFloat},
                    {"regions_with_accuracy_targets", {"normal", "oblique", "thick"}}};
    j["reference"] = "long double (x87 80-bit, 64-bit significand) evaluation of the same formulas at the same inputs";
    for (const auto& r : rep.regions) {
        j["regions"][r.name] = {{"samples", r.samples},
                                {"non_finite", r.non_finite},
                                {"out_of_range", r.out_of_range},
                                {"max_error_double", r.max_error_double},
                                {"max_error_float", r.max_error_float},
                                {"max_diff_float_double", r.max_diff_float_double},
                                {"accuracy_targets_apply", r.accuracy_targets},
                                {"worst_double", input_json(r.worst_double)},
                                {"worst_float", input_json(r.worst_float)},
                                {"worst_diff", input_json(r.worst_diff)}};
    }
    return j.dump(2) + "\n";
}

std::string stress_text(const StressReport& rep) {
    std::string s;
    char buf[512];
    std::snprintf(buf, sizeof buf, "stress: %llu samples, seed %llu, %.1f s\n",
                  static_cast<unsigned long long>(rep.config.samples), static_cast<unsigned long long>(rep.config.seed),
                  rep.seconds);
    s += buf;
    s += "  region      samples      NaN/Inf  out-of-range  max|err| double  max|err| float  max|float-double|\n";
    for (const auto& r : rep.regions) {
        std::snprintf(buf, sizeof buf, "  %-9s %11llu %10llu %13llu %16.3e %15.3e %18.3e%s\n", r.name.c_str(),
                      static_cast<unsigned long long>(r.samples), static_cast<unsigned long long>(r.non_finite),
                      static_cast<unsigned long long>(r.out_of_range), r.max_error_double, r.max_error_float,
                      r.max_diff_float_double, r.accuracy_targets ? "" : "  (no accuracy target)");
        s += buf;
    }
    std::snprintf(buf, sizeof buf,
                  "  stable (no NaN/Inf, all in [0,1]): %s;  accuracy (double <= %.0e, float <= %.0e): %s\n",
                  rep.stable() ? "yes" : "NO", StressReport::kTargetDouble, StressReport::kTargetFloat,
                  rep.accurate() ? "yes" : "NO");
    s += buf;
    return s;
}

}  // namespace plateau::optics
