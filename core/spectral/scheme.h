// Plateau — spectral sampling schemes: how a film's spectral reflectance becomes a colour.
//
// Two families behind one interface (docs/design.md §3):
//   * Spectral-path schemes: wavelength nodes λ_k with XYZ weights w_k (3 × N). Every film's R
//     and T are evaluated at each node; a ray carries N throughputs, so nested films compose
//     exactly per wavelength; XYZ = Σ_k w_k L_k.
//   * Per-film integrated schemes: each film's R and T are integrated to XYZ first and
//     composited in RGB (white-balanced linear sRGB, a perfect reflector = (1, 1, 1)).
//
// Conventions: XYZ on the [0, 1] scale of the scheme's illuminant (a perfect reflector has the
// reference white, Y = 1); thickness in nm; angles as cos θi in air.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "colour/colorimetry.h"
#include "optics/ior.h"
#include "spectral/film_kernel.h"

namespace plateau::spectral {

/// Settings shared by every scheme.
struct SchemeOptions {
    colour::Observer observer = colour::Observer::CIE1931_2deg;
    colour::Illuminant illuminant = colour::Illuminant::D65();
    optics::IorModel ior = optics::IorModel::constant(1.33);
    /// Films at least this thick use the incoherent (phase-averaged) limit; < 0 = off.
    double incoherent_above_nm = -1;
    /// Seed of stochastic schemes.
    unsigned long long seed = 1;
};

enum class Family { SpectralPath, PerFilm };

class FilmStack;       // spectral/film_stack.h
struct StackSettings;  // spectral/film_stack.h

/// Reflected and transmitted colour of one film, unpolarised light.
struct FilmColour {
    colour::XYZ R{0, 0, 0};
    colour::XYZ T{0, 0, 0};
};

/// Reflected and transmitted colour for s- and p-polarised light separately (the unpolarised
/// colour is their mean).
struct FilmColourSP {
    FilmColour s, p;
    FilmColour mean() const { return {(s.R + p.R) * 0.5, (s.T + p.T) * 0.5}; }
};

class Scheme {
public:
    virtual ~Scheme() = default;
    /// Canonical spec, parseable by make_scheme (e.g. "rgb2:650,610,550,510,470,430").
    virtual std::string name() const = 0;
    virtual Family family() const = 0;
    /// Wavelength nodes evaluated per film (0 for schemes that do not sample wavelengths).
    virtual size_t node_count() const = 0;
    /// Colour of a single film of thickness d seen at cos θi, under the options' illuminant.
    virtual FilmColour film(double thickness_nm, double cos_i) const = 0;
    /// The same for s and p separately (for polarisation tracked through a stack of films).
    virtual FilmColourSP film_sp(double thickness_nm, double cos_i) const = 0;
    /// The accumulator that composes a stack of films with this scheme (spectral/film_stack.h),
    /// lit by `emitters` (spectral radiance; a D65 emitter of scale 1 has Y = 1) or, without
    /// them, by the scheme's white. One per thread (FilmStack::clone).
    virtual std::unique_ptr<FilmStack> film_stack(const StackSettings& settings,
                                                  std::span<const colour::TabulatedSpectrum> emitters = {}) const = 0;
    /// Wavelength nodes evaluated per film (node_count() unless stochastic; 0 for per-film schemes).
    virtual size_t nodes_per_evaluation() const { return node_count(); }
    /// The nodes film(d, cos θi) evaluates: nodes_per_evaluation(), except for schemes that choose
    /// their nodes per evaluation (adaptive:TOL).
    virtual double nodes_for(double thickness_nm, double cos_i) const {
        (void)thickness_nm, (void)cos_i;
        return static_cast<double>(nodes_per_evaluation());
    }
    /// The ΔE00 bound against `full` a scheme promises per film, if it promises one (adaptive:TOL).
    virtual std::optional<double> dE00_bound() const { return std::nullopt; }
    const SchemeOptions& options() const { return m_options; }
    /// Kernel settings derived from the options (incoherent threshold).
    KernelSettings kernel_settings() const { return {m_options.incoherent_above_nm, true}; }

protected:
    explicit Scheme(SchemeOptions options) : m_options(std::move(options)) {}
    SchemeOptions m_options;
};

/// A spectral-path scheme: nodes and XYZ weights. The weights already contain the
/// illuminant: XYZ(reflected) = Σ_k weights[k] · R(λ_k). A renderer evaluates every film hit
/// with film_kernel()/film_kernel_sp() on nodes() and carries one throughput per node.
///
/// Deterministic schemes evaluate all nodes every time. Stochastic ones (heroN) evaluate, per
/// evaluation, a subset of their node table drawn from a random number: draw_nodes() returns
/// the indices and the factor that multiplies their weights (an unbiased estimator of the sum
/// over the whole table).
class SpectralPathScheme : public Scheme {
public:
    Family family() const final { return Family::SpectralPath; }
    size_t node_count() const override { return m_nodes.size(); }
    FilmColour film(double thickness_nm, double cos_i) const override;
    FilmColourSP film_sp(double thickness_nm, double cos_i) const override;
    std::unique_ptr<FilmStack> film_stack(const StackSettings& settings,
                                          std::span<const colour::TabulatedSpectrum> emitters = {}) const final;
    /// film() through the float kernel and float weights (what a renderer does per hit).
    FilmColour film_float(double thickness_nm, double cos_i) const;

