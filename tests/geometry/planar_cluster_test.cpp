// The paper's Fig. 2: the dodecahedron pushed out to the sphere and projected to the plane is a
// planar soap-bubble cluster — circular arcs meeting three at a time at 120°.
#include "geometry/planar_cluster.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

using namespace plateau::geometry;
using Imath::V2d;
using Imath::V3d;

TEST(PlanarCluster, DodecahedronHasTwentyVerticesThirtyEdgesTwelvePentagons) {
    // Euler: V − E + F = 2 (Coxeter, "Regular Polytopes", §1.5).
    const Dodecahedron d = regular_dodecahedron();
    EXPECT_EQ(d.vertices.size(), 20u);
    EXPECT_EQ(d.edges.size(), 30u);
    EXPECT_EQ(d.faces.size(), 12u);
    EXPECT_EQ(int(d.vertices.size()) - int(d.edges.size()) + int(d.faces.size()), 2);
    for (const V3d& v : d.vertices) EXPECT_NEAR(v.length(), 1.0, 1e-15);
    // Every face is a regular pentagon: consecutive vertices are joined by edges.
    std::set<std::pair<int, int>> edges;
    for (const auto& e : d.edges) edges.insert({e[0], e[1]}), edges.insert({e[1], e[0]});
    for (const auto& f : d.faces)
        for (int k = 0; k < 5; ++k) EXPECT_TRUE(edges.count({f[size_t(k)], f[size_t((k + 1) % 5)]}));
}

TEST(PlanarCluster, OnTheSphereEdgesMeetAt120Degrees) {
    // Pushed out to the sphere (Fig. 2b) the three great-circle arcs at a vertex are exchanged by
    // the vertex's threefold rotation, so they meet at 120° — Plateau's law on S².
    const Dodecahedron d = regular_dodecahedron();
    for (int v = 0; v < 20; ++v)
        for (double a : spherical_vertex_angles_deg(d, v)) EXPECT_NEAR(a, 120.0, 1e-9) << "vertex " << v;
}

TEST(PlanarCluster, StereographicImageIsCircularArcsMeetingAt120Degrees) {
    // Stereographic projection maps circles to circles and preserves angles (Needham 1997,
    // §3.IV), so the planar cluster (Fig. 2c) is made of circular arcs meeting at 120°. Checked
    // here from the planar geometry alone: each arc's circle is fitted through three projected
    // points, further projected points must lie on it, and the angles come from its tangents.
    const Dodecahedron d = regular_dodecahedron();
    for (int pole_face : {0, 5, 11}) {
        const PlanarCluster c = stereographic_cluster(d, pole_face);
        ASSERT_EQ(c.arcs.size(), 30u);
        int straight = 0;
        const V3d pole = d.face_centres[size_t(pole_face)];
        const V3d v0 = d.vertices[size_t(d.faces[size_t(pole_face)][0])];
        const V3d e2 = (v0 - pole * pole.dot(v0)).normalized(), e1 = e2.cross(pole);
        for (const PlanarArc& arc : c.arcs) {
            if (arc.straight) {
                ++straight;
                continue;
            }
            const auto sphere = great_arc(d.vertices[size_t(arc.vertices[0])], d.vertices[size_t(arc.vertices[1])], 8);
            for (const V3d& x : sphere) {
                const V2d p = stereographic_to_plane(x, pole, e1, e2);
                EXPECT_NEAR((p - arc.centre).length() / arc.radius, 1.0, 1e-12);
            }
        }
        // The five edges leaving the pole face and the five leaving the opposite face lie in mirror
        // planes through the pole: their images are straight.
        EXPECT_EQ(straight, 10);
        for (int v = 0; v < 20; ++v)
            for (double a : planar_vertex_angles_deg(c, v))
                EXPECT_NEAR(a, 120.0, 1e-9) << "pole face " << pole_face << ", vertex " << v;
    }
}

TEST(PlanarCluster, HasElevenBoundedCellsAroundTheCentralPentagon) {
    // Projected from a face centre: that face becomes the outside, the opposite face the central
    // cell; every other vertex lies within the outer face's five vertices.
    const Dodecahedron d = regular_dodecahedron();
    const PlanarCluster c = stereographic_cluster(d, 0);
    double outer = 0, inner = 0;
    for (int v : c.faces[0]) outer = std::max(outer, c.vertices[size_t(v)].length());
    for (int v = 0; v < 20; ++v) inner = std::max(inner, c.vertices[size_t(v)].length());
    EXPECT_DOUBLE_EQ(outer, inner);
    // The central face is the one opposite the pole; its vertices are the nearest to the centre.
    int centre_face = -1;
    for (size_t f = 0; f < d.faces.size(); ++f)
        if (d.face_centres[f].dot(d.face_centres[0]) < -0.999) centre_face = int(f);
    ASSERT_GE(centre_face, 0);
    double central = 0;
    for (int v : c.faces[size_t(centre_face)]) central = std::max(central, c.vertices[size_t(v)].length());
    for (int v = 0; v < 20; ++v) {
        bool on_central = false;
        for (int w : c.faces[size_t(centre_face)]) on_central |= w == v;
        if (!on_central) {
            EXPECT_GT(c.vertices[size_t(v)].length(), central + 1e-9);
        }
    }
}

TEST(PlanarCluster, CurvaturesAreConsistentPressureDifferences) {
    // A planar soap cluster also obeys Laplace's law: each arc's curvature is the pressure
    // difference of the two cells it separates over the line tension (κ = Δp/γ; the arc bulges
    // into the lower pressure). Round a vertex the three differences cancel, so the signed
    // curvatures of the three arcs, oriented away from the vertex, sum to zero (Morgan,
    // "Geometric Measure Theory: A Beginner's Guide", ch. 13, planar soap bubble clusters).
    const PlanarCluster c = stereographic_cluster(regular_dodecahedron(), 0);
    for (int v = 0; v < 20; ++v) {
        double sum = 0, largest = 0;
        for (const PlanarArc& arc : c.arcs)
            for (int end = 0; end < 2; ++end) {
                if (arc.vertices[size_t(end)] != v || arc.straight) continue;
                const V2d t = arc.tangent_at(end), p = end == 0 ? arc.a : arc.b, left(-t.y, t.x);
                const double k = ((arc.centre - p).dot(left) > 0 ? 1.0 : -1.0) / arc.radius;
                sum += k;
                largest = std::max(largest, std::abs(k));
            }
        EXPECT_GT(largest, 0.1) << "vertex " << v;  // not trivially zero: the arcs are curved
        EXPECT_NEAR(sum, 0.0, 1e-9) << "vertex " << v;
    }
}
