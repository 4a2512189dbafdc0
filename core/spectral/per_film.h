// Plateau — per-film integrated schemes (docs/design.md §3, family 2): each film's reflectance and
// transmittance are integrated to XYZ first, then composited in RGB by the renderer.
//
//   incoherent     the phase-averaged Airy sum, integrated exactly at 1 nm (no interference).
//   fourier        Belcour & Barla 2017: the Airy transmittance as a Fourier series in the
//                  phase, T(φ) = (1−q)/(1+q) · (1 + 2 Σ_m q^m cos mφ) with q = r² per
//                  polarisation, and each term integrated against the illuminant-weighted CMFs
//                  in closed form, using Gaussian fits of those CMFs in wavenumber.
//   fourier-table  the same series with the exact transforms C(v) = Σ_λ w(λ) cos(2π v/λ) of the
//                  1 nm weights, tabulated in v and interpolated (cubic Hermite).
//   lut            exact 1 nm integrals of Rs and Rp tabulated over optical path u = 2 n d cos θt
//                  and √cos θi, interpolated (Catmull–Rom in both). Plateau's one colour table:
//                  `plateau view --reference table` reads `full` from it too.
//
// Reference: L. Belcour, P. Barla, "A Practical Extension to Microfacet Theory for the Modeling
// of Varying Iridescence", ACM TOG 36(4) (SIGGRAPH 2017), §4 and supplemental; the Poisson-
// kernel series 1/|1 − q e^{iφ}|² = (1 + 2 Σ q^m cos mφ)/(1 − q²) (e.g. Born & Wolf §7.6.1).
#pragma once

#include <array>
#include <memory>
#include <vector>

#include "spectral/scheme.h"

namespace plateau::spectral {

/// One Gaussian lobe in wavenumber σ (nm⁻¹): amplitude·N(σ; mean, sigma).
struct GaussianLobe {
    double amplitude, mean_per_nm, sigma_per_nm;
};

/// Least-squares Gaussian fits of the illuminant-weighted CMFs as densities in wavenumber
/// (X: 3 lobes, Y: 2, Z: 2), amplitudes scaled so each channel's total is the white exactly.
std::array<std::vector<GaussianLobe>, 3> fit_weighted_cmfs(const SchemeOptions& options);

}  // namespace plateau::spectral
