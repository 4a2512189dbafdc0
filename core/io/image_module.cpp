// Plateau — the "image" module (io/image_module.h): OpenEXR files through the OpenEXR library,
// PNG files through libpng, and (io/ocio_module.cpp) OpenColorIO. Both writers go through a
// temporary file and a rename.
#include "io/image_module.h"

#include <Imath/half.h>
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfDoubleAttribute.h>
#include <OpenEXR/ImfFloatAttribute.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfIntAttribute.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfStandardAttributes.h>
#include <OpenEXR/ImfStringAttribute.h>
#include <OpenEXR/ImfThreading.h>
#include <png.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <csetjmp>
#include <cstdio>
#include <ctime>
#include <memory>
#include <mutex>
#include <thread>

#include "common/error.h"
#include "common/module.h"
#include "common/parse.h"
#include "io/atomic_file.h"

namespace plateau::io {

namespace {

// ---------------------------------------------------------------- OpenEXR

Imf::Compression exr_method(const std::string& name) {
    static const std::pair<const char*, Imf::Compression> methods[] = {
        {"none", Imf::NO_COMPRESSION},  {"rle", Imf::RLE_COMPRESSION},   {"zips", Imf::ZIPS_COMPRESSION},
        {"zip", Imf::ZIP_COMPRESSION},  {"piz", Imf::PIZ_COMPRESSION},   {"pxr24", Imf::PXR24_COMPRESSION},
        {"b44", Imf::B44_COMPRESSION},  {"b44a", Imf::B44A_COMPRESSION}, {"dwaa", Imf::DWAA_COMPRESSION},
        {"dwab", Imf::DWAB_COMPRESSION}};
    for (const auto& [n, m] : methods)
        if (name == n) return m;
    PLATEAU_CHECK_MSG(false, "exr_compressions() and the OpenEXR methods disagree");
    return Imf::NO_COMPRESSION;
}

int exr_threads(int requested) {
    static std::once_flag once;
    static int count = 0;
    std::call_once(once, [&] {
        count = requested > 0 ? requested : int(std::max(1u, std::thread::hardware_concurrency()));
        Imf::setGlobalThreadCount(count);
    });
    return requested > 0 ? std::min(requested, count) : count;
}

std::string exr_date_now() {
    const std::time_t t = std::time(nullptr);
    std::tm tm{};
    localtime_r(&t, &tm);
    char buf[32];
    std::strftime(buf, sizeof buf, "%Y:%m:%d %H:%M:%S", &tm);
    return buf;
}

void exr_write(const std::string& path, int width, int height, const std::vector<ImageChannel>& channels,
               const std::vector<ImageAttribute>& attributes, const ExrStorage& storage) {
    const ExrCompression compression = parse_exr_compression(storage.compression, path);
    const Imf::Compression method = exr_method(compression.name);
    const auto is_half = [&](const std::string& name) {
        return std::find(storage.half_channels.begin(), storage.half_channels.end(), name) !=
               storage.half_channels.end();
    };
    for (const auto& h : storage.half_channels)
        if (std::none_of(channels.begin(), channels.end(), [&](const ImageChannel& c) { return c.name == h; }))
            throw Error(path + ": half channel '" + h + "' is not a channel of the image");
    TemporaryFile tmp(path);
    try {
        Imf::Header header(width, height);
        header.compression() = method;
        if (compression.zip_level > 0) header.zipCompressionLevel() = compression.zip_level;
        if (compression.dwa_level > 0) header.dwaCompressionLevel() = compression.dwa_level;
        Imf::addCapDate(header, exr_date_now());
        for (const auto& a : attributes) {
            if (a.name.rfind("oiio:", 0) == 0) continue;
            std::visit(
                [&](const auto& v) {
                    using T = std::decay_t<decltype(v)>;
                    if constexpr (std::is_same_v<T, std::string>)
                        header.insert(a.name, Imf::StringAttribute(v));
                    else if constexpr (std::is_same_v<T, int>)
                        header.insert(a.name, Imf::IntAttribute(v));
                    else if constexpr (std::is_same_v<T, float>)
                        header.insert(a.name, Imf::FloatAttribute(v));
                    else
                        header.insert(a.name, Imf::DoubleAttribute(v));
                },
                a.value);
        }
        // Float channels are read in place. OpenEXR writes a slice only in its channel's type, so
        // half channels are converted band by band into one buffer reused for the whole image:
        // a few MB that stay in cache, instead of a fresh plane of halves per channel (fresh
        // pages cost a fault and a clear each, and the halves of a 1080p render are 33 MB).
        std::vector<size_t> half_channels;
        for (size_t c = 0; c < channels.size(); ++c) {
            const bool half = is_half(channels[c].name);
            header.channels().insert(channels[c].name, Imf::Channel(half ? Imf::HALF : Imf::FLOAT));
            if (half) half_channels.push_back(c);
        }
        // 128 rows: a whole number of every compression's line blocks up to 128 (dwab's 256-line
        // blocks span two bands), several blocks per compressing thread.
        constexpr int kBand = 128;
        const size_t w = size_t(width), band_pixels = w * size_t(std::min(kBand, height));
        const std::unique_ptr<Imath::half[]> band(
            new Imath::half[std::max<size_t>(1, half_channels.size() * band_pixels)]);
        Imf::OutputFile file(tmp.path().c_str(), header, exr_threads(storage.threads));
        for (int y0 = 0; y0 < height; y0 += kBand) {
            const int rows = std::min(kBand, height - y0);
            Imf::FrameBuffer fb;
            size_t h = 0;
            for (size_t c = 0; c < channels.size(); ++c) {
                const ImageChannel& ch = channels[c];
                if (h < half_channels.size() && half_channels[h] == c) {
                    Imath::half* out = band.get() + h * band_pixels;
                    fb.insert(ch.name, Imf::Slice::Make(Imf::HALF, out, Imath::V2i(0, y0), width, rows,
                                                        sizeof(Imath::half), sizeof(Imath::half) * w));
                    ++h;
                } else {
                    const size_t xs = ch.stride * sizeof(float);
                    fb.insert(ch.name,
                              Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(const_cast<float*>(ch.data)), xs, xs * w));
                }
            }
            // This band's halves, on all cores: one task per channel and row.
            tbb::parallel_for(size_t(0), half_channels.size() * size_t(rows), [&](size_t k) {
                const ImageChannel& ch = channels[half_channels[k / size_t(rows)]];
                const size_t row = k % size_t(rows);
                Imath::half* out = band.get() + (k / size_t(rows)) * band_pixels + row * w;
                const float* in = ch.data + (size_t(y0) + row) * w * ch.stride;
                for (size_t x = 0; x < w; ++x) out[x] = Imath::half(in[x * ch.stride]);
            });
            file.setFrameBuffer(fb);
            file.writePixels(rows);
        }
    } catch (const Error&) {
        throw;
    } catch (const std::exception& e) {
        throw Error(path + ": cannot write the EXR file: " + e.what());
    }
    tmp.commit();
}

// ---------------------------------------------------------------- PNG

struct PngJob {
    std::FILE* file = nullptr;
    int width = 0, height = 0, nchannels = 0;
    const std::uint8_t* pixels = nullptr;
    png_text* texts = nullptr;
    int ntexts = 0;
    int level = 6, filters = PNG_ALL_FILTERS;
    char error[256] = "";
};

void png_on_error(png_structp png, png_const_charp message) {
    auto* job = static_cast<PngJob*>(png_get_error_ptr(png));
    std::snprintf(job->error, sizeof job->error, "%s", message);
    png_longjmp(png, 1);
}

void png_on_warning(png_structp, png_const_charp) {}

// libpng reports errors by longjmp: no object with a destructor lives in this function.
bool png_write_job(PngJob& job) {
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &job, png_on_error, png_on_warning);
    if (!png) return false;
    png_infop info = png_create_info_struct(png);
    if (!info || setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, info ? &info : nullptr);
        return false;
    }
    png_init_io(png, job.file);
    png_set_compression_level(png, job.level);
    png_set_filter(png, PNG_FILTER_TYPE_BASE, job.filters);
    const int type = job.nchannels == 1   ? PNG_COLOR_TYPE_GRAY
                     : job.nchannels == 2 ? PNG_COLOR_TYPE_GRAY_ALPHA
                     : job.nchannels == 3 ? PNG_COLOR_TYPE_RGB
                                          : PNG_COLOR_TYPE_RGB_ALPHA;
    png_set_IHDR(png, info, png_uint_32(job.width), png_uint_32(job.height), 8, type, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_BASE, PNG_FILTER_TYPE_BASE);
    png_set_sRGB_gAMA_and_cHRM(png, info, PNG_sRGB_INTENT_PERCEPTUAL);
    if (job.ntexts > 0) png_set_text(png, info, job.texts, job.ntexts);
    png_write_info(png, info);
    const size_t stride = size_t(job.width) * size_t(job.nchannels);
    for (int y = 0; y < job.height; ++y) png_write_row(png, job.pixels + size_t(y) * stride);
    png_write_end(png, info);
    png_destroy_write_struct(&png, &info);
    return true;
}

