#include "thickness/gradient_noise.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

using namespace plateau::thickness;

// The AVX2 path computes the same exact gradient products, the same rounded sums and the same
// fused blends in the same order as the scalar path, so the two agree bit for bit — also for
// negative and large coordinates, whose lattice corners wrap as unsigned 32-bit integers.
TEST(GradientNoise, VectorPathsEqualScalarPathBitForBit) {
    if (!cell_noise_is_vectorised()) GTEST_SKIP() << "this build has no AVX2 path";
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> near(-8, 8), far(-3e9, 3e9);
    int checked = 0;
    for (int i = 0; i < 200000; ++i) {
        auto& dist = i % 4 == 3 ? far : near;
        const LatticeCell c = lattice_cell(dist(rng), dist(rng), dist(rng));
        const auto seed = static_cast<std::uint32_t>(rng());
        const double a = cell_noise(c, seed), b = cell_noise_scalar(c, seed);
        ASSERT_EQ(0, std::memcmp(&a, &b, sizeof a)) << i << ": " << a << " vs " << b;
        const std::uint32_t seeds[3] = {seed, seed ^ 0x9E3779B9u, seed + 1};
        double three[3];
        cell_noise3(c, seeds, three);
        for (int k = 0; k < 3; ++k) {
            const double want = cell_noise_scalar(c, seeds[k]);
            ASSERT_EQ(0, std::memcmp(&three[k], &want, sizeof want)) << i << " seed " << k;
        }
        ++checked;
    }
    EXPECT_EQ(checked, 200000);
}

// fbm() runs four octaves per vector where the CPU allows (lanes = octaves, one octave at a time
// after a lattice corner leaves the int32 range); every octave count, lacunarity and gain must
// give the one-octave-at-a-time sum bit for bit: groups of 4, a rest, and far points.
TEST(GradientNoise, FbmAcrossOctaveLanesEqualsFbmByOctaveBitForBit) {
    if (!fbm_is_octave_vectorised()) GTEST_SKIP() << "this CPU or build has no octave-lane path";
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> near(-20, 20), far(-4e8, 4e8), gain(0.3, 0.8), lac(1.5, 3.0);
    int checked = 0, far_checked = 0;
    for (int i = 0; i < 60000; ++i) {
        const bool is_far = i % 8 == 7;
        auto& dist = is_far ? far : near;
        const double x = dist(rng), y = dist(rng), z = dist(rng);
        const auto seed = static_cast<std::uint32_t>(rng());
        const int octaves = 1 + i % 9;
        const double g = i % 3 == 0 ? 0.5 : gain(rng), l = i % 3 == 0 ? 2.0 : lac(rng);
        const double a = fbm(x, y, z, seed, octaves, g, l), b = fbm_by_octave(x, y, z, seed, octaves, g, l);
        ASSERT_EQ(0, std::memcmp(&a, &b, sizeof a)) << i << ": " << a << " vs " << b << " at (" << x << ", " << y
                                                    << ", " << z << "), " << octaves << " octaves";
        ++checked;
        far_checked += is_far;
    }
    EXPECT_EQ(checked, 60000);
    EXPECT_EQ(far_checked, 7500);
    // Higher octaves of this point leave the int32 lattice range (2.5e8 · 2⁴ > 2³¹).
    const double a = fbm(2.5e8, -1.25e8, 3.0e8, 99u, 8, 0.5, 2.0);
    const double b = fbm_by_octave(2.5e8, -1.25e8, 3.0e8, 99u, 8, 0.5, 2.0);
    EXPECT_EQ(0, std::memcmp(&a, &b, sizeof a)) << a << " vs " << b;
}

// Perlin, "Improving noise" (SIGGRAPH 2002): every corner's contribution is its gradient dotted
// with the offset from that corner, and at a lattice point the only corner with weight 1 has
// offset 0, so the noise vanishes there (and only there is it forced to).
TEST(GradientNoise, VanishesAtLatticePoints) {
    for (int x = -3; x <= 3; ++x)
        for (int y = -3; y <= 3; ++y)
            for (int z = -3; z <= 3; ++z) EXPECT_EQ(gradient_noise(x, y, z, 12345u), 0.0) << x << y << z;
    EXPECT_NE(gradient_noise(0.5, 0.25, 0.125, 12345u), 0.0);
}
