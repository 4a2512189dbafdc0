// The film-stack accumulators of the two scheme families (spectral/film_stack.h).
#include "spectral/film_stack.h"

#include <algorithm>
#include <optional>
#include <vector>

#include "colour/colorimetry.h"
#include "common/error.h"
#include "spectral/film_kernel.h"

namespace plateau::spectral {

using colour::RGB;
using colour::XYZ;

Polarisation parse_polarisation(std::string_view t, std::string_view what) {
    if (t == "averaged") return Polarisation::Averaged;
    if (t == "tracked") return Polarisation::Tracked;
    throw Error(std::string(what) + ": '" + std::string(t) + "': expected 'averaged' or 'tracked'");
}
std::string to_string(Polarisation p) { return p == Polarisation::Averaged ? "averaged" : "tracked"; }

namespace {

/// What both families need of the emitters: each one's white-balanced linear sRGB under the
/// scheme's illuminant and observer (XYZ in scheme units, a perfect white = (1, 1, 1)) — what RGB
/// nodes and per-film schemes see of a light — and the factor from scheme units (Y = 1 for the
/// scheme's illuminant) to emitter units (Y = 1 for D65 of scale 1).
struct EmitterColours {
    std::vector<RGB> rgb;
    double scale = 1;
};

EmitterColours emitter_colours(const SchemeOptions& opt, std::span<const colour::TabulatedSpectrum> emitters) {
    if (emitters.size() > 65535) throw Error("environment has too many emitter classes");
    EmitterColours e;
    const colour::Colorimeter ref_s(opt.observer, opt.illuminant);
    const colour::Colorimeter ref_d65(opt.observer, colour::Illuminant::D65());
    e.scale = ref_s.normalisation() / ref_d65.normalisation();
    const auto& cmf = colour::Cmfs::get(opt.observer);
    const RGB white_rgb = colour::XYZ_to_linear_sRGB(ref_s.white());
    for (const auto& spectrum : emitters) {
        XYZ x(0, 0, 0);
        for (double l = 360; l <= 830; l += 1) x += cmf(l) * spectrum(l);
        e.rgb.push_back(white_balanced_rgb(x / ref_s.normalisation(), white_rgb));
    }
    return e;
}

/// The first film of a ray, held back: one film alone is the scheme's own colour (its film()),
/// so both accumulators compose only once a second film arrives. Not when the polarisation is
/// tracked or the ray may terminate early: those need the film's throughput at once.
struct PendingFirstFilm {
    bool pending = false;
    double thickness_nm = 0, cos_i = 1;

