// Plateau — all film hits along a ray: the Embree scene lives in the "embree" module
// (render/embree_module.cpp), loaded by the first tracer.
#include "render/ray_tracer.h"

#include "common/module.h"
#include "render/embree_module.h"

namespace plateau::render {

struct RayTracer::Impl {
    const EmbreeModule* module = nullptr;
    void* scene = nullptr;
    ~Impl() {
        if (scene) module->destroy(scene);
    }
};

RayTracer::RayTracer(const AnalyticFilms* analytic, const FilmMesh* mesh) : m_impl(std::make_unique<Impl>()) {
    m_impl->module = &modules::table<EmbreeModule>("embree");
    m_bounds.makeEmpty();
    m_impl->scene = m_impl->module->create(analytic, mesh, m_bounds);
}

RayTracer::~RayTracer() = default;

void RayTracer::all_hits(const Imath::V3d& o, const Imath::V3d& d, double tmin, double tmax,
                         std::vector<SurfaceHit>& out) const {
    m_impl->module->all_hits(m_impl->scene, o, d, tmin, tmax, out);
}

bool RayTracer::first_hit(const Imath::V3d& o, const Imath::V3d& d, double tmin, double tmax, SurfaceHit& hit) const {
    std::vector<SurfaceHit> all;
    all_hits(o, d, tmin, tmax, all);
    if (all.empty()) return false;
    hit = all.front();
    return true;
}

}  // namespace plateau::render