int png_filters(const std::string& name, const std::string& path) {
    static const std::pair<const char*, int> filters[] = {{"adaptive", PNG_ALL_FILTERS}, {"none", PNG_FILTER_NONE},
                                                          {"sub", PNG_FILTER_SUB},       {"up", PNG_FILTER_UP},
                                                          {"average", PNG_FILTER_AVG},   {"paeth", PNG_FILTER_PAETH}};
    for (const auto& [n, f] : filters)
        if (name == n) return f;
    throw Error(path + ": unknown PNG filter '" + name + "' (adaptive, none, sub, up, average, paeth)");
}

void png_write(const std::string& path, int width, int height, int nchannels, std::span<const std::uint8_t> pixels,
               const std::vector<ImageAttribute>& attributes, const PngStorage& storage) {
    PLATEAU_CHECK(nchannels >= 1 && nchannels <= 4);
    PLATEAU_CHECK(pixels.size() == size_t(width) * size_t(height) * size_t(nchannels));
    if (storage.level < 0 || storage.level > 9)
        throw Error(path + ": PNG zlib level " + std::to_string(storage.level) + " is not in 0..9");
    PngJob job;
    job.width = width, job.height = height, job.nchannels = nchannels, job.pixels = pixels.data();
    job.level = storage.level;
    job.filters = png_filters(storage.filter, path);
    // Every attribute as a tEXt chunk, values as text (what OIIO wrote for PNG metadata).
    std::vector<std::string> keys, values;
    keys.emplace_back("oiio:ColorSpace"), values.emplace_back("sRGB");
    for (const auto& a : attributes) {
        if (a.name == "oiio:ColorSpace") continue;
        keys.push_back(a.name);
        values.push_back(std::visit(
            [](const auto& v) -> std::string {
                using T = std::decay_t<decltype(v)>;
                if constexpr (std::is_same_v<T, std::string>)
                    return v;
                else if constexpr (std::is_same_v<T, int>)
                    return std::to_string(v);
                else
                    return format_g17(double(v));
            },
            a.value));
    }
    std::vector<png_text> texts(keys.size());
    for (size_t i = 0; i < keys.size(); ++i) {
        texts[i].compression = PNG_TEXT_COMPRESSION_NONE;
        texts[i].key = keys[i].data();
        texts[i].text = values[i].data();
        texts[i].text_length = values[i].size();
    }
    job.texts = texts.data(), job.ntexts = int(texts.size());
    TemporaryFile tmp(path);
    job.file = std::fopen(tmp.path().c_str(), "wb");
    if (!job.file) throw Error(path + ": cannot open for writing");
    const bool ok = png_write_job(job);
    const bool closed = std::fclose(job.file) == 0;
    if (!ok) throw Error(path + ": cannot write the PNG file: " + (job.error[0] ? job.error : "libpng failed"));
    if (!closed) throw Error(path + ": cannot write the PNG file (disk full?)");
    tmp.commit();
}

const ImageModule kTable = {
    &exr_write,
    &png_write,
    &ocio_impl::config_text,
    &ocio_impl::convert,
    &ocio_impl::display,
    &ocio_impl::description,
    &ocio_impl::image_config_text,
    &ocio_impl::display_image,
};

}  // namespace

}  // namespace plateau::io

PLATEAU_MODULE_EXPORT(image, plateau::io::ImageModule, plateau::io::kTable)
