// Plateau — the film model: what every evaluator of a film needs to know about it (the batched
// kernel spectral/film_kernel.h, the scalar reference optics/thin_film.h, the per-film schemes
// and their tables), each quantity derived in one place (docs/design.md §1):
//   * the index n(λ) and the kind of the film (constant index, or dispersive: water, Cauchy);
//   * the optical path per nm of thickness, 2 n cos θt = 2 √((n − 1)(n + 1) + cos²θi), which is
//     also the number of fringes per nm of thickness per unit 1/λ: φ/2 = π · 2 n cos θt · d / λ;
//   * the Airy terms of the stable form T = A / (A + B sin²(φ/2)) per polarisation;
//   * the index at which tables over optical path are laid out (n at 550 nm).
// Room for more: a film that is not a lossless dielectric in air (an absorbing film, a coated
// film, another surrounding medium) is a new Kind with its terms derived here; the kernel
// dispatches on the kind (FilmNodes::kind) and the per-film schemes ask the model.
//
// Reference: M. Born & E. Wolf, Principles of Optics, 7th ed., §1.5.2 (Fresnel) and §7.6.1 (Airy
// sum of a plane-parallel plate); the stable form is derived in optics/thin_film.h.
#pragma once

#include <cmath>

#include "optics/compensated.h"
#include "optics/ior.h"

namespace plateau::optics {

/// 2 n cos θt = 2 √((n − 1)(n + 1) + cos²θi): the optical path per nm of film thickness (one
/// round trip, u = 2 n d cos θt) and the fringes per nm per unit 1/λ. (n − 1)(n + 1) has no
/// cancellation near n = 1 and nothing is divided by n.
inline double optical_path_per_nm(double cos_i, double n) {
    return 2.0 * std::sqrt((n - 1.0) * (n + 1.0) + cos_i * cos_i);
}

/// optical_path_per_nm in double-double (for the phase of thick films, where the integer part
/// is thrown away). (n − 1) is exact for n ∈ [1, 4) (Sterbenz); the rest is compensated.
inline DD optical_path_per_nm_dd(double cos_i, double n) {
    const DD np1 = two_sum(n, 1.0);
    const DD n2m1 = dd_mul(np1, n - 1.0);
    const DD c2 = two_prod(cos_i, cos_i);
    const DD r = dd_sqrt(dd_add(n2m1, c2));
    return {2.0 * r.hi, 2.0 * r.lo};
}

/// The Airy terms of one (cos θi, n): per polarisation T = A / (A + B sin²(φ/2)) and
/// R = B sin²(φ/2) / (A + B sin²(φ/2)), with (optics/thin_film.h)
///   A  = 4 cos²θi (n² − 1 + cos²θi)                 (= 4 n² cos²θi cos²θt, both polarisations)
///   Bs = (n² − 1)²
///   Bp = ((n² − 1)((n² + 1) cos²θi − 1) / n²)²
template <class Real>
struct AiryTerms {
    Real A, Bs, Bp;
};

/// The one derivation of the Airy terms, from the squares cos²θi, n² − 1 and n² (each caller
/// forms them in its own precision: per hit from n, or per node from the kernel's tables).
template <class Real>
inline AiryTerms<Real> airy_terms(Real ci2, Real n2m1, Real n2) {
    const Real dp = n2m1 * ((n2 + Real(1)) * ci2 - Real(1)) / n2;
    return {Real(4) * ci2 * (n2m1 + ci2), n2m1 * n2m1, dp * dp};
}

/// A film in air: its index model and what follows from it.
class FilmModel {
public:
    enum class Kind {
        ConstantIndex,   ///< one n for every wavelength: the Fresnel terms are computed once per hit
        DispersiveIndex  ///< n(λ): the Fresnel terms differ per wavelength
    };

    FilmModel(IorModel ior = IorModel::constant(1.33)) : m_ior(std::move(ior)) {}  // NOLINT: implicit by design

    Kind kind() const { return m_ior.dispersive() ? Kind::DispersiveIndex : Kind::ConstantIndex; }
    const IorModel& ior() const { return m_ior; }
    /// n(λ) at vacuum wavelength λ (nm).
    double index(double lambda_nm) const { return m_ior(lambda_nm); }
    /// The index at which tables over optical path are laid out (lut, adaptive:TOL, the
    /// viewer's table of `full`): n at 550 nm, the middle of the visible range. For a constant
    /// index it is that index.
    double table_index() const { return m_ior(kTableWavelength_nm); }
    static constexpr double kTableWavelength_nm = 550.0;

private:
    IorModel m_ior;
};

}  // namespace plateau::optics
