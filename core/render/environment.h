// Plateau — the environment the films reflect and transmit: the 1990 paper's artificial room
// (walls with bright windows, a ceiling with a grid of lights, darker walls and floor), or an
// HDR latitude-longitude map. Everything is spectral.
//
// Conventions: radiance is relative, in units where a D65-shaped emitter of scale 1 has
// luminance Y = 1 (the normalisation of colour::Colorimeter for D65: Y = Σ ȳ L Δλ / Σ ȳ D65 Δλ).
// An environment is a set of *emitter classes* (one spectrum each) and a lookup that says, for
// a ray, which classes it sees with which weights. The renderer evaluates each class once at
// its wavelength nodes (or in RGB), so a lookup costs no spectral work.
#pragma once

#include <Imath/ImathVec.h>

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "colour/cie.h"
#include "spectral/light_mix.h"

namespace plateau::render {

/// What a ray sees: up to three emitter classes with weights (radiance scale factors).
using EnvSample = spectral::LightMix;

/// One emitter class: a name and its spectral radiance (1 nm, 360–830 nm).
struct Emitter {
    std::string name;
    colour::TabulatedSpectrum radiance;
};

class Environment {
public:
    virtual ~Environment() = default;
    const std::vector<Emitter>& emitters() const { return m_emitters; }
    /// The classes seen from `origin` looking along unit direction `dir`.
    virtual EnvSample lookup(const Imath::V3d& origin, const Imath::V3d& dir) const = 0;
    /// A short description for metadata ("room: 4 windows, 3x3 ceiling lights").
    virtual std::string describe() const = 0;

protected:
    std::vector<Emitter> m_emitters;
};

/// The paper's artificial room (an axis-aligned box around the cluster), calibrated like a real
/// daylit interior (docs/render.md, "The room"): the walls sit at mid grey, luminance 0.18, so the
/// fixed exposure 0 shows them as a photographer exposes a room; the windows are 40 times as
/// bright as the walls and the ceiling lights 20 times as bright as the ceiling around them — the
/// largest ratios the IES Lighting Handbook recommends within the field of view (40:1) and
/// between luminaires or windows and the surfaces next to them (20:1); measured daylit rooms reach
/// 100:1 and more (window 5500 cd/m², wall beside it 40 cd/m²), which would leave no headroom for
/// the films' transparency in front of the windows.
struct RoomSettings {
    Imath::V3d center{0, 1, 0};
    Imath::V3d size{12, 8, 12};           ///< box extents (x, y, z)
    double window_radiance = 40 * 0.18;   ///< daylight seen through the windows (luminance)
    double light_radiance = 20 * 0.27;    ///< ceiling lights (luminance)
    double wall_radiance = 0.18;          ///< walls (a warm off-white lit by the room): mid grey
    double floor_radiance = 0.09;         ///< floor (darker, brownish)
    double ceiling_radiance = 0.27;       ///< ceiling between the lights
    std::string window_spectrum = "D65";  ///< what the windows emit: D65, A, E or blackbody:K
    std::string light_spectrum = "A";     ///< what the ceiling lights emit
    int light_grid_x = 3, light_grid_z = 3;
    double light_size = 1.8;  ///< side of each square ceiling light
    struct Window {
        std::string wall;     ///< "back" (−z), "front" (+z), "left" (−x), "right" (+x)
        double u = 0, v = 0;  ///< centre along the wall (horizontal, vertical), room units
        double width = 2, height = 2;
        int panes_x = 2, panes_y = 2;  ///< window bars divide the glass into panes
    };
    std::vector<Window> windows;  ///< empty = the default arrangement (4 windows)
    static RoomSettings defaults();
};

std::unique_ptr<Environment> make_room(const RoomSettings& settings);

/// An HDR latitude-longitude map read through OpenImageIO. RGB (linear Rec.709) is turned into
/// spectra by three smooth basis spectra whose CIE XYZ are exactly the XYZ of the unit RGB
/// primaries, so every texel's spectrum has exactly the texel's XYZ (colorimetric energy
/// preservation; see make_rgb_basis). +y is up; u = 0.5 looks along −z.
struct LatLongSettings {
    std::string file;
    double intensity = 1.0;
    double rotation_deg = 0.0;  ///< about +y
};
std::unique_ptr<Environment> make_latlong(const LatLongSettings& settings);

/// The three basis spectra of the RGB → spectrum conversion (1 nm, 360–830 nm):
/// B_c(λ) = D65(λ) Σ_j A_jc g_j(λ), with g_j Gaussians centred at 450, 545, 610 nm and A chosen so
/// that XYZ(B_c) = M_sRGB→XYZ e_c (1931 2°, radiance units above).
std::array<colour::TabulatedSpectrum, 3> make_rgb_basis();

}  // namespace plateau::render
