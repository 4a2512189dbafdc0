// plateau figures — the 1990 paper's figures from one command: Fig. 2a–c (the dodecahedron, on
// the sphere, and stereographically projected to a planar soap-bubble cluster), the Color Plate
// (the 120-cell), the hypercube plate and a Surface Evolver cluster like Fig. 1, each with its
// caption (figures.md beside the pictures, and the PNG's ImageDescription).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <numbers>

#include "cli/commands.h"
#include "cli/mpi_session.h"
#include "cli/options.h"
#include "common/error.h"
#include "common/parse.h"
#include "geometry/planar_cluster.h"
#include "io/atomic_file.h"
#include "io/image_io.h"
#include "line_drawing.h"
#include "render/distributed.h"
#include "render/scene.h"

namespace plateau::cli {

namespace fs = std::filesystem;
using Imath::V2d;
using Imath::V3d;

namespace {

struct FiguresOptions {
    std::string out_dir = "figures", size = "1920x1080", only;
    std::vector<std::string> sets;
    int drawing_px = 1000;
    bool quiet = false;
};

struct Written {
    std::string file, title, caption;
};

// Face colours shared by Fig. 2a, 2b and 2c, so a cell of the planar cluster can be found on the
// dodecahedron: eleven pastel hues, five apart on a wheel of eleven so that neighbours differ;
// the pole face (the outside in 2c) light grey.
viz::LineDrawing::Colour face_colour(int face, int pole_face) {
    if (face == pole_face) return {0.86, 0.86, 0.86};
    const int k = face < pole_face ? face : face - 1;  // 0..10
    const double h = std::fmod(k * 5.0 / 11.0, 1.0) * 6.0, s = 0.42, v = 0.93;
    const double f = h - std::floor(h), p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
    switch (int(h) % 6) {
        case 0:
            return {v, t, p};
        case 1:
            return {q, v, p};
        case 2:
            return {p, v, t};
        case 3:
            return {p, q, v};
        case 4:
            return {t, p, v};
        default:
            return {v, p, q};
    }
}

viz::LineDrawing::Point pt(const V3d& v) { return {v.x, v.y, v.z}; }

/// Face f of the dodecahedron as a fan of subdivided triangles from its centre; `map` takes a
/// point of the flat face to where it is drawn (flat, on the sphere, in the plane).
template <class Map>
viz::LineDrawing::Patch face_patch(const geometry::Dodecahedron& d, int f, int n, const Map& map) {
    viz::LineDrawing::Patch p;
    const auto& face = d.faces[size_t(f)];
    V3d c(0, 0, 0);
    for (int v : face) c += d.vertices[size_t(v)] / 5.0;
    for (int k = 0; k < 5; ++k) {
        const V3d a = d.vertices[size_t(face[size_t(k)])], b = d.vertices[size_t(face[size_t((k + 1) % 5)])];
        const int base = int(p.points.size());
        // Rows i = 0..n from the centre, row i has i + 1 points.
        for (int i = 0; i <= n; ++i)
            for (int j = 0; j <= i; ++j) {
                const V3d x = c + (a - c) * (double(i) / n) + (b - a) * (double(j) / n);
                p.points.push_back(map(x));
            }
        const auto id = [&](int i, int j) { return base + i * (i + 1) / 2 + j; };
        for (int i = 0; i < n; ++i)
            for (int j = 0; j <= i; ++j) {
                p.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
                if (j < i) p.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
            }
    }
    return p;
}

/// The camera of Fig. 2a/2b: the pole face on top, seen from 30° above the equator. Returns its
/// position.
V3d sphere_camera(viz::LineDrawing& dr, const V3d& pole) {
    const V3d any = std::abs(pole.x) < 0.9 ? V3d(1, 0, 0) : V3d(0, 1, 0);
    const V3d h = (any - pole * pole.dot(any)).normalized();
    const double el = 30 * std::numbers::pi / 180, az = 20 * std::numbers::pi / 180;
    const V3d h2 = pole.cross(h);
    const V3d dir = pole * std::sin(el) + (h * std::cos(az) + h2 * std::sin(az)) * std::cos(el);
    dr.camera_position = pt(dir * 6.0);
    dr.focal_point = {0, 0, 0};
    dr.view_up = pt(pole);
    dr.view_angle_deg = 24;
    return dir * 6.0;
}

/// The parts of a polyline on the unit sphere that a camera at `eye` sees clearly: at least
/// `margin` (radians) inside the limb, where x · ê = 1/|eye|. Near the limb the surface turns
/// away from the camera, so a tube of radius r lifted to radius ρ still shows beside the
/// silhouette until cos(margin) ρ + r ≤ 1: the arcs end there instead of poking out.
std::vector<std::vector<V3d>> visible_runs(const std::vector<V3d>& arc, const V3d& eye, double margin) {
    const double limb_angle = std::acos(1.0 / eye.length());
    const double cos_max = std::cos(limb_angle - margin);
    const V3d e = eye.normalized();
    const auto visible = [&](const V3d& x) { return x.normalized().dot(e) > cos_max; };
    // The point between a and b (on the sphere) where the arc crosses that bound.
    const auto limb = [&](V3d a, V3d b) {
        for (int i = 0; i < 40; ++i) {
            const V3d m = (a + b).normalized();
            (visible(m) == visible(a) ? a : b) = m;
        }
        return (a + b).normalized();
    };
    std::vector<std::vector<V3d>> runs;
    std::vector<V3d> run;
    for (size_t i = 0; i < arc.size(); ++i) {
        const bool v = visible(arc[i]);
        if (i > 0 && v != visible(arc[i - 1])) {
            const V3d edge = limb(arc[i - 1], arc[i]);
            run.push_back(edge);
            if (!v) {
                runs.push_back(std::move(run));
                run.clear();
            }
        }
        if (v) run.push_back(arc[i]);
    }
    if (run.size() > 1) runs.push_back(std::move(run));
    return runs;
}

void write_drawing(const viz::RgbImage& img, const std::string& path, const std::string& caption) {
    io::write_png(path, img.width, img.height, 3, img.pixels, {{"ImageDescription", caption}});
}

std::vector<Written> paper_fig2(const FiguresOptions& o) {
    const geometry::Dodecahedron d = geometry::regular_dodecahedron();
    const int pole_face = 0;
    const V3d pole = d.face_centres[size_t(pole_face)];
    const geometry::PlanarCluster plane = geometry::stereographic_cluster(d, pole_face);
    std::vector<Written> out;
    const double tube = 0.014;

    {  // Fig. 2a: the flat dodecahedron.
        viz::LineDrawing dr;
        dr.width = dr.height = o.drawing_px;
        sphere_camera(dr, pole);
        for (size_t f = 0; f < d.faces.size(); ++f) {
            auto p = face_patch(d, int(f), 2, [](const V3d& x) { return pt(x); });
            p.colour = face_colour(int(f), pole_face);
            dr.patches.push_back(std::move(p));
        }
        for (const auto& e : d.edges)
            dr.lines.push_back({{pt(d.vertices[size_t(e[0])]), pt(d.vertices[size_t(e[1])])}, {0.1, 0.1, 0.12}, tube});
        const std::string cap =
            "Fig. 2a. The regular dodecahedron: 12 flat pentagons, 30 edges, 20 vertices; at every vertex "
            "three edges meet at 108 degrees.";
        out.push_back({"fig2a_dodecahedron.png", "Fig. 2a — the regular dodecahedron", cap});
        dr.caption = cap;
        write_drawing(viz::render_line_drawing(dr), (fs::path(o.out_dir) / out.back().file).string(), cap);
    }
    {  // Fig. 2b: pushed out to the sphere.
        viz::LineDrawing dr;
        dr.width = dr.height = o.drawing_px;
        const V3d eye = sphere_camera(dr, pole);
        const double lift = 1.004;  // the arcs' tubes sit just above the sphere
        for (size_t f = 0; f < d.faces.size(); ++f) {
            auto p = face_patch(d, int(f), 16, [](const V3d& x) { return pt(x.normalized()); });
            p.colour = face_colour(int(f), pole_face);
            dr.patches.push_back(std::move(p));
        }
        for (const auto& e : d.edges) {
            const auto arc = geometry::great_arc(d.vertices[size_t(e[0])], d.vertices[size_t(e[1])], 48);
            for (const auto& run : visible_runs(arc, eye, std::acos((1 - tube) / lift))) {
                viz::LineDrawing::Polyline l;
                for (const V3d& x : run) l.points.push_back(pt(x * lift));
                l.radius = tube;
                dr.lines.push_back(std::move(l));
            }
        }
        dr.markers.push_back({pt(pole * 1.01), 0.035, {0.8, 0.1, 0.1}});
        const std::string cap =
            "Fig. 2b. Pushed out to the sphere: every edge becomes a great-circle arc and the three arcs at a "
            "vertex meet at 120 degrees, Plateau's law on the sphere. Red: the projection pole, the centre of "
            "the grey face.";
        out.push_back({"fig2b_spherical_dodecahedron.png", "Fig. 2b — pushed out to the sphere", cap});
        dr.caption = cap;
        write_drawing(viz::render_line_drawing(dr), (fs::path(o.out_dir) / out.back().file).string(), cap);
    }
    {  // Fig. 2c: stereographic projection to the plane.
        viz::LineDrawing dr;
        dr.width = dr.height = o.drawing_px;
        dr.parallel = true;
        double extent = 0;
        for (const auto& arc : plane.arcs)
            for (const V2d& q : arc.points(64)) extent = std::max(extent, q.length());
        dr.parallel_scale = extent * 1.06;
        dr.camera_position = {0, 0, 10};
        dr.focal_point = {0, 0, 0};
        const V3d e2 = (d.vertices[size_t(d.faces[size_t(pole_face)][0])] -
                        pole * pole.dot(d.vertices[size_t(d.faces[size_t(pole_face)][0])]))
                           .normalized();
        const V3d e1 = e2.cross(pole);
        for (size_t f = 0; f < d.faces.size(); ++f) {
            if (int(f) == pole_face) continue;  // the outside
            auto p = face_patch(d, int(f), 24, [&](const V3d& x) {
                const V2d q = geometry::stereographic_to_plane(x.normalized(), pole, e1, e2);
                return viz::LineDrawing::Point{q.x, q.y, -0.01};
            });
            p.colour = face_colour(int(f), pole_face);
            p.lit = false;
            dr.patches.push_back(std::move(p));
        }
        for (const auto& arc : plane.arcs) {
            viz::LineDrawing::Polyline l;
            for (const V2d& q : arc.points(64)) l.points.push_back({q.x, q.y, 0});
            l.radius = extent * 0.005;
            dr.lines.push_back(std::move(l));
        }
        const std::string cap =
            "Fig. 2c. Its stereographic projection from the red pole to the plane: a planar soap-bubble cluster "
            "of 11 cells and the outside, bounded by circular arcs (10 of them straight) meeting at 120 degrees.";
        out.push_back({"fig2c_planar_cluster.png", "Fig. 2c — stereographic projection to the plane", cap});
        dr.caption = cap;
        write_drawing(viz::render_line_drawing(dr), (fs::path(o.out_dir) / out.back().file).string(), cap);
    }
    return out;
}

Written render_plate(const FiguresOptions& o, const std::string& preset, const std::string& file,
                     const std::string& title, const std::string& caption_text) {
    std::vector<std::string> sets = o.sets;
    const auto [width, height] = parse_size(o.size, "--size", {16, 16}, {16384, 16384});
    sets.push_back("camera.width=" + std::to_string(width));
    sets.push_back("camera.height=" + std::to_string(height));
    render::SceneSettings s = render::load_preset(preset, sets);
    s.output.exr.clear();
    s.output.ocio.clear();
    s.output.png = (fs::path(o.out_dir) / file).string();
    s.render.progress = s.render.progress && !o.quiet && mpi::is_root();
    const render::BuiltScene built = render::build_scene(s);
    const auto scheme = render::make_scene_scheme(s, s.scheme);
    const render::RenderResult r = render_distributed(s.camera, built.scene(), *scheme, s.render);
    // How the picture was sampled, in words: "the pixel centre, 8 pooled samples where
    // neighbours differ", or "N samples per pixel[, up to M where neighbours differ]".
    const auto& rs = s.render;
    std::string sampling = rs.samples_per_pixel == 1 ? std::string("the pixel centre")
                                                     : std::to_string(rs.samples_per_pixel) + " samples per pixel";
    if (rs.adaptive_spp > rs.samples_per_pixel)
        sampling += (rs.samples_per_pixel == 1 ? ", " : ", up to ") + std::to_string(rs.adaptive_spp) +
                    (rs.samples_per_pixel == 1 && rs.adaptive_pool ? " pooled" : "") +
                    " samples where neighbours differ";
    char how[400];
    std::snprintf(how, sizeof how, " Preset %s, %dx%d, scheme %s, %s (%s filter), sRGB / %s, exposure %+.1f.",
                  preset.c_str(), r.width, r.height, r.scheme.c_str(), sampling.c_str(), rs.filter.name().c_str(),
                  render::ocio_view_name(s.output.view).c_str(), s.output.exposure_stops);
    const std::string caption = caption_text + how;
    if (mpi::is_root()) {
        auto meta = render::render_metadata(s, r);
        meta.push_back({"ImageDescription", caption});
        render::write_render_outputs(r, s.output, meta);
        std::printf("  %s: %s (render %.2f s)\n", file.c_str(), title.c_str(), r.timings.render_s);
    }
    return {file, title, caption};
}

int run_figures(const FiguresOptions& o) {
    if (o.drawing_px < 64 || o.drawing_px > 8192)
        throw Error("--drawing-size: '" + std::to_string(o.drawing_px) + "': must be in [64, 8192]");
    const std::vector<std::string> all = {"fig2", "color-plate", "hypercube", "evolver"};
    std::vector<std::string> only = o.only.empty() ? all : split_list(o.only, "--only");
    for (const auto& x : only)
        if (std::find(all.begin(), all.end(), x) == all.end())
            throw Error("--only: '" + x + "': unknown figure (known: fig2, color-plate, hypercube, evolver)");
    const auto wanted = [&](const char* x) { return std::find(only.begin(), only.end(), x) != only.end(); };
    parse_size(o.size, "--size", {16, 16}, {16384, 16384});
    {
        std::error_code ec;
        fs::create_directories(o.out_dir, ec);
        if (ec) throw Error("--out: '" + o.out_dir + "': cannot create the directory: " + ec.message());
    }
    std::vector<Written> figs;
    if (mpi::is_root()) std::printf("figures into %s\n", o.out_dir.c_str());
    if (wanted("fig2") && mpi::is_root()) {
        for (auto& w : paper_fig2(o)) {
            std::printf("  %s: %s\n", w.file.c_str(), w.title.c_str());
            figs.push_back(std::move(w));
        }
    }
    if (wanted("color-plate"))
        figs.push_back(render_plate(
            o, "120cell", "color_plate_120cell.png", "Color Plate — the 120-cell",
            "Color Plate. The 120-cell as a cluster of 119 soap bubbles: its dodecahedral cells pushed out to "
            "the 3-sphere and stereographically projected to space, seen from a viewpoint off every symmetry "
            "axis, part in front of a bright window (the films are transparent) and part in front of a darker "
            "wall (their reflections are highlights)."));
    if (wanted("hypercube"))
        figs.push_back(render_plate(o, "hypercube", "plate_hypercube.png", "The hypercube plate",
                                    "The hypercube (8-cell) as a cluster of 7 soap bubbles: a central cube-like "
                                    "bubble inside six others; the films between the six outer bubbles are flat."));
    if (wanted("evolver")) {
        const auto names = render::preset_names();
        const bool cluster = std::find(names.begin(), names.end(), "evolver-cluster") != names.end();
        figs.push_back(render_plate(
            o, cluster ? "evolver-cluster" : "evolver", "fig1_evolver_cluster.png",
            "Fig. 1 — a Surface Evolver cluster",
            cluster ? "Fig. 1 (after). A few soap bubbles of unequal volume relaxed by the Surface Evolver: films "
                      "of constant mean curvature meeting three at a time at 120 degrees."
                    : "Fig. 1 (after). Two soap bubbles relaxed by the Surface Evolver (the equal double bubble): "
                      "films of constant mean curvature meeting three at a time at 120 degrees."));
    }
    if (!mpi::is_root()) return 0;
    std::string md = "# Figures of \"Visualization of soap bubble geometries\" (Almgren & Sullivan), by Plateau\n\n";
    for (const auto& w : figs)
        md += "## " + w.title + "\n\n![" + w.title + "](" + w.file + ")\n\n" + w.caption + "\n\n";
    io::write_text_file((fs::path(o.out_dir) / "figures.md").string(), md);
    std::printf("  figures.md: the captions (%zu figures)\n", figs.size());
    return 0;
}

}  // namespace

void register_figures(CLI::App& root, Action& chosen) {
    auto* sub = root.add_subcommand("figures",
                                    "the paper's figures (Fig. 2a-c, the Color Plate, the hypercube plate, "
                                    "an Evolver cluster) with captions, into one directory");
    auto o = std::make_shared<FiguresOptions>();
    sub->add_option("--out", o->out_dir, "directory for the pictures and figures.md (created if missing)")
        ->capture_default_str();
    sub->add_option("--size", o->size, "size of the rendered plates, WIDTHxHEIGHT")->capture_default_str();
    sub->add_option("--drawing-size", o->drawing_px, "side of the Fig. 2 drawings in pixels")->capture_default_str();
    sub->add_option("--only", o->only, "a comma list of fig2, color-plate, hypercube, evolver (default: all)");
    sub->add_option("--set", o->sets, "override a scene value of every plate, key.path=value (repeatable)");
    sub->add_flag("--quiet", o->quiet, "no progress bars");
    sub->callback([&chosen, o] { chosen = [o] { return run_figures(*o); }; });
}

}  // namespace plateau::cli
