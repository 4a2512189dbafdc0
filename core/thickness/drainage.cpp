// Plateau thickness — the drainage solver (the equation, the scheme and its step rule are in
// drainage.h and docs/design.md §5.1).
#include "thickness/drainage.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <mutex>

#include "common/error.h"
#include "common/parse.h"
#include "geometry/bvh.h"
#include "geometry/cluster.h"
#include "render/vertex_colours.h"

namespace plateau::thickness {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr long kMaxSteps = 100'000'000;
/// Cells whose geometric step limit is below this fraction of their film's median are merged, up
/// to a box diagonal of kMergeReach times the side of the film's median dual cell.
constexpr double kMergeBelow = 0.5, kMergeReach = 3;

/// One film: its finite-volume cells (median-dual cells of its vertices, the thinnest merged
/// with neighbours), their fluxes and border sinks, in SI units.
struct Film {
    std::vector<int> global;             ///< local vertex → one of its mesh vertices
    std::vector<int> cell;               ///< local vertex → its cell
    std::vector<double> vertex_area_m2;  ///< per local vertex: its dual cell
    std::vector<double> area_m2;         ///< per cell
    std::vector<double> border_m;        ///< per cell: ∫ max(0, ĝ_t·n) over its border faces
    std::vector<double> outflow_m;       ///< per cell: border_m + Σ |w| over faces it is upwind of
    /// A face between two cells, oriented along the flow: gravity carries liquid from `donor` to
    /// `receiver` (the sign of ∫ ĝ_t·n is fixed by the geometry).
    struct Edge {
        int donor = 0, receiver = 0;
        double w = 0;  ///< ∫ ĝ_t·n over the dual faces between them, n from donor to receiver (metres, ≥ 0)
        Vec3 e;        ///< centroid of receiver − centroid of donor; coarse: face midpoint − donor centroid (m)
        bool coarse = false;  ///< a face of a merged cell
    };
    std::vector<Edge> edges;
    /// Per non-degenerate triangle: local vertices, area and the gradients of its three linear
    /// basis functions (for the cell gradients of the second-order reconstruction).
    struct Tri {
        std::array<int, 3> v;
        double area;
        std::array<Vec3, 3> grad;
    };
    std::vector<Tri> tris;
    std::vector<int> triangles;  ///< indices into the mesh's triangles (the lookup's)
    geometry::detail::Bvh bvh;   ///< over `triangles`, world units
};

/// Per-stage work arrays.
struct Scratch {
    std::vector<double> flux, out, ratio, net, h1, h2;
    std::vector<Vec3> grad;
};

/// Where a film's step sequence has got to.
struct Cursor {
    double t = 0;
    std::vector<double> h;  ///< metres, per local vertex
    long steps = 0;
    double drained = 0, evaporated = 0, dripped = 0;
};

/// The closest point to p on triangle abc, as barycentric weights (Ericson, "Real-Time
/// Collision Detection", 2005, §5.1.5).
Vec3 closest_barycentric(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
    const Vec3 ab = b - a, ac = c - a, ap = p - a;
    const double d1 = ab.dot(ap), d2 = ac.dot(ap);
    if (d1 <= 0 && d2 <= 0) return {1, 0, 0};
    const Vec3 bp = p - b;
    const double d3 = ab.dot(bp), d4 = ac.dot(bp);
    if (d3 >= 0 && d4 <= d3) return {0, 1, 0};
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) {
        const double v = d1 / (d1 - d3);
        return {1 - v, v, 0};
    }
    const Vec3 cp = p - c;
    const double d5 = ab.dot(cp), d6 = ac.dot(cp);
    if (d6 >= 0 && d5 <= d6) return {0, 0, 1};
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) {
        const double w = d2 / (d2 - d6);
        return {1 - w, 0, w};
    }
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
        const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        return {0, 1 - w, w};
    }
    const double denom = 1 / (va + vb + vc);
    const double v = vb * denom, w = vc * denom;
    return {1 - v - w, v, w};
}

}  // namespace

struct DrainageField::Impl {
    geometry::TriangleMesh mesh;
    ThicknessParams params;
    std::vector<Film> films;
    std::vector<int> local;                    ///< mesh vertex → local vertex of its film (−1: unused)
    std::vector<int> film_of;                  ///< mesh vertex → its film (−1: unused)
    std::vector<std::vector<double>> initial;  ///< per film, metres
    double initial_volume = 0;
    // Flux F(h) = K (h³ + 6 b h²) in m²/s, K = ρ g / (12 μ); f = F − F(floor).
    double K = 0, b = 0, floor = 0, F_floor = 0, evaporation = 0, drip = 0;

