// Plateau command line — choosing and placing a cluster (shared by `plateau cluster` and
// `plateau thickness`).
#pragma once

#include <memory>
#include <string>

#include "geometry/cluster.h"

namespace CLI {
class App;
}

namespace plateau::cli {

struct ClusterOptionText {
    std::string spec, bodies, scale = "1", translate = "0,0,0", fit, pole, rotate4d, up;
};

/// Adds --bodies, --scale, --translate, --fit, --pole, --rotate4d, --up; and the cluster itself as a
/// positional argument (`positional`) or as --cluster.
void add_cluster_options(CLI::App* sub, ClusterOptionText& text, bool positional);

/// Parses the options and builds the cluster (errors name the option and value).
std::unique_ptr<geometry::Cluster> make_cluster_from(const ClusterOptionText& text);

/// "polytope", "bubble" or "mesh".
const char* cluster_kind(const geometry::Cluster& cluster);

}  // namespace plateau::cli
