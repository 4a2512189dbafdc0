// plateau render — render a scene file or a preset: EXR (scene-linear + AOVs), PNG (OCIO sRGB
// display), optionally the OCIO config.
#include <algorithm>
#include <array>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <utility>
#include <variant>

#include "cli/commands.h"
#include "cli/mpi_session.h"
#include "cli/options.h"
#include "common/error.h"
#include "common/limits.h"
#include "common/parse.h"
#include "geometry/cluster.h"
#include "io/atomic_file.h"
#include "io/image_io.h"
#include "io/ocio.h"
#include "render/auto_scheme.h"
#include "render/distributed.h"
#include "render/scene.h"
#include "thickness/drainage.h"

namespace plateau::cli {

namespace fs = std::filesystem;

namespace {

struct RenderOptions {
    std::string scene, preset, out_dir = ".", output, scheme, size;
    std::vector<std::string> sets;
    int threads = -1;
    bool print_scene = false, list_presets = false, quiet = false;
    int frames = 0;
    bool frames_given = false;
    std::string rotate_per_frame;
    double drift = 0;
    double drain_seconds = 0;
    bool overwrite = false;
};

/// One line on a drainage solution: its time, steps, thickness range and where the liquid went.
std::string drainage_summary(const render::BuiltScene& b) {
    return thickness::describe_state(*b.drainage_state, b.drainage->initial_volume_m3());
}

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
    if (file.empty() || dir.empty() || dir == "." || fs::path(file).is_absolute()) return file;
    return (fs::path(dir) / file).string();
}

std::string lower_extension(const std::string& path) {
    std::string e = fs::path(path).extension().string();
    std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
    return e;
}

/// The output directory of --out: created when missing, and removed again (with the parents it
/// created) when the command fails before anything was written into it.
class OutputDirectory {
public:
    explicit OutputDirectory(const std::string& dir) {
        if (dir.empty() || dir == ".") return;
        std::vector<fs::path> missing;
        for (fs::path p = fs::path(dir); !p.empty() && !fs::exists(p); p = p.parent_path()) missing.push_back(p);
        std::error_code ec;
        fs::create_directories(dir, ec);
        if (ec) throw Error("--out: '" + dir + "': cannot create the directory: " + ec.message());
        m_created = std::move(missing);
    }
    ~OutputDirectory() {
        if (m_kept) return;
        std::error_code ec;
        for (const auto& p : m_created) fs::remove(p, ec);  // only removes empty directories
    }
    OutputDirectory(const OutputDirectory&) = delete;
    OutputDirectory& operator=(const OutputDirectory&) = delete;
    void keep() { m_kept = true; }

private:
    std::vector<fs::path> m_created;  // innermost first
    bool m_kept = false;
};

/// Why a frame of a sequence must be rendered ("" when its files are finished and current).
std::string frame_status(const std::vector<std::string>& files, const std::string& hash) {
    for (const auto& p : files) {
        if (!fs::exists(p)) return "missing";
        io::FloatImage img;
        try {
            img = io::read_image(p);  // reads every pixel: a truncated file fails here
        } catch (const Error&) {
            return "incomplete";
        }
        const io::ImageAttribute* a = img.attribute("plateau:settings_hash");
        if (!a || !std::holds_alternative<std::string>(a->value) || std::get<std::string>(a->value) != hash)
            return "settings";
    }
    return "";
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
        const auto [width, height] =
            parse_size(o.size, "--size", {1, 1}, {limits::kMaxImageSide, limits::kMaxImageSide});
        sets.push_back("camera.width=" + std::to_string(width));
        sets.push_back("camera.height=" + std::to_string(height));
    }
    if (o.quiet) sets.push_back("render.progress=false");
    if (o.print_scene) {
        if (o.preset.empty()) throw Error("--print-preset needs --preset NAME");
        std::printf("%s\n", render::preset_text(o.preset).c_str());
        return 0;
    }
    // --out is a directory; a name that looks like an image file is a mistyped -o.
    if (!o.out_dir.empty() && o.out_dir != "." && !fs::is_directory(o.out_dir)) {
        const std::string e = lower_extension(o.out_dir);
        for (const char* image : {".exr", ".png", ".jpg", ".jpeg", ".tif", ".tiff", ".hdr", ".ocio"})
            if (e == image)
                throw Error("--out: '" + o.out_dir +
                            "': --out names a directory for the outputs; to name the image file, use -o " + o.out_dir);
        if (fs::exists(o.out_dir)) throw Error("--out: '" + o.out_dir + "': exists and is not a directory");
    }
    render::SceneSettings s = render::load_scene_or_preset(o.scene, o.preset, sets);
    if (!o.output.empty()) {
        // -o NAME.exr: the EXR there and the PNG beside it (NAME.png); -o NAME.png the other way
        // round. An output the scene turned off ("") stays off.
        check_output_path(o.output, "-o/--output");
        const bool exr_named = lower_extension(o.output) == ".exr";
        const std::string other = fs::path(o.output).replace_extension(exr_named ? ".png" : ".exr").string();
        const std::string exr = exr_named ? o.output : other, png = exr_named ? other : o.output;
        s.output.exr = s.output.exr.empty() && !exr_named ? "" : exr;
        s.output.png = s.output.png.empty() && exr_named ? "" : png;
    }
    s.output.exr = in_dir(o.out_dir, s.output.exr);
    s.output.png = in_dir(o.out_dir, s.output.png);
    s.output.ocio = in_dir(o.out_dir, s.output.ocio);
    if (s.output.exr.empty() && s.output.png.empty())
        throw Error("the scene writes no image: set output.exr and/or output.png (e.g. --set output.png=out.png)");

