#include "cli/options.h"

#include <CLI/CLI.hpp>
#include <cmath>

#include "common/error.h"
#include "common/parse.h"
#include "io/atomic_file.h"

namespace plateau::cli {

namespace {
double in_range(const std::string& text, const std::string& what, double lo, double hi, const char* unit) {
    const double v = parse_double(text, what);
    if (!(v >= lo && v <= hi))
        throw Error(what + ": '" + text + "': must be in [" + format_shortest(lo) + ", " + format_shortest(hi) + "] " +
                    unit);
    return v;
}
}  // namespace

double parse_angle_deg(const std::string& text, const std::string& what) {
    return in_range(text, what, 0.0, 90.0, "degrees");
}

std::vector<double> parse_angles_deg(const std::string& text, const std::string& what) {
    std::vector<double> out;
    for (const auto& item : split_list(text, what)) {
        const double v = parse_double(item, what);
        if (!(v >= 0 && v <= 90)) throw Error(what + ": '" + item + "': angle must be in [0, 90] degrees");
        out.push_back(v);
    }
    return out;
}

double parse_thickness_nm(const std::string& text, const std::string& what) {
    return in_range(text, what, 0.0, 1e6, "nm");
}

std::vector<double> parse_thickness_range(const std::string& text, const std::string& what, size_t max_values) {
    const Range r = parse_range(text, what);
    if (r.start < 0) throw Error(what + ": '" + text + "': thickness must be >= 0 nm");
    if (r.stop > 1e6) throw Error(what + ": '" + text + "': thickness must be <= 1e6 nm");
    // Counted before the values are made: 0:1e6:1e-2 would be 1e8 of them.
    if (const double n = std::floor((r.stop - r.start) / r.step) + 1; n > double(max_values))
        throw Error(what + ": '" + text + "': " + format_shortest(n) + " thicknesses; at most " +
                    std::to_string(max_values) + " are accepted");
    return r.values();
}

double parse_wavelength_nm(const std::string& text, const std::string& what) {
    return in_range(text, what, 200.0, 2500.0, "nm");
}

void add_scheme_options(CLI::App* sub, SchemeOptionText& t) {
    sub->add_option("--illuminant", t.illuminant, "light source: D65, A, E or blackbody:K")->capture_default_str();
    sub->add_option("--observer", t.observer, "colour-matching functions: 1931 (2 deg) or 1964 (10 deg)")
        ->capture_default_str();
    sub->add_option("--ior", t.ior, "film index: a number (1.33, 4/3), water (Daimon & Masumura 2007) or cauchy:A,B")
        ->capture_default_str();
    sub->add_option("--incoherent-above", t.incoherent_above,
                    "films at least this thick (nm) use the incoherent limit (default: off)");
}

spectral::SchemeOptions parse_scheme_options(const SchemeOptionText& t) {
    spectral::SchemeOptions o;
    o.illuminant = colour::Illuminant::parse(t.illuminant, "--illuminant");
    o.observer = colour::parse_observer(t.observer, "--observer");
    o.ior = optics::IorModel::parse(t.ior, "--ior");
    if (!t.incoherent_above.empty())
        o.incoherent_above_nm = parse_thickness_nm(t.incoherent_above, "--incoherent-above");
    return o;
}

std::pair<int, int> parse_size(const std::string& text, const std::string& what, std::pair<int, int> min,
                               std::pair<int, int> max) {
    const auto x = text.find('x');
    if (x == std::string::npos) throw Error(what + ": '" + text + "': expected WIDTHxHEIGHT, e.g. 1200x700");
    const long w = parse_int(text.substr(0, x), what + " (width)", 1, 1000000);
    const long h = parse_int(text.substr(x + 1), what + " (height)", 1, 1000000);
    if (w < min.first || h < min.second || w > max.first || h > max.second)
        throw Error(what + ": '" + text + "': must be between " + std::to_string(min.first) + "x" +
                    std::to_string(min.second) + " and " + std::to_string(max.first) + "x" +
                    std::to_string(max.second));
    return {static_cast<int>(w), static_cast<int>(h)};
}

std::vector<std::string> output_extensions(const std::string& what) {
    // What each output option writes, hence the extension its file name must have.
    static const std::pair<const char*, std::vector<std::string>> table[] = {
        {"--csv", {".csv"}},        {"--json", {".json"}},
        {"--png", {".png"}},        {"--screenshot", {".png"}},
        {"--exr", {".exr"}},        {"--vtp", {".vtp"}},
        {"--export", {".vtp"}},     {"--off", {".off"}},
        {"--ply", {".ply"}},        {"--obj", {".obj"}},
        {"output.exr", {".exr"}},   {"output.png", {".png"}},
        {"output.ocio", {".ocio"}}, {"-o/--output", {".exr", ".png"}},
    };
    for (const auto& [name, exts] : table)
        if (what == name) return exts;
    return {};
}

void check_output_path(const std::string& path, const std::string& what) {
    io::check_writable_destination(path, what, output_extensions(what));
}

}  // namespace plateau::cli
