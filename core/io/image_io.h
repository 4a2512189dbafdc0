// Plateau — image files. OpenEXR files are written through the OpenEXR library and PNG files
// through libpng (the libraries OpenImageIO itself uses for these formats, without the ~260
// shared libraries OpenImageIO's Debian build loads: docs/design.md §8.1); images are read
// through OpenImageIO, which reads any format. Writers go through a temporary file and rename
// (io/atomic_file.h). Channel lookup is by name: OpenEXR does not preserve channel order (its
// header keeps channels sorted by name; OIIO then reads RGBA and Z first, then undotted names,
// then dotted names grouped by layer).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <variant>
#include <vector>

namespace plateau::io {

/// One metadata entry of an image header ("plateau:scheme" = "rgb2", ...).
struct ImageAttribute {
    std::string name;
    std::variant<std::string, int, float, double> value;
};

/// A float image with named channels, interleaved (pixel-major) storage.
struct FloatImage {
    int width = 0, height = 0;
    std::vector<std::string> channels;
    std::vector<float> pixels;
    std::vector<ImageAttribute> attributes;

    FloatImage() = default;
    FloatImage(int w, int h, std::vector<std::string> names);
    int nchannels() const { return static_cast<int>(channels.size()); }
    float& at(int x, int y, int c) { return pixels[(static_cast<size_t>(y) * width + x) * channels.size() + c]; }
    float at(int x, int y, int c) const { return pixels[(static_cast<size_t>(y) * width + x) * channels.size() + c]; }
    /// Index of a channel by name, or -1.
    int channel_index(const std::string& name) const;
    /// The value of an attribute, or nullptr.
    const ImageAttribute* attribute(const std::string& name) const;
};

/// The EXR compressions Plateau writes, by OpenEXR's names (the same names OIIO uses).
const std::vector<std::string>& exr_compressions();

/// How an OpenEXR file is stored.
struct ExrStorage {
    /// One of exr_compressions(), optionally with a level: "zip:LEVEL" / "zips:LEVEL" (zlib
    /// 1..9, OpenEXR's default 4), "dwaa:LEVEL" / "dwab:LEVEL" (DWA quality, default 45).
    std::string compression = "zip";
    /// Channels stored as 16-bit half floats; all others are 32-bit floats.
    std::vector<std::string> half_channels;
    /// Threads compressing line blocks in parallel (0 = one per hardware thread).
    int threads = 0;
};

/// Writes an OpenEXR file (scan lines, float channels unless listed in storage.half_channels).
/// Attributes named "oiio:*" are not written (they describe OIIO's view of a file). Throws
/// plateau::Error naming the path; leaves nothing behind on failure.
void write_exr(const std::string& path, const FloatImage& image, const ExrStorage& storage);
/// The same with every channel float and `compression`.
void write_exr(const std::string& path, const FloatImage& image, const std::string& compression = "zip");

/// How a PNG is compressed: zlib `level` 0..9 and the row filter ("adaptive" = libpng's
/// per-row choice, or one of none, sub, up, average, paeth). Neither changes a pixel.
struct PngStorage {
    int level = 6;
    std::string filter = "adaptive";
};

/// Writes an 8-bit PNG (1, 3 or 4 channels, interleaved rows top to bottom), tagged sRGB, with
/// the attributes as tEXt chunks.
void write_png(const std::string& path, int width, int height, int nchannels, std::span<const std::uint8_t> pixels,
               const std::vector<ImageAttribute>& attributes = {}, const PngStorage& storage = {});

/// Reads any image OIIO can read as float, with channel names and string/int/float attributes.
FloatImage read_image(const std::string& path);

}  // namespace plateau::io
