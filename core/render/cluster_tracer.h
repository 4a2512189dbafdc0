// Plateau — a geometry cluster registered with the ray tracer: analytic films (polytopes, bubbles)
// as Embree user geometry intersected exactly by the geometry code, triangle meshes (Surface
// Evolver clusters) as Embree triangles. The one way Plateau finds what a ray crosses: the
// renderer, `plateau thickness`, the notebooks and the tests all trace through it.
#pragma once

#include <memory>
#include <vector>

#include "render/ray_tracer.h"

namespace plateau::geometry {
class Cluster;
}

namespace plateau::render {

class ClusterTracer {
public:
    /// Registers the films of `cluster`, which must outlive the tracer.
    explicit ClusterTracer(const geometry::Cluster& cluster);
    ~ClusterTracer();
    ClusterTracer(const ClusterTracer&) = delete;
    ClusterTracer& operator=(const ClusterTracer&) = delete;

    const RayTracer& tracer() const { return *m_tracer; }
    /// Every hit with t in (tmin, tmax), sorted by t (RayTracer::all_hits).
    void all_hits(const Imath::V3d& o, const Imath::V3d& d, double tmin, double tmax,
                  std::vector<SurfaceHit>& out) const {
        m_tracer->all_hits(o, d, tmin, tmax, out);
    }
    /// The nearest hit with t in (tmin, tmax), if any.
    bool first_hit(const Imath::V3d& o, const Imath::V3d& d, double tmin, double tmax, SurfaceHit& hit) const {
        return m_tracer->first_hit(o, d, tmin, tmax, hit);
    }
    /// What the tracer was built from: the analytic films' adapter (or null) and the mesh (or null).
    const AnalyticFilms* analytic() const { return m_analytic.get(); }
    const FilmMesh* mesh() const { return m_mesh.get(); }

private:
    std::unique_ptr<AnalyticFilms> m_analytic;
    std::unique_ptr<FilmMesh> m_mesh;
    std::unique_ptr<RayTracer> m_tracer;
};

}  // namespace plateau::render
