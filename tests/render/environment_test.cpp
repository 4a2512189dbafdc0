#include "render/environment.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "colour/colorimetry.h"
#include "common/error.h"
#include "io/image_io.h"

using namespace plateau;
using namespace plateau::render;
using Imath::V3d;

namespace {
// Y of a spectrum in the environment's units (Σ ȳ L / Σ ȳ D65, CIE 1931 2°, 360–830 nm).
colour::XYZ xyz_of(const colour::TabulatedSpectrum& s) {
    const auto& cmf = colour::Cmfs::get(colour::Observer::CIE1931_2deg);
    const auto d65 = colour::Illuminant::D65();
    colour::XYZ sum(0, 0, 0);
    double k = 0;
    for (int l = 360; l <= 830; ++l) {
        sum += cmf(l) * s(l);
        k += cmf(l).y * d65(l);
    }
    return sum / k;
}
}  // namespace

TEST(Room, EmittersHaveTheirConfiguredLuminance) {
    RoomSettings s = RoomSettings::defaults();
    auto room = make_room(s);
    ASSERT_GE(room->emitters().size(), 5u);
    EXPECT_NEAR(xyz_of(room->emitters()[0].radiance).y, s.window_radiance, 1e-12);
    EXPECT_NEAR(xyz_of(room->emitters()[1].radiance).y, s.light_radiance, 1e-12);
    EXPECT_NEAR(xyz_of(room->emitters()[2].radiance).y, s.wall_radiance, 1e-12);
    // The window light is daylight: its chromaticity is D65's (x = 0.3127, y = 0.3290, CIE 15).
    const auto w = xyz_of(room->emitters()[0].radiance);
    EXPECT_NEAR(w.x / (w.x + w.y + w.z), 0.3127, 2e-4);
    // The ceiling lights are illuminant A (x = 0.4476, y = 0.4074, CIE 15).
    const auto a = xyz_of(room->emitters()[1].radiance);
    EXPECT_NEAR(a.x / (a.x + a.y + a.z), 0.4476, 2e-4);
}

TEST(Room, LooksUpCeilingLightsFloorWallsAndWindows) {
    RoomSettings s = RoomSettings::defaults();
    auto room = make_room(s);
    const V3d c = s.center;
    EXPECT_EQ(room->lookup(c, V3d(0, 1, 0)).emitter[0], 1);   // the centre light of the 3x3 grid
    EXPECT_EQ(room->lookup(c, V3d(0, -1, 0)).emitter[0], 3);  // floor
    // Into the first back window (centre u = -2.8, v = 0.8 on the wall z = -6), inside a pane:
    const V3d to_window = (V3d(c.x - 2.8 + 0.4, c.y + 0.8 + 0.4, c.z - 6) - c).normalized();
    EXPECT_EQ(room->lookup(c, to_window).emitter[0], 0);
    // Between the two back windows is wall.
    EXPECT_EQ(room->lookup(c, V3d(0, 0, -1)).emitter[0], 2);
    // Origins outside the room fall back to its centre instead of failing.
    EXPECT_EQ(room->lookup(V3d(100, 0, 0), V3d(0, -1, 0)).emitter[0], 3);
}

// The floor is boards of their own shades (0.85–1.15), so its mean radiance
// stays the calibrated floor_radiance: the weights average to 1 over the floor and vary between
// neighbouring boards.
TEST(Room, FloorBoardsVaryAroundTheCalibratedMean) {
    RoomSettings s = RoomSettings::defaults();
    auto room = make_room(s);
    const V3d c = s.center;
    double sum = 0, lo = 10, hi = 0;
    const int n = 200;
    for (int i = 0; i < n; ++i)
        for (int k = 0; k < n; ++k) {
            // Points on a grid over the middle 10 × 10 of the 12 × 12 floor, seen from the centre.
            const V3d target(c.x - 5 + 10.0 * (i + 0.5) / n, c.y - 0.5 * s.size.y, c.z - 5 + 10.0 * (k + 0.5) / n);
            const EnvSample e = room->lookup(c, (target - c).normalized());
            ASSERT_EQ(e.emitter[0], 3);
            sum += e.weight[0], lo = std::min(lo, double(e.weight[0])), hi = std::max(hi, double(e.weight[0]));
        }
    EXPECT_NEAR(sum / (n * n), 1.0, 0.03);
    EXPECT_GE(lo, 0.85 - 1e-6);
    EXPECT_LE(hi, 1.15 + 1e-6);
    EXPECT_GT(hi - lo, 0.2);  // the boards differ
}

TEST(Room, RejectsBadSettings) {
    RoomSettings s = RoomSettings::defaults();
    s.size = V3d(0, 1, 1);
    EXPECT_THROW(make_room(s), Error);
    s = RoomSettings::defaults();
    s.windows[0].wall = "roof";
    EXPECT_THROW(make_room(s), Error);
}

TEST(RgbBasis, BasisSpectraReproduceTheXyzOfTheRgbPrimaries) {
    // Energy-preserving RGB → spectrum: XYZ(Σ rgb_c B_c) = M·rgb exactly (by construction;
    // M is the IEC 61966-2-1 matrix).
    const auto basis = make_rgb_basis();
    for (int c = 0; c < 3; ++c) {
        const colour::XYZ got = xyz_of(basis[c]);
        colour::RGB e(0, 0, 0);
        e[c] = 1;
        const colour::XYZ want = colour::linear_sRGB_to_XYZ(e);
        EXPECT_NEAR(got.x, want.x, 1e-12);
        EXPECT_NEAR(got.y, want.y, 1e-12);
        EXPECT_NEAR(got.z, want.z, 1e-12);
    }
}

TEST(LatLong, LooksUpTexelsByDirection) {
    const auto dir = std::filesystem::temp_directory_path() / ("plateau_env_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    const std::string path = (dir / "env.exr").string();
    io::FloatImage img(8, 4, {"R", "G", "B"});
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 8; ++x) {
            img.at(x, y, 0) = y < 2 ? 2.0f : 0.5f;  // bright sky, dark ground
            img.at(x, y, 1) = 1.0f;
            img.at(x, y, 2) = 0.25f;
        }
    io::write_exr(path, img);
    auto env = make_latlong({path, 2.0, 0.0});
    const EnvSample up = env->lookup({0, 0, 0}, V3d(0, 1, 0));
    EXPECT_EQ(up.count, 3);
    EXPECT_NEAR(up.weight[0], 4.0, 1e-6);
    EXPECT_NEAR(up.weight[1], 2.0, 1e-6);
    const EnvSample down = env->lookup({0, 0, 0}, V3d(0, -1, 0));
    EXPECT_NEAR(down.weight[0], 1.0, 1e-6);
    EXPECT_THROW(make_latlong({(dir / "missing.exr").string(), 1.0, 0.0}), Error);
}
