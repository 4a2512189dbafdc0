// Animation frames: a film keeps its thickness pattern as the 4D rotation moves it.
#include <gtest/gtest.h>

#include <cmath>

#include "geometry/cluster.h"
#include "geometry/polytope.h"
#include "geometry/vec4.h"
#include "render/cluster_tracer.h"
#include "render/scene.h"

using namespace plateau;
using namespace plateau::render;
using Imath::V3d;

TEST(Animation, FilmsKeepTheirThicknessPatternAsTheyMove) {
    SceneSettings s = load_preset("hypercube", {"camera.width=32", "camera.height=18"});
    const BuiltScene f0 = build_scene(s);
    AnimationFrame af;
    af.frame = 3;
    af.rotate4d_per_frame_deg = {0, 0, 2, 0, 1, 0};  // xw 2°, yw 1° per frame
    af.reference = &f0;
    const BuiltScene f3 = build_scene(s, af);
    const auto t0 = f0.scene().thickness_nm, t3 = f3.scene().thickness_nm;

    // Carry points of frame 0's films to frame 3 by the same 4D rotation the films undergo:
    // x ↦ R3 R0ᵀ x on S³ (R = rotate4d; the pole rotation is common to both).
    const geometry::Mat4 R0 = geometry::rotation4d_deg(s.cluster.rotate4d_deg);
    std::array<double, 6> a3 = s.cluster.rotate4d_deg;
    for (size_t i = 0; i < 6; ++i) a3[i] += 3 * af.rotate4d_per_frame_deg[i];
    const geometry::Mat4 fwd = geometry::rotation4d_deg(a3) * R0.transposed();
    const geometry::Similarity place = f0.cluster->placement();
    int checked = 0;
    double worst = 0;
    for (int k = 0; k < 400; ++k) {
        const V3d o(3 * std::cos(0.3 * k), 0.9 * std::sin(0.17 * k), 3 * std::sin(0.3 * k));
        SurfaceHit hit;
        if (!f0.tracer->first_hit(o, -o, 1e-9, 1e9, hit)) continue;
        const geometry::Vec4 x = geometry::inverse_stereographic(place.to_local(hit.position));
        const V3d p3 = place.to_world(geometry::stereographic((fwd * x).normalized()));
        // Find the film of frame 3 that contains p3: the one whose cells are the same pair.
        const auto* c0 = dynamic_cast<const geometry::PolytopeCluster*>(f0.cluster.get());
        const auto* c3 = dynamic_cast<const geometry::PolytopeCluster*>(f3.cluster.get());
        const auto& film0 = c0->films()[size_t(hit.film)];
        const std::pair cells0{
            std::min(c0->region_cells()[size_t(film0.region_front)], c0->region_cells()[size_t(film0.region_back)]),
            std::max(c0->region_cells()[size_t(film0.region_front)], c0->region_cells()[size_t(film0.region_back)])};
        int film3 = -1;
        for (size_t f = 0; f < c3->films().size(); ++f) {
            const auto& fi = c3->films()[f];
            const std::pair cells{
                std::min(c3->region_cells()[size_t(fi.region_front)], c3->region_cells()[size_t(fi.region_back)]),
                std::max(c3->region_cells()[size_t(fi.region_front)], c3->region_cells()[size_t(fi.region_back)])};
            if (cells == cells0) film3 = int(f);
        }
        ASSERT_GE(film3, 0);
        EXPECT_TRUE(c3->film_contains(film3, p3));
        worst = std::max(worst, std::abs(t3(film3, p3) - t0(hit.film, hit.position)));
        ++checked;
    }
    EXPECT_GT(checked, 100);
    EXPECT_LT(worst, 1e-6);  // nm
}

TEST(Animation, DriftMovesThePatternDown) {
    SceneSettings s = load_preset("double-bubble", {"camera.width=32", "camera.height=18"});
    const BuiltScene f0 = build_scene(s);
    AnimationFrame af;
    af.frame = 5;
    af.drift_per_frame = 0.01;
    af.reference = &f0;
    const BuiltScene f5 = build_scene(s, af);
    // The pattern seen at p in frame 5 is the one that was 0.05 higher in frame 0.
    SurfaceHit hit;
    ASSERT_TRUE(f0.tracer->first_hit({0.1, 0.2, 3}, {0, 0, -1}, 1e-9, 1e9, hit));
    const V3d p = hit.position;
    EXPECT_NEAR(f5.scene().thickness_nm(hit.film, p), f0.scene().thickness_nm(hit.film, p + V3d(0, 0.05, 0)), 1e-9);
}

// A sequence reuses a frame only when its settings hash matches: the hash must ignore what
// does not change pixels (threads, progress, output names, key order) and see what does.
TEST(Animation, SettingsHashSeesWhatChangesPixelsOnly) {
    const auto hash = [](const std::vector<std::string>& sets, const std::string& extra = "") {
        return render::settings_hash(render::load_preset("hypercube", sets), extra);
    };
    const std::string base = hash({});
    EXPECT_EQ(base.size(), 16u);
    EXPECT_EQ(hash({"render.threads=1", "render.progress=false", "output.png=other.png"}), base);
    EXPECT_NE(hash({"render.scheme=rgb2"}), base);
    EXPECT_NE(hash({"camera.width=100"}), base);
    EXPECT_NE(hash({}, "drift=0.01"), base);
    // Settings that only their defaults give (no key in the scene text) count as well.
    render::SceneSettings other = render::load_preset("hypercube", {});
    other.render.adaptive_threshold += 1;
    EXPECT_NE(render::settings_hash(other, ""), base);
    other = render::load_preset("hypercube", {});
    other.thickness.octaves += 1;
    EXPECT_NE(render::settings_hash(other, ""), base);
    const std::string a = "{\"camera\": {\"width\": 64, \"height\": 36}, \"render\": {\"scheme\": \"rgb2\"}}";
    const std::string b = "{\"render\": {\"scheme\": \"rgb2\"}, \"camera\": {\"height\": 36, \"width\": 64}}";
    EXPECT_EQ(render::settings_hash(render::parse_scene(a, "a.json", "", {}), ""),
              render::settings_hash(render::parse_scene(b, "b.json", "", {}), ""));
}