    mutable std::mutex mutex;
    mutable std::vector<Cursor> cursors;

    double F(double h) const { return K * h * h * (h + 6 * b); }
    double f(double h) const { return F(h) - F_floor; }
    double f_prime(double h) const { return K * h * (3 * h + 12 * b); }

    void build_film(int id, const std::vector<int>& tris, const Vec3& g_dir, double unit_m);
    /// The step rule's limit for the film at h.
    double limit(const Film& film, const std::vector<double>& h) const;
    /// One forward-Euler stage of the scheme: h → out over dt; adds what the borders take.
    void stage(const Film& film, const std::vector<double>& h, std::vector<double>& out, Scratch& w, double dt,
               double& drained) const;
    /// One time step (Euler for order 1, SSP Runge–Kutta 2 for order 2, then evaporation).
    void step(const Film& film, std::vector<double>& h, Scratch& w, double dt, Cursor& totals) const;
    void advance(int id, Cursor& c, double t, Scratch& scratch) const;
    /// Throws when the step rule forbids a step of dt from c.
    void check_step(int id, const Cursor& c, double dt) const;
};

namespace {

/// Cells from the vertices' dual cells. A cell far thinner across the flow than its film's
/// typical cell (the slivers at the poles of a ring tessellation, the centre of a fan) would set
/// the step of the whole film: a cell whose geometric step limit A / Σ_out w is below half the
/// film's median is merged with the neighbour it exchanges most with, as long as the merged cell
/// stays about the size of a typical one (agglomeration, as agglomerated finite-volume methods
/// coarsen a mesh). Cells on the border are kept: the border's outflow is read off them. A merged
/// cell is one finite volume; fluxes between cells are the sums over the dual faces between them,
/// so conservation and the step rule hold as before. Deterministic: vertices are visited in order
/// of their limit, ties by index.
void agglomerate(Film& film, const std::vector<double>& area, const std::vector<double>& border,
                 const std::map<std::pair<int, int>, std::pair<double, int>>& edges, const std::vector<Vec3>& where) {
    const size_t n = area.size();
    std::vector<std::vector<std::pair<int, double>>> adj(n);  // neighbour, w towards it
    for (const auto& [key, value] : edges) {
        adj[size_t(key.first)].push_back({key.second, value.first});
        adj[size_t(key.second)].push_back({key.first, -value.first});
    }
    // Cells at the film's edge stay as they are: the border's outflow is read off them.
    std::vector<char> on_border(n, 0);
    for (const auto& [key, value] : edges)
        if (value.second == 1) on_border[size_t(key.first)] = on_border[size_t(key.second)] = 1;
    std::vector<double> limit(n, kInf);
    for (size_t i = 0; i < n; ++i) {
        double out = border[i];
        for (const auto& [j, w] : adj[i]) out += std::max(0.0, w);
        if (out > 0 && area[i] > 0) limit[i] = area[i] / out;
    }
    std::vector<double> finite;
    for (double l : limit)
        if (std::isfinite(l)) finite.push_back(l);
    std::vector<int> root(n);
    for (size_t i = 0; i < n; ++i) root[i] = int(i);
    std::vector<std::vector<int>> members(n);
    std::vector<geometry::Box3> box(n);
    for (size_t i = 0; i < n; ++i) {
        members[i] = {int(i)};
        box[i].extendBy(where[i]);
    }
    if (!finite.empty()) {
        std::nth_element(finite.begin(), finite.begin() + long(finite.size() / 2), finite.end());
        const double threshold = kMergeBelow * finite[finite.size() / 2];
        // A merged cell stays about as large as a typical one (its box diagonal within three times
        // the side of the median dual cell), so merging widens slivers but does not coarsen the film.
        std::vector<double> areas(area);
        std::nth_element(areas.begin(), areas.begin() + long(n / 2), areas.end());
        const double reach = kMergeReach * std::sqrt(areas[n / 2]);
        std::vector<int> order(n);
        for (size_t i = 0; i < n; ++i) order[i] = int(i);
        std::sort(order.begin(), order.end(), [&](int a, int b) {
            return limit[size_t(a)] < limit[size_t(b)] || (limit[size_t(a)] == limit[size_t(b)] && a < b);
        });
        std::map<int, std::pair<double, double>> around;  // neighbouring cell → (Σ outflowing w, Σ |w|)
        for (int v : order) {
            if (!(limit[size_t(v)] < threshold)) break;
            if (on_border[size_t(v)]) continue;
            while (true) {
                const int c = root[size_t(v)];
                const auto& mem = members[size_t(c)];
                around.clear();
                double a = 0, out = 0;
                for (int u : mem) {
                    a += area[size_t(u)];
                    out += border[size_t(u)];
                    for (const auto& [j, w] : adj[size_t(u)]) {
                        const int d = root[size_t(j)];
                        if (d == c) continue;
                        auto& x = around[d];  // (outflow, exchange) with cell d
                        x.first += std::max(0.0, w);
                        x.second += std::abs(w);
                    }
                }
                int best = -1;
                double strength = 0;
                for (const auto& [d, x] : around) {
                    out += x.first;
                    if (on_border[size_t(d)] || !(x.second > strength)) continue;
                    geometry::Box3 both = box[size_t(c)];
                    both.extendBy(box[size_t(d)]);
                    if (both.size().length() > reach) continue;
                    best = d, strength = x.second;
                }
                if (best < 0 || !(a < threshold * out)) break;
                const int keep = std::min(c, best), gone = std::max(c, best);
                box[size_t(keep)].extendBy(box[size_t(gone)]);
                for (int u : members[size_t(gone)]) root[size_t(u)] = keep;
                members[size_t(keep)].insert(members[size_t(keep)].end(), members[size_t(gone)].begin(),
                                             members[size_t(gone)].end());
                members[size_t(gone)].clear();
            }
        }
    }
    // Cells numbered by their first vertex.
    film.cell.assign(n, -1);
    std::vector<int> cell_of_root(n, -1);
    int cells = 0;
    for (size_t i = 0; i < n; ++i) {
        int& c = cell_of_root[size_t(root[i])];
        if (c < 0) c = cells++;
        film.cell[i] = c;
    }
    film.area_m2.assign(size_t(cells), 0);
    film.border_m.assign(size_t(cells), 0);
    std::vector<Vec3> centroid(size_t(cells), Vec3(0, 0, 0));
    for (size_t i = 0; i < n; ++i) {
        const auto c = size_t(film.cell[i]);
        film.area_m2[c] += area[i];
        film.border_m[c] += border[i];
        centroid[c] += area[i] * where[i];
    }
    for (size_t c = 0; c < size_t(cells); ++c)
        centroid[c] = film.area_m2[c] > 0 ? centroid[c] / film.area_m2[c] : Vec3(0, 0, 0);
    for (size_t i = 0; i < n; ++i)
        if (!(film.area_m2[size_t(film.cell[i])] > 0)) centroid[size_t(film.cell[i])] = where[i];
    // Faces between cells: the dual faces of the mesh edges between them. Between two vertex
    // cells a face is that edge's (e = the centroid difference); a merged cell keeps one face per
    // mesh edge, so that liquid passing it enters upstream and leaves downstream each with its
    // own upwind value, with e from the donor's centroid to the edge's midpoint.
    std::vector<int> size(size_t(cells), 0);
    for (size_t i = 0; i < n; ++i) ++size[size_t(film.cell[i])];
    film.outflow_m = film.border_m;
    for (const auto& [key, value] : edges) {
        int a = key.first, b = key.second;
        double w = value.first;
        if (w == 0) continue;
        if (w < 0) std::swap(a, b), w = -w;
        const int ca = film.cell[size_t(a)], cb = film.cell[size_t(b)];
        if (ca == cb) continue;
        const bool coarse = size[size_t(ca)] > 1 || size[size_t(cb)] > 1;
        const Vec3 e = coarse ? 0.5 * (where[size_t(a)] + where[size_t(b)]) - centroid[size_t(ca)]
                              : centroid[size_t(cb)] - centroid[size_t(ca)];
        film.edges.push_back({ca, cb, w, e, coarse});
        film.outflow_m[size_t(ca)] += w;
    }
}

}  // namespace

