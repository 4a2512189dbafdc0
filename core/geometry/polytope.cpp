#include "geometry/polytope.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <numeric>

#include "common/error.h"
#include "common/parse.h"
#include "geometry/sectors.h"

namespace plateau::geometry {

Mat4 left_multiplication(const std::array<double, 4>& q_in) {
    double n = 0;
    for (double v : q_in) n += v * v;
    n = std::sqrt(n);
    const double a = q_in[0] / n, b = q_in[1] / n, c = q_in[2] / n, d = q_in[3] / n;
    // (a + bi + cj + dk)(x0 + x1 i + x2 j + x3 k), Hamilton: i² = j² = k² = ijk = −1.
    Mat4 m;
    m.m = {{{a, -b, -c, -d}, {b, a, -d, c}, {c, d, a, -b}, {d, -c, b, a}}};
    return m;
}

namespace {

/// Films whose great sphere passes within this of the pole (|n_w|) are planes.
constexpr double kPlaneTolerance = 1e-12;
/// Dot products closer than this are equal (adjacency, layers, Voronoi-vertex validity).
constexpr double kDotTolerance = 1e-9;

std::vector<Vec4> simplex_centres() {
    const double s = 1 / std::sqrt(5.0);
    std::vector<Vec4> v{{1, 1, 1, -s}, {1, -1, -1, -s}, {-1, 1, -1, -s}, {-1, -1, 1, -s}, {0, 0, 0, 4 * s}};
    for (auto& x : v) x = x.normalized();
    v[4] = {0, 0, 0, 1};  // exact
    return v;
}

std::vector<Vec4> hypercube_centres() {
    std::vector<Vec4> v;
    for (int i = 0; i < 4; ++i)
        for (double s : {1.0, -1.0}) {
            Vec4 x;
            x[i] = s;
            v.push_back(x);
        }
    return v;
}

std::vector<Vec4> cell120_centres() {
    std::vector<Vec4> v = hypercube_centres();  // (±1, 0, 0, 0) and permutations: 8
    for (int mask = 0; mask < 16; ++mask)       // ½(±1, ±1, ±1, ±1): 16
        v.push_back({mask & 1 ? -0.5 : 0.5, mask & 2 ? -0.5 : 0.5, mask & 4 ? -0.5 : 0.5, mask & 8 ? -0.5 : 0.5});
    // Even permutations of ½(±φ, ±1, ±1/φ, 0): 96.
    const double phi = (1 + std::sqrt(5.0)) / 2;
    const std::array<double, 4> base{phi / 2, 0.5, 0.5 / phi, 0};
    std::array<int, 4> perm{0, 1, 2, 3};
    do {
        int inversions = 0;
        for (int i = 0; i < 4; ++i)
            for (int j = i + 1; j < 4; ++j) inversions += perm[i] > perm[j];
        if (inversions % 2) continue;
        for (int signs = 0; signs < 8; ++signs) {
            Vec4 x;
            for (int k = 0; k < 4; ++k) {
                const int b = perm[k];
                x[k] = base[b];
                if (b < 3 && (signs >> b) & 1) x[k] = -x[k];
            }
            v.push_back(x);
        }
    } while (std::next_permutation(perm.begin(), perm.end()));
    for (auto& x : v) x = x.normalized();  // exact for the 24 vertices with coordinates 0, ±½, ±1
    return v;
}

/// Box of the projection of the great-circle arc from A to B (unit, not antipodal, neither the
/// pole): the end points plus the interior points where d p_k/dθ = 0, which solve
/// a_k sin θ − b_k cos θ = a_k b_w − b_k a_w for the arc cos θ a + sin θ b.
Box3 arc_box(const Vec4& A, const Vec4& B) {
    const Vec4 a = A;
    const Vec4 b = (B - B.dot(a) * a).normalized();
    const double te = std::atan2(B.dot(b), B.dot(a));
    Box3 box;
    box.extendBy(stereographic(A));
    box.extendBy(stereographic(B));
    for (int k = 0; k < 3; ++k) {
        const double ak = a[k], bk = b[k];
        const double D = ak * b.w - bk * a.w, R = std::hypot(ak, bk);
        if (!(R > 0) || std::abs(D) > R) continue;
        const double ph = std::atan2(bk, ak), al = std::asin(std::clamp(D / R, -1.0, 1.0));
        for (double th : {ph + al, ph + std::numbers::pi - al}) {
            th = std::fmod(th, 2 * std::numbers::pi);
            if (th < 0) th += 2 * std::numbers::pi;
            if (th > 0 && th < te) box.extendBy(stereographic(std::cos(th) * a + std::sin(th) * b));
        }
    }
    return box;
}

/// Orthonormal frame of a great-circle arc: X(θ) = cos θ a + sin θ b, θ in [0, end].
struct Arc {
    Vec4 a, b;
    double end = 0;
};
Arc make_arc(const Vec4& A, const Vec4& B) {
    Arc arc;
    arc.a = A;
    arc.b = (B - B.dot(A) * A).normalized();
    arc.end = std::atan2(B.dot(arc.b), B.dot(A));
    return arc;
}

}  // namespace

const char* polytope_name(Polytope p) {
    switch (p) {
        case Polytope::Cell5:
            return "5cell";
        case Polytope::Cell8:
            return "8cell";
        case Polytope::Cell120:
            return "120cell";
    }
    return "?";
}

std::vector<Vec4> polytope_cell_centres(Polytope p) {
    switch (p) {
        case Polytope::Cell5:
            return simplex_centres();
        case Polytope::Cell8:
            return hypercube_centres();
        case Polytope::Cell120:
            return cell120_centres();
    }
    return {};
}

namespace {

/// The cell index whose centre goes to the projection pole: `pole_cell`, or the cell at
/// (0, 0, 0, 1) for −1. Checks the options' ranges on the way.
int pole_cell_index(Polytope p, const PolytopeOptions& o, const std::vector<Vec4>& c0) {
    const int n = static_cast<int>(c0.size());
    int pole = o.pole_cell;
    if (pole < -1 || pole >= n)
        throw Error(std::string("pole: cell ") + std::to_string(pole) + " out of range: the " + polytope_name(p) +
                    " has cells 0.." + std::to_string(n - 1));
    if (pole == -1)
        for (int k = 0; k < n; ++k)
            if (c0[k] == Vec4{0, 0, 0, 1}) pole = k;
    PLATEAU_CHECK(pole >= 0);
    for (double a : o.rotate4d_deg)
        if (!std::isfinite(a)) throw Error("rotate4d: angles must be finite numbers of degrees");
    double qn = 0;
    for (double v : o.left_quaternion) qn += v * v;
    if (!(qn > 0) || !std::isfinite(qn)) throw Error("rotate4d quaternion: must be a finite, non-zero 4-vector");
    return pole;
}

/// The cell centres after turning the pole cell to (0, 0, 0, 1), rotate4d and the quaternion.
std::vector<Vec4> rotated_centres(const std::vector<Vec4>& c0, int pole, const PolytopeOptions& o) {
    const Mat4 M = left_multiplication(o.left_quaternion) * rotation4d_deg(o.rotate4d_deg) * rotation_to_pole(c0[pole]);
    if (M.m == Mat4::identity().m) return c0;  // keep the exact coordinates
    std::vector<Vec4> c(c0.size());
    for (size_t k = 0; k < c0.size(); ++k) c[k] = (M * c0[k]).normalized();
    return c;
}

std::string polytope_description(Polytope p, int bubbles, int pole, const PolytopeOptions& o) {
    std::string desc = std::string(p == Polytope::Cell5   ? "5-cell"
                                   : p == Polytope::Cell8 ? "8-cell (hypercube)"
                                                          : "120-cell") +
                       ": " + std::to_string(bubbles) + " bubbles, stereographic projection from the centre of cell " +
                       std::to_string(pole);
    bool rotated = false;
    for (double a : o.rotate4d_deg) rotated = rotated || a != 0;
    if (rotated) {
        desc += ", rotate4d";
        for (size_t i = 0; i < 6; ++i) desc += (i ? "," : " ") + format_shortest(o.rotate4d_deg[i]);
    }
    return desc;
}

}  // namespace

/// Which cells touch: nearest neighbours on S³, and the film between each touching pair.
struct PolytopeCluster::Adjacency {
    std::vector<std::vector<int>> neighbours;  ///< per region, ascending
    std::vector<std::vector<char>> touch;      ///< [a][b]
    std::vector<std::vector<int>> film;        ///< [a][b]: the film between a and b, or −1
};

std::unique_ptr<PolytopeCluster> PolytopeCluster::build(Polytope p, const PolytopeOptions& o) {
    std::unique_ptr<PolytopeCluster> cl(new PolytopeCluster());
    cl->m_polytope = p;
    cl->m_options = o;
    const std::vector<Vec4> c0 = polytope_cell_centres(p);
    const int pole = pole_cell_index(p, o, c0);
    cl->set_regions(rotated_centres(c0, pole, o));
    const Adjacency adjacency = cl->find_films();
    cl->find_junctions_and_borders(adjacency);
    cl->build_film_surfaces();
    cl->place();
    cl->measure_borders();
    cl->m_name = polytope_name(p);
    cl->m_description = polytope_description(p, static_cast<int>(c0.size()) - 1, pole, o);
    return cl;
}

void PolytopeCluster::set_regions(const std::vector<Vec4>& c) {
    const int n = static_cast<int>(c.size());
    // The outer region is the cell that contains the pole N = (0, 0, 0, 1).
    std::vector<int> by_w(n);
    std::iota(by_w.begin(), by_w.end(), 0);
    std::sort(by_w.begin(), by_w.end(), [&](int a, int b) { return c[a].w > c[b].w || (c[a].w == c[b].w && a < b); });
    const int outer = by_w[0];
    if (c[by_w[0]].w - c[by_w[1]].w < kDotTolerance)
        throw Error("rotate4d: the projection pole lies on the film between cells " + std::to_string(by_w[0]) +
                    " and " + std::to_string(by_w[1]) + " (that film would be unbounded); change an angle slightly");

    // Regions: by angular distance from the outer cell's centre, then by cell index.
    std::vector<double> d(n);
    for (int k = 0; k < n; ++k) d[k] = c[k].dot(c[outer]);
    std::vector<int> order(n);
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](int a, int b) { return d[a] > d[b] || (d[a] == d[b] && a < b); });
    std::vector<int> layer(n, 0);
    for (int i = 1; i < n; ++i) layer[order[i]] = layer[order[i - 1]] + (d[order[i - 1]] - d[order[i]] > kDotTolerance);
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return layer[a] < layer[b] || (layer[a] == layer[b] && a < b); });
    m_region_cells = order;
    m_centres.resize(n);
    m_regions.resize(n);
    for (int r = 0; r < n; ++r) {
        const Vec4& x = c[order[r]];
        m_centres[r] = x;
        RegionInfo& info = m_regions[r];
        info.id = r;
        info.bounded = r > 0;
        info.layer = layer[order[r]];
        info.pole_angle_deg = std::atan2(x.xyz().length(), x.w) * 180.0 / std::numbers::pi;
    }
}

