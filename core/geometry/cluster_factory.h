// Plateau geometry — clusters by name or file, for the command line and scene files.
//
// Names: 5cell, 8cell (or hypercube), 120cell, bubble, double-bubble[:RATIO] (RATIO = V2/V1,
// default 1). Anything else is a file: a Surface Evolver datafile (.fe) or dump (.dmp), an OFF
// file (with NAME.bodies.csv beside it, the bodies file given, or none: open films), PLY or OBJ.
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string>

#include "geometry/cluster.h"

namespace plateau::geometry {

struct ClusterOptions {
    /// Scale and translation. Fit: when unset, named clusters are fitted into the unit box
    /// (Fit::Unit) and files keep their own units (Fit::None).
    double scale = 1.0;
    Vec3 translation{0, 0, 0};
    std::optional<Placement::Fit> fit;
    /// Polytopes only: pole cell (−1: default) and rotate4d angles in degrees (xy,xz,xw,yz,yw,zw).
    int pole_cell = -1;
    std::array<double, 6> rotate4d_deg{};
    std::array<double, 4> left_quaternion{1, 0, 0, 0};  ///< see PolytopeOptions
    /// Files only: the bodies CSV (empty: NAME.bodies.csv).
    std::string bodies_path;
    /// Surface Evolver datafiles (.fe) only: run Evolver with these commands first and load the
    /// result (geometry/evolver_run.h; empty: load the datafile as it is).
    std::string evolve;
    std::string evolver;  ///< the Evolver program (empty: see EvolverRunOptions)
    double evolve_timeout_s = 600;
    /// Files only: the file's axis that points up in the world ('x', 'y' or 'z'; see
    /// MeshBuildOptions::up).
    char up = 'y';
};

/// True if `spec` names a built-in cluster (not a file).
bool is_named_cluster(const std::string& spec);
/// True if `spec` has the extension of a cluster file: .fe, .dmp, .off, .ply, .obj (any case).
bool is_cluster_file_name(const std::string& spec);

/// Builds a cluster by name or from a file. Throws plateau::Error (FileError for files) with a
/// message naming the cluster, option or file.
std::unique_ptr<Cluster> make_cluster(const std::string& spec, const ClusterOptions& options = {});

/// One line listing the names, for help texts.
const char* cluster_names_help();

}  // namespace plateau::geometry
