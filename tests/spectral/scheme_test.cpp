#include "spectral/scheme.h"

#include <gtest/gtest.h>

#include "colour/delta_e.h"
#include "common/error.h"
#include "optics/thin_film.h"

using namespace plateau;
using namespace plateau::spectral;

namespace {
// A perfect reflector through the scheme's weights: Σ_k w_k · 1.
colour::XYZ weights_sum(const SpectralPathScheme& s) {
    colour::XYZ sum(0, 0, 0);
    for (const auto& w : s.weights()) sum += w;
    return sum;
}
}  // namespace

TEST(Schemes, ConstantSpectrumIntegratesToTheIlluminantWhite) {
    // Every spectral-path scheme must map a perfect reflector to the reference white of its
    // illuminant (a grey stays grey), for every illuminant and observer.
    for (const char* ill : {"D65", "A", "E", "blackbody:4000"})
        for (auto obs : {colour::Observer::CIE1931_2deg, colour::Observer::CIE1964_10deg}) {
            SchemeOptions o;
            o.illuminant = colour::Illuminant::parse(ill);
            o.observer = obs;
            const colour::Colorimeter ref(obs, o.illuminant);
            for (const char* spec : {"full", "uniform41", "uniform81", "uniform5", "rgb1", "rgb2", "rgbK:4"}) {
                auto s = make_scheme(spec, o);
                const auto* p = as_spectral_path(*s);
                ASSERT_NE(p, nullptr);
                const colour::XYZ w = weights_sum(*p);
                EXPECT_NEAR(w.x, ref.white().x, 1e-12) << spec << " " << ill;
                EXPECT_NEAR(w.y, ref.white().y, 1e-12) << spec << " " << ill;
                EXPECT_NEAR(w.z, ref.white().z, 1e-12) << spec << " " << ill;
            }
        }
}

TEST(Schemes, FullEqualsTheReferenceIntegral) {
    SchemeOptions o;
    const colour::Colorimeter ref(o.observer, o.illuminant);
    auto full = make_scheme("full", o);
    EXPECT_EQ(full->node_count(), 401u);
    for (double d : {0.0, 120.0, 480.0, 2500.0})
        for (double ci : {1.0, 0.6}) {
            const colour::XYZ expect = ref.integrate([&](double l) { return optics::thin_film(d, ci, 1.33, l).R(); });
            const colour::XYZ got = full->film(d, ci).R;
            EXPECT_NEAR(got.x, expect.x, 1e-14);
            EXPECT_NEAR(got.y, expect.y, 1e-14);
            EXPECT_NEAR(got.z, expect.z, 1e-14);
        }
    // uniform401 has the same nodes and weights as full.
    auto u = make_scheme("uniform401", o);
    EXPECT_NEAR(u->film(333, 1).R.y, full->film(333, 1).R.y, 1e-15);
}

TEST(Schemes, Rgb2UsesThePapersWavelengths) {
    SchemeOptions o;
    auto s = make_scheme("rgb2", o);
    const auto* p = as_spectral_path(*s);
    EXPECT_EQ(p->nodes_nm(), (std::vector<double>{650, 610, 550, 510, 470, 430}));
    EXPECT_EQ(s->name(), "rgb2");
    auto c = make_scheme("rgb2:640,600,560,520,480,440", o);
    EXPECT_EQ(as_spectral_path(*c)->nodes_nm()[0], 640.0);
    EXPECT_EQ(make_scheme("rgb1", o)->node_count(), 3u);
    EXPECT_EQ(make_scheme("rgbK:3", o)->node_count(), 9u);
}

TEST(Schemes, Rgb2ChannelIsTheMeanOfItsTwoWavelengths) {
    // The paper: channel value = mean reflectance at its two wavelengths; here checked through
    // the XYZ → linear sRGB matrix for a film that reflects differently at each node.
    SchemeOptions o;
    auto s = make_scheme("rgb2", o);
    const double d = 300, ci = 1;
    const colour::RGB rgb = colour::XYZ_to_linear_sRGB(s->film(d, ci).R);
    const colour::RGB white = colour::XYZ_to_linear_sRGB(colour::Colorimeter(o.observer, o.illuminant).white());
    const auto R = [&](double l) { return optics::thin_film(d, ci, 1.33, l).R(); };
    EXPECT_NEAR(rgb.x / white.x, 0.5 * (R(650) + R(610)), 1e-12);
    EXPECT_NEAR(rgb.y / white.y, 0.5 * (R(550) + R(510)), 1e-12);
    EXPECT_NEAR(rgb.z / white.z, 0.5 * (R(470) + R(430)), 1e-12);
}

TEST(Schemes, DispersiveIndexIsEvaluatedPerNode) {
    SchemeOptions o;
    o.ior = optics::IorModel::water();
    auto s = make_scheme("uniform5", o);
    const auto* p = as_spectral_path(*s);
    EXPECT_DOUBLE_EQ(p->ior_at_nodes()[0], optics::water_ior_Daimon2007(380));
    EXPECT_DOUBLE_EQ(p->ior_at_nodes()[4], optics::water_ior_Daimon2007(780));
}

TEST(Schemes, IncoherentThresholdSwitchesToThePhaseAverage) {
    SchemeOptions o;
    o.incoherent_above_nm = 3000;
    auto s = make_scheme("full", o);
    const auto inc = optics::thin_film_incoherent(1.0, 1.33);
    EXPECT_NEAR(s->film(5000, 1).R.y, inc.R(), 1e-14);
    EXPECT_NE(s->film(2000, 1).R.y, inc.R());
}

TEST(Schemes, UnknownOrMalformedSpecsAreErrors) {
    SchemeOptions o;
    for (const char* bad : {"foo", "uniform", "uniform1", "uniformX", "rgb2:1,2,3", "rgb2:650,610,550,510,470,x",
                            "rgb1:100,550,450", "rgbK:0", "rgbK:"})
        EXPECT_THROW(make_scheme(bad, o), Error) << bad;
}

TEST(Schemes, SchemeListKeepsParametersTogether) {
    EXPECT_EQ(split_scheme_list("full,rgb2:650,610,550,510,470,430,uniform41"),
              (std::vector<std::string>{"full", "rgb2:650,610,550,510,470,430", "uniform41"}));
    EXPECT_EQ(split_scheme_list("full, rgb2"), (std::vector<std::string>{"full", "rgb2"}));
    EXPECT_THROW(split_scheme_list("full,,rgb2"), Error);
}
