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

inline double fade(double t) { return t * t * t * (t * (t * 6 - 15) + 10); }

/// a + t (b − a), fused where the hardware fuses (as the vector path does).
inline double lerp(double t, double a, double b) {
#if defined(__FMA__)
    return std::fma(t, b - a, a);
#else
    return a + t * (b - a);
#endif
}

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

/// The noise for one seed, from the corners' mix.
inline double noise_from_mix(const LatticeCell& c, __m256i mix, std::uint32_t seed) {
    __m256i h = _mm256_xor_si256(_mm256_set1_epi32(int(seed)), mix);
    h = _mm256_xor_si256(h, _mm256_srli_epi32(h, 16));
    h = _mm256_mullo_epi32(h, _mm256_set1_epi32(int(kMix1)));
    h = _mm256_xor_si256(h, _mm256_srli_epi32(h, 15));
    h = _mm256_mullo_epi32(h, _mm256_set1_epi32(int(kMix2)));
    h = _mm256_xor_si256(h, _mm256_srli_epi32(h, 16));
    // Gradient components: two 8-entry permutes on the low 3 bits, bit 3 (moved to the sign
    // bit) chooses between them.
    const __m256 high = _mm256_castsi256_ps(_mm256_slli_epi32(h, 28));
    const auto component = [&](const float* table) {
        const __m256 lo = _mm256_permutevar8x32_ps(_mm256_load_ps(table), h);
        const __m256 hi = _mm256_permutevar8x32_ps(_mm256_load_ps(table + 8), h);
        return _mm256_blendv_ps(lo, hi, high);
    };
    const __m256 gx = component(kGradX), gy = component(kGradY), gz = component(kGradZ);
    const __m256d dy = _mm256_setr_pd(c.y, c.y - 1, c.y, c.y - 1);
    const __m256d dz = _mm256_setr_pd(c.z, c.z, c.z - 1, c.z - 1);
    const auto dot = [&](__m128 gx4, __m128 gy4, __m128 gz4, double dx) {
        const __m256d p = _mm256_mul_pd(_mm256_cvtps_pd(gx4), _mm256_set1_pd(dx));
        return _mm256_fmadd_pd(_mm256_cvtps_pd(gz4), dz, _mm256_fmadd_pd(_mm256_cvtps_pd(gy4), dy, p));
    };
    const __m256d n0 = dot(_mm256_castps256_ps128(gx), _mm256_castps256_ps128(gy), _mm256_castps256_ps128(gz), c.x);
    const __m256d n1 =
        dot(_mm256_extractf128_ps(gx, 1), _mm256_extractf128_ps(gy, 1), _mm256_extractf128_ps(gz, 1), c.x - 1);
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

double fbm(double x, double y, double z, std::uint32_t seed, int octaves, double gain, double lacunarity) {
    double sum = 0, amp = 1, freq = 1;
    for (int o = 0; o < octaves; ++o) {
        const LatticeCell c = lattice_cell(freq * x, freq * y, freq * z);
        const std::uint32_t s = seed + 0x9E3779B9u * static_cast<std::uint32_t>(o);
#ifdef PLATEAU_NOISE_AVX2
        sum += amp * noise_from_mix(c, corner_mix(c), s);
#else
        sum += amp * cell_noise_scalar(c, s);
#endif
        amp *= gain;
        freq *= lacunarity;
    }
    return sum;
}

#ifndef PLATEAU_NOISE_AVX2

bool cell_noise_is_vectorised() { return false; }

double cell_noise(const LatticeCell& c, std::uint32_t seed) { return cell_noise_scalar(c, seed); }

void cell_noise3(const LatticeCell& c, const std::uint32_t seeds[3], double out[3]) {
    for (int i = 0; i < 3; ++i) out[i] = cell_noise_scalar(c, seeds[i]);
}

#endif

}  // namespace plateau::thickness
