// Per-film integrated schemes: incoherent, fourier, fourier-table, lut (see spectral/per_film.h).
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <mutex>
#include <numbers>

#include "common/error.h"
#include "common/parse.h"
#include "optics/thin_film.h"
#include "spectral/per_film.h"
#include "spectral/scheme_factory.h"
#include "spectral/table_cache.h"

namespace plateau::spectral {

using colour::RGB;
using colour::XYZ;

RGB white_balanced_rgb(const XYZ& xyz, const RGB& w) {
    const RGB c = colour::XYZ_to_linear_sRGB(xyz);
    return {c.x / w.x, c.y / w.y, c.z / w.z};
}
XYZ from_white_balanced_rgb(const RGB& rgb, const RGB& w) {
    return colour::linear_sRGB_to_XYZ(RGB(rgb.x * w.x, rgb.y * w.y, rgb.z * w.z));
}

PerFilmScheme::PerFilmScheme(SchemeOptions options) : Scheme(std::move(options)) {
    m_white = colour::Colorimeter(m_options.observer, m_options.illuminant).white();
    m_white_rgb = colour::XYZ_to_linear_sRGB(m_white);
}

FilmRGB PerFilmScheme::to_rgb(const FilmColour& c) const {
    return {white_balanced_rgb(c.R, m_white_rgb), white_balanced_rgb(c.T, m_white_rgb)};
}
XYZ PerFilmScheme::from_rgb(const RGB& rgb) const { return from_white_balanced_rgb(rgb, m_white_rgb); }

namespace {

/// The 1 nm reference nodes and weights of the options.
struct Reference {
    colour::Colorimeter colorimeter;
    FilmNodes nodes;
    explicit Reference(const SchemeOptions& o)
        : colorimeter(o.observer, o.illuminant), nodes(FilmNodes::make(colorimeter.wavelengths_nm(), o.ior)) {}
};

/// Exact 1 nm XYZ of Rs, Rp of a film (s, p), through the batched kernel.
FilmColourSP exact_sp(const Reference& ref, double d, double cos_i, const KernelSettings& st) {
    const size_t N = ref.nodes.size();
    thread_local std::vector<double> a, b, c, e;
    a.resize(N);
    b.resize(N);
    c.resize(N);
    e.resize(N);
    film_kernel_sp<double>(ref.nodes, d, cos_i, {a.data(), b.data(), c.data(), e.data()}, st);
    FilmColourSP out;
    const auto& w = ref.colorimeter.weights();
    for (size_t k = 0; k < N; ++k) {
        out.s.R += w[k] * a[k];
        out.p.R += w[k] * b[k];
        out.s.T += w[k] * c[k];
        out.p.T += w[k] * e[k];
    }
    return out;
}

// ---- incoherent ---------------------------------------------------------------------------

class IncoherentScheme final : public PerFilmScheme {
public:
    static constexpr int kCos = 4097;
    explicit IncoherentScheme(const SchemeOptions& o) : PerFilmScheme(o), m_ref(o) {
        // A dispersive index: the 1 nm integrals of the incoherent Rs, Rp tabulated over cos θi
        // (4097 knots, linear; the incoherent limit has no thickness dependence).
        if (!m_ref.nodes.constant_ior())
            for (int j = 0; j < kCos; ++j)
                m_table.push_back(exact_sp(m_ref, 0.0, double(j) / (kCos - 1), {0.0, false}));
    }
    std::string name() const override { return "incoherent"; }
    FilmColourSP film_sp(double, double cos_i) const override {
        cos_i = std::clamp(cos_i, 0.0, 1.0);
        if (!m_table.empty()) {
            const double x = cos_i * (kCos - 1);
            const size_t j = std::min(static_cast<size_t>(x), static_cast<size_t>(kCos - 2));
            const double t = x - static_cast<double>(j);
            const FilmColourSP &a = m_table[j], &b = m_table[j + 1];
            FilmColourSP out;
            out.s = {a.s.R * (1 - t) + b.s.R * t, a.s.T * (1 - t) + b.s.T * t};
            out.p = {a.p.R * (1 - t) + b.p.R * t, a.p.T * (1 - t) + b.p.T * t};
            return out;
        }
        const auto rt = optics::thin_film_incoherent(cos_i, m_ref.nodes.n[0]);
        FilmColourSP out;
        out.s = {m_white * rt.Rs, m_white * rt.Ts};
        out.p = {m_white * rt.Rp, m_white * rt.Tp};
        return out;
    }

private:
    Reference m_ref;
    std::vector<FilmColourSP> m_table;
};

// ---- the Airy Fourier series, shared by fourier and fourier-table --------------------------
//
// Per channel c and polarisation: T_c = (1 − q)/(1 + q) · (W_c + 2 Σ_{m≥1} q^m C_c(m u)),
// R_c = W_c − T_c, with C_c(v) the transform of the channel's weights at optical path v (0 past
// its support). The series is cut when q^m < 1e-6 (error of T below 2e-6·W·q/(1 − q)).

class FourierSchemeBase : public PerFilmScheme {
public:
    explicit FourierSchemeBase(const SchemeOptions& o) : PerFilmScheme(o) {
        // Effective index per channel: the index at the channel's weight centroid (exact for a
        // constant index; the series needs one optical path per channel).
        const colour::Colorimeter ref(o.observer, o.illuminant);
        for (int c = 0; c < 3; ++c) {
            double sw = 0, sl = 0;
            for (size_t k = 0; k < ref.weights().size(); ++k) {
                sw += ref.weights()[k][c];
                sl += ref.weights()[k][c] * ref.wavelengths_nm()[k];
            }
            m_n[c] = o.ior(sl / sw);
        }
        m_constant = !o.ior.dispersive();
    }

protected:
    /// The series with the transforms `transforms(v, C)` (inlined: no virtual call per term).
    template <class Transforms>
    FilmColourSP series_sp(double d, double cos_i, const Transforms& transforms, double vmax) const {
        FilmColourSP out;
        cos_i = std::clamp(cos_i, 0.0, 1.0);
        d = std::max(d, 0.0);
        const bool incoherent = m_options.incoherent_above_nm >= 0 && d >= m_options.incoherent_above_nm;
        double Ts[3], Tp[3];
        for (int c = 0; c < 3; ++c) {
            if (m_constant && c > 0) break;
            const double n = m_n[c];
            const auto r = optics::fresnel_amplitudes(cos_i, n);
            const double u = incoherent ? 0.0 : optics::optical_path_per_nm(cos_i, n) * d;
            const double qs = r.r_s * r.r_s, qp = r.r_p * r.r_p;
            double ss[3] = {0, 0, 0}, sp[3] = {0, 0, 0};
            if (u > 0) {
                // Σ q^m C(m u) for s and p together: one table look-up per term.
                double qsm = 1, qpm = 1, C[3];
                for (int m = 1; m <= 4096; ++m) {
                    qsm *= qs;
                    qpm *= qp;
                    const double v = m * u;
                    if (std::max(qsm, qpm) < 1e-6 || v >= vmax) break;
                    transforms(v, C);
                    for (int k = 0; k < 3; ++k) {
                        ss[k] += qsm * C[k];
                        sp[k] += qpm * C[k];
                    }
                }
            }
            const double fs = (1 - qs) / (1 + qs), fp = (1 - qp) / (1 + qp);
            for (int k = 0; k < 3; ++k) {
                if (!m_constant && k != c) continue;
                const double W = m_white[k];
                // No film (d = 0: u = 0 and C(0) = W sums the whole series to W) is exact.
                Ts[k] = d == 0 && !incoherent ? W : fs * (W + 2 * ss[k]);
                Tp[k] = d == 0 && !incoherent ? W : fp * (W + 2 * sp[k]);
            }
        }
        for (int k = 0; k < 3; ++k) {
            out.s.T[k] = Ts[k];
            out.p.T[k] = Tp[k];
            out.s.R[k] = m_white[k] - Ts[k];
            out.p.R[k] = m_white[k] - Tp[k];
        }
        return out;
    }