    /// True if this film (the ray's first, `films` = 0) is held back instead of composed.
    bool hold(bool may_defer, int films, double d, double ci) {
        if (!may_defer || films != 0) return false;
        pending = true, thickness_nm = d, cos_i = ci;
        return true;
    }
    /// Composes the held film, if any, before the next one.
    template <class Compose>
    void release(Compose&& compose) {
        if (!pending) return;
        pending = false;
        compose(thickness_nm, cos_i);
    }
    /// The ray's only film as the scheme's own colour, if one is held.
    template <class Scheme>
    std::optional<FilmColour> alone(const Scheme& scheme) {
        if (!pending) return std::nullopt;
        pending = false;
        return scheme.film(thickness_nm, cos_i);
    }
};

// ---- spectral-path schemes ------------------------------------------------------------------

/// Per-scheme tables of a path accumulator, shared by its clones.
template <class Real>
struct PathTables {
    size_t N = 0, emitters = 0;
    bool lit = false;
    KernelSettings kernel;
    std::vector<Real> wx, wy, wz;  ///< the weights in the accumulator's precision
    std::vector<Real> light;       ///< emitter × node: E(λk)/S(λk), or the white-balanced RGB channel
    std::vector<float> s_at_node;  ///< S(λk), to give absolute spectral radiance
    std::vector<XYZ> unfiltered;   ///< what a ray that crosses no film sees of each emitter
    double scale = 1;
};

template <class Real>
std::shared_ptr<const PathTables<Real>> make_path_tables(const SpectralPathScheme& scheme, const StackSettings& st,
                                                         std::span<const colour::TabulatedSpectrum> emitters) {
    auto t = std::make_shared<PathTables<Real>>();
    const auto& opt = scheme.options();
    t->N = scheme.node_count();
    t->kernel = scheme.kernel_settings();
    t->kernel.recurrence = t->kernel.recurrence && st.recurrence;
    const auto& w = scheme.weights();
    for (const XYZ& wk : w) {
        t->wx.push_back(static_cast<Real>(wk.x));
        t->wy.push_back(static_cast<Real>(wk.y));
        t->wz.push_back(static_cast<Real>(wk.z));
    }
    if (emitters.empty()) return t;
    t->lit = true;
    const EmitterColours ec = emitter_colours(opt, emitters);
    t->scale = ec.scale;
    t->emitters = emitters.size();
    const size_t N = t->N, C = t->emitters;
    const auto& lam = scheme.nodes_nm();
    t->light.resize(C * N);
    t->s_at_node.resize(N);
    for (size_t k = 0; k < N; ++k) {
        const double s = opt.illuminant(lam[k]);
        if (!(s > 0))
            throw Error("scheme " + scheme.name() + ": illuminant " + opt.illuminant.name() + " is zero at " +
                        std::to_string(lam[k]) + " nm; light is carried relative to it");
        t->s_at_node[k] = float(s);
        const int ch = scheme.node_channel(k);
        for (size_t c = 0; c < C; ++c)
            t->light[c * N + k] =
                ch >= 0 ? static_cast<Real>(ec.rgb[c][ch]) : static_cast<Real>(emitters[c](lam[k]) / s);
    }
    // The scheme's own integration of each emitter (for a stochastic scheme its expected value),
    // so that a ray that misses every film costs no spectral work and changes nothing.
    t->unfiltered.resize(C);
    for (size_t c = 0; c < C; ++c) {
        XYZ x(0, 0, 0);
        for (size_t k = 0; k < N; ++k) x += w[k] * double(t->light[c * N + k]);
        t->unfiltered[c] = x * t->scale;
    }
    return t;
}

template <class Real>
class PathStack final : public FilmStack {
public:
    PathStack(const SpectralPathScheme& scheme, const StackSettings& settings,
              std::shared_ptr<const PathTables<Real>> tables)
        : m_scheme(scheme), m_st(settings), m_t(std::move(tables)) {}

    std::unique_ptr<FilmStack> clone() const override { return std::make_unique<PathStack>(m_scheme, m_st, m_t); }

    void begin(std::uint64_t stream) override {
        m_stream = stream;
        m_prepared = m_terminated = false;
        m_first = {};
        m_films = 0;
    }

    bool add_film(double thickness_nm, double cos_i, const LightMix& reflected) override {
        PLATEAU_CHECK(m_t->lit);
        if (m_terminated) return false;
        prepare();
        light_at_nodes(reflected);
        const size_t N = m_N;
        Real* __restrict tau = m_tau.data();
        Real* __restrict ts = m_ts.data();
        Real* __restrict tp = m_tp.data();
        Real* __restrict L = m_L.data();
        const Real* __restrict E = m_E.data();
        Real maxtau = 0;
        if (tracked()) {
            const spectral::FilmRTArrays<Real> a = kernel_sp(thickness_nm, cos_i);
            for (size_t k = 0; k < N; ++k) {
                L[k] += Real(0.5) * (ts[k] * a.Rs[k] + tp[k] * a.Rp[k]) * E[k];
                ts[k] *= a.Ts[k];
                tp[k] *= a.Tp[k];
                maxtau = std::max(maxtau, std::max(ts[k], tp[k]));
            }
        } else {
            const auto [R, T] = kernel_mean(thickness_nm, cos_i);
            for (size_t k = 0; k < N; ++k) {
                L[k] += tau[k] * R[k] * E[k];
                tau[k] *= T[k];
                maxtau = std::max(maxtau, tau[k]);
            }
        }
        return keep_going(maxtau);
    }

