// Designed node sets (spectral/designed.h) and the designer (spectral/designer.h).
#include "spectral/designed.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <cstring>
#include <string>

#include "colour/delta_e.h"
#include "common/parse.h"
#include "spectral/designer.h"
#include "support/error_of.h"

using namespace plateau;
using namespace plateau::spectral;
using plateau::test::error_of;

namespace {

/// A small, quick design problem (a few seconds): 5 nodes for films up to 400 nm.
DesignSpec small_spec() {
    DesignSpec s;
    s.nodes = 5;
    s.thickness_min_nm = 0;
    s.thickness_max_nm = 400;
    s.angle_min_deg = 0;
    s.angle_max_deg = 30;
    s.angle_step_deg = 30;
    s.thickness_step_nm = 10;
    s.starts = 2;
    s.max_p = 16;
    s.iterations_per_stage = 50;
    s.polish_rounds = 3;
    return s;
}

DesignedSet set_of(const DesignResult& r, const DesignSpec& s) {
    DesignedSet set;
    set.nodes_nm = r.nodes_nm;
    set.weights = r.weights;
    set.thickness_min_nm = s.thickness_min_nm;
    set.thickness_max_nm = s.thickness_max_nm;
    set.angle_min_deg = s.angle_min_deg;
    set.angle_max_deg = s.angle_max_deg;
    set.thickness_step_nm = design_thickness_step(s);
    set.angle_step_deg = s.angle_step_deg;
    set.min_spacing_nm = s.min_spacing_nm;
    set.seed = s.seed;
    set.starts = s.starts;
    return set;
}

const DesignResult& small_result() {
    static const DesignResult r = design_nodes(small_spec());
    return r;
}

/// Σ_k w_k in node order: the colour of a constant (perfectly reflecting) spectrum.
colour::XYZ sum_in_order(const std::vector<colour::XYZ>& w) {
    colour::XYZ s(0, 0, 0);
    for (const auto& v : w) s += v;
    return s;
}

/// A valid set's JSON with one edit applied to its text.
std::string edited(const std::string& text, const std::string& from, const std::string& to) {
    std::string t = text;
    const auto at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) t.replace(at, from.size(), to);
    return t;
}

}  // namespace

TEST(Designer, ConstantSpectrumIntegratesToTheWhiteExactly) {
    // The design constraint Σ_k w_k = white holds exactly (bit for bit), for the designer's
    // result and for every shipped set; the white is the reference integral of a perfect
    // reflector (colour/colorimetry.h).
    const colour::XYZ white = colour::Colorimeter(colour::Observer::CIE1931_2deg, colour::Illuminant::D65()).white();
    const colour::XYZ s = sum_in_order(small_result().weights);
    EXPECT_EQ(s.x, white.x);
    EXPECT_EQ(s.y, white.y);
    EXPECT_EQ(s.z, white.z);
    for (const auto& name : shipped_designed_sets()) {
        auto scheme = make_scheme("designed:" + name, SchemeOptions{});
        const auto& p = dynamic_cast<const SpectralPathScheme&>(*scheme);
        const colour::XYZ w = sum_in_order(p.weights());
        EXPECT_EQ(w.x, white.x) << name;
        EXPECT_EQ(w.y, white.y) << name;
        EXPECT_EQ(w.z, white.z) << name;
    }
}

TEST(Designer, NodesStayInsideTheRangeApartAndWeightsBounded) {
    const DesignSpec s = small_spec();
    const auto& r = small_result();
    ASSERT_EQ(r.nodes_nm.size(), 5u);
    const colour::XYZ white = colour::Colorimeter(s.options.observer, s.options.illuminant).white();
    for (size_t k = 0; k < r.nodes_nm.size(); ++k) {
        EXPECT_GE(r.nodes_nm[k], 380.0);
        EXPECT_LE(r.nodes_nm[k], 780.0);
        if (k > 0) {
            EXPECT_GE(r.nodes_nm[k] - r.nodes_nm[k - 1], s.min_spacing_nm * (1 - 1e-9));
        }
        for (int c = 0; c < 3; ++c) EXPECT_LE(std::abs(r.weights[k][c]), s.weight_bound * white[c] * (1 + 1e-6));
    }
}

TEST(Designer, BeatsTheFixedFamiliesAtEqualN) {
    // Against the independent 1 nm reference on the held-out grid: 5 designed nodes do far
    // better over 0-400 nm than 5 nodes even in wavelength or wavenumber, or Gauss-Legendre.
    const DesignSpec s = small_spec();
    const auto& r = small_result();
    EXPECT_LT(r.held_out.max_R, 1.0);
    for (const char* fixed : {"uniform5", "wavenumber5", "gauss5"}) {
        const DesignStats f = evaluate_scheme_on_design(fixed, s, true);
        EXPECT_LT(3 * r.held_out.max_R, f.max_R) << fixed;
    }
    // The designer's own statistics agree with an independent evaluation through the scheme.
    const DesignStats again = evaluate_design(r.nodes_nm, r.weights, s, true);
    EXPECT_DOUBLE_EQ(again.max_R, r.held_out.max_R);
}