PolytopeCluster::Adjacency PolytopeCluster::find_films() {
    const auto& C = m_centres;
    const int n = static_cast<int>(C.size());
    // Adjacent cells: nearest neighbours on S³ (for the regular polytopes these are exactly the
    // Voronoi neighbours; the vertex test of find_junctions_and_borders confirms every face).
    double dmax = -2;
    for (int a = 0; a < n; ++a)
        for (int b = a + 1; b < n; ++b) dmax = std::max(dmax, C[a].dot(C[b]));
    Adjacency adj;
    adj.neighbours.resize(n);
    adj.touch.assign(n, std::vector<char>(n, 0));
    for (int a = 0; a < n; ++a)
        for (int b = 0; b < n; ++b)
            if (a != b && C[a].dot(C[b]) >= dmax - kDotTolerance) {
                adj.touch[a][b] = 1;
                adj.neighbours[a].push_back(b);
            }
    adj.film.assign(n, std::vector<int>(n, -1));
    for (int back = 0; back < n; ++back)
        for (int front = back + 1; front < n; ++front)
            if (adj.touch[back][front]) {
                const int id = static_cast<int>(m_films.size());
                m_films.push_back({id, front, back});
                adj.film[back][front] = adj.film[front][back] = id;
            }
    return adj;
}

