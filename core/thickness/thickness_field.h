// Plateau thickness — film thickness in nm at a point of a film (docs/design.md §5).
//
//   thickness = max(0, G(h) + amplitude_nm · n(p))
//
// * G is the gravity profile over the bubble's height h ∈ [−1, 1] (−1 at its bottom, +1 at its
//   top, measured along `up` from the bubble's centre in units of its half-height): the
//   quadratic through top_nm (h = 1), base_nm (h = 0) and bottom_nm (h = −1). Films drain
//   downward, so bottom_nm > top_nm by default.
// * n is fBm of 3D gradient noise (Perlin, "Improving noise", SIGGRAPH 2002: quintic fade,
//   12 edge gradients; here hashed lattice gradients so that every film gets its own seed),
//   octaves / lacunarity / gain as usual, scaled to a standard deviation of about 1/3 and
//   clamped to [−1, 1] (so amplitude_nm is about three standard deviations). The
//   noise coordinates are stretched: `frequency` cycles per unit vertically and frequency /
//   anisotropy horizontally, so bands run horizontally; before the fBm they are displaced by
//   `warp` times a vector of three further noises (domain warping, Quilez 2002).
// * The unit is the bubble's half-height when `relative` (every bubble shows the same number of
//   bands whatever its size) or the world unit otherwise.
//
// Deterministic for a seed; each film's noise uses a seed derived from (seed, film id).
// Thread-safe (all const) and cheap: (octaves + 3) noise lookups per call.
//
// `model` chooses between this noise field (the default) and the drainage model
// (thickness/drainage.h): the thin-film equation solved on the films' meshes, with the noise
// field or a uniform thickness as its initial state and `time_s` the time since the films
// formed. Both share the parameters below and their "key=value,..." text form.
#pragma once

