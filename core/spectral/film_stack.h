// Plateau — composing the films along a ray: the one place where the colour of a stack of
// films is formed, for the renderer, the sampling study and the per-vertex colours
// (docs/design.md §3). Each scheme family has its accumulator, handed out by the scheme
// (Scheme::film_stack). Walking the films front to back,
//     L += τ ⊙ R_f ⊙ E_f,   τ ⊙= T_f       for every film f (E_f: the light it reflects to the eye)
//     L += τ ⊙ E_background                  (what lies behind the last film; no reflections of reflections)
//   * spectral-path schemes carry τ and L per wavelength node; every film's R and T come from the
//     batched kernel (spectral/film_kernel.h), whose per-hit constants are computed once per film.
//     Stochastic schemes (heroN) draw their node subset once per ray and carry it through every
//     film; RGB schemes (rgb1, rgb2, rgbK) see each light as its white-balanced RGB channel (the
//     paper's RGB lights) instead of its spectral radiance at the node;
//   * per-film schemes carry white-balanced linear-sRGB factors and composite each film's
//     integrated colour (the compositing error that `study sampling --stack K` measures).
// Polarisation: `averaged` (the paper) averages s and p at every film; `tracked` carries τs and
// τp separately and averages only the result.
//
// Two lightings:
//   * lit by emitters (the renderer): each film reflects a mix of the environment's emitter
//     classes (LightMix), and so does the background; finish(background, sum) adds the ray's
//     XYZ, in the emitters' units (a D65 emitter of scale 1 has Y = 1), to a pixel's sum.
//     Light is carried relative to the scheme's illuminant S (node k carries E(λk)/S(λk)), so
//     the scheme's weights, which contain S, turn it into XYZ.
//   * lit by the scheme's white in every direction (the studies, the vertex colours): finish()
//     returns the reflected colour R and the transmitted colour T of the stack, XYZ on the scale
//     where a perfect reflector has the reference white. A stack of one film with polarisation
//     averaged is the scheme's own single-film colour (Scheme::film): one film needs no
//     compositing.
//
// An accumulator holds per-ray scratch: use one per thread (clone() shares the tables).
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "colour/cie.h"
#include "spectral/light_mix.h"
#include "spectral/scheme.h"

namespace plateau::spectral {

enum class Polarisation { Averaged, Tracked };
Polarisation parse_polarisation(std::string_view text, std::string_view what = "--polarisation");
std::string to_string(Polarisation p);

/// The arithmetic of a spectral-path accumulator: Float evaluates the kernel in float and keeps
/// τ and L in float (what the renderer does: half the memory traffic, twice the SIMD width;
/// the phase stays in double), Double in double (the studies). Per-film accumulators always
/// work in double.
enum class Precision { Double, Float };

struct StackSettings {
    Polarisation polarisation = Polarisation::Averaged;
    Precision precision = Precision::Double;
    /// Averaged polarisation: let the kernel form the s/p mean (and evaluate one polarisation at
    /// normal incidence) instead of returning s and p to be averaged here. Exact (same bits).
    bool single_polarisation = true;
    /// The kernel's cosine recurrence for nodes even in wavenumber (KernelSettings::recurrence).
    bool recurrence = true;
    /// A ray is terminated (add_film returns false, τ = 0) once every throughput it carries is
    /// below this; 0 never terminates.
    double throughput_cutoff = 0;
};

class FilmStack {
public:
    virtual ~FilmStack() = default;
    /// A fresh accumulator with the same settings and tables (for another thread).
    virtual std::unique_ptr<FilmStack> clone() const = 0;

    /// Starts a ray: τ = 1, L = 0. A stochastic scheme draws its nodes for random stream
    /// `stream` (the same stream gives the same nodes).
    virtual void begin(std::uint64_t stream) = 0;

    // --- lit by emitters (needs the emitters at construction) ---
    /// One film of thickness d seen at cos θi that reflects `reflected` towards the eye. Returns
    /// false when the ray is terminated (throughput_cutoff); then only finish() remains.
    virtual bool add_film(double thickness_nm, double cos_i, const LightMix& reflected) = 0;
    /// Ends the ray with the background it sees and adds its XYZ (emitter units) to `sum`.
    virtual void finish(const LightMix& background, colour::XYZ& sum) = 0;
    /// Adds what a ray that crosses no film sees of `light` to `sum` — the scheme's own
    /// integration of each emitter, exactly what begin() + finish(light) would add.
    virtual void add_unfiltered(const LightMix& light, colour::XYZ& sum) const = 0;
    /// The nodes of the spectral radiance a finished ray leaves (deterministic spectral-path
    /// schemes; empty otherwise), and adding that radiance (absolute units: L(λk), not L/S) to
    /// `out[0..size)`.
    virtual std::span<const double> spectral_nodes_nm() const { return {}; }
    virtual void add_spectral_radiance(float* out) const { (void)out; }

    // --- lit by the scheme's white ---
    /// One film of thickness d seen at cos θi. Returns false when the ray is terminated.
    virtual bool add_film(double thickness_nm, double cos_i) = 0;
    /// Ends the ray: the reflected and transmitted colours of the stack.
    virtual FilmColour finish() = 0;
};

}  // namespace plateau::spectral
