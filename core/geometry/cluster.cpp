#include "geometry/cluster.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>

#include "common/error.h"
#include "geometry/sectors.h"

namespace plateau::geometry {

AngleStats angle_stats(std::vector<double> a) {
    AngleStats s;
    a.erase(std::remove_if(a.begin(), a.end(), [](double v) { return !std::isfinite(v); }), a.end());
    s.count = a.size();
    if (a.empty()) return s;
    std::sort(a.begin(), a.end());
    s.min = a.front();
    s.max = a.back();
    const size_t n = a.size();
    s.median = n % 2 ? a[n / 2] : 0.5 * (a[n / 2 - 1] + a[n / 2]);
    for (double v : a) s.max_deviation_from_120 = std::max(s.max_deviation_from_120, std::abs(v - 120.0));
    return s;
}

void Cluster::finish_regions(const std::vector<Box3>& film_bounds, bool layers_by_adjacency) {
    m_bounds = Box3();
    for (auto& r : m_regions) r.bounds = Box3();
    for (size_t f = 0; f < m_films.size(); ++f) {
        m_bounds.extendBy(film_bounds[f]);
        m_regions[m_films[f].region_front].bounds.extendBy(film_bounds[f]);
        m_regions[m_films[f].region_back].bounds.extendBy(film_bounds[f]);
    }
    if (!m_regions.empty()) m_regions[0].bounds = m_bounds;
    if (!layers_by_adjacency) return;
    std::vector<std::vector<int>> adjacent(m_regions.size());
    for (const auto& f : m_films) {
        adjacent[f.region_front].push_back(f.region_back);
        adjacent[f.region_back].push_back(f.region_front);
    }
    for (auto& r : m_regions) r.layer = -1;
    std::deque<int> queue{0};
    m_regions[0].layer = 0;
    while (!queue.empty()) {
        const int r = queue.front();
        queue.pop_front();
        for (int n : adjacent[r])
            if (m_regions[n].layer < 0) {
                m_regions[n].layer = m_regions[r].layer + 1;
                queue.push_back(n);
            }
    }
}

// ---- FilmSurface -------------------------------------------------------------------------------

int FilmSurface::intersect(const Ray& ray, double tmin, double tmax, double t[2]) const {
    return intersect(PreparedRay(ray), tmin, tmax, t);
}

int FilmSurface::intersect(const PreparedRay& pr, double tmin, double tmax, double t[2]) const {
    if (!(pr.length > 0)) return 0;
    // The ray's unit direction and 1/|d| come prepared: a ray's candidate films each call this,
    // and square roots and divisions are the slow part.
    const Ray& ray = pr.ray;
    const double inv_dlen = pr.inv_length;
    const Vec3& d = pr.unit;
    int n = 0;
    if (kind == Kind::Plane) {
        const double denom = normal.dot(d);
        if (denom == 0) return 0;
        const double tt = normal.dot(point - ray.origin) / denom * inv_dlen;
        if (tt >= tmin && tt <= tmax) t[n++] = tt;
        return n;
    }
    // Sphere, in the form that keeps digits when |origin − centre| ≫ radius or the radius is
    // large: discriminant r² − |f − (f·d)d|² as (r − l)(r + l).
    // Reference: Haines, Günther, Akenine-Möller, "Precision improvements for ray/sphere
    // intersection", Ray Tracing Gems (2019), ch. 7.
    const Vec3 f = ray.origin - centre;
    const double b = f.dot(d);
    const double l = (f - b * d).length();
    const double disc = (radius - l) * (radius + l);
    if (disc < 0) return 0;
    const double flen = f.length();
    const double c = (flen - radius) * (flen + radius);
    const double q = -b - std::copysign(std::sqrt(disc), b);
    double t0 = q, t1 = q != 0 ? c / q : 0.0;
    if (t0 > t1) std::swap(t0, t1);
    t0 *= inv_dlen;
    t1 *= inv_dlen;
    if (t0 >= tmin && t0 <= tmax) t[n++] = t0;
    if (t1 >= tmin && t1 <= tmax && (n == 0 || t1 != t[0])) t[n++] = t1;
    return n;
}

// ---- AnalyticCluster ---------------------------------------------------------------------------

bool AnalyticCluster::local_contains(int film, const Vec3& p) const {
    // q(p) / (1 + |p|²) > tolerance, without the division.
    const double bound = kContainsTolerance * (1.0 + p.length2());
    for (const auto& q : m_local[film].constraints)
        if (q(p) > bound) return false;
    return true;
}

Hit AnalyticCluster::make_hit(int film, const Ray& ray, double t) const {
    Hit h;
    h.t = t;
    h.position = ray.origin + t * ray.direction;
    h.normal = m_world_surface[film].normal_at(h.position).normalized();
    h.geometric_normal = h.normal;
    h.film_id = film;
    h.region_front = m_films[film].region_front;
    h.region_back = m_films[film].region_back;
    return h;
}

std::optional<Hit> AnalyticCluster::intersect_film(int film, const Ray& ray, double tmin, double tmax) const {
    double t[2];
    const int n = m_world_surface[film].intersect(ray, tmin, tmax, t);
    for (int i = 0; i < n; ++i) {
        const Vec3 p = ray.origin + t[i] * ray.direction;
        if (film_contains(film, p)) return make_hit(film, ray, t[i]);
    }
    return std::nullopt;
}

int AnalyticCluster::intersect_film_all(int film, const Ray& ray, double tmin, double tmax,
                                        std::array<Hit, 2>& out) const {
    return intersect_film_all(film, PreparedRay(ray), tmin, tmax, out);
}

int AnalyticCluster::intersect_film_all(int film, const PreparedRay& prepared, double tmin, double tmax,
                                        std::array<Hit, 2>& out) const {
    double t[2];
    const int n = film_hits(film, prepared, tmin, tmax, t);
    for (int i = 0; i < n; ++i) out[size_t(i)] = make_hit(film, prepared.ray, t[i]);
    return n;
}

int AnalyticCluster::film_hits(int film, const PreparedRay& prepared, double tmin, double tmax, double t[2]) const {
    const Ray& ray = prepared.ray;
    double ts[2];
    const int n = m_world_surface[film].intersect(prepared, tmin, tmax, ts);
    int k = 0;
    // Most candidate films' spheres are met twice and the far point is nowhere near the film:
    // its box rejects it in six comparisons, before the transform and the constraints.
    const Box3& box = m_hit_bounds[film];
    for (int i = 0; i < n; ++i) {
        const Vec3 p = ray.origin + ts[i] * ray.direction;
        if (box.intersects(p) && film_contains(film, p)) t[k++] = ts[i];
    }
    return k;
}

std::array<double, 3> AnalyticCluster::local_sector_angles(const std::array<int, 3>& films,
                                                           const std::array<int, 3>& regions, const Vec3& p,
                                                           const Vec3& tangent) const {
    std::array<Vec3, 3> u;
    std::array<std::array<int, 2>, 3> pairs;
    const double k = 1.0 / (1.0 + p.length2());
    for (int i = 0; i < 3; ++i) {
        const LocalFilm& f = m_local[films[i]];
        const Vec3 n = f.surface.normal_at(p).normalized();
        Vec3 dir = tangent.cross(n);
        // The constraint that is active here (value nearest 0) bounds the film at this border;
        // the film lies where it is negative, so the in-film direction goes against its gradient.
        double best = std::numeric_limits<double>::infinity();
        const Quadric* active = nullptr;
        for (const auto& q : f.constraints) {
            const double v = std::abs(q(p) * k);
            if (v < best) {
                best = v;
                active = &q;
            }
        }
        PLATEAU_CHECK_MSG(active != nullptr, "a film at a border has no boundary constraint");
        if (dir.dot(active->gradient(p)) > 0) dir = -dir;
        u[i] = dir;
        pairs[i] = {m_films[films[i]].region_front, m_films[films[i]].region_back};
    }
    return detail::sector_angles_deg(tangent, u, pairs, regions);
}

Box3 AnalyticCluster::sphere_extremes_on_film(int film) const {
    Box3 box;
    const FilmSurface& s = m_local[film].surface;
    if (s.kind != FilmSurface::Kind::Sphere) return box;
    for (int k = 0; k < 3; ++k)
        for (double sign : {-1.0, 1.0}) {
            Vec3 p = s.centre;
            p[k] += sign * s.radius;
            if (local_contains(film, p)) box.extendBy(p);
        }
    return box;
}

void AnalyticCluster::finish_analytic(bool layers_by_adjacency) {
    const size_t n = m_local.size();
    m_inv_scale = 1 / m_placement.scale;
    m_world_surface.resize(n);
    std::vector<Box3> exact(n);
    for (size_t f = 0; f < n; ++f) {
        FilmSurface w = m_local[f].surface;
        w.centre = m_placement.to_world(w.centre);
        w.radius *= m_placement.scale;
        w.point = m_placement.to_world(w.point);
        m_world_surface[f] = w;
        exact[f] = transform_box(m_local[f].bounds, m_placement);
    }
    finish_regions(exact, layers_by_adjacency);
    const double pad = 1e-9 * std::max(1.0, m_bounds.isEmpty() ? 1.0 : m_bounds.size().length());
    // Embree's boxes, and film_hits' point test with a thousand times the pad.
    const Vec3 p(pad, pad, pad), hit_p = 1e3 * p;
    m_world_bounds = exact;
    m_hit_bounds = exact;
    for (size_t f = 0; f < n; ++f) {
        if (exact[f].isEmpty()) {
            m_hit_bounds[f].makeInfinite();
            continue;
        }
        m_world_bounds[f].min -= p, m_world_bounds[f].max += p;
        m_hit_bounds[f].min -= hit_p, m_hit_bounds[f].max += hit_p;
    }
}

}  // namespace plateau::geometry
