// Plateau thickness — film thickness from gravity drainage (docs/design.md §5.1).
//
// On every film, the lubrication approximation of a thin liquid sheet of thickness h between two
// interfaces, driven by the part of gravity tangential to the film (g_t = g − (g·n) n):
//
//     ∂h/∂t + ∇_s · ( M(h) ρ g_t ) = −E,     M(h) = (h³ + 6 b h²) / (12 μ),     h ≥ h_black
//
// * The flow across the film is plane Poiseuille flow with slip b at both interfaces:
//   u(ζ) = ρ g_t (ζ (h − ζ) + b h) / (2μ), whose flux ∫₀ʰ u dζ is M(h) ρ g_t. b = 0 is the
//   immobile (tangentially rigid) interface of surfactant-laden films: M = h³/(12μ), the
//   "rigid film" drainage of Mysels, Shinoda & Frankel ("Soap Films: Studies of Their Thinning",
//   1959) and the immobile limit of Schwartz & Roy ("Modeling draining flow in mobile and
//   immobile soap films", J. Colloid Interface Sci. 218, 1999). b > 0 is a partially mobile
//   interface: the interfacial velocity is b/μ times the interfacial shear stress ρ g_t h / 2
//   (a lumped surface viscosity μ_s over a drainage length ℓ gives b ≈ μ ℓ² / μ_s), and the film
//   drains (1 + 6 b/h) times faster. The fully mobile limit (b → ∞) is no longer a lubrication
//   flow but an extensional one (Schwartz & Roy 1999; Breward & Howell, J. Fluid Mech. 458,
//   2002), and is not modelled.
// * Plateau borders are sinks: liquid that reaches a film's edge leaves it (the border
//   swallows it, nothing comes back). A closed film (a single bubble) keeps all its liquid.
// * Evaporation thins every point at the rate E until the floor.
// * Liquid collecting beyond `drip_nm` (20 µm) drips off: the film is no longer thin there (at the
//   bottom of a closed bubble it becomes a pendant drop, which detaches).
// * The black film: below h_black disjoining pressure stops the thinning (common black film
//   ≈ 30 nm, Newton black film ≈ 5 nm). The flux is F(h) − F(h_black) with F = ρ g M(h), so a
//   film at the floor sends nothing downhill.
// * Capillary pressure inside the film is left out: for thickness varying by δh over a length
//   L its flux is σ δh / (ρ g L³) of the gravity flux — 3·10⁻³ for δh = 1 µm over 1 mm
//   (σ = 0.03 N/m), so it smooths only features finer than (σ δh / ρ g)^⅓ ≈ 0.15 mm, about the
//   mesh spacing of a 1 cm bubble; near the borders its effect is the suction the sinks stand for.
//
// Scheme: vertex-centred finite volumes on the median-dual cells of each film's triangle mesh
// (the cell of vertex i, area A_i, is bounded by segments from edge midpoints to triangle
// centroids), one flux per mesh edge: w_ij f(h_face) from the upwind (donor) cell, w_ij the
// integral of ĝ_t·n over the edge's two dual segments — the Godunov flux, as f is increasing.
// `order` 1: h_face = h_donor, explicit Euler. `order` 2 (default): h_face from the limited edge
// reconstruction h_i + ½ minmod(2 ∇h_i·e_ij − Δ, Δ), Δ = h_j − h_i (MUSCL; vertex gradients by
// Green–Gauss), which stays between h_i and h_j, and SSP Runge–Kutta 2 in time. Each stage
// limits a cell's outflow to what it holds above the floor (the positivity step of Zalesak's
// flux-corrected transport); the scheme moves liquid between cells only, so the volume Σ A_i h_i
// changes exactly by what the borders and evaporation take.
//
// **Step rule**: dt ≤ c · min_i A_i / (f'(h_i) Σ_out w), the sum over the cell's outflowing
// faces (border faces included), c = 1 for order 1 and ½ for order 2 (MUSCL with minmod is TVD
// for half the first-order limit; SSP Runge–Kutta keeps it). For order 1 the update is then
// monotone, and since f is convex, f(h) ≤ f'(h)(h − h_black): no cell drops below the floor even
// without the limiter. Steps are `cfl` times the limit, or a fixed `step_s`, which is an error
// where it exceeds the limit. Every film steps on its own, along a sequence of steps that depends
// only on its initial state; the state at time t is that sequence's last state before t,
// advanced by one partial step. So the solution at t does not depend on which other times were
// asked for, and is identical for any thread count (films are solved in parallel, each in a
// fixed order).
#pragma once

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "geometry/types.h"
#include "thickness/thickness_field.h"