    void finish(const LightMix& background, XYZ& sum) override {
        PLATEAU_CHECK(m_t->lit);
        prepare();
        light_at_nodes(background);
        const bool tr = tracked();
        double X = 0, Y = 0, Z = 0;
        for (size_t k = 0; k < m_N; ++k) {
            const Real t = tr ? Real(0.5) * (m_ts[k] + m_tp[k]) : m_tau[k];
            m_L[k] += t * m_E[k];
            X += double(m_wx[k]) * m_L[k];
            Y += double(m_wy[k]) * m_L[k];
            Z += double(m_wz[k]) * m_L[k];
        }
        sum.x += m_factor * m_t->scale * X;
        sum.y += m_factor * m_t->scale * Y;
        sum.z += m_factor * m_t->scale * Z;
    }

    void add_unfiltered(const LightMix& light, XYZ& sum) const override {
        PLATEAU_CHECK(m_t->lit);
        for (int j = 0; j < light.count; ++j) sum += m_t->unfiltered[light.emitter[j]] * double(light.weight[j]);
    }

    std::span<const double> spectral_nodes_nm() const override {
        if (!m_t->lit || m_scheme.stochastic()) return {};
        return m_scheme.nodes_nm();
    }
    void add_spectral_radiance(float* out) const override {
        for (size_t k = 0; k < m_N; ++k) out[k] += static_cast<float>(m_L[k] * m_t->s_at_node[k]);
    }

    bool add_film(double thickness_nm, double cos_i) override {
        if (m_terminated) return false;
        if (m_first.hold(!tracked() && m_st.throughput_cutoff == 0, m_films, thickness_nm, cos_i)) {
            m_films = 1;
            return true;
        }
        prepare();
        m_first.release([&](double d, double ci) { compose_white(d, ci); });
        ++m_films;
        return compose_white(thickness_nm, cos_i);
    }

    FilmColour finish() override {
        if (auto alone = m_first.alone(m_scheme)) return *alone;
        prepare();
        FilmColour out;
        const auto& w = m_scheme.weights();
        const bool tr = tracked();
        for (size_t k = 0; k < m_N; ++k) {
            const XYZ wk = w[m_stochastic ? m_idx[k] : k] * m_factor;
            if (tr) {
                out.R += wk * (0.5 * (double(m_L[k]) + double(m_Lp[k])));
                out.T += wk * (0.5 * (double(m_ts[k]) + double(m_tp[k])));
            } else {
                out.R += wk * double(m_L[k]);
                out.T += wk * double(m_tau[k]);
            }
        }
        return out;
    }

private:
    /// The ray's nodes, weights and light tables, τ = 1 and L = 0: done at the first film (or
    /// at finish), so that a single film lit by the white costs nothing here.
    void prepare() {
        if (m_prepared) return;
        m_prepared = true;
        const PathTables<Real>& t = *m_t;
        const std::uint64_t stream = m_stream;
        m_stochastic = m_scheme.stochastic();
        if (m_stochastic) {
            // One draw of nodes per ray, carried through every film.
            m_factor = m_scheme.draw_nodes(stream, m_idx);
            m_scheme.nodes().gather(m_idx, m_sub);
            m_nodes = &m_sub;
            m_N = m_idx.size();
            m_gx.resize(m_N), m_gy.resize(m_N), m_gz.resize(m_N);
            for (size_t k = 0; k < m_N; ++k)
                m_gx[k] = t.wx[m_idx[k]], m_gy[k] = t.wy[m_idx[k]], m_gz[k] = t.wz[m_idx[k]];
            m_wx = m_gx.data(), m_wy = m_gy.data(), m_wz = m_gz.data();
            if (t.lit) {
                m_glight.resize(t.emitters * m_N);
                for (size_t k = 0; k < m_N; ++k)
                    for (size_t c = 0; c < t.emitters; ++c) m_glight[c * m_N + k] = t.light[c * t.N + m_idx[k]];
                m_light = m_glight.data();
            }
        } else {
            m_factor = 1.0;
            m_nodes = &m_scheme.nodes();
            m_N = t.N;
            m_wx = t.wx.data(), m_wy = t.wy.data(), m_wz = t.wz.data();
            m_light = t.light.data();
        }
        for (auto* v : {&m_R, &m_T, &m_Rs, &m_Rp, &m_Ts, &m_Tp, &m_tau, &m_ts, &m_tp, &m_L, &m_Lp, &m_E})
            if (v->size() < m_N) v->resize(m_N);
        for (size_t k = 0; k < m_N; ++k) m_tau[k] = m_ts[k] = m_tp[k] = Real(1), m_L[k] = m_Lp[k] = Real(0);
    }