void DrainageField::Impl::build_film(int id, const std::vector<int>& tris, const Vec3& g_dir, double unit_m) {
    Film& film = films[size_t(id)];
    film.triangles = tris;
    // Merge the film's vertices at bit-identical positions.
    std::map<std::array<double, 3>, int> by_position;
    for (int t : tris)
        for (int v : mesh.triangles[size_t(t)]) {
            const Vec3& p = mesh.positions[size_t(v)];
            const auto [it, fresh] = by_position.emplace(std::array<double, 3>{p.x, p.y, p.z}, int(film.global.size()));
            if (fresh) film.global.push_back(v);
            local[size_t(v)] = it->second;
            film_of[size_t(v)] = id;
        }
    const size_t n = film.global.size();
    std::vector<double> area(n, 0), border(n, 0);
    std::map<std::pair<int, int>, std::pair<double, int>> edges;  // (a < b) → (w from a to b, triangles)
    std::vector<Vec3> where(n);                                   // local vertex positions, metres
    for (size_t i = 0; i < n; ++i) where[i] = mesh.positions[size_t(film.global[i])] * unit_m;
    struct Half {
        int a, b;
        Vec3 nrm;  ///< outward unit normal in the triangle's plane
        Vec3 gt;
        double len;
    };
    std::vector<Half> halves;
    std::vector<geometry::Box3> boxes;
    for (int t : tris) {
        const auto& tri = mesh.triangles[size_t(t)];
        const int v[3] = {local[size_t(tri[0])], local[size_t(tri[1])], local[size_t(tri[2])]};
        const Vec3 p[3] = {mesh.positions[size_t(tri[0])] * unit_m, mesh.positions[size_t(tri[1])] * unit_m,
                           mesh.positions[size_t(tri[2])] * unit_m};
        geometry::Box3 box;
        for (int k = 0; k < 3; ++k) box.extendBy(mesh.positions[size_t(tri[size_t(k)])]);
        boxes.push_back(box);
        const Vec3 cr = (p[1] - p[0]).cross(p[2] - p[0]);
        const double tri_area = 0.5 * cr.length();
        if (!(tri_area > 0) || v[0] == v[1] || v[1] == v[2] || v[0] == v[2]) continue;  // degenerate: carries nothing
        const Vec3 nt = cr / (2 * tri_area);
        const Vec3 gt = g_dir - g_dir.dot(nt) * nt;  // tangential gravity, per unit g
        Film::Tri tr{{v[0], v[1], v[2]}, tri_area, {}};
        // ∇φ_k = n × (edge opposite k, counter-clockwise about n) / (2A).
        for (int k = 0; k < 3; ++k) tr.grad[size_t(k)] = nt.cross(p[(k + 2) % 3] - p[(k + 1) % 3]) / (2 * tri_area);
        film.tris.push_back(tr);
        const Vec3 centroid = (p[0] + p[1] + p[2]) / 3;
        for (int k = 0; k < 3; ++k) {
            area[size_t(v[k])] += tri_area / 3;
            const int i = k, j = (k + 1) % 3, o = (k + 2) % 3;
            const Vec3 mid = 0.5 * (p[i] + p[j]);
            // The dual face from the edge midpoint to the centroid, its normal pointing i → j; the
            // cross product with the unit normal keeps its length.
            Vec3 nu = (centroid - mid).cross(nt);
            if (nu.dot(p[j] - p[i]) < 0) nu = -nu;
            const double w = gt.dot(nu);
            const int a = std::min(v[i], v[j]), bb = std::max(v[i], v[j]);
            auto& e = edges[{a, bb}];
            e.first += a == v[i] ? w : -w;
            e.second += 1;
            Vec3 out = (p[j] - p[i]).cross(nt).normalized();
            if (out.dot(p[o] - mid) > 0) out = -out;
            halves.push_back({a, bb, out, gt, (p[j] - p[i]).length()});
        }
    }
    // Border faces: the two halves of every edge that only one of the film's triangles uses.
    for (const Half& hf : halves) {
        if (edges[{hf.a, hf.b}].second != 1) continue;
        const double s = std::max(0.0, hf.gt.dot(hf.nrm)) * 0.5 * hf.len;
        border[size_t(hf.a)] += s;
        border[size_t(hf.b)] += s;
    }
    film.vertex_area_m2 = area;
    agglomerate(film, area, border, edges, where);
    film.bvh.build(boxes);
}

