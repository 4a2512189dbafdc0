// plateau study images — render time against per-pixel ΔE00 on whole images, per scheme.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "cli/mpi_session.h"
#include "cli/options.h"
#include "common/error.h"
#include "common/limits.h"
#include "common/parse.h"
#include "common/statistics.h"
#include "figure.h"
#include "io/atomic_file.h"
#include "io/image_io.h"
#include "render/auto_scheme.h"
#include "render/distributed.h"
#include "render/image_study.h"
#include "render/output.h"

namespace plateau::cli {

namespace fs = std::filesystem;

namespace {

struct ImagesOptions {
    std::string scene, preset, schemes = "rgb1,rgb2,uniform8,uniform16,gauss8,wavenumber16,hero8,lut,fourier-table";
    std::string size = "960x540", csv, json, png, heatmaps, shortcuts = "none";
    std::vector<std::string> sets;
    int repeats = 3;
    double heat_max = 5;
};

std::string safe_name(std::string s) {
    for (char& c : s)
        if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_') c = '_';
    return s;
}

int run_images(const ImagesOptions& o) {
    std::vector<std::string> sets = o.sets;
    const auto [width, height] = parse_size(o.size, "--size", {1, 1}, {16384, 16384});
    sets.push_back("camera.width=" + std::to_string(width));
    sets.push_back("camera.height=" + std::to_string(height));
    if (o.repeats < 1 || o.repeats > 100)
        throw Error("--repeats: '" + std::to_string(o.repeats) + "': must be in [1, 100]");
    if (!(o.heat_max > 0)) throw Error("--heat-max: must be > 0");
    const render::SceneSettings s = render::load_scene_or_preset(o.scene, o.preset, sets);
    const auto schemes = spectral::split_scheme_list(o.schemes, "--schemes");
    const auto shortcuts = render::parse_shortcut_list(o.shortcuts, "--shortcuts");
    {
        // The study's renders must fit in memory: colour only (render/image_study.h), with the
        // reference held beside each scheme's render and, when shortcuts are measured, two more
        // (with and without one); a render is made while the one it replaces is still held. Each
        // scheme's ΔE map (a float per pixel) is kept for the report, one more is being made, and a
        // heat map's RGB bytes (3 per pixel).
        render::RenderSettings study = s.render;
        study.aovs.clear();
        study.spectral = false;
        // Measuring skip_unused_aovs renders every AOV plane without it: counted for every result.
        if (std::find(shortcuts.begin(), shortcuts.end(), "skip_unused_aovs") != shortcuts.end())
            study.shortcuts.skip_unused_aovs = false;
        render::RenderMemoryPlan plan;
        plan.gathered = mpi::active() && mpi::size() > 1;
        plan.held_results = shortcuts.empty() ? 2 : 4;
        const double pixels = double(s.camera.width) * double(s.camera.height);
        limits::check_memory(render::render_memory_bytes(s.camera.width, s.camera.height, study, 0, plan) +
                                 pixels * sizeof(float) * double(schemes.size() + 1) + pixels * 3,
                             "the study (" + o.size + ", " + std::to_string(schemes.size()) + " schemes)");
    }
    // All the schemes are checked before any render (a table-building scheme builds its table here,
    // after the memory check, so a study that cannot fit says so at once).
    for (const auto& spec : schemes) render::validate_scene_scheme(s, spec);
    for (auto [p, what] : {std::pair{o.csv, "--csv"}, std::pair{o.json, "--json"}, std::pair{o.png, "--png"}})
        if (!p.empty()) check_output_path(p, what);
    if (!o.heatmaps.empty()) {
        std::error_code ec;
        fs::create_directories(o.heatmaps, ec);
        if (ec) throw Error("--heatmaps: '" + o.heatmaps + "': cannot create the directory: " + ec.message());
    }

    const render::BuiltScene b = render::build_scene(s);
    // Under MPI every render is split across the ranks by tiles (render/distributed.h); the
    // times are then the wall times of the distributed renders.
    const render::ImageStudy st = render::run_image_study(
        s, b, schemes, o.repeats,
        [](const render::CameraSettings& c, const render::FilmScene& f, const spectral::Scheme& sc,
           const render::RenderSettings& rs) { return render_distributed(c, f, sc, rs); },
        shortcuts);
    if (!mpi::is_root()) return 0;

    std::printf("study images: %s, %dx%d, exposure %+.2f stops, %d repeat(s)%s; reference full: %.3f s\n",
                st.scene.c_str(), st.width, st.height, st.exposure_stops, o.repeats,
                mpi::active() && mpi::size() > 1 ? (", " + std::to_string(mpi::size()) + " MPI ranks").c_str() : "",
                st.reference.median_time_s);
    std::printf("  %-26s %6s %10s %9s %8s %8s %8s %8s\n", "scheme", "nodes", "time (s)", "speed-up", "mean", "p95",
                "p99", "max dE00");
    std::string csv = "scheme,nodes,median_time_s,speedup_vs_full,dE00_mean,dE00_p95,dE00_p99,dE00_max,pixels\n";
    nlohmann::ordered_json j;
    j["scene"] = st.scene;
    j["width"] = st.width;
    j["height"] = st.height;
    j["exposure_stops"] = st.exposure_stops;
    j["repeats"] = o.repeats;
    j["reference"] = {{"scheme", "full"}, {"nodes", st.reference.nodes}, {"median_time_s", st.reference.median_time_s}};
    j["schemes"] = nlohmann::json::array();
    viz::XYPanel pareto;
    pareto.title = "Render time against image error (" + s.name + ", " + o.size + ")";
    pareto.x_label = "p99 dE00 against full (log)";
    pareto.y_label = "render time (s, log)";
    pareto.log_x = pareto.log_y = true;
    size_t colour = 0;
    for (const auto& e : st.entries) {
        const double speedup = st.reference.median_time_s / e.median_time_s;
        std::printf("  %-26s %6zu %10.3f %8.1fx %8.3f %8.3f %8.3f %8.3f\n", e.scheme.c_str(), e.nodes, e.median_time_s,
                    speedup, e.dE00.mean, e.dE00.p95, e.dE00.p99, e.dE00.max);
        char buf[512];
        const bool quote = e.scheme.find(',') != std::string::npos;
        std::snprintf(buf, sizeof buf, "%s%s%s,%zu,%.6g,%.4g,%.6g,%.6g,%.6g,%.6g,%zu\n", quote ? "\"" : "",
                      e.scheme.c_str(), quote ? "\"" : "", e.nodes, e.median_time_s, speedup, e.dE00.mean, e.dE00.p95,
                      e.dE00.p99, e.dE00.max, e.dE00.count);
        csv += buf;
        j["schemes"].push_back(
            {{"scheme", e.scheme},
             {"nodes", e.nodes},
             {"times_s", e.times_s},
             {"median_time_s", e.median_time_s},
             {"speedup_vs_full", speedup},
             {"dE00", {{"mean", e.dE00.mean}, {"p95", e.dE00.p95}, {"p99", e.dE00.p99}, {"max", e.dE00.max}}}});
        viz::Series pt;
        pt.label = e.scheme;
        pt.x = {std::max(e.dE00.p99, 1e-4)};
        pt.y = {e.median_time_s};
        viz::series_style(colour++, pt);
        pt.style = viz::Series::Style::Points;
        pt.width = 14;
        pareto.series.push_back(pt);
        if (!o.heatmaps.empty()) {
            const std::string path = (fs::path(o.heatmaps) / ("dE00_" + safe_name(e.scheme) + ".png")).string();
            io::write_png(
                path, st.width, st.height, 3, render::heat_map_rgb(e.dE00_map, o.heat_max),
                {{"plateau:content", "per-pixel CIEDE2000 of " + e.scheme +
                                         " against full; black 0, pale yellow >= " + format_shortest(o.heat_max)}});
        }
    }
    if (!st.shortcuts.empty()) {
        std::printf(
            "shortcuts, each switched off alone (time saved = time without it - time with it; dE00 added = per-pixel\n"
            "dE00 of the image with it against the image without it):\n");
        std::printf("  %-26s %-20s %9s %9s %9s %7s %9s %9s %9s %10s %9s\n", "scheme", "shortcut", "with (s)", "w/o (s)",
                    "saved (s)", "saved", "changed", "mean dE00", "max dE00", "max |dY|", "stopped");
        j["shortcuts"] = nlohmann::json::array();
        for (const auto& e : st.shortcuts) {
            const double pct = e.time_without_s > 0 ? 100.0 * e.saved_s() / e.time_without_s : 0.0;
            std::printf("  %-26s %-20s %9.3f %9.3f %9.3f %6.1f%% %9zu %9.2e %9.2e %10.2e %9lld\n", e.scheme.c_str(),
                        e.shortcut.c_str(), e.time_with_s, e.time_without_s, e.saved_s(), pct, e.pixels_changed,
                        e.dE00.mean, e.dE00.max, e.max_abs_dY, e.terminated_rays);
            j["shortcuts"].push_back(
                {{"scheme", e.scheme},
                 {"shortcut", e.shortcut},
                 {"time_with_s", e.time_with_s},
                 {"time_without_s", e.time_without_s},
                 {"saved_s", e.saved_s()},
                 {"pixels_changed", e.pixels_changed},
                 {"max_abs_dY", e.max_abs_dY},
                 {"terminated_rays", e.terminated_rays},
                 {"dE00_added",
                  {{"mean", e.dE00.mean}, {"p95", e.dE00.p95}, {"p99", e.dE00.p99}, {"max", e.dE00.max}}}});
        }
    }
    viz::Series ref;
    ref.label = "full (reference)";
    ref.x = {1e-4};
    ref.y = {st.reference.median_time_s};
    ref.style = viz::Series::Style::Points;
    ref.width = 14;
    ref.colour = std::array<double, 3>{0, 0, 0};
    pareto.series.push_back(ref);
    // Ranges with room around the markers (14 px wide), which the axes would otherwise cut in half.
    double p99_max = 1e-4, t_min = st.reference.median_time_s, t_max = t_min;
    for (const auto& e : st.entries) {
        p99_max = std::max(p99_max, e.dE00.p99);
        t_min = std::min(t_min, e.median_time_s);
        t_max = std::max(t_max, e.median_time_s);
    }
    pareto.x_range = std::pair{0.5e-4, 2 * p99_max};
    pareto.y_range = std::pair{t_min / 1.25, t_max * 1.25};
    pareto.notes = {"full (1 nm, 401 nodes) is drawn at dE00 = 1e-4: it is the reference",
                    "times: median of " + std::to_string(o.repeats) + " renders on this machine"};
    if (!o.csv.empty()) io::write_text_file(o.csv, csv);
    if (!o.json.empty()) io::write_text_file(o.json, j.dump(2) + "\n");
    if (!o.png.empty()) {
        viz::Figure fig;
        fig.width = 1200;
        fig.height = 760;
        fig.panels = {pareto};
        viz::save_figure_png(fig, o.png);
    }
    for (auto [p, what] : {std::pair{o.csv, "CSV"}, std::pair{o.json, "JSON"}, std::pair{o.png, "Pareto chart"}})
        if (!p.empty()) std::printf("  wrote %s %s\n", what, p.c_str());
    if (!o.heatmaps.empty())
        std::printf("  wrote heat maps dE00_<scheme>.png in %s (0 .. %g)\n", o.heatmaps.c_str(), o.heat_max);
    return 0;
}

// plateau study aa — anti-aliasing settings against a many-sample reference of the same scene.
struct AaOptions {
    std::string scene, preset, size = "1920x1080", configs = "1,1+8,1+16,1+4+8,4,16", csv;
    std::vector<std::string> sets;
    int reference_spp = 256, tile_fraction = 8;
};

struct AaConfig {
    std::string label;
    int spp = 1, adaptive_spp = 0, adaptive_step = 0;
};

AaConfig parse_aa_config(const std::string& t) {
    AaConfig c;
    c.label = t;
    const auto plus = t.find('+');
    c.spp = int(parse_int(t.substr(0, plus), "--configs", 1, limits::kMaxSamplesPerPixel));
    if (plus != std::string::npos) {
        const std::string rest = t.substr(plus + 1);
        const auto plus2 = rest.find('+');
        c.adaptive_spp = int(parse_int(rest.substr(plus2 == std::string::npos ? 0 : plus2 + 1), "--configs", 1,
                                       limits::kMaxSamplesPerPixel));
        if (plus2 != std::string::npos) {
            c.adaptive_step = int(parse_int(rest.substr(0, plus2), "--configs", 1, limits::kMaxSamplesPerPixel));
            if (!(c.adaptive_step > c.spp && c.adaptive_step < c.adaptive_spp))
                throw Error("--configs: '" + t +
                            "': the step must lie between the first pass and the total (N+S+M with N < S < M)");
        }
        if (c.adaptive_spp <= c.spp)
            throw Error("--configs: '" + t + "': the adaptive total must exceed the first pass (N+M with M > N)");
    }
    return c;
}

int run_aa(const AaOptions& o) {
    std::vector<std::string> sets = o.sets;
    const auto [width, height] = parse_size(o.size, "--size", {1, 1}, {16384, 16384});
    sets.push_back("camera.width=" + std::to_string(width));
    sets.push_back("camera.height=" + std::to_string(height));
    if (o.tile_fraction < 1 || o.tile_fraction > 4096)
        throw Error("--tile-fraction: '" + std::to_string(o.tile_fraction) + "': must be in [1, 4096]");
    if (o.reference_spp < 2 || o.reference_spp > limits::kMaxSamplesPerPixel)
        throw Error("--reference-spp: '" + std::to_string(o.reference_spp) + "': must be in [2, 65536]");
    std::vector<AaConfig> configs;
    for (const auto& t : split_list(o.configs, "--configs")) configs.push_back(parse_aa_config(t));
    if (configs.empty()) throw Error("--configs: empty");
    if (!o.csv.empty()) check_output_path(o.csv, "--csv");
    render::SceneSettings s = render::load_scene_or_preset(o.scene, o.preset, sets);
    s.render.progress = false;
    s.render.aovs.clear();
    s.render.spectral = false;
    // The render settings of a configuration (the reference: spp samples, no refinement).
    const auto settings_of = [&](int spp, int adaptive, int step) {
        render::RenderSettings rs = s.render;
        rs.samples_per_pixel = spp, rs.adaptive_spp = adaptive, rs.adaptive_step = step;
        return rs;
    };
    {
        // Each configuration's render is made while the reference is held, then compared on the
        // display: both images' linear Rec.709 copies and the ΔE00 map (3 + 3 + 1 floats a pixel).
        double most = 0;
        render::RenderMemoryPlan plan;
        plan.held_results = 1;
        for (const auto& c : configs)
            most = std::max(most, render::render_memory_bytes(
                                      width, height, settings_of(c.spp, c.adaptive_spp, c.adaptive_step), 0, plan));
        most = std::max(most, render::render_memory_bytes(width, height, settings_of(o.reference_spp, 0, 0), 0));
        limits::check_memory(most + double(width) * double(height) * 7 * sizeof(float), "the study (" + o.size + ")");
    }
    const render::BuiltScene b = render::build_scene(s);
    std::string why;
    const auto scheme = render::make_scene_scheme(s, b, s.scheme, &why);
    // Every tile_fraction-th block of tiles (render/renderer.h: the blocks of one rank out of K), spread
    // over the whole image at its full resolution, so a many-sample reference stays affordable.
    const auto render = [&](int spp, int adaptive, int step) {
        render::RenderSettings rs = settings_of(spp, adaptive, step);
        rs.tile_rank = 0;
        rs.tile_ranks = o.tile_fraction;
        return render::render_image(s.camera, b.scene(), *scheme, rs);
    };
    const render::RenderResult ref = render(o.reference_spp, 0, 0);
    const render::TileGrid grid(ref.width, ref.height);
    std::vector<size_t> pixels;
    for (long t = 0; t < grid.count(); ++t)
        if (grid.owner(t, o.tile_fraction) == 0) grid.for_each_pixel(t, [&](size_t p) { pixels.push_back(p); });
    const io::ImageLook look = render::display_look(ref, s.output);
    const std::string view = render::ocio_view_name(s.output.view);
    std::printf(
        "study aa: %s, %dx%d, scheme %s, filter %s, %s test at %g, view %s, exposure %+.2f; reference %d spp; %zu "
        "pixels (every %d-th 64x64 block)\n",
        s.name.c_str(), ref.width, ref.height, scheme->name().c_str(), s.render.filter.name().c_str(),
        render::adaptive_test_name(s.render.adaptive_test), s.render.adaptive_threshold, view.c_str(),
        look.exposure_stops, o.reference_spp, pixels.size(), o.tile_fraction);
    std::printf("  %-10s %12s %10s %12s %8s %8s %8s %8s\n", "spp", "rays/pixel", "refined", "time (s)", "mean", "p95",
                "p99", "max dE00");
    std::string csv =
        "config,spp,adaptive_spp,rays_per_pixel,refined_fraction,render_time_s,dE00_mean,dE00_p95,"
        "dE00_p99,dE00_max,pixels,reference_spp,tile_fraction,adaptive_step\n";
    for (const auto& c : configs) {
        const render::RenderResult r = render(c.spp, c.adaptive_spp, c.adaptive_step);
        const std::vector<float> map = render::display_delta_e_map(r, ref, look, view);
        std::vector<float> sel;
        sel.reserve(pixels.size());
        for (size_t p : pixels) sel.push_back(map[p]);
        const DeltaEStats st = delta_e_stats(sel);
        const double rays_pp = double(r.timings.rays) / double(pixels.size());
        const double refined = double(r.timings.refined_pixels) / double(pixels.size());
        std::printf("  %-10s %12.2f %9.1f%% %12.3f %8.3f %8.3f %8.3f %8.3f\n", c.label.c_str(), rays_pp, 100 * refined,
                    r.timings.render_s, st.mean, st.p95, st.p99, st.max);
        char buf[512];
        std::snprintf(buf, sizeof buf, "%s,%d,%d,%.4g,%.4g,%.6g,%.6g,%.6g,%.6g,%.6g,%zu,%d,%d,%d\n", c.label.c_str(),
                      c.spp, c.adaptive_spp, rays_pp, refined, r.timings.render_s, st.mean, st.p95, st.p99, st.max,
                      st.count, o.reference_spp, o.tile_fraction, c.adaptive_step);
        csv += buf;
    }
    std::printf("  times: the render of the studied tiles only (1/%d of the image), this machine\n", o.tile_fraction);
    if (!o.csv.empty()) {
        io::write_text_file(o.csv, csv);
        std::printf("  wrote CSV %s\n", o.csv.c_str());
    }
    return 0;
}

}  // namespace

void register_study_images(CLI::App& root, Action& chosen) {
    auto* sub =
        study_command(root)->add_subcommand("images", "render time against per-pixel dE00 on whole images, per scheme");
    auto o = std::make_shared<ImagesOptions>();
    sub->add_option("--scene", o->scene, "scene file (JSON)");
    sub->add_option("--preset", o->preset, "a built-in scene: 120cell, hypercube, 5cell, double-bubble, evolver");
    sub->add_option("--schemes", o->schemes, "schemes to compare with full")->capture_default_str();
    sub->add_option("--set", o->sets, "override a scene value, key.path=value (repeatable)");
    sub->add_option("--size", o->size, "image size WIDTHxHEIGHT")->capture_default_str();
    sub->add_option("--repeats", o->repeats, "renders per scheme; the time is their median")->capture_default_str();
    sub->add_option("--csv", o->csv, "write the table as CSV");
    sub->add_option("--json", o->json, "write the results as JSON");
    sub->add_option("--png", o->png, "write the Pareto chart (time against p99 dE00)");
    sub->add_option("--heatmaps", o->heatmaps, "directory for the per-scheme dE00 heat maps");
    sub->add_option("--heat-max", o->heat_max, "dE00 shown as the brightest heat-map colour")->capture_default_str();
    std::string names;
    for (const auto& sh : render::shortcut_table()) names += (names.empty() ? "" : ", ") + std::string(sh.name);
    sub->add_option("--shortcuts", o->shortcuts,
                    "render shortcuts to measure, each switched off alone on full and every scheme: all, none, or "
                    "names (" +
                        names + ")")
        ->capture_default_str();
    sub->callback([&chosen, o] { chosen = [o] { return run_images(*o); }; });

    auto* aa = study_command(root)->add_subcommand(
        "aa", "anti-aliasing: per-pixel dE00 of the displayed image against a many-sample reference");
    auto a = std::make_shared<AaOptions>();
    aa->add_option("--scene", a->scene, "scene file (JSON)");
    aa->add_option("--preset", a->preset, "a built-in scene: 120cell, hypercube, 5cell, double-bubble, evolver");
    aa->add_option("--set", a->sets, "override a scene value, key.path=value (repeatable)");
    aa->add_option("--size", a->size, "image size WIDTHxHEIGHT")->capture_default_str();
    aa->add_option("--configs", a->configs,
                   "settings to measure: N (N samples per pixel), N+M (N, then M where the adaptive test asks) or "
                   "N+S+M (S first, M where those S differ)")
        ->capture_default_str();
    aa->add_option("--reference-spp", a->reference_spp, "samples per pixel of the reference")->capture_default_str();
    aa->add_option("--tile-fraction", a->tile_fraction, "study every K-th 64x64 block (1 = the whole image)")
        ->capture_default_str();
    aa->add_option("--csv", a->csv, "write the table as CSV");
    aa->callback([&chosen, a] { chosen = [a] { return run_aa(*a); }; });
}

}  // namespace plateau::cli
