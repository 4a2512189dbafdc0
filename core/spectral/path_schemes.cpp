// Spectral-path schemes: full, uniformN, wavenumberN, gaussN, rgb1, rgb2, rgbK, heroN[:SPP].
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>

#include "common/error.h"
#include "common/parse.h"
#include "common/random.h"
#include "optics/thin_film.h"
#include "spectral/designed.h"
#include "spectral/hero.h"
#include "spectral/scheme.h"
#include "spectral/scheme_factory.h"

namespace plateau::spectral {

using colour::XYZ;

SpectralPathScheme::SpectralPathScheme(SchemeOptions options, std::vector<double> lambda_nm, std::vector<XYZ> weights)
    : Scheme(std::move(options)), m_weights(std::move(weights)) {
    PLATEAU_CHECK(lambda_nm.size() == m_weights.size());
    m_nodes = FilmNodes::make(lambda_nm, m_options.ior);
    for (const auto& w : m_weights) {
        m_wx.push_back(w.x);
        m_wy.push_back(w.y);
        m_wz.push_back(w.z);
        m_wxf.push_back(static_cast<float>(w.x));
        m_wyf.push_back(static_cast<float>(w.y));
        m_wzf.push_back(static_cast<float>(w.z));
    }
}

double SpectralPathScheme::draw_nodes(std::uint64_t, std::vector<std::uint32_t>& indices) const {
    indices.resize(m_nodes.size());
    for (size_t k = 0; k < indices.size(); ++k) indices[k] = static_cast<std::uint32_t>(k);
    return 1.0;
}

namespace {
struct PathScratch {
    std::vector<double> a, b, c, d;
    std::vector<std::uint32_t> idx;
    FilmNodes sub;
    void size(size_t n) {
        if (a.size() < n) {
            a.resize(n);
            b.resize(n);
            c.resize(n);
            d.resize(n);
        }
    }
};
/// Σ_k w_k r_k and Σ_k w_k t_k for the three weight rows, with 16 independent partial sums
/// per row (in-order sums are a serial dependency chain the compiler may not reorder).
template <class Real>
FilmColour weighted_sums(size_t N, const Real* r, const Real* t, const Real* wx, const Real* wy, const Real* wz) {
    constexpr size_t L = 16;
    Real a[6][L] = {};
    size_t k = 0;
    for (; k + L <= N; k += L)
        for (size_t j = 0; j < L; ++j) {
            a[0][j] += wx[k + j] * r[k + j];
            a[1][j] += wy[k + j] * r[k + j];
            a[2][j] += wz[k + j] * r[k + j];
            a[3][j] += wx[k + j] * t[k + j];
            a[4][j] += wy[k + j] * t[k + j];
            a[5][j] += wz[k + j] * t[k + j];
        }
    double s[6] = {0, 0, 0, 0, 0, 0};
    for (; k < N; ++k) {
        s[0] += wx[k] * r[k];
        s[1] += wy[k] * r[k];
        s[2] += wz[k] * r[k];
        s[3] += wx[k] * t[k];
        s[4] += wy[k] * t[k];
        s[5] += wz[k] * t[k];
    }
    for (int i = 0; i < 6; ++i)
        for (size_t j = 0; j < L; ++j) s[i] += a[i][j];
    return {XYZ(s[0], s[1], s[2]), XYZ(s[3], s[4], s[5])};
}

PathScratch& scratch() {
    thread_local PathScratch s;
    return s;
}
}  // namespace

FilmColour SpectralPathScheme::film(double d, double cos_i) const {
    FilmColour out;
    auto& S = scratch();
    if (stochastic()) {
        const double f = draw_nodes(stream_for(d, cos_i), S.idx);
        m_nodes.gather(S.idx, S.sub);
        S.size(S.idx.size());
        film_kernel<double>(S.sub, d, cos_i, S.a.data(), S.b.data(), kernel_settings());
        for (size_t k = 0; k < S.idx.size(); ++k) {
            out.R += m_weights[S.idx[k]] * (f * S.a[k]);
            out.T += m_weights[S.idx[k]] * (f * S.b[k]);
        }
        return out;
    }
    const size_t N = m_nodes.size();
    S.size(N);
    film_kernel<double>(m_nodes, d, cos_i, S.a.data(), S.b.data(), kernel_settings());
    return weighted_sums(N, S.a.data(), S.b.data(), m_wx.data(), m_wy.data(), m_wz.data());
}

FilmColour SpectralPathScheme::film_float(double d, double cos_i) const {
    if (stochastic()) return film(d, cos_i);
    thread_local std::vector<float> rf, tf;
    const size_t N = m_nodes.size();
    if (rf.size() < N) {
        rf.resize(N);
        tf.resize(N);
    }
    film_kernel<float>(m_nodes, d, static_cast<float>(cos_i), rf.data(), tf.data(), kernel_settings());
    return weighted_sums(N, rf.data(), tf.data(), m_wxf.data(), m_wyf.data(), m_wzf.data());
}

FilmColourSP SpectralPathScheme::film_sp(double d, double cos_i) const {
    FilmColourSP out;
    auto& S = scratch();
    double f = 1.0;
    const FilmNodes* nodes = &m_nodes;
    if (stochastic()) {
        f = draw_nodes(stream_for(d, cos_i), S.idx);
        m_nodes.gather(S.idx, S.sub);
        nodes = &S.sub;
    } else {
        draw_nodes(0, S.idx);
    }
    const size_t N = nodes->size();
    S.size(N);
    film_kernel_sp<double>(*nodes, d, cos_i, {S.a.data(), S.b.data(), S.c.data(), S.d.data()}, kernel_settings());
    for (size_t k = 0; k < N; ++k) {
        const XYZ w = m_weights[S.idx[k]] * f;
        out.s.R += w * S.a[k];
        out.p.R += w * S.b[k];
        out.s.T += w * S.c[k];
        out.p.T += w * S.d[k];
    }
    return out;
}

std::uint64_t stream_for(double d, double cos_i) {
    std::uint64_t a, b;
    std::memcpy(&a, &d, sizeof a);
    std::memcpy(&b, &cos_i, sizeof b);
    return a * 0x9E3779B97F4A7C15ull ^ (b + 0x632BE59BD9B4E019ull + (a << 6) + (a >> 2));
}

// ---- heroN -------------------------------------------------------------------------------

namespace {
std::vector<double> full_nodes() {
    std::vector<double> l;
    for (int i = 380; i <= 780; ++i) l.push_back(i);
    return l;
}
}  // namespace

HeroScheme::HeroScheme(SchemeOptions o, unsigned n_hero, unsigned spp)
    : SpectralPathScheme(o, full_nodes(), colour::Colorimeter(o.observer, o.illuminant).weights()),
      m_n(n_hero),
      m_spp(spp) {
    PLATEAU_CHECK(n_hero >= 1 && n_hero <= node_count() && spp >= 1);
    const double T = static_cast<double>(node_count());
    for (unsigned j = 0; j < m_n; ++j) m_offsets.push_back(static_cast<std::uint32_t>(std::lround(T * j / m_n)));
}

std::string HeroScheme::name() const {
    char buf[48];
    if (m_spp == 1)
        std::snprintf(buf, sizeof buf, "hero%u", m_n);
    else
        std::snprintf(buf, sizeof buf, "hero%u:%u", m_n, m_spp);
    return buf;
}

double HeroScheme::hero_uniform(std::uint64_t seed, std::uint64_t stream, std::uint64_t k) {
    return uniform01(splitmix64(splitmix64(splitmix64(seed) ^ stream) ^ k));
}

void HeroScheme::hero_indices(double u, std::uint32_t* out) const {
    const std::uint32_t T = static_cast<std::uint32_t>(node_count());
    std::uint32_t h = static_cast<std::uint32_t>(u * T);
    if (h >= T) h = T - 1;
    for (unsigned j = 0; j < m_n; ++j) {
        const std::uint32_t i = h + m_offsets[j];
        out[j] = i >= T ? i - T : i;
    }
}

double HeroScheme::draw_nodes(std::uint64_t stream, std::vector<std::uint32_t>& indices) const {
    indices.resize(static_cast<size_t>(m_n) * m_spp);
    for (unsigned s = 0; s < m_spp; ++s) {
        const double xi = hero_uniform(m_options.seed, stream, s);
        hero_indices((s + xi) / m_spp, indices.data() + static_cast<size_t>(s) * m_n);
    }
    return hero_weight_factor() / m_spp;
}

namespace {

/// Nodes sampled from the tabulated illuminant × CMF: w_k ∝ S(λ_k) x̄ȳz̄(λ_k) Δλ_k.
class SampledScheme final : public SpectralPathScheme {
public:
    SampledScheme(std::string name, SchemeOptions o, std::vector<double> lambda, std::vector<double> dl)
        : SpectralPathScheme(o, lambda, weights_for(o, lambda, dl)), m_name(std::move(name)) {}
    std::string name() const override { return m_name; }

private:
    // Each of the X, Y, Z weight rows is normalised to the reference white (1 nm, 380–780 nm),
    // so a constant spectrum maps exactly to the white: greys stay grey under every scheme,
    // and the error a scheme shows is its sampling error, not a white-point shift.
    static std::vector<XYZ> weights_for(const SchemeOptions& o, const std::vector<double>& lambda,
                                        const std::vector<double>& dl) {
        const auto& cmfs = colour::Cmfs::get(o.observer);
        std::vector<XYZ> w(lambda.size());
        XYZ sum(0, 0, 0);
        for (size_t i = 0; i < lambda.size(); ++i) {
            w[i] = cmfs(lambda[i]) * (o.illuminant(lambda[i]) * dl[i]);
            sum += w[i];
        }
        const XYZ white = colour::Colorimeter(o.observer, o.illuminant).white();
        const XYZ scale(white.x / sum.x, white.y / sum.y, white.z / sum.z);
        for (auto& v : w) v = XYZ(v.x * scale.x, v.y * scale.y, v.z * scale.z);
        return w;
    }
    std::string m_name;
};

/// K nodes per sRGB channel; a channel's value is the mean of its nodes' reflectances, and
/// RGB → XYZ through the IEC 61966-2-1 matrix, scaled by the illuminant's white in linear sRGB
/// so that a perfect reflector gives exactly the reference white.
class RgbScheme final : public SpectralPathScheme {
public:
    RgbScheme(std::string name, SchemeOptions o, std::vector<double> lambda, size_t per_channel)
        : SpectralPathScheme(o, lambda, weights_for(o, per_channel)),
          m_name(std::move(name)),
          m_per_channel(per_channel) {}
    std::string name() const override { return m_name; }
    int node_channel(size_t node) const override { return static_cast<int>(node / m_per_channel); }

private:
    static std::vector<XYZ> weights_for(const SchemeOptions& o, size_t per_channel) {
        const colour::Colorimeter ref(o.observer, o.illuminant);
        const colour::RGB white = colour::XYZ_to_linear_sRGB(ref.white());
        std::vector<XYZ> w;
        for (int c = 0; c < 3; ++c) {
            colour::RGB e(0, 0, 0);
            e[c] = white[c] / static_cast<double>(per_channel);
            const XYZ col = colour::linear_sRGB_to_XYZ(e);
            for (size_t i = 0; i < per_channel; ++i) w.push_back(col);
        }
        return w;
    }
    std::string m_name;
    size_t m_per_channel;
};

std::string join_nm(const std::vector<double>& v) {
    std::string s;
    for (size_t i = 0; i < v.size(); ++i) {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%s%g", i ? "," : "", v[i]);
        s += buf;
    }
    return s;
}

[[noreturn]] void bad(std::string_view what, std::string_view spec, const std::string& why) {
    throw Error(std::string(what) + ": '" + std::string(spec) + "': " + why);
}

std::vector<double> parse_wavelengths(std::string_view spec, std::string_view args, std::string_view what,
                                      size_t expected) {
    std::vector<double> v;
    try {
        v = parse_double_list(args, what);
    } catch (const Error&) {
        bad(what, spec, "wavelengths must be a comma-separated list of numbers (nm)");
    }
    if (v.size() != expected)
        bad(what, spec, "expected " + std::to_string(expected) + " wavelengths, got " + std::to_string(v.size()));
    for (double l : v)
        if (!(l >= 200 && l <= 2500))
            bad(what, spec, "wavelength " + format_shortest(l) + " nm is outside [200, 2500] nm");
    return v;
}

/// Gauss–Legendre nodes and weights on [a, b] (Newton iteration on P_n; Reference:
/// Abramowitz & Stegun, Handbook of Mathematical Functions, §25.4.29), ascending.
void gauss_legendre(size_t n, double a, double b, std::vector<double>& x, std::vector<double>& w) {
    x.assign(n, 0);
    w.assign(n, 0);
    for (size_t i = 0; i < (n + 1) / 2; ++i) {
        double z = std::cos(std::numbers::pi * (static_cast<double>(i) + 0.75) / (static_cast<double>(n) + 0.5));
        double dp = 1;
        for (int it = 0; it < 100; ++it) {
            double p0 = 1, p1 = z;
            for (size_t k = 2; k <= n; ++k) {
                const double p2 = ((2.0 * k - 1) * z * p1 - (k - 1.0) * p0) / static_cast<double>(k);
                p0 = p1;
                p1 = p2;
            }
            if (n == 1) p0 = 1;
            dp = static_cast<double>(n) * (z * p1 - p0) / (z * z - 1);
            const double dz = p1 / dp;
            z -= dz;
            if (std::abs(dz) < 1e-16) break;
        }
        if (n == 1) {
            z = 0;
            dp = 1;
        }
        const double wi = 2.0 / ((1 - z * z) * dp * dp);
        const double half = 0.5 * (b - a), mid = 0.5 * (a + b);
        x[i] = mid - half * z;
        x[n - 1 - i] = mid + half * z;
        w[i] = w[n - 1 - i] = wi * half;
    }
}

/// The paper's bands: 80 nm wide, centred on 630, 530, 450 nm; K nodes per band at the
/// centres of K equal sub-bands (K = 2 gives the paper's 650/610, 550/510, 470/430 nm).
std::vector<double> rgb_band_nodes(size_t k) {
    std::vector<double> v;
    for (double centre : {630.0, 530.0, 450.0})
        for (size_t i = 0; i < k; ++i)
            v.push_back(centre + 40.0 - 80.0 * (static_cast<double>(i) + 0.5) / static_cast<double>(k));
    return v;
}

}  // namespace

std::unique_ptr<Scheme> make_scheme(std::string_view spec, const SchemeOptions& o, std::string_view what) {
    if (spec == "full") {
        std::vector<double> l, dl;
        for (int i = 380; i <= 780; ++i) {
            l.push_back(i);
            dl.push_back(1.0);
        }
        return std::make_unique<SampledScheme>("full", o, l, dl);
    }
    if (spec.starts_with("uniform")) {
        const long n = parse_int(spec.substr(7), std::string(what) + " (uniformN)", 2, 4001);
        std::vector<double> l, dl;
        const double step = 400.0 / static_cast<double>(n - 1);
        for (long i = 0; i < n; ++i) {
            l.push_back(380.0 + step * static_cast<double>(i));
            dl.push_back(step);
        }
        return std::make_unique<SampledScheme>("uniform" + std::to_string(n), o, l, dl);
    }
    if (spec == "rgb1" || spec.starts_with("rgb1:")) {
        auto l = spec == "rgb1" ? rgb_band_nodes(1) : parse_wavelengths(spec, spec.substr(5), what, 3);
        return std::make_unique<RgbScheme>(spec == "rgb1" ? "rgb1" : "rgb1:" + join_nm(l), o, l, 1);
    }
    if (spec == "rgb2" || spec.starts_with("rgb2:")) {
        auto l = spec == "rgb2" ? rgb_band_nodes(2) : parse_wavelengths(spec, spec.substr(5), what, 6);
        return std::make_unique<RgbScheme>(spec == "rgb2" ? "rgb2" : "rgb2:" + join_nm(l), o, l, 2);
    }
    if (spec.starts_with("rgbK:")) {
        const long k = parse_int(spec.substr(5), std::string(what) + " (rgbK:K)", 1, 64);
        return std::make_unique<RgbScheme>("rgbK:" + std::to_string(k), o, rgb_band_nodes(static_cast<size_t>(k)),
                                           static_cast<size_t>(k));
    }
    if (spec.starts_with("wavenumber")) {
        const long n = parse_int(spec.substr(10), std::string(what) + " (wavenumberN)", 2, 4001);
        // σ_k = σ₀ + kΔσ from 1/780 to 1/380 nm⁻¹; trapezoid weights in σ, dλ = dσ/σ².
        const double s0 = 1.0 / 780.0, s1 = 1.0 / 380.0, ds = (s1 - s0) / static_cast<double>(n - 1);
        std::vector<double> l, dl;
        for (long i = n - 1; i >= 0; --i) {  // ascending wavelength
            const double sg = s0 + ds * static_cast<double>(i);
            l.push_back(1.0 / sg);
            dl.push_back((i == 0 || i == n - 1 ? 0.5 : 1.0) * ds / (sg * sg));
        }
        return std::make_unique<SampledScheme>("wavenumber" + std::to_string(n), o, l, dl);
    }
    if (spec.starts_with("gauss")) {
        const long n = parse_int(spec.substr(5), std::string(what) + " (gaussN)", 1, 1024);
        std::vector<double> l, dl;
        gauss_legendre(static_cast<size_t>(n), 380.0, 780.0, l, dl);
        return std::make_unique<SampledScheme>("gauss" + std::to_string(n), o, l, dl);
    }
    if (spec.starts_with("hero")) {
        const auto colon = spec.find(':');
        const long n = parse_int(spec.substr(4, colon == std::string_view::npos ? std::string_view::npos : colon - 4),
                                 std::string(what) + " (heroN)", 1, 401);
        long spp = 1;
        if (colon != std::string_view::npos)
            spp = parse_int(spec.substr(colon + 1), std::string(what) + " (heroN:SPP)", 1, 65536);
        return std::make_unique<HeroScheme>(o, static_cast<unsigned>(n), static_cast<unsigned>(spp));
    }
    if (spec.starts_with("designed:")) return make_designed_scheme(spec, o, what);
    if (auto s = make_per_film_scheme(spec, o, what)) return s;
    bad(what, spec, "unknown scheme (run 'plateau schemes' for the list)");
}

std::vector<std::string> split_scheme_list(std::string_view text, std::string_view what) {
    // "full,rgb2:650,610,550,510,470,430,uniform41": a numeric item continues the parameter
    // list of the previous scheme when that scheme has parameters (contains ':').
    std::vector<std::string> out;
    for (auto& item : split_list(text, what)) {
        const bool numeric = !item.empty() && (std::isdigit(static_cast<unsigned char>(item[0])) || item[0] == '.');
        if (numeric && !out.empty() && out.back().find(':') != std::string::npos)
            out.back() += "," + item;
        else
            out.push_back(item);
    }
    return out;
}

std::vector<SchemeDescription> describe_schemes() {
    return {
        {"full", "", "1 nm node sum over 380-780 nm (401 nodes): the reference"},
        {"uniformN", "N = 2..4001", "N nodes evenly spaced in wavelength over 380-780 nm (uniform41 = 10 nm)"},
        {"rgb1[:lR,lG,lB]", "3 wavelengths in nm", "one wavelength per sRGB channel (default 630,530,450)"},
        {"rgb2[:l1,..,l6]", "6 wavelengths in nm",
         "the 1990 paper: two per channel, channel = mean (default 650,610,550,510,470,430)"},
        {"rgbK:K", "K = 1..64", "K wavelengths per channel across the paper's 80 nm bands"},
        {"wavenumberN", "N = 2..4001",
         "N nodes evenly spaced in wavenumber 1/780..1/380 nm^-1 (trapezoid; cosine recurrence)"},
        {"gaussN", "N = 1..1024", "N Gauss-Legendre nodes and weights over 380-780 nm"},
        {"heroN[:SPP]", "N = 1..401 per draw, SPP = 1..65536 draws",
         "stochastic hero wavelengths (Wilkie et al. 2014) over full's nodes, seeded (--seed); unbiased for full"},
        {"designed:NAME|FILE.json", "a shipped set (data/designed) or a file",
         "nodes and XYZ weights optimised for thin films by 'plateau design nodes' (see docs/schemes.md)"},
        {"incoherent", "", "per film: the phase-averaged (incoherent) limit, integrated at 1 nm"},
        {"fourier", "", "per film: Belcour & Barla 2017 Airy series with Gaussian fits of the weighted CMFs"},
        {"fourier-table", "", "per film: the same series with exact tabulated transforms of the weighted CMFs"},
        {"lut[:DU,NCOS,UMAX]", "DU nm step of optical path (4), NCOS cos nodes (65), UMAX nm (24000)",
         "per film: exact 1 nm integrals tabulated over optical path and sqrt(cos theta), bicubic"},
        {"adaptive:TOL", "TOL = dE00 bound, 0.01..50",
         "per evaluation the cheapest node set keeping dE00 <= TOL against full (calibrated, then verified)"},
    };
}

}  // namespace plateau::spectral
