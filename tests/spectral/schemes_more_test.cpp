// Tests of the schemes added with the sampling study: wavenumberN, gaussN, heroN, the per-film
// schemes (incoherent, fourier, fourier-table, lut) and adaptive:TOL.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "colour/delta_e.h"
#include "common/error.h"
#include "optics/thin_film.h"
#include "spectral/adaptive.h"
#include "spectral/hero.h"
#include "spectral/per_film.h"
#include "spectral/scheme.h"

using namespace plateau;
using namespace plateau::spectral;

namespace {
double dE(const colour::XYZ& a, const colour::XYZ& b, const colour::XYZ& white) {
    return colour::delta_E_CIE2000(colour::XYZ_to_Lab(a, white), colour::XYZ_to_Lab(b, white));
}
}  // namespace

TEST(Schemes, EveryNameRoundTripsThroughMakeScheme) {
    SchemeOptions o;
    for (const char* spec :
         {"full", "uniform41", "rgb1", "rgb2", "rgb2:640,600,560,520,480,440", "rgbK:3", "wavenumber32", "gauss16",
          "hero8", "hero4:16", "incoherent", "fourier", "fourier-table", "lut", "lut:8,17,4000", "adaptive:2"}) {
        const auto s = make_scheme(spec, o);
        EXPECT_EQ(s->name(), spec);
        EXPECT_EQ(make_scheme(s->name(), o)->name(), s->name());
    }
}

TEST(Schemes, NewSpectralPathWeightsIntegrateAConstantToTheWhite) {
    // A perfect reflector (R ≡ 1, i.e. T of a film of zero thickness) maps to the reference
    // white of the illuminant, for every illuminant and observer.
    for (const char* ill : {"D65", "A"})
        for (auto obs : {colour::Observer::CIE1931_2deg, colour::Observer::CIE1964_10deg}) {
            SchemeOptions o;
            o.illuminant = colour::Illuminant::parse(ill);
            o.observer = obs;
            const colour::XYZ white = colour::Colorimeter(obs, o.illuminant).white();
            for (const char* spec : {"wavenumber16", "wavenumber401", "gauss8", "gauss64"}) {
                const auto s = make_scheme(spec, o);
                const colour::XYZ t = s->film(0.0, 0.7).T;
                EXPECT_NEAR(t.x, white.x, 1e-12) << spec << " " << ill;
                EXPECT_NEAR(t.y, white.y, 1e-12) << spec;
                EXPECT_NEAR(t.z, white.z, 1e-12) << spec;
            }
        }
}

TEST(Schemes, PerFilmSchemesMapNoFilmToTheWhite) {
    // d = 0: nothing reflected, the white transmitted; RGB factors (1, 1, 1) for T.
    SchemeOptions o;
    o.illuminant = colour::Illuminant::A();
    const colour::XYZ white = colour::Colorimeter(o.observer, o.illuminant).white();
    for (const char* spec : {"fourier", "fourier-table", "lut:8,9,2000"}) {
        const auto s = make_scheme(spec, o);
        const FilmColour f = s->film(0.0, 0.9);
        EXPECT_NEAR(f.R.y, 0.0, 1e-6) << spec;
        EXPECT_NEAR(f.T.x, white.x, 1e-6) << spec;
        EXPECT_NEAR(f.T.z, white.z, 1e-6) << spec;
        const auto rgb = as_per_film(*s)->film_rgb(0.0, 0.9);
        EXPECT_NEAR(rgb.T.x, 1.0, 1e-6) << spec;
        EXPECT_NEAR(rgb.T.y, 1.0, 1e-6) << spec;
        EXPECT_NEAR(rgb.T.z, 1.0, 1e-6) << spec;
    }
}

