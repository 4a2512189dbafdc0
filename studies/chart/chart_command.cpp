// plateau chart — interference colour charts: reflected soap-film colour against thickness for
// each sampling scheme and angle, with ΔE00 against the 1 nm reference. Writes CSV, EXR
// (linear values) and PNG (VTK figure through the OCIO sRGB display transform).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include "cli/commands.h"
#include "cli/options.h"
#include "common/error.h"
#include "common/limits.h"
#include "common/parse.h"
#include "common/version.h"
#include "figure.h"
#include "io/atomic_file.h"
#include "io/display_colour.h"
#include "io/image_io.h"
#include "io/ocio.h"
#include "spectral/chart.h"

namespace plateau::cli {

namespace {

struct ChartOptions {
    std::string thickness = "0:1500:1", angles = "0", schemes = "full,rgb2", exposure = "auto";
    SchemeOptionText scheme;
    std::string csv, png, exr;
    std::string size = "1600x900";
};

std::string row_label(const spectral::ChartRow& r) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "%s  %g\xC2\xB0", r.scheme.c_str(), r.angle_deg);
    return buf;
}

/// Linear Rec.709 reflected colours of every row, one row after another, via OCIO.
std::vector<float> reflected_linear_rgb(const spectral::Chart& chart) {
    std::vector<float> xyz;
    for (const auto& row : chart.rows)
        for (const auto& s : row.samples) {
            xyz.push_back(static_cast<float>(s.R.x));
            xyz.push_back(static_cast<float>(s.R.y));
            xyz.push_back(static_cast<float>(s.R.z));
        }
    return io::xyz_to_linear_rec709(xyz);
}

/// Exposure, hue-preserving compression above 1, OCIO sRGB display, 8 bit (io/display_colour.h:
/// the same recipe as `plateau view`).
std::vector<viz::Rgb8> display_colours(const std::vector<float>& rgb, double exposure_stops) {
    const std::vector<std::uint8_t> px = io::display_rgb8(rgb, exposure_stops);
    std::vector<viz::Rgb8> out(px.size() / 3);
    for (size_t i = 0; i < out.size(); ++i) out[i] = {px[3 * i], px[3 * i + 1], px[3 * i + 2]};
    return out;
}

void write_png(const spectral::Chart& chart, const ChartOptions& o, double exposure, bool exposure_auto,
               const std::vector<float>& lin, int width, int height) {
    const auto disp = display_colours(lin, exposure);
    viz::StripPanel strips;
    strips.title = "Reflected colour of a soap film against its thickness";
    strips.x_label = "film thickness (nm)";
    const auto& first = chart.rows.front().samples;
    strips.x_min = first.front().thickness_nm;
    strips.x_max = first.back().thickness_nm;
    size_t offset = 0;
    for (const auto& row : chart.rows) {
        viz::StripPanel::Strip s;
        s.label = row_label(row);
        s.colours.assign(disp.begin() + static_cast<long>(offset),
                         disp.begin() + static_cast<long>(offset + row.samples.size()));
        offset += row.samples.size();
        strips.strips.push_back(std::move(s));
    }
    char note[512];
    std::snprintf(note, sizeof note,
                  "Illuminant %s, %s, film index %s. sRGB display through OpenColorIO; exposure %+.2f stops (x%.2f%s).",
                  chart.options.illuminant.name().c_str(),
                  chart.options.observer == colour::Observer::CIE1931_2deg ? "CIE 1931 2 deg" : "CIE 1964 10 deg",
                  chart.options.ior.to_string().c_str(), exposure, std::exp2(exposure),
                  exposure_auto ? ", auto: 99.5th percentile of the brightest channel -> 1" : "");
    strips.note = note;

    viz::XYPanel de;
    de.title = "Colour difference to the 1 nm reference (CIEDE2000)";
    de.x_label = "film thickness (nm)";
    de.y_label = "dE00 vs full";
    de.x_range = std::pair{strips.x_min, strips.x_max};
    for (const auto& row : chart.rows) {
        if (row.scheme == "full") continue;
        viz::Series s;
        s.label = row_label(row);
        double mean = 0, mx = 0;
        for (const auto& p : row.samples) {
            s.x.push_back(p.thickness_nm);
            s.y.push_back(p.dE00_vs_full);
            mean += p.dE00_vs_full;
            mx = std::max(mx, p.dE00_vs_full);
        }
        mean /= static_cast<double>(row.samples.size());
        char buf[200];
        std::snprintf(buf, sizeof buf, "%s: mean dE00 %.2f, max %.2f", s.label.c_str(), mean, mx);
        de.notes.push_back(buf);
        de.series.push_back(std::move(s));
    }
    viz::Figure fig;
    fig.width = width;
    fig.height = height;
    fig.panels.push_back(strips);
    std::vector<double> weights = {0.62};
    if (!de.series.empty()) {
        fig.panels.push_back(de);
        weights.push_back(0.38);
    } else {
        weights[0] = 1.0;
    }
    fig.weights = weights;
    viz::save_figure_png(fig, o.png);
}

