// Plateau — thin-film optics of a free-standing soap film (air | film | air).
//
// Conventions:
//   * Lengths in nm (thickness_nm, lambda_nm = vacuum wavelength). Angles enter as cosines
//     (cos_i = cos θi in air, cos_t = cos θt in the film). Relative index n = n_film / n_air ≥ 1.
//   * Everything is templated on the real type (float and double are both used); all
//     intermediate results stay finite over the whole physical domain
//     cos_i ∈ [0, 1], n ≥ 1, thickness_nm ≥ 0, lambda_nm > 0.
//
// Physics (docs/design.md §1). Reference: M. Born & E. Wolf, Principles of Optics, 7th ed., §1.5.2
// (Fresnel) and §7.6.1 (Airy sum of a plane-parallel plate); F. J. Almgren & J. M. Sullivan,
// "Visualization of soap bubble geometries", Leonardo 25(3/4), 1992 (orig. 1990).
//
//   r_s = (cos_i − n cos_t)/(cos_i + n cos_t),   r_p = (n cos_i − cos_t)/(n cos_i + cos_t)
//   φ   = 4π n d cos_t / λ                        (round-trip phase)
//   T   = (1 − r²)² / ((1 − r²)² + 4 r² sin²(φ/2)),  R = 1 − T        (per polarisation)
//
// NOTE — the paper's misprint. The 1990 paper prints T = 1 − t⁴/(t⁴ + 2(1−t²)(1−cos φ)).
// That expression is R, not T: at d = 0 (φ = 0) it gives 0, whereas a film of zero thickness
// transmits everything. Plateau implements the correct Airy transmittance above.
//
// Numerically stable form used here. Writing a, b for the two terms of each Fresnel ratio
// (s: a = cos_i, b = n cos_t; p: a = n cos_i, b = cos_t), 1 − r² = 4ab/(a+b)² and
// r² = (a−b)²/(a+b)², so multiplying numerator and denominator by (a+b)⁴/4:
//   T = 4a²b² / (4a²b² + (a²−b²)² sin²(φ/2)),   with 4a²b² = 4 n² cos_i² cos_t² for s and p,
//   s:  a² − b² = cos_i² − n² cos_t²           = −(n² − 1)
//   p:  a² − b² = n² cos_i² − cos_t² = (n² − 1)((n² + 1) cos_i² − 1) / n²
// Both differences are exact algebraic identities (n² cos_t² = n² − sin²θi), so there is no
// cancellation at grazing incidence, none near n = 1, and no division by cos θi. R is computed
// as its own quotient (not 1 − T) so that small reflectances keep full relative precision.
// The only 0/0 is "no film at all" (n = 1, or d = 0 at exactly grazing incidence), where the
// physical limit T = 1, R = 0 is returned.
#pragma once

#include <cmath>
#include <numbers>
#include <type_traits>

#include "optics/compensated.h"
#include "optics/film_model.h"

namespace plateau::optics {

/// Cosine of the refraction angle inside the film, cos θt = sqrt(n² − sin²θi)/n.
/// \param cos_i cosine of the incidence angle in air, in [0, 1]
/// \param n     relative index of the film, ≥ 1 (so there is no total internal reflection)
template <class Real>
inline Real cos_refracted(Real cos_i, Real n) {
    // n² − sin²θi = (n − 1)(n + 1) + cos²θi: no cancellation for n near 1.
    return std::sqrt((n - Real(1)) * (n + Real(1)) + cos_i * cos_i) / n;
}

/// Fresnel amplitude reflection coefficients air → film, written with the cosines directly
/// (never dividing by cos θi, which vanishes at grazing incidence).
template <class Real>
struct FresnelAmplitudes {
    Real r_s;  ///< s (TE) amplitude reflection coefficient, in [−1, 0]
    Real r_p;  ///< p (TM) amplitude reflection coefficient, in [−1, 1]
};

template <class Real>
inline FresnelAmplitudes<Real> fresnel_amplitudes(Real cos_i, Real n) {
    const Real cos_t = cos_refracted(cos_i, n);
    const Real s_num = cos_i - n * cos_t, s_den = cos_i + n * cos_t;
    const Real p_num = n * cos_i - cos_t, p_den = n * cos_i + cos_t;
    return {s_num / s_den, p_num / p_den};
}

/// Reflectance and transmittance of the film for s and p polarisation (no absorption, so
/// R + T = 1 per polarisation, to rounding). Unpolarised values are the means.
template <class Real>
struct FilmRT {
    Real Rs, Rp, Ts, Tp;
    Real R() const { return Real(0.5) * (Rs + Rp); }
    Real T() const { return Real(0.5) * (Ts + Tp); }
};

/// The per-evaluation constants of one (n, θi) pair: everything except the phase.
/// Computed once per ray hit; the per-wavelength work is then a handful of flops.
///
/// Precision: the phase is always carried in double, whatever Real is. A float phase loses
/// about 1e-7 of its value, i.e. 1e-3 of a fringe at 10 µm, which moves R by far more than
/// float's own rounding; in double the fringe position is exact to ~1e-12 for every d ≤ 1 mm.
template <class Real>
struct FilmConstants {
    Real A;                 ///< 4 n² cos_i² cos_t² (common numerator of T_s and T_p)
    Real Bs;                ///< (n² − 1)²                             — multiplies sin²(φ/2) for s
    Real Bp;                ///< ((n² − 1)((n² + 1) cos_i² − 1) / n²)²  — for p
    double fringes_per_nm;  ///< 2 n cos_t: φ/2 = π · fringes_per_nm · d / λ