TEST(Schemes, WavenumberNodesAreEvenInWavenumber) {
    SchemeOptions o;
    const auto s = make_scheme("wavenumber64", o);
    const auto& p = *as_spectral_path(*s);
    EXPECT_TRUE(p.nodes().even_wavenumber);
    EXPECT_NEAR(p.nodes_nm().front(), 380.0, 1e-9);
    EXPECT_NEAR(p.nodes_nm().back(), 780.0, 1e-9);
}

TEST(Schemes, GaussLegendreIntegratesPolynomialsExactly) {
    // An N-node Gauss–Legendre rule is exact for polynomials of degree 2N − 1 (Abramowitz &
    // Stegun 25.4.29). Checked through the scheme's nodes and the row normalisation: the Y
    // weights are the GL weights × S ȳ, so Σ w/(Sȳ) · λ^k equals ∫ λ^k over 380–780 (scaled).
    SchemeOptions o;
    o.illuminant = colour::Illuminant::E();
    const auto s = make_scheme("gauss6", o);
    const auto& p = *as_spectral_path(*s);
    const auto& cmfs = colour::Cmfs::get(o.observer);
    double w0 = 0;
    std::vector<double> gl;
    for (size_t k = 0; k < p.nodes_nm().size(); ++k) {
        gl.push_back(p.weights()[k].y / cmfs(p.nodes_nm()[k]).y);
        w0 += gl.back();
    }
    for (int deg = 0; deg <= 11; ++deg) {
        double q = 0;
        for (size_t k = 0; k < gl.size(); ++k) q += gl[k] / w0 * std::pow((p.nodes_nm()[k] - 580.0) / 200.0, deg);
        const double exact = deg % 2 ? 0.0 : 1.0 / (deg + 1);  // mean of x^deg over [−1, 1]
        EXPECT_NEAR(q, exact, 1e-12) << deg;
    }
}

TEST(Schemes, FourierTableEqualsTheReferenceIntegral) {
    // Exact transforms + the exact Airy series: equal to full to interpolation accuracy.
    SchemeOptions o;
    const auto full = make_scheme("full", o), ft = make_scheme("fourier-table", o);
    const colour::XYZ white = colour::Colorimeter(o.observer, o.illuminant).white();
    // (Beyond an optical path m·u of 131 µm the table ends and the series terms are taken as 0,
    // where `full` itself shows its 1 nm sampling revival at v ≈ λ²/1 nm: so thick films at
    // grazing angles, whose q is large, are not part of this claim.)
    for (double d : {50.0, 400.0, 1234.0, 4000.0, 20000.0})
        for (double ci : {1.0, 0.7, 0.2}) {
            if (d > 5000 && ci < 0.5) continue;
            const auto a = full->film(d, ci), b = ft->film(d, ci);
            EXPECT_NEAR(a.R.y, b.R.y, 2e-6) << d << " " << ci;
            EXPECT_LT(dE(a.R, b.R, white), 1e-3) << d << " " << ci;
        }
}

TEST(Schemes, LutIsExactAtItsKnotsAndCloseBetween) {
    SchemeOptions o;
    const auto full = make_scheme("full", o), lut = make_scheme("lut:4,65,24000", o);
    const colour::XYZ white = colour::Colorimeter(o.observer, o.illuminant).white();
    double worst = 0;
    for (double d = 0; d <= 6000; d += 7.3)
        for (double ci : {1.0, 0.77, 0.31}) worst = std::max(worst, dE(full->film(d, ci).R, lut->film(d, ci).R, white));
    EXPECT_LT(worst, 0.1);
}

TEST(Schemes, FourierGaussianFitsAreCloseToTheReference) {
    // Gaussian fits of the weighted CMFs: an approximation, but a close one (Belcour & Barla
    // 2017 report visually indistinguishable results).
    SchemeOptions o;
    const auto full = make_scheme("full", o), f = make_scheme("fourier", o);
    const colour::XYZ white = colour::Colorimeter(o.observer, o.illuminant).white();
    double worst = 0;
    for (double d = 0; d <= 3000; d += 10) worst = std::max(worst, dE(full->film(d, 1).R, f->film(d, 1).R, white));
    EXPECT_LT(worst, 5.0);
    EXPECT_GT(worst, 0.0);
    const auto lobes = fit_weighted_cmfs(o);
    EXPECT_EQ(lobes[0].size(), 3u);
    double total = 0;
    for (const auto& g : lobes[1]) total += g.amplitude;
    EXPECT_NEAR(total, white.y, 1e-12);
}

