// Thickness field: determinism, per-film seeds, horizontal bands, gravity, bounds, parsing.
#include "thickness/thickness_field.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "common/error.h"
#include "support/error_of.h"

using namespace plateau;
using namespace plateau::thickness;

namespace {

Vec3 random_point(std::mt19937_64& rng, double r = 1) {
    std::uniform_real_distribution<double> u(-r, r);
    return {u(rng), u(rng), u(rng)};
}

/// Mean |finite difference| of the noise along a direction (h = 1e-3 bubble half-heights).
double mean_slope(const ThicknessField& f, const Vec3& dir, int film = 0) {
    std::mt19937_64 rng(5);
    const BubbleFrame frame;
    double s = 0;
    const int n = 4000;
    for (int i = 0; i < n; ++i) {
        const Vec3 p = random_point(rng);
        s += std::abs(f.noise(film, p + 1e-3 * dir, frame) - f.noise(film, p, frame)) / 1e-3;
    }
    return s / n;
}

using plateau::test::error_of;

}  // namespace

TEST(ThicknessField, IsDeterministicForASeed) {
    ThicknessParams p;
    p.seed = 42;
    const ThicknessField a(p), b(p);
    std::mt19937_64 rng(1);
    const BubbleFrame frame{{0.1, 0.2, 0.3}, 0.8};
    for (int i = 0; i < 1000; ++i) {
        const Vec3 x = random_point(rng);
        const int film = i % 17;
        EXPECT_EQ(a.thickness_nm(film, x, frame), b.thickness_nm(film, x, frame));  // bit-identical
    }
    EXPECT_EQ(a.thickness_nm(3, {0.3, 0.1, -0.2}, frame), a.thickness_nm(3, {0.3, 0.1, -0.2}, frame));
}

TEST(ThicknessField, SeedsAndFilmsGiveDifferentFields) {
    ThicknessParams p;
    const ThicknessField a(p);
    p.seed = 2;
    const ThicknessField b(p);
    std::mt19937_64 rng(2);
    const BubbleFrame frame;
    int differ_seed = 0, differ_film = 0;
    double corr = 0, na = 0, nb = 0;
    for (int i = 0; i < 2000; ++i) {
        const Vec3 x = random_point(rng);
        differ_seed += a.thickness_nm(0, x, frame) != b.thickness_nm(0, x, frame);
        differ_film += a.thickness_nm(0, x, frame) != a.thickness_nm(1, x, frame);
        const double u = a.noise(0, x, frame), v = a.noise(1, x, frame);
        corr += u * v;
        na += u * u;
        nb += v * v;
    }
    EXPECT_GT(differ_seed, 1990);
    EXPECT_GT(differ_film, 1990);
    EXPECT_LT(std::abs(corr / std::sqrt(na * nb)), 0.15);  // films' noises are uncorrelated
}

// Bands run horizontally: the noise varies `anisotropy` times faster along up than across it.
TEST(ThicknessField, AnisotropyMakesHorizontalBands) {
    ThicknessParams p;
    p.anisotropy = 6;
    p.warp = 0;
    const ThicknessField f(p);
    const double vertical = mean_slope(f, {0, 1, 0});
    const double horizontal = 0.5 * (mean_slope(f, {1, 0, 0}) + mean_slope(f, {0, 0, 1}));
    EXPECT_NEAR(vertical / horizontal, 6.0, 1.5);
    // With warping the bands wobble but stay horizontal.
    p.warp = 0.5;
    const ThicknessField w(p);
    EXPECT_GT(mean_slope(w, {0, 1, 0}) / mean_slope(w, {1, 0, 0}), 3.0);
    // Isotropic noise has no preferred direction.
    p.anisotropy = 1;
    p.warp = 0;
    const ThicknessField iso(p);
    EXPECT_NEAR(mean_slope(iso, {0, 1, 0}) / mean_slope(iso, {1, 0, 0}), 1.0, 0.2);
    // `up` chooses the band direction.
    p.anisotropy = 6;
    p.up = {0, 0, 1};
    const ThicknessField z(p);
    EXPECT_GT(mean_slope(z, {0, 0, 1}) / mean_slope(z, {0, 1, 0}), 4.0);
}

// Films drain under gravity: thicker at the bottom of each bubble (docs/design.md §5).
TEST(ThicknessField, GravityMakesBubblesThickerAtTheBottom) {
    ThicknessParams p;  // top 250, base 500, bottom 900
    const ThicknessField f(p);
    EXPECT_DOUBLE_EQ(f.gravity_nm(1), 250);
    EXPECT_DOUBLE_EQ(f.gravity_nm(0), 500);
    EXPECT_DOUBLE_EQ(f.gravity_nm(-1), 900);
    EXPECT_DOUBLE_EQ(f.gravity_nm(-5), 900);  // clamped
    const BubbleFrame frame{{2, 3, 4}, 0.5};
    std::mt19937_64 rng(3);
    double top = 0, bottom = 0;
    for (int i = 0; i < 500; ++i) {
        const Vec3 h = random_point(rng, 0.3);
        top += f.thickness_nm(1, frame.centre + Vec3(h.x, 0.5, h.z), frame);
        bottom += f.thickness_nm(1, frame.centre + Vec3(h.x, -0.5, h.z), frame);
    }
    EXPECT_NEAR(top / 500, 250, 40);
    EXPECT_NEAR(bottom / 500, 900, 40);
    // The frame of a bubble from its box: centre and half extent along up.
    const BubbleFrame b = bubble_frame(Imath::Box3d({0, 1, 2}, {2, 5, 3}), {0, 1, 0});
    EXPECT_EQ(b.centre, Vec3(1, 3, 2.5));
    EXPECT_DOUBLE_EQ(b.half_height, 2);
}