TEST(Designer, DeterministicForASeedAndAnyThreadCount) {
    DesignSpec s = small_spec();
    s.starts = 4;  // includes a seeded basin hop
    DesignResult one, two;
    {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
        one = design_nodes(s);
    }
    {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 3);
        two = design_nodes(s);
    }
    ASSERT_EQ(one.nodes_nm.size(), two.nodes_nm.size());
    EXPECT_EQ(0, std::memcmp(one.nodes_nm.data(), two.nodes_nm.data(), one.nodes_nm.size() * sizeof(double)));
    for (size_t k = 0; k < one.weights.size(); ++k)
        for (int c = 0; c < 3; ++c) EXPECT_EQ(one.weights[k][c], two.weights[k][c]);
    EXPECT_EQ(one.design_grid.max_R, two.design_grid.max_R);
}

TEST(Designed, ReloadingTheFileReproducesTheSchemeBitForBit) {
    const DesignSpec s = small_spec();
    const DesignedSet set = set_of(small_result(), s);
    const std::string text = designed_set_json(set);
    const DesignedSet back = parse_designed_set(text, "set.json");
    EXPECT_EQ(designed_set_json(back), text);
    ASSERT_EQ(back.nodes_nm.size(), set.nodes_nm.size());
    for (size_t k = 0; k < set.nodes_nm.size(); ++k) {
        EXPECT_EQ(back.nodes_nm[k], set.nodes_nm[k]);
        for (int c = 0; c < 3; ++c) EXPECT_EQ(back.weights[k][c], set.weights[k][c]);
    }
    const DesignedScheme a(SchemeOptions{}, "a.json", set), b(SchemeOptions{}, "b.json", back);
    EXPECT_FALSE(a.refitted());
    for (double d : {0.0, 97.0, 333.3, 1234.0})
        for (double ci : {1.0, 0.5}) {
            const FilmColour fa = a.film(d, ci), fb = b.film(d, ci);
            EXPECT_EQ(fa.R.x, fb.R.x);
            EXPECT_EQ(fa.R.y, fb.R.y);
            EXPECT_EQ(fa.R.z, fb.R.z);
            EXPECT_EQ(fa.T.y, fb.T.y);
        }
}

TEST(Designed, BadFilesGiveAClearError) {
    const std::string good = designed_set_json(set_of(small_result(), small_spec()));
    EXPECT_EQ(error_of([&] { parse_designed_set(good, "f.json"); }), "(no error)");
    const auto err = [](const std::string& text) { return error_of([&] { parse_designed_set(text, "f.json"); }); };
    // Missing keys.
    EXPECT_NE(err(edited(good, "\"nodes_nm\"", "\"nodes\"")).find("f.json: nodes_nm: missing"), std::string::npos);
    EXPECT_NE(err(edited(good, "\"Y\"", "\"y\"")).find("f.json: weights.Y: missing"), std::string::npos);
    EXPECT_NE(err(edited(good, "\"illuminant\"", "\"light\"")).find("f.json: design.illuminant: missing"),
              std::string::npos);
    EXPECT_NE(err(edited(good, "\"format\"", "\"formats\"")).find("format: missing"), std::string::npos);
    // A node outside 380-780 nm, and nodes out of order.
    const DesignedSet set = parse_designed_set(good, "f.json");
    const std::string first = format_shortest(set.nodes_nm[0]);
    EXPECT_NE(err(edited(good, first, "379.5")).find("nodes_nm[0]: 379.5 nm is outside [380, 780] nm"),
              std::string::npos);
    EXPECT_NE(err(edited(good, first, "779")).find("nodes_nm[1]: nodes must be ascending"), std::string::npos)
        << err(edited(good, first, "779"));
    // Non-finite weights: JSON has no NaN/Inf literal, an overflowing number or a null.
    const std::string wx0 = "\"X\": [\n      " + format_shortest(set.weights[0].x);
    EXPECT_NE(err(edited(good, wx0, "\"X\": [ 1e999")).find("f.json: invalid JSON"), std::string::npos)
        << err(edited(good, wx0, "\"X\": [ 1e999"));
    EXPECT_NE(err(edited(good, wx0, "\"X\": [ NaN")).find("f.json:"), std::string::npos);
    EXPECT_NE(err(edited(good, wx0, "\"X\": [ null")).find("weights.X[0]: expected a number, got null"),
              std::string::npos);
    // Weights that do not integrate a constant spectrum to the white, and a wrong count.
    EXPECT_NE(err(edited(good, wx0, "\"X\": [ 0.5")).find("not to the white"), std::string::npos);
    EXPECT_NE(err(edited(good, wx0 + ",", "\"X\": [")).find("weights.X: 4 weights for 5 nodes"), std::string::npos);
    // An unknown key, and not a designed set at all.
    EXPECT_NE(err(edited(good, "\"nodes_nm\"", "\"nodes_nmm\": 1, \"nodes_nm\"")).find("did you mean 'nodes_nm'"),
              std::string::npos);
    EXPECT_NE(err("{\"format\": \"something else\"}").find("format: expected"), std::string::npos);
    EXPECT_NE(err("[1, 2").find("f.json:1:"), std::string::npos);
}