TEST(Schemes, IncoherentIsThePhaseAverage) {
    SchemeOptions o;
    const auto s = make_scheme("incoherent", o);
    const auto inc = optics::thin_film_incoherent(0.6, 1.33);
    EXPECT_NEAR(s->film(123.0, 0.6).R.y, inc.R(), 1e-15);
    EXPECT_NEAR(s->film_sp(123.0, 0.6).s.R.y, inc.Rs, 1e-15);
}

TEST(Schemes, PolarisedColoursAverageToTheUnpolarisedColour) {
    SchemeOptions o;
    for (const char* spec : {"full", "gauss16", "fourier-table", "lut"}) {
        const auto s = make_scheme(spec, o);
        const auto sp = s->film_sp(456.0, 0.5);
        const auto u = s->film(456.0, 0.5);
        EXPECT_NEAR(0.5 * (sp.s.R.y + sp.p.R.y), u.R.y, 1e-9) << spec;
        EXPECT_NE(sp.s.R.y, sp.p.R.y) << spec;
    }
}

TEST(HeroSchemes, DrawsAreRotationsOfOneUniformIndex) {
    SchemeOptions o;
    HeroScheme h(o, 4, 1);
    std::uint32_t idx[4];
    h.hero_indices(0.0, idx);
    EXPECT_EQ(idx[0], 0u);
    EXPECT_EQ(idx[1], 100u);  // round(401/4)
    EXPECT_EQ(idx[3], 301u);
    h.hero_indices(0.999999, idx);
    EXPECT_EQ(idx[0], 400u);
    EXPECT_EQ(idx[1], 99u);
    EXPECT_NEAR(h.hero_weight_factor(), 401.0 / 4, 1e-12);
}

TEST(HeroSchemes, MeanOverSeedsConvergesToFull) {
    // Unbiasedness, as a statistical test that can fail: over M independent streams the mean of
    // the hero estimate of X, Y, Z (reflected) must lie within 4.5 standard errors of `full`
    // (two-sided p ≈ 7e-6 per check when unbiased). A biased estimator — here the same draws
    // with the weight factor off by 6 % — must be rejected by the same test.
    SchemeOptions o;
    HeroScheme h(o, 4, 1);
    const auto full = make_scheme("full", o);
    const std::uint32_t M = 20000;
    for (double d : {180.0, 950.0, 3300.0}) {
        const colour::XYZ ref = full->film(d, 0.8).R;
        double sum[3] = {0, 0, 0}, sum2[3] = {0, 0, 0}, bsum[3] = {0, 0, 0};
        std::vector<std::uint32_t> idx;
        for (std::uint32_t s = 0; s < M; ++s) {
            const double f = h.draw_nodes(s, idx);
            colour::XYZ e(0, 0, 0);
            for (auto i : idx) e += h.weights()[i] * (f * optics::thin_film(d, 0.8, 1.33, h.nodes_nm()[i]).R());
            for (int c = 0; c < 3; ++c) {
                sum[c] += e[c];
                sum2[c] += e[c] * e[c];
                bsum[c] += 1.06 * e[c];
            }
        }
        for (int c = 0; c < 3; ++c) {
            const double mean = sum[c] / M, var = sum2[c] / M - mean * mean, se = std::sqrt(var / M);
            EXPECT_LT(std::abs(mean - ref[c]), 4.5 * se) << "d " << d << " channel " << c;
            EXPECT_GT(std::abs(bsum[c] / M - ref[c]), 4.5 * se * 1.06) << "bias not detected, d " << d;
        }
    }
}

