// Tests of the scheme registry: every registered scheme (each row's examples) is built and checked
// by one parameterised suite, names are parsed exactly, and the README's scheme table is the
// registry's.
#include "spectral/scheme_registry.h"

#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "colour/colorimetry.h"
#include "common/error.h"

using namespace plateau;
using namespace plateau::spectral;

namespace {

struct Registered {
    const SchemeFamily* family;
    std::string spec;
};

std::vector<Registered> every_example() {
    std::vector<Registered> v;
    for (const auto& f : scheme_registry())
        for (auto e : f.examples) v.push_back({&f, std::string(e)});
    return v;
}

std::string test_name(const testing::TestParamInfo<Registered>& info) {
    std::string s;
    for (char c : info.param.spec) s += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
    return s;
}

class EveryScheme : public testing::TestWithParam<Registered> {};

}  // namespace

TEST_P(EveryScheme, ParsesToItsOwnRowAndRoundTrips) {
    const auto& [family, spec] = GetParam();
    EXPECT_EQ(find_scheme_family(spec), family) << spec;
    const auto s = make_scheme(spec, {});
    EXPECT_EQ(s->name(), spec);
    EXPECT_EQ(make_scheme(s->name(), {})->name(), spec);
    EXPECT_EQ(s->family(), family->family) << spec;
    if (family->family == Family::SpectralPath)
        EXPECT_GT(s->node_count(), 0u);
    else
        EXPECT_EQ(s->node_count(), 0u);
}

TEST_P(EveryScheme, NoFilmReflectsNothingAndPassesTheWhite) {
    // A film of zero thickness is no film (Airy: R = 0 and T = 1 at every wavelength for d = 0,
    // Born & Wolf §7.6.1), so T integrates to the white. Rows marked exact_white scale their
    // weights so that they give it exactly; the plain rule gives its own estimate of the white
    // (within 1 %); stochastic draws are unbiased, so their mean over many draws is checked.
    const auto& [family, spec] = GetParam();
    SchemeOptions o;
    o.illuminant = colour::Illuminant::A();
    const auto s = make_scheme(spec, o);
    const colour::XYZ white = colour::Colorimeter(o.observer, o.illuminant).white();
    // The incoherent limit is the thick-film colour whatever d is (its R is the phase average
    // 2r²/(1+r²)), so "no film" is not a film it describes.
    if (s->film(0.0, 0.7).R == s->film(1234.5, 0.7).R) GTEST_SKIP() << spec << " does not depend on thickness";
    const bool stochastic =
        s->family() == Family::SpectralPath && static_cast<const SpectralPathScheme&>(*s).stochastic();
    colour::XYZ t(0, 0, 0);
    const int draws = stochastic ? 401 : 1;
    for (int k = 0; k < draws; ++k) {
        const auto c = s->film(0.0, 0.3 + 0.7 * k / draws);
        EXPECT_NEAR(c.R.y, 0, 1e-12) << spec;
        t += c.T / draws;
    }
    const double tol = family->exact_white ? 1e-9 : stochastic ? 0.1 : 1e-2;
    EXPECT_NEAR(t.x, white.x, tol * white.x) << spec;
    EXPECT_NEAR(t.y, white.y, tol * white.y) << spec;
    EXPECT_NEAR(t.z, white.z, tol * white.z) << spec;
}

TEST_P(EveryScheme, ColoursOfRealFilmsAreFiniteAndConserveEnergy) {
    // A lossless film reflects or transmits every photon: R + T = 1 at each wavelength (Born &
    // Wolf §7.6.1). A deterministic spectral-path scheme is linear in the spectrum, so its R + T
    // is exactly what it makes of R ≡ 1, the T of no film; with non-negative weights R.y lies in
    // [0, that white's Y]. Every scheme gives finite colours.
    const auto& spec = GetParam().spec;
    const auto s = make_scheme(spec, {});
    const bool exact_path =
        s->family() == Family::SpectralPath && !static_cast<const SpectralPathScheme&>(*s).stochastic();
    for (double d : {35.0, 280.0, 1234.5, 6000.0})
        for (double ci : {1.0, 0.5, 0.05}) {
            const auto c = s->film(d, ci);
            for (int k = 0; k < 3; ++k)
                EXPECT_TRUE(std::isfinite(c.R[k]) && std::isfinite(c.T[k])) << spec << " " << d << " " << ci;
            if (!exact_path) continue;
            const colour::XYZ white = s->film(0.0, ci).T;
            EXPECT_NEAR((c.R + c.T - white).length(), 0, 1e-12) << spec << " " << d << " " << ci;
            EXPECT_GE(c.R.y, -1e-12) << spec << " " << d;
            EXPECT_LE(c.R.y, white.y + 1e-12) << spec << " " << d;
        }
}

INSTANTIATE_TEST_SUITE_P(Registry, EveryScheme, testing::ValuesIn(every_example()), test_name);