TEST(Designed, SpecsNameShippedSetsAndFiles) {
    const std::string unknown = error_of([] { make_scheme("designed:no-such-set", SchemeOptions{}, "--schemes"); });
    EXPECT_NE(unknown.find("--schemes: 'designed:no-such-set': no shipped designed set 'no-such-set'"),
              std::string::npos)
        << unknown;
    EXPECT_NE(error_of([] { make_scheme("designed:/no/such/file.json", SchemeOptions{}); }).find("no such file"),
              std::string::npos);
    for (const auto& name : shipped_designed_sets()) {
        auto s = make_scheme("designed:" + name, SchemeOptions{});
        EXPECT_EQ(s->name(), "designed:" + name);
        EXPECT_EQ(s->family(), Family::SpectralPath);
        // name() is a spec that gives the same scheme back.
        auto again = make_scheme(s->name(), SchemeOptions{});
        EXPECT_EQ(again->film(444, 0.8).R.y, s->film(444, 0.8).R.y);
    }
}

TEST(Designed, ShippedSetsHoldTheirDesignRangeAgainstTheReference) {
    // Each shipped set against the independent 1 nm reference on its held-out grid (thicknesses
    // and angles between the design grid's), at the settings it was designed for. The bound is
    // the accuracy the set claims (docs/schemes.md, "Designed node sets"): d1um 8 nodes ≤ 0.15,
    // d2um 12 nodes ≤ 0.5 over 0-60°.
    for (const auto& name : shipped_designed_sets()) {
        const DesignedSet set = load_designed_set(name, "test");
        DesignSpec spec;
        spec.nodes = static_cast<int>(set.nodes_nm.size());
        spec.thickness_min_nm = set.thickness_min_nm;
        spec.thickness_max_nm = set.thickness_max_nm;
        spec.angle_min_deg = set.angle_min_deg;
        spec.angle_max_deg = set.angle_max_deg;
        spec.thickness_step_nm = set.thickness_step_nm;
        spec.angle_step_deg = set.angle_step_deg;
        const DesignStats st = evaluate_design(set.nodes_nm, set.weights, spec, true);
        // Regression value: the held-out maximum the designer recorded in the file.
        EXPECT_NEAR(st.max_R, set.held_out.max_R, 1e-9 + 1e-9 * set.held_out.max_R) << name;
        if (name == "d1um") {
            EXPECT_EQ(set.nodes_nm.size(), 8u);
            EXPECT_LE(st.max_R, 0.15);
        }
        if (name == "d2um") {
            EXPECT_EQ(set.nodes_nm.size(), 12u);
            EXPECT_LE(st.max_R, 0.5);
        }
    }
}

TEST(Designed, AnotherIlluminantOrObserverRefitsTheWeightsOnly) {
    const DesignSpec s = small_spec();
    const DesignedSet set = set_of(small_result(), s);
    SchemeOptions o;
    o.illuminant = colour::Illuminant::A();
    o.observer = colour::Observer::CIE1964_10deg;
    const DesignedScheme scheme(o, "x.json", set);
    EXPECT_TRUE(scheme.refitted());
    EXPECT_EQ(scheme.nodes_nm(), set.nodes_nm);
    const colour::XYZ white = colour::Colorimeter(o.observer, o.illuminant).white();
    const colour::XYZ sum = sum_in_order(scheme.weights());
    EXPECT_EQ(sum.x, white.x);
    EXPECT_EQ(sum.y, white.y);
    EXPECT_EQ(sum.z, white.z);
    // Still far better than the fixed families at equal N under A / 10°.
    DesignSpec sa = s;
    sa.options = o;
    const DesignStats d = evaluate_design(scheme.nodes_nm(), scheme.weights(), sa, true);
    const DesignStats w = evaluate_scheme_on_design("wavenumber5", sa, true);
    EXPECT_LT(3 * d.max_R, w.max_R);
}
