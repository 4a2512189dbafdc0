// plateau cluster — inspect and export soap-bubble clusters (polytope clusters, analytic
// bubbles, Surface Evolver meshes).
//   plateau cluster info NAME|FILE [--bodies CSV] [--json]
//   plateau cluster export NAME|FILE --vtp F [--off F] [--ply F] [--obj F] [--resolution N]
//                                    [--thickness-field key=value,...]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "cli/options.h"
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

using geometry::Cluster;
using nlohmann::ordered_json;

struct InfoOptions {
    ClusterOptionText cluster;
    bool json = false;
};

struct ExportOptions {
    ClusterOptionText cluster;
    std::string vtp, off, ply, obj, resolution = "6", field;
    bool ascii = false;
};

ordered_json vec_json(const geometry::Vec3& v) { return ordered_json::array({v.x, v.y, v.z}); }
ordered_json box_json(const geometry::Box3& b) {
    ordered_json j;
    j["min"] = vec_json(b.min);
    j["max"] = vec_json(b.max);
    return j;
}
ordered_json stats_json(const geometry::AngleStats& s) {
    ordered_json j;
    j["samples"] = s.count;
    j["min"] = s.min;
    j["median"] = s.median;
    j["max"] = s.max;
    j["max_deviation_from_120"] = s.max_deviation_from_120;
    return j;
}

std::vector<double> border_angles(const geometry::Border& b) {
    std::vector<double> a;
    for (const auto& s : b.sector_angles_deg) a.insert(a.end(), s.begin(), s.end());
    return a;
}

std::vector<int> layer_counts(const Cluster& c) {
    std::vector<int> counts;
    for (const auto& r : c.regions()) {
        if (r.layer < 0) continue;  // unreachable from the outside
        if (r.layer >= static_cast<int>(counts.size())) counts.resize(r.layer + 1, 0);
        ++counts[r.layer];
    }
    return counts;
}

std::string fmt(const char* f, double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, f, v);
    return buf;
}

