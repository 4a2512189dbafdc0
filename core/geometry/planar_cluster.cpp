#include "geometry/planar_cluster.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "common/error.h"

namespace plateau::geometry {

using Imath::V2d;
using Imath::V3d;

Dodecahedron regular_dodecahedron() {
    Dodecahedron d;
    const double phi = std::numbers::phi, iphi = 1.0 / phi, s = 1.0 / std::sqrt(3.0);
    for (int i = 0; i < 8; ++i) d.vertices.push_back(V3d(i & 1 ? 1 : -1, i & 2 ? 1 : -1, i & 4 ? 1 : -1) * s);
    for (int a : {-1, 1})
        for (int b : {-1, 1}) {
            d.vertices.push_back(V3d(0, a * iphi, b * phi) * s);
            d.vertices.push_back(V3d(a * iphi, b * phi, 0) * s);
            d.vertices.push_back(V3d(a * phi, 0, b * iphi) * s);
        }
    // Edges join vertices at the edge length 2/(φ√3) (the nearest neighbours).
    const double edge = 2.0 * iphi * s;
    const int n = int(d.vertices.size());
    for (int i = 0; i < n; ++i)
        for (int j = i + 1; j < n; ++j)
            if (std::abs((d.vertices[size_t(i)] - d.vertices[size_t(j)]).length() - edge) < 1e-9)
                d.edges.push_back({i, j});
    PLATEAU_CHECK(d.edges.size() == 30);
    // Faces: the 12 directions (±1, 0, ±φ) and their cyclic permutations are the face centres (the icosahedron's
    // vertices); a face's vertices are the five nearest vertices, ordered around the centre.
    for (int a : {-1, 1})
        for (int b : {-1, 1})
            for (const V3d& c : {V3d(a, 0, b * phi), V3d(0, b * phi, a), V3d(b * phi, a, 0)})
                d.face_centres.push_back(c.normalized());
    for (const V3d& c : d.face_centres) {
        std::vector<std::pair<double, int>> near;
        for (int i = 0; i < n; ++i) near.push_back({-d.vertices[size_t(i)].dot(c), i});
        std::sort(near.begin(), near.end());
        const V3d u = (d.vertices[size_t(near[0].second)] - c * c.dot(d.vertices[size_t(near[0].second)])).normalized();
        const V3d w = c.cross(u);
        std::vector<std::pair<double, int>> around;
        for (int k = 0; k < 5; ++k) {
            const V3d& p = d.vertices[size_t(near[size_t(k)].second)];
            around.push_back({std::atan2(p.dot(w), p.dot(u)), near[size_t(k)].second});
        }
        std::sort(around.begin(), around.end());
        std::array<int, 5> f{};
        for (int k = 0; k < 5; ++k) f[size_t(k)] = around[size_t(k)].second;
        d.faces.push_back(f);
    }
    return d;
}

std::vector<V3d> great_arc(const V3d& a, const V3d& b, int segments) {
    PLATEAU_CHECK(segments >= 1);
    const double omega = std::acos(std::clamp(a.dot(b), -1.0, 1.0));
    PLATEAU_CHECK(omega > 1e-12 && omega < std::numbers::pi - 1e-9);
    std::vector<V3d> out;
    for (int i = 0; i <= segments; ++i) {
        const double t = double(i) / segments;
        out.push_back((a * std::sin((1 - t) * omega) + b * std::sin(t * omega)) / std::sin(omega));
    }
    return out;
}

namespace {

/// The three angles (degrees) between directions at polar angles theta (any order), going round.
std::array<double, 3> angles_between(std::array<double, 3> th) {
    std::sort(th.begin(), th.end());
    const double deg = 180.0 / std::numbers::pi;
    return {(th[1] - th[0]) * deg, (th[2] - th[1]) * deg, (2 * std::numbers::pi - (th[2] - th[0])) * deg};
}

}  // namespace

std::array<double, 3> spherical_vertex_angles_deg(const Dodecahedron& d, int v) {
    const V3d p = d.vertices[size_t(v)];
    std::array<V3d, 3> t;
    int k = 0;
    for (const auto& e : d.edges) {
        if (e[0] != v && e[1] != v) continue;
        PLATEAU_CHECK(k < 3);
        const V3d q = d.vertices[size_t(e[0] == v ? e[1] : e[0])];
        t[size_t(k++)] = (q - p * p.dot(q)).normalized();  // the great circle's tangent at p
    }
    PLATEAU_CHECK(k == 3);
    const V3d u = t[0], w = p.cross(u);
    std::array<double, 3> th{};
    for (size_t i = 0; i < 3; ++i) th[i] = std::atan2(t[i].dot(w), t[i].dot(u));
    return angles_between(th);
}

V2d stereographic_to_plane(const V3d& x, const V3d& pole, const V3d& e1, const V3d& e2) {
    const double k = 1.0 / (1.0 - x.dot(pole));
    return {x.dot(e1) * k, x.dot(e2) * k};
}

std::vector<V2d> PlanarArc::points(int segments) const {
    std::vector<V2d> out;
    if (straight) {
        for (int i = 0; i <= segments; ++i) out.push_back(a + (b - a) * (double(i) / segments));
        return out;
    }
    // Sweep from a to b through mid.
    const double ta = std::atan2(a.y - centre.y, a.x - centre.x), tm = std::atan2(mid.y - centre.y, mid.x - centre.x),
                 tb = std::atan2(b.y - centre.y, b.x - centre.x);
    const auto ccw = [](double from, double to) {
        double d = to - from;
        while (d < 0) d += 2 * std::numbers::pi;
        return d;
    };
    double sweep = ccw(ta, tb);
    if (ccw(ta, tm) > sweep) sweep -= 2 * std::numbers::pi;  // mid lies on the clockwise way
    for (int i = 0; i <= segments; ++i) {
        const double t = ta + sweep * (double(i) / segments);
        out.push_back(centre + V2d(std::cos(t), std::sin(t)) * radius);
    }
    return out;
}

V2d PlanarArc::tangent_at(int end) const {
    const V2d p = end == 0 ? a : b, q = end == 0 ? b : a;
    if (straight) return (q - p).normalized();
    const V2d r = p - centre;
    V2d t(-r.y, r.x);
    t.normalize();
    // Towards the arc's own midpoint: the half arc from p to mid is shorter than a half circle.
    return t.dot(mid - p) >= 0 ? t : -t;
}

PlanarCluster stereographic_cluster(const Dodecahedron& d, int pole_face) {
    PLATEAU_CHECK(pole_face >= 0 && size_t(pole_face) < d.faces.size());
    const V3d pole = d.face_centres[size_t(pole_face)];
    // In-plane axes: e2 towards the pole face's first vertex, so the picture is symmetric about
    // its vertical axis (the mirror plane through that vertex and the pole).
    const V3d v0 = d.vertices[size_t(d.faces[size_t(pole_face)][0])];
    const V3d e2 = (v0 - pole * pole.dot(v0)).normalized();
    const V3d e1 = e2.cross(pole);
    PlanarCluster c;
    c.faces = d.faces;
    c.outer_face = pole_face;
    for (const V3d& v : d.vertices) c.vertices.push_back(stereographic_to_plane(v, pole, e1, e2));
    for (const auto& e : d.edges) {
        PlanarArc arc;
        arc.vertices = e;
        const V3d p = d.vertices[size_t(e[0])], q = d.vertices[size_t(e[1])];
        arc.a = c.vertices[size_t(e[0])];
        arc.b = c.vertices[size_t(e[1])];
        arc.mid = stereographic_to_plane((p + q).normalized(), pole, e1, e2);
        // The circle through a, mid, b; the great circle through the pole projects to a line.
        const V2d ab = arc.b - arc.a, am = arc.mid - arc.a;
        const double cross = ab.x * am.y - ab.y * am.x;
        const double scale = ab.length() * am.length();
        if (std::abs((p.cross(q)).dot(pole)) < 1e-12 || std::abs(cross) < 1e-12 * scale) {
            arc.straight = true;
        } else {
            const double a2 = ab.length2(), m2 = am.length2();
            const V2d off((am.y * a2 - ab.y * m2) / (2 * cross), (ab.x * m2 - am.x * a2) / (2 * cross));
            arc.centre = arc.a + off;
            arc.radius = off.length();
        }
        c.arcs.push_back(arc);
    }
    return c;
}

std::array<double, 3> planar_vertex_angles_deg(const PlanarCluster& c, int v) {
    std::array<V2d, 3> t;
    int k = 0;
    for (const auto& arc : c.arcs) {
        for (int end = 0; end < 2; ++end)
            if (arc.vertices[size_t(end)] == v) {
                PLATEAU_CHECK(k < 3);
                t[size_t(k++)] = arc.tangent_at(end);
            }
    }
    PLATEAU_CHECK(k == 3);
    std::array<double, 3> th{};
    for (size_t i = 0; i < 3; ++i) th[i] = std::atan2(t[i].y, t[i].x);
    return angles_between(th);
}

}  // namespace plateau::geometry
