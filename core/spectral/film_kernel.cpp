#include "spectral/film_kernel.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "common/error.h"
#include "optics/compensated.h"
#include "optics/thin_film.h"

namespace plateau::spectral {

using optics::DD;

FilmNodes FilmNodes::make(std::span<const double> lambda_nm, const optics::FilmModel& film) {
    std::vector<double> n;
    n.reserve(lambda_nm.size());
    for (double l : lambda_nm) n.push_back(film.index(l));
    return make(lambda_nm, n);
}

FilmNodes FilmNodes::make(std::span<const double> lambda_nm, std::span<const double> n) {
    PLATEAU_CHECK(lambda_nm.size() == n.size());
    FilmNodes f;
    const size_t N = lambda_nm.size();
    f.lambda_nm.assign(lambda_nm.begin(), lambda_nm.end());
    f.n.assign(n.begin(), n.end());
    f.inv_lambda_hi.resize(N);
    f.inv_lambda_lo.resize(N);
    f.n2m1.resize(N);
    bool constant = true;
    for (size_t k = 0; k < N; ++k) {
        PLATEAU_CHECK(lambda_nm[k] > 0 && n[k] >= 1);
        const DD r = optics::dd_reciprocal(lambda_nm[k]);
        f.inv_lambda_hi[k] = r.hi;
        f.inv_lambda_lo[k] = r.lo;
        f.n2m1[k] = (n[k] - 1.0) * (n[k] + 1.0);
        constant = constant && n[k] == n[0];
    }
    f.kind = constant ? optics::FilmModel::Kind::ConstantIndex : optics::FilmModel::Kind::DispersiveIndex;
    // Even in wavenumber: 1/λ_k − (σ₀ + kΔσ) below 1e-15 relative for every node.
    if (N >= 3) {
        const double s0 = f.inv_lambda_hi[0], ds = (f.inv_lambda_hi[N - 1] - s0) / static_cast<double>(N - 1);
        bool even = ds != 0;
        for (size_t k = 0; k < N && even; ++k)
            even = std::abs(f.inv_lambda_hi[k] - (s0 + ds * static_cast<double>(k))) <= 4e-15 * std::abs(s0);
        f.even_wavenumber = even;
        f.sigma0_per_nm = s0;
        f.dsigma_per_nm = ds;
    }
    return f;
}

void FilmNodes::gather(std::span<const std::uint32_t> idx, FilmNodes& out) const {
    const size_t N = idx.size();
    out.lambda_nm.resize(N);
    out.inv_lambda_hi.resize(N);
    out.inv_lambda_lo.resize(N);
    out.n.resize(N);
    out.n2m1.resize(N);
    out.kind = kind;
    out.even_wavenumber = false;
    for (size_t k = 0; k < N; ++k) {
        const size_t i = idx[k];
        PLATEAU_DCHECK(i < size());
        out.lambda_nm[k] = lambda_nm[i];
        out.inv_lambda_hi[k] = inv_lambda_hi[i];
        out.inv_lambda_lo[k] = inv_lambda_lo[i];
        out.n[k] = n[i];
        out.n2m1[k] = n2m1[i];
    }
}

namespace {

/// Taylor coefficients of sin(π f) = f Σ c_k f^{2k}, computed at compile time in long double.
template <class Real, int K>
struct SinPiCoefficients {
    Real c[K];
    constexpr SinPiCoefficients() : c{} {
        long double t = std::numbers::pi_v<long double>;
        const long double pi2 = t * t;
        for (int k = 0; k < K; ++k) {
            c[k] = static_cast<Real>(t);
            t *= -pi2 / static_cast<long double>((2 * k + 2) * (2 * k + 3));
        }
    }
};
template <class Real>
struct SinPi;
template <>
struct SinPi<float> {
    static constexpr int K = 7;  // degree 13
    static constexpr SinPiCoefficients<float, K> coeffs{};
};
template <>
struct SinPi<double> {
    static constexpr int K = 11;  // degree 21
    static constexpr SinPiCoefficients<double, K> coeffs{};
};

template <class Real>
inline Real sin_pi_impl(Real f) {
    constexpr auto& c = SinPi<Real>::coeffs.c;
    constexpr int K = SinPi<Real>::K;
    const Real f2 = f * f;
    Real p = c[K - 1];
    for (int k = K - 2; k >= 0; --k) p = p * f2 + c[k];
    return p * f;
}
template <class Real>
inline Real sin2_pi_impl(Real f) {
    const Real s = sin_pi_impl(f);
    return s * s;
}

/// Round to nearest integer for |x| < 2⁵¹ (the phase never exceeds ~10⁵ fringes in the
/// domain d ≤ 1 mm): adding and subtracting 1.5·2⁵² rounds exactly and vectorises.
inline double round_nearest(double x) {
    constexpr double kMagic = 6755399441055744.0;
    return (x + kMagic) - kMagic;
}
constexpr double kMaxPhase = 1e15;

constexpr size_t kChunk = 256;

/// Per-hit Airy terms (constant index), from the film model's one derivation.
template <class Real>
using HitTerms = optics::AiryTerms<Real>;
template <class Real>
HitTerms<Real> hit_terms(Real cos_i, double n_d) {
    const auto c = optics::FilmConstants<Real>::make(cos_i, static_cast<Real>(n_d));
    // At normal incidence s and p are the same wave (Bp = Bs exactly; the two formulas differ
    // by rounding): one polarisation is then evaluated (docs/design.md §7).
    return {c.A, c.Bs, cos_i == Real(1) ? c.Bs : c.Bp};
}

/// sin²(φ/2) for nodes [k0, k0 + m): constant index, direct evaluation.
template <class Real>
void s2_direct_constant(const FilmNodes& nd, size_t k0, size_t m, DD P, Real* s2) {
    const double* ih = nd.inv_lambda_hi.data() + k0;
    const double* il = nd.inv_lambda_lo.data() + k0;
    if constexpr (std::is_same_v<Real, double>) {
        const double ph = P.hi, pl = P.lo;
        for (size_t k = 0; k < m; ++k) {
            const double p = ph * ih[k];
            const double e = std::fma(ph, il[k], std::fma(pl, ih[k], std::fma(ph, ih[k], -p)));
            const double f = (p - round_nearest(p)) + e;
            s2[k] = sin2_pi_impl<double>(f);
        }
    } else {
        const double ph = P.hi;
        (void)il;
        for (size_t k = 0; k < m; ++k) {
            const double p = ph * ih[k];
            const float f = static_cast<float>(p - round_nearest(p));
            s2[k] = sin2_pi_impl<float>(f);
        }
    }
}

/// Constant index, nodes even in wavenumber: sin(π x_k) by rotation, 8 interleaved lanes.
/// The phases x_k = X₀ + kD form an arithmetic progression; lane j holds node 8b + j and is
/// advanced by the rotation e^{iπ·8D}. Rounding grows linearly with the number of steps
/// (N/8 ≤ 50 for 401 nodes): ~10⁻¹⁴ absolute in sin πx.
class Recurrence {
public:
    static constexpr int L = 32;
    Recurrence(const FilmNodes& nd, DD P) {
        const DD X0 = optics::dd_mul(P, nd.sigma0_per_nm);
        const DD D = optics::dd_mul(P, nd.dsigma_per_nm);
        // Start values and the step by the kernel's own polynomial: sin πf and
        // cos πf = sin π(1/2 − |f|) (exact argument), no libm call.
        double f[L + 1];
        for (int j = 0; j < L; ++j)
            f[j] = optics::dd_frac(optics::dd_add(X0, optics::dd_mul(D, static_cast<double>(j))));
        f[L] = optics::dd_frac(optics::dd_mul(D, static_cast<double>(L)));
        double sv[L + 1], cv[L + 1];
        for (int j = 0; j <= L; ++j) {
            sv[j] = sin_pi_impl<double>(f[j]);
            cv[j] = sin_pi_impl<double>(0.5 - std::abs(f[j]));
        }
        for (int j = 0; j < L; ++j) {
            m_c[j] = cv[j];
            m_s[j] = sv[j];
        }
        m_cr = cv[L];
        m_sr = sv[L];
    }
    /// The next m values of sin²(φ/2) = sin²(πx) (m a multiple of 8 except at the end). The
    /// rotated vector is (cos πx, sin πx): squaring the sine keeps small values of sin² accurate.
    template <class Real>
    void fill(Real* __restrict s2, size_t m) {
        double c[L], sn[L];
        for (int j = 0; j < L; ++j) {
            c[j] = m_c[j];
            sn[j] = m_s[j];
        }
        const double cr = m_cr, sr = m_sr;
        size_t k = 0;
        for (; k + L <= m; k += L) {
            for (int j = 0; j < L; ++j) {
                s2[k + j] = static_cast<Real>(sn[j] * sn[j]);
                const double cn = c[j] * cr - sn[j] * sr;
                sn[j] = sn[j] * cr + c[j] * sr;
                c[j] = cn;
            }
        }
        for (int j = 0; k < m; ++k, ++j) s2[k] = static_cast<Real>(sn[j] * sn[j]);
        for (int j = 0; j < L; ++j) {
            m_c[j] = c[j];
            m_s[j] = sn[j];
        }
    }

private:
    alignas(64) double m_c[L], m_s[L];
    double m_cr, m_sr;
};

/// The two Airy quotients of one polarisation, R = b/(A + b) and T = A/(A + b), for every
/// A, b ≥ 0: a denominator below 2⁻⁶⁰ (float) / 2⁻⁹⁰⁰ (double) is first scaled by an exact
/// power of two so that its reciprocal cannot overflow; 0/0 ("no film") gives R = 0, T = 1;
/// the products are clamped to 1 against a last-ulp overshoot of b·(1/(A + b)).
template <class Real>
inline void airy_quotients(Real A, Real b, Real& R, Real& T) {
    // Every value is computed unconditionally and only selected afterwards, so the loops
    // around this if-convert and vectorise.
    constexpr Real tiny = std::is_same_v<Real, float> ? Real(0x1p-60f) : Real(0x1p-900);
    constexpr Real scale = std::is_same_v<Real, float> ? Real(0x1p100f) : Real(0x1p1000);
    const Real den0 = A + b;
    const Real sc = den0 < tiny ? scale : Real(1);
    const Real As = A * sc, bs = b * sc, den = den0 * sc;
    const bool ok = den > Real(0);
    const Real inv = Real(1) / (ok ? den : Real(1));
    const Real r = bs * inv, t = As * inv;
    const Real t1 = t < Real(1) ? t : Real(1);
    R = r < Real(1) ? r : Real(1);
    T = ok ? t1 : Real(1);
}

template <class Real, bool Polarised>
inline void store(size_t k, Real rs, Real rp, Real ts, Real tp, Real* o0, Real* o1, Real* o2, Real* o3) {
    if constexpr (Polarised) {
        o0[k] = rs;
        o1[k] = rp;
        o2[k] = ts;
        o3[k] = tp;
    } else {
        o0[k] = Real(0.5) * (rs + rp);
        o1[k] = Real(0.5) * (ts + tp);
    }
}

/// Airy quotients from per-hit terms. Outputs either s and p or their mean. When s and p
/// coincide (normal incidence) one polarisation is evaluated.
template <class Real, bool Polarised>
void airy_constant(HitTerms<Real> h, const Real* __restrict s2, size_t m, Real* __restrict o0, Real* __restrict o1,
                   Real* __restrict o2, Real* __restrict o3) {
    const Real A = h.A, Bs = h.Bs, Bp = h.Bp;
    if (Bs == Bp) {
        for (size_t k = 0; k < m; ++k) {
            Real rs, ts;
            airy_quotients(A, Bs * s2[k], rs, ts);
            store<Real, Polarised>(k, rs, rs, ts, ts, o0, o1, o2, o3);
        }
        return;
    }
    for (size_t k = 0; k < m; ++k) {
        Real rs, ts, rp, tp;
        airy_quotients(A, Bs * s2[k], rs, ts);
        airy_quotients(A, Bp * s2[k], rp, tp);
        store<Real, Polarised>(k, rs, rp, ts, tp, o0, o1, o2, o3);
    }
}

/// Dispersive index: per-node Fresnel terms and phase.
template <class Real, bool Polarised, bool Compensated>
void airy_dispersive(const FilmNodes& nd, size_t k0, size_t m, double d, Real cos_i, Real* o0, Real* o1, Real* o2,
                     Real* o3) {
    const double* ih = nd.inv_lambda_hi.data() + k0;
    const double* il = nd.inv_lambda_lo.data() + k0;
    const double* nn = nd.n.data() + k0;
    const double* n2m1 = nd.n2m1.data() + k0;
    const Real ci2 = cos_i * cos_i;
    const double cid = static_cast<double>(cos_i);
    for (size_t k = 0; k < m; ++k) {
        Real f;
        if constexpr (Compensated) {
            const DD F = optics::optical_path_per_nm_dd(cid, nn[k]);
            const DD x = optics::dd_mul(optics::dd_mul(F, d), DD{ih[k], il[k]});
            f = (x.hi - round_nearest(x.hi)) + x.lo;
        } else {
            const double p = optics::optical_path_per_nm(cid, nn[k]) * d * ih[k];
            f = static_cast<Real>(p - round_nearest(p));
        }
        const Real s2 = sin2_pi_impl<Real>(f);
        const optics::AiryTerms<Real> t =
            optics::airy_terms<Real>(ci2, static_cast<Real>(n2m1[k]), static_cast<Real>(nn[k] * nn[k]));
        Real rs, ts, rp, tp;
        airy_quotients(t.A, t.Bs * s2, rs, ts);
        airy_quotients(t.A, t.Bp * s2, rp, tp);
        store<Real, Polarised>(k, rs, rp, ts, tp, o0, o1, o2, o3);
    }
}

template <class Real, bool Polarised>
void incoherent(const FilmNodes& nd, Real cos_i, Real* o0, Real* o1, Real* o2, Real* o3) {
    const size_t N = nd.size();
    optics::FilmRT<Real> rt{};
    for (size_t k = 0; k < N; ++k) {
        if (k == 0 || !nd.constant_ior()) rt = optics::thin_film_incoherent<Real>(cos_i, static_cast<Real>(nd.n[k]));
        if constexpr (Polarised) {
            o0[k] = rt.Rs;
            o1[k] = rt.Rp;
            o2[k] = rt.Ts;
            o3[k] = rt.Tp;
        } else {
            o0[k] = rt.R();
            o1[k] = rt.T();
        }
    }
}

template <class Real, bool Polarised>
void kernel(const FilmNodes& nd, double d, Real cos_i, Real* o0, Real* o1, Real* o2, Real* o3,
            const KernelSettings& st) {
    const size_t N = nd.size();
    if (N == 0) return;
    cos_i = std::clamp(cos_i, Real(0), Real(1));
    d = std::max(d, 0.0);
    if (st.incoherent_above_nm >= 0 && d >= st.incoherent_above_nm) {
        incoherent<Real, Polarised>(nd, cos_i, o0, o1, o2, o3);
        return;
    }
    const auto off = [](Real* p, size_t k) { return p ? p + k : nullptr; };
    if (cos_i == Real(0)) {
        // Exactly grazing: A = 0, so any film (d > 0, n > 1) reflects everything. Handled here
        // because the phase of a subnormal d underflows, which would read as "no film".
        for (size_t k = 0; k < N; ++k) {
            const Real r = d > 0 && nd.n2m1[k] > 0 ? Real(1) : Real(0);
            if constexpr (Polarised) {
                o0[k] = o1[k] = r;
                o2[k] = o3[k] = Real(1) - r;
            } else {
                o0[k] = r;
                o1[k] = Real(1) - r;
            }
        }
        return;
    }
    if (nd.kind == optics::FilmModel::Kind::DispersiveIndex) {
        // Double needs the compensated phase only when the phase is large: below 16 fringes
        // a few double roundings of x stay below ~1e-14 fringe, i.e. ≲ 1e-13 in R even near
        // grazing incidence (where dR/dx is amplified by B/A).
        bool compensated = false;
        if constexpr (std::is_same_v<Real, double>) {
            double nmax = 0, imax = 0;
            for (size_t k = 0; k < N; ++k) {
                nmax = std::max(nmax, nd.n2m1[k]);
                imax = std::max(imax, nd.inv_lambda_hi[k]);
            }
            compensated = 2.0 * std::sqrt(nmax + 1.0) * d * imax >= 16.0;
        }
        for (size_t k0 = 0; k0 < N; k0 += kChunk) {
            const size_t m = std::min(kChunk, N - k0);
            if (compensated)
                airy_dispersive<Real, Polarised, true>(nd, k0, m, d, cos_i, off(o0, k0), off(o1, k0), off(o2, k0),
                                                       off(o3, k0));
            else
                airy_dispersive<Real, Polarised, false>(nd, k0, m, d, cos_i, off(o0, k0), off(o1, k0), off(o2, k0),
                                                        off(o3, k0));
        }
        return;
    }
    // Constant index: the Airy terms and the optical path once per hit.
    const double n = nd.n[0];
    const HitTerms<Real> h = hit_terms<Real>(cos_i, n);
    DD P;
    if constexpr (std::is_same_v<Real, double>) {
        P = optics::dd_mul(optics::optical_path_per_nm_dd(cos_i, n), d);
    } else {
        P = {optics::optical_path_per_nm(static_cast<double>(cos_i), n) * d, 0.0};
    }
    // Beyond |phase| ≈ 10¹⁵ fringes the magic-constant rounding would not be exact: such films
    // (d ≫ 1 m) are far outside the domain; take the incoherent limit there.
    if (!(P.hi * nd.inv_lambda_hi[0] < kMaxPhase)) {
        incoherent<Real, Polarised>(nd, cos_i, o0, o1, o2, o3);
        return;
    }
    alignas(64) Real s2[kChunk];
    static_assert(kRecurrenceMinNodes >= 4 * Recurrence::L);
    if (st.recurrence && nd.even_wavenumber && N >= kRecurrenceMinNodes) {
        Recurrence rec(nd, P);
        for (size_t k0 = 0; k0 < N; k0 += kChunk) {
            const size_t m = std::min(kChunk, N - k0);
            rec.fill(s2, m);
            airy_constant<Real, Polarised>(h, s2, m, off(o0, k0), off(o1, k0), off(o2, k0), off(o3, k0));
        }
        return;
    }
    for (size_t k0 = 0; k0 < N; k0 += kChunk) {
        const size_t m = std::min(kChunk, N - k0);
        s2_direct_constant<Real>(nd, k0, m, P, s2);
        airy_constant<Real, Polarised>(h, s2, m, off(o0, k0), off(o1, k0), off(o2, k0), off(o3, k0));
    }
}

}  // namespace

template <class Real>
void film_kernel_sp(const FilmNodes& nodes, double d, Real cos_i, FilmRTArrays<Real> out, const KernelSettings& st) {
    kernel<Real, true>(nodes, d, cos_i, out.Rs, out.Rp, out.Ts, out.Tp, st);
}

template <class Real>
void film_kernel(const FilmNodes& nodes, double d, Real cos_i, Real* R, Real* T, const KernelSettings& st) {
    kernel<Real, false>(nodes, d, cos_i, R, T, nullptr, nullptr, st);
}

template void film_kernel_sp<float>(const FilmNodes&, double, float, FilmRTArrays<float>, const KernelSettings&);
template void film_kernel_sp<double>(const FilmNodes&, double, double, FilmRTArrays<double>, const KernelSettings&);
template void film_kernel<float>(const FilmNodes&, double, float, float*, float*, const KernelSettings&);
template void film_kernel<double>(const FilmNodes&, double, double, double*, double*, const KernelSettings&);

float sin2_pi_poly(float f) { return sin2_pi_impl<float>(f); }
double sin2_pi_poly(double f) { return sin2_pi_impl<double>(f); }

}  // namespace plateau::spectral
