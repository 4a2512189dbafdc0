// Plateau — scene files: JSON text (a file, a preset or --set overrides) to SceneSettings.
// Building what the settings describe is in scene_build.cpp.
#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <tuple>

#include "common/error.h"
#include "common/json_reader.h"
#include "common/limits.h"
#include "common/parse.h"
#include "common/version.h"
#include "geometry/cluster_factory.h"
#include "geometry/evolver_io.h"
#include "render/aov.h"
#include "render/auto_scheme.h"
#include "render/presets.h"
#include "render/scene.h"

namespace plateau::render {

namespace fs = std::filesystem;
using Imath::V3d;

namespace {

V3d v3(const std::vector<double>& v) { return {v[0], v[1], v[2]}; }
std::vector<double> vec(const V3d& v) { return {v.x, v.y, v.z}; }

std::string resolve_path(const std::string& p, const std::string& base_dir) {
    if (p.empty()) return p;
    if (p.rfind("$data/", 0) == 0) return (fs::path(PLATEAU_DATA_DIR) / p.substr(6)).string();
    const fs::path path(p);
    if (path.is_absolute() || base_dir.empty()) return p;
    return (fs::path(base_dir) / path).string();
}

/// A point of the scene: three numbers, each within ±limits::kMaxCoordinate.
V3d point(JsonObject& o, const std::string& key, const V3d& fallback) {
    const V3d p = v3(o.get_numbers(key, vec(fallback), 3));
    for (double x : {p.x, p.y, p.z})
        if (std::abs(x) > limits::kMaxCoordinate)
            o.fail(key, format_shortest(x) + " is out of range [-" + format_shortest(limits::kMaxCoordinate) + ", " +
                            format_shortest(limits::kMaxCoordinate) + "]");
    return p;
}

void parse_camera(JsonObject o, CameraSettings& c) {
    c.position = point(o, "position", c.position);
    c.look_at = point(o, "look_at", c.look_at);
    c.up = point(o, "up", c.up);
    if ((c.look_at - c.position).length() == 0) o.fail("look_at", "is the camera position: the camera sees nothing");
    if (c.up.length() == 0 || c.up.normalized().cross((c.look_at - c.position).normalized()).length() < 1e-9)
        o.fail("up", "is zero or parallel to the viewing direction");
    c.fov_deg = o.get_number("fov_deg", c.fov_deg, 0, 180, true, true);
    c.width = int(o.get_int("width", c.width, 1, limits::kMaxImageSide));
    c.height = int(o.get_int("height", c.height, 1, limits::kMaxImageSide));
    if (double(c.width) * c.height > limits::kMaxImagePixels)
        o.fail("width", std::to_string(c.width) + " x " + std::to_string(c.height) + " exceeds " +
                            format_shortest(limits::kMaxImagePixels / 1e6) + " megapixels");
    o.finish();
}

void parse_cluster(JsonObject o, ClusterSettings& c, const std::string& base_dir) {
    const bool has_name = o.has("name"), has_file = o.has("file");
    if (has_name && has_file) o.fail("file", "give either 'name' or 'file', not both");
    if (has_file)
        c.spec = resolve_path(o.get_string("file", ""), base_dir);
    else
        c.spec = o.get_string("name", c.spec);
    if (!has_file && !geometry::is_named_cluster(c.spec)) {
        // A Surface Evolver file (or another mesh) may be given as the name too.
        if (!geometry::is_cluster_file_name(c.spec))
            o.fail("name", "'" + c.spec + "' is not a cluster name (" + geometry::cluster_names_help() +
                               "); use \"file\" for a mesh");
        c.spec = resolve_path(c.spec, base_dir);
    }
    c.up = o.get_choice("up", std::string(1, c.up), {"x", "y", "z"})[0];
    if (o.has("fit")) c.fit = o.get_choice("fit", "unit", {"unit", "none"});
    if (c.up != 'y' && geometry::is_named_cluster(c.spec))
        o.fail("up", "applies only to a cluster file (named clusters are y-up)");
    c.evolve = o.get_string("evolve", c.evolve);
    if (!c.evolve.empty() && !(geometry::is_evolver_file_name(c.spec) && !geometry::is_named_cluster(c.spec)))
        o.fail("evolve",
               "Evolver commands apply only to a Surface Evolver datafile or dump (.fe, .dmp), not '" + c.spec + "'");
    c.evolve_timeout_s = o.get_number("evolve_timeout_s", c.evolve_timeout_s, 0, 1e6, true);
    c.bodies = resolve_path(o.get_string("bodies", ""), base_dir);
    c.scale = o.get_number("scale", c.scale, 0, 1e6, true);
    c.position = point(o, "position", c.position);
    c.pole = int(o.get_int("pole", c.pole, -1, 1000000));
    c.quaternion = [&] {
        const auto q =
            o.get_numbers("quaternion", {c.quaternion[0], c.quaternion[1], c.quaternion[2], c.quaternion[3]}, 4);
        if (q[0] == 0 && q[1] == 0 && q[2] == 0 && q[3] == 0) o.fail("quaternion", "must not be zero");
        return std::array<double, 4>{q[0], q[1], q[2], q[3]};
    }();
    JsonObject r = o.get_object("rotate4d");
    static const char* planes[6] = {"xy", "xz", "xw", "yz", "yw", "zw"};
    for (int i = 0; i < 6; ++i)
        c.rotate4d_deg[size_t(i)] = r.get_number(planes[i], c.rotate4d_deg[size_t(i)], -1e6, 1e6);
    r.finish();
    o.finish();
}

void parse_thickness(JsonObject o, thickness::ThicknessParams& p, const std::string& file) {
    // Build "key=value,..." from the object and let the thickness module validate it; unknown
    // keys are caught here first so that they get a did-you-mean suggestion.
    std::string text;
    for (const auto& key : thickness::thickness_param_keys()) {
        const nlohmann::json* v = o.get_raw(key);
        if (!v) continue;
        std::string value;
        if (v->is_number())
            value = format_shortest(v->get<double>());
        else if (v->is_boolean())
            value = v->get<bool>() ? "true" : "false";
        else if (v->is_string())
            value = v->get<std::string>();
        else if (v->is_array() && v->size() == 3 && (*v)[0].is_number() && (*v)[1].is_number() && (*v)[2].is_number())
            value = format_shortest((*v)[0].get<double>()) + ":" + format_shortest((*v)[1].get<double>()) + ":" +
                    format_shortest((*v)[2].get<double>());
        else
            o.fail(key, "expected a number, boolean or [x, y, z], got " +
                            v->dump(-1, ' ', false, nlohmann::json::error_handler_t::replace).substr(0, 60));
        text += (text.empty() ? "" : ",") + key + "=" + value;
    }
    o.finish();
    if (!text.empty()) p = thickness::parse_thickness_params(text, file + ": film.thickness", p);
}

void parse_room(JsonObject& o, RoomSettings& r) {
    r.center = v3(o.get_numbers("center", vec(r.center), 3));
    r.size = v3(o.get_numbers("size", vec(r.size), 3));
    r.window_radiance = o.get_number("window_radiance", r.window_radiance, 0, 1e6);
    r.light_radiance = o.get_number("light_radiance", r.light_radiance, 0, 1e6);
    r.wall_radiance = o.get_number("wall_radiance", r.wall_radiance, 0, 1e6);
    r.floor_radiance = o.get_number("floor_radiance", r.floor_radiance, 0, 1e6);
    r.ceiling_radiance = o.get_number("ceiling_radiance", r.ceiling_radiance, 0, 1e6);
    const auto grid = o.get_numbers("light_grid", {double(r.light_grid_x), double(r.light_grid_z)}, 2);
    if (grid[0] < 0 || grid[1] < 0 || grid[0] > 100 || grid[1] > 100 || grid[0] != std::floor(grid[0]) ||
        grid[1] != std::floor(grid[1]))
        o.fail("light_grid", "expected two integers in [0, 100]");
    r.light_grid_x = int(grid[0]), r.light_grid_z = int(grid[1]);
    r.light_size = o.get_number("light_size", r.light_size, 0, 1e6);
    r.window_spectrum = o.get_string("window_spectrum", r.window_spectrum);
    r.light_spectrum = o.get_string("light_spectrum", r.light_spectrum);
    for (const auto& [key, text] :
         {std::pair{"window_spectrum", r.window_spectrum}, {"light_spectrum", r.light_spectrum}}) {
        try {
            colour::Illuminant::parse(text, "");
        } catch (const Error& e) {
            o.fail(key, std::string(e.what()).substr(2));  // "'X': unknown illuminant (expected ...)"
        }
    }
    for (double v : {r.size.x, r.size.y, r.size.z})
        if (!(v > 0)) o.fail("size", "every extent must be > 0");
    if (const nlohmann::json* w = o.get_raw("windows")) {
        if (!w->is_array()) o.fail("windows", "expected an array of windows");
        r.windows.clear();
        for (size_t i = 0; i < w->size(); ++i) {
            JsonObject win((*w)[i], o.where("windows") + "[" + std::to_string(i) + "]", o.file());
            RoomSettings::Window x;
            x.wall = win.get_choice("wall", "back", {"back", "front", "left", "right"});
            x.u = win.get_number("u", 0, -1e6, 1e6);
            x.v = win.get_number("v", 0, -1e6, 1e6);
            x.width = win.get_number("width", 2, 0, 1e6, true);
            x.height = win.get_number("height", 2, 0, 1e6, true);
            const auto panes = win.get_numbers("panes", {2, 2}, 2);
            if (panes[0] < 1 || panes[1] < 1 || panes[0] > 100 || panes[1] > 100)
                win.fail("panes", "expected two integers in [1, 100]");
            x.panes_x = int(panes[0]), x.panes_y = int(panes[1]);
            win.finish();
            r.windows.push_back(x);
        }
    }
}

void parse_environment(JsonObject o, SceneSettings& s, const std::string& base_dir) {
    s.environment_type = o.get_choice("type", s.environment_type, {"room", "latlong"});
    if (s.environment_type == "room") {
        parse_room(o, s.room);
    } else {
        s.latlong.file = resolve_path(o.get_string("file", ""), base_dir);
        if (s.latlong.file.empty()) o.fail("file", "a latlong environment needs a file");
        s.latlong.intensity = o.get_number("intensity", s.latlong.intensity, 0, 1e9);
        s.latlong.rotation_deg = o.get_number("rotation_deg", s.latlong.rotation_deg, -1e6, 1e6);
    }
    o.finish();
}

void parse_render(JsonObject o, SceneSettings& s) {
    RenderSettings& r = s.render;
    s.scheme = o.get_string("scheme", s.scheme);
    s.illuminant = o.get_string("illuminant", s.illuminant);
    s.observer = o.get_string("observer", s.observer);
    r.polarisation_tracked = o.get_choice("polarisation", r.polarisation_tracked ? "tracked" : "averaged",
                                          {"averaged", "tracked"}) == "tracked";
    if (o.has("incoherent_above_nm")) s.incoherent_above_nm = o.get_optional_number("incoherent_above_nm", 0, 1e9);
    r.throughput_cutoff = o.get_number("throughput_cutoff", r.throughput_cutoff, 0, 1);
    // render.spp, or its older name render.samples_per_pixel.
    if (o.has("spp") && o.has("samples_per_pixel"))
        o.fail("samples_per_pixel", "give render.spp or its older name render.samples_per_pixel, not both");
    r.samples_per_pixel = int(o.get_int(o.has("samples_per_pixel") ? "samples_per_pixel" : "spp", r.samples_per_pixel,
                                        1, limits::kMaxSamplesPerPixel));
    if (o.has("filter")) {
        const std::string f = o.get_string("filter", "");
        try {
            r.filter = PixelFilter::parse(f, "");
        } catch (const Error& e) {
            o.fail("filter", std::string(e.what()).substr(2));
        }
    }
    r.adaptive_spp = int(o.get_int("adaptive_spp", r.adaptive_spp, 0, limits::kMaxSamplesPerPixel));
    r.adaptive_step = int(o.get_int("adaptive_step", r.adaptive_step, 0, limits::kMaxSamplesPerPixel));
    r.adaptive_threshold = o.get_number("adaptive_threshold", r.adaptive_threshold, 0, 1000);
    r.adaptive_pool = o.get_bool("adaptive_pool", r.adaptive_pool);
    r.adaptive_test =
        o.get_choice("adaptive_test", adaptive_test_name(r.adaptive_test), {"curvature", "contrast"}) == "contrast"
            ? AdaptiveTest::Contrast
            : AdaptiveTest::Curvature;
    if (r.adaptive_step != 0 && r.adaptive_spp > r.samples_per_pixel && !r.active_adaptive_step())
        o.fail("adaptive_step", std::to_string(r.adaptive_step) + ": must lie between render.spp (" +
                                    std::to_string(r.samples_per_pixel) + ") and render.adaptive_spp (" +
                                    std::to_string(r.adaptive_spp) + "), or be 0");
    r.threads = int(o.get_int("threads", r.threads, 0, 4096));
    r.seed = std::uint64_t(o.get_int("seed", long(r.seed), 0, (1L << 53)));
    r.max_hits = int(o.get_int("max_hits", r.max_hits, 1, limits::kMaxHitsPerRay));
    r.progress = o.get_bool("progress", r.progress);
    s.stereo.mode = o.get_choice("stereo", s.stereo.mode, {"off", "side-by-side", "anaglyph"});
    if (o.has("eye_separation")) s.stereo.eye_separation = o.get_number("eye_separation", 0, 0, 1e6);
    if (o.has("convergence_distance"))
        s.stereo.convergence_distance = o.get_number("convergence_distance", 1, 0, 1e9, true);
    JsonObject sc = o.get_object("shortcuts");
    for (const auto& sh : shortcut_table()) r.shortcuts.*sh.flag = sc.get_bool(sh.name, r.shortcuts.*sh.flag);
    sc.finish();
    o.finish();
}

void parse_output(JsonObject o, SceneSettings& s) {
    OutputSettings& out = s.output;
    // Without names, a scene writes NAME.exr and NAME.png.
    out.exr = o.get_string("exr", s.name + ".exr");
    out.png = o.get_string("png", s.name + ".png");
    out.ocio = o.get_string("ocio", out.ocio);
    // Each name's extension must say what is written there (EXR, PNG, an OCIO config).
    for (const auto& [key, name, ext] : {std::tuple{"exr", out.exr, ".exr"}, std::tuple{"png", out.png, ".png"},
                                         std::tuple{"ocio", out.ocio, ".ocio"}}) {
        if (name.empty()) continue;
        std::string e = fs::path(name).extension().string();
        std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
        if (e != ext)
            o.fail(key, "'" + name + "': expected a file name ending in " + ext +
                            (e.empty() ? std::string(" (it has no extension)") : " (not " + e + ")"));
    }
    s.render.aovs = o.get_strings("aovs", s.render.aovs);
    for (const auto& a : s.render.aovs)
        if (!find_aov(a)) {
            const auto [best, bd] = nearest_name(a, aov_names());
            o.fail("aovs", "unknown AOV '" + a + "'" + (bd <= 3 ? " (did you mean '" + best + "'?)" : "") +
                               "; known: " + aov_name_list());
        }
    s.render.spectral = o.get_bool("spectral", s.render.spectral);
    out.colorspace = o.get_choice("colorspace", out.colorspace, {"lin_rec709", "ACEScg"});
    out.compression = o.get_string("compression", out.compression);
    if (const std::string why = io::exr_compression_problem(out.compression); !why.empty()) o.fail("compression", why);
    out.precision = o.get_choice("precision", out.precision, {"auto", "float", "half"});
    out.png_level = int(o.get_int("png_level", out.png_level, 0, 9));
    if (const nlohmann::json* e = o.get_raw("exposure")) {
        if (e->is_string() && e->get<std::string>() == "auto")
            out.exposure_auto = true;
        else if (e->is_number()) {
            out.exposure_auto = false;
            out.exposure_stops = o.get_number("exposure", 0, -30, 30);
        } else
            o.fail("exposure", "expected \"auto\" or a number of stops, got " +
                                   e->dump(-1, ' ', false, nlohmann::json::error_handler_t::replace).substr(0, 60));
    }
    out.view = o.get_choice("view", out.view, {"aces", "standard"});
    out.gamut_compress = o.get_bool("gamut_compression", out.gamut_compress);
    o.finish();
}

}  // namespace

SceneSettings parse_scene(const std::string& text, const std::string& filename, const std::string& base_dir,
                          const std::vector<std::string>& overrides) {
    nlohmann::json doc = parse_json_text(text, filename);
    for (const auto& o : overrides) apply_json_override(doc, o);
    SceneSettings s;
    s.source = filename;
    // Anti-aliasing: RenderSettings' defaults (render/renderer.h), measured in docs/render.md.
    // Depth is bounded by parse_json_text and apply_json_override, so this recursion is shallow;
    // strings that are not UTF-8 (--set takes raw bytes) are shown with U+FFFD.
    s.canonical_json = doc.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
    JsonObject root(doc, "", filename);
    s.name = root.get_string("name", fs::path(filename).stem().string());
    parse_camera(root.get_object("camera"), s.camera);
    parse_cluster(root.get_object("cluster"), s.cluster, base_dir);
    {
        JsonObject film = root.get_object("film");
        s.ior = film.get_string("ior", s.ior);
        optics::IorModel::parse(s.ior, filename + ": film.ior");  // validate now
        parse_thickness(film.get_object("thickness"), s.thickness, filename);
        film.finish();
    }
    parse_environment(root.get_object("environment"), s, base_dir);
    parse_render(root.get_object("render"), s);
    parse_output(root.get_object("output"), s);
    root.finish();
    if (s.stereo.mode == "anaglyph" && s.render.spectral)
        throw Error(filename + ": render.stereo: an anaglyph has no spectral channels (set output.spectral to false)");
    if (s.stereo.on()) {
        eye_separation(s.camera, s.stereo);  // validate now: the camera's look_at must differ from its position
    }
    // Validate the scheme now, so a bad scheme fails before anything is built.
    if (is_auto_scheme(s.scheme)) {
        validate_scene_scheme(s, s.scheme);
        if (s.render.spectral)
            throw Error(filename +
                        ": output.spectral: needs a named deterministic spectral-path scheme (render.scheme is " +
                        s.scheme + ", chosen only when the scene is built)");
    } else {
        const auto scheme = make_scene_scheme(s, s.scheme);
        const auto* path = dynamic_cast<const spectral::SpectralPathScheme*>(scheme.get());
        if (s.render.spectral && (!path || path->stochastic()))
            throw Error(filename + ": output.spectral: needs a deterministic spectral-path scheme (render.scheme is " +
                        s.scheme + ")");
    }
    return s;
}

SceneSettings load_scene_file(const std::string& path, const std::vector<std::string>& overrides) {
    std::ifstream in(path, std::ios::binary);
    if (!in)
        throw Error(path + ": cannot read the scene file (" +
                    (fs::exists(path) ? "permission denied" : "no such file") + ")");
    std::stringstream ss;
    ss << in.rdbuf();
    return parse_scene(ss.str(), path, fs::path(path).parent_path().string(), overrides);
}

SceneSettings load_preset(const std::string& name, const std::vector<std::string>& overrides) {
    const std::string text = preset_text(name);
    SceneSettings s = parse_scene(text, "preset:" + name, "", overrides);
    s.source = "preset:" + name;
    return s;
}

}  // namespace plateau::render

