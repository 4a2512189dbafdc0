// Sub-pixel samples and reconstruction filters: the scrambled Sobol points keep their
// stratification, the filter sampler reproduces the filter's moments.
#include "render/pixel_samples.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "common/error.h"

using namespace plateau;
using namespace plateau::render;

TEST(PixelSamples, EveryPowerOfTwoPrefixIsAZeroMTwoNet) {
    // (0, 2)-sequences: the first 2^m points hold exactly one point in every elementary box
    // [a/2^j, (a+1)/2^j) × [b/2^k, (b+1)/2^k) with j + k = m (Niederreiter, "Random Number
    // Generation and Quasi-Monte Carlo Methods", 1992, §4.1); Owen scrambling keeps that.
    for (std::uint64_t pixel : {0ull, 1ull, 12345ull, 0xdeadbeefull}) {
        for (int m : {1, 2, 4, 6}) {
            const int n = 1 << m;
            std::vector<std::pair<double, double>> pts;
            for (int i = 0; i < n; ++i) {
                double u, v;
                sobol_owen_2d(pixel, std::uint32_t(i), u, v);
                ASSERT_GE(u, 0.0);
                ASSERT_LT(u, 1.0);
                pts.push_back({u, v});
            }
            for (int j = 0; j <= m; ++j) {
                const int k = m - j;
                std::set<std::pair<int, int>> boxes;
                for (const auto& [u, v] : pts) boxes.insert({int(u * (1 << j)), int(v * (1 << k))});
                EXPECT_EQ(int(boxes.size()), n)
                    << "pixel " << pixel << ", 2^" << m << " points, boxes 2^-" << j << " x 2^-" << k;
            }
        }
    }
}

TEST(PixelSamples, PointsArePureFunctionsOfPixelAndIndexAndDifferBetweenPixels) {
    double u1, v1, u2, v2, u3, v3;
    sobol_owen_2d(77, 3, u1, v1);
    sobol_owen_2d(77, 3, u2, v2);
    sobol_owen_2d(78, 3, u3, v3);
    EXPECT_EQ(u1, u2);
    EXPECT_EQ(v1, v2);
    EXPECT_NE(u1, u3);
}

TEST(PixelSamples, FilterSamplerReproducesTheFiltersVariance) {
    // Offsets distributed as the filter: box of radius 1/2 has variance 1/12 (uniform on
    // [−1/2, 1/2]); the triangle of radius 1 has variance 1/6 (symmetric triangular distribution
    // on [−1, 1]); every offset lies in [−r, r] and the mean is 0.
    for (const auto& [spec, variance] : {std::pair{"box", 1.0 / 12}, {"triangle", 1.0 / 6}, {"triangle:2", 4.0 / 6}}) {
        const FilterSampler s(PixelFilter::parse(spec, "test"));
        const int n = 200000;
        double m1 = 0, m2 = 0;
        for (int i = 0; i < n; ++i) {
            double sign;
            const double x = s.offset((i + 0.5) / n, sign);
            EXPECT_EQ(sign, 1.0);
            ASSERT_LE(std::abs(x), s.filter().radius + 1e-12);
            m1 += x / n;
            m2 += x * x / n;
        }
        EXPECT_NEAR(m1, 0.0, 1e-6) << spec;
        EXPECT_NEAR(m2, variance, 1e-5) << spec;
    }
}

TEST(PixelSamples, MitchellHasNegativeLobesAndTheOthersDoNot) {
    // Mitchell & Netravali 1988 (B = C = 1/3): negative between |x| = 1 and 2 in its natural
    // units; f(0) = (6 − 2B)/6 = 8/9; it integrates to 1 over [−2, 2].
    const PixelFilter m = PixelFilter::parse("mitchell", "test");
    EXPECT_NEAR(m.eval(0), 8.0 / 9.0, 1e-15);
    EXPECT_LT(m.eval(1.5), 0.0);
    double integral = 0;
    for (int i = 0; i < 40000; ++i) integral += m.eval(-2 + (i + 0.5) * 1e-4) * 1e-4;
    EXPECT_NEAR(integral, 1.0, 1e-6);
    for (const char* spec : {"box", "triangle", "gaussian", "blackman-harris"}) {
        const PixelFilter f = PixelFilter::parse(spec, "test");
        for (double x = -f.radius; x <= f.radius; x += 0.01) EXPECT_GE(f.eval(x), -1e-15) << spec << " " << x;
        EXPECT_EQ(f.eval(f.radius + 0.01), 0.0);
    }
    EXPECT_THROW(PixelFilter::parse("lanczos", "render.filter"), Error);
    EXPECT_THROW(PixelFilter::parse("gaussian:9", "render.filter"), Error);
    EXPECT_EQ(PixelFilter::parse("gaussian:2", "render.filter").name(), "gaussian:2");
}

TEST(PixelSamples, FilterSamplerInvertsItsCdfExactlyAtEveryQuantile) {
    // The inverse CDF of |f| is monotone, continuous (|f| > 0 inside the support of these
    // filters) and maps the quartiles of a symmetric filter to ±q and 0: for the triangle of
    // radius 1, F(x) = (1 + x)²/2 on [−1, 0], so the first quartile is x = 1/√2 − 1.
    const FilterSampler tri(PixelFilter::parse("triangle", "test"));
    double sign;
    EXPECT_NEAR(tri.offset(0.25, sign), std::sqrt(0.5) - 1, 1e-6);
    EXPECT_NEAR(tri.offset(0.5, sign), 0.0, 1e-9);
    EXPECT_NEAR(tri.offset(0.75, sign), 1 - std::sqrt(0.5), 1e-6);
    for (const char* spec : {"box", "triangle", "gaussian", "blackman-harris", "mitchell", "mitchell:3.5"}) {
        const FilterSampler s(PixelFilter::parse(spec, "test"));
        double last = -s.filter().radius - 1e-12;
        for (int i = 0; i < 100000; ++i) {
            const double x = s.offset(i / 100000.0, sign);
            ASSERT_GE(x, last) << spec << " " << i;  // monotone: the guide table never skips a bin
            ASSERT_LE(x - last, 0.05 * s.filter().radius) << spec << " " << i;  // and never jumps
            last = x;
        }
        EXPECT_LE(last, s.filter().radius) << spec;
    }
}

TEST(PixelSamples, DecisionCubeRootAgreesWithTheLibrary) {
    // decision_cbrt: three Newton steps from the exponent-third bit pattern, to 1e-10 relative.
    for (double x = 1e-300; x < 1e300; x *= 1.37) {
        const double r = std::cbrt(x);
        ASSERT_NEAR(decision_cbrt(x), r, 1e-10 * r) << x;
    }
    EXPECT_EQ(decision_cbrt(0.0), 0.0);
    // display_lab of the D65 white compressed by 1/(1 + Y) at Y = 1: L* of Y = 1/2 is
    // 116 · 0.5^(1/3) − 16 = 76.0693 (CIE 15:2004), a* = b* = 0.
    const double white[3] = {0.95047, 1.0, 1.08883};
    double lab[3];
    display_lab(white, lab);
    EXPECT_NEAR(lab[0], 116 * std::cbrt(0.5) - 16, 1e-9);
    EXPECT_NEAR(lab[1], 0.0, 1e-9);
    EXPECT_NEAR(lab[2], 0.0, 1e-9);
}