    double m_n[3];
    bool m_constant = true;
};

class FourierGaussianScheme final : public FourierSchemeBase {
public:
    explicit FourierGaussianScheme(const SchemeOptions& o) : FourierSchemeBase(o), m_lobes(fit_weighted_cmfs(o)) {
        double smin = 1;
        for (int c = 0; c < 3; ++c)
            for (const auto& g : m_lobes[c]) smin = std::min(smin, g.sigma_per_nm);
        // exp(−2π² s² v²) < 1e-12 beyond v_max.
        m_vmax = std::sqrt(27.7 / (2 * std::numbers::pi * std::numbers::pi)) / smin;
    }
    std::string name() const override { return "fourier"; }
    FilmColourSP film_sp(double d, double cos_i) const override {
        return series_sp(
            d, cos_i, [this](double v, double C[3]) { transforms(v, C); }, m_vmax);
    }

private:
    void transforms(double v, double C[3]) const {
        constexpr double two_pi = 2 * std::numbers::pi, two_pi2 = 2 * std::numbers::pi * std::numbers::pi;
        for (int c = 0; c < 3; ++c) {
            double s = 0;
            for (const auto& g : m_lobes[c])
                s += g.amplitude * std::exp(-two_pi2 * g.sigma_per_nm * g.sigma_per_nm * v * v) *
                     std::cos(two_pi * g.mean_per_nm * v);
            C[c] = s;
        }
    }
    std::array<std::vector<GaussianLobe>, 3> m_lobes;
    double m_vmax;
};

/// Exact transforms C_c(v) = Σ_λ w_c(λ) cos(2π v/λ) and C'_c(v) at knots every kStep nm; stored
/// per interval as the cubic Hermite polynomial in t ∈ [0, 1) (4 coefficients × 3 channels in
/// one 96-byte record), so a look-up is one index and 9 fused multiply-adds.
struct TransformTable {
    static constexpr double kStep = 4.0, kMax = 131072.0;
    struct Interval {
        double a[4][3];  ///< C(t) = a0 + t (a1 + t (a2 + t a3)) per channel
    };
    std::vector<Interval> intervals;
    TransformTable() = default;
    static TableCodec<TransformTable> codec() {
        return {[](const TransformTable& t) {
                    TableWriter w;
                    w.vector(t.intervals);
                    return std::move(w).bytes();
                },
                [](std::span<const char> bytes) -> std::shared_ptr<const TransformTable> {
                    TableReader r(bytes);
                    auto t = std::make_shared<TransformTable>();
                    t->intervals = r.vector<Interval>();
                    const size_t n = static_cast<size_t>(kMax / kStep) + 2;
                    return r.ok() && t->intervals.size() == n - 1 ? t : nullptr;
                }};
    }
    explicit TransformTable(const SchemeOptions& o) {
        const colour::Colorimeter ref(o.observer, o.illuminant);
        const size_t n = static_cast<size_t>(kMax / kStep) + 2;
        std::vector<double> C(3 * n), dC(3 * n);
        const auto& L = ref.wavelengths_nm();
        const auto& W = ref.weights();
        // Isolated: this runs under a cache lock, so its threads must not pick up outer tasks.
        tbb::this_task_arena::isolate([&] {
            tbb::parallel_for(size_t(0), n, [&](size_t i) {
                const double v = kStep * static_cast<double>(i);
                double c[3] = {0, 0, 0}, dc[3] = {0, 0, 0};
                for (size_t k = 0; k < L.size(); ++k) {
                    const double f = v / L[k];
                    const double ph = 2 * std::numbers::pi * (f - std::nearbyint(f));
                    const double cs = std::cos(ph), sn = std::sin(ph), om = 2 * std::numbers::pi / L[k];
                    for (int ch = 0; ch < 3; ++ch) {
                        c[ch] += W[k][ch] * cs;
                        dc[ch] -= W[k][ch] * om * sn;
                    }
                }
                for (int ch = 0; ch < 3; ++ch) {
                    C[3 * i + ch] = c[ch];
                    dC[3 * i + ch] = dc[ch] * kStep;  // derivative per unit t
                }
            });
        });
        intervals.resize(n - 1);
        for (size_t i = 0; i + 1 < n; ++i)
            for (int ch = 0; ch < 3; ++ch) {
                const double y0 = C[3 * i + ch], y1 = C[3 * (i + 1) + ch];
                const double m0 = dC[3 * i + ch], m1 = dC[3 * (i + 1) + ch];
                auto& a = intervals[i].a;
                a[0][ch] = y0;
                a[1][ch] = m0;
                a[2][ch] = 3 * (y1 - y0) - 2 * m0 - m1;
                a[3][ch] = 2 * (y0 - y1) + m0 + m1;
            }
    }
    /// Cubic Hermite interpolation (values and exact derivatives at the knots); v < kMax.
    void operator()(double v, double C[3]) const {
        const double x = v / kStep;
        const size_t i = static_cast<size_t>(x);
        const double t = x - static_cast<double>(i);
        const auto& a = intervals[i].a;
        for (int c = 0; c < 3; ++c) C[c] = a[0][c] + t * (a[1][c] + t * (a[2][c] + t * a[3][c]));
    }
};

/// Tables are built once per process for their key and shared (spectral/table_cache.h).
template <class Table>
std::shared_ptr<const Table> shared_table(const std::string& key, const std::string& what,
                                          const std::function<std::shared_ptr<Table>()>& make) {
    return cached_table<Table>(
        key, what, [&] { return std::shared_ptr<const Table>(make()); }, Table::codec());
}

/// The options a table depends on, for a progress line: "D65, CIE 1931 2 Degree Standard Observer, n = 1.33".
std::string options_text(const SchemeOptions& o) {
    return o.illuminant.name() + ", " + colour::to_string(o.observer) + ", n = " + o.ior.to_string();
}

std::string options_key(const SchemeOptions& o) {
    return colour::to_string(o.observer) + "|" + o.illuminant.name() + "|" + o.ior.to_string();
}

class FourierTableScheme final : public FourierSchemeBase {
public:
    explicit FourierTableScheme(const SchemeOptions& o)
        : FourierSchemeBase(o),
          m_table(shared_table<TransformTable>(
              colour::to_string(o.observer) + "|" + o.illuminant.name(),
              "the fourier-table transforms (" + o.illuminant.name() + ", " + colour::to_string(o.observer) + ")",
              [&] { return std::make_shared<TransformTable>(o); })) {}
    std::string name() const override { return "fourier-table"; }
    FilmColourSP film_sp(double d, double cos_i) const override {
        const TransformTable& t = *m_table;
        return series_sp(
            d, cos_i, [&t](double v, double C[3]) { t(v, C); }, TransformTable::kMax);
    }

private:
    std::shared_ptr<const TransformTable> m_table;
};

// ---- lut ----------------------------------------------------------------------------------

/// Catmull–Rom weights of the four knots around t ∈ [0, 1) (uniform knots; Reference: E. Catmull,
/// R. Rom, "A class of local interpolating splines", Computer Aided Geometric Design, 1974).
void catmull_rom_weights(double t, double w[4]) {
    const double t2 = t * t, t3 = t2 * t;
    w[0] = 0.5 * (-t3 + 2 * t2 - t);
    w[1] = 0.5 * (3 * t3 - 5 * t2 + 2);
    w[2] = 0.5 * (-3 * t3 + 4 * t2 + t);
    w[3] = 0.5 * (t3 - t2);
}

struct LutSpec {
    double du_nm = 4, u_max_nm = 24000;
    int n_cos = 65;
};

/// Rs and Rp XYZ on the grid u_i = i·du (optical path 2 n₀ d cos θt₀, n₀ = n(550 nm)) ×
/// √cos θi = w_j = j/(n_cos − 1), plus the incoherent limit per w_j for u > u_max. Nodes even in
/// √cos θi lie closer together towards grazing incidence, where the Fresnel terms are steepest.
struct LutTable {
    LutSpec spec;
    size_t nu = 0;
    double n0 = 1.33;
    std::vector<float> cells;        ///< [j][i][6]: Rs X,Y,Z, Rp X,Y,Z
    std::vector<double> incoherent;  ///< [j][6]
    LutTable() = default;
    static TableCodec<LutTable> codec() {
        return {[](const LutTable& t) {
                    TableWriter w;
                    w.value(t.spec.du_nm);
                    w.value(t.spec.u_max_nm);
                    w.value(t.spec.n_cos);
                    w.value(static_cast<std::uint64_t>(t.nu));
                    w.value(t.n0);
                    w.vector(t.cells);
                    w.vector(t.incoherent);
                    return std::move(w).bytes();
                },
                [](std::span<const char> bytes) -> std::shared_ptr<const LutTable> {
                    TableReader r(bytes);
                    auto t = std::make_shared<LutTable>();
                    t->spec.du_nm = r.value<double>();
                    t->spec.u_max_nm = r.value<double>();
                    t->spec.n_cos = r.value<int>();
                    t->nu = static_cast<size_t>(r.value<std::uint64_t>());
                    t->n0 = r.value<double>();
                    t->cells = r.vector<float>();
                    t->incoherent = r.vector<double>();
                    const size_t nc = static_cast<size_t>(t->spec.n_cos);
                    return r.ok() && t->nu >= 2 && nc >= 2 && t->cells.size() == nc * t->nu * 6 &&
                                   t->incoherent.size() == nc * 6
                               ? t
                               : nullptr;
                }};
    }
    LutTable(const SchemeOptions& o, LutSpec s) : spec(s) {
        n0 = optics::FilmModel(o.ior).table_index();
        nu = static_cast<size_t>(std::llround(s.u_max_nm / s.du_nm)) + 1;
        const size_t nc = static_cast<size_t>(s.n_cos);
        cells.assign(nc * nu * 6, 0.0f);
        incoherent.assign(nc * 6, 0.0);
        const Reference ref(o);
        // Isolated: this runs under a cache lock, so its threads must not pick up outer tasks.
        tbb::this_task_arena::isolate([&] {
            tbb::parallel_for(size_t(0), nc, [&](size_t j) {
                const double w = static_cast<double>(j) / static_cast<double>(nc - 1);
                const double ci = w * w;
                const double path = optics::optical_path_per_nm(ci, n0);  // u per nm of thickness
                for (size_t i = 0; i < nu; ++i) {
                    const double d = path > 0 ? static_cast<double>(i) * s.du_nm / path : 0.0;
                    const FilmColourSP c = exact_sp(ref, d, ci, {});
                    float* p = &cells[(j * nu + i) * 6];
                    for (int k = 0; k < 3; ++k) {
                        p[k] = static_cast<float>(c.s.R[k]);
                        p[3 + k] = static_cast<float>(c.p.R[k]);
                    }
                }
                const FilmColourSP inc = exact_sp(ref, 0.0, ci, {0.0, false});
                for (int k = 0; k < 3; ++k) {
                    incoherent[j * 6 + k] = inc.s.R[k];
                    incoherent[j * 6 + 3 + k] = inc.p.R[k];
                }
            });
        });
    }
};

class LutScheme final : public PerFilmScheme {
public:
    LutScheme(const SchemeOptions& o, LutSpec s, std::string name) : PerFilmScheme(o), m_name(std::move(name)) {
        // Every parameter in full: %g would let u_max 123456.7 and 123457 share a table.
        std::string key = options_key(o);
        for (const std::string& part : {format_shortest(s.du_nm), std::to_string(s.n_cos), format_shortest(s.u_max_nm)})
            key.append("|").append(part);
        m_table = shared_table<LutTable>(key,
                                         "the " + m_name + " table (" + options_text(o) + "; " +
                                             std::to_string(std::llround(s.u_max_nm / s.du_nm) + 1) + " x " +
                                             std::to_string(s.n_cos) + " cells)",
                                         [&] { return std::make_shared<LutTable>(o, s); });
    }
    std::string name() const override { return m_name; }

