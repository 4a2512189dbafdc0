// Plateau geometry — a small bounding-volume hierarchy over boxes (films of an analytic cluster,
// triangles of a mesh cluster), for the library's own ray queries. The renderer uses Embree;
// this keeps `cluster info`, `plateau thickness` and the tests fast without it.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include "geometry/types.h"

namespace plateau::geometry::detail {

class Bvh {
public:
    /// Builds the hierarchy over `boxes` (primitive i has box i). Empty boxes are skipped.
    void build(const std::vector<Box3>& boxes);

    bool empty() const { return m_nodes.empty(); }

    /// Calls visit(prim, tmax&) for every primitive whose box the ray [tmin, tmax] meets, nearer
    /// boxes first; visit may lower tmax (closest-hit queries) to prune the rest.
    template <class Visit>
    void traverse(const Ray& ray, double tmin, double tmax, Visit&& visit) const {
        if (m_nodes.empty()) return;
        const Vec3 inv{1.0 / ray.direction.x, 1.0 / ray.direction.y, 1.0 / ray.direction.z};
        std::uint32_t stack[128];
        int sp = 0;
        stack[sp++] = 0;
        while (sp > 0) {
            const Node& n = m_nodes[stack[--sp]];
            if (!hits_box(n.box, ray.origin, inv, tmin, tmax)) continue;
            if (n.count > 0) {
                for (std::uint32_t i = 0; i < n.count; ++i) visit(m_prims[n.first + i], tmax);
                continue;
            }
            // Interior: children at n.first and n.first + 1. Push the farther one first.
            const std::uint32_t a = n.first, b = n.first + 1;
            const bool a_first = entry(m_nodes[a].box, ray.origin, inv) <= entry(m_nodes[b].box, ray.origin, inv);
            stack[sp++] = a_first ? b : a;
            stack[sp++] = a_first ? a : b;
        }
    }

    /// Calls visit(prim, best_d2&) for every primitive whose box lies within sqrt(best_d2) of p,
    /// nearer boxes first; visit may lower best_d2 (closest-point queries) to prune the rest.
    template <class Visit>
    void nearest(const Vec3& p, double& best_d2, Visit&& visit) const {
        if (m_nodes.empty()) return;
        std::uint32_t stack[128];
        int sp = 0;
        stack[sp++] = 0;
        while (sp > 0) {
            const Node& n = m_nodes[stack[--sp]];
            if (box_distance2(n.box, p) > best_d2) continue;
            if (n.count > 0) {
                for (std::uint32_t i = 0; i < n.count; ++i) visit(m_prims[n.first + i], best_d2);
                continue;
            }
            const std::uint32_t a = n.first, b = n.first + 1;
            const bool a_first = box_distance2(m_nodes[a].box, p) <= box_distance2(m_nodes[b].box, p);
            stack[sp++] = a_first ? b : a;
            stack[sp++] = a_first ? a : b;
        }
    }

    /// Squared distance from p to the box (0 inside).
    static double box_distance2(const Box3& b, const Vec3& p) {
        double d2 = 0;
        for (int k = 0; k < 3; ++k) {
            const double d = std::max({b.min[k] - p[k], 0.0, p[k] - b.max[k]});
            d2 += d * d;
        }
        return d2;
    }

private:
    struct Node {
        Box3 box;
        std::uint32_t first = 0;  ///< leaf: first index into m_prims; interior: left child
        std::uint32_t count = 0;  ///< leaf: number of primitives; 0 for interior nodes
    };

    static bool hits_box(const Box3& b, const Vec3& o, const Vec3& inv, double tmin, double tmax) {
        // NaN from 0·∞ (origin on a slab plane, direction parallel) is ignored by the argument
        // order of std::max/std::min below, which keeps the test conservative.
        for (int k = 0; k < 3; ++k) {
            const double t1 = (b.min[k] - o[k]) * inv[k], t2 = (b.max[k] - o[k]) * inv[k];
            tmin = std::max(tmin, std::min(t1, t2));
            tmax = std::min(tmax, std::max(t1, t2));
        }
        return tmin <= tmax;
    }
    static double entry(const Box3& b, const Vec3& o, const Vec3& inv) {
        double t = -1e300;
        for (int k = 0; k < 3; ++k) {
            const double t1 = (b.min[k] - o[k]) * inv[k], t2 = (b.max[k] - o[k]) * inv[k];
            t = std::max(t, std::min(t1, t2));
        }
        return t;
    }
    // Depth is capped at kMaxDepth (deeper ranges become leaves), so the traversal stack of 128
    // entries (at most depth + 1 used) never overflows.
    static constexpr int kMaxDepth = 60;
    void fill(std::uint32_t node, const std::vector<Box3>& boxes, const std::vector<Vec3>& centroids,
              std::uint32_t begin, std::uint32_t end, int depth);

    std::vector<Node> m_nodes;
    std::vector<std::uint32_t> m_prims;
};

}  // namespace plateau::geometry::detail
