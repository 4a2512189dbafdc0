// Plateau — double-double ("compensated") arithmetic for the few places where a double result
// must be accurate to far better than one double rounding: the interference phase of thick
// films, whose integer part is thrown away (range reduction), so its absolute error is what
// matters. At d = 1 mm, λ = 200 nm, n = 3 the phase is 3·10⁴ fringes; one double rounding is
// then 3·10⁻¹² fringes and moves R by ~10⁻¹¹, above the 10⁻¹² the stress test asks of double.
//
// Reference: T. J. Dekker, "A floating-point technique for extending the available precision",
// Numer. Math. 18, 224–242 (1971) (two_sum, two_prod, mul, div, sqrt); Y. Hida, X. S. Li,
// D. H. Bailey, "Algorithms for quad-double precision floating point arithmetic", ARITH-15
// (2001) (the FMA form of two_prod). Requires round-to-nearest and no -ffast-math.
#pragma once

#include <cmath>

namespace plateau::optics {

/// An unevaluated sum hi + lo with |lo| ≤ ulp(hi)/2.
struct DD {
    double hi = 0, lo = 0;
};

/// a + b = s + e exactly (Knuth's branch-free two-sum).
inline DD two_sum(double a, double b) {
    const double s = a + b;
    const double bb = s - a;
    const double e = (a - (s - bb)) + (b - bb);
    return {s, e};
}

/// a · b = p + e exactly (with a fused multiply-add).
inline DD two_prod(double a, double b) {
    const double p = a * b;
    return {p, std::fma(a, b, -p)};
}

/// (hi + lo) · b, relative error ≈ 2⁻¹⁰⁴.
inline DD dd_mul(DD a, double b) {
    const DD p = two_prod(a.hi, b);
    const double lo = std::fma(a.lo, b, p.lo);
    const double s = p.hi + lo;
    return {s, lo - (s - p.hi)};
}

inline DD dd_mul(DD a, DD b) {
    const DD p = two_prod(a.hi, b.hi);
    const double lo = std::fma(a.hi, b.lo, std::fma(a.lo, b.hi, p.lo));
    const double s = p.hi + lo;
    return {s, lo - (s - p.hi)};
}

inline DD dd_add(DD a, DD b) {
    const DD s = two_sum(a.hi, b.hi);
    const double lo = s.lo + a.lo + b.lo;
    const double h = s.hi + lo;
    return {h, lo - (h - s.hi)};
}

/// 1 / b as a double-double (one Newton correction of the double quotient).
inline DD dd_reciprocal(double b) {
    const double q = 1.0 / b;
    const double r = std::fma(-q, b, 1.0);  // exact residual 1 − q b
    return {q, r / b};
}

/// √a for a double-double a ≥ 0 (one Newton step on the double square root).
/// Branch-free (selects only), so that loops calling it vectorise.
inline DD dd_sqrt(DD a) {
    const bool pos = a.hi > 0;
    const double s = std::sqrt(pos ? a.hi : 1.0);
    const DD s2 = two_prod(s, s);
    const double r = ((a.hi - s2.hi) - s2.lo) + a.lo;  // a − s², accurate to 2⁻¹⁰⁴ a
    const double c = r / (2.0 * s);
    const double h = s + c;
    return {pos ? h : 0.0, pos ? c - (h - s) : 0.0};
}

/// The fractional part f = x − nearest integer of a double-double x, as a double in
/// [−1/2, 1/2] (to rounding). hi − rint(hi) is exact (Sterbenz), so only lo is added.
inline double dd_frac(DD x) { return (x.hi - std::nearbyint(x.hi)) + x.lo; }

}  // namespace plateau::optics
