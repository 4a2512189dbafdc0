// Plateau — `render.scheme = auto:TOL`: the cheapest scheme that keeps ΔE00 ≤ TOL over the
// scene's own range of film thickness and incidence.
//
// The range. Thickness: the films a probe of primary rays (a coarse grid over the image, every
// film hit along each ray — the renderer traces no other film hits, docs/design.md §6) meets,
// widened by 2 % and kept inside the thickness field's own bounds. Incidence: the angle below
// which 99 % of those hits lie (silhouettes reach 90°, but only a sliver of the image does; the
// share beyond is reported).
//
// The choice. Candidates from the fewest nodes up: the shipped designed sets (when the scene's
// illuminant and observer are theirs), wavenumberN, uniformN and gaussN for N = 4 … 256, and
// full. Each is checked against the 1 nm reference on a grid over the range (2.5 nm × 5°, the
// designer's grid, which reaches the range's largest optical path at every angle); the first
// whose largest ΔE00 (reflected or transmitted) is ≤ TOL is chosen. At equal N a designed set
// comes first, then wavenumber, uniform, Gauss.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "render/camera.h"
#include "render/renderer.h"
#include "spectral/scheme.h"

namespace plateau::render {

struct SceneFilmRange {
    double thickness_min_nm = 0, thickness_max_nm = 0;  ///< the range the choice covers
    double probe_min_nm = 0, probe_max_nm = 0;          ///< what the probe saw
    double field_min_nm = 0, field_max_nm = 0;          ///< the thickness field's bounds
    double angle_max_deg = 0;                           ///< the range's largest incidence (99 % of hits)
    double angle_largest_deg = 0;                       ///< the largest incidence the probe saw
    double share_beyond = 0;                            ///< hits above angle_max_deg
    int probe_width = 0, probe_height = 0;
    long hits = 0;
};

/// Probes the scene: `probe_width` columns (rows in the camera's aspect ratio).
SceneFilmRange probe_film_range(const CameraSettings& camera, const FilmScene& scene, double field_min_nm,
                                double field_max_nm, int probe_width = 160);

struct AutoChoice {
    std::string spec;  ///< the chosen scheme
    size_t nodes = 0;
    double max_dE00 = 0;  ///< its largest ΔE00 over the range
    /// Cheaper candidates and their largest ΔE00 (the last few before the chosen one).
    std::vector<std::pair<std::string, double>> rejected;
    size_t candidates_tried = 0;
    /// One paragraph: what was chosen and why.
    std::string explanation;
};

/// True for "auto:TOL".
bool is_auto_scheme(std::string_view spec);
/// TOL of "auto:TOL" (in [0.01, 50]); errors name `what`.
double parse_auto_tolerance(std::string_view spec, std::string_view what);

/// The cheapest candidate keeping ΔE00 ≤ tol over the range, under the scene's options.
AutoChoice choose_scheme_for_range(const SceneFilmRange& range, double tol, const spectral::SchemeOptions& options);

}  // namespace plateau::render