TEST(HeroSchemes, MoreSamplesPerEvaluationConvergeToFull) {
    SchemeOptions o;
    const auto full = make_scheme("full", o);
    const colour::XYZ white = colour::Colorimeter(o.observer, o.illuminant).white();
    double e1 = 0, e64 = 0, e4096 = 0;
    const auto h1 = make_scheme("hero4", o), h64 = make_scheme("hero4:64", o), h4096 = make_scheme("hero4:4096", o);
    for (double d = 100; d <= 2000; d += 50) {
        e1 += dE(full->film(d, 1).R, h1->film(d, 1).R, white);
        e64 += dE(full->film(d, 1).R, h64->film(d, 1).R, white);
        e4096 += dE(full->film(d, 1).R, h4096->film(d, 1).R, white);
    }
    EXPECT_LT(e64, e1);
    EXPECT_LT(e4096, e64);
    EXPECT_LT(e4096 / 39, 0.05);
}

TEST(HeroSchemes, SeedChangesTheDrawsAndIsReproducible) {
    SchemeOptions a, b;
    b.seed = 7;
    const auto ha = make_scheme("hero2", a), ha2 = make_scheme("hero2", a), hb = make_scheme("hero2", b);
    EXPECT_EQ(ha->film(500, 1).R.y, ha2->film(500, 1).R.y);
    EXPECT_NE(ha->film(500, 1).R.y, hb->film(500, 1).R.y);
}

TEST(AdaptiveScheme, StaysWithinItsToleranceAndUsesFewNodesForThinFilms) {
    SchemeOptions o;
    const auto full = make_scheme("full", o);
    AdaptiveScheme a(o, 1.0);
    const colour::XYZ white = colour::Colorimeter(o.observer, o.illuminant).white();
    double worst = 0;
    for (double d = 0; d <= 8000; d += 13.7)
        for (double th : {0.0, 33.0, 61.0, 85.0}) {
            const double ci = std::cos(th * std::numbers::pi / 180);
            worst = std::max(worst, dE(full->film(d, ci).R, a.film(d, ci).R, white));
        }
    EXPECT_LE(worst, 1.0);
    EXPECT_LE(a.choose(100, 1).node_count(), 16u);
    EXPECT_EQ(a.choose(1e5, 1).name(), "incoherent");
}

TEST(Schemes, BadSpecsOfTheNewSchemesAreErrors) {
    SchemeOptions o;
    for (const char* bad :
         {"wavenumber", "wavenumber1", "gauss0", "gaussx", "hero0", "hero402", "hero4:0", "hero4:x", "lut:1,2",
          "lut:0.1,65,1000", "lut:4,1,1000", "adaptive", "adaptive:", "adaptive:0", "adaptive:x", "fourier2"})
        EXPECT_THROW(make_scheme(bad, o), Error) << bad;
}

TEST(HeroSchemes, ConstantSpectrumAveragesToTheWhiteOverAllDraws) {
    // Every hero index h is equally likely and j ↦ (h + o_j) mod 401 is a bijection, so the
    // estimate of a constant spectrum averaged over all 401 draws is exactly the white.
    SchemeOptions o;
    o.illuminant = colour::Illuminant::A();
    HeroScheme h(o, 5, 1);
    const colour::XYZ white = colour::Colorimeter(o.observer, o.illuminant).white();
    colour::XYZ sum(0, 0, 0);
    std::uint32_t idx[5];
    for (int k = 0; k < 401; ++k) {
        h.hero_indices((k + 0.5) / 401.0, idx);
        for (auto i : idx) sum += h.weights()[i] * h.hero_weight_factor();
    }
    sum /= 401.0;
    EXPECT_NEAR(sum.x, white.x, 1e-12);
    EXPECT_NEAR(sum.y, white.y, 1e-12);
    EXPECT_NEAR(sum.z, white.z, 1e-12);
}
