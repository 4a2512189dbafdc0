// The AOVs (render/aov.h): one enumerator and one case each, names users type unchanged, every
// AOV in the scene-file reference.
#include "render/aov.h"

#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>

using namespace plateau::render;

TEST(Aovs, NamesAreTheDocumentedOnesInChannelOrder) {
    EXPECT_EQ(aov_names(), (std::vector<std::string>{"thickness_nm", "hits", "depth", "film_id", "normal"}));
    EXPECT_EQ(aov_name_list(), "thickness_nm, hits, depth, film_id, normal");
    EXPECT_EQ(aov_channel_names(Aov::Normal), (std::vector<std::string>{"normal.X", "normal.Y", "normal.Z"}));
    EXPECT_EQ(aov_channel_names(Aov::Depth), (std::vector<std::string>{"depth"}));
    std::set<std::string> seen;
    for (Aov a : all_aovs()) {
        const AovValues v = evaluate_aov(a, {});
        EXPECT_TRUE(seen.insert(std::string(v.name)).second) << v.name;
        EXPECT_EQ(find_aov(v.name), a);
        EXPECT_FALSE(v.meaning.empty()) << v.name;
        EXPECT_TRUE(v.channels == 1 || v.channels == 3) << v.name;
    }
    EXPECT_FALSE(find_aov("albedo"));
}

TEST(Aovs, ReadTheFirstHitAndMarkMisses) {
    FirstHit hit;
    hit.hits = 3, hit.any = true, hit.depth = 2.5, hit.film = 17, hit.normal = {0, 0.6, 0.8}, hit.thickness_nm = 412;
    EXPECT_EQ(evaluate_aov(Aov::ThicknessNm, hit).value[0], 412.0f);
    EXPECT_EQ(evaluate_aov(Aov::Hits, hit).value[0], 3.0f);
    EXPECT_EQ(evaluate_aov(Aov::Depth, hit).value[0], 2.5f);
    EXPECT_EQ(evaluate_aov(Aov::FilmId, hit).value[0], 17.0f);
    EXPECT_EQ(evaluate_aov(Aov::Normal, hit).value, (std::array<float, 3>{0.0f, 0.6f, 0.8f}));
    const FirstHit miss;  // a ray that crosses no film
    EXPECT_EQ(evaluate_aov(Aov::FilmId, miss).value[0], -1.0f);
    EXPECT_EQ(evaluate_aov(Aov::Hits, miss).value[0], 0.0f);
    EXPECT_EQ(evaluate_aov(Aov::Depth, miss).value[0], 0.0f);
    EXPECT_EQ(evaluate_aov(Aov::Normal, miss).value, (std::array<float, 3>{0, 0, 0}));
}

TEST(Aovs, EveryAovIsInTheSceneFileReference) {
    // README.md and docs/render.md list the AOVs in their `output.aovs` row.
    for (const char* doc : {"/../README.md", "/../docs/render.md"}) {
        std::ifstream in(std::string(PLATEAU_DATA_DIR) + doc);
        ASSERT_TRUE(in) << doc;
        std::string line, row;
        while (std::getline(in, line))
            if (line.starts_with("| `output.aovs`")) row = line;
        ASSERT_FALSE(row.empty()) << doc << " has no output.aovs row";
        for (const auto& name : aov_names())
            EXPECT_NE(row.find("`" + name + "`"), std::string::npos) << doc << " does not list " << name;
    }
}
