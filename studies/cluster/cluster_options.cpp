#include "cluster/cluster_options.h"

#include <CLI/CLI.hpp>

#include "common/error.h"
#include "common/parse.h"
#include "geometry/bubbles.h"
#include "geometry/cluster_factory.h"
#include "geometry/polytope.h"

namespace plateau::cli {

void add_cluster_options(CLI::App* sub, ClusterOptionText& t, bool positional) {
    const std::string what = std::string("cluster: ") + geometry::cluster_names_help();
    if (positional)
        sub->add_option("cluster", t.spec, what)->required();
    else
        sub->add_option("--cluster", t.spec, what)->required();
    sub->add_option("--bodies", t.bodies, "bodies CSV of an OFF file (default: NAME.bodies.csv beside NAME.off)");
    sub->add_option("--scale", t.scale, "scale applied after the fit (positive)")->capture_default_str();
    sub->add_option("--translate", t.translate, "translation X,Y,Z applied last")->capture_default_str();
    sub->add_option("--fit", t.fit,
                    "unit: centre the cluster's box at the origin and scale its largest half-extent to 1 (default for "
                    "named clusters); none: keep the cluster's own units (default for files)");
    sub->add_option("--pole", t.pole, "polytopes: the cell whose centre is the projection pole (default: (0,0,0,1))");
    sub->add_option("--up", t.up,
                    "files: the file's axis that points up (x, y or z; Surface Evolver files are usually z-up; "
                    "default y: the coordinates as they are)");
    sub->add_option("--rotate4d", t.rotate4d,
                    "polytopes: 4D rotation before projection, six angles in degrees in the planes xy,xz,xw,yz,yw,zw");
}

std::unique_ptr<geometry::Cluster> make_cluster_from(const ClusterOptionText& t) {
    geometry::ClusterOptions o;
    o.bodies_path = t.bodies;
    o.scale = parse_double(t.scale, "--scale");
    if (!(o.scale > 0)) throw Error("--scale: '" + t.scale + "': must be positive");
    const auto tr = parse_double_list(t.translate, "--translate");
    if (tr.size() != 3) throw Error("--translate: '" + t.translate + "': expected three numbers X,Y,Z");
    o.translation = {tr[0], tr[1], tr[2]};
    if (!t.fit.empty()) {
        if (t.fit == "unit")
            o.fit = geometry::Placement::Fit::Unit;
        else if (t.fit == "none")
            o.fit = geometry::Placement::Fit::None;
        else
            throw Error("--fit: '" + t.fit + "': expected unit or none");
    }
    if (!t.up.empty()) {
        if (t.up != "x" && t.up != "y" && t.up != "z") throw Error("--up: '" + t.up + "': expected x, y or z");
        o.up = t.up[0];
    }
    if (!t.pole.empty()) o.pole_cell = static_cast<int>(parse_int(t.pole, "--pole", 0, 1000000));
    if (!t.rotate4d.empty()) {
        const auto a = parse_double_list(t.rotate4d, "--rotate4d");
        if (a.size() != 6)
            throw Error("--rotate4d: '" + t.rotate4d + "': expected six angles in degrees (xy,xz,xw,yz,yw,zw), found " +
                        std::to_string(a.size()));
        for (size_t i = 0; i < 6; ++i) o.rotate4d_deg[i] = a[i];
    }
    return geometry::make_cluster(t.spec, o);
}

const char* cluster_kind(const geometry::Cluster& c) {
    if (c.as_mesh()) return "mesh";
    if (dynamic_cast<const geometry::PolytopeCluster*>(&c)) return "polytope";
    return "bubble";
}

}  // namespace plateau::cli
