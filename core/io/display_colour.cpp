#include "io/display_colour.h"

#include <algorithm>
#include <cmath>

#include "common/error.h"
#include "common/statistics.h"
#include "io/ocio.h"

namespace plateau::io {

std::vector<float> xyz_to_linear_rec709(std::span<const float> xyz) {
    PLATEAU_CHECK(xyz.size() % 3 == 0);
    std::vector<float> rgb(xyz.begin(), xyz.end());
    ocio_convert(rgb, kXYZ_D65, kLinearRec709);
    return rgb;
}

double auto_exposure_to_unit(std::span<const float> rgb, double percentile) {
    std::vector<float> peaks;
    peaks.reserve(rgb.size() / 3);
    for (size_t i = 0; i + 2 < rgb.size(); i += 3) peaks.push_back(std::max({rgb[i], rgb[i + 1], rgb[i + 2]}));
    if (peaks.empty()) return 0;
    const double p = select_percentile(std::span<float>(peaks), percentile);
    return p > 1e-6 ? std::log2(1.0 / p) : 0.0;
}

std::vector<std::uint8_t> display_rgb8(std::vector<float> rgb, double exposure_stops) {
    PLATEAU_CHECK(rgb.size() % 3 == 0);
    const float gain = static_cast<float>(std::exp2(exposure_stops));
    for (size_t i = 0; i + 2 < rgb.size(); i += 3) {
        float m = 0;
        for (int c = 0; c < 3; ++c) {
            rgb[i + c] = std::max(0.0f, rgb[i + c] * gain);
            m = std::max(m, rgb[i + c]);
        }
        if (m > 1.0f)
            for (int c = 0; c < 3; ++c) rgb[i + c] /= m;
    }
    ocio_display(rgb, 0.0);
    std::vector<std::uint8_t> out(rgb.size());
    for (size_t i = 0; i < rgb.size(); ++i)
        out[i] = static_cast<std::uint8_t>(std::lround(std::clamp(rgb[i], 0.0f, 1.0f) * 255.0f));
    return out;
}

}  // namespace plateau::io