    bool tracked() const { return m_st.polarisation == Polarisation::Tracked; }

    /// E[k] = Σ_j weight_j · light[emitter_j][k].
    void light_at_nodes(const LightMix& e) {
        const size_t N = m_N;
        Real* __restrict E = m_E.data();
        const Real w0 = e.weight[0];
        const Real* t0 = m_light + e.emitter[0] * N;
        if (e.count == 1) {
            for (size_t k = 0; k < N; ++k) E[k] = w0 * t0[k];
            return;
        }
        for (size_t k = 0; k < N; ++k) E[k] = 0;
        for (int j = 0; j < e.count; ++j) {
            const Real w = e.weight[j];
            const Real* t = m_light + e.emitter[j] * N;
            for (size_t k = 0; k < N; ++k) E[k] += w * t[k];
        }
    }

    spectral::FilmRTArrays<Real> kernel_sp(double d, double cos_i) {
        spectral::FilmRTArrays<Real> a{m_Rs.data(), m_Rp.data(), m_Ts.data(), m_Tp.data()};
        film_kernel_sp<Real>(*m_nodes, d, static_cast<Real>(cos_i), a, m_t->kernel);
        return a;
    }

    /// The unpolarised R and T of a film: from the kernel directly (single_polarisation), or as
    /// the mean of its s and p — the same numbers, since the kernel forms that mean the same way.
    std::pair<const Real*, const Real*> kernel_mean(double d, double cos_i) {
        if (m_st.single_polarisation) {
            film_kernel<Real>(*m_nodes, d, static_cast<Real>(cos_i), m_R.data(), m_T.data(), m_t->kernel);
        } else {
            const auto a = kernel_sp(d, cos_i);
            for (size_t k = 0; k < m_N; ++k) {
                m_R[k] = Real(0.5) * (a.Rs[k] + a.Rp[k]);
                m_T[k] = Real(0.5) * (a.Ts[k] + a.Tp[k]);
            }
        }
        return {m_R.data(), m_T.data()};
    }

    bool compose_white(double d, double cos_i) {
        const size_t N = m_N;
        Real* __restrict tau = m_tau.data();
        Real* __restrict ts = m_ts.data();
        Real* __restrict tp = m_tp.data();
        Real* __restrict Ls = m_L.data();
        Real* __restrict Lp = m_Lp.data();
        Real maxtau = 0;
        if (tracked()) {
            const spectral::FilmRTArrays<Real> a = kernel_sp(d, cos_i);
            for (size_t k = 0; k < N; ++k) {
                Ls[k] += ts[k] * a.Rs[k];
                Lp[k] += tp[k] * a.Rp[k];
                ts[k] *= a.Ts[k];
                tp[k] *= a.Tp[k];
                maxtau = std::max(maxtau, std::max(ts[k], tp[k]));
            }
        } else {
            const auto [R, T] = kernel_mean(d, cos_i);
            for (size_t k = 0; k < N; ++k) {
                Ls[k] += tau[k] * R[k];
                tau[k] *= T[k];
                maxtau = std::max(maxtau, tau[k]);
            }
        }
        return keep_going(maxtau);
    }