void PolytopeCluster::find_junctions_and_borders(const Adjacency& adjacency) {
    const auto& C = m_centres;
    const int n = static_cast<int>(C.size());
    const auto& nbr = adjacency.neighbours;
    const auto& adj = adjacency.touch;
    // Four-fold vertices: 4-cliques whose equidistant point is nearer to them than to any cell.
    std::map<std::array<int, 3>, std::vector<int>> border_junctions;
    for (int a = 0; a < n; ++a)
        for (int b : nbr[a]) {
            if (b <= a) continue;
            for (int cc : nbr[a]) {
                if (cc <= b || !adj[b][cc]) continue;
                for (int dd : nbr[a]) {
                    if (dd <= cc || !adj[b][dd] || !adj[cc][dd]) continue;
                    Vec4 x = cross(C[a] - C[b], C[a] - C[cc], C[a] - C[dd]);
                    if (!(x.length() > 1e-12)) continue;
                    x = x.normalized();
                    if (x.dot(C[a]) < 0) x = -x;
                    const double da = x.dot(C[a]);
                    bool valid = true;
                    for (int m = 0; m < n && valid; ++m)
                        if (m != a && m != b && m != cc && m != dd && x.dot(C[m]) > da + kDotTolerance) valid = false;
                    if (!valid) continue;
                    const int j = static_cast<int>(m_junction4.size());
                    m_junction4.push_back(x);
                    Junction jn;
                    jn.regions = {a, b, cc, dd};
                    std::sort(jn.regions.begin(), jn.regions.end());
                    m_junctions.push_back(jn);
                    const auto& r = m_junctions.back().regions;
                    for (int skip = 0; skip < 4; ++skip) {
                        std::array<int, 3> t{};
                        for (int i = 0, k = 0; i < 4; ++i)
                            if (i != skip) t[k++] = r[i];
                        border_junctions[t].push_back(j);
                    }
                }
            }
        }

    // Plateau borders: the arcs between two vertices along which three cells meet.
    const auto& film_of = adjacency.film;
    for (const auto& [t, js] : border_junctions) {
        PLATEAU_CHECK_MSG(js.size() == 2, "a border of a regular polytope cluster must have two end vertices");
        Border bd;
        bd.regions = t;
        bd.films = {film_of[t[0]][t[1]], film_of[t[0]][t[2]], film_of[t[1]][t[2]]};
        bd.junctions = {js[0], js[1]};
        const int id = static_cast<int>(m_borders.size());
        m_junctions[js[0]].borders.push_back(id);
        m_junctions[js[1]].borders.push_back(id);
        m_borders.push_back(bd);
    }
}

