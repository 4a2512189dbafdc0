// Plateau — the tables of the image modules (common/module.h): "image" (OpenEXR, libpng and
// OpenColorIO: everything a command needs to write images) and "oiio" (OpenImageIO, to read
// them). Included by the facades in io/image_io.cpp and io/ocio.cpp and by the modules.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "io/image_io.h"
#include "io/ocio.h"

namespace plateau::io {

struct ImageModule {
    static constexpr std::uint32_t kAbi = 3;
    void (*write_exr)(const std::string& path, int width, int height, const std::vector<ImageChannel>& channels,
                      const std::vector<ImageAttribute>& attributes, const ExrStorage& storage);
    void (*write_png)(const std::string& path, int width, int height, int nchannels,
                      std::span<const std::uint8_t> pixels, const std::vector<ImageAttribute>& attributes,
                      const PngStorage& storage);
    std::string (*ocio_config_text)();
    void (*ocio_convert)(std::span<float> rgb, std::string_view from, std::string_view to);
    void (*ocio_display)(std::span<float> rgb, double exposure_stops, std::string_view from, std::string_view display,
                         std::string_view view);
    std::string (*ocio_description)();
    std::string (*ocio_image_config_text)(const ImageLook& look);
    void (*ocio_display_image)(std::span<float> rgb, const ImageLook& look, std::string_view view,
                               std::string_view from);
};

struct OiioModule {
    static constexpr std::uint32_t kAbi = 1;
    FloatImage (*read_image)(const std::string& path);
};

}  // namespace plateau::io

namespace plateau::io::ocio_impl {
// Inside the "image" module (io/ocio_module.cpp): the functions behind io/ocio.h.
std::string config_text();
void convert(std::span<float> rgb, std::string_view from, std::string_view to);
void display(std::span<float> rgb, double exposure_stops, std::string_view from, std::string_view display,
             std::string_view view);
std::string description();
std::string image_config_text(const ImageLook& look);
void display_image(std::span<float> rgb, const ImageLook& look, std::string_view view, std::string_view from);
}  // namespace plateau::io::ocio_impl
