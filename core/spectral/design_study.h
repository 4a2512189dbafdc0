// Plateau — studies of designed node sets:
//   * the minimal-N curve: for ΔE00 targets and design ranges 0–D, the smallest N the designer
//     reaches against the smallest N of each fixed family (uniformN, wavenumberN, gaussN), all
//     judged on the held-out grid of the range against the 1 nm reference;
//   * the validation of one designed set on what its design did not see: the held-out grid,
//     angles beyond the design range (to 85°), thicknesses beyond it, another illuminant and
//     observer (weights refitted, nodes kept), water dispersion, and stacks of 4 films with
//     averaged and tracked polarisation — each against the fixed families at the same N.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "spectral/designed.h"
#include "spectral/designer.h"

namespace plateau::spectral {

// ---- the minimal-N curve ------------------------------------------------------------------

struct CurveConfig {
    std::vector<double> targets{0.5, 1, 2};
    std::vector<double> ranges_nm{500, 1000, 2000, 5000, 10000};  ///< design ranges 0–D
    /// Everything but the node count and the thickness range (angles, options, grid, starts…).
    DesignSpec base;
    std::vector<std::string> families{"uniform", "wavenumber", "gauss"};
    int max_fixed_nodes = 512, max_designed_nodes = 160;
};

struct CurveResult;
/// Called after each range with the results so far (so a long run leaves its partial table).
using CurveRangeDone = std::function<void(const CurveResult& so_far)>;

/// The smallest N of one method that keeps the held-out max ΔE00 (reflected) ≤ target over 0–D;
/// nodes = −1 when none up to the method's limit does.
struct CurvePoint {
    double range_nm = 0, target = 0;
    std::string method;  ///< "designed", "uniform", "wavenumber", "gauss"
    int nodes = -1;
    double max_dE00 = 0;  ///< at that N (held-out grid)
};

/// One designer run of the search.
struct CurveDesign {
    double range_nm = 0;
    int nodes = 0;
    double design_max = 0, held_out_max = 0, seconds = 0;
    std::string start;
};

struct CurveResult {
    CurveConfig config;
    std::vector<CurvePoint> points;
    std::vector<CurveDesign> designs;
    double seconds = 0;
};

/// Runs the search: the fixed families by a scan over N (every N to 64, then every 2nd to 128
/// and every 4th beyond, the skipped N checked below a hit); the designer by a growing search
/// (+30 % per step from the N found for a larger target or a smaller range, at most the best
/// fixed family's N) then bisection, one designer run per tried N, cached across targets.
CurveResult run_design_curve(const CurveConfig& config, const DesignProgress& progress = {},
                             const CurveRangeDone& range_done = {});
std::string curve_json(const CurveResult& result);
std::string curve_csv(const CurveResult& result);
/// A Markdown table: rows D, columns target × method.
std::string curve_markdown(const CurveResult& result);

// ---- validation of a designed set --------------------------------------------------------

struct ValidationRow {
    std::string condition;  ///< e.g. "held-out grid", "angle 75 deg", "illuminant A (refitted)"
    std::string scheme;
    double max_dE00 = 0, p99_dE00 = 0;
    double max_at_nm = 0, max_at_deg = 0;
};

struct ValidationResult {
    std::string spec;  ///< "designed:NAME"
    DesignedSet set;
    double target = 0;
    std::vector<std::string> compared;  ///< the fixed families at the same N
    std::vector<ValidationRow> rows;
    /// Where the set stops holding the target: the largest angle (every angle up to it holds,
    /// checked every 5° to 85°), the largest thickness (checked beyond the range to 2D).
    double holds_to_deg = 0, holds_to_nm = 0;
    /// Beyond the range: max ΔE00 over the design angles at each thickness step (D to 2D).
    std::vector<std::pair<double, double>> beyond_thickness;  ///< (thickness, max ΔE00)
    double seconds = 0;
};

/// Validates a designed set (make_scheme spec "designed:…") against the target (> 0).
ValidationResult validate_designed_set(const std::string& spec, double target, const DesignProgress& progress = {});
std::string validation_json(const ValidationResult& result);
std::string validation_text(const ValidationResult& result);

}  // namespace plateau::spectral
