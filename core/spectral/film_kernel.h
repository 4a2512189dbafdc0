// Plateau — the batched thin-film kernel: one film hit (cos θi, thickness d) evaluated at many
// wavelength nodes at once, into caller-provided arrays. The study, the benchmarks and the
// renderer all call this one kernel.
//
// Layout and speed (docs/design.md §7):
//   * Per-hit constants (the Fresnel terms A, Bs, Bp at cos θi and 2 n cos θt) are computed once
//     per call when the index is constant; with a dispersive index they are computed per node
//     from per-node tables (still no transcendental per node except one sqrt).
//   * Per node the work is: phase x_k = (2 n cos θt d) · (1/λ_k), exact range reduction
//     x − rint(x), a polynomial sin(π f), and the two Airy quotients. The loops are plain
//     structure-of-arrays loops that g++ -O3 auto-vectorises (AVX2 with -march=x86-64-v3).
//   * Nodes evenly spaced in wavenumber (σ_k = σ₀ + kΔσ) with a constant index have phases in
//     arithmetic progression: sin(π x_k) follows from a rotation recurrence, 32 interleaved
//     lanes wide, instead of one sin per node (KernelSettings::recurrence; used from 128 nodes,
//     below that the 33 start values cost more than they save).
//
// Precision: Real = float evaluates the Fresnel terms and sin in float but carries the phase in
// double (float phase would be off by 10⁻³ fringe at 10 µm). Real = double carries the phase in
// double-double (optics/compensated.h), so R and T are within ~10⁻¹⁵ of exact for every d ≤ 1 mm.
//
// sin(π f) on f ∈ [−1/2, 1/2]: odd Taylor polynomial of degree 13 (float) or 21 (double) in
// Horner form; truncation error (π/2)^15/15! ≈ 7e-10 resp. (π/2)^23/23! ≈ 1e-18, below the
// rounding of each type. The range reduction is exact (Cody & Waite style with an exact
// integer part; Reference: J.-M. Muller, "Elementary Functions: Algorithms and Implementation",
// 3rd ed., Birkhäuser 2016, ch. 11).
//
// Reference for the optics: optics/thin_film.h (stable Airy form, Born & Wolf §7.6.1).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "optics/film_model.h"

namespace plateau::spectral {

/// Per-node tables of a node set for one film model, structure of arrays. Build once per scheme.
struct FilmNodes {
    std::vector<double> lambda_nm;
    std::vector<double> inv_lambda_hi, inv_lambda_lo;  ///< 1/λ (nm⁻¹) as a double-double
    std::vector<double> n;                             ///< film index at each node
    std::vector<double> n2m1;                          ///< (n − 1)(n + 1) at each node
    /// How the kernel evaluates these nodes: ConstantIndex when every n is equal (the Fresnel
    /// terms once per hit), DispersiveIndex otherwise (per node).
    optics::FilmModel::Kind kind = optics::FilmModel::Kind::ConstantIndex;
    bool constant_ior() const { return kind == optics::FilmModel::Kind::ConstantIndex; }
    /// Nodes in arithmetic progression of wavenumber: 1/λ_k = sigma0 + k·dsigma (nm⁻¹).
    bool even_wavenumber = false;
    double sigma0_per_nm = 0, dsigma_per_nm = 0;

    size_t size() const { return lambda_nm.size(); }
    /// Tables for nodes λ_k and a film model.
    static FilmNodes make(std::span<const double> lambda_nm, const optics::FilmModel& film);
    /// Tables for nodes with explicit per-node indices.
    static FilmNodes make(std::span<const double> lambda_nm, std::span<const double> n);
    /// The subset at the given node indices (e.g. a hero-wavelength draw), into `out`
    /// (reusing its storage: no allocation once warm).
    void gather(std::span<const std::uint32_t> indices, FilmNodes& out) const;
};

/// Caller-provided outputs, one value per node each.
template <class Real>
struct FilmRTArrays {
    Real* Rs;
    Real* Rp;
    Real* Ts;
    Real* Tp;
};

/// The recurrence is used from this many nodes on (below, its 33 start values cost more).
inline constexpr size_t kRecurrenceMinNodes = 128;

struct KernelSettings {
    /// Films at least this thick (nm) take the incoherent (phase-averaged) limit; < 0 = off.
    double incoherent_above_nm = -1;
    /// Use the rotation recurrence when the nodes are even in wavenumber and n is constant.
    bool recurrence = true;
};

/// Rs, Rp, Ts, Tp at every node of `nodes` for a film of thickness d seen at cos θi.
/// \param cos_i in [0, 1]; \param thickness_nm ≥ 0. Every output is finite and in [0, 1].
template <class Real>
void film_kernel_sp(const FilmNodes& nodes, double thickness_nm, Real cos_i, FilmRTArrays<Real> out,
                    const KernelSettings& settings = {});

/// Unpolarised R = (Rs + Rp)/2 and T = (Ts + Tp)/2 at every node (one polarisation is
/// evaluated when s and p coincide, i.e. at normal incidence).
template <class Real>
void film_kernel(const FilmNodes& nodes, double thickness_nm, Real cos_i, Real* R, Real* T,
                 const KernelSettings& settings = {});

extern template void film_kernel_sp<float>(const FilmNodes&, double, float, FilmRTArrays<float>, const KernelSettings&);
extern template void film_kernel_sp<double>(const FilmNodes&, double, double, FilmRTArrays<double>,
                                            const KernelSettings&);
extern template void film_kernel<float>(const FilmNodes&, double, float, float*, float*, const KernelSettings&);
extern template void film_kernel<double>(const FilmNodes&, double, double, double*, double*, const KernelSettings&);

/// sin²(π f) for f ∈ [−1/2, 1/2] by the kernel's polynomial (exposed for tests).
float sin2_pi_poly(float f);
double sin2_pi_poly(double f);

}  // namespace plateau::spectral
