#include "cluster/cluster_info.h"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "cluster/cluster_options.h"
#include "geometry/evolver_io.h"

namespace plateau::cli {

namespace {

using geometry::Cluster;
using nlohmann::ordered_json;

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
ordered_json num_or_null(double v) { return std::isfinite(v) ? ordered_json(v) : ordered_json(nullptr); }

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
std::string g(double v) { return std::isfinite(v) ? fmt("%.15g", v) : std::string("-"); }
std::string rel(double plateau, double evolver) {
    if (!std::isfinite(plateau) || !std::isfinite(evolver)) return "-";
    const double d = std::abs(plateau - evolver) / std::max(std::abs(evolver), 1e-300);
    return fmt("%.2g", d);
}

double total_area(const Cluster& c) {
    double a = 0;
    for (const auto& f : c.films()) a += f.area;
    return a;
}

/// Plateau's volume of the region an Evolver body became, in file units (the facts are in file
/// units; volumes are in world units).
double file_volume(const Cluster& c, const geometry::EvolverBody& b) {
    if (b.region <= 0 || b.region >= static_cast<int>(c.regions().size())) return std::nan("");
    return c.regions()[size_t(b.region)].volume / std::pow(c.placement().scale, 3);
}

ordered_json evolver_json(const Cluster& c, const geometry::EvolverFacts& f, const EvolverRunSummary* run) {
    ordered_json j;
    j["file"] = f.path;
    j["kind"] = f.dump ? "dump" : "datafile";
    j["datafile"] = f.datafile.empty() ? ordered_json(nullptr) : ordered_json(f.datafile);
    j["model"] = f.model;
    j["energy"] = num_or_null(f.energy);
    j["total_area"] = num_or_null(f.total_area);
    j["scale"] = num_or_null(f.scale);
    ordered_json params = ordered_json::object();
    for (const auto& [name, v] : f.parameters) params[name] = v;
    j["parameters"] = params;
    j["elements"] = {{"vertices", f.file_vertices}, {"edges", f.file_edges}, {"faces", f.file_faces}};
    j["added_centres"] = f.added_centres;
    j["open_faces"] = f.open_faces;
    ordered_json bodies = ordered_json::array();
    for (const auto& b : f.bodies) {
        ordered_json e;
        e["id"] = b.id;
        e["region"] = b.region;
        e["target_volume"] = num_or_null(b.target_volume);
        e["volume"] = num_or_null(b.volume);
        e["volconst"] = b.volconst;
        e["pressure"] = num_or_null(b.pressure);
        e["pressure_prescribed"] = b.pressure_prescribed;
        e["plateau_volume"] = num_or_null(b.rule_volume);
        e["enclosed_volume"] = num_or_null(file_volume(c, b));
        bodies.push_back(e);
    }
    j["bodies"] = bodies;
    j["notes"] = f.notes;
    if (run)
        j["run"] = {{"program", run->program},
                    {"datafile", run->datafile},
                    {"commands", run->commands},
                    {"seconds", run->seconds},
                    {"dump", run->dump.empty() ? ordered_json(nullptr) : ordered_json(run->dump)}};
    return j;
}

void print_json(const Cluster& c, const EvolverRunSummary* run) {
    std::vector<double> all;
    for (const auto& b : c.borders()) {
        const auto a = border_angles(b);
        all.insert(all.end(), a.begin(), a.end());
    }
    const auto* mesh = c.as_mesh();
    ordered_json j;
    j["cluster"] = c.name();
    j["kind"] = cluster_kind(c);
    j["description"] = c.description();
    j["region_count"] = c.regions().size();
    j["bounded_region_count"] = c.bounded_region_count();
    j["film_count"] = c.films().size();
    j["border_count"] = c.borders().size();
    j["vertex_count"] = c.junctions().size();
    j["layers"] = layer_counts(c);
    j["bounding_box"] = box_json(c.bounds());
    j["placement"] = {{"scale", c.placement().scale}, {"translation", vec_json(c.placement().translation)}};
    j["border_angles_deg"] = stats_json(geometry::angle_stats(all));
    j["total_area"] = total_area(c);
    j["free_edges"] = {{"count", mesh ? mesh->open_edge_count() : 0},
                       {"length", mesh ? mesh->open_edge_length() : 0.0}};
    if (mesh) {
        j["mesh"] = {{"triangles", mesh->mesh().triangle_count()},
                     {"open_edges", mesh->open_edge_count()},
                     {"inconsistent_edges", mesh->inconsistent_edge_count()},
                     {"orientation_conflicts", mesh->orientation_conflict_count()},
                     {"irregular_junctions", mesh->irregular_junction_count()},
                     {"many_film_edges", mesh->many_film_edge_count()}};
    }
    ordered_json regions = ordered_json::array();
    for (const auto& r : c.regions()) {
        ordered_json e;
        e["id"] = r.id;
        e["bounded"] = r.bounded;
        e["layer"] = r.layer;
        e["volume"] = r.bounded ? ordered_json(r.volume) : ordered_json(nullptr);
        e["target_volume"] = num_or_null(r.target_volume);
        e["pole_angle_deg"] = num_or_null(r.pole_angle_deg);
        e["bounding_box"] = r.bounds.isEmpty() ? ordered_json(nullptr) : box_json(r.bounds);
        regions.push_back(e);
    }
    j["regions"] = regions;
    ordered_json films = ordered_json::array();
    const auto* an = c.as_analytic();
    for (const auto& f : c.films()) {
        ordered_json e;
        e["id"] = f.id;
        e["region_front"] = f.region_front;
        e["region_back"] = f.region_back;
        e["area"] = num_or_null(f.area);
        e["open"] = f.open();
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
    for (size_t b = 0; b < c.borders().size(); ++b) {
        const auto& bd = c.borders()[b];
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
    if (mesh && mesh->evolver_facts()) j["evolver"] = evolver_json(c, *mesh->evolver_facts(), run);
    std::printf("%s\n", j.dump(2).c_str());
}

void print_evolver_text(const Cluster& c, const geometry::EvolverFacts& f, const EvolverRunSummary* run) {
    std::string head = f.dump ? "dump" : "datafile";
    if (f.dump && !f.datafile.empty()) head += " of " + f.datafile;
    std::string model = f.model;
    for (char& ch : model) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
    head += " (" + model + "): " + std::to_string(f.file_vertices) + " vertices, " + std::to_string(f.file_edges) +
            " edges, " + std::to_string(f.file_faces) + " faces, " + std::to_string(f.bodies.size()) + " bodies";
    std::printf("\nevolver        %s\n", head.c_str());
    if (run)
        std::printf("               evolved by %s in %.2f s with: %s\n", run->program.c_str(), run->seconds,
                    run->commands.c_str());
    if (std::isfinite(f.energy) || std::isfinite(f.scale))
        std::printf("               energy %s, scale %s (as Evolver states them)\n", g(f.energy).c_str(),
                    g(f.scale).c_str());
    if (!f.parameters.empty()) {
        std::string p;
        for (const auto& [name, v] : f.parameters) p += (p.empty() ? "" : ", ") + name + " = " + g(v);
        std::printf("               parameters %s\n", p.c_str());
    }
    const double area = total_area(c) / std::pow(c.placement().scale, 2);
    if (std::isfinite(f.total_area))
        std::printf("               total area: Evolver %.17g, Plateau %.17g (relative difference %s)\n", f.total_area,
                    area, rel(area, f.total_area).c_str());
    if (!f.bodies.empty()) {
        std::printf(
            "\nbody  region  target_volume        Evolver_volume       Plateau_volume       rel_diff  pressure\n");
        for (const auto& b : f.bodies)
            std::printf("%4ld  %6d  %-19s  %-19s  %-19.15g  %-8s  %s%s\n", b.id, b.region, g(b.target_volume).c_str(),
                        g(b.volume).c_str(), b.rule_volume, rel(b.rule_volume, b.volume).c_str(), g(b.pressure).c_str(),
                        b.pressure_prescribed ? " (prescribed)" : "");
    }
    for (const auto& n : f.notes) std::printf("note           %s\n", n.c_str());
}

void print_text(const Cluster& c, const EvolverRunSummary* run) {
    std::vector<double> all;
    for (const auto& b : c.borders()) {
        const auto a = border_angles(b);
        all.insert(all.end(), a.begin(), a.end());
    }
    const geometry::AngleStats total = geometry::angle_stats(all);
    const auto layers = layer_counts(c);
    const auto* mesh = c.as_mesh();
    size_t open = 0;
    for (const auto& f : c.films()) open += f.open();

    std::printf("cluster        %s: %s\n", c.name().c_str(), c.description().c_str());
    std::printf("regions        %zu (%d bounded + the outer region 0)\n", c.regions().size(), c.bounded_region_count());
    if (open)
        std::printf("films          %zu (%zu open: air on both sides)\n", c.films().size(), open);
    else
        std::printf("films          %zu\n", c.films().size());
    std::printf("borders        %zu Plateau borders (three films each)\n", c.borders().size());
    std::printf("vertices       %zu four-fold vertices (four borders each)\n", c.junctions().size());
    std::string ls;
    for (int n : layers) ls += std::to_string(n) + " ";
    std::printf("layers         %s(regions per layer, from the outer region inward)\n", ls.c_str());
    const auto& b = c.bounds();
    std::printf("bounding box   [%.6g, %.6g, %.6g] .. [%.6g, %.6g, %.6g]\n", b.min.x, b.min.y, b.min.z, b.max.x,
                b.max.y, b.max.z);
    std::printf("placement      world = %.9g * local + (%.6g, %.6g, %.6g)\n", c.placement().scale,
                c.placement().translation.x, c.placement().translation.y, c.placement().translation.z);
    if (mesh) {
        std::printf(
            "mesh           %zu triangles; edges: %zu open, %zu between two films, %zu with conflicting "
            "orientation; %zu irregular junctions",
            mesh->mesh().triangle_count(), mesh->open_edge_count(), mesh->inconsistent_edge_count(),
            mesh->orientation_conflict_count(), mesh->irregular_junction_count());
        if (mesh->many_film_edge_count())
            std::printf("; %zu edges where four or more films meet (not a stable soap film)",
                        mesh->many_film_edge_count());
        std::printf("\n");
        std::printf("free edges     %zu, total length %.9g (where films end: on a wire frame, or at a hole)\n",
                    mesh->open_edge_count(), mesh->open_edge_length());
    }
    std::printf("area           %.12g (all films; per film: --json)\n", total_area(c));
    if (total.count)
        std::printf("border angles  %zu sectors: min %.9f  median %.9f  max %.9f deg; max |angle - 120| = %.3g deg\n",
                    total.count, total.min, total.median, total.max, total.max_deviation_from_120);
    else
        std::printf("border angles  (no borders: no edge where three films meet)\n");

    if (!c.borders().empty()) {
        if (c.borders().size() <= 24) {
            std::printf(
                "\nborder  films        regions   samples  min_deg       median_deg    max_deg       max|a-120|\n");
            for (size_t i = 0; i < c.borders().size(); ++i) {
                const auto& bd = c.borders()[i];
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
    bool targets = false;
    for (const auto& r : c.regions()) targets = targets || std::isfinite(r.target_volume);
    std::printf("\nregion  layer  pole_angle_deg  volume%s\n", targets ? "               target_volume" : "");
    for (const auto& r : c.regions()) {
        const std::string v = r.bounded ? fmt("%.12g", r.volume) : std::string("inf (outside)");
        if (targets)
            std::printf("%6d  %5d  %14s  %-20s %s\n", r.id, r.layer,
                        std::isfinite(r.pole_angle_deg) ? fmt("%.6f", r.pole_angle_deg).c_str() : "-", v.c_str(),
                        g(r.target_volume).c_str());
        else
            std::printf("%6d  %5d  %14s  %s\n", r.id, r.layer,
                        std::isfinite(r.pole_angle_deg) ? fmt("%.6f", r.pole_angle_deg).c_str() : "-", v.c_str());
    }
    if (mesh && mesh->evolver_facts()) print_evolver_text(c, *mesh->evolver_facts(), run);
}

}  // namespace

void print_cluster_info(const geometry::Cluster& cluster, bool json, const EvolverRunSummary* run) {
    if (json)
        print_json(cluster, run);
    else
        print_text(cluster, run);
}

}  // namespace plateau::cli