    static FilmConstants make(Real cos_i, Real n) {
        const AiryTerms<Real> t = airy_terms<Real>(cos_i * cos_i, (n - Real(1)) * (n + Real(1)), n * n);
        return {t.A, t.Bs, t.Bp, optical_path_per_nm(double(cos_i), double(n))};
    }
};

/// sin²(π x) for a phase x given in double, evaluated in Real after exact range reduction to
/// [−1/2, 1/2] (x − nearest integer is exact in binary floating point).
template <class Real>
inline Real sin2_pi(double x) {
    const Real f = Real(x - std::nearbyint(x));
    const Real s = std::sin(std::numbers::pi_v<Real> * f);
    return s * s;
}

/// Airy R and T from the constants and sin²(φ/2). Safe for every input of the domain.
template <class Real>
inline FilmRT<Real> film_rt_from_sin2(const FilmConstants<Real>& c, Real sin2_half_phase) {
    const Real bs = c.Bs * sin2_half_phase, bp = c.Bp * sin2_half_phase;
    const Real ds = c.A + bs, dp = c.A + bp;
    FilmRT<Real> out;
    // ds == 0 only when A == 0 and bs == 0: "no film" (n = 1, or d = 0 at grazing) → T = 1.
    out.Rs = ds > Real(0) ? bs / ds : Real(0);
    out.Ts = ds > Real(0) ? c.A / ds : Real(1);
    out.Rp = dp > Real(0) ? bp / dp : Real(0);
    out.Tp = dp > Real(0) ? c.A / dp : Real(1);
    return out;
}

/// Coherent (Airy) reflectance and transmittance of a film of thickness d at vacuum
/// wavelength λ, for light arriving from air at cos θi.
/// \param thickness_nm film thickness d ≥ 0
/// \param cos_i        cosine of the angle of incidence in air, in [0, 1]
/// \param n            relative index of refraction, ≥ 1
/// \param lambda_nm    vacuum wavelength λ > 0
/// In double the phase is computed in double-double (optics/compensated.h), so that R and T
/// stay within ~1e-15 of exact up to d = 1 mm; in float it is carried in double.
template <class Real>
inline FilmRT<Real> thin_film(Real thickness_nm, Real cos_i, Real n, Real lambda_nm) {
    const auto c = FilmConstants<Real>::make(cos_i, n);
    // Exactly grazing (A = 0): any film reflects everything; the phase of a subnormal d would
    // underflow and read as "no film".
    if (cos_i == Real(0) && thickness_nm > Real(0) && n > Real(1)) return {Real(1), Real(1), Real(0), Real(0)};
    // φ/2 = 2π n d cos_t / λ  ⇒  sin²(φ/2) = sin²(π · 2 n cos_t · d / λ).
    if constexpr (std::is_same_v<Real, double>) {
        if (!(thickness_nm > 0)) return film_rt_from_sin2(c, 0.0);
        const DD x = dd_mul(dd_mul(optical_path_per_nm_dd(cos_i, n), thickness_nm), dd_reciprocal(lambda_nm));
        const double s = std::sin(std::numbers::pi * dd_frac(x));
        return film_rt_from_sin2(c, s * s);
    } else {
        return film_rt_from_sin2(c, sin2_pi<Real>(c.fringes_per_nm * double(thickness_nm) / double(lambda_nm)));
    }
}

/// Incoherent limit (phase-averaged Airy sum), per polarisation:
///   R = 2r²/(1 + r²) = (a − b)²/(a² + b²),  T = (1 − r²)/(1 + r²) = 2ab/(a² + b²).
/// Reference: equals the average of the Airy R over φ (Born & Wolf §7.6.1); also the
/// "ThinDielectric" multiple-bounce sum R + T²R/(1 − R²) of pbrt-v4 / Mitsuba, applied per
/// polarisation (applying it to the unpolarised R is 2–5 % high at 45–60°).
template <class Real>
inline FilmRT<Real> thin_film_incoherent(Real cos_i, Real n) {
    const Real cos_t = cos_refracted(cos_i, n);
    // q = a² + b² vanishes only for n = 1 at exactly grazing incidence: no film, T = 1.
    const auto one = [](Real a, Real b, Real& R, Real& T) {
        const Real q = a * a + b * b;
        R = q > Real(0) ? (a - b) * (a - b) / q : Real(0);
        T = q > Real(0) ? Real(2) * a * b / q : Real(1);
    };
    FilmRT<Real> out;
    one(cos_i, n * cos_t, out.Rs, out.Ts);
    one(n * cos_i, cos_t, out.Rp, out.Tp);
    return out;
}

/// Brewster angle θB = atan(n) (radians): Rp = 0 there for every thickness.
template <class Real>
inline Real brewster_angle_rad(Real n) {
    return std::atan(n);
}

}  // namespace plateau::optics
