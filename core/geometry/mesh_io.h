// Plateau geometry — mesh files: Surface Evolver's OFF + per-facet bodies CSV (read and write),
// PLY and OBJ (write). The VTK XML PolyData writer is in viz/ (viz/vtp_writer.h).
//
// Surface Evolver layout (as in data/evolver/): NAME.off holds the vertices and the oriented
// facets; NAME.bodies.csv has the header `facet_index,frontbody,backbody` and one row per facet
// (0-based OFF facet index). A facet's right-hand normal points out of frontbody into backbody;
// body 0 is the outside.
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "geometry/cluster.h"

namespace plateau::geometry {

/// A mesh as read from files: welded vertices, triangles (polygons are split into fans), the
/// region pair (front, back) of each triangle and the OFF line that defined it.
struct EvolverMesh {
    std::string off_path, bodies_path;
    std::vector<Vec3> positions;
    std::vector<std::array<int, 3>> triangles;
    std::vector<std::array<int, 2>> front_back;
    std::vector<long> lines;
    size_t facet_count = 0;  ///< OFF faces (before polygons are split)
};

/// NAME.bodies.csv for NAME.off.
std::string default_bodies_path(const std::string& off_path);

/// Reads an OFF file and its bodies CSV (`bodies_path` empty: default_bodies_path; when that file
/// does not exist, every facet is an open film, region pair (0, 0), and bodies_path is empty). Throws
/// plateau::FileError naming the file and line for: a missing file, a wrong header, counts that
/// do not match the content, non-numbers, non-finite coordinates, vertex indices out of range,
/// polygons with fewer than 3 vertices, a bodies CSV whose rows do not match the facets
/// (missing, repeated or out-of-range facet indices), negative bodies, frontbody = backbody
/// other than 0,0 (an open film).
EvolverMesh read_evolver(const std::string& off_path, const std::string& bodies_path = "");

/// read_evolver + MeshCluster::build (which adds the non-manifold-edge check). The cluster's
/// name is the OFF file name.
std::unique_ptr<MeshCluster> load_evolver_cluster(const std::string& off_path, const std::string& bodies_path,
                                                  const Placement& placement);

/// The OFF text (vertices printed with 17 significant digits) and the bodies CSV text.
std::string format_off(const WeldedMesh& mesh);
std::string format_bodies_csv(const WeldedMesh& mesh);
/// Writes NAME.off and its bodies CSV (`bodies_path` empty: default_bodies_path), each through a
/// temporary file.
void write_evolver(const std::string& off_path, const std::string& bodies_path, const WeldedMesh& mesh);

/// ASCII PLY: vertices; faces with int properties film_id, region_front, region_back.
std::string format_ply(const WeldedMesh& mesh);
void write_ply(const std::string& path, const WeldedMesh& mesh);

/// Wavefront OBJ with per-vertex normals, one group `film_<id>` per film (a comment gives its
/// regions); vertices per film.
std::string format_obj(const TriangleMesh& mesh);
void write_obj(const std::string& path, const TriangleMesh& mesh);

/// Reads an ASCII or binary PLY file: vertex x, y, z and face vertex_indices (or vertex_index);
/// the face properties region_front and region_back (as `cluster export --ply` writes them; also
/// frontbody and backbody) give the regions, otherwise every face is an open film (0, 0).
/// Polygons are split into fans from their first vertex. Errors name the file and line (ASCII)
/// or element (binary).
EvolverMesh read_ply(const std::string& path);

/// Reads a Wavefront OBJ file: `v` and `f` lines (indices v, v/vt, v//vn, v/vt/vn, negative =
/// relative); polygons split into fans from their first vertex; vertices with bit-identical
/// positions merged. The comment `# film N: region_front A region_back B` that
/// `cluster export --obj` writes after each group gives the regions of the group's faces;
/// otherwise faces are open films (0, 0).
EvolverMesh read_obj(const std::string& path);

/// Any mesh file by its extension: .off (+ bodies CSV), .ply, .obj; .fe and .dmp go to
/// geometry/evolver_io.h. Throws naming the file for an unknown extension.
std::unique_ptr<MeshCluster> load_mesh_cluster(const std::string& path, const std::string& bodies_path,
                                               const Placement& placement, const MeshBuildOptions& options = {});

}  // namespace plateau::geometry
