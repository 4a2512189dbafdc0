#include "geometry/bubbles.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "common/error.h"
#include "common/parse.h"

namespace plateau::geometry {

namespace {

constexpr double kPi = std::numbers::pi;

/// Volume of a spherical cap of height h on a sphere of radius R.
double cap_volume(double h, double R) { return kPi * h * h * (3 * R - h) / 3; }

/// Unit radial direction around the x axis at azimuth index k of m.
Vec3 radial(int k, int m) {
    const double phi = 2 * kPi * k / m;
    return {0, std::cos(phi), std::sin(phi)};
}

}  // namespace

DoubleBubbleShape standard_double_bubble(double r1, double r2) {
    PLATEAU_CHECK(r1 >= r2 && r2 > 0);
    DoubleBubbleShape s;
    s.r1 = r1;
    s.r2 = r2;
    s.d = std::sqrt(r1 * r1 + r2 * r2 - r1 * r2);
    s.a = (r1 * r1 - r2 * r2 + s.d * s.d) / (2 * s.d);
    s.rho = std::sqrt(std::max(0.0, r1 * r1 - s.a * s.a));
    const double k3 = 1 / r2 - 1 / r1;
    // Beyond r3 = 1e12·r1 the interface's sagitta is below 1e-12·r1: flat to rounding.
    s.flat = k3 * r1 < 1e-12;
    double v3 = 0;
    if (!s.flat) {
        s.r3 = 1 / k3;
        const double h = std::sqrt(s.r3 * s.r3 - s.rho * s.rho);
        s.c3 = s.a + h;
        const double cap = s.rho * s.rho / (s.r3 + h);  // r3 − h without cancellation
        v3 = cap_volume(cap, s.r3);
    }
    s.v_big = cap_volume(r1 + s.a, r1) - v3;
    s.v_small = cap_volume(r2 + s.d - s.a, r2) + v3;
    return s;
}

std::unique_ptr<BubbleCluster> BubbleCluster::single(const Placement& placement) {
    std::unique_ptr<BubbleCluster> cl(new BubbleCluster());
    cl->m_name = "bubble";
    cl->m_description = "single spherical bubble";
    cl->m_films = {{0, 1, 0}};
    cl->m_regions.resize(2);
    for (int r = 0; r < 2; ++r) {
        cl->m_regions[r].id = r;
        cl->m_regions[r].bounded = r > 0;
    }
    LocalFilm f;
    f.surface.kind = FilmSurface::Kind::Sphere;
    f.surface.centre = {0, 0, 0};
    f.surface.radius = 1;
    f.surface.orientation = 1;
    cl->m_local = {f};
    cl->m_local[0].bounds = cl->sphere_extremes_on_film(0);
    cl->m_placement = resolve_placement(placement, cl->m_local[0].bounds);
    cl->finish_analytic(true);
    cl->m_regions[1].volume = 4 * kPi / 3 * std::pow(cl->m_placement.scale, 3);
    cl->m_films[0].area = 4 * kPi * std::pow(cl->m_placement.scale, 2);
    return cl;
}

std::unique_ptr<BubbleCluster> BubbleCluster::double_bubble(double q, const Placement& placement) {
    if (!(q >= 1e-4 && q <= 1e4))
        throw Error("double-bubble: volume ratio '" + format_shortest(q) + "' must be in [1e-4, 1e4]");
    const double target = q <= 1 ? q : 1 / q;  // small/big
    double rho = 1;
    if (target < 1 - 1e-15) {
        double lo = 1e-3, hi = 1;  // v_small/v_big rises from ~1e-9 at 1e-3 to 1 at 1
        for (int it = 0; it < 200 && hi - lo > 1e-16; ++it) {
            const double mid = 0.5 * (lo + hi);
            const auto s = standard_double_bubble(1, mid);
            (s.v_small / s.v_big < target ? lo : hi) = mid;
        }
        rho = 0.5 * (lo + hi);
    }
    std::unique_ptr<BubbleCluster> cl(new BubbleCluster());
    cl->m_double = true;
    cl->m_big_is_region1 = q <= 1;
    const DoubleBubbleShape s = standard_double_bubble(1, rho);
    cl->m_shape = s;
    const int big = q <= 1 ? 1 : 2, small = 3 - big;
    cl->m_name = q == 1 ? "double-bubble" : "double-bubble:" + format_shortest(q);
    cl->m_description = "standard double bubble, volume ratio V2/V1 = " + format_shortest(q) +
                        (s.flat ? " (flat interface)" : " (interface bulges into the larger bubble)");
    cl->m_films = {{0, big, 0}, {1, small, 0}, {2, 2, 1}};
    cl->m_regions.resize(3);
    for (int r = 0; r < 3; ++r) {
        cl->m_regions[r].id = r;
        cl->m_regions[r].bounded = r > 0;
    }
    const Vec3 ex{1, 0, 0};
    cl->m_local.resize(3);
    // Outer cap of the big bubble: x ≤ a on the sphere (C1, r1); normal out of the bubble.
    cl->m_local[0].surface = {FilmSurface::Kind::Sphere, {0, 0, 0}, s.r1, 1.0, {}, {}};
    cl->m_local[0].constraints = {{0, ex, -s.a}};
    // Outer cap of the small bubble: x ≥ a on (C2, r2).
    cl->m_local[1].surface = {FilmSurface::Kind::Sphere, {s.d, 0, 0}, s.r2, 1.0, {}, {}};
    cl->m_local[1].constraints = {{0, -ex, s.a}};
    // Interface, front = region 2. The small bubble is on the concave side (inside the interface
    // sphere), so the normal from the small into the big bubble is the outward radial one.
    const double sign = small == 2 ? 1.0 : -1.0;
    if (s.flat) {
        cl->m_local[2].surface = {FilmSurface::Kind::Plane, {}, 0, 1.0, {s.a, 0, 0}, -sign * ex};
        cl->m_local[2].constraints = {{1, {-2 * s.a, 0, 0}, s.a * s.a - s.rho * s.rho}};
    } else {
        cl->m_local[2].surface = {FilmSurface::Kind::Sphere, {s.c3, 0, 0}, s.r3, sign, {}, {}};
        cl->m_local[2].constraints = {{0, ex, -s.a}};
    }
    Box3 ring(Vec3(s.a, -s.rho, -s.rho), Vec3(s.a, s.rho, s.rho));
    Box3 local;
    for (int f = 0; f < 3; ++f) {
        Box3 b = cl->sphere_extremes_on_film(f);
        b.extendBy(ring);
        cl->m_local[f].bounds = b;
        local.extendBy(b);
    }
    cl->m_placement = resolve_placement(placement, local);
    cl->finish_analytic(true);
    const double s3 = std::pow(cl->m_placement.scale, 3);
    cl->m_regions[big].volume = s.v_big * s3;
    cl->m_regions[small].volume = s.v_small * s3;
    // Cap areas 2πRh; the interface is a disc or a cap of height ρ²/(r3 + √(r3² − ρ²)).
    const double s2 = std::pow(cl->m_placement.scale, 2);
    cl->m_films[0].area = 2 * kPi * s.r1 * (s.r1 + s.a) * s2;
    cl->m_films[1].area = 2 * kPi * s.r2 * (s.r2 + s.d - s.a) * s2;
    cl->m_films[2].area =
        (s.flat ? kPi * s.rho * s.rho
                : 2 * kPi * s.r3 * (s.rho * s.rho / (s.r3 + std::sqrt(s.r3 * s.r3 - s.rho * s.rho)))) *
        s2;

    Border bd;
    bd.films = {0, 1, 2};
    bd.regions = {0, 1, 2};
    for (int k = 0; k < 8; ++k) {
        const Vec3 r = radial(k, 8);
        const Vec3 p = Vec3(s.a, 0, 0) + s.rho * r;
        const Vec3 t = ex.cross(r);
        bd.sector_angles_deg.push_back(cl->local_sector_angles(bd.films, bd.regions, p, t));
    }
    bd.length = 2 * kPi * s.rho * cl->m_placement.scale;
    cl->m_borders = {bd};
    return cl;
}

TriangleMesh BubbleCluster::tessellate(int N) const {
    if (N < 1) throw Error("resolution: must be at least 1 (got " + std::to_string(N) + ")");
    TriangleMesh mesh;
    const int M = std::max(8, 4 * N);
    // One film made of rings around the x axis: ring 0 is a pole point, rings 1..nr have M
    // points; when `closed`, ring nr is the opposite pole instead.
    auto add_film = [&](int film, int nr, bool closed, auto&& ring_point) {
        const FilmSurface& ws = film_surface(film);
        const int base = static_cast<int>(mesh.positions.size());
        auto push = [&](const Vec3& local) {
            const Vec3 p = m_placement.to_world(local);
            mesh.positions.push_back(p);
            mesh.normals.push_back(ws.normal_at(p).normalized());
            mesh.vertex_film.push_back(film);
        };
        push(ring_point(0, 0));
        const int rings = closed ? nr - 1 : nr;
        for (int i = 1; i <= rings; ++i)
            for (int k = 0; k < M; ++k) push(ring_point(i, k));
        if (closed) push(ring_point(nr, 0));
        auto id = [&](int i, int k) { return base + 1 + (i - 1) * M + (k % M); };
        const size_t first = mesh.triangles.size();
        for (int k = 0; k < M; ++k) mesh.triangles.push_back({base, id(1, k), id(1, k + 1)});
        for (int i = 1; i < rings; ++i)
            for (int k = 0; k < M; ++k) {
                mesh.triangles.push_back({id(i, k), id(i + 1, k), id(i + 1, k + 1)});
                mesh.triangles.push_back({id(i, k), id(i + 1, k + 1), id(i, k + 1)});
            }
        if (closed) {
            const int pole = static_cast<int>(mesh.positions.size()) - 1;
            for (int k = 0; k < M; ++k) mesh.triangles.push_back({id(rings, k), pole, id(rings, k + 1)});
        }
        const auto& t0 = mesh.triangles[first];
        const Vec3 &p0 = mesh.positions[t0[0]], &p1 = mesh.positions[t0[1]], &p2 = mesh.positions[t0[2]];
        if ((p1 - p0).cross(p2 - p0).dot(ws.normal_at((p0 + p1 + p2) / 3)) < 0)
            for (size_t t = first; t < mesh.triangles.size(); ++t)
                std::swap(mesh.triangles[t][1], mesh.triangles[t][2]);
        const size_t added = mesh.triangles.size() - first;
        mesh.triangle_film.insert(mesh.triangle_film.end(), added, film);
        mesh.triangle_front.insert(mesh.triangle_front.end(), added, m_films[film].region_front);
        mesh.triangle_back.insert(mesh.triangle_back.end(), added, m_films[film].region_back);
    };
    auto rings_for = [&](double angle) {
        return std::max(1, static_cast<int>(std::ceil(N * angle / (kPi / 2) - 1e-9)));
    };
    auto cap = [&](int film, const Vec3& centre, double r, double axis_sign, double half_angle, bool closed) {
        const int nr = rings_for(half_angle);
        const DoubleBubbleShape& s = m_shape;
        add_film(film, nr, closed, [&, nr](int i, int k) {
            if (m_double && i == nr) return Vec3(s.a, 0, 0) + s.rho * radial(k, M);  // shared junction ring
            const double th = half_angle * i / nr;
            return centre + r * (std::cos(th) * Vec3(axis_sign, 0, 0) + std::sin(th) * radial(k, M));
        });
    };
    if (!m_double) {
        cap(0, {0, 0, 0}, 1, -1, kPi, true);
    } else {
        const DoubleBubbleShape& s = m_shape;
        cap(0, {0, 0, 0}, s.r1, -1, std::acos(std::clamp(-s.a / s.r1, -1.0, 1.0)), false);
        cap(1, {s.d, 0, 0}, s.r2, 1, std::acos(std::clamp((s.a - s.d) / s.r2, -1.0, 1.0)), false);
        if (s.flat) {
            const int nr = std::max(1, N);
            add_film(2, nr, false, [&](int i, int k) {
                if (i == nr) return Vec3(s.a, 0, 0) + s.rho * radial(k, M);
                return Vec3(s.a, 0, 0) + (s.rho * i / nr) * radial(k, M);
            });
        } else {
            cap(2, {s.c3, 0, 0}, s.r3, -1, std::asin(std::clamp(s.rho / s.r3, 0.0, 1.0)), false);
        }
    }
    return mesh;
}

}  // namespace plateau::geometry