#include <Imath/ImathBox.h>
#include <Imath/ImathVec.h>

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace plateau::thickness {

using Vec3 = Imath::V3d;

/// Which thickness model a scene uses.
enum class ThicknessModel {
    Noise,     ///< the noise field of this header (the paper's choice)
    Drainage,  ///< gravity drainage of the films (thickness/drainage.h)
};

/// The drainage model's parameters (docs/design.md §5.1). SI units unless the name says otherwise.
struct DrainageParams {
    enum class Initial {
        Uniform,  ///< initial_nm everywhere
        Noise,    ///< the noise field of the same ThicknessParams
    };
    Initial initial = Initial::Uniform;
    double initial_nm = 1000;      ///< uniform initial thickness
    double viscosity_mPa_s = 1.0;  ///< μ of the film liquid (water at 20 °C: 1.002 mPa·s)
    double density_kg_m3 = 1000;   ///< ρ of the film liquid
    double gravity_m_s2 = 9.81;    ///< g, along −up
    /// Interfacial slip length b: 0 = immobile (tangentially rigid) interfaces; b > 0 partially
    /// mobile ones, which drain (1 + 6b/h) times faster (docs/design.md §5.1).
    double slip_nm = 0;
    double floor_nm = 30;         ///< black-film thickness where thinning stops (common black film 30, Newton 5)
    double evaporation_nm_s = 0;  ///< uniform thinning rate by evaporation, down to the floor
    /// Liquid collecting beyond this thickness drips off (the film is no longer thin there: a
    /// pendant drop that detaches); 0 = never.
    double drip_nm = 20000;
    double unit_m = 0.01;     ///< metres per world unit
    int mesh_resolution = 0;  ///< film tessellation: analytic subdivisions / mesh refinement; 0 = automatic
    int order = 2;            ///< 1: first-order upwind, Euler; 2: limited MUSCL, SSP Runge–Kutta 2
    double cfl = 0.9;         ///< the step as a fraction of the step rule's limit, (0, 1]
    double step_s = 0;        ///< > 0: fixed time step (an error where the step rule forbids it)
};

struct ThicknessParams {
    double base_nm = 500;       ///< thickness at mid-height of a bubble
    double amplitude_nm = 150;  ///< noise amplitude
    double top_nm = 250;        ///< thickness at the top of a bubble
    double bottom_nm = 900;     ///< thickness at the bottom
    double anisotropy = 6;      ///< horizontal / vertical feature size (1 = isotropic)
    int octaves = 5;
    double lacunarity = 2;
    double gain = 0.5;
    double warp = 0.5;     ///< domain-warp displacement, in vertical noise periods
    double frequency = 3;  ///< vertical noise frequency, per unit (see `relative`)
    bool relative = true;  ///< unit = the bubble's half-height (true) or the world unit
    std::uint64_t seed = 1;
    Vec3 up{0, 1, 0};  ///< unit vector, against gravity
    ThicknessModel model = ThicknessModel::Noise;
    double time_s = 0;  ///< drainage: seconds since the films formed (the noise field does not evolve)
    DrainageParams drainage;
};

/// Where a film's bubble is: the gravity profile and relative noise coordinates use it.
struct BubbleFrame {
    Vec3 centre{0, 0, 0};
    double half_height = 1;  ///< > 0
};
/// The frame of a bubble with this world bounding box: its centre, and its half extent along up.
BubbleFrame bubble_frame(const Imath::Box3d& bubble_bounds, const Vec3& up);

class ThicknessField {
public:
    /// Validates the parameters (throws plateau::Error naming the key and value).
    explicit ThicknessField(const ThicknessParams& params = {});

    const ThicknessParams& params() const { return m_p; }

    /// Thickness in nm of film `film_id` at world point p of a bubble with the given frame.
    double thickness_nm(int film_id, const Vec3& p, const BubbleFrame& frame) const;
    /// The gravity profile G at height h (clamped to [−1, 1]).
    double gravity_nm(double h) const;
    /// The warped fBm n in [−1, 1].
    double noise(int film_id, const Vec3& p, const BubbleFrame& frame) const;
    /// Bounds that thickness_nm never leaves: max(0, min G − amplitude) and max G + amplitude.
    double min_nm() const { return m_min; }
    double max_nm() const { return m_max; }

private:
    ThicknessParams m_p;
    Vec3 m_h1, m_h2;  ///< horizontal unit vectors completing `up`
    double m_norm = 1;
    double m_qa = 0, m_qb = 0, m_qc = 0;  ///< G(u) = qa u² + qb u + qc, u = (1 − h)/2
    double m_min = 0, m_max = 0;
    /// film_seed(id) of the first ids (every film of clusters up to that size), worked out once:
    /// two hash rounds per hit otherwise.
    std::vector<std::uint64_t> m_film_seeds;
};

/// Parses "key=value,key=value,..." over `base`. Keys: base_nm, amplitude_nm, top_nm, bottom_nm,
/// anisotropy, octaves, lacunarity, gain, warp, frequency, relative (0/1/true/false), seed,
/// up (x, y, z, -x, -y, -z or X:Y:Z); model (noise, drainage), time_s; and the drainage
/// parameters initial (uniform, noise), initial_nm, viscosity_mPa_s, density_kg_m3, gravity_m_s2,
/// slip_nm, floor_nm (a number, common = 30 or newton = 5), evaporation_nm_s, drip_nm, unit_m,
/// mesh_resolution, order (1, 2), cfl, step_s. Errors name `what`, the key and the value, and list the keys for
/// an unknown one. The result is validated like the ThicknessField constructor.
ThicknessParams parse_thickness_params(std::string_view text, std::string_view what, ThicknessParams base = {});
/// The canonical "key=value,..." text of every parameter (parse_thickness_params reads it back);
/// the model and drainage keys only for the drainage model, so the noise field's text is unchanged.
std::string format_thickness_params(const ThicknessParams& p);
/// The model and drainage keys alone ("model=drainage,time_s=...,initial=...,...").
std::string format_drainage_params(const ThicknessParams& p);
/// The keys, in documentation order.
const std::vector<std::string>& thickness_param_keys();

}  // namespace plateau::thickness