void PolytopeCluster::build_film_surfaces() {
    const auto& C = m_centres;
    // Films: surface, face polygon, constraints (one per edge of the face), exact local box.
    const size_t nf = m_films.size();
    m_local.resize(nf);
    m_polygon.resize(nf);
    std::vector<std::vector<int>> film_borders(nf);
    for (size_t b = 0; b < m_borders.size(); ++b)
        for (int f : m_borders[b].films) film_borders[f].push_back(static_cast<int>(b));
    for (size_t f = 0; f < nf; ++f) {
        const FilmInfo& fi = m_films[f];
        const Vec4 nrm = (C[fi.region_back] - C[fi.region_front]).normalized();
        LocalFilm& lf = m_local[f];
        if (std::abs(nrm.w) < kPlaneTolerance) {
            lf.surface.kind = FilmSurface::Kind::Plane;
            lf.surface.point = {0, 0, 0};
            lf.surface.normal = nrm.xyz().normalized();
        } else {
            lf.surface.kind = FilmSurface::Kind::Sphere;
            lf.surface.centre = -nrm.xyz() / nrm.w;
            lf.surface.radius = 1 / std::abs(nrm.w);
            lf.surface.orientation = nrm.w > 0 ? 1.0 : -1.0;
        }
        // Polygon corners.
        std::vector<int> corners;
        for (size_t j = 0; j < m_junctions.size(); ++j) {
            const auto& r = m_junctions[j].regions;
            if (std::count(r.begin(), r.end(), fi.region_front) && std::count(r.begin(), r.end(), fi.region_back))
                corners.push_back(static_cast<int>(j));
        }
        PLATEAU_CHECK_MSG(corners.size() >= 3, "a polytope face needs three corners");
        Vec4 m;
        for (int j : corners) m = m + m_junction4[j];
        m = m.normalized();
        const Vec4& v0 = m_junction4[corners[0]];
        const Vec4 e1 = (v0 - v0.dot(m) * m - v0.dot(nrm) * nrm).normalized();
        const Vec4 e2 = cross(nrm, m, e1).normalized();
        std::vector<std::pair<double, int>> ang;
        for (int j : corners) ang.push_back({std::atan2(m_junction4[j].dot(e2), m_junction4[j].dot(e1)), j});
        std::sort(ang.begin(), ang.end());
        for (auto& [a, j] : ang) m_polygon[f].push_back(j);
        // One constraint per edge: nearer the front cell than the third cell of that border.
        for (int b : film_borders[f]) {
            int third = -1;
            for (int r : m_borders[b].regions)
                if (r != fi.region_front && r != fi.region_back) third = r;
            const Vec4 w = (C[fi.region_front] - C[third]).normalized();
            lf.constraints.push_back({-w.w, -2.0 * w.xyz(), w.w});  // q/(1+|p|²) = −x·w
        }
    }
    for (size_t f = 0; f < nf; ++f) {
        Box3 box = sphere_extremes_on_film(static_cast<int>(f));
        const auto& poly = m_polygon[f];
        for (size_t k = 0; k < poly.size(); ++k)
            box.extendBy(arc_box(m_junction4[poly[k]], m_junction4[poly[(k + 1) % poly.size()]]));
        m_local[f].bounds = box;
    }
}

