// plateau cluster — inspect and export soap-bubble clusters (polytope clusters, analytic
// bubbles, Surface Evolver meshes).
//   plateau cluster info NAME|FILE [--bodies CSV] [--json]
//   plateau cluster export NAME|FILE --vtp F [--off F] [--ply F] [--obj F] [--resolution N]
//                                    [--thickness-field key=value,...]
//   plateau cluster evolve DATAFILE.fe [--commands "..."] [--dump OUT.dmp] [--evolver PATH]
//                                      [--timeout S] [--json]   (evolve_command.cpp)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include "cli/commands.h"
#include "cli/options.h"
#include "cluster/cluster_info.h"
#include "cluster/cluster_options.h"
#include "common/error.h"
#include "common/parse.h"
#include "geometry/cluster.h"
#include "geometry/mesh_io.h"
#include "io/atomic_file.h"
#include "thickness/thickness_field.h"
#include "vtp_writer.h"

namespace plateau::cli {

namespace {

struct InfoOptions {
    ClusterOptionText cluster;
    bool json = false;
};

struct ExportOptions {
    ClusterOptionText cluster;
    std::string vtp, off, ply, obj, resolution = "6", field;
    bool ascii = false;
};

int run_info(const InfoOptions& o) {
    const auto c = make_cluster_from(o.cluster);
    print_cluster_info(*c, o.json);
    return 0;
}

int run_export(const ExportOptions& o) {
    if (o.vtp.empty() && o.off.empty() && o.ply.empty() && o.obj.empty())
        throw Error("nothing to write: give --vtp, --off, --ply or --obj");
    for (const auto& [path, what] : {std::pair{o.vtp, "--vtp"}, {o.off, "--off"}, {o.ply, "--ply"}, {o.obj, "--obj"}})
        if (!path.empty()) check_output_path(path, what);
    const int resolution = static_cast<int>(parse_int(o.resolution, "--resolution", 1, 256));
    const thickness::ThicknessParams tp = o.field.empty()
                                              ? thickness::ThicknessParams{}
                                              : thickness::parse_thickness_params(o.field, "--thickness-field");
    const thickness::ThicknessField field(tp);
    const auto c = make_cluster_from(o.cluster);
    const geometry::TriangleMesh mesh = c->tessellate(resolution);

    // How far the flat triangles are from the exact surfaces (analytic clusters).
    double deviation = 0;
    if (const auto* an = c->as_analytic()) {
        for (size_t t = 0; t < mesh.triangles.size(); ++t) {
            const auto& T = mesh.triangles[t];
            const geometry::Vec3 g = (mesh.positions[T[0]] + mesh.positions[T[1]] + mesh.positions[T[2]]) / 3;
            const auto& s = an->film_surface(mesh.triangle_film[t]);
            deviation = std::max(deviation, s.kind == geometry::FilmSurface::Kind::Sphere
                                                ? std::abs((g - s.centre).length() - s.radius)
                                                : std::abs((g - s.point).dot(s.normal)));
        }
    }
    std::vector<double> th(mesh.positions.size());
    std::vector<thickness::BubbleFrame> frames(c->films().size());
    for (size_t f = 0; f < frames.size(); ++f)
        frames[f] = thickness::bubble_frame(c->film_bubble_bounds(static_cast<int>(f)), field.params().up);
    for (size_t v = 0; v < th.size(); ++v)
        th[v] = field.thickness_nm(mesh.vertex_film[v], mesh.positions[v], frames[mesh.vertex_film[v]]);

    const std::string summary =
        std::to_string(mesh.triangle_count()) + " triangles, " + std::to_string(c->films().size()) + " films";
    io::OutputGroup group;  // every requested file, or none
    if (!o.vtp.empty()) {
        viz::VtpOptions vo;
        vo.ascii = o.ascii;
        vo.metadata = {{"cluster", c->name()},
                       {"description", c->description()},
                       {"resolution", std::to_string(resolution)},
                       {"thickness_field", thickness::format_thickness_params(tp)}};
        viz::write_vtp(o.vtp, mesh, &th, vo);
        std::printf(
            "wrote %s: %s, %zu points (cell data film_id, region_front, region_back; point data Normals, "
            "thickness_nm)\n",
            o.vtp.c_str(), summary.c_str(), mesh.vertex_count());
    }
    if (!o.off.empty() || !o.ply.empty()) {
        const geometry::WeldedMesh w = geometry::weld(mesh);
        if (!o.off.empty()) {
            geometry::write_evolver(o.off, "", w);
            std::printf("wrote %s and %s: %s, %zu shared vertices\n", o.off.c_str(),
                        geometry::default_bodies_path(o.off).c_str(), summary.c_str(), w.positions.size());
        }
        if (!o.ply.empty()) {
            geometry::write_ply(o.ply, w);
            std::printf("wrote %s: %s, %zu shared vertices\n", o.ply.c_str(), summary.c_str(), w.positions.size());
        }
    }
    if (!o.obj.empty()) {
        geometry::write_obj(o.obj, mesh);
        std::printf("wrote %s: %s, %zu vertices with normals\n", o.obj.c_str(), summary.c_str(), mesh.vertex_count());
    }
    group.commit();
    if (c->as_analytic())
        std::printf(
            "tessellation   resolution %d: triangle centroids within %.3g of the exact films (%.3g of the cluster "
            "size)\n",
            resolution, deviation, deviation / c->bounds().size().length());
    else
        std::printf("tessellation   the mesh's own triangles (--resolution does not apply)\n");
    double tmin = 1e300, tmax = -1e300;
    for (double t : th) {
        tmin = std::min(tmin, t);
        tmax = std::max(tmax, t);
    }
    if (!th.empty()) std::printf("thickness_nm   %.1f .. %.1f at the vertices\n", tmin, tmax);
    return 0;
}

}  // namespace

void register_cluster(CLI::App& root, Action& chosen) {
    auto* cl =
        root.add_subcommand("cluster", "inspect and export soap-bubble clusters (polytopes, bubbles, Evolver meshes)");
    cl->require_subcommand(1, 1);

    auto info = std::make_shared<InfoOptions>();
    auto* i =
        cl->add_subcommand("info",
                           "counts (regions, films, Plateau borders, four-fold vertices), layers, volumes, border "
                           "angles, bounding box");
    add_cluster_options(i, info->cluster, true);
    i->add_flag("--json", info->json, "print JSON (keys in docs/cluster.md)");
    i->callback([&chosen, info] { chosen = [info] { return run_info(*info); }; });

    auto ex = std::make_shared<ExportOptions>();
    auto* e =
        cl->add_subcommand("export", "triangulate the films and write VTK PolyData, Surface Evolver OFF+CSV, PLY, OBJ");
    add_cluster_options(e, ex->cluster, true);
    e->add_option("--vtp", ex->vtp,
                  "VTK XML PolyData file (ParaView): film_id, region_front, region_back, Normals, thickness_nm");
    e->add_option("--off", ex->off, "Surface Evolver OFF file; its bodies CSV goes beside it (NAME.bodies.csv)");
    e->add_option("--ply", ex->ply, "ASCII PLY with film_id, region_front, region_back per face");
    e->add_option("--obj", ex->obj, "Wavefront OBJ with normals, one group per film");
    e->add_option("--resolution", ex->resolution, "subdivisions per face edge (analytic clusters), 1..256")
        ->capture_default_str();
    e->add_option("--thickness-field", ex->field,
                  "thickness field for the thickness_nm point data: key=value,... (docs/cluster.md)");
    e->add_flag("--ascii", ex->ascii, "write the .vtp data as ASCII instead of compressed binary");
    e->callback([&chosen, ex] { chosen = [ex] { return run_export(*ex); }; });

    register_cluster_evolve(cl, chosen);
}

}  // namespace plateau::cli
