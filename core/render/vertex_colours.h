// Plateau — colours of a tessellated cluster, vertex by vertex: film thickness, the angle of
// incidence from a viewpoint, the reflected colour under the 1 nm reference (`full`) and under
// cheaper schemes, and the CIEDE2000 difference between them. What `plateau view` shows and
// exports, without VTK, so that it can be tested and reused by notebooks.
//
// Per vertex v with position p, unit shading normal n and thickness d (nm):
//   cos θi = |n · (eye − p)| / |eye − p|   (films are two-sided; 1 at normal incidence)
//   XYZ_s  = scheme s's reflected colour of a single film (d, cos θi) — Scheme::film(d, cos θi).R
//   ΔE00_s = CIEDE2000(Lab(XYZ_full), Lab(XYZ_s)), Lab against the white of the reference
//            integration (as `plateau chart` does: D65/2° gives 0.950422674, 1, 1.088610369).
// Thickness is the scene's thickness field at p, in the frame of the film's bubble
// (film_bubble_bounds(film)), exactly as the renderer evaluates it at a ray hit.
#pragma once

#include <Imath/ImathVec.h>

#include <cstddef>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "colour/colorimetry.h"
#include "common/statistics.h"
#include "geometry/types.h"
#include "spectral/scheme.h"

namespace plateau::geometry {
class Cluster;
}
namespace plateau::thickness {
class ThicknessField;
}

