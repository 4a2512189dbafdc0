// plateau render — render a scene file or a preset: EXR (scene-linear + AOVs), PNG (OCIO sRGB
// display), optionally the OCIO config.
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "cli/commands.h"
#include "cli/mpi_session.h"
#include "cli/options.h"
#include "common/error.h"
#include "common/parse.h"
#include "geometry/cluster.h"
#include "io/atomic_file.h"
#include "io/ocio.h"
#include "render/distributed.h"
#include "render/scene.h"

namespace plateau::cli {

namespace fs = std::filesystem;

namespace {

struct RenderOptions {
    std::string scene, preset, out_dir = ".", scheme, size;
    std::vector<std::string> sets;
    int threads = -1;
    bool print_scene = false, list_presets = false, quiet = false;
    int frames = 0;
    std::string rotate_per_frame;
    double drift = 0;
    bool overwrite = false;
};

/// "name.exr" → "name.0007.exr" (4-digit, 1-based frame numbers).
std::string frame_path(const std::string& path, int frame) {
    if (path.empty()) return path;
    const fs::path p(path);
    char num[16];
    std::snprintf(num, sizeof num, ".%04d", frame + 1);
    return (p.parent_path() / (p.stem().string() + num + p.extension().string())).string();
}

/// "xw:2,yw:1.5" → per-plane angles in degrees (xy, xz, xw, yz, yw, zw).
std::array<double, 6> parse_rotation_per_frame(const std::string& text) {
    std::array<double, 6> out{};
    if (text.empty()) return out;
    static const char* planes[6] = {"xy", "xz", "xw", "yz", "yw", "zw"};
    for (const auto& item : split_list(text, "--rotate4d-per-frame")) {
        const auto colon = item.find(':');
        if (colon == std::string::npos)
            throw Error("--rotate4d-per-frame: '" + item +
                        "': expected PLANE:DEG with PLANE one of xy, xz, xw, yz, yw, zw");
        const std::string plane = item.substr(0, colon);
        int k = -1;
        for (int i = 0; i < 6; ++i)
            if (plane == planes[i]) k = i;
        if (k < 0) throw Error("--rotate4d-per-frame: '" + plane + "': unknown plane (xy, xz, xw, yz, yw, zw)");
        out[size_t(k)] += parse_double(item.substr(colon + 1), "--rotate4d-per-frame");
    }
    return out;
}

std::string in_dir(const std::string& dir, const std::string& file) {
    if (file.empty() || fs::path(file).is_absolute()) return file;
    return (fs::path(dir) / file).string();
}

int run_render(const RenderOptions& o) {
    if (o.list_presets) {
        for (const auto& n : render::preset_names()) std::printf("%s\n", n.c_str());
        return 0;
    }
    std::vector<std::string> sets = o.sets;
    if (!o.scheme.empty()) sets.push_back("render.scheme=" + o.scheme);
    if (o.threads >= 0) sets.push_back("render.threads=" + std::to_string(o.threads));
    if (!o.size.empty()) {
        const auto [width, height] = parse_size(o.size, "--size", {1, 1}, {16384, 16384});
        sets.push_back("camera.width=" + std::to_string(width));
        sets.push_back("camera.height=" + std::to_string(height));
    }
    if (o.quiet) sets.push_back("render.progress=false");
    if (o.print_scene) {
        if (o.preset.empty()) throw Error("--print-preset needs --preset NAME");
        std::printf("%s\n", render::preset_text(o.preset).c_str());
        return 0;
    }
    render::SceneSettings s = render::load_scene_or_preset(o.scene, o.preset, sets);
    if (!o.out_dir.empty() && o.out_dir != ".") {
        std::error_code ec;
        fs::create_directories(o.out_dir, ec);
        if (ec) throw Error("--out: '" + o.out_dir + "': cannot create the directory: " + ec.message());
    }
    s.output.exr = in_dir(o.out_dir, s.output.exr);
    s.output.png = in_dir(o.out_dir, s.output.png);
    s.output.ocio = in_dir(o.out_dir, s.output.ocio);
    if (s.output.exr.empty() && s.output.png.empty())
        throw Error("the scene writes no image: set output.exr and/or output.png (e.g. --set output.png=out.png)");
    for (auto [p, what] : {std::pair{s.output.exr, "output.exr"}, std::pair{s.output.png, "output.png"},
                           std::pair{s.output.ocio, "output.ocio"}})
        if (!p.empty()) io::check_writable_destination(p, what);

    if (o.frames < 0 || o.frames > 100000)
        throw Error("--frames: '" + std::to_string(o.frames) + "': must be in [0, 100000]");
    if (!std::isfinite(o.drift)) throw Error("--drift: must be a finite number");
    const auto per_frame = parse_rotation_per_frame(o.rotate_per_frame);
    if (o.frames == 0 && (!o.rotate_per_frame.empty() || o.drift != 0))
        throw Error("--rotate4d-per-frame and --drift need --frames N");
    if (mpi::active() && !mpi::is_root()) s.render.progress = false;

    const auto t0 = std::chrono::steady_clock::now();
    const render::BuiltScene built = render::build_scene(s);
    const auto scheme = render::make_scene_scheme(s, s.scheme);
    const double build_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

    if (o.frames == 0) {
        DistributedStats ds;
        render::RenderResult r;
        if (s.stereo.on()) {
            DistributedStats dr;
            const auto left = render_distributed(render::eye_camera(s.camera, s.stereo, render::Eye::Left),
                                                 built.scene(), *scheme, s.render, &ds);
            const auto right = render_distributed(render::eye_camera(s.camera, s.stereo, render::Eye::Right),
                                                  built.scene(), *scheme, s.render, &dr);
            ds.gather_s += dr.gather_s, ds.bytes += dr.bytes, ds.wall_s += dr.wall_s;
            if (!mpi::is_root()) return 0;
            r = render::combine_stereo(left, right, s.stereo.mode);
        } else {
            r = render_distributed(s.camera, built.scene(), *scheme, s.render, &ds);
        }
        if (!mpi::is_root()) return 0;
        const auto t1 = std::chrono::steady_clock::now();
        const double exposure = render::write_render_outputs(r, s.output, render::render_metadata(s, r));
        const double write_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
        std::printf("rendered %s: %s, %dx%d, %d spp, scheme %s (%zu nodes), polarisation %s\n", s.name.c_str(),
                    built.cluster->description().c_str(), r.width, r.height, s.render.samples_per_pixel,
                    r.scheme.c_str(), r.nodes, s.render.polarisation_tracked ? "tracked" : "averaged");
        std::printf("  time: scene %.3f s, render %.3f s (%.2f Mrays/s, %lld film hits, %.2f per ray), write %.3f s\n",
                    build_s, r.timings.render_s, r.timings.rays / r.timings.render_s * 1e-6, r.timings.film_hits,
                    double(r.timings.film_hits) / double(r.timings.rays), write_s);
        if (s.stereo.on())
            std::printf("  stereo %s: eye separation %g, convergence distance %g (off-axis, shifted sensor)\n",
                        s.stereo.mode.c_str(), render::eye_separation(s.camera, s.stereo),
                        render::convergence_distance(s.camera, s.stereo));
        if (mpi::active() && mpi::size() > 1)
            std::printf("  MPI: %d ranks, tiles split round-robin; gather %.3f s, %.1f MB from the other ranks\n",
                        mpi::size(), ds.gather_s, ds.bytes / 1e6);
        if (!s.output.exr.empty())
            std::printf("  wrote EXR %s (%s)\n", s.output.exr.c_str(), s.output.colorspace.c_str());
        if (!s.output.png.empty())
            std::printf("  wrote PNG %s (OCIO sRGB / %s, exposure %+.2f stops%s%s)\n", s.output.png.c_str(),
                        render::ocio_view_name(s.output.view).c_str(), exposure, s.output.exposure_auto ? ", auto" : "",
                        s.output.gamut_compress ? ", gamut compressed" : "");
        if (!s.output.ocio.empty()) std::printf("  wrote OCIO config %s\n", s.output.ocio.c_str());
        return 0;
    }

    // A sequence. A frame is finished when every requested file of it exists (each is renamed
    // into place only when complete); finished frames are skipped unless --overwrite.
    std::vector<std::int64_t> todo;
    if (mpi::is_root()) {
        for (int f = 0; f < o.frames; ++f) {
            bool done = !o.overwrite;
            for (const auto& p : {s.output.exr, s.output.png})
                if (!p.empty() && !fs::exists(frame_path(p, f))) done = false;
            if (!done) todo.push_back(f);
        }
    }
    todo = mpi::broadcast(todo);
    // One exposure for every frame, so a sequence does not flicker: the fixed exposure, or with
    // "auto" the meter reading of frame 1 (rendered at a quarter of the size, 1 sample per pixel).
    if (s.output.exposure_auto && mpi::is_root()) {
        render::CameraSettings meter = s.camera;
        meter.width = std::max(1, meter.width / 4);
        meter.height = std::max(1, meter.height / 4);
        render::RenderSettings mrs = s.render;
        mrs.progress = false;
        mrs.aovs.clear();
        mrs.spectral = false;
        mrs.samples_per_pixel = 1;
        s.output.exposure_stops = render::auto_exposure_stops(render::render_image(meter, built.scene(), *scheme, mrs));
        std::printf("  auto exposure metered on frame 1: %+.2f stops, used for every frame\n", s.output.exposure_stops);
    }
    s.output.exposure_auto = false;
    if (!s.output.ocio.empty() && mpi::is_root())
        io::write_ocio_image_config(s.output.ocio, {s.output.exposure_stops, s.output.gamut_compress});
    const int K = mpi::active() ? mpi::size() : 1, me = mpi::active() ? mpi::rank() : 0;
    if (mpi::is_root())
        std::printf(
            "sequence %s: %d frames (%zu to render, %d already finished), rotate4d per frame %s, drift %g; %d "
            "rank(s)\n",
            s.name.c_str(), o.frames, todo.size(), o.frames - int(todo.size()),
            o.rotate_per_frame.empty() ? "none" : o.rotate_per_frame.c_str(), o.drift, K);
    double render_total = 0, comm_bytes = 0;
    const auto write_frame = [&](int f, const render::RenderResult& r) {
        render::OutputSettings out = s.output;
        out.exr = frame_path(out.exr, f);
        out.png = frame_path(out.png, f);
        out.ocio.clear();
        auto meta = render::render_metadata(s, r);
        meta.push_back({"plateau:frame", f + 1});
        meta.push_back({"plateau:frames", o.frames});
        meta.push_back({"plateau:rotate4d_per_frame", o.rotate_per_frame});
        render::write_render_outputs(r, out, meta);
        std::printf("  frame %4d/%d: render %.3f s -> %s\n", f + 1, o.frames, r.timings.render_s,
                    (out.exr.empty() ? out.png : out.exr).c_str());
        std::fflush(stdout);
    };
    render::RenderSettings rs = s.render;
    rs.progress = false;
    for (size_t round = 0; round * size_t(K) < todo.size(); ++round) {
        const size_t mine = round * size_t(K) + size_t(me);
        render::RenderResult r;
        if (mine < todo.size()) {
            render::AnimationFrame af;
            af.frame = int(todo[mine]);
            af.rotate4d_per_frame_deg = per_frame;
            af.drift_per_frame = o.drift;
            af.reference = &built;
            const render::BuiltScene frame_scene = render::build_scene(s, af);
            if (s.stereo.on())
                r = render::combine_stereo(
                    render::render_image(render::eye_camera(s.camera, s.stereo, render::Eye::Left), frame_scene.scene(),
                                         *scheme, rs),
                    render::render_image(render::eye_camera(s.camera, s.stereo, render::Eye::Right),
                                         frame_scene.scene(), *scheme, rs),
                    s.stereo.mode);
            else
                r = render::render_image(s.camera, frame_scene.scene(), *scheme, rs);
        }
        if (!mpi::is_root()) {
            if (mine < todo.size()) mpi::send_floats(pack_render(r), 0, 100);
            continue;
        }
        write_frame(int(todo[mine]), r);
        render_total += r.timings.render_s;
        for (int k = 1; k < K && round * size_t(K) + size_t(k) < todo.size(); ++k) {
            const std::vector<float> data = mpi::recv_floats(k, 100);
            comm_bytes += double(data.size()) * sizeof(float);
            const render::RenderResult other = unpack_render(data, r);
            render_total += other.timings.render_s;
            write_frame(int(todo[round * size_t(K) + size_t(k)]), other);
        }
    }
    if (mpi::is_root()) {
        std::printf("  done: %zu frames, render time %.3f s summed over ranks", todo.size(), render_total);
        if (K > 1)
            std::printf(", %.1f MB sent to rank 0 (%.1f MB per frame)", comm_bytes / 1e6,
                        todo.size() > 0 ? comm_bytes / 1e6 / double(todo.size()) : 0.0);
        std::printf("\n");
    }
    return 0;
}

}  // namespace

void register_render(CLI::App& root, Action& chosen) {
    auto* sub = root.add_subcommand("render", "render a soap-bubble cluster (scene file or preset) to EXR and PNG");
    auto o = std::make_shared<RenderOptions>();
    sub->add_option("scene", o->scene, "scene file (JSON; schema in the README)");
    sub->add_option("--preset", o->preset, "a built-in scene: 120cell, hypercube, 5cell, double-bubble, evolver");
    sub->add_option("--set", o->sets, "override a scene value, key.path=value (repeatable), e.g. render.scheme=rgb2");
    sub->add_option("--scheme", o->scheme, "shorthand for --set render.scheme=SCHEME");
    sub->add_option("--size", o->size, "shorthand for camera.width/height, WIDTHxHEIGHT");
    sub->add_option("--threads", o->threads, "shorthand for --set render.threads=N (0 = all cores)");
    sub->add_option("--out", o->out_dir, "directory for relative output names (created if missing)")
        ->capture_default_str();
    sub->add_flag("--print-preset", o->print_scene, "print the preset's scene file and exit");
    sub->add_flag("--list-presets", o->list_presets, "list the presets and exit");
    sub->add_flag("--quiet", o->quiet, "no progress bar");
    sub->add_option("--frames", o->frames, "render a sequence of N frames (NAME.0001.exr ...), skipping finished ones");
    sub->add_option("--rotate4d-per-frame", o->rotate_per_frame,
                    "4D rotation added per frame, PLANE:DEG,... (planes xy, xz, xw, yz, yw, zw): the cluster swirls");
    sub->add_option("--drift", o->drift, "thickness pattern drift per frame, world units downward (drainage)");
    sub->add_flag("--overwrite", o->overwrite, "re-render frames whose files exist");
    sub->callback([&chosen, o] { chosen = [o] { return run_render(*o); }; });
}

}  // namespace plateau::cli
