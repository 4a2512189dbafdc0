// Plateau — all film hits along a ray, through Embree 3.
//
// Films come in two kinds: analytic films (polytope clusters, analytic bubbles: each a sphere
// or plane patch cut out by a predicate, intersected exactly in double precision by the
// geometry code) registered as Embree user geometry, and triangle meshes (Surface Evolver
// clusters) registered as Embree triangles with per-triangle film ids. Traversal never
// accepts a hit: every candidate is recorded through an extended intersect context and
// rejected, so Embree visits every primitive the ray can meet (the all-hits pattern of
// docs/design.md §9.5). Hits are then sorted by distance and duplicates removed. The nearest
// hit alone is a closest-hit traversal: each candidate nearer than the best so far is accepted
// and shortens the ray, so Embree skips what lies behind it.
#pragma once

#include <Imath/ImathBox.h>
#include <Imath/ImathVec.h>

#include <cstdint>
#include <memory>
#include <vector>

#include "geometry/types.h"

namespace plateau::render {

/// One ray–film intersection.
struct SurfaceHit {
    double t = 0;
    Imath::V3d position{0, 0, 0};
    Imath::V3d normal{0, 0, 1};            ///< unit shading normal (interpolated for meshes)
    Imath::V3d geometric_normal{0, 0, 1};  ///< unit normal of the surface hit (meshes: the flat triangle's)
    int film = -1;
};

/// Analytic films, implemented by an adapter over a geometry cluster.
class AnalyticFilms {
public:
    virtual ~AnalyticFilms() = default;
    virtual size_t count() const = 0;
    virtual Imath::Box3d bounds(size_t film) const = 0;
    /// Writes the hits of `film` with the ray in (tmin, tmax) to out (at most 2), returns how many.
    virtual int intersect(size_t film, const Imath::V3d& o, const Imath::V3d& d, double tmin, double tmax,
                          SurfaceHit out[2]) const = 0;
    /// The same hits for a ray prepared once per traversal (what a traversal calls, with its unit
    /// direction worked out once for all candidate films); by default the above.
    virtual int intersect(size_t film, const geometry::PreparedRay& r, double tmin, double tmax,
                          SurfaceHit out[2]) const {
        return intersect(film, r.ray.origin, r.ray.direction, tmin, tmax, out);
    }
};

/// A triangle mesh of films: positions, per-vertex shading normals, triangles, film per triangle.
struct FilmMesh {
    std::vector<Imath::V3f> positions;
    std::vector<Imath::V3f> normals;
    std::vector<std::uint32_t> indices;  ///< 3 per triangle
    std::vector<int> film_of_triangle;
};

class RayTracer {
public:
    /// Either argument may be null/empty. The objects must outlive the tracer.
    RayTracer(const AnalyticFilms* analytic, const FilmMesh* mesh);
    ~RayTracer();
    RayTracer(const RayTracer&) = delete;
    RayTracer& operator=(const RayTracer&) = delete;

    /// All hits along o + t d, t in (tmin, tmax), sorted by t; `out` is cleared first.
    void all_hits(const Imath::V3d& o, const Imath::V3d& d, double tmin, double tmax,
                  std::vector<SurfaceHit>& out) const;
    /// The nearest hit only, t in (tmin, tmax) (ties: the lower film id).
    bool first_hit(const Imath::V3d& o, const Imath::V3d& d, double tmin, double tmax, SurfaceHit& hit) const;

    Imath::Box3d bounds() const { return m_bounds; }

private:
    struct Impl;
    std::unique_ptr<Impl> m_impl;
    Imath::Box3d m_bounds;
};

}  // namespace plateau::render