    if (o.frames_given && (o.frames < 1 || o.frames > limits::kMaxFrames))
        throw Error("--frames: '" + std::to_string(o.frames) + "': must be in [1, " +
                    std::to_string(limits::kMaxFrames) + "]");
    if (!std::isfinite(o.drift)) throw Error("--drift: must be a finite number");
    const auto per_frame = parse_rotation_per_frame(o.rotate_per_frame);
    if (!o.frames_given && (!o.rotate_per_frame.empty() || o.drift != 0 || o.drain_seconds != 0))
        throw Error("--rotate4d-per-frame, --drift and --drain-seconds need --frames N");
    const bool drainage = s.thickness.model == thickness::ThicknessModel::Drainage;
    if (!(o.drain_seconds >= 0 && o.drain_seconds <= 1e10))
        throw Error("--drain-seconds: '" + format_shortest(o.drain_seconds) + "': must be in [0, 1e10] seconds");
    if (o.drain_seconds != 0 && !drainage)
        throw Error(
            "--drain-seconds: the scene's thickness model is noise, which does not evolve; add --set "
            "film.thickness.model=drainage");
    if (o.drift != 0 && drainage)
        throw Error(
            "--drift moves the noise pattern; with film.thickness.model=drainage the films drain by "
            "themselves (--drain-seconds)");
    // Every name, as it will be written (with frame numbers for a sequence).
    for (auto [p, what] : {std::pair{s.output.exr, "output.exr"}, std::pair{s.output.png, "output.png"},
                           std::pair{s.output.ocio, "output.ocio"}}) {
        if (p.empty()) continue;
        const std::string name = o.frames_given && std::string(what) != "output.ocio" ? frame_path(p, 0) : p;
        io::check_output_name(name, what, output_extensions(what));
    }
    const bool distributed = mpi::active() && mpi::size() > 1;
    // The render must fit in memory: checked before the build when the scheme is named, after it
    // when render.scheme = auto:TOL chooses from the built scene.
    double estimated_bytes = 0;  // what the check below allowed for, reported with what was used
    auto check_render_memory = [&](const spectral::Scheme& scheme) {
        render::RenderMemoryPlan plan;
        plan.stereo = s.stereo.mode;
        plan.gathered = distributed && mpi::is_root();
        plan.output = &s.output;
        estimated_bytes =
            render::render_memory_bytes(s.camera.width, s.camera.height, s.render, scheme.node_count(), plan);
        limits::check_memory(estimated_bytes,
                             "the render (" + std::to_string(s.camera.width) + "x" + std::to_string(s.camera.height) +
                                 (s.render.spectral ? ", " + std::to_string(scheme.node_count()) + " spectral channels"
                                                    : std::string()) +
                                 (s.render.aovs.empty() ? std::string() : ", AOVs") + ")");
    };
    if (!render::is_auto_scheme(s.scheme)) check_render_memory(*render::make_scene_scheme(s, s.scheme));
    OutputDirectory out_dir(mpi::is_root() ? o.out_dir : "");
    // Only rank 0 creates the output directory and writes; the other ranks would race its creation.
    if (mpi::is_root())
        for (auto [p, what] : {std::pair{s.output.exr, "output.exr"}, std::pair{s.output.png, "output.png"},
                               std::pair{s.output.ocio, "output.ocio"}})
            if (!p.empty()) io::check_writable_destination(p, what);
    if (mpi::active() && !mpi::is_root()) s.render.progress = false;