void PolytopeCluster::place() {
    Box3 local;
    for (const auto& lf : m_local) local.extendBy(lf.bounds);
    m_placement = resolve_placement(m_options.placement, local);
    finish_analytic(false);
}

void PolytopeCluster::measure() const {
    const double s3 = std::pow(m_placement.scale, 3);
    const size_t n = m_regions.size();
    std::vector<double> v(n, 0.0);
    // The films' integrals in parallel (the 120cell's 720 take 50 ms on one core), summed into
    // the regions in film order. Not while building: a render needs neither areas nor volumes.
    std::vector<FluxAndArea> fa(m_films.size());
    tbb::parallel_for(size_t(0), m_films.size(), [&](size_t f) { fa[f] = local_flux_and_area(int(f), 0, 16); });
    for (size_t f = 0; f < m_films.size(); ++f) {
        const double flux = fa[f].flux;
        m_films[f].area = fa[f].area * std::pow(m_placement.scale, 2);
        v[m_films[f].region_front] += flux / 3;
        v[m_films[f].region_back] -= flux / 3;
    }
    for (size_t r = 1; r < n; ++r) m_regions[r].volume = v[r] * s3;
}

void PolytopeCluster::measure_borders() {
    // Border angles (three points along each border) and lengths; junction positions.
    std::vector<double> gx, gw;
    detail::gauss_legendre_01(24, gx, gw);
    for (size_t b = 0; b < m_borders.size(); ++b) {
        Border& bd = m_borders[b];
        for (double s : {0.25, 0.5, 0.75}) {
            Vec4 x, dx;
            arc_point(static_cast<int>(b), s, x, dx);
            bd.sector_angles_deg.push_back(
                local_sector_angles(bd.films, bd.regions, stereographic(x), stereographic_derivative(x, dx)));
        }
        double len = 0;
        for (size_t i = 0; i < gx.size(); ++i) {
            Vec4 x, dx;
            arc_point(static_cast<int>(b), gx[i], x, dx);
            len += gw[i] * stereographic_derivative(x, dx).length();
        }
        bd.length = len * m_placement.scale;
    }
    for (size_t j = 0; j < m_junctions.size(); ++j)
        m_junctions[j].position = m_placement.to_world(stereographic(m_junction4[j]));
}