    bool keep_going(Real maxtau) {
        if (!(maxtau < m_st.throughput_cutoff)) return true;
        for (size_t k = 0; k < m_N; ++k) m_tau[k] = m_ts[k] = m_tp[k] = 0;
        m_terminated = true;
        return false;
    }

    const SpectralPathScheme& m_scheme;
    StackSettings m_st;
    std::shared_ptr<const PathTables<Real>> m_t;
    // The ray: its nodes (all, or a stochastic draw), their weights and light tables.
    std::uint64_t m_stream = 0;
    bool m_prepared = false, m_stochastic = false, m_terminated = false;
    PendingFirstFilm m_first;
    int m_films = 0;
    double m_factor = 1;
    size_t m_N = 0;
    const FilmNodes* m_nodes = nullptr;
    const Real *m_wx = nullptr, *m_wy = nullptr, *m_wz = nullptr, *m_light = nullptr;
    std::vector<std::uint32_t> m_idx;
    FilmNodes m_sub;
    std::vector<Real> m_gx, m_gy, m_gz, m_glight;
    // Per node: a film's R and T, the throughputs (τ, or τs and τp) and the radiance (L, or Ls and
    // Lp lit by the white with polarisation tracked), the light a film reflects.
    std::vector<Real> m_R, m_T, m_Rs, m_Rp, m_Ts, m_Tp, m_tau, m_ts, m_tp, m_L, m_Lp, m_E;
};

// ---- per-film schemes -----------------------------------------------------------------------

struct RgbTables {
    bool lit = false;
    std::vector<RGB> emitter_rgb;  ///< white-balanced linear sRGB of each emitter
    std::vector<XYZ> unfiltered;   ///< what a ray that crosses no film sees of each emitter
    double scale = 1;
};

class PerFilmStack final : public FilmStack {
public:
    PerFilmStack(const PerFilmScheme& scheme, const StackSettings& settings, std::shared_ptr<const RgbTables> tables)
        : m_scheme(scheme), m_st(settings), m_t(std::move(tables)) {}

    std::unique_ptr<FilmStack> clone() const override { return std::make_unique<PerFilmStack>(m_scheme, m_st, m_t); }

    void begin(std::uint64_t) override {
        m_tau = m_ts = m_tp = RGB(1, 1, 1);
        m_L = m_Lp = RGB(0, 0, 0);
        m_terminated = false;
        m_first = {};
        m_films = 0;
    }

    bool add_film(double thickness_nm, double cos_i, const LightMix& reflected) override {
        PLATEAU_CHECK(m_t->lit);
        if (m_terminated) return false;
        const RGB E = light_rgb(reflected);
        double maxtau = 0;
        if (tracked()) {
            const FilmRGBSP f = m_scheme.film_rgb_sp(thickness_nm, cos_i);
            for (int c = 0; c < 3; ++c) {
                m_L[c] += 0.5 * (m_ts[c] * f.s.R[c] + m_tp[c] * f.p.R[c]) * E[c];
                m_ts[c] *= f.s.T[c];
                m_tp[c] *= f.p.T[c];
                maxtau = std::max({maxtau, m_ts[c], m_tp[c]});
            }
        } else {
            const FilmRGB f = m_scheme.film_rgb(thickness_nm, cos_i);
            for (int c = 0; c < 3; ++c) {
                m_L[c] += m_tau[c] * f.R[c] * E[c];
                m_tau[c] *= f.T[c];
                maxtau = std::max(maxtau, m_tau[c]);
            }
        }
        return keep_going(maxtau);
    }

    void finish(const LightMix& background, XYZ& sum) override {
        PLATEAU_CHECK(m_t->lit);
        const RGB E = light_rgb(background);
        const bool tr = tracked();
        for (int c = 0; c < 3; ++c) m_L[c] += (tr ? 0.5 * (m_ts[c] + m_tp[c]) : m_tau[c]) * E[c];
        const XYZ xyz = m_scheme.from_rgb(m_L) * m_t->scale;
        sum.x += xyz.x, sum.y += xyz.y, sum.z += xyz.z;
    }

