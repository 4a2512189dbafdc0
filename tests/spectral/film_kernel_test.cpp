#include "spectral/film_kernel.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "optics/thin_film.h"

using namespace plateau;
using namespace plateau::spectral;

namespace {
std::vector<double> nodes_1nm() {
    std::vector<double> l;
    for (int i = 380; i <= 780; ++i) l.push_back(i);
    return l;
}
std::vector<double> wavenumber_nodes(int n) {
    std::vector<double> l;
    for (int i = n - 1; i >= 0; --i) l.push_back(1.0 / (1.0 / 780 + (1.0 / 380 - 1.0 / 780) * i / (n - 1)));
    return l;
}
}  // namespace

TEST(FilmKernel, SinPolynomialMatchesLibm) {
    for (double f = -0.5; f <= 0.5; f += 1.0 / 1024) {
        const double s = std::sin(std::numbers::pi * f);
        EXPECT_NEAR(sin2_pi_poly(f), s * s, 1e-15);
        EXPECT_NEAR(sin2_pi_poly(static_cast<float>(f)), s * s, 5e-7);
    }
}

TEST(FilmKernel, DoubleMatchesTheScalarAiryFormula) {
    // The kernel is the stable Airy form of optics/thin_film.h evaluated per node.
    const auto l = nodes_1nm();
    const FilmNodes nodes = FilmNodes::make(l, optics::IorModel::constant(1.33));
    std::vector<double> rs(l.size()), rp(l.size()), ts(l.size()), tp(l.size());
    for (double d : {0.0, 1.0, 137.0, 2500.0, 1e5, 1e6})
        for (double ci : {1.0, 0.8, 0.3, 1e-3}) {
            film_kernel_sp<double>(nodes, d, ci, {rs.data(), rp.data(), ts.data(), tp.data()});
            for (size_t k = 0; k < l.size(); ++k) {
                const auto e = optics::thin_film(d, ci, 1.33, l[k]);
                ASSERT_NEAR(rs[k], e.Rs, 2e-15) << d << " " << ci << " " << l[k];
                ASSERT_NEAR(rp[k], e.Rp, 2e-15);
                ASSERT_NEAR(ts[k], e.Ts, 2e-15);
                ASSERT_NEAR(tp[k], e.Tp, 2e-15);
            }
        }
}

TEST(FilmKernel, FloatIsWithinFloatPrecisionOfDoubleForThickFilms) {
    // The phase is carried in double even in float: a 10 µm film still agrees to ~1e-6.
    const auto l = nodes_1nm();
    const FilmNodes nodes = FilmNodes::make(l, optics::IorModel::constant(1.33));
    std::vector<float> r(l.size()), t(l.size());
    std::vector<double> rd(l.size()), td(l.size());
    for (double d : {300.0, 1e4, 1e5}) {
        film_kernel<float>(nodes, d, 0.75f, r.data(), t.data());
        film_kernel<double>(nodes, d, static_cast<double>(0.75f), rd.data(), td.data());
        for (size_t k = 0; k < l.size(); ++k) {
            EXPECT_NEAR(r[k], rd[k], 2e-6) << d;
            EXPECT_NEAR(t[k], td[k], 2e-6) << d;
        }
    }
}

TEST(FilmKernel, CosineRecurrenceAgreesWithDirectEvaluation) {
    const auto l = wavenumber_nodes(401);
    const FilmNodes nodes = FilmNodes::make(l, optics::IorModel::constant(1.33));
    ASSERT_TRUE(nodes.even_wavenumber);
    std::vector<double> a(l.size()), b(l.size()), c(l.size()), d2(l.size());
    KernelSettings rec, direct;
    direct.recurrence = false;
    for (double d : {0.0, 250.0, 5000.0, 1e5})
        for (double ci : {1.0, 0.5, 0.02}) {
            film_kernel<double>(nodes, d, ci, a.data(), b.data(), rec);
            film_kernel<double>(nodes, d, ci, c.data(), d2.data(), direct);
            // The recurrence evaluates at σ₀ + kΔσ, the direct path at 1/λ_k (equal to ~4e-16
            // relative), so thick films differ by that phase shift only.
            const double tol = d > 1e4 ? 1e-9 : 1e-12;
            for (size_t k = 0; k < l.size(); ++k) {
                ASSERT_NEAR(a[k], c[k], tol) << d << " " << ci << " node " << k;
                ASSERT_NEAR(b[k], d2[k], tol);
            }
        }
}