double DrainageField::Impl::limit(const Film& film, const std::vector<double>& h) const {
    // Order 2: the limited reconstruction moves a face value up to half-way to the downwind cell,
    // and MUSCL with the minmod limiter is TVD for half the first-order limit (Sweby, SIAM J.
    // Numer. Anal. 21, 1984); SSP Runge–Kutta 2 keeps the forward-Euler limit (Gottlieb & Shu,
    // Math. Comp. 67, 1998).
    const double factor = params.drainage.order == 2 ? 0.5 : 1.0;
    double dt = kInf;
    for (size_t i = 0; i < h.size(); ++i) {
        const double rate = f_prime(h[i]) * film.outflow_m[i];
        if (rate > 0) dt = std::min(dt, film.area_m2[i] / rate);
    }
    return factor * dt;
}

namespace {

inline double minmod(double a, double b) {
    if (a * b <= 0) return 0;
    return a > 0 ? std::min(a, b) : std::max(a, b);
}

}  // namespace

void DrainageField::Impl::stage(const Film& film, const std::vector<double>& h, std::vector<double>& out, Scratch& w,
                                double dt, double& drained) const {
    const size_t n = h.size();
    const bool second = params.drainage.order == 2;
    if (second) {
        // Cell gradients: the area-weighted mean of the linear interpolant's gradient over the
        // cell's share of its triangles (Green–Gauss on the dual cell, a third of each area).
        w.grad.assign(n, Vec3(0, 0, 0));
        for (const Film::Tri& t : film.tris) {
            const size_t c0 = size_t(film.cell[size_t(t.v[0])]), c1 = size_t(film.cell[size_t(t.v[1])]),
                         c2 = size_t(film.cell[size_t(t.v[2])]);
            const Vec3 g = h[c0] * t.grad[0] + h[c1] * t.grad[1] + h[c2] * t.grad[2];
            w.grad[c0] += (t.area / 3) * g;
            w.grad[c1] += (t.area / 3) * g;
            w.grad[c2] += (t.area / 3) * g;
        }
        for (size_t i = 0; i < n; ++i)
            if (film.area_m2[i] > 0) w.grad[i] /= film.area_m2[i];
    }
    // Upwind face fluxes (from the donor cell), with the donor's value (order 1) or the limited
    // edge reconstruction h_i + ½ minmod(2 ∇h_i·e − Δ, Δ), Δ = h_j − h_i (order 2), which stays
    // between h_i and h_j.
    w.flux.resize(film.edges.size());
    w.out.assign(n, 0);
    for (size_t k = 0; k < film.edges.size(); ++k) {
        const auto& ed = film.edges[k];
        const auto i = size_t(ed.donor), j = size_t(ed.receiver);
        double face = h[i];
        if (second && ed.coarse) {
            // Linear extrapolation from the merged cell's centroid to the face, clamped between
            // the two cells' values.
            face = std::clamp(h[i] + w.grad[i].dot(ed.e), std::min(h[i], h[j]), std::max(h[i], h[j]));
        } else if (second) {
            const double delta = h[j] - h[i];
            face = h[i] + 0.5 * minmod(2 * w.grad[i].dot(ed.e) - delta, delta);
        }
        w.flux[k] = ed.w * f(face);
        w.out[i] += w.flux[k];
    }
    for (size_t i = 0; i < n; ++i) w.out[i] += film.border_m[i] * f(h[i]);
    // Donor limiter (the positivity step of Zalesak's flux-corrected transport, J. Comput. Phys.
    // 31, 1979): a cell never gives more than it has above the floor. Inactive for order 1 under
    // the step rule (drainage.h); for order 2 it bounds the reconstructed fluxes. Conservative:
    // each face's flux is scaled once, for both its cells.
    w.ratio.assign(n, 1);
    for (size_t i = 0; i < n; ++i) {
        const double have = (h[i] - floor) * film.area_m2[i], give = dt * w.out[i];
        if (give > have) w.ratio[i] = give > 0 ? std::max(0.0, have) / give : 0;
    }
    // Net outflow per cell, faces in a fixed order.
    std::vector<double>& net = w.net;
    net.assign(n, 0);
    for (size_t k = 0; k < film.edges.size(); ++k) {
        const auto& ed = film.edges[k];
        const double q = w.ratio[size_t(ed.donor)] * w.flux[k];
        net[size_t(ed.donor)] += q;
        net[size_t(ed.receiver)] -= q;
    }
    out.resize(n);
    for (size_t i = 0; i < n; ++i) {
        if (!(film.area_m2[i] > 0)) {
            out[i] = h[i];
            continue;
        }
        const double sink = w.ratio[i] * film.border_m[i] * f(h[i]);
        // The limiter keeps the new value ≥ floor in exact arithmetic; the max() only absorbs
        // the rounding of a cell emptied to the floor.
        out[i] = std::max(floor, h[i] - dt * (net[i] + sink) / film.area_m2[i]);
        drained += dt * sink;
    }
}