TEST(ThicknessField, StaysWithinItsBoundsAndNeverBelowZero) {
    ThicknessParams p;
    p.amplitude_nm = 700;  // larger than the top thickness: clamps at 0
    const ThicknessField f(p);
    EXPECT_EQ(f.min_nm(), 0);
    EXPECT_DOUBLE_EQ(f.max_nm(), 900 + 700);
    std::mt19937_64 rng(4);
    const BubbleFrame frame;
    int zeros = 0;
    double lo = 1e9, hi = -1e9;
    for (int i = 0; i < 20000; ++i) {
        const double t = f.thickness_nm(i % 5, random_point(rng, 1.2), frame);
        ASSERT_GE(t, 0);
        ASSERT_LE(t, f.max_nm());
        zeros += t == 0;
        lo = std::min(lo, t);
        hi = std::max(hi, t);
        const double n = f.noise(i % 5, random_point(rng), frame);
        ASSERT_GE(n, -1);
        ASSERT_LE(n, 1);
    }
    EXPECT_GT(zeros, 0);
    EXPECT_GT(hi, 1000);
    // Without noise the field is exactly the profile; with top = base = bottom, constant.
    p = {};
    p.amplitude_nm = 0;
    p.top_nm = p.base_nm = p.bottom_nm = 321;
    const ThicknessField c(p);
    EXPECT_EQ(c.thickness_nm(7, {0.3, -0.7, 0.1}, frame), 321);
    EXPECT_EQ(c.min_nm(), 321);
    EXPECT_EQ(c.max_nm(), 321);
}

TEST(ThicknessField, ParsesKeyValueTextAndRoundTrips) {
    const ThicknessParams p =
        parse_thickness_params("base_nm=400, amplitude_nm=150,octaves=3,seed=9,up=-z,relative=0", "--thickness-field");
    EXPECT_EQ(p.base_nm, 400);
    EXPECT_EQ(p.amplitude_nm, 150);
    EXPECT_EQ(p.octaves, 3);
    EXPECT_EQ(p.seed, 9u);
    EXPECT_EQ(p.up, Vec3(0, 0, -1));
    EXPECT_FALSE(p.relative);
    EXPECT_EQ(p.top_nm, ThicknessParams{}.top_nm);  // untouched keys keep their defaults
    const ThicknessParams q = parse_thickness_params(format_thickness_params(p), "x");
    EXPECT_EQ(format_thickness_params(q), format_thickness_params(p));
    EXPECT_EQ(parse_thickness_params("up=1:1:0", "x").up, Vec3(1, 1, 0));
}

TEST(ThicknessField, BadTextNamesTheKey) {
    EXPECT_EQ(error_of([] { parse_thickness_params("bse_nm=3", "--thickness-field"); }),
              "--thickness-field: unknown key 'bse_nm' (keys: base_nm, amplitude_nm, top_nm, bottom_nm, anisotropy, "
              "octaves, lacunarity, gain, warp, frequency, relative, seed, up, model, time_s, initial, initial_nm, "
              "viscosity_mPa_s, density_kg_m3, gravity_m_s2, slip_nm, floor_nm, evaporation_nm_s, drip_nm, unit_m, "
              "mesh_resolution, order, cfl, step_s)");
    EXPECT_EQ(error_of([] { parse_thickness_params("base_nm", "--thickness-field"); }),
              "--thickness-field: 'base_nm': expected key=value (keys: base_nm, amplitude_nm, ...)");
    EXPECT_EQ(error_of([] { parse_thickness_params("base_nm=abc", "--thickness-field"); }),
              "--thickness-field: base_nm: 'abc': not a number");
    EXPECT_EQ(error_of([] { parse_thickness_params("gain=2", "--thickness-field"); }),
              "--thickness-field: gain=2: must be in [0, 1]");
    EXPECT_EQ(error_of([] { parse_thickness_params("base_nm=1,base_nm=2", "--thickness-field"); }),
              "--thickness-field: base_nm=2: key given twice");
    EXPECT_EQ(error_of([] { parse_thickness_params("octaves=40", "--thickness-field"); }),
              "--thickness-field: octaves: '40': must be in [1, 16]");
    EXPECT_THROW(parse_thickness_params("up=0:0:0", "x"), Error);
    EXPECT_THROW(parse_thickness_params("up=w", "x"), Error);
    EXPECT_THROW(parse_thickness_params("relative=maybe", "x"), Error);
    EXPECT_THROW(parse_thickness_params("base_nm=-1", "x"), Error);
    ThicknessParams bad;
    bad.frequency = 0;
    EXPECT_THROW(ThicknessField{bad}, Error);
}
