// A scene validates its scheme when it is parsed and builds it again to render: the scheme's
// table is built once for both (spectral/table_cache.h).
#include <gtest/gtest.h>

#include "render/scene.h"
#include "spectral/table_cache.h"

using namespace plateau;

TEST(SceneTables, SceneWithLutBuildsItsTableOnce) {
    const int before = spectral::table_cache_stats().built;
    const auto s = render::load_preset("hypercube", {"render.scheme=lut:8,9,2400", "camera.width=32", "camera.height=18"});
    EXPECT_EQ(spectral::table_cache_stats().built, before + 1);  // parse_scene validated the scheme
    const auto scheme = render::make_scene_scheme(s, s.scheme);
    EXPECT_EQ(spectral::table_cache_stats().built, before + 1);
    EXPECT_EQ(scheme->name(), "lut:8,9,2400");
}
