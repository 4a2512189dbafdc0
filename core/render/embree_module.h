// Plateau — the table of the "embree" module (common/module.h): the Embree scene behind
// render::RayTracer (render/ray_tracer.h).
#pragma once

#include <cstdint>
#include <vector>

#include "render/ray_tracer.h"

namespace plateau::render {

struct EmbreeModule {
    static constexpr std::uint32_t kAbi = 1;
    /// Builds the scene of the films; writes their bounds. Throws plateau::Error.
    void* (*create)(const AnalyticFilms* analytic, const FilmMesh* mesh, Imath::Box3d& bounds);
    void (*destroy)(void* scene);
    /// All hits along o + t d, t in (tmin, tmax), sorted by t, repeats of a film removed.
    void (*all_hits)(const void* scene, const Imath::V3d& o, const Imath::V3d& d, double tmin, double tmax,
                     std::vector<SurfaceHit>& out);
};

}  // namespace plateau::render
