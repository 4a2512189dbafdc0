// Plateau — the sampling study: every scheme against the 1 nm reference (`full`) over a
// thickness × angle grid, optionally through a stack of K films in series, with ΔE00 summaries
// per thickness band and angle, thresholds, and the measured time per evaluation.
//
// Composition through a stack is the renderer's (docs/design.md §3, §6), done by the scheme's
// film-stack accumulator (spectral/film_stack.h) lit by the scheme's white in every direction:
// walking the films front to back, L += τ ⊙ R_f and τ ⊙= T_f; the reflected colour is L and the
// transmitted colour τ.
//   * spectral-path schemes compose per node (τ, L per wavelength node; a stochastic scheme
//     draws its nodes once per evaluation and carries them through every film);
//   * per-film schemes compose in RGB (white-balanced linear sRGB factors of each film);
//   * `polarisation = averaged` (the paper) averages s and p at every film; `tracked` carries
//     τ_s and τ_p separately and averages only the result.
// The reference is `full` composed per node in the same polarisation mode, with the same
// options except that it never takes the incoherent shortcut.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "colour/colorimetry.h"
#include "common/statistics.h"
#include "spectral/film_stack.h"
#include "spectral/scheme.h"

namespace plateau::spectral {

struct StudyPoint {
    double thickness_nm = 0, angle_deg = 0;
    colour::XYZ R, T;
    double dE00_R = 0, dE00_T = 0;
};

struct StudyConfig {
    std::vector<std::string> schemes;  ///< specs (make_scheme); `full` is always the reference
    std::vector<double> thicknesses_nm;
    std::vector<double> angles_deg;
    int stack = 1;  ///< films in series (the first has the grid thickness)
    Polarisation polarisation = Polarisation::Averaged;
    SchemeOptions options;
    /// The other K − 1 films: thickness uniform in [stack_min_nm, stack_max_nm], seeded.
    double stack_min_nm = 0, stack_max_nm = 1500;
    std::uint64_t stack_seed = 1;
    int timing_repeats = 5;  ///< the time per evaluation is the median of these
    /// Distributed runs (MPI): this process evaluates only the grid points i with
    /// i % parts == part, then `combine` completes the points (e.g. gathers them from every
    /// process); timing is skipped where measure_time is false.
    int part = 0, parts = 1;
    std::function<void(std::vector<StudyPoint>&)> combine;
    bool measure_time = true;
};

/// The thickness bands of the summaries: 0–300, 300–1000, 1000–2000, 2000–5000 nm (and
/// ">5000" when the grid goes beyond).
struct Band {
    std::string name;
    double lo_nm, hi_nm;
};
const std::vector<Band>& study_bands();

/// For each ΔE00 level: the first and last thickness (at one angle) where the scheme's ΔE00 of
/// the reflected colour is ≥ the level (absent when it never is).
struct Thresholds {
    std::map<double, double> first_above_nm, last_above_nm;
};

/// ΔE00 summaries (common/statistics.h: nearest-rank percentiles; max_at is the thickness of the
/// maximum, nm).
struct SchemeSummary {
    DeltaEStats all;
    std::map<std::string, DeltaEStats> bands;  ///< by band name
    std::map<double, DeltaEStats> angles;      ///< by angle (deg)
};

struct SchemeResult {
    std::string name;
    Family family = Family::SpectralPath;
    size_t node_count = 0;            ///< nodes of the scheme (0 for per-film schemes)
    double nodes_per_evaluation = 0;  ///< nodes evaluated per film (mean, for adaptive:TOL)
    std::vector<StudyPoint> points;   ///< angle-major, then thickness
    SchemeSummary dE00_R, dE00_T;
    std::map<double, Thresholds> thresholds;  ///< by angle
    double time_ns_per_evaluation = 0;        ///< median of the repeats
    std::vector<double> time_ns_repeats;
    double tolerance = -1;  ///< adaptive:TOL's bound (−1: none)
};

struct StudyResult {
    StudyConfig config;
    colour::XYZ white;
    std::string method;
    std::vector<StudyPoint> reference;  ///< full
    std::vector<SchemeResult> schemes;
    /// ΔE00 of full with polarisation tracked against full averaged (reflected colour).
    SchemeSummary polarisation_difference;
};

/// The ΔE00 levels of the thresholds.
const std::vector<double>& threshold_levels();

/// Runs the study. Values are computed in parallel; timings on one thread.
StudyResult run_sampling_study(const StudyConfig& config);

/// CSV with the columns
/// scheme,family,thickness_nm,angle_deg,X_R,Y_R,Z_R,X_T,Y_T,Z_T,dE00_R,dE00_T
std::string study_csv(const StudyResult& result);
/// The JSON summary (keys in docs/schemes.md).
std::string study_json(const StudyResult& result);

}  // namespace plateau::spectral