    FilmColourSP film_sp(double d, double cos_i) const override {
        const LutTable& L = *m_table;
        cos_i = std::clamp(cos_i, 0.0, 1.0);
        d = std::max(d, 0.0);
        const double u = optics::optical_path_per_nm(cos_i, L.n0) * d;
        // Catmull–Rom in u (R is even in u: mirror below 0; clamp at the top) and in √cos θi
        // (clamped at both ends).
        const double y = std::sqrt(cos_i) * (L.spec.n_cos - 1);
        const long j = std::min(static_cast<long>(y), static_cast<long>(L.spec.n_cos) - 2);
        double wc[4];
        catmull_rom_weights(y - static_cast<double>(j), wc);
        size_t rows[4];
        for (long q = 0; q < 4; ++q) rows[q] = static_cast<size_t>(std::clamp(j - 1 + q, 0L, L.spec.n_cos - 1L));
        double r[6] = {0, 0, 0, 0, 0, 0};
        const bool incoherent =
            (m_options.incoherent_above_nm >= 0 && d >= m_options.incoherent_above_nm) || !(u <= L.spec.u_max_nm);
        if (incoherent) {
            for (int q = 0; q < 4; ++q)
                for (int k = 0; k < 6; ++k) r[k] += wc[q] * L.incoherent[rows[q] * 6 + k];
        } else {
            const double x = u / L.spec.du_nm;
            const long i = std::min(static_cast<long>(x), static_cast<long>(L.nu) - 2);
            double wu[4];
            catmull_rom_weights(x - static_cast<double>(i), wu);
            const long last = static_cast<long>(L.nu) - 1;
            const long i0 = std::abs(i - 1), i3 = std::min(i + 2, last);
            for (int q = 0; q < 4; ++q) {
                const float* row = &L.cells[rows[q] * L.nu * 6];
                const float* a = row + i0 * 6;
                const float* b = row + i * 6;
                const float* c = row + (i + 1) * 6;
                const float* e = row + i3 * 6;
                for (int k = 0; k < 6; ++k) r[k] += wc[q] * (wu[0] * a[k] + wu[1] * b[k] + wu[2] * c[k] + wu[3] * e[k]);
            }
        }
        FilmColourSP out;
        for (int k = 0; k < 3; ++k) {
            out.s.R[k] = r[k];
            out.p.R[k] = r[3 + k];
            out.s.T[k] = m_white[k] - r[k];
            out.p.T[k] = m_white[k] - r[3 + k];
        }
        return out;
    }

private:
    std::string m_name;
    std::shared_ptr<const LutTable> m_table;
};

// ---- Gaussian fits (Levenberg–Marquardt) -----------------------------------------------------

double gaussian(double x, const GaussianLobe& g) {
    const double z = (x - g.mean_per_nm) / g.sigma_per_nm;
    return g.amplitude * std::exp(-0.5 * z * z) / (g.sigma_per_nm * std::sqrt(2 * std::numbers::pi));
}

std::vector<GaussianLobe> fit_lobes(const std::vector<double>& x, const std::vector<double>& y,
                                    std::vector<GaussianLobe> g) {
    const size_t P = g.size() * 3, M = x.size();
    auto pack = [&](const std::vector<GaussianLobe>& l) {
        std::vector<double> p;
        for (const auto& e : l) {
            p.push_back(e.amplitude);
            p.push_back(e.mean_per_nm * 1e3);
            p.push_back(std::log(e.sigma_per_nm * 1e3));
        }
        return p;
    };
    auto unpack = [&](const std::vector<double>& p) {
        std::vector<GaussianLobe> l;
        for (size_t i = 0; i < p.size(); i += 3) l.push_back({p[i], p[i + 1] * 1e-3, std::exp(p[i + 2]) * 1e-3});
        return l;
    };
    auto residuals = [&](const std::vector<double>& p, std::vector<double>& r) {
        const auto l = unpack(p);
        r.resize(M);
        double ss = 0;
        for (size_t k = 0; k < M; ++k) {
            double m = 0;
            for (const auto& e : l) m += gaussian(x[k], e);
            r[k] = m - y[k];
            ss += r[k] * r[k];
        }
        return ss;
    };
    std::vector<double> p = pack(g), r, r2, J(M * P);
    double ss = residuals(p, r), lambda = 1e-3;
    for (int it = 0; it < 300; ++it) {
        for (size_t j = 0; j < P; ++j) {
            std::vector<double> q = p;
            const double h = 1e-6 * std::max(1.0, std::abs(p[j]));
            q[j] += h;
            residuals(q, r2);
            for (size_t k = 0; k < M; ++k) J[k * P + j] = (r2[k] - r[k]) / h;
        }
        std::vector<double> JtJ(P * P, 0), Jtr(P, 0);
        for (size_t k = 0; k < M; ++k)
            for (size_t a = 0; a < P; ++a) {
                Jtr[a] += J[k * P + a] * r[k];
                for (size_t b = 0; b < P; ++b) JtJ[a * P + b] += J[k * P + a] * J[k * P + b];
            }
        bool improved = false;
        for (int tries = 0; tries < 12 && !improved; ++tries) {
            std::vector<double> A = JtJ, bvec(P);
            for (size_t a = 0; a < P; ++a) {
                A[a * P + a] *= 1 + lambda;
                bvec[a] = -Jtr[a];
            }
            // Gaussian elimination with partial pivoting.
            std::vector<size_t> piv(P);
            bool singular = false;
            for (size_t c = 0; c < P; ++c) {
                size_t best = c;
                for (size_t rr = c + 1; rr < P; ++rr)
                    if (std::abs(A[rr * P + c]) > std::abs(A[best * P + c])) best = rr;
                if (std::abs(A[best * P + c]) < 1e-300) {
                    singular = true;
                    break;
                }
                if (best != c) {
                    for (size_t k = 0; k < P; ++k) std::swap(A[c * P + k], A[best * P + k]);
                    std::swap(bvec[c], bvec[best]);
                }
                for (size_t rr = c + 1; rr < P; ++rr) {
                    const double f = A[rr * P + c] / A[c * P + c];
                    for (size_t k = c; k < P; ++k) A[rr * P + k] -= f * A[c * P + k];
                    bvec[rr] -= f * bvec[c];
                }
            }
            if (singular) {
                lambda *= 10;
                continue;
            }
            std::vector<double> dp(P);
            for (size_t c = P; c-- > 0;) {
                double s = bvec[c];
                for (size_t k = c + 1; k < P; ++k) s -= A[c * P + k] * dp[k];
                dp[c] = s / A[c * P + c];
            }
            std::vector<double> q = p;
            for (size_t a = 0; a < P; ++a) q[a] += dp[a];
            std::vector<double> rq;
            const double sq = residuals(q, rq);
            if (sq < ss) {
                const bool converged = (ss - sq) < 1e-12 * ss;
                p = q;
                r = rq;
                ss = sq;
                lambda = std::max(lambda * 0.3, 1e-12);
                improved = true;
                if (converged) it = 1000;
            } else {
                lambda *= 10;
            }
        }
        if (!improved) break;
    }
    return unpack(p);
}

}  // namespace

namespace {
std::array<std::vector<GaussianLobe>, 3> fit_weighted_cmfs_now(const SchemeOptions& o) {
    const colour::Colorimeter ref(o.observer, o.illuminant);
    std::vector<double> x;
    for (double l : ref.wavelengths_nm()) x.push_back(1.0 / l);
    // Initial lobes (nm): x̄ 600, 445, 540; ȳ 555, 520; z̄ 450, 475 (widths in wavenumber).
    const std::vector<std::pair<double, double>> init[3] = {
        {{600, 1.2e-4}, {445, 1.1e-4}, {540, 1.0e-4}}, {{555, 1.4e-4}, {520, 1.2e-4}}, {{450, 1.05e-4}, {475, 1.2e-4}}};
    std::array<std::vector<GaussianLobe>, 3> out;
    for (int c = 0; c < 3; ++c) {
        std::vector<double> y;
        for (size_t k = 0; k < x.size(); ++k) {
            const double l = ref.wavelengths_nm()[k];
            y.push_back(ref.weights()[k][c] * l * l);  // density per unit wavenumber (1 nm bins)
        }
        std::vector<GaussianLobe> g;
        for (auto [l, s] : init[c]) g.push_back({ref.white()[c] / static_cast<double>(init[c].size()), 1.0 / l, s});
        g = fit_lobes(x, y, g);
        double total = 0;
        for (const auto& e : g) total += e.amplitude;
        for (auto& e : g) e.amplitude *= ref.white()[c] / total;
        out[c] = g;
    }
    return out;
}
}  // namespace

std::array<std::vector<GaussianLobe>, 3> fit_weighted_cmfs(const SchemeOptions& o) {
    using Lobes = std::array<std::vector<GaussianLobe>, 3>;
    return *cached_table<Lobes>(colour::to_string(o.observer) + "|" + o.illuminant.name(),
                                "the Gaussian fits of the colour-matching functions (" + o.illuminant.name() + ")",
                                [&] { return std::make_shared<const Lobes>(fit_weighted_cmfs_now(o)); });
}

std::unique_ptr<Scheme> make_per_film_scheme(std::string_view spec, const SchemeOptions& o, std::string_view what) {
    if (spec == "incoherent") return std::make_unique<IncoherentScheme>(o);
    if (spec == "fourier") return std::make_unique<FourierGaussianScheme>(o);
    if (spec == "fourier-table") return std::make_unique<FourierTableScheme>(o);
    if (spec == "lut") return std::make_unique<LutScheme>(o, LutSpec{}, "lut");
    if (spec.starts_with("lut:")) {
        const auto v = parse_double_list(spec.substr(4), std::string(what) + " (lut:DU,NCOS,UMAX)");
        if (v.size() != 3)
            throw Error(std::string(what) + ": '" + std::string(spec) + "': expected lut:DU,NCOS,UMAX (3 numbers)");
        LutSpec s{v[0], v[2], static_cast<int>(v[1])};
        if (!(s.du_nm >= 0.25 && s.du_nm <= 1000))
            throw Error(std::string(what) + ": '" + std::string(spec) + "': DU must be in [0.25, 1000] nm");
        if (!(v[1] >= 2 && v[1] <= 4097 && v[1] == std::floor(v[1])))
            throw Error(std::string(what) + ": '" + std::string(spec) + "': NCOS must be an integer in [2, 4097]");
        if (!(s.u_max_nm >= s.du_nm && s.u_max_nm <= 2e6 && s.u_max_nm / s.du_nm * s.n_cos <= 5e7))
            throw Error(std::string(what) + ": '" + std::string(spec) +
                        "': UMAX must be in [DU, 2e6] nm with at most 5e7 table cells");
        return std::make_unique<LutScheme>(
            o, s,
            "lut:" + format_shortest(s.du_nm) + "," + std::to_string(s.n_cos) + "," + format_shortest(s.u_max_nm));
    }
    if (spec.starts_with("adaptive")) return make_adaptive_scheme(spec, o, what);
    return nullptr;
}

}  // namespace plateau::spectral
