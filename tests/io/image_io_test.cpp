#include "io/image_io.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "common/error.h"
#include "io/atomic_file.h"

using namespace plateau;
namespace fs = std::filesystem;

namespace {
fs::path scratch(const std::string& name) {
    const fs::path dir = fs::temp_directory_path() / ("plateau_io_test_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    return dir / name;
}
}  // namespace

TEST(ImageIo, ExrRoundTripsChannelsByNameAndMetadata) {
    io::FloatImage img(4, 3, {"R", "G", "B", "thickness_nm", "S0.550,000000nm"});
    for (int y = 0; y < 3; ++y)
        for (int x = 0; x < 4; ++x)
            for (int c = 0; c < 5; ++c) img.at(x, y, c) = float(100 * c + 10 * y + x);
    img.attributes.push_back({"plateau:scheme", std::string("rgb2")});
    img.attributes.push_back({"plateau:nodes", 6});
    img.attributes.push_back({"plateau:exposure", 1.5f});
    img.attributes.push_back({"plateau:time_s", 0.125});
    const auto path = scratch("rt.exr").string();
    io::write_exr(path, img);
    const auto back = io::read_image(path);
    ASSERT_EQ(back.width, 4);
    for (const auto& name : img.channels) {
        const int a = img.channel_index(name), b = back.channel_index(name);
        ASSERT_GE(b, 0) << name;
        for (int y = 0; y < 3; ++y)
            for (int x = 0; x < 4; ++x) EXPECT_EQ(back.at(x, y, b), img.at(x, y, a)) << name;
    }
    ASSERT_NE(back.attribute("plateau:scheme"), nullptr);
    EXPECT_EQ(std::get<std::string>(back.attribute("plateau:scheme")->value), "rgb2");
    EXPECT_EQ(std::get<int>(back.attribute("plateau:nodes")->value), 6);
    EXPECT_EQ(std::get<double>(back.attribute("plateau:time_s")->value), 0.125);
}

TEST(ImageIo, FailedWriteLeavesNoFileBehind) {
    // Writing into a directory that does not exist fails with an error naming the path and
    // leaves neither the target nor a temporary file.
    const fs::path missing = scratch("no_such_dir") / "out.exr";
    io::FloatImage img(2, 2, {"R", "G", "B"});
    EXPECT_THROW(io::write_exr(missing.string(), img), Error);
    EXPECT_FALSE(fs::exists(missing));
    EXPECT_FALSE(fs::exists(missing.parent_path()));
}

TEST(ImageIo, TemporaryFileIsRemovedUnlessCommitted) {
    const auto target = scratch("t.txt").string();
    std::string temp;
    {
        io::TemporaryFile tmp(target);
        temp = tmp.path();
        std::FILE* f = std::fopen(temp.c_str(), "w");
        std::fputs("partial", f);
        std::fclose(f);
        EXPECT_NE(temp, target);
        EXPECT_EQ(fs::path(temp).parent_path(), fs::path(target).parent_path());
    }
    EXPECT_FALSE(fs::exists(temp));
    EXPECT_FALSE(fs::exists(target));
    io::write_text_file(target, "done\n");
    EXPECT_EQ(fs::file_size(target), 5u);
}

TEST(ImageIo, PngWrittenWithLibpngReadsBackThroughOiio) {
    std::vector<std::uint8_t> px(8 * 2 * 3, 200);
    const auto path = scratch("p.png").string();
    io::write_png(path, 8, 2, 3, px);
    const auto back = io::read_image(path);
    EXPECT_EQ(back.width, 8);
    EXPECT_EQ(back.nchannels(), 3);
    EXPECT_NEAR(back.at(3, 1, 2), 200.0f / 255.0f, 1e-6);
}
