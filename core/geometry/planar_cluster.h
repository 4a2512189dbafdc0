// Plateau geometry — the 1990 paper's Fig. 2: the regular dodecahedron (a), pushed out to the
// sphere (b), and stereographically projected to the plane (c), where it becomes a planar
// soap-bubble cluster: 11 bounded cells and the outside, bounded by circular arcs that meet three
// at a time at 120°. It is the two-dimensional analogue of the 120-cell cluster (the 120-cell's
// dodecahedral cells, pushed out to S³ and projected to R³, give 119 bubbles).
//
// Pushed out to the unit sphere, each edge becomes a great-circle arc; at every vertex three arcs
// meet at 120° (the dodecahedron's symmetry takes each onto the next). Stereographic projection
// maps circles on the sphere to circles (or lines) in the plane and preserves angles, so the
// planar edges are circular arcs still meeting at 120° — the planar Plateau law.
// Reference: Almgren & Sullivan, "Visualization of soap bubble geometries", Leonardo 24(3/4),
// 1991 / SIGGRAPH 1990 course notes, Fig. 2; Needham, "Visual Complex Analysis" (1997), §3.IV
// (stereographic projection is conformal and maps circles to circles).
#pragma once

#include <Imath/ImathVec.h>

#include <array>
#include <vector>

namespace plateau::geometry {

struct Dodecahedron {
    std::vector<Imath::V3d> vertices;       ///< 20, on the unit sphere
    std::vector<std::array<int, 2>> edges;  ///< 30
    std::vector<std::array<int, 5>> faces;  ///< 12 pentagons, vertices in cyclic order
    std::vector<Imath::V3d> face_centres;   ///< unit vectors through the face centres
};

/// The regular dodecahedron with circumradius 1: (±1, ±1, ±1), (0, ±1/φ, ±φ), (±1/φ, ±φ, 0),
/// (±φ, 0, ±1/φ), scaled by 1/√3.
Dodecahedron regular_dodecahedron();

/// `segments` + 1 points along the great-circle arc from unit vector a to unit vector b (a ≠ −b).
std::vector<Imath::V3d> great_arc(const Imath::V3d& a, const Imath::V3d& b, int segments);

/// The angles (degrees) between consecutive great-circle arcs of the edges at vertex v, measured
/// in the tangent plane of the sphere (three angles adding up to 360).
std::array<double, 3> spherical_vertex_angles_deg(const Dodecahedron& d, int v);

/// An edge of the planar cluster: the image of a great-circle arc — a circular arc, or a segment
/// when the great circle passes through the projection pole.
struct PlanarArc {
    std::array<int, 2> vertices{-1, -1};
    Imath::V2d a{0, 0}, b{0, 0};  ///< images of the end vertices
    Imath::V2d mid{0, 0};         ///< image of the spherical midpoint
    bool straight = false;
    Imath::V2d centre{0, 0};  ///< circle through a, mid, b (undefined when straight)
    double radius = 0;
    /// `segments` + 1 points from a to b along the arc.
    std::vector<Imath::V2d> points(int segments) const;
    /// The unit tangent at endpoint `end` (0: a, 1: b), pointing into the arc.
    Imath::V2d tangent_at(int end) const;
};

struct PlanarCluster {
    std::vector<Imath::V2d> vertices;
    std::vector<PlanarArc> arcs;
    std::vector<std::array<int, 5>> faces;  ///< as in the dodecahedron
    int outer_face = -1;                    ///< the face that contained the pole: the outside
};

/// Stereographic projection of the unit sphere from `pole` onto the plane through the origin
/// perpendicular to it, with in-plane axes e1, e2 (x ↦ ((x·e1), (x·e2)) / (1 − x·pole)).
Imath::V2d stereographic_to_plane(const Imath::V3d& x, const Imath::V3d& pole, const Imath::V3d& e1,
                                  const Imath::V3d& e2);

/// The planar cluster: the dodecahedron on the sphere projected from the centre of face
/// `pole_face` (that face becomes the unbounded outside; the opposite face lies at the centre).
PlanarCluster stereographic_cluster(const Dodecahedron& d, int pole_face = 0);

/// The angles (degrees) between consecutive arcs at planar vertex v, from the arcs' tangents.
std::array<double, 3> planar_vertex_angles_deg(const PlanarCluster& c, int v);

}  // namespace plateau::geometry
