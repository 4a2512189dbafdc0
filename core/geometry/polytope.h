// Plateau geometry — exact polytope clusters (docs/design.md §4): the cells of a regular 4-polytope are
// the spherical Voronoi regions of its cell centres on S³; stereographic projection from a pole
// makes the cell containing the pole the unbounded outer region and the others bubbles. Films
// lie on great 2-spheres, which project to spheres or (through the pole) planes, so everything
// here — ray hits, normals, bounds, border angles, volumes — is computed on the exact surfaces.
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "geometry/cluster.h"
#include "geometry/vec4.h"

namespace plateau::geometry {

enum class Polytope {
    Cell5,    ///< 5-cell (simplex): 4 bubbles, 10 films
    Cell8,    ///< 8-cell (hypercube): 7 bubbles, 24 films
    Cell120,  ///< 120-cell: 119 bubbles, 720 films
};
/// "5cell", "8cell", "120cell".
const char* polytope_name(Polytope p);

/// The unit cell centres (vertices of the dual polytope): 5-cell from a regular simplex,
/// 8-cell ±e_i, 120-cell the 120 vertices of the 600-cell (Coxeter, "Regular Polytopes", §8.7:
/// (±1,0,0,0), ½(±1,±1,±1,±1) and the even permutations of ½(±φ,±1,±1/φ,0)). Each list contains
/// (0, 0, 0, 1), the default pole.
std::vector<Vec4> polytope_cell_centres(Polytope p);

struct PolytopeOptions {
    /// Index into polytope_cell_centres() of the cell whose centre is turned to the projection
    /// pole; −1 for the centre (0, 0, 0, 1).
    int pole_cell = -1;
    /// Rotation applied after the pole is chosen, before projection: angles in degrees in the
    /// planes xy, xz, xw, yz, yw, zw (see rotation4d_deg). Angles involving w swirl the cluster.
    std::array<double, 6> rotate4d_deg{};
    /// A further rotation applied after rotate4d: left multiplication x ↦ q·x by the unit
    /// quaternion q = (q0, q1, q2, q3) = q0 + q1 i + q2 j + q3 k acting on x = x + y i + z j + w k
    /// (normalised first). Left multiplication by an element of the binary icosahedral group
    /// (the 120 cell centres) maps the 120-cell onto itself, e.g. (φ/2, 1/2, 1/(2φ), 0), the
    /// isoclinic rotation by 36°.
    std::array<double, 4> left_quaternion{1, 0, 0, 0};
    Placement placement;
};

/// The matrix of x ↦ q·x (Hamilton product, coordinates (1, i, j, k) = (x, y, z, w)).
Mat4 left_multiplication(const std::array<double, 4>& q);

class PolytopeCluster final : public AnalyticCluster {
public:
    /// Builds the cluster. Throws plateau::Error for a pole cell out of range, non-finite angles,
    /// or a rotation that puts the projection pole on a film (that film would be unbounded).
    static std::unique_ptr<PolytopeCluster> build(Polytope p, const PolytopeOptions& options = {});

    Polytope polytope() const { return m_polytope; }
    const PolytopeOptions& options() const { return m_options; }
    /// Each region's cell centre on S³ after the pole rotation and rotate4d (region 0 holds the
    /// projection pole N = (0, 0, 0, 1)).
    const std::vector<Vec4>& region_centres() const { return m_centres; }
    /// Each region's index in polytope_cell_centres().
    const std::vector<int>& region_cells() const { return m_region_cells; }
    /// The four-fold vertices on S³ (same order as junctions()).
    const std::vector<Vec4>& junction_points() const { return m_junction4; }
    /// The junctions at the corners of a film's face polygon, in cyclic order.
    const std::vector<int>& film_polygon(int film) const { return m_polygon[film]; }

    /// Local (projection-space) volume of a region's bubble by the divergence theorem on the
    /// exact films, Gauss–Legendre on each face triangle (fan from the face centre, each fan
    /// triangle split into 4^levels) with `order`² points; times scale³ for world units.
    double local_volume(int region, int levels, int order) const;

    TriangleMesh tessellate(int resolution) const override;

private:
    PolytopeCluster() = default;
    // The steps of build(), in order.
    struct Adjacency;
    /// Regions from the cell centres on S³: region 0 the cell containing the pole, the others by
    /// angular distance from it (layers), then by cell index.
    void set_regions(const std::vector<Vec4>& centres);
    /// One film between each pair of neighbouring cells.
    Adjacency find_films();
    /// The four-fold vertices (Voronoi vertices on S³) and the Plateau borders between them.
    void find_junctions_and_borders(const Adjacency& adjacency);
    /// Each film's sphere or plane, its face polygon, its edge constraints and its exact box.
    void build_film_surfaces();
    /// Placement in the world and the world data.
    void place();
    /// The films' areas and the bubbles' volumes (Cluster::measure: on first use).
    void measure() const override;
    /// Sector angles and lengths of the borders; junction positions in the world.
    void measure_borders();
    /// ∫ p·n dA over a film in local coordinates (n front → back); ∫ dA (its area) when `area`.
    double local_flux(int film, int levels, int order, bool area = false) const;
    /// Both integrals from one set of quadrature points.
    struct FluxAndArea {
        double flux = 0, area = 0;
    };
    FluxAndArea local_flux_and_area(int film, int levels, int order) const;
    /// Point of a border arc at fraction s on S³ and its tangent (d/ds).
    void arc_point(int border, double s, Vec4& x, Vec4& dx) const;

    Polytope m_polytope = Polytope::Cell5;
    PolytopeOptions m_options;
    std::vector<Vec4> m_centres;
    std::vector<int> m_region_cells;
    std::vector<Vec4> m_junction4;
    std::vector<std::vector<int>> m_polygon;
};

}  // namespace plateau::geometry
