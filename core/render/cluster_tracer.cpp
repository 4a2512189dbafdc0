#include "render/cluster_tracer.h"

#include <array>

#include "geometry/cluster.h"

namespace plateau::render {

namespace {

using Imath::V3d;

class ClusterFilms final : public AnalyticFilms {
public:
    explicit ClusterFilms(const geometry::AnalyticCluster& c) : m_c(c) {}
    size_t count() const override { return m_c.film_count(); }
    Imath::Box3d bounds(size_t film) const override { return m_c.film_bounds(int(film)); }
    int intersect(size_t film, const V3d& o, const V3d& d, double tmin, double tmax, SurfaceHit out[2]) const override {
        return intersect(film, geometry::PreparedRay(geometry::Ray{o, d}), tmin, tmax, out);
    }
    int intersect(size_t film, const geometry::PreparedRay& ray, double tmin, double tmax,
                  SurfaceHit out[2]) const override {
        // Straight into the tracer's hits (what intersect_film_all's Hit would hold, computed alike).
        const V3d &o = ray.ray.origin, &d = ray.ray.direction;
        double t[2];
        const int n = m_c.film_hits(int(film), ray, tmin, tmax, t);
        const geometry::FilmSurface& surface = m_c.film_surface(int(film));
        for (int i = 0; i < n; ++i) {
            out[i].t = t[i];
            out[i].position = o + t[i] * d;
            out[i].normal = surface.normal_at(out[i].position).normalized();
            out[i].film = int(film);
        }
        return n;
    }

private:
    const geometry::AnalyticCluster& m_c;
};

}  // namespace

ClusterTracer::ClusterTracer(const geometry::Cluster& cluster) {
    if (const auto* a = cluster.as_analytic()) {
        m_analytic = std::make_unique<ClusterFilms>(*a);
    } else {
        const geometry::TriangleMesh t = cluster.tessellate(0);
        auto m = std::make_unique<FilmMesh>();
        for (const auto& p : t.positions) m->positions.emplace_back(float(p.x), float(p.y), float(p.z));
        for (const auto& n : t.normals) m->normals.emplace_back(float(n.x), float(n.y), float(n.z));
        for (const auto& tri : t.triangles)
            for (int i : tri) m->indices.push_back(std::uint32_t(i));
        m->film_of_triangle = t.triangle_film;
        m_mesh = std::move(m);
    }
    m_tracer = std::make_unique<RayTracer>(m_analytic.get(), m_mesh.get());
}

ClusterTracer::~ClusterTracer() = default;

}  // namespace plateau::render
