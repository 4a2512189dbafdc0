// Plateau — image files: the parts without image libraries, and the calls into the modules that
// have them (io/image_module.h).
#include "io/image_io.h"

#include <algorithm>

#include "common/error.h"
#include "common/module.h"
#include "common/parse.h"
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

std::string exr_compression_problem(const std::string& text) {
    try {
        parse_exr_compression(text, "");
    } catch (const Error& e) {
        return std::string(e.what()).substr(2);  // without the empty "what: "
    }
    return "";
}

ExrCompression parse_exr_compression(const std::string& text, const std::string& what) {
    const auto colon = text.find(':');
    ExrCompression c;
    c.name = text.substr(0, colon);
    const auto& names = exr_compressions();
    if (std::find(names.begin(), names.end(), c.name) == names.end()) {
        std::string list;
        for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
        throw Error(what + ": '" + text + "': unknown EXR compression (" + list + ", optionally NAME:LEVEL)");
    }
    if (colon == std::string::npos) return c;
    const std::string level = text.substr(colon + 1);
    if (c.name == "zip" || c.name == "zips") {
        c.zip_level = int(parse_int(level, what + ": '" + text + "': zlib level", 1, 9));
    } else if (c.name == "dwaa" || c.name == "dwab") {
        const double q = parse_double(level, what + ": '" + text + "': DWA level");
        if (!(q > 0 && q <= 1000)) throw Error(what + ": '" + text + "': the DWA level must be in (0, 1000]");
        c.dwa_level = float(q);
    } else {
        throw Error(what + ": '" + text + "': only zip, zips, dwaa and dwab take a level");
    }
    return c;
}

void write_exr(const std::string& path, int width, int height, const std::vector<ImageChannel>& channels,
               const std::vector<ImageAttribute>& attributes, const ExrStorage& storage) {
    PLATEAU_CHECK(width > 0 && height > 0 && !channels.empty());
    modules::table<ImageModule>("image").write_exr(path, width, height, channels, attributes, storage);
}

void write_exr(const std::string& path, const FloatImage& image, const ExrStorage& storage) {
    PLATEAU_CHECK(image.pixels.size() == static_cast<size_t>(image.width) * image.height * image.channels.size());
    std::vector<ImageChannel> channels;
    for (size_t c = 0; c < image.channels.size(); ++c)
        channels.push_back({image.channels[c], image.pixels.data() + c, image.channels.size()});
    write_exr(path, image.width, image.height, channels, image.attributes, storage);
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
