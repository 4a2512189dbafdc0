// Tests of core/optics/film_model.h: the optical path and the Airy terms against the textbook
// forms they are derived from (Born & Wolf, Principles of Optics, 7th ed., §1.5.2 and §7.6.1).
#include "optics/film_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "optics/thin_film.h"

using namespace plateau::optics;

namespace {
double cosd(double deg) { return std::cos(deg * std::numbers::pi / 180.0); }
}  // namespace

TEST(FilmModel, OpticalPathIsTwiceNTimesCosThetaT) {
    // Snell: sin θt = sin θi / n; the round trip through a film of thickness d is 2 n d cos θt.
    for (double n : {1.0, 1.0001, 4.0 / 3.0, 1.5, 2.4})
        for (double a : {0.0, 20.0, 45.0, 70.0, 89.0, 90.0}) {
            // Snell's law evaluated naively, in long double so that the cancellation in
            // 1 − sin²θt at grazing incidence stays below double rounding.
            const long double ci = cosd(a), si2 = 1.0L - ci * ci, nl = n;
            const double want = double(2.0L * nl * std::sqrt(1.0L - si2 / (nl * nl)));
            EXPECT_NEAR(optical_path_per_nm(cosd(a), n), want, 1e-14 * want + 1e-15) << n << " " << a;
            const DD dd = optical_path_per_nm_dd(cosd(a), n);
            EXPECT_NEAR(dd.hi + dd.lo, optical_path_per_nm(cosd(a), n), 4e-16 * want + 1e-16);
        }
}

TEST(FilmModel, AiryTermsGiveTheBornAndWolfTransmittance) {
    // Per polarisation T = (1 − r²)² / ((1 − r²)² + 4 r² sin²(φ/2)) (Born & Wolf §7.6.1) with the
    // Fresnel amplitudes r_s, r_p (§1.5.2); the stable form is T = A / (A + B sin²(φ/2)).
    for (double n : {1.2, 4.0 / 3.0, 1.7})
        for (double a : {0.0, 30.0, 53.0, 75.0, 88.0})
            for (double s2 : {0.0, 0.3, 1.0}) {
                const double ci = cosd(a);
                const auto t = airy_terms<double>(ci * ci, (n - 1) * (n + 1), n * n);
                const auto r = fresnel_amplitudes(ci, n);
                const auto born_wolf = [&](double rr) {
                    const double q = (1 - rr * rr) * (1 - rr * rr);
                    return q / (q + 4 * rr * rr * s2);
                };
                EXPECT_NEAR(t.A / (t.A + t.Bs * s2), born_wolf(r.r_s), 1e-13) << n << " " << a << " " << s2;
                EXPECT_NEAR(t.A / (t.A + t.Bp * s2), born_wolf(r.r_p), 1e-13) << n << " " << a << " " << s2;
            }
}

TEST(FilmModel, KindFollowsTheIndexModelAndTablesUseTheIndexAt550nm) {
    EXPECT_EQ(FilmModel(IorModel::constant(1.33)).kind(), FilmModel::Kind::ConstantIndex);
    EXPECT_EQ(FilmModel(IorModel::water()).kind(), FilmModel::Kind::DispersiveIndex);
    EXPECT_EQ(FilmModel(IorModel::cauchy(1.3, 3000)).kind(), FilmModel::Kind::DispersiveIndex);
    EXPECT_EQ(FilmModel(IorModel::constant(1.33)).table_index(), 1.33);
    const FilmModel water(IorModel::water());
    EXPECT_EQ(water.table_index(), water.index(550.0));
    EXPECT_EQ(water.index(550.0), water_ior_Daimon2007(550.0));
}