    const auto t0 = std::chrono::steady_clock::now();
    const render::BuiltScene built = render::build_scene(s);
    std::string chosen;
    const auto scheme = render::make_scene_scheme(s, built, s.scheme, &chosen);
    if (!chosen.empty() && mpi::is_root()) std::printf("%s\n", chosen.c_str());
    if (render::is_auto_scheme(s.scheme)) check_render_memory(*scheme);
    const double build_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

    if (!o.frames_given) {
        const std::uint64_t resident_before = limits::resident_bytes();
        DistributedStats ds;
        render::RenderResult r;
        if (s.stereo.on()) {
            DistributedStats dr;
            auto left = render_distributed(render::eye_camera(s.camera, s.stereo, render::Eye::Left), built.scene(),
                                           *scheme, s.render, &ds);
            auto right = render_distributed(render::eye_camera(s.camera, s.stereo, render::Eye::Right), built.scene(),
                                            *scheme, s.render, &dr);
            ds.gather_s += dr.gather_s, ds.bytes += dr.bytes, ds.wall_s += dr.wall_s;
            if (!mpi::is_root()) return 0;
            r = render::combine_stereo(std::move(left), std::move(right), s.stereo.mode);
        } else {
            r = render_distributed(s.camera, built.scene(), *scheme, s.render, &ds);
        }
        if (!mpi::is_root()) return 0;
        const auto t1 = std::chrono::steady_clock::now();
        auto meta = render::render_metadata(s, r);
        meta.push_back({"plateau:settings_hash", render::settings_hash(s, "")});
        if (built.drainage) meta.push_back({"plateau:drainage", drainage_summary(built)});
        // The colour plane is converted in place: r keeps its size, scheme and timings.
        const double exposure = render::write_render_outputs(std::move(r), s.output, meta);
        out_dir.keep();
        const double write_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
        std::printf("rendered %s: %s, %dx%d, %d spp, scheme %s (%zu nodes), polarisation %s\n", s.name.c_str(),
                    built.cluster->description().c_str(), r.width, r.height, s.render.samples_per_pixel,
                    r.scheme.c_str(), r.nodes, s.render.polarisation_tracked ? "tracked" : "averaged");
        std::printf("  time: scene %.3f s, render %.3f s (%.2f Mrays/s, %lld film hits, %.2f per ray), write %.3f s\n",
                    build_s, r.timings.render_s, r.timings.rays / r.timings.render_s * 1e-6, r.timings.film_hits,
                    double(r.timings.film_hits) / double(r.timings.rays), write_s);
        if (const std::uint64_t peak = limits::peak_resident_bytes(); peak > 0 && resident_before > 0)
            std::printf("  memory: peak %s resident, %s more than before rendering (estimated %s)\n",
                        limits::format_bytes(double(peak)).c_str(),
                        limits::format_bytes(double(peak) - double(std::min(peak, resident_before))).c_str(),
                        limits::format_bytes(estimated_bytes).c_str());
        if (s.render.adaptive_spp > s.render.samples_per_pixel) {
            const double npix = double(r.width) * r.height;
            const auto& rs = s.render;
            const bool stepped = rs.active_adaptive_step() != 0;
            std::printf("  anti-aliasing: %s filter, %d spp, %s%d in %lld pixels (%.1f%%)", rs.filter.name().c_str(),
                        rs.samples_per_pixel, rs.samples_per_pixel == 1 ? "the centre, refined to " : "up to ",
                        stepped ? rs.adaptive_step : rs.adaptive_spp, r.timings.refined_pixels,
                        100.0 * double(r.timings.refined_pixels) / npix);
            if (stepped)
                std::printf(", %d in %lld (%.1f%%)", rs.adaptive_spp, r.timings.refined_to_max,
                            100.0 * double(r.timings.refined_to_max) / npix);
            std::printf(", %.2f rays per pixel, %s test%s\n", double(r.timings.rays) / npix,
                        render::adaptive_test_name(rs.adaptive_test),
                        rs.adaptive_pool && rs.samples_per_pixel == 1 ? ", samples pooled" : "");
        }
        if (s.stereo.on())
            std::printf("  stereo %s: eye separation %g, convergence distance %g (off-axis, shifted sensor)\n",
                        s.stereo.mode.c_str(), render::eye_separation(s.camera, s.stereo),
                        render::convergence_distance(s.camera, s.stereo));
        if (built.drainage)
            std::printf("  drainage: %s; mesh %zu vertices, solve %.3f s (in the scene time)\n",
                        drainage_summary(built).c_str(), built.drainage->mesh().vertex_count(), built.drainage_solve_s);
        if (mpi::active() && mpi::size() > 1)
            std::printf(
                "  MPI: %d ranks, tiles split round-robin; gather %.3f s, %.1f MB from the other ranks; %lld rays "
                "(%.1f%% more) traced again for other ranks' refined pixels near tile borders\n",
                mpi::size(), ds.gather_s, ds.bytes / 1e6, r.timings.halo_rays,
                100.0 * double(r.timings.halo_rays) / double(std::max(1LL, r.timings.rays)));
        if (!s.output.exr.empty())
            std::printf("  wrote EXR %s (%s)\n", s.output.exr.c_str(), s.output.colorspace.c_str());
        if (!s.output.png.empty())
            std::printf("  wrote PNG %s (OCIO sRGB / %s, exposure %+.2f stops%s%s)\n", s.output.png.c_str(),
                        render::ocio_view_name(s.output.view).c_str(), exposure, s.output.exposure_auto ? ", auto" : "",
                        s.output.gamut_compress ? ", gamut compressed" : "");
        if (!s.output.ocio.empty()) std::printf("  wrote OCIO config %s\n", s.output.ocio.c_str());
        return 0;
    }

