// Plateau geometry — soap-bubble clusters as the renderer sees them (docs/design.md §4).
//
// A Cluster is a set of films (each separating two regions), with topology (Plateau borders,
// four-fold vertices), region volumes and layers, and a tessellation for export. Rays are traced
// through Embree (render/cluster_tracer.h), which calls the exact per-film routines here for
// analytic films. Two families:
//   * AnalyticCluster — every film is a piece of a sphere or a plane cut out by a predicate
//     (polytope clusters by stereographic projection, the single and the standard double bubble).
//     For Embree user geometry: film_bounds(), intersect_film(), intersect_film_all(),
//     film_surface(), film_contains().
//   * MeshCluster — triangles with a region pair each (Surface Evolver output). For an Embree
//     triangle mesh: mesh() gives vertices, per-vertex shading normals and per-triangle film and
//     regions.
// See geometry/types.h for the orientation conventions (normals point from region_front into
// region_back; region 0 is the outside). All methods are const and thread-safe.
#pragma once

#include <array>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "geometry/types.h"

namespace plateau::geometry {

class AnalyticCluster;
class MeshCluster;
struct EvolverFacts;

/// Summary of a list of angles in degrees.
struct AngleStats {
    size_t count = 0;
    double min = 0, median = 0, max = 0;
    double max_deviation_from_120 = 0;  ///< max |angle − 120°|
};
AngleStats angle_stats(std::vector<double> angles_deg);

/// Base of every cluster.
class Cluster {
public:
    virtual ~Cluster() = default;
    Cluster(const Cluster&) = delete;
    Cluster& operator=(const Cluster&) = delete;

    /// Short name ("120cell", "double-bubble:0.5", a file name).
    const std::string& name() const { return m_name; }
    /// One line saying what it is.
    const std::string& description() const { return m_description; }
    /// The films, with their areas (measured on first use where that takes a while: the
    /// 120cell's 720 films take 50 ms of quadrature on one core).
    const std::vector<FilmInfo>& films() const {
        ensure_measured();
        return m_films;
    }
    /// Regions indexed by id; regions()[0] is the outside. Their volumes are measured on first
    /// use, like the films' areas.
    const std::vector<RegionInfo>& regions() const {
        ensure_measured();
        return m_regions;
    }
    /// The number of films, and a film's two regions (front, back): what a renderer needs,
    /// without measuring areas and volumes.
    size_t film_count() const { return m_films.size(); }
    std::pair<int, int> film_regions(int film) const {
        return {m_films[size_t(film)].region_front, m_films[size_t(film)].region_back};
    }
    const std::vector<Border>& borders() const { return m_borders; }
    /// Vertices where four borders meet.
    const std::vector<Junction>& junctions() const { return m_junctions; }
    /// World bounding box of all films.
    const Box3& bounds() const { return m_bounds; }
    /// The local → world map in effect.
    const Similarity& placement() const { return m_placement; }
    int bounded_region_count() const { return static_cast<int>(m_regions.size()) - 1; }
    /// The bounds of the bubble a film belongs to for gravity and thickness purposes: its front
    /// region's.
    const Box3& film_bubble_bounds(int film) const { return m_regions[m_films[film].region_front].bounds; }

    /// Triangles for export and viewing, vertices per film. Analytic clusters: vertices lie on
    /// the exact surfaces and the flat-triangle error shrinks as resolution⁻²; meshes return
    /// their own triangles (resolution ignored).
    virtual TriangleMesh tessellate(int resolution) const = 0;

    virtual const AnalyticCluster* as_analytic() const { return nullptr; }
    virtual const MeshCluster* as_mesh() const { return nullptr; }

protected:
    Cluster() = default;
    /// Fills in what films() and regions() measure on first use (FilmInfo::area,
    /// RegionInfo::volume); called once, by the first of them. Clusters that measure as they are
    /// built leave it empty.
    virtual void measure() const {}
    /// Region and cluster bounds from the film bounds; layers by films crossed from region 0
    /// when `layers_by_adjacency`.
    void finish_regions(const std::vector<Box3>& film_world_bounds, bool layers_by_adjacency);

