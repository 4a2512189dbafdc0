// Plateau geometry — the value types shared by every cluster: rays, hits, films, regions,
// borders, triangle meshes and the placement of a cluster in the world.
//
// Conventions (all clusters):
//   * Region 0 is the unbounded outer region; bounded regions (bubbles) are 1..n-1.
//   * Every film separates two regions, region_front > region_back. Its normal (geometric and
//     shading) points out of region_front into region_back — for films on the outside of the
//     cluster, out of the bubble into the air (Surface Evolver's convention: a facet's right-hand
//     normal points out of its frontbody). The one exception is an open film (a film spanning a
//     wire frame, bounding no bubble): air on both sides, region_front = region_back = 0, and
//     its normal is the orientation its file gave it.
//   * World coordinates = scale · local + translation (local: projection space for polytopes,
//     bubble units for the analytic bubbles, file units for meshes).
#pragma once

#include <Imath/ImathBox.h>
#include <Imath/ImathVec.h>

#include <array>
#include <limits>
#include <vector>

namespace plateau::geometry {

using Vec3 = Imath::V3d;
/// An axis-aligned box; default-constructed boxes are empty (min > max).
using Box3 = Imath::Box3d;

/// A ray: the points origin + t·direction. The direction need not be unit length; every t in
/// the API is in units of |direction|.
struct Ray {
    Vec3 origin{0, 0, 0};
    Vec3 direction{0, 0, 1};
};

/// A ray with its unit direction and 1/|direction| worked out once, for a ray tested against
/// many films (a square root and a division fewer per film). A zero or non-finite direction
/// gives inv_length 0 or not finite, and no film is hit.
struct PreparedRay {
    Ray ray;
    Vec3 unit{0, 0, 1};
    double length = 1, inv_length = 1;
    explicit PreparedRay(const Ray& r) : ray(r), length(r.direction.length()), inv_length(1 / length) {
        unit = r.direction * inv_length;
    }
};

/// A ray–film intersection.
struct Hit {
    double t = 0;                    ///< ray parameter
    Vec3 position{0, 0, 0};          ///< world position
    Vec3 normal{0, 0, 0};            ///< unit shading normal (interpolated on meshes), front → back
    Vec3 geometric_normal{0, 0, 0};  ///< unit geometric normal, front → back
    int film_id = -1;
    int region_front = -1;  ///< the region the normal points out of (the larger id)
    int region_back = -1;   ///< the region the normal points into (the smaller id; 0 = outside)
};

/// A film: one connected soap film between two regions.
struct FilmInfo {
    int id = -1;
    int region_front = -1;  ///< > region_back, or both 0 for an open film
    int region_back = -1;
    /// World area (exact for the analytic bubbles, Gauss–Legendre on the exact surface for
    /// polytopes, the sum of the triangles for meshes).
    double area = std::numeric_limits<double>::quiet_NaN();
    bool open() const { return region_front == 0 && region_back == 0; }
};

/// A region of space: the outer region (0) or a bubble.
struct RegionInfo {
    int id = -1;
    bool bounded = false;  ///< false only for region 0
    /// World volume; +infinity for the outer region.
    double volume = std::numeric_limits<double>::infinity();
    /// The volume the cluster's file prescribes for it (a Surface Evolver body's `volume`), in
    /// world units; NaN when none is prescribed.
    double target_volume = std::numeric_limits<double>::quiet_NaN();
    /// Polytopes: rank of the angular distance of the cell centre from the outer cell's centre
    /// (0 = the outer region; 1, 2, ... inward). Meshes and analytic bubbles: number of films
    /// crossed to reach the outside.
    int layer = 0;
    /// Polytopes: angle in degrees between the cell centre and the projection pole on S³; NaN for
    /// other clusters.
    double pole_angle_deg = std::numeric_limits<double>::quiet_NaN();
    /// World bounding box of the region's films (the whole cluster for region 0).
    Box3 bounds;
};

/// A Plateau border: a curve along which three films meet.
struct Border {
    std::array<int, 3> films{-1, -1, -1};
    /// Ascending. Where open films meet, fewer than three regions meet: the distinct regions
    /// come first, the rest repeat the last (all 0 where three open films meet).
    std::array<int, 3> regions{-1, -1, -1};
    std::array<int, 2> junctions{-1, -1};  ///< four-fold vertices at its ends; -1 for a closed loop
    /// Sector angles in degrees sampled along the border: sample k gives, for regions[0..2], the
    /// angle between the two films that bound that region (the three add up to 360). Where the
    /// three regions are not distinct (open films), the three angles between consecutive films
    /// in their order around the border.
    std::vector<std::array<double, 3>> sector_angles_deg;
    double length = 0;  ///< world length (exact for analytic clusters, polyline length for meshes)
};

/// A vertex where four Plateau borders (and six films, four regions) meet.
struct Junction {
    Vec3 position{0, 0, 0};
    std::array<int, 4> regions{-1, -1, -1, -1};  ///< ascending
    std::vector<int> borders;
};

/// A triangulated cluster in world coordinates, vertices split per film (each film has its own
/// copy of the vertices on its boundary, so that normals and thickness are per film).
/// Triangle winding: the right-hand normal points out of region_front (front → back).
struct TriangleMesh {
    std::vector<Vec3> positions;
    std::vector<Vec3> normals;  ///< unit shading normal per vertex, front → back
    std::vector<std::array<int, 3>> triangles;
    std::vector<int> triangle_film;   ///< film id per triangle
    std::vector<int> triangle_front;  ///< region_front per triangle
    std::vector<int> triangle_back;   ///< region_back per triangle
    std::vector<int> vertex_film;     ///< film id per vertex

    size_t triangle_count() const { return triangles.size(); }
    size_t vertex_count() const { return positions.size(); }
};

/// A mesh whose vertices are shared between films (bit-identical positions merged), as Surface
/// Evolver, PLY and OBJ files store it.
struct WeldedMesh {
    std::vector<Vec3> positions;
    std::vector<std::array<int, 3>> triangles;
    std::vector<int> triangle_film, triangle_front, triangle_back;
};
/// Merges the vertices of `mesh` whose positions are bit-identical.
WeldedMesh weld(const TriangleMesh& mesh);

/// Where a cluster goes in the world.
struct Placement {
    enum class Fit {
        None,  ///< world = scale · local + translation
        Unit,  ///< first centre the local bounding box at the origin and scale its largest half-extent to 1
    };
    Fit fit = Fit::Unit;
    double scale = 1.0;
    Vec3 translation{0, 0, 0};
};

/// The resolved local → world map: world = scale · local + translation.
struct Similarity {
    double scale = 1.0;
    Vec3 translation{0, 0, 0};
    Vec3 to_world(const Vec3& p) const { return scale * p + translation; }
    Vec3 to_local(const Vec3& p) const { return (p - translation) * (1 / scale); }
};
/// Resolves a placement given the cluster's local bounding box.
Similarity resolve_placement(const Placement& placement, const Box3& local_bounds);

/// Transforms a box by a similarity.
Box3 transform_box(const Box3& b, const Similarity& s);

}  // namespace plateau::geometry