    void add_unfiltered(const LightMix& light, XYZ& sum) const override {
        PLATEAU_CHECK(m_t->lit);
        for (int j = 0; j < light.count; ++j) sum += m_t->unfiltered[light.emitter[j]] * double(light.weight[j]);
    }

    bool add_film(double thickness_nm, double cos_i) override {
        if (m_terminated) return false;
        // One film alone is the scheme's own colour, without a round trip through RGB.
        if (m_first.hold(!tracked() && m_st.throughput_cutoff == 0, m_films, thickness_nm, cos_i)) {
            m_films = 1;
            return true;
        }
        m_first.release([&](double d, double ci) { compose_white(d, ci); });
        ++m_films;
        return compose_white(thickness_nm, cos_i);
    }

    FilmColour finish() override {
        if (auto alone = m_first.alone(m_scheme)) return *alone;
        if (tracked()) return {m_scheme.from_rgb((m_L + m_Lp) * 0.5), m_scheme.from_rgb((m_ts + m_tp) * 0.5)};
        return {m_scheme.from_rgb(m_L), m_scheme.from_rgb(m_tau)};
    }

private:
    bool tracked() const { return m_st.polarisation == Polarisation::Tracked; }

    RGB light_rgb(const LightMix& e) const {
        RGB c(0, 0, 0);
        for (int j = 0; j < e.count; ++j) c += m_t->emitter_rgb[e.emitter[j]] * double(e.weight[j]);
        return c;
    }

    bool compose_white(double d, double cos_i) {
        double maxtau = 0;
        if (tracked()) {
            const FilmRGBSP f = m_scheme.film_rgb_sp(d, cos_i);
            for (int c = 0; c < 3; ++c) {
                m_L[c] += m_ts[c] * f.s.R[c];
                m_Lp[c] += m_tp[c] * f.p.R[c];
                m_ts[c] *= f.s.T[c];
                m_tp[c] *= f.p.T[c];
                maxtau = std::max({maxtau, m_ts[c], m_tp[c]});
            }
        } else {
            const FilmRGB f = m_scheme.film_rgb(d, cos_i);
            for (int c = 0; c < 3; ++c) {
                m_L[c] += m_tau[c] * f.R[c];
                m_tau[c] *= f.T[c];
                maxtau = std::max(maxtau, m_tau[c]);
            }
        }
        return keep_going(maxtau);
    }

    bool keep_going(double maxtau) {
        if (!(maxtau < m_st.throughput_cutoff)) return true;
        m_tau = m_ts = m_tp = RGB(0, 0, 0);
        m_terminated = true;
        return false;
    }

    const PerFilmScheme& m_scheme;
    StackSettings m_st;
    std::shared_ptr<const RgbTables> m_t;
    RGB m_tau, m_ts, m_tp, m_L, m_Lp;
    bool m_terminated = false;
    PendingFirstFilm m_first;
    int m_films = 0;
};

}  // namespace

std::unique_ptr<FilmStack> SpectralPathScheme::film_stack(const StackSettings& settings,
                                                          std::span<const colour::TabulatedSpectrum> emitters) const {
    if (settings.precision == Precision::Float)
        return std::make_unique<PathStack<float>>(*this, settings, make_path_tables<float>(*this, settings, emitters));
    return std::make_unique<PathStack<double>>(*this, settings, make_path_tables<double>(*this, settings, emitters));
}

std::unique_ptr<FilmStack> PerFilmScheme::film_stack(const StackSettings& settings,
                                                     std::span<const colour::TabulatedSpectrum> emitters) const {
    auto t = std::make_shared<RgbTables>();
    if (!emitters.empty()) {
        t->lit = true;
        const EmitterColours ec = emitter_colours(m_options, emitters);
        t->emitter_rgb = ec.rgb;
        t->scale = ec.scale;
        for (const RGB& c : ec.rgb) t->unfiltered.push_back(from_rgb(c) * t->scale);
    }
    return std::make_unique<PerFilmStack>(*this, settings, std::move(t));
}

}  // namespace plateau::spectral
