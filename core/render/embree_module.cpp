// Plateau — the "embree" module (render/ray_tracer.h): all film hits along a ray, or the
// nearest one, through Embree 3.
#include "render/embree_module.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "common/error.h"
#include "common/module.h"

namespace plateau::render {

using Imath::V3d;

namespace {

/// The extended context: Embree passes it to every callback of one traversal.
struct HitContext {
    RTCIntersectContext base;
    std::vector<SurfaceHit>* hits;  ///< all hits; null in a closest-hit traversal
    SurfaceHit* best;               ///< closest-hit traversal: the nearest hit so far
    bool found;
    const AnalyticFilms* analytic;
    const FilmMesh* mesh;
    V3d o, d;                          // the ray in double precision
    const geometry::PreparedRay* ray;  // the same, with its unit direction (for the analytic films)
    double tmin, tmax;
};

/// Closest-hit traversal: keeps `h` when it is nearer than the best so far (ties: lower film).
bool keep_nearest(HitContext& ctx, const SurfaceHit& h) {
    if (ctx.found && !(h.t < ctx.best->t || (h.t == ctx.best->t && h.film < ctx.best->film))) return false;
    *ctx.best = h;
    ctx.found = true;
    ctx.tmax = h.t;
    return true;
}

/// The ray's far end in float for Embree, never below t (so nothing nearer is culled).
float float_above(double t) {
    if (t == std::numeric_limits<double>::infinity()) return std::numeric_limits<float>::infinity();
    const float f = static_cast<float>(t);
    return static_cast<double>(f) >= t ? f : std::nextafter(f, std::numeric_limits<float>::infinity());
}

void error_callback(void*, RTCError code, const char* str) {
    // Embree errors here are programming errors (bad buffers); surface them loudly.
    std::fprintf(stderr, "plateau: Embree error %d: %s\n", static_cast<int>(code), str ? str : "");
}

void analytic_bounds(const RTCBoundsFunctionArguments* args) {
    const auto* films = static_cast<const AnalyticFilms*>(args->geometryUserPtr);
    const Imath::Box3d b = films->bounds(args->primID);
    // Pad by a relative epsilon so float rounding never clips a film.
    const double pad = 1e-6 * (1.0 + (b.max - b.min).length());
    args->bounds_o->lower_x = static_cast<float>(b.min.x - pad);
    args->bounds_o->lower_y = static_cast<float>(b.min.y - pad);
    args->bounds_o->lower_z = static_cast<float>(b.min.z - pad);
    args->bounds_o->upper_x = static_cast<float>(b.max.x + pad);
    args->bounds_o->upper_y = static_cast<float>(b.max.y + pad);
    args->bounds_o->upper_z = static_cast<float>(b.max.z + pad);
}

void analytic_intersect(const RTCIntersectFunctionNArguments* args) {
    if (!args->valid[0]) return;
    auto* ctx = reinterpret_cast<HitContext*>(args->context);
    SurfaceHit h[2];
    const int n = ctx->analytic->intersect(args->primID, *ctx->ray, ctx->tmin, ctx->tmax, h);
    for (int i = 0; i < n; ++i) h[i].geometric_normal = h[i].normal;  // exact surfaces: one normal
    if (ctx->hits) {
        for (int i = 0; i < n; ++i) ctx->hits->push_back(h[i]);
        return;  // never report the hit: traversal continues through every primitive
    }
    bool kept = false;
    for (int i = 0; i < n; ++i) kept = keep_nearest(*ctx, h[i]) || kept;
    if (kept) {
        // Report it: Embree shortens the ray and skips the boxes behind it.
        auto* rh = reinterpret_cast<RTCRayHit*>(args->rayhit);
        rh->ray.tfar = float_above(ctx->tmax);
        rh->hit.geomID = args->geomID;
        rh->hit.primID = args->primID;
    }
}

void mesh_filter(const RTCFilterFunctionNArguments* args) {
    auto* ctx = reinterpret_cast<HitContext*>(args->context);
    const RTCHit* hit = reinterpret_cast<const RTCHit*>(args->hit);
    const RTCRay* ray = reinterpret_cast<const RTCRay*>(args->ray);
    const FilmMesh& m = *ctx->mesh;
    const std::uint32_t tri = hit->primID;
    const std::uint32_t i0 = m.indices[3 * tri], i1 = m.indices[3 * tri + 1], i2 = m.indices[3 * tri + 2];
    const float u = hit->u, v = hit->v, w = 1.0f - u - v;
    SurfaceHit h;
    h.t = ray->tfar;
    h.position = ctx->o + ctx->d * h.t;
    Imath::V3f n = m.normals.empty() ? Imath::V3f(hit->Ng_x, hit->Ng_y, hit->Ng_z)
                                     : m.normals[i0] * w + m.normals[i1] * u + m.normals[i2] * v;
    if (n.length() == 0) n = Imath::V3f(hit->Ng_x, hit->Ng_y, hit->Ng_z);
    h.normal = V3d(n.x, n.y, n.z).normalized();
    const Imath::V3f &p0 = m.positions[i0], &p1 = m.positions[i1], &p2 = m.positions[i2];
    const Imath::V3f ng = (p1 - p0).cross(p2 - p0);  // the right-hand normal of the triangle
    h.geometric_normal = V3d(ng.x, ng.y, ng.z).normalized();
    h.film = m.film_of_triangle[tri];
    if (ctx->hits) {
        ctx->hits->push_back(h);
        args->valid[0] = 0;  // reject: keep traversing
    } else if (!keep_nearest(*ctx, h)) {
        args->valid[0] = 0;
    }
}

/// Embree's RayK::valid(): |org|, |dir| ≤ FLT_LARGE (1.844e18) componentwise, tnear and tfar not NaN.
bool embree_accepts(const RTCRay& r) {
    constexpr float kLarge = 1.844e18f;
    for (float v : {r.org_x, r.org_y, r.org_z, r.dir_x, r.dir_y, r.dir_z})
        if (!(std::abs(v) <= kLarge)) return false;
    return !std::isnan(r.tnear) && !std::isnan(r.tfar);
}

struct EmbreeScene {
    RTCDevice device = nullptr;
    RTCScene scene = nullptr;
    const AnalyticFilms* analytic = nullptr;
    const FilmMesh* mesh = nullptr;
    ~EmbreeScene() {
        if (scene) rtcReleaseScene(scene);
        if (device) rtcReleaseDevice(device);
    }
};

void* create(const AnalyticFilms* analytic, const FilmMesh* mesh, Imath::Box3d& bounds) {
    auto impl = std::make_unique<EmbreeScene>();
    EmbreeScene* const s = impl.get();
    s->analytic = analytic && analytic->count() > 0 ? analytic : nullptr;
    s->mesh = mesh && !mesh->indices.empty() ? mesh : nullptr;
    s->device = rtcNewDevice(nullptr);
    if (!s->device)
        throw Error("Embree: cannot create a device (error " + std::to_string(rtcGetDeviceError(nullptr)) + ")");
    rtcSetDeviceErrorFunction(s->device, error_callback, nullptr);
    s->scene = rtcNewScene(s->device);
    rtcSetSceneFlags(s->scene, RTC_SCENE_FLAG_ROBUST);
    rtcSetSceneBuildQuality(s->scene, RTC_BUILD_QUALITY_HIGH);
    bounds.makeEmpty();

    if (s->analytic) {
        RTCGeometry g = rtcNewGeometry(s->device, RTC_GEOMETRY_TYPE_USER);
        rtcSetGeometryUserPrimitiveCount(g, static_cast<unsigned>(s->analytic->count()));
        rtcSetGeometryUserData(g, const_cast<AnalyticFilms*>(s->analytic));
        rtcSetGeometryBoundsFunction(g, analytic_bounds, const_cast<AnalyticFilms*>(s->analytic));
        rtcSetGeometryIntersectFunction(g, analytic_intersect);
        rtcCommitGeometry(g);
        rtcAttachGeometry(s->scene, g);
        rtcReleaseGeometry(g);
        for (size_t i = 0; i < s->analytic->count(); ++i) bounds.extendBy(s->analytic->bounds(i));
    }
    if (s->mesh) {
        const FilmMesh& m = *s->mesh;
        PLATEAU_CHECK(m.indices.size() % 3 == 0 && m.film_of_triangle.size() == m.indices.size() / 3);
        RTCGeometry g = rtcNewGeometry(s->device, RTC_GEOMETRY_TYPE_TRIANGLE);
        auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                              3 * sizeof(float), m.positions.size()));
        for (size_t i = 0; i < m.positions.size(); ++i) {
            v[3 * i] = m.positions[i].x;
            v[3 * i + 1] = m.positions[i].y;
            v[3 * i + 2] = m.positions[i].z;
            bounds.extendBy(V3d(m.positions[i].x, m.positions[i].y, m.positions[i].z));
        }
        auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                                   3 * sizeof(unsigned), m.indices.size() / 3));
        std::copy(m.indices.begin(), m.indices.end(), idx);
        rtcSetGeometryIntersectFilterFunction(g, mesh_filter);
        rtcCommitGeometry(g);
        rtcAttachGeometry(s->scene, g);
        rtcReleaseGeometry(g);
    }
    rtcCommitScene(s->scene);
    return impl.release();
}

