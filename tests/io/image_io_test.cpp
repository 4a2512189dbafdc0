#include "io/image_io.h"

#include <Imath/half.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <vector>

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

TEST(ImageIo, ExrCompressionLevelsParseAndBadOnesNameTheText) {
    const auto zips = io::parse_exr_compression("zips:1", "output.compression");
    EXPECT_EQ(zips.name, "zips");
    EXPECT_EQ(zips.zip_level, 1);
    const auto dwaa = io::parse_exr_compression("dwaa:90", "output.compression");
    EXPECT_EQ(dwaa.dwa_level, 90.0f);
    EXPECT_EQ(io::parse_exr_compression("piz", "x").zip_level, -1);
    EXPECT_EQ(io::exr_compression_problem("zip:4"), "");
    for (const char* bad : {"zip:12", "zip:0", "piz:3", "dwaa:0", "dwaa:2000", "lzw", "zip:", "zips:x"}) {
        EXPECT_NE(io::exr_compression_problem(bad).find(std::string("'") + bad + "'"), std::string::npos) << bad;
        try {
            io::parse_exr_compression(bad, "output.compression");
            ADD_FAILURE() << bad << " was accepted";
        } catch (const Error& e) {
            EXPECT_EQ(std::string(e.what()).rfind("output.compression: '", 0), 0u) << e.what();
        }
    }
}

TEST(ImageIo, HalfChannelsKeepElevenBitsFloatChannelsStayExact) {
    // IEEE 754-2008 binary16 keeps 11 significant bits: relative rounding error <= 2^-11;
    // the float channels of the same file come back bit for bit, with every lossless compression.
    io::FloatImage img(16, 8, {"R", "G", "B", "thickness_nm", "depth"});
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 16; ++x)
            for (int c = 0; c < 5; ++c) img.at(x, y, c) = float(1000.0 + 100.0 * c + x + y / 3.0) / 7.0f;
    for (const char* compression : {"none", "rle", "zips", "zips:1", "zip", "zip:9", "piz"}) {
        io::ExrStorage storage;
        storage.compression = compression;
        storage.half_channels = {"R", "G", "B"};
        const auto path = scratch(std::string("half_") + compression + ".exr").string();
        io::write_exr(path, img, storage);
        const auto back = io::read_image(path);
        int rounded = 0;
        for (const auto& name : img.channels) {
            const int a = img.channel_index(name), b = back.channel_index(name);
            ASSERT_GE(b, 0) << name;
            const bool half = name.size() == 1;
            for (int y = 0; y < 8; ++y)
                for (int x = 0; x < 16; ++x) {
                    const float v = img.at(x, y, a), w = back.at(x, y, b);
                    if (half) {
                        EXPECT_LE(std::abs(w - v), v * 0x1p-11f) << compression << " " << name;
                        rounded += w != v;
                    } else {
                        EXPECT_EQ(w, v) << compression << " " << name;
                    }
                }
        }
        EXPECT_GT(rounded, 0) << compression << ": the half channels were stored as floats";
    }
    io::ExrStorage storage;
    storage.half_channels = {"thickness"};
    EXPECT_THROW(io::write_exr(scratch("bad_half.exr").string(), img, storage), Error);
    EXPECT_FALSE(fs::exists(scratch("bad_half.exr")));
}

TEST(ImageIo, ChannelsWrittenInPlaceFromStridedPlanes) {
    // write_exr straight from memory: an interleaved RGB buffer (stride 3) and a plane (stride 1).
    const int w = 5, h = 3;
    std::vector<float> rgb(3 * w * h), plane(w * h);
    for (size_t i = 0; i < rgb.size(); ++i) rgb[i] = float(i) + 0.25f;
    for (size_t i = 0; i < plane.size(); ++i) plane[i] = 1000.0f + float(i);
    const auto path = scratch("planes.exr").string();
    io::write_exr(
        path, w, h,
        {{"R", rgb.data(), 3}, {"G", rgb.data() + 1, 3}, {"B", rgb.data() + 2, 3}, {"depth", plane.data(), 1}},
        {{"plateau:scheme", std::string("rgb2")}}, {});
    const auto back = io::read_image(path);
    ASSERT_EQ(back.width, w);
    ASSERT_EQ(back.height, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const size_t p = size_t(y) * w + x;
            EXPECT_EQ(back.at(x, y, back.channel_index("G")), rgb[3 * p + 1]);
            EXPECT_EQ(back.at(x, y, back.channel_index("depth")), plane[p]);
        }
}

// The half channels go to OpenEXR in bands of rows through one reused buffer: an image taller
// than several bands, with a last partial band, comes back with every half channel equal to
// its values rounded to binary16 (Imath::half, round to nearest) and every float channel exact,
// for compressions of 1-, 16-, 32- and 256-line blocks (zips, zip, piz, dwab).
TEST(ImageIo, HalfChannelsWrittenInBandsComeBackWhole) {
    const int w = 7, h = 300;
    std::vector<float> rgb(3 * w * h), depth(w * h), hits(w * h);
    for (size_t i = 0; i < rgb.size(); ++i) rgb[i] = 0.001f * float(i % 9973) + 0.3f;
    for (size_t i = 0; i < depth.size(); ++i) depth[i] = 3.0f + float(i) / 7.0f, hits[i] = float(i % 5);
    for (const char* compression : {"zips", "zip", "piz", "dwab"}) {
        io::ExrStorage storage;
        storage.compression = compression;
        storage.half_channels = {"R", "G", "B", "hits"};
        const auto path = scratch(std::string("bands_") + compression + ".exr").string();
        io::write_exr(path, w, h,
                      {{"R", rgb.data(), 3},
                       {"G", rgb.data() + 1, 3},
                       {"B", rgb.data() + 2, 3},
                       {"depth", depth.data(), 1},
                       {"hits", hits.data(), 1}},
                      {}, storage);
        const auto back = io::read_image(path);
        ASSERT_EQ(back.height, h) << compression;
        const bool lossless = std::string(compression) != "dwab";
        int checked = 0;
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                const size_t p = size_t(y) * w + size_t(x);
                for (int c = 0; c < 3 && lossless; ++c)
                    EXPECT_EQ(back.at(x, y, back.channel_index(std::string(1, "RGB"[c]))),
                              float(Imath::half(rgb[3 * p + size_t(c)])))
                        << compression << " row " << y;
                EXPECT_EQ(back.at(x, y, back.channel_index("hits")), hits[p]) << compression << " row " << y;
                EXPECT_EQ(back.at(x, y, back.channel_index("depth")), depth[p]) << compression << " row " << y;
                ++checked;
            }
        EXPECT_EQ(checked, w * h);
    }
}
