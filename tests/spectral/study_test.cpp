#include "spectral/study.h"

#include <gtest/gtest.h>

#include <sstream>

#include "common/error.h"

using namespace plateau;
using namespace plateau::spectral;

namespace {
StudyConfig small_config() {
    StudyConfig c;
    c.schemes = {"full", "rgb2", "fourier-table"};
    for (double d = 0; d <= 2500; d += 25) c.thicknesses_nm.push_back(d);
    c.angles_deg = {0, 45};
    c.timing_repeats = 1;
    return c;
}
}  // namespace

TEST(Study, FullHasNoErrorAndRgb2Has) {
    const auto r = run_sampling_study(small_config());
    ASSERT_EQ(r.schemes.size(), 3u);
    EXPECT_EQ(r.schemes[0].dE00_R.all.max, 0.0);
    EXPECT_GT(r.schemes[1].dE00_R.all.max, 5.0);
    EXPECT_LT(r.schemes[2].dE00_R.all.max, 0.01);
    EXPECT_EQ(r.schemes[1].points.size(), 101u * 2);
    EXPECT_EQ(r.schemes[1].dE00_R.bands.count("0-300"), 1u);
    EXPECT_EQ(r.schemes[1].dE00_R.angles.count(45.0), 1u);
    EXPECT_GT(r.schemes[1].time_ns_per_evaluation, 0.0);
    EXPECT_EQ(r.schemes[1].node_count, 6u);
}

TEST(Study, Rgb2ExceedsHalfAUnitEarly) {
    // Independent claim: at normal incidence, n = 1.33, D65, rgb2 exceeds ΔE00 0.5
    // against full near 14 nm. Checked loosely (10–25 nm) so the study reproduces, not tunes.
    StudyConfig c;
    c.schemes = {"rgb2"};
    for (double d = 0; d <= 100; d += 1) c.thicknesses_nm.push_back(d);
    c.angles_deg = {0};
    c.timing_repeats = 1;
    const auto r = run_sampling_study(c);
    const double first = r.schemes[0].thresholds.at(0.0).first_above_nm.at(0.5);
    EXPECT_GE(first, 10.0);
    EXPECT_LE(first, 25.0);
}

TEST(Study, StackOfOneEqualsSingleFilm) {
    auto c = small_config();
    const auto a = run_sampling_study(c);
    c.polarisation = Polarisation::Tracked;
    const auto b = run_sampling_study(c);
    // One film: tracked and averaged coincide (the average of s and p is taken either way).
    for (size_t i = 0; i < a.schemes[1].points.size(); ++i)
        EXPECT_NEAR(a.schemes[1].points[i].R.y, b.schemes[1].points[i].R.y, 1e-12);
    EXPECT_NEAR(a.polarisation_difference.all.max, 0.0, 1e-9);
}

TEST(Study, StacksShowCompositingAndPolarisationDifferences) {
    auto c = small_config();
    c.stack = 4;
    c.angles_deg = {60};
    const auto r = run_sampling_study(c);
    // Per-film schemes composite in RGB: even the exact fourier-table now differs from full.
    EXPECT_GT(r.schemes[2].dE00_R.all.max, 0.01);
    // At 60° s and p differ: tracking them through 4 films changes the colour.
    EXPECT_GT(r.polarisation_difference.all.max, 0.01);
    EXPECT_EQ(r.schemes[0].dE00_R.all.max, 0.0);
}

TEST(Study, CsvAndJsonHaveTheDocumentedFields) {
    const auto r = run_sampling_study(small_config());
    const std::string csv = study_csv(r);
    EXPECT_EQ(csv.substr(0, csv.find('\n')),
              "scheme,family,thickness_nm,angle_deg,X_R,Y_R,Z_R,X_T,Y_T,Z_T,dE00_R,dE00_T");
    const std::string json = study_json(r);
    for (const char* key : {"\"schemes\"", "\"time_ns_per_evaluation\"", "\"node_count\"", "\"bands\"", "\"0-300\"",
                            "\"2000-5000\"", "\"p95\"", "\"angles\"", "\"thresholds\"", "\"polarisation_difference\""})
        EXPECT_NE(json.find(key), std::string::npos) << key;
}