void destroy(void* scene) { delete static_cast<EmbreeScene*>(scene); }

/// One traversal of the ray o + t d, t in (tmin, tmax), with the callbacks reading `ctx`. False
/// when Embree would reject the ray (then nothing is traced).
bool trace(const EmbreeScene& s, HitContext& ctx, const V3d& o, const V3d& d, double tmin, double tmax) {
    rtcInitIntersectContext(&ctx.base);
    ctx.analytic = s.analytic;
    ctx.mesh = s.mesh;
    ctx.o = o;
    ctx.d = d;
    const geometry::PreparedRay prepared(geometry::Ray{o, d});
    ctx.ray = &prepared;
    ctx.tmin = tmin;
    ctx.tmax = tmax;
    RTCRayHit rh;
    rh.ray.org_x = static_cast<float>(o.x);
    rh.ray.org_y = static_cast<float>(o.y);
    rh.ray.org_z = static_cast<float>(o.z);
    rh.ray.dir_x = static_cast<float>(d.x);
    rh.ray.dir_y = static_cast<float>(d.y);
    rh.ray.dir_z = static_cast<float>(d.z);
    rh.ray.tnear = static_cast<float>(tmin);
    rh.ray.tfar = tmax == std::numeric_limits<double>::infinity() ? std::numeric_limits<float>::infinity()
                                                                  : static_cast<float>(tmax);
    rh.ray.mask = 0xFFFFFFFFu;
    rh.ray.flags = 0;
    rh.ray.time = 0;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    // Embree asserts (Debian builds it with assertions on) that origin and direction are finite
    // and below 1.844e18 in magnitude and that tnear/tfar are not NaN. Scene files bound every
    // position far below that (common/limits.h); a ray that still breaks the rule (a NaN from a
    // degenerate transform) sees no film instead of aborting the process.
    if (!embree_accepts(rh.ray)) return false;
    rtcIntersect1(s.scene, &ctx.base, &rh);
    return true;
}