void PolytopeCluster::arc_point(int border, double s, Vec4& x, Vec4& dx) const {
    const Border& bd = m_borders[border];
    const Arc arc = make_arc(m_junction4[bd.junctions[0]], m_junction4[bd.junctions[1]]);
    const double th = s * arc.end;
    x = std::cos(th) * arc.a + std::sin(th) * arc.b;
    dx = arc.end * (-std::sin(th) * arc.a + std::cos(th) * arc.b);
}

double PolytopeCluster::local_flux(int film, int levels, int order, bool area) const {
    const FluxAndArea fa = local_flux_and_area(film, levels, order);
    return area ? fa.area : fa.flux;
}

PolytopeCluster::FluxAndArea PolytopeCluster::local_flux_and_area(int film, int levels, int order) const {
    std::vector<double> gx, gw;
    detail::gauss_legendre_01(order, gx, gw);
    const FilmSurface& surf = m_local[film].surface;
    const auto& poly = m_polygon[film];
    Vec4 m;
    for (int j : poly) m = m + m_junction4[j];
    m = m.normalized();
    struct Tri {
        Vec4 y0, y1, y2;
    };
    std::vector<Tri> tris;
    for (size_t k = 0; k < poly.size(); ++k)
        tris.push_back({m, m_junction4[poly[k]], m_junction4[poly[(k + 1) % poly.size()]]});
    for (int l = 0; l < levels; ++l) {
        std::vector<Tri> next;
        for (const Tri& t : tris) {
            const Vec4 m01 = 0.5 * (t.y0 + t.y1), m12 = 0.5 * (t.y1 + t.y2), m20 = 0.5 * (t.y2 + t.y0);
            next.push_back({t.y0, m01, m20});
            next.push_back({m01, t.y1, m12});
            next.push_back({m20, m12, t.y2});
            next.push_back({m01, m12, m20});
        }
        tris.swap(next);
    }
    FluxAndArea sum;
    for (const Tri& t : tris) {
        const Vec4 e1 = t.y1 - t.y0, e2 = t.y2 - t.y0;
        for (int a = 0; a < order; ++a)
            for (int b = 0; b < order; ++b) {
                // Collapsed (Duffy) coordinates: u = ξ(1 − η), v = ξη, du dv = ξ dξ dη.
                const double xi = gx[a], eta = gx[b];
                const Vec4 y = t.y0 + (xi * (1 - eta)) * e1 + (xi * eta) * e2;
                const double L = y.length();
                const Vec4 X = (1 / L) * y;
                const Vec4 Xu = (1 / L) * (e1 - X.dot(e1) * X), Xv = (1 / L) * (e2 - X.dot(e2) * X);
                const Vec3 P = stereographic(X);
                const Vec3 dA = stereographic_derivative(X, Xu).cross(stereographic_derivative(X, Xv));
                const double w = gw[a] * gw[b] * xi, da = dA.length();
                sum.flux += w * P.dot(surf.normal_at(P).normalized()) * da;
                sum.area += w * 1.0 * da;
            }
    }
    return sum;
}

double PolytopeCluster::local_volume(int region, int levels, int order) const {
    double v = 0;
    for (size_t f = 0; f < m_films.size(); ++f) {
        if (m_films[f].region_front == region) v += local_flux(static_cast<int>(f), levels, order);
        if (m_films[f].region_back == region) v -= local_flux(static_cast<int>(f), levels, order);
    }
    return v / 3;
}