void DrainageField::Impl::step(const Film& film, std::vector<double>& h, Scratch& w, double dt, Cursor& totals) const {
    if (params.drainage.order == 1) {
        stage(film, h, w.h1, w, dt, totals.drained);
        h.swap(w.h1);
    } else {
        // SSP Runge–Kutta 2 (Heun): h¹ = L(h), h² = L(h¹), h ← (h + h²)/2 — a convex combination
        // of forward-Euler stages, so the floor and the volume balance carry over.
        double d1 = 0, d2 = 0;
        stage(film, h, w.h1, w, dt, d1);
        stage(film, w.h1, w.h2, w, dt, d2);
        for (size_t i = 0; i < h.size(); ++i) h[i] = std::max(floor, 0.5 * (h[i] + w.h2[i]));
        totals.drained += 0.5 * (d1 + d2);
    }
    const double thin = evaporation * dt;
    for (size_t i = 0; i < h.size(); ++i) {
        if (thin > 0) {
            const double after = std::max(floor, h[i] - thin);
            totals.evaporated += (h[i] - after) * film.area_m2[i];
            h[i] = after;
        }
        if (h[i] > drip) {
            totals.dripped += (h[i] - drip) * film.area_m2[i];
            h[i] = drip;
        }
    }
}

void DrainageField::Impl::check_step(int id, const Cursor& c, double dt) const {
    const double lim = limit(films[size_t(id)], c.h);
    if (dt > lim)
        throw Error("film.thickness: step_s=" + format_shortest(params.drainage.step_s) + ": a step of " +
                    format_shortest(dt) + " s exceeds the step rule's limit of " + format_shortest(lim) +
                    " s on film " + std::to_string(id) + " at t = " + format_shortest(c.t) +
                    " s (dt <= A_i / (f'(h_i) x outflow of cell i)); use a smaller step_s, or 0 for automatic "
                    "steps (cfl x the limit)");
}

