// Plateau — the node-set designer: wavelength nodes and per-channel (X, Y, Z) weights optimised
// for the thin-film family of spectra, so that a few nodes reproduce the 1 nm reference
// (`full`) to a stated CIEDE2000 over a range of thickness and incidence (docs/schemes.md,
// "Designed node sets").
//
// The problem. For nodes λ_k and weights w_k ∈ R³ the colour of a film is Σ_k w_k R(λ_k); the
// error at a design sample j (thickness d_j, angle θ_j) is ΔE00 between that and the reference
// XYZ_j = Σ_λ w_ref(λ) R_j(λ) (1 nm, 380–780 nm). The designer minimises the largest error (or a
// stated percentile) over a grid of (d, θ) covering the design range, reflected and transmitted
// colour alike, subject to
//   * nodes inside [380, 780] nm, ascending and at least min_spacing_nm apart;
//   * Σ_k w_k = the reference white exactly (a constant spectrum integrates to the white);
//   * |w_k,c| ≤ weight_bound · white_c.
//
// The method (the NLopt library; the choice is explained in docs/schemes.md):
//   1. Starts: N nodes even in wavenumber, Gauss–Legendre nodes, even in wavelength, and
//      seeded random perturbations of them; for each start the weights are the exact solution
//      of the equality-constrained weighted least-squares problem (variable projection: for
//      fixed nodes the colour is linear in the weights), the residual XYZ of each sample
//      weighted by the local CIEDE2000 metric tensor, so the quadratic form is ΔE00² to first
//      order.
//   2. Minimax by p-norm continuation: nodes and weights together minimise the log of the
//      p-norm of the linearised ΔE00 over the samples for p = 2, 4, …, 256 (L-BFGS, analytic
//      gradients; nodes through a softmax-of-gaps map that keeps them ordered, apart and inside
//      the range; weights through the projection onto Σw = white).
//   3. Polish: the epigraph form min t s.t. ΔE00_j ≤ t on an active set of samples, with the
//      true CIEDE2000, the spacing and the weight bounds as constraints and the white kept by the
//      weight projection (CCSA, Svanberg 2002, inside a trust region), the active set growing by
//      the samples each round's solution violates (an exchange method); a round is kept only
//      when it lowers the largest true ΔE00 on the whole design grid.
//   4. Starts 1-3 are the wavenumber, uniform and Gauss nodes; later starts hop from the best
//      solution so far (its node gaps perturbed by seeded noise, the continuation resumed at
//      p = 8). The best start by the true ΔE00 statistic on the design grid wins. The held-out
//      grid (thicknesses offset by half a step, angles between the design angles) is only reported.
//
// Deterministic: for a given specification and seed the result is bit-identical for any
// number of threads (per-block sums in a fixed order).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "colour/colorimetry.h"
#include "spectral/scheme.h"

namespace plateau::spectral {

struct DesignSpec {
    int nodes = 8;
    double thickness_min_nm = 0, thickness_max_nm = 1000;
    double angle_min_deg = 0, angle_max_deg = 60;
    /// Illuminant, observer and film index of the design (incoherent_above_nm is ignored).
    SchemeOptions options;
    /// Design grid: thickness step (0 = automatic: range/400 within [1, 5] nm) and angle step.
    double thickness_step_nm = 0;
    double angle_step_deg = 10;
    double min_spacing_nm = 4;
    /// |w_k,c| ≤ weight_bound · white_c.
    double weight_bound = 1;
    /// The statistic minimised: 100 = the maximum, otherwise this percentile (e.g. 99).
    double percentile = 100;
    /// Stop trying further starts once the statistic is at most this (0 = try every start).
    double target_dE00 = 0;
    std::uint64_t seed = 1;
    /// Starts of the multistart (the first three are the wavenumber, uniform and Gauss nodes).
    int starts = 6;
    /// Largest p of the continuation and iterations per stage.
    int max_p = 256;
    int iterations_per_stage = 400;
    /// Run the epigraph polish, in at most this many exchange rounds.
    bool polish = true;
    int polish_rounds = 30;
};

/// Throws plateau::Error for a specification out of its domain (names the option).
void validate(const DesignSpec& spec);

/// ΔE00 statistics over a grid (reflected and transmitted colour separately).
struct DesignStats {
    size_t count = 0;
    double max_R = 0, p99_R = 0, mean_R = 0;
    double max_T = 0;
    double max_at_nm = 0, max_at_deg = 0;  ///< where max_R is reached
    /// The design statistic: the percentile (or max) of max(ΔE00_R, ΔE00_T).
    double objective = 0;
};

struct DesignResult {
    std::vector<double> nodes_nm;
    std::vector<colour::XYZ> weights;
    DesignStats design_grid, held_out;
    std::string start;  ///< which start won ("wavenumber", "gauss", "uniform", "random 4", ...)
    long evaluations = 0;
    double seconds = 0;
    /// One line per start: its start kind and statistic.
    std::vector<std::string> log;
};

/// A progress line (the designer reports each start and stage).
using DesignProgress = std::function<void(const std::string& line)>;

/// Runs the designer.
DesignResult design_nodes(const DesignSpec& spec, const DesignProgress& progress = {});

/// The best weights for fixed nodes over the specification's design grid: the constrained
/// weighted least-squares start refined by the p-norm continuation in the weights alone
/// (nodes fixed). Used to carry a designed set to another illuminant or observer.
std::vector<colour::XYZ> fit_weights(std::span<const double> nodes_nm, const DesignSpec& spec);

/// ΔE00 statistics of a node set on the specification's design grid (held_out = false) or on its
/// held-out grid (thicknesses offset by half a step, angles midway between the design angles
/// plus the two ends).
DesignStats evaluate_design(std::span<const double> nodes_nm, std::span<const colour::XYZ> weights,
                            const DesignSpec& spec, bool held_out);

/// The reference colours of a design or held-out grid, computed once, for evaluating many node
/// sets or schemes on it.
class DesignGrid {
public:
    DesignGrid(const DesignSpec& spec, bool held_out);
    ~DesignGrid();
    DesignGrid(DesignGrid&&) noexcept;
    size_t size() const;
    DesignStats evaluate(std::span<const double> nodes_nm, std::span<const colour::XYZ> weights) const;
    /// Any scheme, through its film() (built with the specification's options).
    DesignStats evaluate(const Scheme& scheme) const;
    /// Per-point errors of a scheme: thickness, angle, ΔE00 reflected and transmitted.
    struct PointError {
        double thickness_nm, angle_deg, dE00_R, dE00_T;
    };
    std::vector<PointError> point_errors(const Scheme& scheme) const;

private:
    struct Impl;
    std::unique_ptr<Impl> m;
};

/// ΔE00 statistics of any scheme (make_scheme spec) on the design or held-out grid, under the
/// specification's illuminant, observer and index.
DesignStats evaluate_scheme_on_design(const std::string& scheme_spec, const DesignSpec& spec, bool held_out);

/// One line naming the optimisation method (stored in designed files).
std::string designer_method();

/// The thickness step of the design grid (resolves the automatic 0).
double design_thickness_step(const DesignSpec& spec);

/// Makes Σ_k w_k (summed in node order, in double) equal to `white` exactly, by correcting the
/// last node's weight of each channel (a change of the order of one rounding); returns false
/// when that does not converge.
bool make_white_exact(std::vector<colour::XYZ>& weights, const colour::XYZ& white);

}  // namespace plateau::spectral