int run_info(const InfoOptions& o) {
    const auto c = make_cluster_from(o.cluster);
    std::vector<double> all;
    for (const auto& b : c->borders()) {
        const auto a = border_angles(b);
        all.insert(all.end(), a.begin(), a.end());
    }
    const geometry::AngleStats total = geometry::angle_stats(all);
    const auto layers = layer_counts(*c);
    const auto* mesh = c->as_mesh();

    if (o.json) {
        ordered_json j;
        j["cluster"] = c->name();
        j["kind"] = cluster_kind(*c);
        j["description"] = c->description();
        j["region_count"] = c->regions().size();
        j["bounded_region_count"] = c->bounded_region_count();
        j["film_count"] = c->films().size();
        j["border_count"] = c->borders().size();
        j["vertex_count"] = c->junctions().size();
        j["layers"] = layers;
        j["bounding_box"] = box_json(c->bounds());
        j["placement"] = {{"scale", c->placement().scale}, {"translation", vec_json(c->placement().translation)}};
        j["border_angles_deg"] = stats_json(total);
        if (mesh) {
            j["mesh"] = {{"triangles", mesh->mesh().triangle_count()},
                         {"open_edges", mesh->open_edge_count()},
                         {"inconsistent_edges", mesh->inconsistent_edge_count()},
                         {"orientation_conflicts", mesh->orientation_conflict_count()},
                         {"irregular_junctions", mesh->irregular_junction_count()}};
        }
        ordered_json regions = ordered_json::array();
        for (const auto& r : c->regions()) {
            ordered_json e;
            e["id"] = r.id;
            e["bounded"] = r.bounded;
            e["layer"] = r.layer;
            e["volume"] = r.bounded ? ordered_json(r.volume) : ordered_json(nullptr);
            e["pole_angle_deg"] =
                std::isfinite(r.pole_angle_deg) ? ordered_json(r.pole_angle_deg) : ordered_json(nullptr);
            e["bounding_box"] = r.bounds.isEmpty() ? ordered_json(nullptr) : box_json(r.bounds);
            regions.push_back(e);
        }
        j["regions"] = regions;
        ordered_json films = ordered_json::array();
        const auto* an = c->as_analytic();
        for (const auto& f : c->films()) {
            ordered_json e;
            e["id"] = f.id;
            e["region_front"] = f.region_front;
            e["region_back"] = f.region_back;
            if (an) {
                const auto& s = an->film_surface(f.id);
                if (s.kind == geometry::FilmSurface::Kind::Sphere) {
                    e["surface"] = "sphere";
                    e["centre"] = vec_json(s.centre);
                    e["radius"] = s.radius;
                } else {
                    e["surface"] = "plane";
                    e["point"] = vec_json(s.point);
                    e["normal"] = vec_json(s.normal);
                }
            } else {
                e["surface"] = "mesh";
            }
            films.push_back(e);
        }
        j["films"] = films;
        ordered_json borders = ordered_json::array();
        for (size_t b = 0; b < c->borders().size(); ++b) {
            const auto& bd = c->borders()[b];
            ordered_json e;
            e["id"] = b;
            e["films"] = bd.films;
            e["regions"] = bd.regions;
            e["vertices"] = bd.junctions;
            e["length"] = bd.length;
            e["angles_deg"] = stats_json(geometry::angle_stats(border_angles(bd)));
            borders.push_back(e);
        }
        j["borders"] = borders;
        std::printf("%s\n", j.dump(2).c_str());
        return 0;
    }

    std::printf("cluster        %s: %s\n", c->name().c_str(), c->description().c_str());
    std::printf("regions        %zu (%d bounded + the outer region 0)\n", c->regions().size(),
                c->bounded_region_count());
    std::printf("films          %zu\n", c->films().size());
    std::printf("borders        %zu Plateau borders (three films each)\n", c->borders().size());
    std::printf("vertices       %zu four-fold vertices (four borders each)\n", c->junctions().size());
    std::string ls;
    for (int n : layers) ls += std::to_string(n) + " ";
    std::printf("layers         %s(regions per layer, from the outer region inward)\n", ls.c_str());
    const auto& b = c->bounds();
    std::printf("bounding box   [%.6g, %.6g, %.6g] .. [%.6g, %.6g, %.6g]\n", b.min.x, b.min.y, b.min.z, b.max.x,
                b.max.y, b.max.z);
    std::printf("placement      world = %.9g * local + (%.6g, %.6g, %.6g)\n", c->placement().scale,
                c->placement().translation.x, c->placement().translation.y, c->placement().translation.z);
    if (mesh)
        std::printf(
            "mesh           %zu triangles; edges: %zu open, %zu between two films, %zu with conflicting "
            "orientation; %zu irregular junctions\n",
            mesh->mesh().triangle_count(), mesh->open_edge_count(), mesh->inconsistent_edge_count(),
            mesh->orientation_conflict_count(), mesh->irregular_junction_count());
    if (total.count)
        std::printf("border angles  %zu sectors: min %.9f  median %.9f  max %.9f deg; max |angle - 120| = %.3g deg\n",
                    total.count, total.min, total.median, total.max, total.max_deviation_from_120);
    else
        std::printf("border angles  (no borders)\n");

    if (!c->borders().empty()) {
        if (c->borders().size() <= 24) {
            std::printf(
                "\nborder  films        regions   samples  min_deg       median_deg    max_deg       max|a-120|\n");
            for (size_t i = 0; i < c->borders().size(); ++i) {
                const auto& bd = c->borders()[i];
                const auto s = geometry::angle_stats(border_angles(bd));
                char films[32], regs[32];
                std::snprintf(films, sizeof films, "%d,%d,%d", bd.films[0], bd.films[1], bd.films[2]);
                std::snprintf(regs, sizeof regs, "%d,%d,%d", bd.regions[0], bd.regions[1], bd.regions[2]);
                std::printf("%6zu  %-11s  %-8s  %7zu  %-12.8f  %-12.8f  %-12.8f  %.3g\n", i, films, regs, s.count,
                            s.min, s.median, s.max, s.max_deviation_from_120);
            }
        } else {
            std::printf("               (per-border statistics: --json)\n");
        }
    }
    std::printf("\nregion  layer  pole_angle_deg  volume\n");
    for (const auto& r : c->regions())
        std::printf("%6d  %5d  %14s  %s\n", r.id, r.layer,
                    std::isfinite(r.pole_angle_deg) ? fmt("%.6f", r.pole_angle_deg).c_str() : "-",
                    r.bounded ? fmt("%.12g", r.volume).c_str() : "inf (outside)");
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
        frames[f] = thickness::bubble_frame(c->film_bubble(static_cast<int>(f)).bounds, field.params().up);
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
}

}  // namespace plateau::cli