TEST(SchemeRegistry, EveryRowHasADistinctPatternAndAFactory) {
    std::vector<std::string> seen;
    for (const auto& f : scheme_registry()) {
        EXPECT_NE(f.make, nullptr) << f.pattern;
        EXPECT_FALSE(f.examples.empty()) << f.pattern;
        EXPECT_FALSE(f.description.empty()) << f.pattern;
        EXPECT_TRUE(std::string(f.pattern).starts_with(std::string(f.stem))) << f.pattern;
        for (const auto& s : seen) EXPECT_NE(s, f.pattern);
        seen.emplace_back(f.pattern);
    }
    EXPECT_GE(seen.size(), 15u);
}

TEST(SchemeRegistry, NamesThatExistedBeforeTheRegistryStillWork) {
    // Every spec form users and scene files have written (README, docs, presets).
    for (const char* spec : {"full",
                             "uniform16",
                             "uniform41",
                             "uniform81",
                             "uniform401",
                             "rgb1",
                             "rgb2",
                             "rgb2:650,610,550,510,470,430",
                             "rgb1:630,530,450",
                             "rgbK:1",
                             "rgbK:64",
                             "wavenumber2",
                             "wavenumber64",
                             "gauss1",
                             "gauss1024",
                             "hero1",
                             "hero401",
                             "hero4:256",
                             "incoherent",
                             "fourier",
                             "fourier-table",
                             "lut",
                             "lut:4,65,24000",
                             "adaptive:0.5",
                             "adaptive:50",
                             "designed:d1um",
                             "designed:d2um",
                             "designed:d5um"})
        EXPECT_NO_THROW(make_scheme(spec, {})) << spec;
}

TEST(SchemeRegistry, NearMissNamesAreRefusedWithOneClearError) {
    // Exact parsing: a name is a row's stem, or an N-family's stem followed by digits only. No
    // prefix is swallowed ("gaussian8" is not gauss8, "heroic" is not heroN) and each refusal is
    // one line naming the option and the spec.
    const std::vector<std::string> near_misses = {
        "gaussian8", "gauss8x",        "gauss 8",      "gauss-8",     "hero4x",     "heroic",   "hero4:",
        "hero:4",    "uniform",        "uniformx",     "uniform41:2", "uniform4.5", "Full",     "fullx",
        "full:1",    "rgb3",           "rgbK",         "rgbK:",       "rgb2:",      "lut:",     "luts",
        "fourier2",  "fourier-tables", "incoherent:1", "adaptive",    "adaptive1",  "designed", "designed:",
        "plain",     "plain41:1",      "wavenumber",   "wave32",      "gauss",      "",         "full,",
    };
    for (const auto& bad : near_misses) {
        try {
            make_scheme(bad, {}, "--schemes");
            ADD_FAILURE() << "accepted '" << bad << "'";
        } catch (const Error& e) {
            const std::string m = e.what();
            EXPECT_EQ(m.find('\n'), std::string::npos) << m;
            EXPECT_TRUE(m.starts_with("--schemes")) << m;
            EXPECT_NE(m.find("'" + bad + "'"), std::string::npos) << m;
        }
    }
}

TEST(SchemeRegistry, UnknownNamesSuggestTheNearestFamily) {
    const auto message = [](const char* spec) {
        try {
            make_scheme(spec, {}, "render.scheme");
        } catch (const Error& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    EXPECT_NE(message("gausian8").find("did you mean gaussN?"), std::string::npos) << message("gausian8");
    EXPECT_NE(message("heroic").find("did you mean heroN[:SPP]?"), std::string::npos) << message("heroic");
    EXPECT_NE(message("fourier-tabel").find("did you mean fourier-table?"), std::string::npos);
    EXPECT_NE(message("uniform").find("expected uniformN (N = 2..4001)"), std::string::npos) << message("uniform");
    EXPECT_NE(message("rgbK").find("expected rgbK:K (K = 1..64)"), std::string::npos) << message("rgbK");
    EXPECT_NE(message("full:1").find("full takes no parameters"), std::string::npos) << message("full:1");
    EXPECT_EQ(message("zzzzzzzzzz").find("did you mean"), std::string::npos) << message("zzzzzzzzzz");
}

TEST(SchemeRegistry, ReadmeSchemeTableIsTheRegistry) {
    // The README's table between the markers is scheme_table_markdown(); regenerate it with
    // `plateau schemes --markdown` when a row changes.
    std::ifstream in(PLATEAU_SOURCE_DIR "/README.md");
    ASSERT_TRUE(in) << PLATEAU_SOURCE_DIR "/README.md";
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string readme = ss.str();
    const std::string begin = "<!-- schemes:begin -->\n", end = "<!-- schemes:end -->";
    const auto a = readme.find(begin), b = readme.find(end);
    ASSERT_NE(a, std::string::npos);
    ASSERT_NE(b, std::string::npos);
    EXPECT_EQ(readme.substr(a + begin.size(), b - a - begin.size()), scheme_table_markdown());
}