    std::string m_name, m_description;
    // Mutable for measure() only: areas and volumes filled in on first use.
    mutable std::vector<FilmInfo> m_films;
    mutable std::vector<RegionInfo> m_regions;
    std::vector<Border> m_borders;
    std::vector<Junction> m_junctions;
    Box3 m_bounds;
    Similarity m_placement;

private:
    void ensure_measured() const {
        std::call_once(m_measured, [this] { measure(); });
    }
    mutable std::once_flag m_measured;
};

/// The surface a film lies on, in world coordinates.
struct FilmSurface {
    enum class Kind { Sphere, Plane };
    Kind kind = Kind::Sphere;
    // Sphere: centre, radius; the film's front → back normal is orientation · (p − centre)/radius.
    Vec3 centre{0, 0, 0};
    double radius = 0;
    double orientation = 1;  ///< +1 or −1
    // Plane: a point on it and its unit front → back normal.
    Vec3 point{0, 0, 0};
    Vec3 normal{0, 0, 0};

    /// Unit front → back normal at a point on the surface.
    Vec3 normal_at(const Vec3& p) const { return kind == Kind::Plane ? normal : (orientation / radius) * (p - centre); }
    /// Intersections of the ray with the whole surface with t in [tmin, tmax], ascending.
    /// Returns their number (0, 1 or 2).
    int intersect(const Ray& ray, double tmin, double tmax, double t[2]) const;
    /// The same, bit for bit, with the ray's unit direction given.
    int intersect(const PreparedRay& ray, double tmin, double tmax, double t[2]) const;
};

/// q(p) = a|p|² + b·p + c: a sphere (a ≠ 0) or a plane (a = 0) as a half-space predicate.
struct Quadric {
    double a = 0;
    Vec3 b{0, 0, 0};
    double c = 0;
    double operator()(const Vec3& p) const { return a * p.length2() + b.dot(p) + c; }
    Vec3 gradient(const Vec3& p) const { return 2 * a * p + b; }
};

/// A cluster whose films are pieces of spheres and planes.
class AnalyticCluster : public Cluster {
public:
    /// Points within this (dimensionless: a 4D dot product for polytopes) of a film's boundary
    /// count as inside, so that rays through a border never slip between two films.
    static constexpr double kContainsTolerance = 1e-12;

    const AnalyticCluster* as_analytic() const override { return this; }

    /// The sphere or plane film `film` lies on (world coordinates).
    const FilmSurface& film_surface(int film) const { return m_world_surface[film]; }
    /// A world box containing the film (its exact box, padded by 1e-9 of the cluster size).
    const Box3& film_bounds(int film) const { return m_world_bounds[film]; }
    /// True if the world point p, assumed to lie on the film's surface, is on the film (for
    /// polytopes: its inverse projection is nearer the film's two cell centres than any other).
    bool film_contains(int film, const Vec3& p_world) const {
        // m_placement.to_local(p_world), with 1/scale worked out once.
        return local_contains(film, (p_world - m_placement.translation) * m_inv_scale);
    }
    /// The nearest intersection of the ray with the film, t in [tmin, tmax].
    std::optional<Hit> intersect_film(int film, const Ray& ray, double tmin, double tmax) const;
    /// All (at most two) intersections with the film, ascending t; returns their number.
    int intersect_film_all(int film, const Ray& ray, double tmin, double tmax, std::array<Hit, 2>& out) const;
    /// The same, bit for bit, for a ray prepared once for all the films it is tested against.
    int intersect_film_all(int film, const PreparedRay& ray, double tmin, double tmax, std::array<Hit, 2>& out) const;
    /// The ray parameters of those hits only, ascending (a hit is at ray.origin + t·ray.direction,
    /// with the unit normal film_surface(film).normal_at(that point).normalized()).
    int film_hits(int film, const PreparedRay& ray, double tmin, double tmax, double t[2]) const;

protected:
    /// A film in local coordinates: its surface, the predicates that cut it out (inside where
    /// every q(p)/(1 + |p|²) ≤ tolerance) and its exact local bounding box.
    struct LocalFilm {
        FilmSurface surface;
        std::vector<Quadric> constraints;
        Box3 bounds;
    };
    bool local_contains(int film, const Vec3& p) const;
    /// Sector angles (degrees, by `regions` order) of the three films at a local border point p
    /// with border tangent `tangent`: each film's in-surface direction perpendicular to the border
    /// points away from its active constraint, and the sectors are read off in cyclic order.
    std::array<double, 3> local_sector_angles(const std::array<int, 3>& films, const std::array<int, 3>& regions,
                                              const Vec3& p, const Vec3& tangent) const;
    /// The box of the axis-extreme points (centre ± radius·e_k) of a sphere film that lie on the
    /// film; empty for planes. With the boxes of the film's boundary arcs it gives the exact box.
    Box3 sphere_extremes_on_film(int film) const;
    /// World surfaces, padded world boxes and region data, once m_local and m_placement are set.
    void finish_analytic(bool layers_by_adjacency);

