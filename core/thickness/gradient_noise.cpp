#include "thickness/gradient_noise.h"

#include <cmath>

#if defined(__AVX2__) && defined(__FMA__)
#include <immintrin.h>
#define PLATEAU_NOISE_AVX2 1
#endif

namespace plateau::thickness {

namespace {

/// Lattice hash (the "lowbias32" finaliser of C. Wellons, 2018, over a mix of the coordinates).
constexpr std::uint32_t kHashX = 0x8da6b343u, kHashY = 0xd8163841u, kHashZ = 0xcb1ab31fu;
constexpr std::uint32_t kMix1 = 0x7feb352du, kMix2 = 0x846ca68bu;

inline std::uint32_t hash(std::uint32_t x, std::uint32_t y, std::uint32_t z, std::uint32_t s) {
    std::uint32_t h = s ^ (x * kHashX) ^ (y * kHashY) ^ (z * kHashZ);
    h ^= h >> 16;
    h *= kMix1;
    h ^= h >> 15;
    h *= kMix2;
    h ^= h >> 16;
    return h;
}

/// Perlin's improved-noise gradients: the 12 cube-edge directions, 4 of them twice to make 16
/// (a table lookup instead of the reference's branches, which mispredict on random hashes).
/// Every gradient has one zero and two ±1 components, so a gradient's dot product with the
/// offsets is one rounded sum of two exact terms, whatever the order of evaluation.
alignas(32) constexpr float kGradX[16] = {1, -1, 1, -1, 1, -1, 1, -1, 0, 0, 0, 0, 1, 0, -1, 0};
alignas(32) constexpr float kGradY[16] = {1, 1, -1, -1, 0, 0, 0, 0, 1, -1, 1, -1, 1, -1, 1, -1};
alignas(32) constexpr float kGradZ[16] = {0, 0, 0, 0, 1, 1, -1, -1, 1, 1, -1, -1, 0, 1, 0, -1};

inline double grad(std::uint32_t h, double x, double y, double z) {
    const unsigned i = h & 15u;
    return double(kGradX[i]) * x + double(kGradY[i]) * y + double(kGradZ[i]) * z;
}

/// a·b + c, fused where the hardware fuses (as the vector paths do).
inline double madd(double a, double b, double c) {
#if defined(__FMA__)
    return std::fma(a, b, c);
#else
    return a * b + c;
#endif
}

/// 6t⁵ − 15t⁴ + 10t³ as ((t·t)·t) · ((6t − 15)t + 10), as the vector path rounds it.
inline double fade(double t) { return t * t * t * madd(madd(t, 6, -15), t, 10); }

/// a + t (b − a).
inline double lerp(double t, double a, double b) { return madd(t, b - a, a); }

}  // namespace

LatticeCell lattice_cell(double x, double y, double z) {
    const double fx = std::floor(x), fy = std::floor(y), fz = std::floor(z);
    LatticeCell c;
    c.X = static_cast<std::uint32_t>(static_cast<std::int64_t>(fx));
    c.Y = static_cast<std::uint32_t>(static_cast<std::int64_t>(fy));
    c.Z = static_cast<std::uint32_t>(static_cast<std::int64_t>(fz));
    c.x = x - fx;
    c.y = y - fy;
    c.z = z - fz;
    c.u = fade(c.x), c.v = fade(c.y), c.w = fade(c.z);
    return c;
}

double cell_noise_scalar(const LatticeCell& c, std::uint32_t seed) {
    const std::uint32_t X = c.X, Y = c.Y, Z = c.Z;
    const double x = c.x, y = c.y, z = c.z;
    const double n000 = grad(hash(X, Y, Z, seed), x, y, z);
    const double n100 = grad(hash(X + 1, Y, Z, seed), x - 1, y, z);
    const double n010 = grad(hash(X, Y + 1, Z, seed), x, y - 1, z);
    const double n110 = grad(hash(X + 1, Y + 1, Z, seed), x - 1, y - 1, z);
    const double n001 = grad(hash(X, Y, Z + 1, seed), x, y, z - 1);
    const double n101 = grad(hash(X + 1, Y, Z + 1, seed), x - 1, y, z - 1);
    const double n011 = grad(hash(X, Y + 1, Z + 1, seed), x, y - 1, z - 1);
    const double n111 = grad(hash(X + 1, Y + 1, Z + 1, seed), x - 1, y - 1, z - 1);
    return lerp(c.w, lerp(c.v, lerp(c.u, n000, n100), lerp(c.u, n010, n110)),
                lerp(c.v, lerp(c.u, n001, n101), lerp(c.u, n011, n111)));
}

#ifdef PLATEAU_NOISE_AVX2

bool cell_noise_is_vectorised() { return true; }

namespace {

/// The corners' coordinate mix (X + i)·kHashX ^ (Y + j)·kHashY ^ (Z + k)·kHashZ, one corner per
/// lane: lane l = 4i + 2k + j holds corner (X + i, Y + j, Z + k), so the low half is the x = 0
/// face and the high half the x = 1 face, each ordered (j, k) = (0,0), (1,0), (0,1), (1,1). It
/// does not depend on the seed, which the hash XORs in afterwards.
inline __m256i corner_mix(const LatticeCell& c) {
    const __m256i ci = _mm256_setr_epi32(0, 0, 0, 0, 1, 1, 1, 1);
    const __m256i cj = _mm256_setr_epi32(0, 1, 0, 1, 0, 1, 0, 1);
    const __m256i ck = _mm256_setr_epi32(0, 0, 1, 1, 0, 0, 1, 1);
    const __m256i X = _mm256_add_epi32(_mm256_set1_epi32(int(c.X)), ci);
    const __m256i Y = _mm256_add_epi32(_mm256_set1_epi32(int(c.Y)), cj);
    const __m256i Z = _mm256_add_epi32(_mm256_set1_epi32(int(c.Z)), ck);
    const __m256i m = _mm256_xor_si256(_mm256_mullo_epi32(X, _mm256_set1_epi32(int(kHashX))),
                                       _mm256_mullo_epi32(Y, _mm256_set1_epi32(int(kHashY))));
    return _mm256_xor_si256(m, _mm256_mullo_epi32(Z, _mm256_set1_epi32(int(kHashZ))));
}

/// The lattice hash of eight (seed ^ coordinate mix) values, one per lane (hash() above).
inline __m256i hash8(__m256i h) {
    h = _mm256_xor_si256(h, _mm256_srli_epi32(h, 16));
    h = _mm256_mullo_epi32(h, _mm256_set1_epi32(int(kMix1)));
    h = _mm256_xor_si256(h, _mm256_srli_epi32(h, 15));
    h = _mm256_mullo_epi32(h, _mm256_set1_epi32(int(kMix2)));
    return _mm256_xor_si256(h, _mm256_srli_epi32(h, 16));
}

/// The eight lanes' gradients, one component per vector: two 8-entry permutes on the hash's low
/// 3 bits, bit 3 (moved to the sign bit) chooses between them.
struct Gradients8 {
    __m256 x, y, z;
};
inline Gradients8 gradients8(__m256i h) {
    const __m256 high = _mm256_castsi256_ps(_mm256_slli_epi32(h, 28));
    const auto component = [&](const float* table) {
        const __m256 lo = _mm256_permutevar8x32_ps(_mm256_load_ps(table), h);
        const __m256 hi = _mm256_permutevar8x32_ps(_mm256_load_ps(table + 8), h);
        return _mm256_blendv_ps(lo, hi, high);
    };
    return {component(kGradX), component(kGradY), component(kGradZ)};
}

/// Four corners' gradients (lanes 0–3 of g, or 4–7 with `upper`) dotted with their offsets:
/// gx·dx, then + gy·dy, then + gz·dz, fused.
inline __m256d corner_dot(const Gradients8& g, bool upper, __m256d dx, __m256d dy, __m256d dz) {
    const __m128 gx = upper ? _mm256_extractf128_ps(g.x, 1) : _mm256_castps256_ps128(g.x);
    const __m128 gy = upper ? _mm256_extractf128_ps(g.y, 1) : _mm256_castps256_ps128(g.y);
    const __m128 gz = upper ? _mm256_extractf128_ps(g.z, 1) : _mm256_castps256_ps128(g.z);
    const __m256d p = _mm256_mul_pd(_mm256_cvtps_pd(gx), dx);
    return _mm256_fmadd_pd(_mm256_cvtps_pd(gz), dz, _mm256_fmadd_pd(_mm256_cvtps_pd(gy), dy, p));
}

/// The noise for one seed, from the corners' mix.
inline double noise_from_mix(const LatticeCell& c, __m256i mix, std::uint32_t seed) {
    const Gradients8 g = gradients8(hash8(_mm256_xor_si256(_mm256_set1_epi32(int(seed)), mix)));
    const __m256d dy = _mm256_setr_pd(c.y, c.y - 1, c.y, c.y - 1);
    const __m256d dz = _mm256_setr_pd(c.z, c.z, c.z - 1, c.z - 1);
    const __m256d n0 = corner_dot(g, false, _mm256_set1_pd(c.x), dy, dz);
    const __m256d n1 = corner_dot(g, true, _mm256_set1_pd(c.x - 1), dy, dz);
    // Along x: e(j,k) in lanes (0,0), (1,0), (0,1), (1,1).
    const __m256d e = _mm256_fmadd_pd(_mm256_set1_pd(c.u), _mm256_sub_pd(n1, n0), n0);
    // Along y: lanes 0 and 2 hold k = 0 and k = 1.
    const __m256d swapped = _mm256_permute_pd(e, 0b0101);
    const __m256d f = _mm256_fmadd_pd(_mm256_set1_pd(c.v), _mm256_sub_pd(swapped, e), e);
    const double f0 = _mm256_cvtsd_f64(f), f1 = _mm_cvtsd_f64(_mm256_extractf128_pd(f, 1));
    // Along z.
    return lerp(c.w, f0, f1);
}

}  // namespace

double cell_noise(const LatticeCell& c, std::uint32_t seed) { return noise_from_mix(c, corner_mix(c), seed); }

void cell_noise3(const LatticeCell& c, const std::uint32_t seeds[3], double out[3]) {
    // One coordinate mix for the three seeds, and three independent chains for the core to overlap.
    const __m256i mix = corner_mix(c);
    out[0] = noise_from_mix(c, mix, seeds[0]);
    out[1] = noise_from_mix(c, mix, seeds[1]);
    out[2] = noise_from_mix(c, mix, seeds[2]);
}

#endif

#ifdef PLATEAU_NOISE_AVX2

namespace {

// The octave-lane fbm keeps some 30 vectors live: compiled for AVX-512VL it has the 32 ymm
// registers it needs (with AVX2's 16 it spills and is slower than one octave at a time). The
// instructions are the same 256-bit operations, so its results equal the AVX2 path's; it runs
// where the CPU has AVX-512 (checked once).
#define PLATEAU_WIDE __attribute__((target("avx2,fma,avx512f,avx512vl,avx512dq")))

/// fade() of four offsets, rounded as fade() is: ((t·t)·t) · ((6t − 15)t + 10), inner steps fused.
PLATEAU_WIDE inline __m256d fade4(__m256d t) {
    const __m256d poly =
        _mm256_fmadd_pd(_mm256_fmadd_pd(t, _mm256_set1_pd(6), _mm256_set1_pd(-15)), t, _mm256_set1_pd(10));
    return _mm256_mul_pd(_mm256_mul_pd(_mm256_mul_pd(t, t), t), poly);
}

/// Four octaves' noises at once, one octave per lane: lane o is cell_noise(lattice_cell(F[o]·x,
/// F[o]·y, F[o]·z), seed[o]) bit for bit. The cells, the corners' hashes (two corners' four
/// octaves per 8-lane vector) and the blends run across the octaves. False (nothing written)
/// when a lattice corner leaves the int32 range, where the lane conversion would differ from
/// lattice_cell's wrap; the caller then goes on one octave at a time.
PLATEAU_WIDE bool octave_noises4(double x, double y, double z, __m256d F, __m128i s4, double out[4]) {
    const __m256d px = _mm256_mul_pd(F, _mm256_set1_pd(x)), py = _mm256_mul_pd(F, _mm256_set1_pd(y)),
                  pz = _mm256_mul_pd(F, _mm256_set1_pd(z));
    const __m256d fx = _mm256_floor_pd(px), fy = _mm256_floor_pd(py), fz = _mm256_floor_pd(pz);
    const __m256d lim = _mm256_set1_pd(2147483647.0), sign = _mm256_set1_pd(-0.0);
    const __m256d ok = _mm256_and_pd(_mm256_and_pd(_mm256_cmp_pd(_mm256_andnot_pd(sign, fx), lim, _CMP_LT_OQ),
                                                   _mm256_cmp_pd(_mm256_andnot_pd(sign, fy), lim, _CMP_LT_OQ)),
                                     _mm256_cmp_pd(_mm256_andnot_pd(sign, fz), lim, _CMP_LT_OQ));
    if (_mm256_movemask_pd(ok) != 0xF) return false;
    const __m256d ox = _mm256_sub_pd(px, fx), oy = _mm256_sub_pd(py, fy), oz = _mm256_sub_pd(pz, fz);
    const __m256d u = fade4(ox), v = fade4(oy), w = fade4(oz);
    const __m128i kx = _mm_set1_epi32(int(kHashX)), ky = _mm_set1_epi32(int(kHashY)), kz = _mm_set1_epi32(int(kHashZ));
    const __m128i mx0 = _mm_mullo_epi32(_mm256_cvttpd_epi32(fx), kx), mx1 = _mm_add_epi32(mx0, kx);
    const __m128i my0 = _mm_mullo_epi32(_mm256_cvttpd_epi32(fy), ky), my1 = _mm_add_epi32(my0, ky);
    const __m128i mz0 = _mm_mullo_epi32(_mm256_cvttpd_epi32(fz), kz), mz1 = _mm_add_epi32(mz0, kz);
    const __m256i sx = _mm256_set_m128i(_mm_xor_si128(mx1, s4), _mm_xor_si128(mx0, s4));
    const __m256d dx1 = _mm256_sub_pd(ox, _mm256_set1_pd(1));
    const __m256d dy1 = _mm256_sub_pd(oy, _mm256_set1_pd(1)), dz1 = _mm256_sub_pd(oz, _mm256_set1_pd(1));
    __m256d e[2][2];
    for (int j = 0; j < 2; ++j)
        for (int k = 0; k < 2; ++k) {
            const __m128i myz = _mm_xor_si128(j ? my1 : my0, k ? mz1 : mz0);
            const Gradients8 g = gradients8(hash8(_mm256_xor_si256(sx, _mm256_set_m128i(myz, myz))));
            const __m256d dy = j ? dy1 : oy, dz = k ? dz1 : oz;
            const __m256d n0 = corner_dot(g, false, ox, dy, dz), n1 = corner_dot(g, true, dx1, dy, dz);
            e[j][k] = _mm256_fmadd_pd(u, _mm256_sub_pd(n1, n0), n0);
        }
    const __m256d f0 = _mm256_fmadd_pd(v, _mm256_sub_pd(e[1][0], e[0][0]), e[0][0]);
    const __m256d f1 = _mm256_fmadd_pd(v, _mm256_sub_pd(e[1][1], e[0][1]), e[0][1]);
    _mm256_storeu_pd(out, _mm256_fmadd_pd(w, _mm256_sub_pd(f1, f0), f0));
    return true;
}

/// fbm()'s sum over the first `done` octaves (a multiple of 4), four at a time, leaving amp and
/// freq at octave `done`'s.
PLATEAU_WIDE double fbm_wide(double x, double y, double z, std::uint32_t seed, int octaves, double gain,
                             double lacunarity, int& done, double& amp, double& freq) {
    double sum = 0;
    int o = 0;
    while (octaves - o >= 4) {
        const double f0 = freq, f1 = f0 * lacunarity, f2 = f1 * lacunarity, f3 = f2 * lacunarity;
        const __m256d F = _mm256_setr_pd(f0, f1, f2, f3);
        const __m128i lane = _mm_add_epi32(_mm_set1_epi32(o), _mm_setr_epi32(0, 1, 2, 3));
        const __m128i seeds =
            _mm_add_epi32(_mm_set1_epi32(int(seed)), _mm_mullo_epi32(_mm_set1_epi32(int(0x9E3779B9u)), lane));
        alignas(32) double noise[4];
        if (!octave_noises4(x, y, z, F, seeds, noise)) break;
        for (int i = 0; i < 4; ++i) {
            sum = madd(amp, noise[i], sum);
            amp *= gain;
        }
        freq = f3 * lacunarity;
        o += 4;
    }
    done = o;
    return sum;
}

const bool kWide = [] {
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") &&
           __builtin_cpu_supports("avx512dq");
}();

}  // namespace

#endif

double fbm(double x, double y, double z, std::uint32_t seed, int octaves, double gain, double lacunarity) {
    double sum = 0, amp = 1, freq = 1;
    int o = 0;
#ifdef PLATEAU_NOISE_AVX2
    if (kWide) sum = fbm_wide(x, y, z, seed, octaves, gain, lacunarity, o, amp, freq);
#endif
    for (; o < octaves; ++o) {
        const LatticeCell c = lattice_cell(freq * x, freq * y, freq * z);
        const std::uint32_t s = seed + 0x9E3779B9u * static_cast<std::uint32_t>(o);
#ifdef PLATEAU_NOISE_AVX2
        sum = madd(amp, noise_from_mix(c, corner_mix(c), s), sum);
#else
        sum = madd(amp, cell_noise_scalar(c, s), sum);
#endif
        amp *= gain;
        freq *= lacunarity;
    }
    return sum;
}

double fbm_by_octave(double x, double y, double z, std::uint32_t seed, int octaves, double gain, double lacunarity) {
    double sum = 0, amp = 1, freq = 1;
    for (int o = 0; o < octaves; ++o) {
        const LatticeCell c = lattice_cell(freq * x, freq * y, freq * z);
        const std::uint32_t s = seed + 0x9E3779B9u * static_cast<std::uint32_t>(o);
        sum = madd(amp, cell_noise_scalar(c, s), sum);
        amp *= gain;
        freq *= lacunarity;
    }
    return sum;
}

bool fbm_is_octave_vectorised() {
#ifdef PLATEAU_NOISE_AVX2
    return kWide;
#else
    return false;
#endif
}

#ifndef PLATEAU_NOISE_AVX2

bool cell_noise_is_vectorised() { return false; }

double cell_noise(const LatticeCell& c, std::uint32_t seed) { return cell_noise_scalar(c, seed); }

void cell_noise3(const LatticeCell& c, const std::uint32_t seeds[3], double out[3]) {
    for (int i = 0; i < 3; ++i) out[i] = cell_noise_scalar(c, seeds[i]);
}

#endif

}  // namespace plateau::thickness