namespace plateau::render {

/// A tessellated cluster with the film thickness at every vertex.
struct ThicknessMesh {
    geometry::TriangleMesh mesh;
    std::vector<double> thickness_nm;  ///< one per vertex
};

/// Tessellates the cluster and evaluates the thickness field at every vertex. Analytic clusters:
/// `resolution` subdivisions per film edge (Cluster::tessellate). Mesh clusters: each of the
/// mesh's own triangles is split into resolution² (subdivide_triangles), so that the thickness
/// field and the colours are sampled finely enough to show their fringes.
ThicknessMesh tessellate_with_thickness(const geometry::Cluster& cluster, int resolution,
                                        const thickness::ThicknessField& field);
/// The same with any thickness function of (film, world point), e.g. a built scene's
/// (BuiltScene::scene().thickness_nm, which keeps each film's pattern through a 4D rotation).
ThicknessMesh tessellate_with_thickness(const geometry::Cluster& cluster, int resolution,
                                        const std::function<double(int film, const geometry::Vec3& p)>& thickness_nm);

/// Splits every triangle into n² by an n-step barycentric grid: positions on the flat triangle,
/// shading normals interpolated and normalised (what the renderer shades a hit on a mesh with),
/// vertices shared along edges within a film, per-triangle film and regions kept. n = 1 returns
/// the mesh unchanged.
geometry::TriangleMesh subdivide_triangles(const geometry::TriangleMesh& mesh, int n);

/// cos θi per vertex for a pinhole viewer at `eye`: |n · (eye − p)| / |eye − p|, in [0, 1].
/// A vertex at the eye itself gets 1.
std::vector<double> cos_incidence_from(const geometry::TriangleMesh& mesh, const Imath::V3d& eye);

/// The reflected XYZ of a single film at each (thickness, cos θi) pair under `scheme`
/// (Scheme::film, the batched kernel), in parallel. Deterministic: stochastic schemes draw
/// their nodes from (thickness, cos θi).
std::vector<colour::XYZ> reflected_xyz(const spectral::Scheme& scheme, std::span<const double> thickness_nm,
                                       std::span<const double> cos_i);

/// CIEDE2000 between pairs of XYZ colours, both converted to CIELAB against `white`.
std::vector<double> delta_e00(std::span<const colour::XYZ> reference, std::span<const colour::XYZ> test,
                              const colour::XYZ& white);

/// The reference's reflected XYZ read from a table: the `lut` scheme of the same options
/// (spectral/per_film.h: the exact 1 nm integrals of Rs and Rp tabulated over the optical path
/// u = 2 n d cos θt and √cos θi, Catmull–Rom in both), 2 nm in u × 64 steps in √cos θi, covering
/// d ∈ [0, max] at every angle. Films thicker than that, and nearly black ones (d cos θt < 20 nm,
/// where R grows like u² and CIELAB magnifies relative errors), are evaluated directly. A cheap
/// stand-in for `full` (401 nodes) when colours must follow a moving camera; its error against
/// direct evaluation is measured by the tests, its speed by bench_vertex_colours.
class TabulatedReference {
public:
    /// \param full              the scheme evaluated directly where the table does not serve
    /// \param max_thickness_nm  the table covers d ∈ [0, max] (≥ 0)
    TabulatedReference(const spectral::Scheme& full, double max_thickness_nm);
    ~TabulatedReference();
    colour::XYZ operator()(double thickness_nm, double cos_i) const;
    double max_thickness_nm() const { return m_max_d; }
    /// The `lut` scheme behind the table.
    const spectral::Scheme& table() const { return *m_lut; }

private:
    const spectral::Scheme* m_full;
    std::unique_ptr<spectral::Scheme> m_lut;
    double m_max_d, m_n = 1.33;
};

/// Counts of values in `bins` equal bins over [0, hi]; values above hi go to the last bin.
struct Histogram {
    double hi = 1;
    std::vector<size_t> counts;
    double bin_width() const { return counts.empty() ? hi : hi / static_cast<double>(counts.size()); }
};
Histogram histogram(std::span<const double> values, int bins, double hi);

/// How the reference colours are computed.
enum class ReferenceEvaluation {
    Direct,  ///< Scheme::film at every vertex
    Table,   ///< a TabulatedReference of `full` (built once, on first use)
};

/// The colours of one scheme at every vertex.
struct SchemeColours {
    std::string spec;              ///< as given (e.g. "rgb2")
    std::string name;              ///< canonical (e.g. "rgb2:650,610,550,510,470,430")
    size_t nodes = 0;              ///< wavelength nodes (0 for per-film schemes)
    std::vector<colour::XYZ> xyz;  ///< reflected XYZ per vertex
    std::vector<double> dE00;      ///< ΔE00 against the reference per vertex
    DeltaEStats stats;             ///< of dE00 (common/statistics.h)
};

/// Time spent by the last update(), in seconds.
struct ColourTimings {
    double cos_s = 0, reference_s = 0, schemes_s = 0, delta_e_s = 0;
    double total() const { return cos_s + reference_s + schemes_s + delta_e_s; }
};

/// The reference and a list of schemes evaluated on a ThicknessMesh for a viewpoint.
class VertexColouring {
public:
    /// Builds `full` and every scheme of `specs` (errors name `what`).
    VertexColouring(const spectral::SchemeOptions& options, const std::vector<std::string>& specs,
                    ReferenceEvaluation reference = ReferenceEvaluation::Direct, std::string_view what = "--schemes");
    ~VertexColouring();

    /// Recomputes everything for `mesh` seen from `eye` (or at normal incidence).
    void update(const ThicknessMesh& mesh, const Imath::V3d& eye, bool normal_incidence);

    const colour::XYZ& white() const { return m_white; }
    std::string reference_name() const;
    size_t reference_nodes() const;
    ReferenceEvaluation reference_evaluation() const { return m_mode; }
    const std::vector<double>& cos_incidence() const { return m_cos; }
    const std::vector<colour::XYZ>& reference_xyz() const { return m_ref; }
    const std::vector<SchemeColours>& schemes() const { return m_schemes; }
    const ColourTimings& timings() const { return m_timings; }
    const spectral::SchemeOptions& options() const { return m_options; }

private:
    spectral::SchemeOptions m_options;
    ReferenceEvaluation m_mode;
    std::unique_ptr<spectral::Scheme> m_full;
    std::unique_ptr<TabulatedReference> m_table;
    std::vector<std::unique_ptr<spectral::Scheme>> m_built;
    colour::XYZ m_white;
    std::vector<double> m_cos;
    std::vector<colour::XYZ> m_ref;
    std::vector<colour::Lab> m_ref_lab;
    std::vector<SchemeColours> m_schemes;
    ColourTimings m_timings;
};

}  // namespace plateau::render