    std::vector<LocalFilm> m_local;

private:
    Hit make_hit(int film, const Ray& ray, double t) const;
    std::vector<FilmSurface> m_world_surface;
    std::vector<Box3> m_world_bounds;
    /// film_hits' first test of a point: the exact world box padded by 1e-6 of the cluster's
    /// size (far more than the containment tolerance admits beyond the film), everything for
    /// a film without one.
    std::vector<Box3> m_hit_bounds;
    double m_inv_scale = 1;  ///< 1 / m_placement.scale, as finish_analytic() found it
};

/// Options of MeshCluster::build.
struct MeshBuildOptions {
    /// Accept edges shared by four or more triangles (counted by many_film_edge_count()), as
    /// Surface Evolver datafiles often start from unstable films; otherwise they are an error.
    bool allow_many_films_per_edge = false;
    /// The file's axis that points up in the world (the renderer's room and the thickness
    /// field's default are y-up; Surface Evolver files are usually z-up): 'y' keeps the
    /// coordinates, 'z' maps (x, y, z) to (x, z, −y), 'x' maps them to (−y, x, z) — rotations,
    /// so orientations and volumes are kept.
    char up = 'y';
};

/// A triangle-mesh cluster (Surface Evolver output or any mesh with a region pair per triangle).
class MeshCluster : public Cluster {
public:
    /// Builds the cluster: orients every triangle so that front > back (flipping the winding
    /// when it swaps the pair), finds films (connected triangles with the same region pair,
    /// across edges shared by two triangles), Plateau borders (chains of edges shared by three
    /// triangles), four-fold vertices, interpolated normals, region volumes and layers.
    /// \param positions   welded vertex positions (local = file units)
    /// \param triangles   vertex indices
    /// \param front_back  per triangle: the region its right-hand normal points out of, and into
    /// \param placement   where it goes (note: a default Placement fits the unit box; files loaded
    ///                    through make_cluster keep their units, Fit::None)
    /// \param source      file name for error messages
    /// \param lines       per triangle, the line in `source` that defined it (0 if none)
    /// A pair (0, 0) is an open film (air on both sides), kept with its winding.
    /// Throws FileError for out-of-range or repeated indices, non-finite coordinates, unused
    /// region ids, a pair front = back other than (0, 0), and edges shared by four or more
    /// triangles (unless the options allow them).
    static std::unique_ptr<MeshCluster> build(std::string name, std::vector<Vec3> positions,
                                              std::vector<std::array<int, 3>> triangles,
                                              std::vector<std::array<int, 2>> front_back, const Placement& placement,
                                              const std::string& source = "mesh", std::vector<long> lines = {},
                                              const MeshBuildOptions& options = {});

    const MeshCluster* as_mesh() const override { return this; }

    /// The triangles in world coordinates with per-film vertices and interpolated normals.
    const TriangleMesh& mesh() const { return m_mesh; }
    /// Free edges: edges used by only one triangle (where a film ends on a wire frame, or a hole).
    size_t open_edge_count() const { return m_open_edges; }
    /// Total world length of the free edges.
    double open_edge_length() const { return m_open_edge_length; }
    /// Edges shared by four or more triangles (only with MeshBuildOptions::allow_many_films_per_edge).
    size_t many_film_edge_count() const { return m_many_film_edges; }
    /// Edges shared by two triangles of different films (no third film there: not a soap film).
    size_t inconsistent_edge_count() const { return m_inconsistent_edges; }
    /// Edges shared by two triangles of one film that run the same way (contradictory orientation).
    size_t orientation_conflict_count() const { return m_orientation_conflicts; }
    /// Vertices where three or more borders meet other than four (irregular junctions).
    size_t irregular_junction_count() const { return m_irregular_junctions; }

    /// What the Surface Evolver file the cluster came from states (null for other meshes).
    const EvolverFacts* evolver_facts() const { return m_evolver.get(); }
    /// Attaches them (geometry/evolver_io.h): sets each body's region target_volume (world
    /// units) and names the file in the description.
    void attach_evolver_facts(std::shared_ptr<const EvolverFacts> facts);
    TriangleMesh tessellate(int) const override { return m_mesh; }

private:
    MeshCluster() = default;

    TriangleMesh m_mesh;
    size_t m_open_edges = 0, m_inconsistent_edges = 0, m_orientation_conflicts = 0, m_irregular_junctions = 0;
    size_t m_many_film_edges = 0;
    double m_open_edge_length = 0;
    std::shared_ptr<const EvolverFacts> m_evolver;
};

}  // namespace plateau::geometry