TEST(Study, StatsUseNearestRankPercentile) {
    std::vector<double> v, d;
    for (int i = 1; i <= 100; ++i) {
        v.push_back(i);
        d.push_back(i);
    }
    const auto s = delta_e_stats(v, d);
    EXPECT_EQ(s.p95, 95.0);
    EXPECT_EQ(s.max, 100.0);
    EXPECT_EQ(s.mean, 50.5);
    EXPECT_THROW(parse_polarisation("both"), Error);
}

TEST(Study, IndependentClaimsAtNormalIncidenceReproduce) {
    // Independent expectations at normal incidence (docs/design.md §1), n = 1.33, D65: uniform 10 nm
    // sampling aliases into false colours from ≈3.5 µm and 5 nm from ≈10.6 µm; the true colour
    // washes out to the incoherent grey from ≈2.4 µm; rgb2 reaches ≈25 below 5 µm. Measured
    // here with one criterion for all (ΔE00 ≥ 0.5, the level of the rgb2 claim) and checked
    // within ±15 % windows, so the study reproduces rather than being tuned to them.
    StudyConfig c;
    c.schemes = {"rgb2", "uniform41", "uniform81", "incoherent", "plain41"};
    for (double d = 0; d <= 12000; d += 2) c.thicknesses_nm.push_back(d);
    c.angles_deg = {0};
    c.timing_repeats = 1;
    const auto r = run_sampling_study(c);
    const auto first = [&](int i) { return r.schemes[i].thresholds.at(0.0).first_above_nm.at(0.5); };
    const auto last = [&](int i) { return r.schemes[i].thresholds.at(0.0).last_above_nm.at(0.5); };
    double rgb2_max = 0;
    for (const auto& p : r.schemes[0].points)
        if (p.thickness_nm < 5000) rgb2_max = std::max(rgb2_max, p.dE00_R);
    EXPECT_NEAR(rgb2_max, 25.0, 25.0 * 0.15);
    EXPECT_NEAR(first(1), 3500.0, 3500.0 * 0.15);
    EXPECT_NEAR(first(2), 10600.0, 10600.0 * 0.15);
    EXPECT_NEAR(last(3), 2400.0, 2400.0 * 0.15);
    // The plain 10 nm rule (plainN, not scaled to the white) aliases from the same ≈3.5 µm.
    EXPECT_NEAR(first(4), 3500.0, 3500.0 * 0.15);
}

TEST(Study, PlainAndWhiteScaledTenNanometreRulesAliasWhereMeasured) {
    // Regression values (this program's own measurement, docs/schemes.md "The independent
    // claims": study sampling --schemes uniform41,plain41 --thickness 0:20000:1 --angles 0): at
    // normal incidence, n = 1.33, D65, the plain 10 nm rule first reaches ΔE00 0.5 at 3463 nm,
    // the white-scaled uniform41 at 3627 nm. Both lie below 0.5 everywhere under 3400 nm (the
    // independent-claims test above covers 0–12 µm), so the window starts there.
    StudyConfig c;
    c.schemes = {"plain41", "uniform41"};
    for (double d = 3400; d <= 3700; d += 1) c.thicknesses_nm.push_back(d);
    c.angles_deg = {0};
    c.timing_repeats = 1;
    c.measure_time = false;
    const auto r = run_sampling_study(c);
    EXPECT_EQ(r.schemes[0].thresholds.at(0.0).first_above_nm.at(0.5), 3463.0);
    EXPECT_EQ(r.schemes[1].thresholds.at(0.0).first_above_nm.at(0.5), 3627.0);
}