void write_exr(const spectral::Chart& chart, const ChartOptions& o, const std::vector<float>& lin) {
    const int w = static_cast<int>(chart.rows.front().samples.size());
    const int h = static_cast<int>(chart.rows.size());
    // Transmitted colours, converted in one OCIO call as well.
    std::vector<float> tr;
    for (const auto& row : chart.rows)
        for (const auto& s : row.samples)
            for (double v : {s.T.x, s.T.y, s.T.z}) tr.push_back(static_cast<float>(v));
    io::ocio_convert(tr, io::kXYZ_D65, io::kLinearRec709);

    io::FloatImage img(w, h, {"R", "G", "B", "T.R", "T.G", "T.B", "X", "Y", "Z", "dE00"});
    std::string rows;
    for (int y = 0; y < h; ++y) {
        const auto& row = chart.rows[static_cast<size_t>(y)];
        rows += (y ? ";" : "") + row.scheme + "@" + format_shortest(row.angle_deg);
        for (int x = 0; x < w; ++x) {
            const auto& s = row.samples[static_cast<size_t>(x)];
            const size_t i = 3 * (static_cast<size_t>(y) * w + x);
            for (int c = 0; c < 3; ++c) {
                img.at(x, y, c) = lin[i + c];
                img.at(x, y, 3 + c) = tr[i + c];
            }
            img.at(x, y, 6) = static_cast<float>(s.R.x);
            img.at(x, y, 7) = static_cast<float>(s.R.y);
            img.at(x, y, 8) = static_cast<float>(s.R.z);
            img.at(x, y, 9) = static_cast<float>(s.dE00_vs_full);
        }
    }
    const auto& first = chart.rows.front().samples;
    img.attributes = {
        {"plateau:version", std::string(PLATEAU_VERSION_STRING)},
        {"plateau:content", std::string("interference colour chart: x = thickness, y = (scheme, angle) rows; "
                                        "R,G,B reflected and T.* transmitted in linear Rec.709 (lin_rec709), "
                                        "X,Y,Z reflected CIE XYZ (Y=1 for a perfect reflector), dE00 vs full")},
        {"plateau:rows", rows},
        {"plateau:thickness_start_nm", first.front().thickness_nm},
        {"plateau:thickness_stop_nm", first.back().thickness_nm},
        {"plateau:method", chart.method},
        {"plateau:ior", chart.options.ior.to_string()},
        {"oiio:ColorSpace", std::string(io::kLinearRec709)},
    };
    io::write_exr(o.exr, img);
}

