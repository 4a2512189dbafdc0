// plateau view — the VTK front end: a cluster's thickness map, its interference colours under
// the 1 nm reference and under a cheaper scheme, and the per-vertex ΔE00 between them, in four
// linked 3D views with charts (viz/viewer.h). Interactive when a display is present; with
// --screenshot it renders one frame offscreen (under Xvfb) and exits; --export writes every
// array for ParaView.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>

#include "cli/commands.h"
#include "cli/options.h"
#include "common/error.h"
#include "common/parse.h"
#include "display.h"
#include "geometry/cluster.h"
#include "geometry/cluster_factory.h"
#include "geometry/polytope.h"
#include "render/scene.h"
#include "render/vertex_colours.h"
#include "thickness/thickness_field.h"
#include "viewer.h"

namespace plateau::cli {

namespace {

struct ViewOptions {
    std::string cluster, preset, bodies, scheme = "rgb2", schemes, resolution = "auto", field, size = "1200x700",
                                         camera, fov, screenshot, exported, rotate4d, rotate4d_step = "xw:2",
                                         exposure = "auto", dE_max, opacity = "0.35", keys, reference = "direct",
                                         time_s, up;
    SchemeOptionText scheme_text;
    bool normal_incidence = false, transparent = false, help_overlay = false, quiet = false;
};

constexpr const char* kPlanes[6] = {"xy", "xz", "xw", "yz", "yw", "zw"};

int plane_index(const std::string& p, const std::string& what, const std::string& text) {
    for (int i = 0; i < 6; ++i)
        if (p == kPlanes[i]) return i;
    throw Error(what + ": '" + text + "': unknown plane '" + p + "' (planes: xy, xz, xw, yz, yw, zw)");
}

/// "xw:30,yz:10" (plane:degrees pairs) or six angles "XY,XZ,XW,YZ,YW,ZW" as `plateau cluster` takes.
std::array<double, 6> parse_rotate4d(const std::string& text, std::array<double, 6> base) {
    if (text.find(':') == std::string::npos) {
        const auto a = parse_double_list(text, "--rotate4d");
        if (a.size() != 6)
            throw Error("--rotate4d: '" + text +
                        "': expected PLANE:DEG,... (e.g. xw:30) or six angles XY,XZ,XW,YZ,YW,ZW");
        std::array<double, 6> r{};
        std::copy(a.begin(), a.end(), r.begin());
        return r;
    }
    for (const auto& item : split_list(text, "--rotate4d")) {
        const auto c = item.find(':');
        if (c == std::string::npos) throw Error("--rotate4d: '" + text + "': '" + item + "' is not PLANE:DEG");
        base[static_cast<size_t>(plane_index(item.substr(0, c), "--rotate4d", text))] +=
            parse_double(item.substr(c + 1), "--rotate4d");
    }
    return base;
}

/// A default viewpoint off every symmetry axis that frames the cluster.
viz::ViewerCamera camera_from(const std::string& text, const geometry::Box3& box, double fov_deg,
                              const std::optional<render::CameraSettings>& preset) {
    viz::ViewerCamera cam;
    cam.fov_deg = fov_deg;
    const Imath::V3d centre = box.isEmpty() ? Imath::V3d(0, 0, 0) : box.center();
    const double radius = box.isEmpty() ? 1.0 : 0.5 * box.size().length() * 0.72;
    // Far enough that the cluster fits between a view's title and its notes.
    const double fit = radius / std::sin(fov_deg * std::numbers::pi / 360.0) * 1.25;
    double az = 35, el = 22, dist = fit;
    if (text.empty() && preset) {
        // The preset's direction of view, at the distance that frames the cluster in a view (the
        // presets are framed for 16:9 renders; the views are nearly square).
        Imath::V3d dir = preset->position - preset->look_at;
        if (dir.length() <= 0) dir = {0, 0, 1};
        cam.look_at = preset->look_at;
        cam.position = preset->look_at + dir.normalized() * std::max(fit, 0.0);
        cam.up = preset->up;
        return cam;
    }
    if (text.find('/') != std::string::npos) {
        const auto slash = text.find('/');
        const auto p = parse_double_list(text.substr(0, slash), "--camera");
        const auto l = parse_double_list(text.substr(slash + 1), "--camera");
        if (p.size() != 3 || l.size() != 3)
            throw Error("--camera: '" + text + "': expected PX,PY,PZ/LX,LY,LZ (position/look_at) or AZ,EL,DIST");
        cam.position = {p[0], p[1], p[2]};
        cam.look_at = {l[0], l[1], l[2]};
        if ((cam.position - cam.look_at).length() <= 0)
            throw Error("--camera: '" + text + "': the position equals the look-at point");
        return cam;
    }
    if (!text.empty()) {
        const auto v = parse_double_list(text, "--camera");
        if (v.size() != 3)
            throw Error("--camera: '" + text +
                        "': expected AZ,EL,DIST (degrees, degrees, world units) or PX,PY,PZ/LX,LY,LZ");
        az = v[0];
        el = v[1];
        dist = v[2];
        if (!(dist > 0)) throw Error("--camera: '" + text + "': the distance must be positive");
        if (std::abs(el) >= 90) throw Error("--camera: '" + text + "': the elevation must be inside (-90, 90) degrees");
    }
    const double a = az * std::numbers::pi / 180, e = el * std::numbers::pi / 180;
    cam.look_at = centre;
    cam.position = centre + dist * Imath::V3d(std::cos(e) * std::sin(a), std::sin(e), std::cos(e) * std::cos(a));
    return cam;
}

int run_view(const ViewOptions& o, const CLI::App* sub) {
    // --- validate everything before building anything
    if (o.cluster.empty() == o.preset.empty())
        throw Error(
            o.cluster.empty()
                ? std::string("give a cluster (") + geometry::cluster_names_help() + ") or --preset NAME (" +
                      "120cell, hypercube, 5cell, double-bubble, evolver, draining-bubble, draining-double-bubble)"
                : "give either a cluster or --preset, not both");
    const auto [width, height] = parse_size(o.size, "--size", {320, 240}, {8192, 8192});
    const int given_resolution =
        o.resolution == "auto" ? 0 : static_cast<int>(parse_int(o.resolution, "--resolution", 1, 64));
    const bool batch = !o.screenshot.empty() || !o.exported.empty();
    if (!batch && !viz::has_user_display())
        throw Error(
            "no display: DISPLAY is unset, so the interactive viewer cannot open a window. Use --screenshot "
            "FILE.png (renders offscreen under a private Xvfb) or --export FILE.vtp, or run under 'xvfb-run -a'");
    if (!o.screenshot.empty()) check_output_path(o.screenshot, "--screenshot");
    if (!o.exported.empty()) check_output_path(o.exported, "--export");
    std::optional<double> exposure;
    if (o.exposure != "auto") {
        exposure = parse_double(o.exposure, "--exposure");
        if (std::abs(*exposure) > 30)
            throw Error("--exposure: '" + o.exposure + "': must be 'auto' or in [-30, 30] stops");
    }
    std::optional<double> dE_max;
    if (!o.dE_max.empty()) {
        dE_max = parse_double(o.dE_max, "--dE-max");
        if (!(*dE_max > 0)) throw Error("--dE-max: '" + o.dE_max + "': must be positive");
    }
    const double opacity = parse_double(o.opacity, "--opacity");
    if (!(opacity > 0 && opacity <= 1)) throw Error("--opacity: '" + o.opacity + "': must be in (0, 1]");
    double fov = 30;
    if (!o.fov.empty()) {
        fov = parse_double(o.fov, "--fov");
        if (!(fov > 1 && fov < 170)) throw Error("--fov: '" + o.fov + "': must be in (1, 170) degrees");
    }
    render::ReferenceEvaluation ref_mode = render::ReferenceEvaluation::Direct;
    if (o.reference == "table")
        ref_mode = render::ReferenceEvaluation::Table;
    else if (o.reference != "direct")
        throw Error("--reference: '" + o.reference + "': expected direct or table");
    std::vector<std::string> keys;
    if (!o.keys.empty()) keys = split_list(o.keys, "--keys");

    // --- the scene: a preset, or a cluster with the default scene around it. build_scene is the
    // renderer's: the same cluster, placement and thickness field as `plateau render`.
    std::optional<render::SceneSettings> preset;
    if (!o.preset.empty()) preset = render::load_preset(o.preset, {});
    render::SceneSettings scene;
    if (preset)
        scene = *preset;
    else
        scene.cluster.spec = o.cluster;
    SchemeOptionText st = o.scheme_text;
    if (preset) {
        if (!sub->count("--ior")) st.ior = preset->ior;
        if (!sub->count("--illuminant")) st.illuminant = preset->illuminant;
        if (!sub->count("--observer")) st.observer = preset->observer;
        if (!sub->count("--incoherent-above") && preset->incoherent_above_nm)
            st.incoherent_above = format_shortest(*preset->incoherent_above_nm);
    }
    if (!o.bodies.empty()) scene.cluster.bodies = o.bodies;
    if (!o.up.empty()) {
        // As render's cluster.up: the axis of a cluster file that points up (Evolver files are
        // often z-up); named clusters and presets are y-up.
        if (o.up != "x" && o.up != "y" && o.up != "z") throw Error("--up: '" + o.up + "': expected x, y or z");
        if (o.up != "y" && (preset || geometry::is_named_cluster(o.cluster)))
            throw Error("--up: '" + o.up + "': applies only to a cluster file (named clusters and presets are y-up)");
        scene.cluster.up = o.up[0];
    }
    if (!o.rotate4d.empty()) scene.cluster.rotate4d_deg = parse_rotate4d(o.rotate4d, scene.cluster.rotate4d_deg);
    if (!o.field.empty())
        scene.thickness = thickness::parse_thickness_params(o.field, "--thickness-field", scene.thickness);
    if (!o.time_s.empty()) {
        if (scene.thickness.model != thickness::ThicknessModel::Drainage)
            throw Error("--time-s: the noise field does not evolve; add --thickness-field model=drainage");
        scene.thickness.time_s = parse_double(o.time_s, "--time-s");
        if (!(scene.thickness.time_s >= 0 && scene.thickness.time_s <= 1e10))
            throw Error("--time-s: '" + o.time_s + "': must be in [0, 1e10] seconds");
    }
    const thickness::ThicknessParams& tp = scene.thickness;
    const auto options = parse_scheme_options(st);

    // The step of the 4D rotation key.
    int step_plane = 2;
    double step_deg = 5;
    {
        const auto c = o.rotate4d_step.find(':');
        if (c == std::string::npos)
            throw Error("--rotate4d-step: '" + o.rotate4d_step + "': expected PLANE:DEG, e.g. xw:2");
        step_plane = plane_index(o.rotate4d_step.substr(0, c), "--rotate4d-step", o.rotate4d_step);
        step_deg = parse_double(o.rotate4d_step.substr(c + 1), "--rotate4d-step");
    }

    // Schemes: the chosen one first, then the chart's others.
    std::vector<std::string> schemes = {o.scheme};
    if (!o.schemes.empty())
        for (const auto& s : spectral::split_scheme_list(o.schemes, "--schemes"))
            if (std::find(schemes.begin(), schemes.end(), s) == schemes.end()) schemes.push_back(s);
    spectral::make_scheme(o.scheme, options, "--scheme");
    render::VertexColouring colouring(options, schemes, ref_mode, "--schemes");

    // Errors: unknown cluster, missing or bad file, rotate4d on a non-polytope.
    const auto built = std::make_shared<const render::BuiltScene>(render::build_scene(scene));
    const geometry::Cluster* cluster = built->cluster.get();
    // auto: about kTargetVertices vertices, so that the colours resolve the thickness fringes
    // (colours are interpolated linearly between vertices) and recolouring stays fast.
    int resolution = given_resolution;
    if (!resolution) {
        constexpr double kTargetVertices = 80000;
        if (cluster->as_mesh()) {
            const double v = static_cast<double>(cluster->tessellate(1).vertex_count());
            resolution = std::clamp(static_cast<int>(std::ceil(std::sqrt(kTargetVertices / std::max(1.0, v)))), 1, 8);
        } else {
            const double v6 = static_cast<double>(cluster->tessellate(6).vertex_count());
            resolution = std::clamp(static_cast<int>(6 * std::sqrt(kTargetVertices / std::max(1.0, v6))), 6, 48);
        }
    }
    const bool polytope = dynamic_cast<const geometry::PolytopeCluster*>(cluster) != nullptr;

    viz::ViewerSource source;
    {
        char buf[256];
        std::snprintf(buf, sizeof buf, "%s: %d bubble%s, %zu films",
                      preset ? preset->name.c_str() : cluster->name().c_str(), cluster->bounded_region_count(),
                      cluster->bounded_region_count() == 1 ? "" : "s", cluster->films().size());
        source.label = buf;
        std::snprintf(
            buf, sizeof buf,
            "bubble top %.0f nm, middle %.0f nm, bottom %.0f nm\nnoise \xC2\xB1%.0f nm, %d octaves, seed %llu",
            tp.top_nm, tp.base_nm, tp.bottom_nm, tp.amplitude_nm, tp.octaves, static_cast<unsigned long long>(tp.seed));
        source.field_label = buf;
        if (tp.model == thickness::ThicknessModel::Drainage) {
            const auto& d = tp.drainage;
            std::snprintf(
                buf, sizeof buf, "drainage t = %s s, %s, floor %s nm\n%s%s", format_shortest(tp.time_s).c_str(),
                d.slip_nm > 0 ? ("slip " + format_shortest(d.slip_nm) + " nm").c_str() : "immobile",
                format_shortest(d.floor_nm).c_str(),
                d.initial == thickness::DrainageParams::Initial::Noise
                    ? "from the noise field"
                    : ("from " + format_shortest(d.initial_nm) + " nm").c_str(),
                d.evaporation_nm_s > 0 ? (", evaporation " + format_shortest(d.evaporation_nm_s) + " nm/s").c_str()
                                       : "");
            source.field_label = buf;
        }
    }
    source.can_rotate4d = polytope;
    source.rotate4d_step =
        std::string(kPlanes[step_plane]) + " " + (step_deg >= 0 ? "+" : "") + format_shortest(step_deg) + " deg";
    {
        // Step k of the 4D rotation is frame k of a `plateau render --frames` animation with
        // rotate4d-per-frame = the step: the films keep their thickness pattern as they swirl and
        // the cluster keeps frame 0's placement.
        std::array<double, 6> per_step{};
        per_step[static_cast<size_t>(step_plane)] = step_deg;
        auto first = std::make_shared<const render::ThicknessMesh>(
            render::tessellate_with_thickness(*cluster, resolution, built->scene().thickness_nm));
        source.build = [scene, built, per_step, resolution, first](int step) {
            if (step == 0) return *first;
            render::AnimationFrame af;
            af.frame = step;
            af.rotate4d_per_frame_deg = per_step;
            af.reference = built.get();
            const render::BuiltScene b = render::build_scene(scene, af);
            return render::tessellate_with_thickness(*b.cluster, resolution, b.scene().thickness_nm);
        };
    }

    viz::ViewerSettings vs;
    vs.width = width;
    vs.height = height;
    vs.camera = camera_from(o.camera, cluster->bounds(), preset && o.fov.empty() ? preset->camera.fov_deg : fov,
                            preset ? std::optional(preset->camera) : std::nullopt);
    vs.normal_incidence = o.normal_incidence;
    vs.transparent = o.transparent;
    vs.film_opacity = opacity;
    vs.dE_max = dE_max;
    vs.exposure_stops = exposure;
    vs.screenshot = o.screenshot;
    vs.keys = keys;
    vs.show_help = o.help_overlay;
    vs.quiet = o.quiet;

    const render::ThicknessMesh mesh0 = source.build(0);
    std::printf("view %s: %zu vertices, %zu triangles (resolution %d)\n", source.label.c_str(),
                mesh0.mesh.vertex_count(), mesh0.mesh.triangle_count(), resolution);

    if (!o.exported.empty()) {
        const double e = exposure ? *exposure : viz::view_auto_exposure(mesh0, colouring);
        colouring.update(mesh0, vs.camera.position, o.normal_incidence);
        viz::export_view_vtp(
            o.exported, mesh0, colouring, e,
            {{"cluster", source.label},
             {"thickness_field", thickness::format_thickness_params(tp)},
             {"incidence", o.normal_incidence ? "normal" : "from the camera"},
             {"camera_position", format_shortest(vs.camera.position.x) + "," + format_shortest(vs.camera.position.y) +
                                     "," + format_shortest(vs.camera.position.z)}});
        std::printf("  wrote %s (%zu points: thickness_nm, cos_incidence, colour_full, XYZ_full", o.exported.c_str(),
                    mesh0.mesh.vertex_count());
        for (const auto& s : colouring.schemes()) {
            const std::string k = viz::scheme_array_suffix(s.spec);
            std::printf(", colour_%s, XYZ_%s, dE00_%s", k.c_str(), k.c_str(), k.c_str());
        }
        std::printf(")\n");
    }
    if (!batch || !o.screenshot.empty()) {
        const viz::ViewerReport r = viz::run_viewer(source, colouring, vs);
        for (size_t i = 0; i < r.stats.size() && i < colouring.schemes().size(); ++i) {
            const auto& s = colouring.schemes()[i];
            std::printf("  %-22s %4zu nodes: dE00 per vertex mean %.3f, p95 %.3f, max %.3f\n", s.spec.c_str(), s.nodes,
                        r.stats[i].mean, r.stats[i].p95, r.stats[i].max);
        }
        const char* ref = ref_mode == render::ReferenceEvaluation::Table ? "table" : "direct";
        auto show = [&](const char* what, const viz::RecolourTiming& t) {
            std::printf(
                "  %s: %.1f ms = angles %.1f + full (%s) %.1f + schemes %.1f + dE00 %.1f + display colours %.1f", what,
                t.total_s * 1e3, t.spectral.cos_s * 1e3, ref, t.spectral.reference_s * 1e3, t.spectral.schemes_s * 1e3,
                t.spectral.delta_e_s * 1e3, t.display_s * 1e3);
            if (t.exposure_s > 0.0005) std::printf(" + auto exposure %.1f", t.exposure_s * 1e3);
            if (t.mesh_s > 0.0005) std::printf(" + mesh %.1f", t.mesh_s * 1e3);
            std::printf("\n");
        };
        if (!r.recolours.empty()) show("first colouring", r.recolours.front());
        if (r.recolours.size() > 1) {
            std::vector<viz::RecolourTiming> later(r.recolours.begin() + 1, r.recolours.end());
            std::sort(later.begin(), later.end(), [](const auto& x, const auto& y) { return x.total_s < y.total_s; });
            show(("recolouring (median of " + std::to_string(later.size()) + ")").c_str(), later[later.size() / 2]);
        }
        if (!r.screenshot.empty())
            std::printf("  wrote %s (%dx%d, exposure %+.2f stops%s; render %.0f ms)\n", r.screenshot.c_str(), width,
                        height, r.exposure_stops, r.exposure_auto ? ", auto" : "", r.render_s * 1e3);
    }
    return 0;
}

}  // namespace

void register_view(CLI::App& root, Action& chosen) {
    auto* sub = root.add_subcommand(
        "view", "VTK front end: thickness map, reference and scheme colours, per-vertex dE00 and charts on a cluster");
    auto o = std::make_shared<ViewOptions>();
    sub->add_option("cluster", o->cluster, std::string("the cluster: ") + geometry::cluster_names_help());
    sub->add_option("--preset", o->preset,
                    "a built-in scene instead (cluster, thickness field, camera, film index): "
                    "120cell, hypercube, 5cell, double-bubble, evolver, draining-bubble, draining-double-bubble");
    sub->add_option("--bodies", o->bodies, "bodies CSV of an OFF file (default: NAME.bodies.csv beside it)");
    sub->add_option("--up", o->up, "a cluster file's axis that points up: x, y (default) or z, as render's cluster.up");
    sub->add_option("--scheme", o->scheme, "the scheme shown in views 3 and 4 (see 'plateau schemes')")
        ->capture_default_str();
    sub->add_option("--schemes", o->schemes, "more schemes for the chart (and for the n/p keys), comma-separated");
    sub->add_option("--resolution", o->resolution,
                    "subdivisions per film edge (analytic clusters) or per triangle edge (meshes), 1..64, or auto "
                    "(about 80000 vertices; 6 for the 120-cell)")
        ->capture_default_str();
    sub->add_option("--thickness-field", o->field,
                    "thickness field key=value,... (base_nm, amplitude_nm, top_nm, bottom_nm, anisotropy, octaves, "
                    "lacunarity, gain, warp, frequency, relative, seed, up)");
    sub->add_option("--time-s", o->time_s,
                    "drainage model: the time in seconds the films have drained (film.thickness.time_s)");
    sub->add_flag("--normal-incidence", o->normal_incidence, "colour every vertex at normal incidence (0 deg)");
    sub->add_option("--screenshot", o->screenshot, "render offscreen, write this PNG and exit");
    sub->add_option("--size", o->size, "window / screenshot size WIDTHxHEIGHT")->capture_default_str();
    sub->add_option(
        "--camera", o->camera,
        "AZ,EL,DIST (degrees about the cluster's centre, world units) or PX,PY,PZ/LX,LY,LZ (position/look-at)");
    sub->add_option("--fov", o->fov, "vertical field of view in degrees (default 30, or the preset's)");
    sub->add_option("--export", o->exported, "write the mesh with every array shown as VTK XML PolyData (.vtp)");
    sub->add_option("--rotate4d", o->rotate4d,
                    "polytopes: 4D rotation before projection, PLANE:DEG,... (planes xy,xz,xw,yz,yw,zw) or six angles");
    sub->add_option("--rotate4d-step", o->rotate4d_step, "what the ] and [ keys add to the 4D rotation, PLANE:DEG")
        ->capture_default_str();
    sub->add_option("--exposure", o->exposure, "display exposure in stops, or auto (99.5th percentile of full -> 1)")
        ->capture_default_str();
    sub->add_option("--dE-max", o->dE_max,
                    "fixed dE00 colour range [0, MAX] (default: automatic, the 99th percentile)");
    sub->add_flag("--transparent", o->transparent, "start with transparent films");
    sub->add_option("--opacity", o->opacity, "opacity of transparent films, (0, 1]")->capture_default_str();
    sub->add_option(
        "--keys", o->keys,
        "key presses applied before the screenshot, comma-separated (n,p,t,i,[,],d,Left,Right,Up,Down,r,h)");
    sub->add_flag("--help-overlay", o->help_overlay, "start with the key help shown");
    sub->add_option("--reference", o->reference,
                    "how full is evaluated: direct (401 nodes per vertex) or table (the lut scheme: 2 nm x 1/64 "
                    "sqrt(cos), bicubic)")
        ->capture_default_str();
    sub->add_flag("--quiet", o->quiet, "no messages from the interactive window");
    add_scheme_options(sub, o->scheme_text);
    sub->callback([&chosen, o, sub] { chosen = [o, sub] { return run_view(*o, sub); }; });
}

}  // namespace plateau::cli