void all_hits(const void* scene, const V3d& o, const V3d& d, double tmin, double tmax, std::vector<SurfaceHit>& out) {
    out.clear();
    HitContext ctx;
    ctx.hits = &out;
    ctx.best = nullptr;
    ctx.found = false;
    if (!trace(*static_cast<const EmbreeScene*>(scene), ctx, o, d, tmin, tmax)) return;
    std::sort(out.begin(), out.end(),
              [](const SurfaceHit& a, const SurfaceHit& b) { return a.t < b.t || (a.t == b.t && a.film < b.film); });
    // A ray through a shared mesh edge can report both triangles of the same film: drop
    // repeats of a film at (relatively) the same distance.
    auto same = [](const SurfaceHit& a, const SurfaceHit& b) {
        return a.film == b.film && std::abs(a.t - b.t) <= 1e-7 * (1.0 + std::abs(a.t));
    };
    out.erase(std::unique(out.begin(), out.end(), same), out.end());
}

bool first_hit(const void* scene, const V3d& o, const V3d& d, double tmin, double tmax, SurfaceHit& hit) {
    HitContext ctx;
    ctx.hits = nullptr;
    ctx.best = &hit;
    ctx.found = false;
    return trace(*static_cast<const EmbreeScene*>(scene), ctx, o, d, tmin, tmax) && ctx.found;
}

const EmbreeModule kTable = {&create, &destroy, &all_hits, &first_hit};

}  // namespace

}  // namespace plateau::render

PLATEAU_MODULE_EXPORT(embree, plateau::render::EmbreeModule, plateau::render::kTable)
