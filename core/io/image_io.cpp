// Plateau — image files: the parts without image libraries, and the calls into the modules that
// have them (io/image_module.h).
#include "io/image_io.h"

#include "common/error.h"
#include "common/module.h"
#include "io/image_module.h"

namespace plateau::io {

FloatImage::FloatImage(int w, int h, std::vector<std::string> names)
    : width(w),
      height(h),
      channels(std::move(names)),
      pixels(static_cast<size_t>(w) * static_cast<size_t>(h) * channels.size(), 0.0f) {}

int FloatImage::channel_index(const std::string& name) const {
    for (size_t i = 0; i < channels.size(); ++i)
        if (channels[i] == name) return static_cast<int>(i);
    return -1;
}

const ImageAttribute* FloatImage::attribute(const std::string& name) const {
    for (const auto& a : attributes)
        if (a.name == name) return &a;
    return nullptr;
}

const std::vector<std::string>& exr_compressions() {
    static const std::vector<std::string> names = {"zip",  "zips", "piz",  "pxr24", "b44",
                                                   "b44a", "dwaa", "dwab", "rle",   "none"};
    return names;
}

void write_exr(const std::string& path, const FloatImage& image, const ExrStorage& storage) {
    PLATEAU_CHECK(image.pixels.size() == static_cast<size_t>(image.width) * image.height * image.channels.size());
    modules::table<ImageModule>("image").write_exr(path, image, storage);
}

void write_exr(const std::string& path, const FloatImage& image, const std::string& compression) {
    ExrStorage storage;
    storage.compression = compression;
    write_exr(path, image, storage);
}

void write_png(const std::string& path, int width, int height, int nchannels, std::span<const std::uint8_t> pixels,
               const std::vector<ImageAttribute>& attributes, const PngStorage& storage) {
    PLATEAU_CHECK(pixels.size() == static_cast<size_t>(width) * height * nchannels);
    modules::table<ImageModule>("image").write_png(path, width, height, nchannels, pixels, attributes, storage);
}

FloatImage read_image(const std::string& path) { return modules::table<OiioModule>("oiio").read_image(path); }

}  // namespace plateau::io