void DrainageField::Impl::advance(int id, Cursor& c, double t, Scratch& scratch) const {
    const Film& film = films[size_t(id)];
    const double fixed = params.drainage.step_s;
    while (c.t < t) {
        const double lim = limit(film, c.h);
        const double dt = fixed > 0 ? fixed : params.drainage.cfl * lim;
        if (!(c.t + dt <= t)) break;  // the next full step passes t (or nothing flows: dt = ∞)
        if (fixed > 0) check_step(id, c, dt);
        step(film, c.h, scratch, dt, c);
        c.t += dt;
        if (++c.steps > kMaxSteps)
            throw Error("film.thickness: reaching time_s=" + format_shortest(t) +
                        " takes more than 1e8 steps on film " + std::to_string(id) +
                        " (at t = " + format_shortest(c.t) + " s the step rule allows " + format_shortest(lim) +
                        " s); use a shorter time, a coarser mesh_resolution or a thinner film");
    }
}

DrainageField::DrainageField(geometry::TriangleMesh mesh, const ThicknessParams& params, std::vector<double> initial_nm)
    : m(std::make_unique<Impl>()) {
    ThicknessField validate(params);  // validates every key
    m->mesh = std::move(mesh);
    m->params = params;
    m->params.up = params.up.normalized();
    const geometry::TriangleMesh& me = m->mesh;
    PLATEAU_CHECK(initial_nm.size() == me.positions.size());
    PLATEAU_CHECK(me.triangle_film.size() == me.triangles.size());
    const DrainageParams& d = params.drainage;
    m->K = d.density_kg_m3 * d.gravity_m_s2 / (12 * d.viscosity_mPa_s * 1e-3);
    m->b = d.slip_nm * 1e-9;
    m->floor = d.floor_nm * 1e-9;
    m->F_floor = m->F(m->floor);
    m->evaporation = d.evaporation_nm_s * 1e-9;
    m->drip = d.drip_nm > 0 ? d.drip_nm * 1e-9 : kInf;

    int nf = 0;
    for (int f : me.triangle_film) nf = std::max(nf, f + 1);
    std::vector<std::vector<int>> tris(static_cast<size_t>(nf));
    for (size_t t = 0; t < me.triangles.size(); ++t) {
        for (int v : me.triangles[t]) PLATEAU_CHECK(v >= 0 && size_t(v) < me.positions.size());
        tris[size_t(me.triangle_film[t])].push_back(int(t));
    }
    m->films.resize(size_t(nf));
    m->local.assign(me.positions.size(), -1);
    m->film_of.assign(me.positions.size(), -1);
    const Vec3 g_dir = -m->params.up;
    for (int f = 0; f < nf; ++f) m->build_film(f, tris[size_t(f)], g_dir, d.unit_m);
    // The initial state per cell: the area-weighted mean of its vertices' values (the volume is kept).
    m->initial.resize(size_t(nf));
    for (int f = 0; f < nf; ++f) {
        const Film& film = m->films[size_t(f)];
        auto& h = m->initial[size_t(f)];
        h.assign(film.area_m2.size(), 0);
        std::vector<double> weight(h.size(), 0);
        for (size_t i = 0; i < film.global.size(); ++i) {
            const double v = initial_nm[size_t(film.global[i])];
            if (!std::isfinite(v)) throw Error("film.thickness: the initial thickness is not finite");
            const auto c = size_t(film.cell[i]);
            const double a = film.vertex_area_m2[i] > 0 ? film.vertex_area_m2[i] : 1e-300;
            h[c] += a * std::max(m->floor, v * 1e-9);
            weight[c] += a;
        }
        for (size_t c = 0; c < h.size(); ++c) {
            h[c] = weight[c] > 0 ? h[c] / weight[c] : m->floor;
            m->initial_volume += h[c] * film.area_m2[c];
        }
    }
    m->cursors.resize(size_t(nf));
    for (int f = 0; f < nf; ++f) m->cursors[size_t(f)].h = m->initial[size_t(f)];
}