    // A sequence. A frame is finished when every requested file of it is complete (it reads back
    // whole) and was made with the same settings (plateau:settings_hash); other frames are
    // rendered, and all of them with --overwrite.
    const std::string hash =
        render::settings_hash(s, "rotate4d_per_frame=" + o.rotate_per_frame + ";drift=" + format_g17(o.drift) +
                                     ";drain_seconds=" + format_g17(o.drain_seconds));
    std::vector<std::int64_t> todo;
    int missing = 0, incomplete = 0, stale = 0;
    if (mpi::is_root()) {
        for (int f = 0; f < o.frames; ++f) {
            std::vector<std::string> files;
            for (const auto& p : {s.output.exr, s.output.png})
                if (!p.empty()) files.push_back(frame_path(p, f));
            const std::string state = o.overwrite ? "overwrite" : frame_status(files, hash);
            if (state.empty()) continue;
            todo.push_back(f);
            missing += state == "missing", incomplete += state == "incomplete", stale += state == "settings";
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
    out_dir.keep();
    if (!s.output.ocio.empty() && mpi::is_root())
        io::write_ocio_image_config(s.output.ocio, {s.output.exposure_stops, s.output.gamut_compress});
    const int K = mpi::active() ? mpi::size() : 1, me = mpi::active() ? mpi::rank() : 0;
    const int reused = o.frames - int(todo.size());
    if (mpi::is_root()) {
        std::string reasons;
        for (auto [n, what] : {std::pair{missing, "missing"}, std::pair{incomplete, "incomplete"},
                               std::pair{stale, "made with other settings"}})
            if (n > 0) reasons += (reasons.empty() ? ": " : ", ") + std::to_string(n) + " " + what;
        if (o.overwrite && !todo.empty()) reasons = ": --overwrite";
        std::printf(
            "sequence %s: %d frames (%zu to render%s; %d reused), rotate4d per frame %s, drift %g; %d rank(s)\n",
            s.name.c_str(), o.frames, todo.size(), reasons.c_str(), reused,
            o.rotate_per_frame.empty() ? "none" : o.rotate_per_frame.c_str(), o.drift, K);
    }
    if (mpi::is_root() && drainage)
        std::printf("  drainage from t = %g s to %g s (%s); mesh %zu vertices\n", s.thickness.time_s,
                    s.thickness.time_s + o.drain_seconds, thickness::describe_drainage(s.thickness).c_str(),
                    built.drainage->mesh().vertex_count());
    // Frame f's drainage time: the sequence spans drain_seconds, first frame at time_s.
    const auto frame_time = [&](int f) {
        return s.thickness.time_s + (o.frames > 1 ? o.drain_seconds * f / (o.frames - 1) : 0.0);
    };
    double render_total = 0, comm_bytes = 0;
    const auto write_frame = [&](int f, const render::RenderResult& r, double scene_s) {
        render::OutputSettings out = s.output;
        out.exr = frame_path(out.exr, f);
        out.png = frame_path(out.png, f);
        out.ocio.clear();
        auto meta = render::render_metadata(s, r);
        meta.push_back({"plateau:frame", f + 1});
        meta.push_back({"plateau:frames", o.frames});
        meta.push_back({"plateau:rotate4d_per_frame", o.rotate_per_frame});
        meta.push_back({"plateau:settings_hash", hash});
        if (drainage) meta.push_back({"plateau:time_s", frame_time(f)});
        render::write_render_outputs(r, out, meta);
        if (drainage && scene_s >= 0)
            std::printf("  frame %4d/%d: t = %g s, scene %.3f s (drainage solve), render %.3f s -> %s\n", f + 1,
                        o.frames, frame_time(f), scene_s, r.timings.render_s,
                        (out.exr.empty() ? out.png : out.exr).c_str());
        else if (drainage)
            std::printf("  frame %4d/%d: t = %g s, render %.3f s -> %s\n", f + 1, o.frames, frame_time(f),
                        r.timings.render_s, (out.exr.empty() ? out.png : out.exr).c_str());
        else
            std::printf("  frame %4d/%d: render %.3f s -> %s\n", f + 1, o.frames, r.timings.render_s,
                        (out.exr.empty() ? out.png : out.exr).c_str());
        std::fflush(stdout);
    };
    render::RenderSettings rs = s.render;
    rs.progress = false;
    for (size_t round = 0; round * size_t(K) < todo.size(); ++round) {
        const size_t mine = round * size_t(K) + size_t(me);
        render::RenderResult r;
        double scene_s = 0;
        if (mine < todo.size()) {
            render::AnimationFrame af;
            af.frame = int(todo[mine]);
            af.rotate4d_per_frame_deg = per_frame;
            af.drift_per_frame = o.drift;
            af.reference = &built;
            if (drainage) af.time_s = frame_time(af.frame);
            const auto t1 = std::chrono::steady_clock::now();
            const render::BuiltScene frame_scene = render::build_scene(s, af);
            scene_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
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
            if (mine < todo.size()) {
                mpi::send_floats(pack_render(r), 0, 100);
                mpi::send_int64s(pack_counters(r), 0, 101);
            }
            continue;
        }
        write_frame(int(todo[mine]), r, scene_s);
        render_total += r.timings.render_s;
        for (int k = 1; k < K && round * size_t(K) + size_t(k) < todo.size(); ++k) {
            const std::vector<float> data = mpi::recv_floats(k, 100);
            const std::vector<std::int64_t> counters = mpi::recv_int64s(k, 101);
            comm_bytes += double(data.size()) * sizeof(float);
            const render::RenderResult other = unpack_render(data, counters, r);
            render_total += other.timings.render_s;
            write_frame(int(todo[round * size_t(K) + size_t(k)]), other, -1);  // built on rank k
        }
    }
    if (mpi::is_root()) {
        std::printf("  done: %zu frames rendered, %d reused, render time %.3f s summed over ranks", todo.size(), reused,
                    render_total);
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
    sub->add_option("--preset", o->preset,
                    "a built-in scene: 120cell, hypercube, 5cell, double-bubble, evolver, draining-bubble, "
                    "draining-double-bubble");
    sub->add_option("--set", o->sets, "override a scene value, key.path=value (repeatable), e.g. render.scheme=rgb2");
    sub->add_option("--scheme", o->scheme, "shorthand for --set render.scheme=SCHEME");
    sub->add_option("--size", o->size, "shorthand for camera.width/height, WIDTHxHEIGHT");
    sub->add_option("--threads", o->threads, "shorthand for --set render.threads=N (0 = all cores)");
    sub->add_option("-o,--output", o->output,
                    "the image file: NAME.exr (the PNG is written beside it as NAME.png) or NAME.png");
    sub->add_option("--out", o->out_dir, "directory for relative output names (created if missing)")
        ->capture_default_str();
    sub->add_flag("--print-preset", o->print_scene, "print the preset's scene file and exit");
    sub->add_flag("--list-presets", o->list_presets, "list the presets and exit");
    sub->add_flag("--quiet", o->quiet, "no progress bar");
    auto* frames = sub->add_option(
        "--frames", o->frames,
        "render a sequence of N frames (NAME.0001.exr ...), reusing frames finished with the same settings");
    sub->add_option("--rotate4d-per-frame", o->rotate_per_frame,
                    "4D rotation added per frame, PLANE:DEG,... (planes xy, xz, xw, yz, yw, zw): the cluster swirls");
    sub->add_option("--drift", o->drift, "noise thickness pattern drift per frame, world units downward");
    sub->add_option("--drain-seconds", o->drain_seconds,
                    "drainage model: seconds of drainage the sequence spans (frame k of N at film.thickness.time_s "
                    "+ T k/(N-1))");
    sub->add_flag("--overwrite", o->overwrite, "re-render frames whose files exist");
    sub->callback([&chosen, o, frames] {
        o->frames_given = frames->count() > 0;
        chosen = [o] { return run_render(*o); };
    });
}

}  // namespace plateau::cli
