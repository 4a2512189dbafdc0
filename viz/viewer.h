// Plateau viz — `plateau view`: linked 3D views of a cluster that show where a cheap spectral
// scheme goes wrong and by how much.
//
// One window, five panels (viz/view_layout.h):
//   1. the film thickness per vertex (colour map, scalar bar in nm);
//   2. the reflected interference colour under the 1 nm reference `full`;
//   3. the same under the chosen scheme;
//   4. ΔE00 between 2 and 3 (scalar bar; range fixed or automatic);
//   5. charts through viz/figure (the one plotting path): ΔE00 against thickness over the
//      vertices for every scheme, and the histogram of per-vertex ΔE00 of the chosen scheme with
//      mean / p95 / max.
// The four 3D views share one camera. Colours are display colours through OpenColorIO
// (io/display_colour.h, as `plateau chart`), at one exposure for all views. The angle of
// incidence per vertex follows the camera (or is 0° with normal incidence); when the camera
// moves, a worker thread recomputes the colours and the views are re-coloured as soon as the
// new colours are ready, so interaction never waits for the spectral integration.
//
// The header has no VTK types.
#pragma once

#include <Imath/ImathVec.h>

#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "render/vertex_colours.h"

namespace plateau::viz {

struct ViewerCamera {
    Imath::V3d position{3, 2, 4};
    Imath::V3d look_at{0, 0, 0};
    Imath::V3d up{0, 1, 0};
    double fov_deg = 30;  ///< vertical field of view
};

/// What is viewed. `build(step)` returns the cluster's thickness mesh after `step` steps of the
/// 4D rotation (0 = as given); it is called again from a worker thread when the user steps the
/// rotation, so it must be thread-safe and may throw plateau::Error (that step is then skipped).
struct ViewerSource {
    std::string label;        ///< e.g. "120cell: 119 bubbles, 720 films"
    std::string field_label;  ///< the thickness field, e.g. "base 420 nm, amplitude 160 nm, seed 1"
    std::function<render::ThicknessMesh(int step)> build;
    bool can_rotate4d = false;
    std::string rotate4d_step;  ///< e.g. "xw +5 deg" (shown in the help)
};

/// What `plateau view` does.
struct ViewerSettings {
    int width = 1200, height = 700;
    ViewerCamera camera;
    bool normal_incidence = false;
    bool transparent = false;              ///< films drawn with `film_opacity` (depth peeling)
    double film_opacity = 0.35;            ///< opacity of transparent films
    std::optional<double> dE_max;          ///< fixed ΔE00 colour range [0, max]; unset = automatic
    std::optional<double> exposure_stops;  ///< unset = auto (view_auto_exposure)
    size_t scheme = 0;                     ///< index of the scheme shown in view 3
    std::string screenshot;                ///< non-empty: render offscreen, write this PNG, return
    std::vector<std::string> keys;         ///< key presses applied first (scripted figures, tests)
    bool show_help = false;                ///< start with the help overlay
    bool quiet = false;
};

/// Wall-clock time of one recolouring, seconds.
struct RecolourTiming {
    double total_s = 0;
    double mesh_s = 0;               ///< building the mesh (first frame, 4D rotation steps)
    double exposure_s = 0;           ///< the automatic exposure (first frame only)
    double display_s = 0;            ///< XYZ → display colours through OCIO, copies
    render::ColourTimings spectral;  ///< angles, reference, schemes, ΔE00
};

/// Measurements of a run, for the command's report.
struct ViewerReport {
    size_t vertices = 0, triangles = 0;
    double exposure_stops = 0;
    bool exposure_auto = true;
    std::vector<RecolourTiming> recolours;  ///< every recolouring shown, in order
    double render_s = 0;                    ///< the last render of the window (screenshots)
    std::vector<DeltaEStats> stats;         ///< per scheme, at the final view
    std::string screenshot;                 ///< written PNG, if any
};

/// Runs the viewer: an interactive window (needs an X display), or — with settings.screenshot —
/// one offscreen frame written as PNG through io::write_png (starts a private Xvfb when DISPLAY is
/// unset). `colouring` holds the reference and the schemes; it is updated by the viewer.
/// Throws plateau::Error for bad settings (size, key names, an unusable display).
ViewerReport run_viewer(const ViewerSource& source, render::VertexColouring& colouring, const ViewerSettings& settings);

/// The automatic exposure of the views: the 99.5th percentile of the brightest linear-Rec.709
/// channel of the reference colours **at normal incidence** over the mesh's thicknesses → 1 (as
/// `plateau chart` exposes its 0° chart). Normal incidence, so that the bright near-grazing
/// reflections at the silhouette do not darken every film; they are compressed (hue kept)
/// instead. Updates `colouring` (at normal incidence).
double view_auto_exposure(const render::ThicknessMesh& mesh, render::VertexColouring& colouring);

/// The keys of the interactive window, one "key  action" line each (also the help overlay).
std::vector<std::string> viewer_key_help(const ViewerSource& source);

/// Writes a VTK XML PolyData file (.vtp, for ParaView) through viz/vtp_writer.h: the mesh with,
/// per vertex, `thickness_nm` (Float64), `cos_incidence` (Float32), `colour_full` and
/// `colour_<scheme>` (sRGB display colours, 3 × UInt8, as shown), `XYZ_full` and `XYZ_<scheme>`
/// (reflected CIE XYZ, Float32 × 3), `dE00_<scheme>` (Float32) and `Normals`; per triangle
/// `film_id`, `region_front`, `region_back`; field data with the scheme names, exposure and
/// viewpoint. <scheme> is the spec as given with characters outside [A-Za-z0-9_.-] replaced by
/// '_'. Through a temporary file and rename.
void export_view_vtp(const std::string& path, const render::ThicknessMesh& mesh,
                     const render::VertexColouring& colouring, double exposure_stops,
                     const std::vector<std::pair<std::string, std::string>>& metadata);

/// The array-name form of a scheme spec ("rgb2:650,610" → "rgb2_650_610").
std::string scheme_array_suffix(const std::string& spec);

}  // namespace plateau::viz
