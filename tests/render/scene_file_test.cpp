// Scene files: the exposure rule, the display keys, and what the light keys change.
#include <gtest/gtest.h>

#include "colour/colorimetry.h"
#include "common/error.h"
#include "render/scene.h"

using namespace plateau;
using namespace plateau::render;

namespace {
SceneSettings parse(const std::string& text, const std::vector<std::string>& sets = {}) {
    return parse_scene(text, "test.json", "", sets);
}

// Chromaticity x of an emitter's spectrum (CIE 1931 2°).
double chromaticity_x(const Emitter& e) {
    const auto& cmf = colour::Cmfs::get(colour::Observer::CIE1931_2deg);
    colour::XYZ s(0, 0, 0);
    for (int l = 360; l <= 830; ++l) s += cmf(l) * e.radiance(l);
    return s.x / (s.x + s.y + s.z);
}
}  // namespace

TEST(SceneFile, ExposureIsTheFixedZeroForScenesAndPresetsAndAutoOnlyWhenAsked) {
    for (const SceneSettings& s : {parse("{}"), load_preset("120cell", {}), load_preset("hypercube", {})}) {
        EXPECT_FALSE(s.output.exposure_auto) << s.source;
        EXPECT_EQ(s.output.exposure_stops, 0.0) << s.source;
    }
    EXPECT_TRUE(parse(R"({"output": {"exposure": "auto"}})").output.exposure_auto);
    const SceneSettings fixed = parse(R"({"output": {"exposure": -1.25}})");
    EXPECT_FALSE(fixed.output.exposure_auto);
    EXPECT_EQ(fixed.output.exposure_stops, -1.25);
    EXPECT_THROW(parse(R"({"output": {"exposure": "bright"}})"), Error);
}

TEST(SceneFile, DisplayKeysChooseTheViewAndGamutCompression) {
    const SceneSettings d = parse("{}");
    EXPECT_EQ(d.output.view, "aces");
    EXPECT_TRUE(d.output.gamut_compress);
    const SceneSettings s = parse(R"({"output": {"view": "standard", "gamut_compression": false}})");
    EXPECT_EQ(s.output.view, "standard");
    EXPECT_FALSE(s.output.gamut_compress);
    EXPECT_THROW(parse(R"({"output": {"view": "filmic"}})"), Error);
}

TEST(SceneFile, RenderIlluminantIsTheSchemesWhiteAndTheRoomKeysAreItsLights) {
    // render.illuminant sets the white the scheme integrates against (the camera's white
    // balance); the room's windows and lamps keep their spectra: D65 (x = 0.3127) and A
    // (x = 0.4476, CIE 15:2004 Table T.3).
    const SceneSettings a = parse(R"({"render": {"illuminant": "A"}})");
    EXPECT_EQ(a.illuminant, "A");
    const auto room = make_room(a.room);
    EXPECT_NEAR(chromaticity_x(room->emitters()[0]), 0.3127, 2e-4);
    EXPECT_NEAR(chromaticity_x(room->emitters()[1]), 0.4476, 2e-4);
    // environment.window_spectrum / light_spectrum change what the sources emit.
    const SceneSettings b = parse(R"({"environment": {"window_spectrum": "A", "light_spectrum": "D65"}})");
    EXPECT_EQ(b.illuminant, "D65");
    const auto room_b = make_room(b.room);
    EXPECT_NEAR(chromaticity_x(room_b->emitters()[0]), 0.4476, 2e-4);
    EXPECT_NEAR(chromaticity_x(room_b->emitters()[1]), 0.3127, 2e-4);
    // A black body of 6504 K is close to D65's correlated colour temperature: x ≈ 0.3135
    // (Planckian locus, CIE 15:2004).
    const SceneSettings c = parse(R"({"environment": {"window_spectrum": "blackbody:6504"}})");
    EXPECT_NEAR(chromaticity_x(make_room(c.room)->emitters()[0]), 0.3135, 1e-3);
    EXPECT_THROW(parse(R"({"environment": {"light_spectrum": "sodium"}})"), Error);
}

