// plateau film — reflectance and transmittance of one film: at one point (thickness, angle,
// wavelength), or over ranges and lists of each (a batch, written as CSV or JSON).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>

#include "cli/commands.h"
#include "cli/options.h"
#include "common/error.h"
#include "common/parse.h"
#include "io/atomic_file.h"
#include "optics/film_table.h"
#include "optics/ior.h"
#include "optics/thin_film.h"

namespace plateau::cli {

namespace {
struct FilmOptions {
    std::string thickness, angle = "0", wavelength, ior = "1.33";
    std::string csv, json_file;
    bool json = false;
};

/// Evaluations one batch may ask for (a CSV row is about 180 bytes).
constexpr double kMaxEvaluations = 1e8;

/// A single value, a list "a,b,c" or a range "START:STOP[:STEP]", every value in [lo, hi].
/// A single value is checked as before (`single` gives its message).
std::vector<double> parse_axis(const std::string& text, const std::string& what, double lo, double hi, const char* unit,
                               double (*single)(const std::string&, const std::string&)) {
    if (text.find(':') != std::string::npos) {
        const Range r = parse_range(text, what);
        if (r.start < lo || r.stop > hi)
            throw Error(what + ": '" + text + "': values must be in [" + format_shortest(lo) + ", " +
                        format_shortest(hi) + "] " + unit);
        if ((r.stop - r.start) / r.step + 1 > kMaxEvaluations)
            throw Error(what + ": '" + text + "': more than 1e8 values");
        return r.values();
    }
    if (text.find(',') != std::string::npos) {
        std::vector<double> out;
        for (const auto& item : split_list(text, what)) out.push_back(single(item, what));
        return out;
    }
    return {single(text, what)};
}

void print_single(const FilmOptions& o) {
    const double d = parse_thickness_nm(o.thickness, "--thickness");
    const double a = parse_angle_deg(o.angle, "--angle");
    const double l = parse_wavelength_nm(o.wavelength, "--wavelength");
    const auto ior = optics::IorModel::parse(o.ior, "--ior");
    const double n = ior(l);
    // cos 90° is 6.1e-17 in floating point; the exact grazing case is cos = 0.
    const double ci = a == 90.0 ? 0.0 : std::cos(a * std::numbers::pi / 180.0);
    const auto rt = optics::thin_film(d, ci, n, l);
    if (o.json) {
        nlohmann::ordered_json j;
        j["Rs"] = rt.Rs;
        j["Rp"] = rt.Rp;
        j["Ts"] = rt.Ts;
        j["Tp"] = rt.Tp;
        j["R"] = rt.R();
        j["T"] = rt.T();
        std::printf("%s\n", j.dump(2).c_str());
    } else {
        std::printf("# film d=%s nm, angle=%s deg, lambda=%s nm, n=%s (%s)\n", format_shortest(d).c_str(),
                    format_shortest(a).c_str(), format_shortest(l).c_str(), format_g17(n).c_str(),
                    ior.to_string().c_str());
        std::printf("Rs %.17g\nRp %.17g\nTs %.17g\nTp %.17g\nR  %.17g\nT  %.17g\n", rt.Rs, rt.Rp, rt.Ts, rt.Tp, rt.R(),
                    rt.T());
    }
}

/// Writes the table to `path` through a temporary file ("-" = standard output).
void write_table(const std::string& path, const optics::FilmGrid& grid, const optics::IorModel& ior,
                 optics::FilmTableFormat format) {
    if (path == "-") {
        optics::write_film_table(grid, ior, format,
                                 [](std::string_view s) { std::fwrite(s.data(), 1, s.size(), stdout); });
        std::fflush(stdout);
        return;
    }
    io::TemporaryFile tmp(path);
    std::FILE* f = std::fopen(tmp.path().c_str(), "wb");
    if (!f) throw Error(path + ": cannot open for writing");
    bool ok = true;
    try {
        optics::write_film_table(grid, ior, format, [&](std::string_view s) {
            ok = ok && std::fwrite(s.data(), 1, s.size(), f) == s.size();
        });
    } catch (...) {
        std::fclose(f);
        throw;
    }
    ok = std::fclose(f) == 0 && ok;
    if (!ok) throw Error(path + ": cannot write (disk full?)");
    tmp.commit();
}

int run_film(const FilmOptions& o) {
    const bool batch_axes = o.thickness.find_first_of(":,") != std::string::npos ||
                            o.angle.find_first_of(":,") != std::string::npos ||
                            o.wavelength.find_first_of(":,") != std::string::npos;
    if (!batch_axes && o.csv.empty() && o.json_file.empty()) {
        print_single(o);
        return 0;
    }
    optics::FilmGrid grid;
    grid.thickness_nm = parse_axis(o.thickness, "--thickness", 0, 1e6, "nm", &parse_thickness_nm);
    grid.angle_deg = parse_axis(o.angle, "--angle", 0, 90, "degrees", &parse_angle_deg);
    grid.wavelength_nm = parse_axis(o.wavelength, "--wavelength", 200, 2500, "nm", &parse_wavelength_nm);
    const auto ior = optics::IorModel::parse(o.ior, "--ior");
    if (double(grid.size()) > kMaxEvaluations)
        throw Error("--thickness x --angle x --wavelength: " + std::to_string(grid.size()) +
                    " evaluations, more than 1e8 (give fewer values or larger steps)");
    for (auto [path, what] : {std::pair{o.csv, "--csv"}, std::pair{o.json_file, "--json"}})
        if (!path.empty() && path != "-") check_output_path(path, what);

    const auto t0 = std::chrono::steady_clock::now();
    // Without a file, the table goes to standard output: JSON with --json, CSV otherwise.
    const bool to_stdout = o.csv.empty() && o.json_file.empty();
    if (to_stdout) write_table("-", grid, ior, o.json ? optics::FilmTableFormat::Json : optics::FilmTableFormat::Csv);
    if (!o.csv.empty()) write_table(o.csv, grid, ior, optics::FilmTableFormat::Csv);
    if (!o.json_file.empty()) write_table(o.json_file, grid, ior, optics::FilmTableFormat::Json);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!to_stdout && o.csv != "-" && o.json_file != "-") {
        std::printf("film: %llu evaluations (thickness x angle x wavelength: %zu x %zu x %zu), n = %s, %.3f s\n",
                    static_cast<unsigned long long>(grid.size()), grid.thickness_nm.size(), grid.angle_deg.size(),
                    grid.wavelength_nm.size(), ior.to_string().c_str(), s);
        if (!o.csv.empty()) std::printf("  wrote CSV %s\n", o.csv.c_str());
        if (!o.json_file.empty()) std::printf("  wrote JSON %s\n", o.json_file.c_str());
    }
    return 0;
}
}  // namespace

