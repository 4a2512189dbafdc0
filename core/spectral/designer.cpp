// The node-set designer (see designer.h for the problem and the method).
#include "spectral/designer.h"

#include <nlopt.h>
#include <tbb/parallel_for.h>

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <numbers>
#include <tuple>

#include "colour/delta_e.h"
#include "common/statistics.h"
#include "common/error.h"
#include "common/parse.h"
#include "common/random.h"

namespace plateau::spectral {

using colour::Lab;
using colour::XYZ;

namespace {

constexpr double kLambdaMin = 380, kLambdaMax = 780;
/// Samples per parallel block: per-block partial sums, reduced in block order, make every sum
/// independent of the number of threads.
constexpr size_t kBlock = 64;

double cos_deg(double a) { return std::max(0.0, std::sin((90.0 - a) * std::numbers::pi / 180.0)); }

/// One design sample: a film (d, θ) with its reference colours and the CIEDE2000 metric tensors
/// at them (ΔE00² ≈ δᵀ M δ for a small XYZ error δ).
struct Sample {
    double d = 0, angle = 0, ci = 1;
    XYZ ref_R, ref_T;
    Lab lab_R, lab_T;
    double MR[6] = {}, MT[6] = {};  ///< xx, yy, zz, xy, xz, yz
    /// Airy terms for a constant index (see node_values): R = B s²/(A + B s²) per polarisation,
    /// s = sin(π u/λ) with the optical path u = 2 n d cos θt.
    double As = 0, Bs = 0, Ap = 0, Bp = 0, u = 0;
};

double quad(const double* M, const XYZ& r) {
    return M[0] * r.x * r.x + M[1] * r.y * r.y + M[2] * r.z * r.z +
           2.0 * (M[3] * r.x * r.y + M[4] * r.x * r.z + M[5] * r.y * r.z);
}
XYZ mul(const double* M, const XYZ& r) {
    return {M[0] * r.x + M[3] * r.y + M[4] * r.z, M[3] * r.x + M[1] * r.y + M[5] * r.z,
            M[4] * r.x + M[5] * r.y + M[2] * r.z};
}

/// The metric tensor of ΔE00² at a reference colour, by central differences of the exact
/// formula (exact for its quadratic part; the step is far below any error the designer meets).
void metric(const XYZ& ref, const Lab& lab, const XYZ& white, double* M) {
    const double h = 1e-6;
    const auto f = [&](const XYZ& dx) {
        const double e = colour::delta_E_CIE2000(lab, colour::XYZ_to_Lab(ref + dx, white));
        return e * e;
    };
    const XYZ e[3] = {XYZ(h, 0, 0), XYZ(0, h, 0), XYZ(0, 0, h)};
    double m[3][3];
    for (int i = 0; i < 3; ++i) m[i][i] = (f(e[i]) + f(-e[i])) / (2 * h * h);
    for (int i = 0; i < 3; ++i)
        for (int k = i + 1; k < 3; ++k) {
            const XYZ p = e[i] + e[k], q = e[i] - e[k];
            m[i][k] = m[k][i] = (f(p) + f(-p) - f(q) - f(-q)) / (8 * h * h);
        }
    M[0] = m[0][0];
    M[1] = m[1][1];
    M[2] = m[2][2];
    M[3] = m[0][1];
    M[4] = m[0][2];
    M[5] = m[1][2];
}

struct GridPoint {
    double d, angle;
};

std::vector<double> even(double a, double b, double step) {
    if (!(b > a)) return {a};
    const int n = std::max(1, static_cast<int>(std::ceil((b - a) / step - 1e-9)));
    std::vector<double> v;
    for (int i = 0; i <= n; ++i) v.push_back(i == n ? b : a + (b - a) * i / n);
    return v;
}

std::vector<GridPoint> make_grid(const DesignSpec& s, bool held_out) {
    const double step = design_thickness_step(s);
    const std::vector<double> d = even(s.thickness_min_nm, s.thickness_max_nm, step);
    const std::vector<double> a = even(s.angle_min_deg, s.angle_max_deg, s.angle_step_deg);
    std::vector<GridPoint> g;
    if (held_out) {
        std::vector<double> dd, aa = {a.front()};
        for (size_t i = 0; i + 1 < d.size(); ++i) dd.push_back(0.5 * (d[i] + d[i + 1]));
        if (dd.empty()) dd = d;
        for (size_t i = 0; i + 1 < a.size(); ++i) aa.push_back(0.5 * (a[i] + a[i + 1]));
        if (a.size() > 1) aa.push_back(a.back());
        for (double ang : aa)
            for (double t : dd) g.push_back({t, ang});
        return g;
    }
    // The colour depends on the optical path u = 2 n d cos θt and, slowly, on θ. Between two
    // design angles θ_{j−1} < θ_j the largest u of the range is 2 n D cos θt(θ_{j−1}): at θ_j the
    // grid goes on beyond D to that u, so every (u, θ) of the range lies between samples.
    const double n = s.options.ior(550.0);
    const auto cos_t = [n](double deg) {
        const double si = std::sin(deg * std::numbers::pi / 180.0) / n;
        return std::sqrt(std::max(0.0, 1 - si * si));
    };
    for (size_t j = 0; j < a.size(); ++j) {
        for (double t : d) g.push_back({t, a[j]});
        if (j == 0 || s.thickness_max_nm <= s.thickness_min_nm) continue;
        const double reach = s.thickness_max_nm * cos_t(a[j - 1]) / cos_t(a[j]);
        for (double t = s.thickness_max_nm + step; t < reach + step; t += step) g.push_back({t, a[j]});
    }
    return g;
}

/// The design data: samples with their references.
struct Data {
    std::vector<Sample> samples;
    XYZ white;
    optics::IorModel ior = optics::IorModel::constant(1.33);
};

Data make_data(const DesignSpec& spec, bool held_out) {
    Data D;
    SchemeOptions o = spec.options;
    o.incoherent_above_nm = -1;
    const auto full = make_scheme("full", o);
    D.white = colour::Colorimeter(o.observer, o.illuminant).white();
    D.ior = o.ior;
    const auto grid = make_grid(spec, held_out);
    D.samples.resize(grid.size());
    tbb::parallel_for(size_t(0), grid.size(), [&](size_t j) {
        Sample& s = D.samples[j];
        s.d = grid[j].d;
        s.angle = grid[j].angle;
        s.ci = cos_deg(s.angle);
        const FilmColour f = full->film(s.d, s.ci);
        s.ref_R = f.R;
        s.ref_T = f.T;
        s.lab_R = colour::XYZ_to_Lab(f.R, D.white);
        s.lab_T = colour::XYZ_to_Lab(f.T, D.white);
        metric(s.ref_R, s.lab_R, D.white, s.MR);
        metric(s.ref_T, s.lab_T, D.white, s.MT);
        if (!D.ior.dispersive()) {
            // Reference: optics/thin_film.h (Born & Wolf §7.6.1): with a = cos θi and
            // b = n cos θt, r_s = (a − b)/(a + b), r_p = (n²a − b)/(n²a + b), and per polarisation
            // T = (1 − r²)² / ((1 − r²)² + 4 r² sin²(φ/2)), φ/2 = 2π b d / λ.
            const double n = D.ior(550.0), a = s.ci, b = std::sqrt(std::max(0.0, n * n - (1 - a * a)));
            const double rs = (a - b) / (a + b), rp = (n * n * a - b) / (n * n * a + b);
            s.As = (1 - rs * rs) * (1 - rs * rs);
            s.Bs = 4 * rs * rs;
            s.Ap = (1 - rp * rp) * (1 - rp * rp);
            s.Bp = 4 * rp * rp;
            s.u = 2 * b * s.d;
        }
    });
    return D;
}

const KernelSettings kPlainKernel{-1.0, false};

/// R at the nodes (and dR/dλ by central differences when asked) for every sample, J × N.
struct NodeValues {
    std::vector<double> R, dR;
};
void node_values(const Data& D, std::span<const double> lambda, bool derivative, NodeValues& out) {
    const size_t N = lambda.size(), J = D.samples.size();
    out.R.resize(J * N);
    if (derivative) out.dR.resize(J * N);
    if (derivative && !D.ior.dispersive()) {
        // Constant index: R and dR/dλ in closed form. With t = u/λ and x = π t, s² = sin² x:
        // R = B s²/(A + B s²), dR/dλ = A B/(A + B s²)² · sin 2x · (−x/λ). sin πf and cos πf for
        // f = t − rint(t) ∈ [−1/2, 1/2] by Taylor polynomials (|error| < 5e-14 at |πf| ≤ π/2),
        // so the loop vectorises; s² = sin² πf and sin 2x = 2 sin πf cos πf need no sign.
        std::vector<double> inv(N);
        for (size_t k = 0; k < N; ++k) inv[k] = 1.0 / lambda[k];
        tbb::parallel_for(size_t(0), J, [&](size_t j) {
            const Sample& s = D.samples[j];
            double* R = out.R.data() + j * N;
            double* dR = out.dR.data() + j * N;
            const double As = s.As, Bs = s.Bs, Ap = s.Ap, Bp = s.Bp, u = s.u;
            for (size_t k = 0; k < N; ++k) {
                const double t = u * inv[k];
                const double f = t - std::rint(t);
                const double y = std::numbers::pi * f, y2 = y * y;
                const double sn =
                    y *
                    (1 + y2 * (-1.0 / 6 +
                               y2 * (1.0 / 120 +
                                     y2 * (-1.0 / 5040 + y2 * (1.0 / 362880 +
                                                               y2 * (-1.0 / 39916800 +
                                                                     y2 * (1.0 / 6227020800.0 +
                                                                           y2 * (-1.0 / 1307674368000.0 +
                                                                                 y2 * (1.0 / 355687428096000.0)))))))));
                const double cs =
                    1 +
                    y2 * (-0.5 + y2 * (1.0 / 24 +
                                       y2 * (-1.0 / 720 +
                                             y2 * (1.0 / 40320 + y2 * (-1.0 / 3628800 +
                                                                       y2 * (1.0 / 479001600.0 +
                                                                             y2 * (-1.0 / 87178291200.0 +
                                                                                   y2 * (1.0 / 20922789888000.0))))))));
                const double s2 = sn * sn;
                const double ds = 2 * sn * cs * (-std::numbers::pi * t * inv[k]);
                const double is = 1 / (As + Bs * s2), ip = 1 / (Ap + Bp * s2);
                R[k] = 0.5 * (Bs * s2 * is + Bp * s2 * ip);
                dR[k] = 0.5 * (As * Bs * is * is + Ap * Bp * ip * ip) * ds;
            }
        });
        return;
    }
    const FilmNodes nodes = FilmNodes::make(lambda, D.ior);
    FilmNodes up, down;
    const double h = 1e-3;  // nm: truncation ~1e-7 relative up to 30 µm of optical path
    if (derivative) {
        std::vector<double> lu(lambda.begin(), lambda.end()), ld(lambda.begin(), lambda.end());
        for (size_t k = 0; k < N; ++k) {
            lu[k] += h;
            ld[k] -= h;
        }
        up = FilmNodes::make(lu, D.ior);
        down = FilmNodes::make(ld, D.ior);
    }
    tbb::parallel_for(size_t(0), J, [&](size_t j) {
        thread_local std::vector<double> t, ru, rd;
        t.resize(N);
        const Sample& s = D.samples[j];
        double* R = out.R.data() + j * N;
        film_kernel<double>(nodes, s.d, s.ci, R, t.data(), kPlainKernel);
        if (!derivative) return;
        ru.resize(N);
        rd.resize(N);
        film_kernel<double>(up, s.d, s.ci, ru.data(), t.data(), kPlainKernel);
        film_kernel<double>(down, s.d, s.ci, rd.data(), t.data(), kPlainKernel);
        double* dR = out.dR.data() + j * N;
        for (size_t k = 0; k < N; ++k) dR[k] = (ru[k] - rd[k]) / (2 * h);
    });
}

XYZ predict(const double* R, std::span<const XYZ> w) {
    XYZ p(0, 0, 0);
    for (size_t k = 0; k < w.size(); ++k) p += w[k] * R[k];
    return p;
}

/// True ΔE00 of the reflected and transmitted colour at every sample.
void true_errors(const Data& D, const NodeValues& V, std::span<const XYZ> w, std::vector<double>& eR,
                 std::vector<double>& eT) {
    const size_t N = w.size(), J = D.samples.size();
    eR.resize(J);
    eT.resize(J);
    XYZ wsum(0, 0, 0);
    for (const auto& x : w) wsum += x;
    tbb::parallel_for(size_t(0), J, [&](size_t j) {
        const Sample& s = D.samples[j];
        const XYZ pR = predict(V.R.data() + j * N, w);
        const XYZ pT = wsum - pR;  // Σ w_k (1 − R_k)
        eR[j] = colour::delta_E_CIE2000(s.lab_R, colour::XYZ_to_Lab(pR, D.white));
        eT[j] = colour::delta_E_CIE2000(s.lab_T, colour::XYZ_to_Lab(pT, D.white));
    });
}

/// The q-th percentile (q in percent) by the program's one definition (common/statistics.h).
double percentile_of(std::vector<double> v, double q) { return select_percentile(std::span<double>(v), q / 100.0); }

DesignStats stats_of(const Data& D, const std::vector<double>& eR, const std::vector<double>& eT, double q) {
    DesignStats st;
    st.count = eR.size();
    std::vector<double> both(eR.size());
    double sum = 0;
    for (size_t j = 0; j < eR.size(); ++j) {
        both[j] = std::max(eR[j], eT[j]);
        sum += eR[j];
        if (eR[j] > st.max_R || j == 0) {
            st.max_R = eR[j];
            st.max_at_nm = D.samples[j].d;
            st.max_at_deg = D.samples[j].angle;
        }
        st.max_T = std::max(st.max_T, eT[j]);
    }
    st.mean_R = eR.empty() ? 0 : sum / static_cast<double>(eR.size());
    st.p99_R = percentile_of(eR, 99);
    st.objective = percentile_of(both, q);
    return st;
}

// ---- parametrisation ---------------------------------------------------------------------

/// Nodes from gap logits z (N + 1 of them): gaps g_i = m_i + F softmax(z)_i with m = 0 at the
/// two ends and min_spacing between nodes, F = 400 − (N − 1)·min_spacing; λ_k = 380 + Σ_{i≤k} g_i.
/// Every z gives ordered nodes inside [380, 780] that are at least min_spacing apart.
struct NodeMap {
    size_t N;
    double spacing, F;
    NodeMap(size_t n, double min_spacing)
        : N(n), spacing(min_spacing), F(400.0 - static_cast<double>(n - 1) * min_spacing) {}
    double floor_gap(size_t i) const { return i == 0 || i == N ? 0.0 : spacing; }
    void softmax(const double* z, std::vector<double>& s) const {
        s.resize(N + 1);
        double m = z[0];
        for (size_t i = 1; i <= N; ++i) m = std::max(m, z[i]);
        double sum = 0;
        for (size_t i = 0; i <= N; ++i) sum += (s[i] = std::exp(z[i] - m));
        for (auto& v : s) v /= sum;
    }
    void nodes(const double* z, std::vector<double>& lambda) const {
        std::vector<double> s;
        softmax(z, s);
        lambda.resize(N);
        double x = kLambdaMin;
        for (size_t k = 0; k < N; ++k) {
            x += floor_gap(k) + F * s[k];
            lambda[k] = std::min(x, kLambdaMax);
        }
    }
    /// z for given ascending nodes (gaps below their floor are lifted to a small excess).
    std::vector<double> logits(std::span<const double> lambda) const {
        std::vector<double> e(N + 1);
        double prev = kLambdaMin, sum = 0;
        for (size_t i = 0; i <= N; ++i) {
            const double next = i < N ? lambda[i] : kLambdaMax;
            e[i] = std::max(next - prev - floor_gap(i), 1e-3 * F / static_cast<double>(N + 1));
            sum += e[i];
            prev = next;
        }
        std::vector<double> z(N + 1);
        for (size_t i = 0; i <= N; ++i) z[i] = std::log(e[i] / sum);
        return z;
    }
    /// ∂G/∂z from ∂G/∂λ.
    void chain(const double* z, const std::vector<double>& g_lambda, double* g_z) const {
        std::vector<double> s;
        softmax(z, s);
        std::vector<double> gamma(N + 1, 0.0);  // ∂G/∂g_i = Σ_{k ≥ i} ∂G/∂λ_k
        double acc = 0;
        for (size_t i = N; i-- > 0;) {
            acc += g_lambda[i];
            gamma[i] = acc;
        }
        double mean = 0;
        for (size_t i = 0; i <= N; ++i) mean += gamma[i] * s[i];
        for (size_t l = 0; l <= N; ++l) g_z[l] = F * s[l] * (gamma[l] - mean);
    }
};

/// Weights from free variables v (3N): w_k,c = a_c v_k,c + (white_c − a_c Σ_k v_k,c)/N, the
/// projection onto Σ_k w_k = white, with a_c = white_c / N so that v is of order one.
struct WeightMap {
    size_t N;
    XYZ white;
    double a[3];
    WeightMap(size_t n, const XYZ& w) : N(n), white(w) {
        for (int c = 0; c < 3; ++c) a[c] = w[c] / static_cast<double>(n);
    }
    void weights(const double* v, std::vector<XYZ>& w) const {
        w.resize(N);
        for (int c = 0; c < 3; ++c) {
            double sum = 0;
            for (size_t k = 0; k < N; ++k) sum += a[c] * v[3 * k + c];
            const double shift = (white[c] - sum) / static_cast<double>(N);
            for (size_t k = 0; k < N; ++k) w[k][c] = a[c] * v[3 * k + c] + shift;
        }
    }
    void variables(const std::vector<XYZ>& w, double* v) const {
        for (size_t k = 0; k < N; ++k)
            for (int c = 0; c < 3; ++c) v[3 * k + c] = w[k][c] / a[c];
    }
    void chain(const std::vector<XYZ>& g_w, double* g_v) const {
        for (int c = 0; c < 3; ++c) {
            double mean = 0;
            for (size_t k = 0; k < N; ++k) mean += g_w[k][c];
            mean /= static_cast<double>(N);
            for (size_t k = 0; k < N; ++k) g_v[3 * k + c] = a[c] * (g_w[k][c] - mean);
        }
    }
};

// ---- the p-norm objective ----------------------------------------------------------------

struct Problem {
    const Data* data;
    const DesignSpec* spec;
    NodeMap nodes;
    WeightMap wmap;
    double p = 2;
    bool fix_nodes = false;
    std::vector<double> fixed_lambda;   ///< the nodes when fix_nodes
    std::vector<unsigned char> active;  ///< samples in the objective (percentile trimming)
    double bound[3];                    ///< weight bounds per channel
    long evaluations = 0;
    // scratch
    NodeValues V;
    std::vector<double> lambda, uR, uT, aR, aT;
    std::vector<XYZ> w, r;
    // best seen (NLopt may end on a worse point after a failed line search)
    double best_f = std::numeric_limits<double>::infinity();
    std::vector<double> best_x;