TEST(FilmKernel, DispersiveIndexUsesEachNodesIndex) {
    const auto l = nodes_1nm();
    const auto ior = optics::IorModel::water();
    const FilmNodes nodes = FilmNodes::make(l, ior);
    EXPECT_FALSE(nodes.constant_ior());
    std::vector<double> rs(l.size()), rp(l.size()), ts(l.size()), tp(l.size());
    film_kernel_sp<double>(nodes, 777.0, 0.6, {rs.data(), rp.data(), ts.data(), tp.data()});
    for (size_t k = 0; k < l.size(); k += 20) {
        const auto e = optics::thin_film(777.0, 0.6, ior(l[k]), l[k]);
        EXPECT_NEAR(rs[k], e.Rs, 2e-15);
        EXPECT_NEAR(tp[k], e.Tp, 2e-15);
    }
}

TEST(FilmKernel, LimitsHoldExactly) {
    // docs/design.md §1: d = 0 ⇒ R = 0; R + T = 1; normal incidence ⇒ Rs = Rp; Brewster ⇒ Rp = 0;
    // exactly grazing ⇒ R = 1 for any film.
    const auto l = nodes_1nm();
    const FilmNodes nodes = FilmNodes::make(l, optics::IorModel::constant(1.33));
    std::vector<double> rs(l.size()), rp(l.size()), ts(l.size()), tp(l.size());
    const FilmRTArrays<double> o{rs.data(), rp.data(), ts.data(), tp.data()};
    film_kernel_sp<double>(nodes, 0.0, 0.7, o);
    for (size_t k = 0; k < l.size(); ++k) {
        EXPECT_EQ(rs[k], 0.0);
        EXPECT_EQ(ts[k], 1.0);
    }
    film_kernel_sp<double>(nodes, 333.0, 1.0, o);
    for (size_t k = 0; k < l.size(); ++k) {
        EXPECT_EQ(rs[k], rp[k]);
        EXPECT_NEAR(rs[k] + ts[k], 1.0, 1e-15);
    }
    film_kernel_sp<double>(nodes, 333.0, std::cos(optics::brewster_angle_rad(1.33)), o);
    for (size_t k = 0; k < l.size(); ++k) EXPECT_NEAR(rp[k], 0.0, 1e-15);
    film_kernel_sp<double>(nodes, 1e-310, 0.0, o);
    for (size_t k = 0; k < l.size(); ++k) EXPECT_EQ(rs[k], 1.0);
}

TEST(FilmKernel, IncoherentThresholdGivesThePhaseAverage) {
    const auto l = nodes_1nm();
    const FilmNodes nodes = FilmNodes::make(l, optics::IorModel::constant(1.33));
    std::vector<double> r(l.size()), t(l.size());
    KernelSettings st;
    st.incoherent_above_nm = 1000;
    film_kernel<double>(nodes, 2000.0, 0.5, r.data(), t.data(), st);
    const auto inc = optics::thin_film_incoherent(0.5, 1.33);
    for (size_t k = 0; k < l.size(); ++k) EXPECT_NEAR(r[k], inc.R(), 1e-15);
}

TEST(FilmKernel, GatherSelectsNodes) {
    const auto l = nodes_1nm();
    const FilmNodes nodes = FilmNodes::make(l, optics::IorModel::water());
    FilmNodes sub;
    const std::vector<std::uint32_t> idx = {400, 0, 170};
    nodes.gather(idx, sub);
    ASSERT_EQ(sub.size(), 3u);
    EXPECT_EQ(sub.lambda_nm[0], 780.0);
    EXPECT_EQ(sub.lambda_nm[1], 380.0);
    EXPECT_EQ(sub.n[2], nodes.n[170]);
}