void register_film(CLI::App& root, Action& chosen) {
    auto* sub = root.add_subcommand(
        "film", "reflectance and transmittance (s, p, unpolarised) of one film, at one point or over ranges");
    auto o = std::make_shared<FilmOptions>();
    sub->add_option("--thickness", o->thickness,
                    "film thickness in nm, 0..1e6: a value, a list a,b,c or a range START:STOP[:STEP]")
        ->required();
    sub->add_option("--angle", o->angle, "angle of incidence in degrees, 0..90 (value, list or range)")
        ->capture_default_str();
    sub->add_option("--wavelength", o->wavelength, "vacuum wavelength in nm, 200..2500 (value, list or range)")
        ->required();
    sub->add_option("--ior", o->ior, "film index: a number (1.33, 4/3), water, or cauchy:A,B (B in nm^2)")
        ->capture_default_str();
    sub->add_option("--csv", o->csv,
                    "write every point as CSV (thickness_nm,angle_deg,wavelength_nm,Rs,Rp,Ts,Tp,R,T; '-' = stdout)")
        ->type_name("FILE");
    auto* json = sub->add_option("--json", o->json_file,
                                 "print a JSON object with keys Rs, Rp, Ts, Tp, R, T; with FILE (or for ranges) a "
                                 "JSON table of every point")
                     ->expected(0, 1)
                     ->type_name("[FILE]");
    sub->callback([&chosen, o, json] {
        o->json = json->count() > 0;
        chosen = [o] { return run_film(*o); };
    });
}

}  // namespace plateau::cli