    Problem(const Data& d, const DesignSpec& s)
        : data(&d),
          spec(&s),
          nodes(static_cast<size_t>(s.nodes), s.min_spacing_nm),
          wmap(static_cast<size_t>(s.nodes), d.white) {
        active.assign(d.samples.size(), 1);
        for (int c = 0; c < 3; ++c) bound[c] = s.weight_bound * d.white[c];
    }
    size_t N() const { return nodes.N; }
    size_t nz() const { return fix_nodes ? 0 : N() + 1; }
    size_t dim() const { return nz() + 3 * N(); }

    void unpack(const double* x) {
        if (fix_nodes)
            lambda = fixed_lambda;
        else
            nodes.nodes(x, lambda);
        wmap.weights(x + nz(), w);
    }

    /// log of the p-norm (mean over the active terms) of the linearised ΔE00, plus the weight
    /// bound penalty; gradient into g when non-null.
    double value(const double* x, double* g) {
        ++evaluations;
        unpack(x);
        const size_t n = N(), J = data->samples.size();
        node_values(*data, lambda, g != nullptr && !fix_nodes, V);
        uR.resize(J);
        uT.resize(J);
        r.resize(J);
        tbb::parallel_for(size_t(0), J, [&](size_t j) {
            const Sample& s = data->samples[j];
            r[j] = predict(V.R.data() + j * n, w) - s.ref_R;
            uR[j] = std::max(0.0, quad(s.MR, r[j]));
            uT[j] = std::max(0.0, quad(s.MT, r[j]));  // transmitted error = −r (Σw = white)
        });
        double umax = 0;
        size_t count = 0;
        for (size_t j = 0; j < J; ++j)
            if (active[j]) {
                umax = std::max({umax, uR[j], uT[j]});
                count += 2;
            }
        umax = std::max(umax, 1e-300);
        double S = 0;
        const double h = 0.5 * p;
        // (u/umax)^(p/2) for every term, by repeated squaring when p/2 is a power of two.
        const auto power = [h](double q) {
            double e = h;
            if (e >= 1 && std::ldexp(1.0, std::ilogb(e)) == e) {
                double v = q;
                for (; e > 1; e *= 0.5) v *= v;
                return v;
            }
            return std::pow(q, h);
        };
        aR.resize(J);
        aT.resize(J);
        for (size_t j = 0; j < J; ++j) {
            aR[j] = power(uR[j] / umax);
            aT[j] = power(uT[j] / umax);
            if (active[j]) S += aR[j] + aT[j];
        }
        double f = 0.5 * std::log(umax) + std::log(S / static_cast<double>(count)) / p;
        // Weight bounds.
        const double mu = 10;
        double pen = 0;
        for (size_t k = 0; k < n; ++k)
            for (int c = 0; c < 3; ++c) {
                const double ex = std::abs(w[k][c]) / bound[c] - 1;
                if (ex > 0) pen += mu * ex * ex;
            }
        f += pen;
        if (g) {
            const size_t blocks = (J + kBlock - 1) / kBlock;
            std::vector<std::vector<double>> part(blocks);
            tbb::parallel_for(size_t(0), blocks, [&](size_t b) {
                auto& acc = part[b];
                acc.assign(4 * n, 0.0);  // 3n weight gradients, then n node gradients
                for (size_t j = b * kBlock; j < std::min(J, (b + 1) * kBlock); ++j) {
                    if (!active[j]) continue;
                    const Sample& s = data->samples[j];
                    // (u/umax)^(h−1) = (u/umax)^h / (u/umax); 1 at h = 1, 0 at u = 0 otherwise.
                    const double xR = uR[j] / umax, xT = uT[j] / umax;
                    const double cR = h == 1 ? 1 : xR > 0 ? aR[j] / xR : 0;
                    const double cT = h == 1 ? 1 : xT > 0 ? aT[j] / xT : 0;
                    const XYZ gr = (mul(s.MR, r[j]) * cR + mul(s.MT, r[j]) * cT) / (umax * S);
                    const double* R = V.R.data() + j * n;
                    for (size_t k = 0; k < n; ++k) {
                        acc[3 * k] += gr.x * R[k];
                        acc[3 * k + 1] += gr.y * R[k];
                        acc[3 * k + 2] += gr.z * R[k];
                    }
                    if (!fix_nodes) {
                        const double* dR = V.dR.data() + j * n;
                        for (size_t k = 0; k < n; ++k) acc[3 * n + k] += gr.dot(w[k]) * dR[k];
                    }
                }
            });
            std::vector<XYZ> gw(n, XYZ(0, 0, 0));
            std::vector<double> gl(n, 0.0);
            for (const auto& acc : part) {
                if (acc.empty()) continue;
                for (size_t k = 0; k < n; ++k) {
                    gw[k] += XYZ(acc[3 * k], acc[3 * k + 1], acc[3 * k + 2]);
                    gl[k] += acc[3 * n + k];
                }
            }
            for (size_t k = 0; k < n; ++k)
                for (int c = 0; c < 3; ++c) {
                    const double ex = std::abs(w[k][c]) / bound[c] - 1;
                    if (ex > 0) gw[k][c] += 2 * mu * ex * (w[k][c] > 0 ? 1 : -1) / bound[c];
                }
            if (!fix_nodes) nodes.chain(x, gl, g);
            wmap.chain(gw, g + nz());
        }
        if (std::isfinite(f) && f < best_f) {
            best_f = f;
            best_x.assign(x, x + dim());
        }
        return f;
    }
};

double nlopt_value(unsigned n, const double* x, double* grad, void* data) {
    (void)n;
    return static_cast<Problem*>(data)->value(x, grad);
}

/// Equality-constrained weighted least squares for fixed nodes (the p = 2 start): minimises
/// Σ_j r_jᵀ (M_R + M_T) r_j with Σ_k w_k = white, through the KKT system.
std::vector<XYZ> least_squares_weights(const Data& D, std::span<const double> lambda,
                                       const std::vector<unsigned char>& active) {
    const size_t N = lambda.size(), J = D.samples.size(), n3 = 3 * N;
    NodeValues V;
    node_values(D, lambda, false, V);
    const size_t blocks = (J + kBlock - 1) / kBlock;
    std::vector<Eigen::MatrixXd> Hs(blocks);
    std::vector<Eigen::VectorXd> bs(blocks);
    tbb::parallel_for(size_t(0), blocks, [&](size_t b) {
        Eigen::MatrixXd H = Eigen::MatrixXd::Zero(static_cast<long>(n3), static_cast<long>(n3));
        Eigen::VectorXd v = Eigen::VectorXd::Zero(static_cast<long>(n3));
        for (size_t j = b * kBlock; j < std::min(J, (b + 1) * kBlock); ++j) {
            if (!active[j]) continue;
            const Sample& s = D.samples[j];
            double M[6];
            for (int i = 0; i < 6; ++i) M[i] = s.MR[i] + s.MT[i];
            const double Mf[3][3] = {{M[0], M[3], M[4]}, {M[3], M[1], M[5]}, {M[4], M[5], M[2]}};
            const XYZ Mref = mul(M, s.ref_R);
            const double* R = V.R.data() + j * N;
            for (size_t k = 0; k < N; ++k) {
                for (int c = 0; c < 3; ++c) v(static_cast<long>(3 * k + c)) += Mref[c] * R[k];
                for (size_t l = 0; l < N; ++l) {
                    const double rr = R[k] * R[l];
                    for (int c = 0; c < 3; ++c)
                        for (int e = 0; e < 3; ++e)
                            H(static_cast<long>(3 * k + c), static_cast<long>(3 * l + e)) += Mf[c][e] * rr;
                }
            }
        }
        Hs[b] = std::move(H);
        bs[b] = std::move(v);
    });
    const long m = static_cast<long>(n3 + 3);
    Eigen::MatrixXd K = Eigen::MatrixXd::Zero(m, m);
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(m);
    for (size_t b = 0; b < blocks; ++b) {
        K.topLeftCorner(static_cast<long>(n3), static_cast<long>(n3)) += Hs[b];
        rhs.head(static_cast<long>(n3)) += bs[b];
    }
    const double ridge = 1e-12 * K.topLeftCorner(static_cast<long>(n3), static_cast<long>(n3)).trace() / double(n3);
    for (long i = 0; i < static_cast<long>(n3); ++i) K(i, i) += ridge;
    for (size_t k = 0; k < N; ++k)
        for (int c = 0; c < 3; ++c) {
            K(static_cast<long>(n3) + c, static_cast<long>(3 * k + c)) = 1;
            K(static_cast<long>(3 * k + c), static_cast<long>(n3) + c) = 1;
        }
    for (int c = 0; c < 3; ++c) rhs(static_cast<long>(n3) + c) = D.white[c];
    const Eigen::VectorXd sol = K.fullPivLu().solve(rhs);
    std::vector<XYZ> w(N);
    for (size_t k = 0; k < N; ++k)
        w[k] = XYZ(sol(static_cast<long>(3 * k)), sol(static_cast<long>(3 * k + 1)), sol(static_cast<long>(3 * k + 2)));
    return w;
}

/// Runs the p-norm continuation from x (in place); returns "p2:… p4:… …", the p-norm (the
/// linearised ΔE00) reached at each stage.
std::string continuation(Problem& P, std::vector<double>& x, double p_first = 2) {
    const DesignSpec& s = *P.spec;
    nlopt_opt opt = nlopt_create(NLOPT_LD_LBFGS, static_cast<unsigned>(P.dim()));
    nlopt_set_min_objective(opt, nlopt_value, &P);
    nlopt_set_maxeval(opt, s.iterations_per_stage);
    nlopt_set_ftol_rel(opt, 1e-10);
    nlopt_set_vector_storage(opt, 10);
    std::vector<double> eR, eT;
    std::string line;
    for (double p = p_first; p <= s.max_p * 1.0001; p *= 2) {
        P.p = p;
        if (s.percentile < 100) {
            // Trimmed objective: the samples above the percentile at the start of the stage
            // are left out of this stage.
            P.unpack(x.data());
            node_values(*P.data, P.lambda, false, P.V);
            true_errors(*P.data, P.V, P.w, eR, eT);
            std::vector<double> both(eR.size());
            for (size_t j = 0; j < eR.size(); ++j) both[j] = std::max(eR[j], eT[j]);
            const double cut = percentile_of(both, s.percentile);
            for (size_t j = 0; j < both.size(); ++j) P.active[j] = both[j] <= cut;
        }
        P.best_f = std::numeric_limits<double>::infinity();
        double f = 0;
        nlopt_optimize(opt, x.data(), &f);
        if (!P.best_x.empty() && P.best_f < std::numeric_limits<double>::infinity()) x = P.best_x;
        char buf[64];
        std::snprintf(buf, sizeof buf, " p%g:%.3g", p, std::exp(P.best_f));
        line += buf;
    }
    nlopt_destroy(opt);
    return line;
}

// ---- the epigraph polish -------------------------------------------------------------------

/// Variables x = (λ_1..λ_N, v (3N), t); the weights are WeightMap(v), so Σ_k w_k = white holds
/// by construction and the constraints are inequalities only (CCSA).
struct Polish {
    const Data* data = nullptr;
    const DesignSpec* spec = nullptr;
    size_t N = 0;
    const WeightMap* wmap = nullptr;
    Data sub;  ///< the samples with an active constraint
    /// The active constraints: (index into sub, transmitted colour?).
    std::vector<std::pair<size_t, bool>> entries;
    long evaluations = 0;
    NodeValues V;
    std::vector<XYZ> w;
    std::vector<double> lambda;

