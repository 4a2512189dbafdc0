#include "geometry/bvh.h"

namespace plateau::geometry::detail {

void Bvh::build(const std::vector<Box3>& boxes) {
    m_nodes.clear();
    m_prims.clear();
    std::vector<Vec3> centroids(boxes.size());
    for (size_t i = 0; i < boxes.size(); ++i) {
        if (boxes[i].isEmpty()) continue;
        m_prims.push_back(static_cast<std::uint32_t>(i));
        centroids[i] = boxes[i].center();
    }
    if (m_prims.empty()) return;
    m_nodes.reserve(2 * m_prims.size());
    m_nodes.emplace_back();
    fill(0, boxes, centroids, 0, static_cast<std::uint32_t>(m_prims.size()), 0);
}

void Bvh::fill(std::uint32_t node, const std::vector<Box3>& boxes, const std::vector<Vec3>& centroids,
               std::uint32_t begin, std::uint32_t end, int depth) {
    Box3 box, cbox;
    for (std::uint32_t i = begin; i < end; ++i) {
        box.extendBy(boxes[m_prims[i]]);
        cbox.extendBy(centroids[m_prims[i]]);
    }
    m_nodes[node].box = box;
    const std::uint32_t n = end - begin;
    const Vec3 extent = cbox.size();
    const int axis = extent.x >= extent.y && extent.x >= extent.z ? 0 : extent.y >= extent.z ? 1 : 2;
    if (n <= 4 || depth >= kMaxDepth || !(extent[axis] > 0)) {
        m_nodes[node].first = begin;
        m_nodes[node].count = n;
        return;
    }
    const std::uint32_t mid = begin + n / 2;
    std::nth_element(m_prims.begin() + begin, m_prims.begin() + mid, m_prims.begin() + end,
                     [&](std::uint32_t a, std::uint32_t b) { return centroids[a][axis] < centroids[b][axis]; });
    const auto left = static_cast<std::uint32_t>(m_nodes.size());
    m_nodes.emplace_back();
    m_nodes.emplace_back();
    m_nodes[node].first = left;
    m_nodes[node].count = 0;
    fill(left, boxes, centroids, begin, mid, depth + 1);
    fill(left + 1, boxes, centroids, mid, end, depth + 1);
}

}  // namespace plateau::geometry::detail
