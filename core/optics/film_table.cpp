#include "optics/film_table.h"

#include <tbb/parallel_pipeline.h>

#include <charconv>
#include <cmath>
#include <mutex>
#include <numbers>
#include <string>
#include <thread>

#include "common/error.h"
#include "optics/thin_film.h"

namespace plateau::optics {

namespace {

constexpr std::uint64_t kBlockRows = 8192;

void append_number(std::string& out, double v) {
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    PLATEAU_CHECK(r.ec == std::errc());
    out.append(buf, r.ptr);
}

struct Block {
    std::uint64_t first = 0, count = 0;
    std::string text;
};

}  // namespace

const std::vector<std::string_view>& film_table_columns() {
    static const std::vector<std::string_view> c = {"thickness_nm", "angle_deg", "wavelength_nm", "Rs", "Rp",
                                                    "Ts",           "Tp",        "R",             "T"};
    return c;
}

void write_film_table(const FilmGrid& grid, const IorModel& ior, FilmTableFormat format,
                      const std::function<void(std::string_view)>& sink) {
    const bool json = format == FilmTableFormat::Json;
    const std::uint64_t total = grid.size();
    const size_t na = grid.angle_deg.size(), nl = grid.wavelength_nm.size();
    // Per wavelength its index, per angle its cosine (cos 90° is 6.1e-17 in floating point; the
    // exact grazing case is cos = 0), as the single-point command computes them.
    std::vector<double> n(nl), cos_i(na);
    for (size_t k = 0; k < nl; ++k) n[k] = ior(grid.wavelength_nm[k]);
    for (size_t j = 0; j < na; ++j)
        cos_i[j] = grid.angle_deg[j] == 90.0 ? 0.0 : std::cos(grid.angle_deg[j] * std::numbers::pi / 180.0);

    std::string head;
    if (json) {
        head = "{\n  \"columns\": [";
        for (size_t c = 0; c < film_table_columns().size(); ++c)
            head += std::string(c ? ", \"" : "\"") + std::string(film_table_columns()[c]) + "\"";
        head += "],\n  \"ior\": \"" + ior.to_string() + "\",\n  \"count\": " + std::to_string(total) +
                ",\n  \"rows\": [";
    } else {
        for (size_t c = 0; c < film_table_columns().size(); ++c)
            head += std::string(c ? "," : "") + std::string(film_table_columns()[c]);
        head += "\n";
    }
    sink(head);

    // The grid values are formatted once; text buffers are reused (a fresh multi-megabyte buffer
    // per block would be fresh pages from the kernel every time).
    const auto formatted = [](const std::vector<double>& v) {
        std::vector<std::string> out(v.size());
        for (size_t i = 0; i < v.size(); ++i) append_number(out[i], v[i]);
        return out;
    };
    const auto d_text = formatted(grid.thickness_nm), a_text = formatted(grid.angle_deg),
               l_text = formatted(grid.wavelength_nm);
    std::mutex pool_mutex;
    std::vector<std::string> pool;
    std::uint64_t next = 0;
    const size_t tokens = 4 * std::max(1u, std::thread::hardware_concurrency());
    tbb::parallel_pipeline(
        tokens,
        tbb::make_filter<void, Block>(tbb::filter_mode::serial_in_order,
                                      [&](tbb::flow_control& fc) {
                                          Block b;
                                          if (next >= total) {
                                              fc.stop();
                                              return b;
                                          }
                                          b.first = next;
                                          b.count = std::min(kBlockRows, total - next);
                                          next += b.count;
                                          std::lock_guard lock(pool_mutex);
                                          if (!pool.empty()) {
                                              b.text = std::move(pool.back());
                                              pool.pop_back();
                                          }
                                          return b;
                                      }) &
            tbb::make_filter<Block, Block>(
                tbb::filter_mode::parallel,
                [&](Block b) {
                    b.text.clear();
                    b.text.reserve(size_t(b.count) * 200);
                    for (std::uint64_t r = b.first; r < b.first + b.count; ++r) {
                        const size_t k = size_t(r % nl), j = size_t((r / nl) % na), i = size_t(r / (nl * na));
                        const auto rt = thin_film(grid.thickness_nm[i], cos_i[j], n[k], grid.wavelength_nm[k]);
                        if (json) b.text += r ? ",\n    [" : "\n    [";
                        b.text += d_text[i];
                        b.text += ',';
                        b.text += a_text[j];
                        b.text += ',';
                        b.text += l_text[k];
                        for (double v : {rt.Rs, rt.Rp, rt.Ts, rt.Tp, rt.R(), rt.T()}) {
                            b.text += ',';
                            append_number(b.text, v);
                        }
                        b.text += json ? "]" : "\n";
                    }
                    return b;
                }) &
            tbb::make_filter<Block, void>(tbb::filter_mode::serial_in_order, [&](Block b) {
                sink(b.text);
                std::lock_guard lock(pool_mutex);
                pool.push_back(std::move(b.text));
            }));
    if (json) sink("\n  ]\n}\n");
}

}  // namespace plateau::optics
