// The code-built OCIO config against known values (docs/design.md §9.3; IEC 61966-2-1).
#include "io/ocio.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <vector>

using namespace plateau;

TEST(Ocio, LinearRec709ToXyzMatchesIecPrimaries) {
    std::vector<float> px = {1, 1, 1, 1, 0, 0};
    io::ocio_convert(px, io::kLinearRec709, io::kXYZ_D65);
    EXPECT_NEAR(px[0], 0.9505, 2e-4);
    EXPECT_NEAR(px[1], 1.0000, 2e-4);
    EXPECT_NEAR(px[2], 1.0891, 2e-4);
    EXPECT_NEAR(px[3], 0.4124, 2e-4);
    EXPECT_NEAR(px[4], 0.2126, 2e-4);
    EXPECT_NEAR(px[5], 0.0193, 2e-4);
}

TEST(Ocio, AcesCgRoundTrip) {
    std::vector<float> px = {1, 0, 0};
    io::ocio_convert(px, io::kLinearRec709, io::kACEScg);
    EXPECT_NEAR(px[0], 0.6131, 2e-4);
    EXPECT_NEAR(px[1], 0.0702, 2e-4);
    io::ocio_convert(px, io::kACEScg, io::kLinearRec709);
    EXPECT_NEAR(px[0], 1.0, 1e-4);
    EXPECT_NEAR(px[1], 0.0, 1e-4);
}

TEST(Ocio, DisplayTransformEncodesSrgbWithExposure) {
    // 0.18 → 0.4614 through sRGB/Standard; one stop up doubles the linear value first.
    std::vector<float> px = {0.18f, 0.18f, 0.18f, 0.09f, 0.09f, 0.09f};
    io::ocio_display(std::span<float>(px).first(3), 0.0);
    io::ocio_display(std::span<float>(px).subspan(3), 1.0);
    EXPECT_NEAR(px[0], 0.4614, 5e-4);
    EXPECT_NEAR(px[3], 0.4614, 5e-4);
}

TEST(Ocio, ConfigSerialisesWithItsColourSpaces) {
    const std::string text = io::ocio_config_text();
    for (const char* name : {"lin_rec709", "ACEScg", "CIE-XYZ-D65", "sRGB - Texture", "sRGB - Display"})
        EXPECT_NE(text.find(name), std::string::npos) << name;
    const auto path = std::filesystem::temp_directory_path() / "plateau_test_config.ocio";
    io::write_ocio_config(path.string());
    EXPECT_GT(std::filesystem::file_size(path), 500u);
}

TEST(Ocio, AcesViewPutsMidGreyAtTenPercentAndRollsOffHighlights) {
    // The ACES 1.0 output transforms map scene mid grey 0.18 to 10 % of the display's peak
    // luminance (4.8 of 48 cd/m² in cinema, 10 of 100 cd/m² for SDR video; Academy TB-2014-002,
    // "ACES Version 1.0 User Experience Guidelines"); the video ODT's dim-surround gamma 0.9811
    // makes that 0.1^0.9811 = 0.1045, sRGB-encoded 1.055·0.1045^(1/2.4) − 0.055 = 0.357.
    std::vector<float> px = {0.18f, 0.18f, 0.18f};
    io::ocio_display_image(px, {0.0, false}, io::kViewACES);
    EXPECT_NEAR(px[0], 0.357, 3e-3);
    // Highlights roll off: strictly increasing and still below white at 8 (three stops above 1),
    // where the Standard view has clipped since 1.
    float last = 0;
    for (float v : {0.5f, 1.0f, 2.0f, 4.0f, 8.0f}) {
        std::vector<float> a = {v, v, v}, s = {v, v, v};
        io::ocio_display_image(a, {0.0, false}, io::kViewACES);
        io::ocio_display_image(s, {0.0, false}, io::kViewStandard);
        EXPECT_GT(a[0], last) << v;
        EXPECT_LT(a[0], 0.99f) << v;
        if (v >= 1) {
            EXPECT_GE(s[0], 0.9999f) << v;
        }
        last = a[0];
    }
}

TEST(Ocio, GamutCompressionBringsColoursUpToTheLimitIntoRec709AndKeepsTheRest) {
    // ACES 1.3 reference gamut compression (S-2020-001) in linear Rec.709: a channel at distance
    // d = (max − c)/max ≤ limit from the achromatic axis ends at d ≤ 1 (c ≥ 0); below the
    // threshold nothing changes; the largest channel (the achromatic value) never changes.
    const io::GamutCompression gc;
    for (int c = 0; c < 3; ++c) {
        for (double d : {0.5, 0.8, 0.95, 1.05, gc.limit[c]}) {
            std::vector<float> px = {2.0f, 2.0f, 2.0f};
            px[size_t(c)] = float(2.0 * (1.0 - d));
            // The Standard view (a monotone encoding) with and without the look.
            std::vector<float> on = px, off = px;
            io::ocio_display_image(on, {0.0, true}, io::kViewStandard);
            io::ocio_display_image(off, {0.0, false}, io::kViewStandard);
            if (d <= gc.threshold[c] - 1e-9) {
                EXPECT_EQ(on, off) << "channel " << c << " d " << d;
            } else {
                EXPECT_GE(on[size_t(c)], -1e-5f) << "channel " << c << " d " << d;
                EXPECT_GT(on[size_t(c)], off[size_t(c)]) << "channel " << c << " d " << d;
            }
            for (int k = 0; k < 3; ++k)
                if (k != c) {
                    EXPECT_NEAR(on[size_t(k)], off[size_t(k)], 1e-6) << "channel " << k;
                }
        }
    }
}

TEST(Ocio, ImageConfigAppliesTheImageLookInItsViews) {
    const std::string text = io::ocio_image_config_text({1.5, true});
    EXPECT_NE(text.find("name: plateau_image"), std::string::npos);
    EXPECT_NE(text.find("ACES_GamutComp13"), std::string::npos);
    EXPECT_NE(text.find("exposure +1.5000 stops"), std::string::npos);
    EXPECT_NE(text.find("name: ACES 1.0 - SDR Video, view_transform: ACES 1.0 - SDR Video, display_colorspace: "
                        "sRGB - Display, looks: plateau_image"),
              std::string::npos);
    // The exposure is part of the image's display: +1 stop there equals a doubled input.
    std::vector<float> a = {0.09f, 0.09f, 0.09f}, b = {0.18f, 0.18f, 0.18f};
    io::ocio_display_image(a, {1.0, true}, io::kViewACES);
    io::ocio_display_image(b, {0.0, true}, io::kViewACES);
    EXPECT_NEAR(a[0], b[0], 1e-6);
}
