// Plateau geometry — a small bounding-volume hierarchy over boxes for nearest-point queries (the
// drainage model finds the mesh triangle nearest to a point with it). Ray queries do not use it:
// they all go through Embree (render/cluster_tracer.h), which was measured faster on every
// cluster the hierarchy served before (docs/cluster.md, "Ray queries: Embree only").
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

    // Depth is capped at kMaxDepth (deeper ranges become leaves), so the traversal stack of 128
    // entries (at most depth + 1 used) never overflows.
    static constexpr int kMaxDepth = 60;
    void fill(std::uint32_t node, const std::vector<Box3>& boxes, const std::vector<Vec3>& centroids,
              std::uint32_t begin, std::uint32_t end, int depth);

    std::vector<Node> m_nodes;
    std::vector<std::uint32_t> m_prims;
};

}  // namespace plateau::geometry::detail