namespace plateau::render {

std::vector<std::string> preset_names() {
    std::vector<std::string> out;
    for (const auto& [name, text] : preset_table()) out.push_back(name);
    std::sort(out.begin(), out.end());  // "evolver" before "evolver-cluster"
    return out;
}

SceneSettings load_scene_or_preset(const std::string& file, const std::string& preset,
                                   const std::vector<std::string>& overrides) {
    if (file.empty() == preset.empty()) {
        std::string list;
        for (const auto& n : preset_names()) list += (list.empty() ? "" : ", ") + n;
        throw Error(file.empty() ? "give a scene file or --preset NAME (presets: " + list + ")"
                                 : "give either a scene file or --preset, not both");
    }
    return preset.empty() ? load_scene_file(file, overrides) : load_preset(preset, overrides);
}

std::string preset_text(const std::string& name) {
    for (const auto& [n, text] : preset_table())
        if (n == name) return text;
    std::string list;
    for (const auto& n : preset_names()) list += (list.empty() ? "" : ", ") + n;
    throw Error("--preset: '" + name + "': unknown preset (known: " + list + ")");
}

}  // namespace plateau::render

namespace plateau::render {

std::string settings_hash(const SceneSettings& s, const std::string& extra) {
    nlohmann::json doc = nlohmann::json::parse(s.canonical_json, nullptr, false);
    if (doc.is_object()) {
        if (auto r = doc.find("render"); r != doc.end() && r->is_object()) r->erase("threads"), r->erase("progress");
        if (auto o = doc.find("output"); o != doc.end() && o->is_object())
            o->erase("exr"), o->erase("png"), o->erase("ocio");
        doc.erase("name");
    }
    // Sorted keys (nlohmann's object is a std::map), so the order of keys in the file is irrelevant.
    // The effective sampling and film settings too: a default that changes between versions
    // (anti-aliasing, the thickness field) changes the pixels without changing the scene text.
    const RenderSettings& r = s.render;
    const std::string effective =
        "spp=" + std::to_string(r.samples_per_pixel) + ",adaptive_spp=" + std::to_string(r.adaptive_spp) +
        ",adaptive_step=" + std::to_string(r.adaptive_step) +
        ",adaptive_threshold=" + format_shortest(r.adaptive_threshold) +
        ",adaptive_test=" + adaptive_test_name(r.adaptive_test) + ",adaptive_pool=" + (r.adaptive_pool ? "1" : "0") +
        ",filter=" + r.filter.name() + ",seed=" + std::to_string(r.seed) + ";" +
        thickness::format_thickness_params(s.thickness);
    const std::string text = doc.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n" + effective +
                             "\n" + extra + "\nplateau " + PLATEAU_VERSION_STRING;
    std::uint64_t h = 0xcbf29ce484222325ull;
    for (unsigned char c : text) h = (h ^ c) * 0x100000001b3ull;
    char buf[17];
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
    return buf;
}

}  // namespace plateau::render
