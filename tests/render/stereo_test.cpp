// Stereo pairs: the two eye cameras of the off-axis (parallel-axis, shifted-sensor) rig differ
// only by the eye separation along the right axis, and see the convergence plane identically.
#include "render/stereo.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <utility>

#include "common/error.h"

using namespace plateau;
using namespace plateau::render;
using Imath::V3d;

namespace {
CameraSettings camera() {
    CameraSettings c;
    c.position = V3d(2.6, 1.3, 3.2);
    c.look_at = V3d(0, -0.05, 0);
    c.fov_deg = 36;
    c.width = 64;
    c.height = 36;
    return c;
}

// Where the ray (o, d) crosses the plane at distance c along `forward` from `eye_base`.
V3d on_plane(const V3d& o, const V3d& d, const V3d& base, const V3d& forward, double c) {
    const double t = ((base + forward * c) - o).dot(forward) / d.dot(forward);
    return o + d * t;
}
}  // namespace

TEST(Stereo, EyesDifferOnlyByTheEyeSeparationAlongTheRightAxis) {
    StereoSettings st;
    st.mode = "side-by-side";
    st.eye_separation = 0.2;
    st.convergence_distance = 3.5;
    const PinholeCamera mono(camera()), left(eye_camera(camera(), st, Eye::Left)),
        right(eye_camera(camera(), st, Eye::Right));
    // Same orientation: parallel optical axes (no toe-in), same up and right axes.
    for (const auto* eye : {&left, &right}) {
        EXPECT_EQ(eye->forward(), mono.forward());
        EXPECT_EQ(eye->right(), mono.right());
        EXPECT_EQ(eye->up(), mono.up());
    }
    // The centres of projection: ±s/2 along the right axis, symmetric about the mono camera.
    const V3d base = right.origin() - left.origin();
    EXPECT_NEAR(base.length(), 0.2, 1e-12);
    EXPECT_NEAR(base.normalized().dot(mono.right()), 1.0, 1e-12);
    EXPECT_NEAR(((left.origin() + right.origin()) * 0.5 - mono.origin()).length(), 0.0, 1e-12);
}

TEST(Stereo, ConvergencePlaneHasZeroParallaxAndNoVerticalParallaxAnywhere) {
    StereoSettings st;
    st.mode = "anaglyph";
    st.eye_separation = 0.2;
    st.convergence_distance = 3.5;
    const PinholeCamera mono(camera()), left(eye_camera(camera(), st, Eye::Left)),
        right(eye_camera(camera(), st, Eye::Right));
    for (double py : {0.5, 10.25, 35.5})
        for (double px : {0.5, 17.0, 63.5}) {
            // The same pixel of both eyes looks at the same point of the convergence plane
            // (zero parallax there), which the mono camera's pixel sees too.
            const V3d pl = on_plane(left.origin(), left.direction(px, py), mono.origin(), mono.forward(), 3.5);
            const V3d pr = on_plane(right.origin(), right.direction(px, py), mono.origin(), mono.forward(), 3.5);
            const V3d pm = on_plane(mono.origin(), mono.direction(px, py), mono.origin(), mono.forward(), 3.5);
            EXPECT_NEAR((pl - pr).length(), 0.0, 1e-12);
            EXPECT_NEAR((pl - pm).length(), 0.0, 1e-12);
            // Elsewhere (here: twice as far) the parallax is purely horizontal — a shifted sensor
            // adds no vertical parallax, which toed-in cameras would.
            const V3d fl = on_plane(left.origin(), left.direction(px, py), mono.origin(), mono.forward(), 7.0);
            const V3d fr = on_plane(right.origin(), right.direction(px, py), mono.origin(), mono.forward(), 7.0);
            EXPECT_NEAR((fr - fl).dot(mono.up()), 0.0, 1e-12);
            // Behind the plane the left eye's ray lies to the right: uncrossed parallax, s (7 − c)/c.
            EXPECT_NEAR((fl - fr).dot(mono.right()), 0.2 * (7.0 - 3.5) / 3.5, 1e-12);
        }
}

TEST(Stereo, DefaultsConvergeOnTheLookAtPointWithOneThirtiethSeparation) {
    StereoSettings st;
    st.mode = "side-by-side";
    const double c = (camera().look_at - camera().position).length();
    EXPECT_DOUBLE_EQ(convergence_distance(camera(), st), c);
    EXPECT_DOUBLE_EQ(eye_separation(camera(), st), c / 30);
    // Zero separation gives the mono camera twice.
    st.eye_separation = 0;
    const PinholeCamera mono(camera()), left(eye_camera(camera(), st, Eye::Left));
    EXPECT_EQ(left.origin(), mono.origin());
    EXPECT_EQ(left.direction(3.5, 7.5), mono.direction(3.5, 7.5));
    st.eye_separation = -1;
    EXPECT_THROW(eye_separation(camera(), st), Error);
}

TEST(Stereo, SideBySideAndAnaglyphLayouts) {
    RenderResult l, r;
    l.width = r.width = 2;
    l.height = r.height = 1;
    // Left: linear Rec.709 (1, 0, 0) and (0, 0, 0) as XYZ; right: white and black.
    l.xyz = {0.4124f, 0.2126f, 0.0193f, 0, 0, 0};
    r.xyz = {0.9505f, 1.0f, 1.089f, 0, 0, 0};
    l.aovs = {{"hits", {1, 2}}};
    r.aovs = {{"hits", {3, 4}}};
    const RenderResult sbs = combine_stereo(RenderResult(l), RenderResult(r), "side-by-side");
    EXPECT_EQ(sbs.width, 4);
    EXPECT_EQ(sbs.aovs[0].second, (std::vector<float>{1, 2, 3, 4}));
    EXPECT_EQ(sbs.xyz[6], r.xyz[0]);
    // Anaglyph: red of the left eye (1), green and blue of the right eye (white: 1, 1) → white.
    const RenderResult ana = combine_stereo(RenderResult(l), RenderResult(r), "anaglyph");
    EXPECT_EQ(ana.width, 2);
    EXPECT_NEAR(ana.xyz[1], 1.0, 2e-3);
    EXPECT_THROW(combine_stereo(RenderResult(l), RenderResult(r), "over-under"), Error);
}

TEST(Stereo, CombiningReleasesTheEyesPlanesAsTheyAreUsed) {
    // render_memory_bytes counts a side-by-side join as both eyes and one joined plane at a time.
    for (const std::string mode : {"side-by-side", "anaglyph"}) {
        RenderResult l, r;
        l.width = r.width = 2;
        l.height = r.height = 1;
        l.xyz = r.xyz = {0.1f, 0.2f, 0.3f, 0.4f, 0.5f, 0.6f};
        l.aovs = {{"hits", {1, 2}}, {"depth", {3, 4}}};
        r.aovs = {{"hits", {5, 6}}, {"depth", {7, 8}}};
        const RenderResult out = combine_stereo(std::move(l), std::move(r), mode);
        ASSERT_EQ(out.aovs.size(), 2u) << mode;
        EXPECT_EQ(out.aovs[1].first, "depth") << mode;
        for (const RenderResult* eye : {&l, &r})
            for (const auto& [name, plane] : eye->aovs) EXPECT_EQ(plane.capacity(), 0u) << mode << " " << name;
        if (mode == "side-by-side") {
            EXPECT_EQ(l.xyz.capacity(), 0u);
            EXPECT_EQ(r.xyz.capacity(), 0u);
        }
    }
}