namespace plateau::geometry {
class Cluster;
}

namespace plateau::thickness {

/// The drainage solution at one time.
struct DrainageState {
    double time_s = 0;
    std::vector<double> thickness_nm;  ///< per vertex of DrainageField::mesh()
    double volume_m3 = 0;              ///< liquid in the films
    double drained_m3 = 0;             ///< taken by the Plateau borders since t = 0
    double evaporated_m3 = 0;          ///< taken by evaporation since t = 0
    double dripped_m3 = 0;             ///< dripped off beyond drip_nm since t = 0
    long steps = 0;                    ///< time steps taken, summed over the films
    double min_nm = 0, max_nm = 0;     ///< over the vertices
};

class DrainageField {
public:
    /// \param mesh        the films' triangles (world units; vertices per film, as
    ///                    Cluster::tessellate gives them); vertices of a film at bit-identical
    ///                    positions are merged
    /// \param params      the drainage parameters (params.drainage), `up`, the black-film floor
    /// \param initial_nm  the thickness at t = 0 per vertex of `mesh`, raised to the floor
    /// Throws plateau::Error for invalid parameters.
    DrainageField(geometry::TriangleMesh mesh, const ThicknessParams& params, std::vector<double> initial_nm);
    ~DrainageField();
    DrainageField(const DrainageField&) = delete;
    DrainageField& operator=(const DrainageField&) = delete;

    const geometry::TriangleMesh& mesh() const;
    const ThicknessParams& params() const;
    int film_count() const;
    /// Finite-volume cells over all films (vertices minus those merged into a neighbour's cell).
    size_t cell_count() const;
    /// Liquid volume at t = 0.
    double initial_volume_m3() const;

    /// The solution at time t_s ≥ 0 (docs above: independent of earlier calls, deterministic).
    /// Thread-safe. Throws plateau::Error when a fixed step_s exceeds the step rule's limit (naming
    /// the time, the film and the limit) or when reaching t_s would take more than 10⁸ steps.
    std::shared_ptr<const DrainageState> solve(double t_s) const;

    /// The thickness in nm at world point p of film `film` in state `s`: the linear interpolant
    /// on the film's triangle nearest to p (a bounding-volume hierarchy per film).
    double thickness_nm(int film, const Vec3& p, const DrainageState& s) const;

    /// The step rule's limit in seconds for film `film` at thickness h (per vertex of mesh(), nm;
    /// only the film's vertices are read); +infinity where nothing flows.
    double step_limit_s(int film, std::span<const double> thickness_nm) const;

private:
    struct Impl;
    std::unique_ptr<Impl> m;
};

/// The drainage field of a cluster: its films tessellated (analytic clusters: mesh_resolution
/// subdivisions, automatic ≈ 40 000 vertices) or its own mesh (refined mesh_resolution times per
/// triangle edge when > 1), with the initial state `initial` (uniform, or the noise field of the
/// same parameters evaluated at the vertices with each film's bubble frame).
std::unique_ptr<DrainageField> make_drainage_field(const geometry::Cluster& cluster, const ThicknessParams& params);

/// One line describing a drainage model: interfaces, μ, ρ, floor, evaporation, initial state.
std::string describe_drainage(const ThicknessParams& params);
/// One line on a solution: time, steps, thickness range, the liquid left of `initial_volume_m3`
/// and the shares the borders, evaporation and drops took.
std::string describe_state(const DrainageState& state, double initial_volume_m3);

}  // namespace plateau::thickness