    const std::vector<double>& nodes_nm() const { return m_nodes.lambda_nm; }
    const std::vector<colour::XYZ>& weights() const { return m_weights; }
    /// Film index at each node (constant models repeat one value).
    const std::vector<double>& ior_at_nodes() const { return m_nodes.n; }
    /// The kernel tables of the nodes.
    const FilmNodes& nodes() const { return m_nodes; }

    /// True when each evaluation uses a random subset of the node table.
    virtual bool stochastic() const { return false; }
    /// The node indices of one evaluation for random stream `stream`, and the factor their
    /// weights take. Deterministic schemes return every index and 1.
    virtual double draw_nodes(std::uint64_t stream, std::vector<std::uint32_t>& indices) const;
    /// The linear-sRGB channel (0, 1, 2) a node stands for in an RGB scheme (rgb1, rgb2, rgbK),
    /// or −1 for a spectral node. A renderer feeds an RGB node the light's white-balanced RGB
    /// channel — the paper's RGB lights — instead of its spectral radiance at the node.
    virtual int node_channel(size_t node) const {
        (void)node;
        return -1;
    }

protected:
    SpectralPathScheme(SchemeOptions options, std::vector<double> lambda_nm, std::vector<colour::XYZ> weights);
    FilmNodes m_nodes;
    std::vector<colour::XYZ> m_weights;
    std::vector<double> m_wx, m_wy, m_wz;  ///< the weights, structure of arrays
    std::vector<float> m_wxf, m_wyf, m_wzf;
};

/// White-balanced linear-sRGB factors of a film: a perfect reflector is (1, 1, 1), so the
/// renderer composites them in RGB as throughputs (τ ⊙= T, L += τ ⊙ R ⊙ Env).
struct FilmRGB {
    colour::RGB R{0, 0, 0};
    colour::RGB T{1, 1, 1};
};
struct FilmRGBSP {
    FilmRGB s, p;
};

/// A per-film integrated scheme: a film's R and T are integrated to XYZ first (exactly or by an
/// approximation), and films are composited in RGB.
class PerFilmScheme : public Scheme {
public:
    Family family() const final { return Family::PerFilm; }
    size_t node_count() const override { return 0; }
    std::unique_ptr<FilmStack> film_stack(const StackSettings& settings,
                                          std::span<const colour::TabulatedSpectrum> emitters = {}) const final;
    FilmColour film(double thickness_nm, double cos_i) const override { return film_sp(thickness_nm, cos_i).mean(); }
    /// Unpolarised RGB factors (white-balanced linear sRGB).
    FilmRGB film_rgb(double thickness_nm, double cos_i) const { return to_rgb(film(thickness_nm, cos_i)); }
    FilmRGBSP film_rgb_sp(double thickness_nm, double cos_i) const {
        const auto c = film_sp(thickness_nm, cos_i);
        return {to_rgb(c.s), to_rgb(c.p)};
    }
    /// XYZ ↔ white-balanced RGB of this scheme's illuminant/observer.
    FilmRGB to_rgb(const FilmColour& c) const;
    colour::XYZ from_rgb(const colour::RGB& rgb) const;

protected:
    explicit PerFilmScheme(SchemeOptions options);
    colour::XYZ m_white;
    colour::RGB m_white_rgb;
};

/// The scheme's nodes and weights when it is a spectral-path scheme (by its family), else nullptr.
inline const SpectralPathScheme* as_spectral_path(const Scheme& s) {
    return s.family() == Family::SpectralPath ? static_cast<const SpectralPathScheme*>(&s) : nullptr;
}

/// The scheme's RGB factors when it is a per-film scheme (by its family), else nullptr.
inline const PerFilmScheme* as_per_film(const Scheme& s) {
    return s.family() == Family::PerFilm ? static_cast<const PerFilmScheme*>(&s) : nullptr;
}

/// White-balanced RGB conversions for a reference white.
colour::RGB white_balanced_rgb(const colour::XYZ& xyz, const colour::RGB& white_rgb);
colour::XYZ from_white_balanced_rgb(const colour::RGB& rgb, const colour::RGB& white_rgb);

/// Builds a scheme from its spec. Known specs (see `plateau schemes`):
///   full                       1 nm node sum over 380–780 nm (401 nodes): the reference
///   uniformN                   N nodes evenly spaced in λ over 380–780 nm (inclusive)
///   rgb1[:lR,lG,lB]            one wavelength per sRGB channel (default 650,550,470 nm)
///   rgb2[:l1,...,l6]           the 1990 paper's two per channel (650,610,550,510,470,430 nm)
///   rgbK:K                     K wavelengths per channel spread over the paper's bands
///   wavenumberN, gaussN, heroN[:SPP], incoherent, fourier, fourier-table, lut[:DU,NCOS,UMAX],
///   adaptive:TOL               — see describe_schemes() / docs/schemes.md
/// Throws plateau::Error naming `what` and the spec when it is unknown or malformed.
std::unique_ptr<Scheme> make_scheme(std::string_view spec, const SchemeOptions& options,
                                    std::string_view what = "--schemes");

/// Splits a --schemes list; numbers after a "name:" item belong to its parameter list, so
/// "full,rgb2:650,610,550,510,470,430" is two schemes.
std::vector<std::string> split_scheme_list(std::string_view text, std::string_view what = "--schemes");

/// One line per scheme family for `plateau schemes` and --help texts.
struct SchemeDescription {
    std::string spec, parameters, description;
};
std::vector<SchemeDescription> describe_schemes();

}  // namespace plateau::spectral