int run_chart(const ChartOptions& o) {
    // Validate everything before computing or writing anything.
    const auto thicknesses = parse_thickness_range(o.thickness, "--thickness", limits::kMaxChartThicknesses);
    const auto angles = parse_angles_deg(o.angles, "--angles");
    const auto schemes = spectral::split_scheme_list(o.schemes, "--schemes");
    const auto options = parse_scheme_options(o.scheme);
    for (const auto& s : schemes) spectral::make_scheme(s, options, "--schemes");
    const bool exposure_auto = o.exposure == "auto";
    double exposure = 0;
    if (!exposure_auto) {
        exposure = parse_double(o.exposure, "--exposure");
        if (std::abs(exposure) > 30)
            throw Error("--exposure: '" + o.exposure + "': must be 'auto' or in [-30, 30] stops");
    }
    const auto [width, height] = parse_size(o.size, "--size", {200, 200}, {8000, 8000});
    if (o.csv.empty() && o.png.empty() && o.exr.empty())
        throw Error("no output requested: give at least one of --csv, --png, --exr");
    for (auto [path, what] : {std::pair{o.csv, "--csv"}, std::pair{o.png, "--png"}, std::pair{o.exr, "--exr"}})
        if (!path.empty()) check_output_path(path, what);

    const spectral::Chart chart = spectral::compute_chart(schemes, thicknesses, angles, options);
    // Colour management only for images: a CSV-only chart never loads OpenColorIO.
    const bool images = !o.png.empty() || !o.exr.empty();
    const std::vector<float> lin = images ? reflected_linear_rgb(chart) : std::vector<float>{};
    double used_exposure = exposure;
    if (exposure_auto && images) {
        // Expose on the reference rows when present, so every scheme is shown at the same exposure.
        std::vector<float> ref;
        size_t offset = 0;
        for (const auto& row : chart.rows) {
            const size_t n = 3 * row.samples.size();
            if (row.scheme == "full")
                ref.insert(ref.end(), lin.begin() + static_cast<long>(offset),
                           lin.begin() + static_cast<long>(offset + n));
            offset += n;
        }
        used_exposure = io::auto_exposure_to_unit(ref.empty() ? lin : ref);
    }

    io::OutputGroup group;  // CSV, EXR and PNG appear together or not at all
    if (!o.csv.empty()) io::write_text_file(o.csv, spectral::chart_csv(chart));
    if (!o.exr.empty()) write_exr(chart, o, lin);
    if (!o.png.empty()) write_png(chart, o, used_exposure, exposure_auto, lin, width, height);
    group.commit();

    std::printf("chart: %zu rows x %zu thicknesses (%s)\n", chart.rows.size(), thicknesses.size(),
                chart.method.c_str());
    for (const auto& row : chart.rows) {
        if (row.scheme == "full") continue;
        double mean = 0, mx = 0, at = 0;
        for (const auto& s : row.samples) {
            mean += s.dE00_vs_full;
            if (s.dE00_vs_full > mx) {
                mx = s.dE00_vs_full;
                at = s.thickness_nm;
            }
        }
        mean /= static_cast<double>(row.samples.size());
        std::printf("  %-22s angle %5g deg: dE00 vs full mean %.3f, max %.3f at %g nm\n", row.scheme.c_str(),
                    row.angle_deg, mean, mx, at);
    }
    for (auto [path, what] : {std::pair{o.csv, "CSV"}, std::pair{o.exr, "EXR"}, std::pair{o.png, "PNG"}})
        if (!path.empty()) std::printf("  wrote %s %s\n", what, path.c_str());
    return 0;
}

}  // namespace

void register_chart(CLI::App& root, Action& chosen) {
    auto* sub =
        root.add_subcommand("chart", "interference colour chart: film colour against thickness per scheme and angle");
    auto o = std::make_shared<ChartOptions>();
    sub->add_option("--thickness", o->thickness, "thicknesses START:STOP:STEP in nm")->capture_default_str();
    sub->add_option("--angles", o->angles, "angles of incidence in degrees, comma-separated")->capture_default_str();
    sub->add_option("--schemes", o->schemes, "sampling schemes, comma-separated (see 'plateau schemes')")
        ->capture_default_str();
    add_scheme_options(sub, o->scheme);
    sub->add_option("--exposure", o->exposure, "PNG exposure in stops, or 'auto'")->capture_default_str();
    sub->add_option("--size", o->size, "PNG size WIDTHxHEIGHT in pixels")->capture_default_str();
    sub->add_option("--csv", o->csv, "write the chart as CSV");
    sub->add_option("--png", o->png, "write the chart as PNG (VTK figure, OCIO sRGB display)");
    sub->add_option("--exr", o->exr, "write linear values as OpenEXR");
    sub->callback([&chosen, o] { chosen = [o] { return run_chart(*o); }; });
}

}  // namespace plateau::cli
