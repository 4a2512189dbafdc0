// Plateau — designed node sets: wavelength nodes with per-channel (X, Y, Z) weights optimised
// for thin films (spectral/designer.h), as a spectral-path scheme `designed:NAME|FILE.json`.
//
// Where a set comes from:
//   * `designed:FILE.json` (any spec containing '/' or ending in ".json") reads that file;
//   * `designed:NAME` is a set shipped in data/designed/NAME.json, compiled into the program
//     (so it works from any directory); a NAME that is not shipped but is an existing file is
//     read as a file.
//
// The file (JSON, written by `plateau design nodes`):
//   { "format": "plateau designed node set", "version": 1,
//     "nodes_nm": [λ_1, …, λ_N],                     ascending, inside [380, 780], distinct
//     "weights": {"X": [...], "Y": [...], "Z": [...]},  N finite numbers each, the illuminant included
//     "design": {"illuminant", "observer", "ior", "polarisation", "thickness_nm": [min, max],
//                "angles_deg": [min, max], "thickness_step_nm", "angle_step_deg",
//                "min_spacing_nm", "weight_bound", "percentile", "seed", "starts", "optimiser"},
//     "achieved": {"design_grid": {...}, "held_out": {...}}   (ΔE00 statistics, informative)
//     "description", "command", "plateau_version" (informative) }
// Required: format, version, nodes_nm, weights.X/Y/Z, design.illuminant, design.observer,
// design.thickness_nm, design.angles_deg. The weights must integrate a constant spectrum to the
// white of the design's illuminant and observer (Σ_k w_k = white, to 1e-12 relative) and be
// bounded (|w_k,c| ≤ 100 · white_c). Every violation is a plateau::Error naming the file and the key.
//
// With the design's illuminant and observer the scheme uses the file's weights verbatim (bit for
// bit). With another illuminant or observer it keeps the nodes and refits the weights for the
// requested ones over the file's design range (spectral::fit_weights; cached). The film index
// never changes the weights: a dispersive index is evaluated per node by the kernel.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "colour/colorimetry.h"
#include "spectral/scheme.h"

namespace plateau::spectral {

/// ΔE00 statistics a designer run recorded (informative; not needed to build the scheme).
struct DesignedStats {
    double max_R = -1, p99_R = -1, mean_R = -1, max_T = -1;
    double max_at_nm = -1, max_at_deg = -1;
    size_t count = 0;
};

struct DesignedSet {
    std::vector<double> nodes_nm;
    std::vector<colour::XYZ> weights;
    // What it was designed for.
    std::string illuminant = "D65", observer = "1931", ior = "1.33", polarisation = "averaged";
    double thickness_min_nm = 0, thickness_max_nm = 1000;
    double angle_min_deg = 0, angle_max_deg = 60;
    double thickness_step_nm = 0, angle_step_deg = 10, min_spacing_nm = 4, weight_bound = 1, percentile = 100;
    std::uint64_t seed = 1;
    int starts = 0;
    std::string optimiser;
    // What it achieved, and where it came from.
    DesignedStats design_grid, held_out;
    std::string description, command, plateau_version;
};

struct DesignSpec;  // spectral/designer.h

/// The DesignSpec a designed set was made with (range, grid, percentile, seed, options) under
/// its own settings: what a validation re-runs and what a refit under other options starts from.
DesignSpec design_spec_of(const DesignedSet& set);

/// Parses and validates a designed set (`filename` names it in errors).
DesignedSet parse_designed_set(const std::string& json_text, const std::string& filename);
/// The JSON text of a set; parse_designed_set(designed_set_json(s)) gives s back exactly.
std::string designed_set_json(const DesignedSet& set);
/// Reads a shipped set by name or a file (see the header comment); `what` names the option.
DesignedSet load_designed_set(std::string_view name_or_path, std::string_view what);
/// Names of the shipped sets (data/designed/*.json), sorted.
std::vector<std::string> shipped_designed_sets();

/// The white a set's weights must integrate to (its design illuminant and observer).
colour::XYZ designed_white(const DesignedSet& set);

class DesignedScheme final : public SpectralPathScheme {
public:
    /// \param source the NAME or FILE of the spec (its name() is "designed:" + source).
    DesignedScheme(const SchemeOptions& options, std::string source, DesignedSet set);
    std::string name() const override { return "designed:" + m_source; }
    const DesignedSet& set() const { return m_set; }
    /// True when the weights were refitted for an illuminant/observer other than the design's.
    bool refitted() const { return m_refitted; }

private:
    static std::vector<colour::XYZ> weights_for(const SchemeOptions& o, const DesignedSet& set, bool& refitted);
    DesignedScheme(const SchemeOptions& options, std::string source, DesignedSet set, std::vector<colour::XYZ> w,
                   bool refitted);
    std::string m_source;
    DesignedSet m_set;
    bool m_refitted = false;
};

}  // namespace plateau::spectral