    void unpack(const double* x) {
        lambda.assign(x, x + N);
        wmap->weights(x + N, w);
    }
};

/// ΔE00 of prediction p against a reference Lab and its gradient in XYZ (forward differences:
/// the step is 1e-8 of the white, far below the errors the polish works on).
double de_and_gradient(const Lab& ref, const XYZ& p, const XYZ& white, XYZ& grad) {
    const double e = colour::delta_E_CIE2000(ref, colour::XYZ_to_Lab(p, white));
    for (int c = 0; c < 3; ++c) {
        const double h = 1e-8 * white[c];
        XYZ a = p;
        a[c] += h;
        grad[c] = (colour::delta_E_CIE2000(ref, colour::XYZ_to_Lab(a, white)) - e) / h;
    }
    return e;
}

double polish_objective(unsigned n, const double* x, double* grad, void*) {
    if (grad) {
        std::fill(grad, grad + n, 0.0);
        grad[n - 1] = 1;
    }
    return x[n - 1];
}

/// Constraints ΔE00(x) − t ≤ 0 for the active (sample, colour) entries.
void polish_constraints(unsigned m, double* result, unsigned n, const double* x, double* grad, void* data) {
    auto& P = *static_cast<Polish*>(data);
    ++P.evaluations;
    P.unpack(x);
    const size_t N = P.N, A = P.sub.samples.size();
    const double t = x[n - 1];
    node_values(P.sub, P.lambda, grad != nullptr, P.V);
    XYZ wsum(0, 0, 0);
    for (const auto& v : P.w) wsum += v;
    if (grad) std::fill(grad, grad + size_t(m) * n, 0.0);
    std::vector<XYZ> pR(A);
    for (size_t a = 0; a < A; ++a) pR[a] = predict(P.V.R.data() + a * N, P.w);
    tbb::parallel_for(size_t(0), P.entries.size(), [&](size_t i) {
        const auto [a, transmitted] = P.entries[i];
        const Sample& s = P.sub.samples[a];
        const double* R = P.V.R.data() + a * N;
        XYZ g;
        // pR = Σ w_k R_k, pT = Σ w_k (1 − R_k).
        const double e = transmitted ? de_and_gradient(s.lab_T, wsum - pR[a], P.sub.white, g)
                                     : de_and_gradient(s.lab_R, pR[a], P.sub.white, g);
        result[i] = e - t;
        if (!grad) return;
        double* gr = grad + i * n;
        const double* dR = P.V.dR.data() + a * N;
        thread_local std::vector<XYZ> gw;
        gw.resize(N);
        const double sign = transmitted ? -1 : 1;
        for (size_t k = 0; k < N; ++k) {
            gr[k] = sign * g.dot(P.w[k]) * dR[k];
            gw[k] = g * (transmitted ? 1 - R[k] : R[k]);
        }
        P.wmap->chain(gw, gr + N);
        gr[n - 1] = -1;
    });
}

struct LinearData {
    size_t N;
    double spacing;
    const WeightMap* wmap;
    double bound[3];
    /// The weight bounds that the trust region can reach: (node, channel, sign).
    std::vector<std::tuple<size_t, int, int>> bounds;
};
/// Node spacing λ_k − λ_{k+1} + spacing ≤ 0 and the listed weight bounds ±w_k,c − B_c ≤ 0
/// (linear in v).
void linear_constraints(unsigned m, double* result, unsigned n, const double* x, double* grad, void* data) {
    const auto& L = *static_cast<const LinearData*>(data);
    const size_t N = L.N;
    if (grad) std::fill(grad, grad + size_t(m) * n, 0.0);
    size_t i = 0;
    for (size_t k = 0; k + 1 < N; ++k, ++i) {
        result[i] = x[k] - x[k + 1] + L.spacing;
        if (grad) {
            grad[i * n + k] = 1;
            grad[i * n + k + 1] = -1;
        }
    }
    std::vector<XYZ> w;
    L.wmap->weights(x + N, w);
    const double inv_n = 1.0 / static_cast<double>(N);
    for (const auto& [k, c, sign] : L.bounds) {
        result[i] = sign * w[k][c] - L.bound[c];
        if (grad)  // ∂w_k,c/∂v_l,c = a_c (δ_kl − 1/N)
            for (size_t l = 0; l < N; ++l)
                grad[i * n + N + 3 * l + size_t(c)] = sign * L.wmap->a[c] * ((k == l ? 1.0 : 0.0) - inv_n);
        ++i;
    }
}

/// Minimax polish of nodes and weights (in place) by exchange rounds: CCSA on the epigraph form
/// over an active set of samples, inside a trust region (nodes ±6 nm, weights ±25 % of white/N);
/// then the true errors on the whole design grid: the samples that the round's solution violates
/// join the active set, and the solution is kept only when it lowers the worst error on the whole
/// grid. Returns the largest true ΔE00 (R and T) on the design grid.
double polish(const Data& D, const DesignSpec& spec, std::vector<double>& lambda, std::vector<XYZ>& w, long& evals) {
    const size_t N = lambda.size(), n = 4 * N + 1, J = D.samples.size();
    NodeValues V;
    std::vector<double> eR, eT;
    const auto worst = [&](const std::vector<double>& l, const std::vector<XYZ>& ww) {
        node_values(D, l, false, V);
        true_errors(D, V, ww, eR, eT);
        double m = 0;
        for (size_t j = 0; j < eR.size(); ++j) m = std::max({m, eR[j], eT[j]});
        return m;
    };
    double best = worst(lambda, w);
    const WeightMap wmap(N, D.white);
    Polish P;
    P.data = &D;
    P.spec = &spec;
    P.N = N;
    P.wmap = &wmap;
    P.sub.white = D.white;
    P.sub.ior = D.ior;
    LinearData lin{N, spec.min_spacing_nm, &wmap, {}, {}};
    for (int c = 0; c < 3; ++c) lin.bound[c] = spec.weight_bound * D.white[c];
    const bool debug = std::getenv("PLATEAU_DEBUG_POLISH") != nullptr;
    constexpr size_t kMaxActive = 1500;
    std::vector<unsigned char> inR(J, 0), inT(J, 0);  // active constraints: reflected, transmitted
    const auto add = [&](double level) {
        size_t added = 0, count = 0;
        for (size_t j = 0; j < J; ++j) count += inR[j] + inT[j];
        std::vector<std::pair<double, size_t>> order;  // index 2j: reflected, 2j + 1: transmitted
        for (size_t j = 0; j < J; ++j) {
            if (!inR[j] && eR[j] >= level) order.push_back({eR[j], 2 * j});
            if (!inT[j] && eT[j] >= level) order.push_back({eT[j], 2 * j + 1});
        }
        std::sort(order.begin(), order.end(),
                  [](auto a, auto b) { return a.first > b.first || (a.first == b.first && a.second < b.second); });
        for (const auto& [e, i] : order) {
            if (count + added >= kMaxActive) break;
            (i % 2 ? inT : inR)[i / 2] = 1;
            ++added;
        }
        return added;
    };
    add(0.5 * best);
    for (int round = 0; round < spec.polish_rounds; ++round) {
        P.sub.samples.clear();
        P.entries.clear();
        for (size_t j = 0; j < J; ++j) {
            if (!inR[j] && !inT[j]) continue;
            if (inR[j]) P.entries.push_back({P.sub.samples.size(), false});
            if (inT[j]) P.entries.push_back({P.sub.samples.size(), true});
            P.sub.samples.push_back(D.samples[j]);
        }
        const size_t A = P.entries.size();
        lin.bounds.clear();
        for (size_t k = 0; k < N; ++k)
            for (int c = 0; c < 3; ++c)
                for (int sign : {1, -1})  // reachable inside the trust region: |Δw| ≤ 0.5 a_c
                    if (sign * w[k][c] + 0.5 * wmap.a[c] > lin.bound[c]) lin.bounds.push_back({k, c, sign});
        std::vector<double> x(n), lo(n), hi(n);
        for (size_t k = 0; k < N; ++k) {
            x[k] = lambda[k];
            lo[k] = std::max(kLambdaMin, lambda[k] - 6);
            hi[k] = std::min(kLambdaMax, lambda[k] + 6);
        }
        wmap.variables(w, x.data() + N);
        for (size_t i = N; i < 4 * N; ++i) {
            lo[i] = x[i] - 0.25;
            hi[i] = x[i] + 0.25;
        }
        x[n - 1] = best * 1.0001;
        lo[n - 1] = 0;
        hi[n - 1] = 2 * best + 1;
        nlopt_opt opt = nlopt_create(NLOPT_LD_CCSAQ, static_cast<unsigned>(n));
        nlopt_set_lower_bounds(opt, lo.data());
        nlopt_set_upper_bounds(opt, hi.data());
        nlopt_set_min_objective(opt, polish_objective, nullptr);
        const std::vector<double> tol_e(A, 1e-9);
        nlopt_add_inequality_mconstraint(opt, static_cast<unsigned>(A), polish_constraints, &P, tol_e.data());
        const size_t nlin = (N - 1) + lin.bounds.size();
        const std::vector<double> tol_l(nlin, 1e-12);
        nlopt_add_inequality_mconstraint(opt, static_cast<unsigned>(nlin), linear_constraints, &lin, tol_l.data());
        // The CCSA dual is small; its default iteration limit (1e5) costs far more than it gains.
        nlopt_set_param(opt, "dual_maxeval", 200);
        nlopt_set_param(opt, "dual_ftol_rel", 1e-12);
        nlopt_set_maxeval(opt, 40);
        nlopt_set_ftol_rel(opt, 1e-6);
        double f = 0;
        const nlopt_result res = nlopt_optimize(opt, x.data(), &f);
        nlopt_destroy(opt);
        std::vector<double> l2(x.begin(), x.begin() + static_cast<long>(N));
        std::vector<XYZ> w2;
        wmap.weights(x.data() + N, w2);
        bool ok = true;
        for (size_t k = 0; k < N; ++k) {
            ok = ok && std::isfinite(l2[k]) && std::isfinite(w2[k].x) && std::isfinite(w2[k].y) &&
                 std::isfinite(w2[k].z);
            if (k > 0) ok = ok && l2[k] - l2[k - 1] >= spec.min_spacing_nm * (1 - 1e-9);
        }
        if (!ok) break;
        const double e = worst(l2, w2);
        const size_t added = add(std::max(f, 0.0) * 1.02);  // violators of this round's solution join
        if (debug)
            std::fprintf(stderr, "polish round %d: %zu active, result %d, t %.5g, true max %.5g (best %.5g), +%zu\n",
                         round, A, int(res), f, e, best, added);
        if (e < best) {
            const bool small = e > best * (1 - 2e-3) && added == 0;
            best = e;
            lambda = l2;
            w = w2;
            if (small) break;
        } else {
            worst(lambda, w);  // errors of the kept solution for the next active set
            if (added == 0) break;
        }
    }
    evals += P.evaluations;
    return best;
}

// ---- starts -----------------------------------------------------------------------------

std::vector<double> start_nodes(int kind, size_t N) {
    std::vector<double> l(N);
    if (kind == 0) {  // even in wavenumber, trapezoid-like: the nodes of wavenumberN
        const double s0 = 1.0 / kLambdaMax, s1 = 1.0 / kLambdaMin;
        for (size_t i = 0; i < N; ++i) {
            const double u = N == 1 ? 0.5 : (static_cast<double>(i) + 0.5) / static_cast<double>(N);
            l[N - 1 - i] = 1.0 / (s0 + (s1 - s0) * u);
        }
    } else if (kind == 2) {  // Gauss–Legendre on [380, 780]
        const auto s = make_scheme("gauss" + std::to_string(N), SchemeOptions{});
        l = dynamic_cast<const SpectralPathScheme&>(*s).nodes_nm();
    } else {  // even in wavelength, cell centres
        for (size_t i = 0; i < N; ++i)
            l[i] = kLambdaMin + 400.0 * (static_cast<double>(i) + 0.5) / static_cast<double>(N);
    }
    return l;
}

const char* start_name(int kind) { return kind == 0 ? "wavenumber" : kind == 1 ? "uniform" : "gauss"; }

double normal01(std::uint64_t& state) {
    // Box–Muller on two hashed uniforms.
    state = splitmix64(state);
    const double u1 = std::max(uniform01(state), 1e-300);
    state = splitmix64(state);
    const double u2 = uniform01(state);
    return std::sqrt(-2 * std::log(u1)) * std::cos(2 * std::numbers::pi * u2);
}

}  // namespace

double design_thickness_step(const DesignSpec& s) {
    if (s.thickness_step_nm > 0) return s.thickness_step_nm;
    return std::clamp((s.thickness_max_nm - s.thickness_min_nm) / 400.0, 1.0, 5.0);
}

void validate(const DesignSpec& s) {
    if (s.nodes < 3 || s.nodes > 256) throw Error("--nodes: '" + std::to_string(s.nodes) + "': must be in [3, 256]");
    if (!(s.thickness_min_nm >= 0 && s.thickness_max_nm > s.thickness_min_nm && s.thickness_max_nm <= 1e5))
        throw Error("--thickness: '" + format_shortest(s.thickness_min_nm) + ":" + format_shortest(s.thickness_max_nm) +
                    "': expected 0 <= MIN < MAX <= 100000 nm");
    if (!(s.angle_min_deg >= 0 && s.angle_max_deg >= s.angle_min_deg && s.angle_max_deg <= 89))
        throw Error("--angles: '" + format_shortest(s.angle_min_deg) + ":" + format_shortest(s.angle_max_deg) +
                    "': expected 0 <= MIN <= MAX <= 89 degrees");
    if (!(s.min_spacing_nm > 0 && s.min_spacing_nm * (s.nodes - 1) < 0.9 * 400))
        throw Error("--min-spacing: '" + format_shortest(s.min_spacing_nm) + "': " + std::to_string(s.nodes) +
                    " nodes at this spacing do not fit in 380-780 nm (need spacing > 0 and (N-1)*spacing < 360)");
    if (!(s.weight_bound >= 0.05 && s.weight_bound <= 100))
        throw Error("--weight-bound: '" + format_shortest(s.weight_bound) + "': must be in [0.05, 100]");
    if (!(s.percentile >= 50 && s.percentile <= 100))
        throw Error("--percentile: '" + format_shortest(s.percentile) + "': must be in [50, 100]");
    if (!(s.target_dE00 >= 0 && s.target_dE00 <= 100))
        throw Error("--target: '" + format_shortest(s.target_dE00) + "': must be in [0, 100] dE00");
    if (s.starts < 1 || s.starts > 1000)
        throw Error("--starts: '" + std::to_string(s.starts) + "': must be in [1, 1000]");
    if (!(s.thickness_step_nm >= 0 && s.thickness_step_nm <= 100))
        throw Error("--thickness-step: '" + format_shortest(s.thickness_step_nm) +
                    "': must be in (0, 100] nm (0 = automatic)");
    if (!(s.angle_step_deg > 0 && s.angle_step_deg <= 90))
        throw Error("--angle-step: '" + format_shortest(s.angle_step_deg) + "': must be in (0, 90] degrees");
    const double cells = (s.thickness_max_nm - s.thickness_min_nm) / design_thickness_step(s) *
                         ((s.angle_max_deg - s.angle_min_deg) / s.angle_step_deg + 1);
    if (cells > 2e5) throw Error("--thickness-step/--angle-step: the design grid would have more than 2e5 samples");
}

bool make_white_exact(std::vector<XYZ>& w, const XYZ& white) {
    if (w.empty()) return false;
    const size_t last = w.size() - 1;
    for (int c = 0; c < 3; ++c) {
        const auto sum = [&] {
            double s = 0;
            for (const auto& v : w) s += v[c];
            return s;
        };
        // The node-order sum is fl(P + w_last) with P the sum of the others: w_last = white − P
        // is exact when P is within a factor 2 of the white (Sterbenz), and then P + w_last is
        // the white exactly. Otherwise step w_last by ulps towards the white.
        double P = 0;
        for (size_t k = 0; k < last; ++k) P += w[k][c];
        w[last][c] = white[c] - P;
        for (int it = 0; it < 200 && sum() != white[c]; ++it)
            w[last][c] = std::nextafter(w[last][c], sum() < white[c] ? 1e300 : -1e300);
        if (sum() != white[c]) return false;
    }
    return true;
}

struct DesignGrid::Impl {
    Data data;
    double percentile = 100;
};

DesignGrid::DesignGrid(const DesignSpec& spec, bool held_out) : m(std::make_unique<Impl>()) {
    m->data = make_data(spec, held_out);
    m->percentile = spec.percentile;
}
DesignGrid::~DesignGrid() = default;
DesignGrid::DesignGrid(DesignGrid&&) noexcept = default;
size_t DesignGrid::size() const { return m->data.samples.size(); }

DesignStats DesignGrid::evaluate(std::span<const double> lambda, std::span<const XYZ> w) const {
    NodeValues V;
    node_values(m->data, lambda, false, V);
    std::vector<double> eR, eT;
    true_errors(m->data, V, w, eR, eT);
    return stats_of(m->data, eR, eT, m->percentile);
}

DesignStats DesignGrid::evaluate(const Scheme& scheme) const {
    const Data& D = m->data;
    std::vector<double> eR(D.samples.size()), eT(D.samples.size());
    tbb::parallel_for(size_t(0), D.samples.size(), [&](size_t j) {
        const Sample& s = D.samples[j];
        const FilmColour f = scheme.film(s.d, s.ci);
        eR[j] = colour::delta_E_CIE2000(s.lab_R, colour::XYZ_to_Lab(f.R, D.white));
        eT[j] = colour::delta_E_CIE2000(s.lab_T, colour::XYZ_to_Lab(f.T, D.white));
    });
    return stats_of(D, eR, eT, m->percentile);
}

std::vector<DesignGrid::PointError> DesignGrid::point_errors(const Scheme& scheme) const {
    const Data& D = m->data;
    std::vector<PointError> out(D.samples.size());
    tbb::parallel_for(size_t(0), D.samples.size(), [&](size_t j) {
        const Sample& s = D.samples[j];
        const FilmColour f = scheme.film(s.d, s.ci);
        out[j] = {s.d, s.angle, colour::delta_E_CIE2000(s.lab_R, colour::XYZ_to_Lab(f.R, D.white)),
                  colour::delta_E_CIE2000(s.lab_T, colour::XYZ_to_Lab(f.T, D.white))};
    });
    return out;
}

DesignStats evaluate_design(std::span<const double> lambda, std::span<const XYZ> w, const DesignSpec& spec,
                            bool held_out) {
    return DesignGrid(spec, held_out).evaluate(lambda, w);
}

DesignStats evaluate_scheme_on_design(const std::string& scheme_spec, const DesignSpec& spec, bool held_out) {
    SchemeOptions o = spec.options;
    o.incoherent_above_nm = -1;
    const auto scheme = make_scheme(scheme_spec, o);
    return DesignGrid(spec, held_out).evaluate(*scheme);
}

std::string designer_method() {
    return "NLopt: equality-constrained least-squares start (variable projection), L-BFGS p-norm continuation "
           "(p = 2..256) of the linearised dE00, CCSA epigraph minimax polish on the true CIEDE2000, seeded basin hops";
}

std::vector<XYZ> fit_weights(std::span<const double> lambda, const DesignSpec& spec_in) {
    DesignSpec spec = spec_in;
    spec.nodes = static_cast<int>(lambda.size());
    const Data D = make_data(spec, false);
    Problem P(D, spec);
    P.fix_nodes = true;
    P.fixed_lambda.assign(lambda.begin(), lambda.end());
    std::vector<XYZ> w = least_squares_weights(D, lambda, P.active);
    std::vector<double> x(P.dim());
    P.wmap.variables(w, x.data());
    continuation(P, x);
    P.unpack(x.data());
    w = P.w;
    PLATEAU_CHECK(make_white_exact(w, D.white));
    return w;
}

DesignResult design_nodes(const DesignSpec& spec, const DesignProgress& progress) {
    validate(spec);
    const auto t0 = std::chrono::steady_clock::now();
    const auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
    const size_t N = static_cast<size_t>(spec.nodes);
    const Data D = make_data(spec, false);
    if (progress) {
        char buf[256];
        std::snprintf(buf, sizeof buf,
                      "design: %zu nodes, %zu samples (%.4g-%.4g nm step %.3g x %.3g-%.3g deg step %.3g), %d starts, "
                      "objective %s dE00",
                      N, D.samples.size(), spec.thickness_min_nm, spec.thickness_max_nm, design_thickness_step(spec),
                      spec.angle_min_deg, spec.angle_max_deg, spec.angle_step_deg, spec.starts,
                      spec.percentile >= 100 ? "max" : ("p" + format_shortest(spec.percentile)).c_str());
        progress(buf);
    }
    DesignResult best;
    best.design_grid.objective = std::numeric_limits<double>::infinity();
    long evals = 0;
    NodeValues V;
    std::vector<double> eR, eT;
    for (int st = 0; st < spec.starts; ++st) {
        // Starts 1-3: the fixed families' nodes. Later starts hop from the best solution so
        // far: its gap logits plus seeded Gaussian noise (σ cycling through 0.15, 0.3, 0.5), the
        // weights refitted, and the continuation resumed at p = 8 (basin hopping).
        const int kind = st % 3;
        Problem P(D, spec);
        std::string label = start_name(kind);
        std::vector<double> z = P.nodes.logits(st < 3 || best.nodes_nm.empty() ? start_nodes(kind, N) : best.nodes_nm);
        double p_first = 2;
        if (st >= 3 && !best.nodes_nm.empty()) {
            std::uint64_t state = splitmix64(spec.seed ^ splitmix64(static_cast<std::uint64_t>(st)));
            const double sigma = (st - 3) % 3 == 0 ? 0.15 : (st - 3) % 3 == 1 ? 0.3 : 0.5;
            for (auto& v : z) v += sigma * normal01(state);
            char buf[48];
            std::snprintf(buf, sizeof buf, "hop %d (sigma %.2g)", st - 2, sigma);
            label = buf;
            p_first = 8;
        }
        std::vector<double> lambda;
        P.nodes.nodes(z.data(), lambda);
        std::vector<XYZ> w = least_squares_weights(D, lambda, P.active);
        std::vector<double> x(P.dim());
        std::copy(z.begin(), z.end(), x.begin());
        P.wmap.variables(w, x.data() + P.nz());
        char head[96];
        std::snprintf(head, sizeof head, "  start %d/%d %-22s", st + 1, spec.starts, label.c_str());
        const std::string stages = continuation(P, x, p_first);
        P.unpack(x.data());
        lambda = P.lambda;
        w = P.w;
        evals += P.evaluations;
        node_values(D, lambda, false, V);
        true_errors(D, V, w, eR, eT);
        const double before = stats_of(D, eR, eT, spec.percentile).objective;
        double after = before;
        if (spec.polish && spec.percentile >= 100) after = polish(D, spec, lambda, w, evals);
        PLATEAU_CHECK(make_white_exact(w, D.white));
        node_values(D, lambda, false, V);
        true_errors(D, V, w, eR, eT);
        const DesignStats stats = stats_of(D, eR, eT, spec.percentile);
        char line[512];
        std::snprintf(line, sizeof line,
                      "%s p-norm%s | true %.4g, polished %.4g -> %s %.4g dE00 (max R %.4g)  [%.1f s]", head,
                      stages.c_str(), before, after, spec.percentile >= 100 ? "max" : "percentile", stats.objective,
                      stats.max_R, elapsed());
        best.log.push_back(line);
        if (progress) progress(line);
        if (stats.objective < best.design_grid.objective) {
            best.nodes_nm = lambda;
            best.weights = w;
            best.design_grid = stats;
            best.start = label;
        }
        if (spec.target_dE00 > 0 && best.design_grid.objective <= spec.target_dE00) break;
    }
    best.held_out = evaluate_design(best.nodes_nm, best.weights, spec, true);
    best.evaluations = evals;
    best.seconds = elapsed();
    return best;
}

}  // namespace plateau::spectral
