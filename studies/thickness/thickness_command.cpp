// plateau thickness — a thickness map of a cluster's films as seen from a pinhole camera,
// written as a multi-channel float OpenEXR (layout in docs/cluster.md).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <numbers>

#include "cli/commands.h"
#include "cli/options.h"
#include "cluster/cluster_options.h"
#include "common/error.h"
#include "common/limits.h"
#include "common/parse.h"
#include "common/version.h"
#include "io/image_io.h"
#include "render/cluster_tracer.h"
#include "thickness/drainage.h"
#include "thickness/thickness_field.h"

namespace plateau::cli {

namespace {

using geometry::Vec3;

struct ThicknessOptions {
    ClusterOptionText cluster;
    std::string field, exr, size = "640x480", camera, look_at, fov = "40", times;
};

/// "map.exr" at time 600 of several → "map.t600s.exr".
std::string timed_path(const std::string& path, double t) {
    const std::filesystem::path p(path);
    return (p.parent_path() / (p.stem().string() + ".t" + format_shortest(t) + "s" + p.extension().string())).string();
}

Vec3 parse_vec3(const std::string& text, const std::string& what) {
    const auto v = parse_double_list(text, what);
    if (v.size() != 3) throw Error(what + ": '" + text + "': expected three numbers X,Y,Z");
    return {v[0], v[1], v[2]};
}

int run_thickness(const ThicknessOptions& o) {
    check_output_path(o.exr, "--exr");
    const auto [width, height] = parse_size(o.size, "--size", {1, 1}, {limits::kMaxImageSide, limits::kMaxImageSide});
    if (double(width) * height > limits::kMaxImagePixels)
        throw Error("--size: '" + o.size + "': " + format_shortest(double(width) * height / 1e6) +
                    " megapixels; at most " + format_shortest(limits::kMaxImagePixels / 1e6) + " are accepted");
    // Seven float channels, and the writer's copy of them.
    limits::check_memory(double(width) * height * 7 * sizeof(float) * 2, "the thickness map (" + o.size + ")");
    const double fov = parse_double(o.fov, "--fov");
    if (!(fov > 0 && fov < 180)) throw Error("--fov: '" + o.fov + "': must be in (0, 180) degrees");
    thickness::ThicknessParams tp = o.field.empty() ? thickness::ThicknessParams{}
                                                    : thickness::parse_thickness_params(o.field, "--thickness-field");
    const bool drainage = tp.model == thickness::ThicknessModel::Drainage;
    std::vector<double> times{tp.time_s};
    if (!o.times.empty()) {
        if (!drainage)
            throw Error("--time-s: the noise field does not evolve; add model=drainage to --thickness-field");
        times = parse_double_list(o.times, "--time-s");
        for (double t : times)
            if (!(t >= 0 && t <= 1e10))
                throw Error("--time-s: '" + format_shortest(t) + "': must be in [0, 1e10] seconds");
        for (size_t i = 0; i < times.size(); ++i)
            for (size_t j = 0; j < i; ++j)
                if (times[i] == times[j]) throw Error("--time-s: '" + format_shortest(times[i]) + "' given twice");
    }
    if (times.size() > 1)
        for (double t : times) check_output_path(timed_path(o.exr, t), "--exr");
    const thickness::ThicknessField field(tp);
    const auto c = make_cluster_from(o.cluster);
    std::unique_ptr<thickness::DrainageField> drain;
    double build_s = 0;
    if (drainage) {
        const auto t0 = std::chrono::steady_clock::now();
        drain = thickness::make_drainage_field(*c, tp);
        build_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        std::printf("drainage on %s: %s; mesh %zu vertices (built in %.3f s)\n", c->name().c_str(),
                    thickness::describe_drainage(tp).c_str(), drain->mesh().vertex_count(), build_s);
    }

    const Vec3 centre = c->bounds().center();
    const Vec3 size = c->bounds().size();
    const double radius = 0.5 * 1.15 * std::max({size.x, size.y, size.z});
    // Default view: off every symmetry axis, a little from above, far enough for a sphere of
    // 1.15 times the cluster's largest half-extent to fit the vertical field of view.
    const double distance = radius / std::sin(0.5 * fov * std::numbers::pi / 180);
    const Vec3 eye =
        o.camera.empty() ? centre + distance * Vec3(0.55, 0.35, 0.76).normalized() : parse_vec3(o.camera, "--camera");
    const Vec3 target = o.look_at.empty() ? centre : parse_vec3(o.look_at, "--look-at");
    const Vec3 fwd = (target - eye).normalized();
    if (!(fwd.length() > 0)) throw Error("--camera: the camera is at the point it looks at");
    Vec3 up = field.params().up;
    if (std::abs(up.dot(fwd)) > 0.999) up = std::abs(fwd.z) < 0.9 ? Vec3(0, 0, 1) : Vec3(1, 0, 0);
    const Vec3 right = fwd.cross(up).normalized();
    const Vec3 cam_up = right.cross(fwd);
    const double th = std::tan(0.5 * fov * std::numbers::pi / 180), aspect = static_cast<double>(width) / height;

    std::vector<thickness::BubbleFrame> frames(c->films().size());
    for (size_t f = 0; f < frames.size(); ++f)
        frames[f] = thickness::bubble_frame(c->film_bubble_bounds(static_cast<int>(f)), field.params().up);

    const render::ClusterTracer tracer(*c);
    for (double time_s : times) {
        std::shared_ptr<const thickness::DrainageState> state;
        if (drain) {
            const auto t0 = std::chrono::steady_clock::now();
            state = drain->solve(time_s);
            const double solve_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            std::printf("  %s; solve %.3f s\n", thickness::describe_state(*state, drain->initial_volume_m3()).c_str(),
                        solve_s);
        }
        tp.time_s = time_s;
        const std::string exr = times.size() > 1 ? timed_path(o.exr, time_s) : o.exr;
        io::FloatImage img(width, height, {"thickness_nm", "A", "Z", "film_id", "region_front", "region_back", "hits"});
        std::vector<render::SurfaceHit> hits;
        size_t covered = 0;
        double tmin = 1e300, tmax = -1e300, tsum = 0;
        for (int py = 0; py < height; ++py)
            for (int px = 0; px < width; ++px) {
                const double u = (2 * (px + 0.5) / width - 1) * th * aspect, v = (1 - 2 * (py + 0.5) / height) * th;
                tracer.all_hits(eye, (fwd + u * right + v * cam_up).normalized(), 0, 1e30, hits);
                float* pix = &img.at(px, py, 0);
                pix[6] = static_cast<float>(hits.size());
                if (hits.empty()) {
                    pix[0] = 0;
                    pix[1] = 0;
                    pix[2] = 0;
                    pix[3] = pix[4] = pix[5] = -1;
                    continue;
                }
                const auto& h = hits.front();
                const auto& film = c->films()[static_cast<size_t>(h.film)];
                const double t = drain ? drain->thickness_nm(h.film, h.position, *state)
                                       : field.thickness_nm(h.film, h.position, frames[static_cast<size_t>(h.film)]);
                pix[0] = static_cast<float>(t);
                pix[1] = 1;
                pix[2] = static_cast<float>(h.t);
                pix[3] = static_cast<float>(h.film);
                pix[4] = static_cast<float>(film.region_front);
                pix[5] = static_cast<float>(film.region_back);
                ++covered;
                tmin = std::min(tmin, t);
                tmax = std::max(tmax, t);
                tsum += t;
            }
        char cam[256];
        std::snprintf(cam, sizeof cam,
                      "pinhole eye %.6g,%.6g,%.6g look_at %.6g,%.6g,%.6g up %.6g,%.6g,%.6g fov_y %.6g deg", eye.x,
                      eye.y, eye.z, target.x, target.y, target.z, cam_up.x, cam_up.y, cam_up.z, fov);
        img.attributes = {
            {"plateau:cluster", c->name()},
            {"plateau:cluster_description", c->description()},
            {"plateau:thickness_field", thickness::format_thickness_params(tp)},
            {"plateau:camera", std::string(cam)},
            {"plateau:layout",
             std::string("thickness_nm of the nearest film along each pixel's ray (0 where none); A = 1 where a "
                         "film is hit; Z = distance to it; film_id, region_front, region_back of it (-1 where "
                         "none); hits = number of films along the ray")},
            {"plateau:version", std::string(PLATEAU_VERSION_STRING) + " (" + PLATEAU_GIT_DESCRIBE + ")"}};
        if (drain) img.attributes.push_back({"plateau:time_s", time_s});
        io::write_exr(exr, img);
        std::printf("wrote %s: %dx%d, %s; %.1f%% of the pixels see a film", exr.c_str(), width, height,
                    c->name().c_str(), 100.0 * static_cast<double>(covered) / (static_cast<double>(width) * height));
        if (covered)
            std::printf("; nearest-film thickness %.1f .. %.1f nm, mean %.1f nm", tmin, tmax,
                        tsum / static_cast<double>(covered));
        std::printf("\n");
    }
    return 0;
}

}  // namespace

void register_thickness(CLI::App& root, Action& chosen) {
    auto* sub = root.add_subcommand("thickness", "thickness map of a cluster's films seen from a camera, as OpenEXR");
    auto o = std::make_shared<ThicknessOptions>();
    add_cluster_options(sub, o->cluster, false);
    sub->add_option("--thickness-field", o->field,
                    "key=value,... (base_nm, amplitude_nm, top_nm, bottom_nm, anisotropy, "
                    "octaves, lacunarity, gain, warp, frequency, relative, seed, up; model=drainage and its keys: "
                    "docs/cluster.md)");
    sub->add_option("--time-s", o->times,
                    "drainage: the times in seconds, comma-separated (default: time_s of the field); several write "
                    "NAME.t<T>s.exr each");
    sub->add_option("--exr", o->exr, "output OpenEXR file")->required();
    sub->add_option("--size", o->size, "image size WIDTHxHEIGHT")->capture_default_str();
    sub->add_option("--camera", o->camera, "camera position X,Y,Z (default: off-axis, the whole cluster in view)");
    sub->add_option("--look-at", o->look_at, "point the camera looks at (default: the cluster's centre)");
    sub->add_option("--fov", o->fov, "vertical field of view in degrees")->capture_default_str();
    sub->callback([&chosen, o] { chosen = [o] { return run_thickness(*o); }; });
}

}  // namespace plateau::cli