TEST(SceneFile, RoomIsCalibratedAgainstItsWalls) {
    // The IES Lighting Handbook's largest recommended luminance ratios: 40:1 anywhere in the field
    // of view (windows against walls), 20:1 between luminaires and the surfaces next to them.
    const RoomSettings r = parse("{}").room;
    EXPECT_DOUBLE_EQ(r.wall_radiance, 0.18);
    EXPECT_DOUBLE_EQ(r.window_radiance / r.wall_radiance, 40.0);
    EXPECT_DOUBLE_EQ(r.light_radiance / r.ceiling_radiance, 20.0);
}

TEST(SceneFile, StereoKeys) {
    const SceneSettings s =
        parse(R"({"render": {"stereo": "side-by-side", "eye_separation": 0.12, "convergence_distance": 3.0}})");
    EXPECT_EQ(s.stereo.mode, "side-by-side");
    EXPECT_EQ(*s.stereo.eye_separation, 0.12);
    EXPECT_EQ(*s.stereo.convergence_distance, 3.0);
    EXPECT_FALSE(parse("{}").stereo.on());
    EXPECT_THROW(parse(R"({"render": {"stereo": "over-under"}})"), Error);
    EXPECT_THROW(parse(R"({"render": {"convergence_distance": 0}})"), Error);
}

TEST(SceneFile, AntiAliasingIsOnByDefaultAndTheOldSampleKeyStillWorks) {
    // One rule: scene files, presets and the library's RenderSettings share the defaults (the
    // pixel centre, then 8 pooled filter samples where the display colour bends by more than 12).
    const RenderSettings library;
    EXPECT_EQ(library.samples_per_pixel, 1);
    EXPECT_EQ(library.adaptive_spp, 8);
    EXPECT_EQ(library.adaptive_step, 0);
    EXPECT_EQ(library.adaptive_threshold, 12.0);
    EXPECT_EQ(library.adaptive_test, AdaptiveTest::Curvature);
    for (const SceneSettings& s : {parse("{}"), load_preset("120cell", {}), load_preset("hypercube", {})}) {
        EXPECT_EQ(s.render.samples_per_pixel, library.samples_per_pixel) << s.source;
        EXPECT_EQ(s.render.adaptive_spp, library.adaptive_spp) << s.source;
        EXPECT_EQ(s.render.adaptive_step, library.adaptive_step) << s.source;
        EXPECT_EQ(s.render.adaptive_threshold, library.adaptive_threshold) << s.source;
        EXPECT_EQ(s.render.adaptive_test, library.adaptive_test) << s.source;
        EXPECT_EQ(s.render.filter.name(), "blackman-harris:1.5") << s.source;
    }
    EXPECT_EQ(parse(R"({"render": {"adaptive_step": 4}})").render.adaptive_step, 4);
    EXPECT_EQ(parse(R"({"render": {"adaptive_test": "contrast"}})").render.adaptive_test, AdaptiveTest::Contrast);
    EXPECT_THROW(parse(R"({"render": {"adaptive_test": "variance"}})"), Error);
    EXPECT_EQ(parse(R"({"render": {"spp": 9}})").render.samples_per_pixel, 9);
    EXPECT_EQ(parse(R"({"render": {"samples_per_pixel": 2}})").render.samples_per_pixel, 2);
    EXPECT_EQ(parse(R"({"render": {"filter": "mitchell"}})").render.filter.name(), "mitchell:2");
    EXPECT_EQ(parse(R"({"render": {"filter": "box:0.5", "adaptive_spp": 0}})").render.adaptive_spp, 0);
    EXPECT_THROW(parse(R"({"render": {"spp": 4, "samples_per_pixel": 4}})"), Error);
    EXPECT_THROW(parse(R"({"render": {"spp": 0}})"), Error);
    EXPECT_THROW(parse(R"({"render": {"filter": "sinc"}})"), Error);
    EXPECT_THROW(parse(R"({"render": {"filter": "box:9"}})"), Error);
}
