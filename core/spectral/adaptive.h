// Plateau — adaptive:TOL: per evaluation, the cheapest node set that keeps ΔE00 ≤ TOL against
// `full` (thin films need few nodes, thick films many, or the incoherent limit).
//
// How it chooses. The film's colour depends on (optical path u = 2 n₀ d cos θt, cos θi), so the
// (u, θ) plane is cut into cells (25 nm in u up to 2 µm, 100 nm to 10 µm, 500 nm to 40 µm, one
// cell beyond; 8 angle bands). At construction every cell is calibrated once: candidates are
// tried from the cheapest (the incoherent limit, then gaussN / wavenumberN for N = 3 … 320, then
// full) on sample points spaced ≤ 20 nm in u across the cell and at its angle edges and middle;
// the first whose largest ΔE00 (reflected and transmitted) stays ≤ 0.5·TOL is chosen for the
// cell. The factor 0.5 covers the points between samples; `plateau study sampling` verifies the
// bound on its own grid. Calibration tables are cached per options and tolerance.
#pragma once

#include <memory>
#include <vector>

#include "spectral/scheme.h"

namespace plateau::spectral {

class AdaptiveScheme final : public PerFilmScheme {
public:
    AdaptiveScheme(const SchemeOptions& options, double tolerance_dE00);
    std::string name() const override;
    FilmColourSP film_sp(double thickness_nm, double cos_i) const override;
    FilmColour film(double thickness_nm, double cos_i) const override;
    /// The scheme used for this evaluation.
    const Scheme& choose(double thickness_nm, double cos_i) const;
    double tolerance() const { return m_tol; }
    double nodes_for(double thickness_nm, double cos_i) const override {
        return static_cast<double>(choose(thickness_nm, cos_i).node_count());
    }
    std::optional<double> dE00_bound() const override { return m_tol; }

    struct Calibration;

private:
    double m_tol;
    double m_n0;
    std::shared_ptr<const Calibration> m_cal;
};

}  // namespace plateau::spectral