DrainageField::~DrainageField() = default;

const geometry::TriangleMesh& DrainageField::mesh() const { return m->mesh; }
const ThicknessParams& DrainageField::params() const { return m->params; }
int DrainageField::film_count() const { return int(m->films.size()); }
size_t DrainageField::cell_count() const {
    size_t n = 0;
    for (const Film& f : m->films) n += f.area_m2.size();
    return n;
}
double DrainageField::initial_volume_m3() const { return m->initial_volume; }

std::shared_ptr<const DrainageState> DrainageField::solve(double t_s) const {
    if (!(t_s >= 0) || !std::isfinite(t_s))
        throw Error("film.thickness: time_s=" + format_shortest(t_s) + ": must be a finite time >= 0");
    const std::lock_guard<std::mutex> lock(m->mutex);
    const int nf = film_count();
    auto out = std::make_shared<DrainageState>();
    out->time_s = t_s;
    out->thickness_nm.assign(m->mesh.positions.size(), 0);
    std::vector<Cursor> at(static_cast<size_t>(nf));
    // Films are independent: solve them in parallel, each in its own fixed order (isolated, so
    // that this thread, holding the lock, never picks up an outer task that might call solve).
    tbb::this_task_arena::isolate([&] {
        tbb::parallel_for(tbb::blocked_range<int>(0, nf, 1), [&](const tbb::blocked_range<int>& r) {
            Scratch scratch;
            for (int f = r.begin(); f < r.end(); ++f) {
                Cursor& c = m->cursors[size_t(f)];
                if (c.t > t_s) c = Cursor{0, m->initial[size_t(f)], 0, 0, 0, 0};  // the sequence restarts
                m->advance(f, c, t_s, scratch);
                Cursor& a = at[size_t(f)];
                a = c;
                if (a.t < t_s) {
                    const double dt = t_s - a.t;
                    m->check_step(f, a, dt);
                    m->step(m->films[size_t(f)], a.h, scratch, dt, a);
                }
            }
        });
    });
    double lo = kInf, hi = 0;
    for (int f = 0; f < nf; ++f) {
        const Film& film = m->films[size_t(f)];
        const Cursor& a = at[size_t(f)];
        for (size_t i = 0; i < a.h.size(); ++i) {
            out->volume_m3 += a.h[i] * film.area_m2[i];
            lo = std::min(lo, a.h[i]);
            hi = std::max(hi, a.h[i]);
        }
        out->drained_m3 += a.drained;
        out->evaporated_m3 += a.evaporated;
        out->dripped_m3 += a.dripped;
        out->steps += a.steps;
    }
    for (size_t v = 0; v < m->mesh.positions.size(); ++v)
        if (m->local[v] >= 0) {
            const Film& film = m->films[size_t(m->film_of[v])];
            out->thickness_nm[v] = at[size_t(m->film_of[v])].h[size_t(film.cell[size_t(m->local[v])])] * 1e9;
        }
    out->min_nm = lo == kInf ? 0 : lo * 1e9;
    out->max_nm = hi * 1e9;
    return out;
}