TriangleMesh PolytopeCluster::tessellate(int N) const {
    if (N < 1) throw Error("resolution: must be at least 1 (got " + std::to_string(N) + ")");
    TriangleMesh mesh;
    const double inv = 1.0 / N;
    for (size_t f = 0; f < m_films.size(); ++f) {
        const auto& poly = m_polygon[f];
        const int K = static_cast<int>(poly.size());
        Vec4 m;
        for (int j : poly) m = m + m_junction4[j];
        m = m.normalized();
        const FilmSurface& ws = film_surface(static_cast<int>(f));
        std::map<std::array<int, 5>, int> index;
        auto add = [&](const std::array<int, 5>& key, auto&& make_point) {
            auto it = index.find(key);
            if (it != index.end()) return it->second;
            const Vec4 x = make_point();
            const Vec3 p = m_placement.to_world(stereographic(x));
            const int id = static_cast<int>(mesh.positions.size());
            mesh.positions.push_back(p);
            mesh.normals.push_back(ws.normal_at(p).normalized());
            mesh.vertex_film.push_back(static_cast<int>(f));
            index.emplace(key, id);
            return id;
        };
        auto point = [&](int k, int i, int j) {
            const int J0 = poly[k], J1 = poly[(k + 1) % K];
            const Vec4 &v0 = m_junction4[J0], &v1 = m_junction4[J1];
            if (i == 0 && j == 0) return add({0, 0, 0, 0, 0}, [&] { return m; });
            if (i + j == N) {
                if (j == 0) return add({2, J0, 0, 0, 0}, [&] { return v0; });
                if (i == 0) return add({2, J1, 0, 0, 0}, [&] { return v1; });
                // Shared with the neighbouring film: computed from the lower-numbered corner so
                // that both films get bit-identical points.
                const int lo = std::min(J0, J1), hi = std::max(J0, J1), q = lo == J0 ? j : i;
                return add({3, lo, hi, q, 0}, [&] {
                    const Vec4 &L = m_junction4[lo], &H = m_junction4[hi];
                    return (L + (q * inv) * (H - L)).normalized();
                });
            }
            if (j == 0) return add({1, k, i, 0, 0}, [&] { return (m + (i * inv) * (v0 - m)).normalized(); });
            if (i == 0) return add({1, (k + 1) % K, j, 0, 0}, [&] { return (m + (j * inv) * (v1 - m)).normalized(); });
            return add({4, k, i, j, 0},
                       [&] { return (((N - i - j) * inv) * m + (i * inv) * v0 + (j * inv) * v1).normalized(); });
        };
        for (int k = 0; k < K; ++k) {
            const size_t first = mesh.triangles.size();
            for (int i = 0; i < N; ++i)
                for (int j = 0; i + j < N; ++j) {
                    mesh.triangles.push_back({point(k, i, j), point(k, i + 1, j), point(k, i, j + 1)});
                    if (i + j <= N - 2)
                        mesh.triangles.push_back({point(k, i + 1, j), point(k, i + 1, j + 1), point(k, i, j + 1)});
                }
            // Winding: the projection keeps or reverses orientation for the whole fan triangle;
            // read it off the small triangle at the face centre.
            const auto& t0 = mesh.triangles[first];
            const Vec3 &p0 = mesh.positions[t0[0]], &p1 = mesh.positions[t0[1]], &p2 = mesh.positions[t0[2]];
            if ((p1 - p0).cross(p2 - p0).dot(mesh.normals[t0[0]]) < 0)
                for (size_t t = first; t < mesh.triangles.size(); ++t)
                    std::swap(mesh.triangles[t][1], mesh.triangles[t][2]);
        }
        const size_t added = mesh.triangles.size() - mesh.triangle_film.size();
        mesh.triangle_film.insert(mesh.triangle_film.end(), added, static_cast<int>(f));
        mesh.triangle_front.insert(mesh.triangle_front.end(), added, m_films[f].region_front);
        mesh.triangle_back.insert(mesh.triangle_back.end(), added, m_films[f].region_back);
    }
    return mesh;
}

}  // namespace plateau::geometry
