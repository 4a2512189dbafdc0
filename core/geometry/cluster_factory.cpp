#include "geometry/cluster_factory.h"

#include <filesystem>

#include "common/error.h"
#include "common/parse.h"
#include "geometry/bubbles.h"
#include "geometry/evolver_io.h"
#include "geometry/evolver_run.h"
#include "geometry/mesh_io.h"
#include "geometry/polytope.h"

namespace plateau::geometry {

namespace {
std::optional<Polytope> polytope_of(const std::string& s) {
    if (s == "5cell") return Polytope::Cell5;
    if (s == "8cell" || s == "hypercube") return Polytope::Cell8;
    if (s == "120cell") return Polytope::Cell120;
    return std::nullopt;
}
bool is_double_bubble(const std::string& s) { return s == "double-bubble" || s.rfind("double-bubble:", 0) == 0; }
}  // namespace

bool is_named_cluster(const std::string& spec) {
    return polytope_of(spec) || spec == "bubble" || is_double_bubble(spec);
}

bool is_cluster_file_name(const std::string& spec) {
    std::string ext = std::filesystem::path(spec).extension().string();
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return ext == ".fe" || ext == ".dmp" || ext == ".off" || ext == ".ply" || ext == ".obj";
}

const char* cluster_names_help() {
    return "5cell, 8cell (hypercube), 120cell, bubble, double-bubble[:V2/V1], or a file: a Surface Evolver datafile "
           "(.fe) or dump (.dmp), .off (+ bodies CSV), .ply, .obj";
}

std::unique_ptr<Cluster> make_cluster(const std::string& spec, const ClusterOptions& o) {
    Placement placement;
    placement.scale = o.scale;
    placement.translation = o.translation;
    placement.fit = o.fit.value_or(is_named_cluster(spec) ? Placement::Fit::Unit : Placement::Fit::None);
    bool rotated = o.pole_cell != -1;
    for (double a : o.rotate4d_deg) rotated = rotated || a != 0;
    rotated = rotated || o.left_quaternion != std::array<double, 4>{1, 0, 0, 0};
    const auto poly = polytope_of(spec);
    if (rotated && !poly)
        throw Error("cluster '" + spec + "': the pole and rotate4d options apply only to 5cell, 8cell and 120cell");
    if (!o.bodies_path.empty() && is_named_cluster(spec))
        throw Error("cluster '" + spec + "': a bodies CSV applies only to an OFF file");
    if (o.up != 'x' && o.up != 'y' && o.up != 'z')
        throw Error("cluster '" + spec + "': up axis '" + std::string(1, o.up) + "': expected x, y or z");
    if (o.up != 'y' && is_named_cluster(spec))
        throw Error("cluster '" + spec + "': the up axis applies only to a file (named clusters are y-up)");
    if (!o.evolve.empty() && !(is_evolver_file_name(spec) && !is_named_cluster(spec)))
        throw Error("cluster '" + spec +
                    "': evolve commands apply only to a Surface Evolver datafile or dump (.fe, .dmp)");
    if (poly) {
        PolytopeOptions po;
        po.pole_cell = o.pole_cell;
        po.rotate4d_deg = o.rotate4d_deg;
        po.left_quaternion = o.left_quaternion;
        po.placement = placement;
        return PolytopeCluster::build(*poly, po);
    }
    if (spec == "bubble") return BubbleCluster::single(placement);
    if (is_double_bubble(spec)) {
        double ratio = 1;
        if (spec.size() > 13) ratio = parse_double(spec.substr(14), "double-bubble ratio", true);
        return BubbleCluster::double_bubble(ratio, placement);
    }
    if (spec.empty()) throw Error(std::string("cluster: empty name; expected ") + cluster_names_help());
    if (spec.find_first_of("./") == std::string::npos && !std::filesystem::exists(spec))
        throw Error("unknown cluster '" + spec + "': expected " + cluster_names_help());
    if (!o.evolve.empty()) {
        if (!o.bodies_path.empty()) throw Error("cluster '" + spec + "': a bodies CSV applies only to an OFF file");
        EvolverRunOptions ro;
        ro.commands = o.evolve;
        ro.evolver = o.evolver;
        ro.timeout_s = o.evolve_timeout_s;
        MeshBuildOptions mo;
        mo.up = o.up;
        return load_evolved_cluster(spec, ro, placement, mo);
    }
    MeshBuildOptions mo;
    mo.up = o.up;
    return load_mesh_cluster(spec, o.bodies_path, placement, mo);
}

}  // namespace plateau::geometry