double DrainageField::thickness_nm(int film, const Vec3& p, const DrainageState& s) const {
    PLATEAU_CHECK(film >= 0 && film < film_count());
    const Film& fm = m->films[size_t(film)];
    const geometry::TriangleMesh& me = m->mesh;
    double best = kInf, value = 0;
    fm.bvh.nearest(p, best, [&](std::uint32_t k, double& best_d2) {
        const auto& tri = me.triangles[size_t(fm.triangles[k])];
        const Vec3 &a = me.positions[size_t(tri[0])], &b = me.positions[size_t(tri[1])],
                   &c = me.positions[size_t(tri[2])];
        const Vec3 w = closest_barycentric(p, a, b, c);
        const double d2 = (w.x * a + w.y * b + w.z * c - p).length2();
        if (d2 < best_d2) {  // false for NaN (a degenerate triangle)
            best_d2 = d2;
            value = w.x * s.thickness_nm[size_t(tri[0])] + w.y * s.thickness_nm[size_t(tri[1])] +
                    w.z * s.thickness_nm[size_t(tri[2])];
        }
    });
    return value;
}

double DrainageField::step_limit_s(int film, std::span<const double> thickness_nm) const {
    PLATEAU_CHECK(film >= 0 && film < film_count());
    const Film& fm = m->films[size_t(film)];
    // Cell values: the area-weighted means of their vertices' values.
    std::vector<double> h(fm.area_m2.size(), 0), weight(h.size(), 0);
    for (size_t i = 0; i < fm.global.size(); ++i) {
        const auto c = size_t(fm.cell[i]);
        const double a = fm.vertex_area_m2[i] > 0 ? fm.vertex_area_m2[i] : 1e-300;
        h[c] += a * thickness_nm[size_t(fm.global[i])] * 1e-9;
        weight[c] += a;
    }
    for (size_t c = 0; c < h.size(); ++c) h[c] = weight[c] > 0 ? h[c] / weight[c] : m->floor;
    return m->limit(fm, h);
}

std::unique_ptr<DrainageField> make_drainage_field(const geometry::Cluster& c, const ThicknessParams& p) {
    const ThicknessField field(p);
    geometry::TriangleMesh mesh;
    const int res = p.drainage.mesh_resolution;
    if (c.as_analytic()) {
        int n = res;
        if (n == 0) {
            // About 40 000 vertices: bands resolved on a bubble, a few seconds' solve at most.
            const double v6 = double(c.tessellate(6).vertex_count());
            n = std::clamp(int(std::lround(6 * std::sqrt(40000 / std::max(1.0, v6)))), 2, 64);
        }
        mesh = c.tessellate(n);
    } else {
        mesh = c.tessellate(0);
        if (res > 1) mesh = render::subdivide_triangles(mesh, res);
    }
    std::vector<double> initial(mesh.positions.size(), p.drainage.initial_nm);
    if (p.drainage.initial == DrainageParams::Initial::Noise) {
        std::vector<BubbleFrame> frames;
        for (size_t f = 0; f < c.film_count(); ++f) frames.push_back(bubble_frame(c.film_bubble_bounds(int(f)), p.up));
        for (size_t v = 0; v < mesh.positions.size(); ++v) {
            const int f = mesh.vertex_film[v];
            initial[v] = field.thickness_nm(f, mesh.positions[v], frames[size_t(f)]);
        }
    }
    return std::make_unique<DrainageField>(std::move(mesh), p, std::move(initial));
}

std::string describe_drainage(const ThicknessParams& p) {
    const DrainageParams& d = p.drainage;
    auto f = format_shortest;
    std::string s =
        d.slip_nm > 0 ? "partially mobile interfaces (slip " + f(d.slip_nm) + " nm)" : "immobile interfaces";
    s += ", viscosity " + f(d.viscosity_mPa_s) + " mPa s, density " + f(d.density_kg_m3) + " kg/m3, floor " +
         f(d.floor_nm) + " nm";
    if (d.evaporation_nm_s > 0) s += ", evaporation " + f(d.evaporation_nm_s) + " nm/s";
    s += d.initial == DrainageParams::Initial::Noise ? ", initial: the noise field"
                                                     : ", initial " + f(d.initial_nm) + " nm";
    return s;
}

std::string describe_state(const DrainageState& st, double v0) {
    const auto share = [&](double v) { return v0 > 0 ? 100 * v / v0 : 0.0; };
    char buf[320];
    std::snprintf(buf, sizeof buf,
                  "t = %g s, %ld steps, thickness %.1f .. %.1f nm, liquid %.4g of %.4g mm3 (borders took %.1f %%, "
                  "evaporation %.1f %%, drops %.1f %%)",
                  st.time_s, st.steps, st.min_nm, st.max_nm, st.volume_m3 * 1e9, v0 * 1e9, share(st.drained_m3),
                  share(st.evaporated_m3), share(st.dripped_m3));
    return buf;
}

}  // namespace plateau::thickness
