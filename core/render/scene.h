// Plateau — scene files: a JSON document describing camera, cluster, film, environment,
// render settings and outputs (schema in README, "Scene files"), and the built-in presets
// (data/scenes/*.json, compiled in). Parsing is strict: unknown keys are errors that suggest
// the nearest valid key; wrong types and out-of-range values name the key and the value;
// invalid JSON gives line and column.
#pragma once

#include <array>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "render/camera.h"
#include "render/environment.h"
#include "render/output.h"
#include "render/renderer.h"
#include "render/stereo.h"
#include "spectral/scheme.h"
#include "thickness/thickness_field.h"

namespace plateau::geometry {
class Cluster;
}
namespace plateau::thickness {
class DrainageField;
struct DrainageState;
}  // namespace plateau::thickness

namespace plateau::render {

class ClusterTracer;

struct ClusterSettings {
    std::string spec =
        "120cell";       ///< a cluster name (5cell, 8cell, 120cell, ...) or a file (.fe, .dmp, .off, .ply, .obj)
    std::string bodies;  ///< the bodies CSV of a mesh file ("" = beside it)
    double scale = 1;
    Imath::V3d position{0, 0, 0};
    int pole = -1;
    std::array<double, 6> rotate4d_deg{};          ///< xy, xz, xw, yz, yw, zw
    std::array<double, 4> quaternion{1, 0, 0, 0};  ///< left multiplication after rotate4d
    char up = 'y';                                 ///< files: the file's axis that points up ('x', 'y', 'z')
    std::string fit;                               ///< "unit", "none" or "" (named clusters unit, files none)
    std::string evolve;             ///< a Surface Evolver datafile: commands Evolver runs first ("" = none)
    double evolve_timeout_s = 600;  ///< seconds before that Evolver run fails
};

struct SceneSettings {
    std::string name = "scene";  ///< preset name or the file's stem; default output names use it
    std::string source;          ///< the file, or "preset:NAME"
    CameraSettings camera;
    ClusterSettings cluster;
    std::string ior = "1.33";
    thickness::ThicknessParams thickness;
    std::string environment_type = "room";
    RoomSettings room = RoomSettings::defaults();
    LatLongSettings latlong;
    std::string scheme = "uniform16";
    std::string illuminant = "D65", observer = "1931";
    std::optional<double> incoherent_above_nm;
    RenderSettings render;
    StereoSettings stereo;
    OutputSettings output;
    std::string canonical_json;  ///< the effective document (after overrides), for metadata
};

/// Parses a scene document. `overrides` are "key.path=value" assignments applied first.
/// Relative file names inside the scene are relative to `base_dir`; "$data/" means the
/// repository's data directory.
SceneSettings parse_scene(const std::string& json_text, const std::string& filename, const std::string& base_dir,
                          const std::vector<std::string>& overrides);
/// Reads and parses a scene file.
SceneSettings load_scene_file(const std::string& path, const std::vector<std::string>& overrides);
/// A built-in preset: 120cell, hypercube, 5cell, double-bubble, evolver, evolver-cluster, evolver-frame.
SceneSettings load_preset(const std::string& name, const std::vector<std::string>& overrides);
std::vector<std::string> preset_names();
/// Exactly one of a scene file and a preset name (the `SCENE` / `--preset` arguments of the
/// command line); errors say which is missing or that both were given, and list the presets.
SceneSettings load_scene_or_preset(const std::string& file, const std::string& preset,
                                   const std::vector<std::string>& overrides);
/// The JSON text of a preset (to start a scene file from).
std::string preset_text(const std::string& name);

/// Everything built from the settings, ready to render.
struct BuiltScene {
    std::unique_ptr<geometry::Cluster> cluster;
    std::unique_ptr<ClusterTracer> tracer;  ///< the cluster's films registered with Embree
    std::unique_ptr<Environment> environment;
    std::unique_ptr<thickness::ThicknessField> field;
    std::vector<thickness::BubbleFrame> film_frames;  ///< per film: its bubble's frame
    /// Animation frames only: per film, its frame-0 film (seed and bubble), and the map from a
    /// world point to its material point in frame 0.
    std::vector<int> reference_film;
    std::function<Imath::V3d(const Imath::V3d&)> to_material;
    /// film.thickness.model = drainage: the solver on the films' meshes (one for every frame of a
    /// sequence) and its solution at this scene's time; the thickness is looked up on it.
    std::shared_ptr<const thickness::DrainageField> drainage;
    std::shared_ptr<const thickness::DrainageState> drainage_state;
    double drainage_solve_s = 0;  ///< wall time of building and solving the drainage for this scene
    FilmScene scene() const;
    ~BuiltScene();
    BuiltScene();
    BuiltScene(BuiltScene&&) noexcept;
};
BuiltScene build_scene(const SceneSettings& s);

/// One frame of an animation: the 4D rotation advanced by `frame` steps of `rotate4d_per_frame_deg`.
/// The films keep their thickness pattern as they move: the thickness of a point is evaluated at
/// the point of frame 0's cluster with the same preimage on S³ (its material point) and with the
/// film's frame-0 seed and bubble, shifted down by `drift_per_frame` world units per frame
/// (drainage). Frame 0's placement is kept for every frame, so the cluster does not change size.
struct AnimationFrame {
    int frame = 0;
    std::array<double, 6> rotate4d_per_frame_deg{};
    double drift_per_frame = 0;
    const BuiltScene* reference = nullptr;  ///< frame 0 (built with build_scene(s))
    /// Drainage: this frame's time since the films formed (unset: the scene's film.thickness.time_s).
    /// The solution is the reference's solver at that time, carried with the material points.
    std::optional<double> time_s;
};
BuiltScene build_scene(const SceneSettings& s, const AnimationFrame& frame);

/// The scheme of a scene (its render settings' scheme, illuminant, observer, ior, threshold).
/// `auto:TOL` needs the built scene (the overload below); here it is an error.
std::unique_ptr<spectral::Scheme> make_scene_scheme(const SceneSettings& s, const std::string& scheme_spec);
/// The same for a built scene, resolving `auto:TOL` to the cheapest scheme that keeps ΔE00 ≤ TOL
/// over the scene's own range of thickness and incidence (render/auto_scheme.h); `explanation`,
/// when given, receives what was chosen and why (empty for other specs).
std::unique_ptr<spectral::Scheme> make_scene_scheme(const SceneSettings& s, const BuiltScene& built,
                                                    const std::string& scheme_spec, std::string* explanation = nullptr);
/// Checks a scene's scheme spec without building anything (auto:TOL: its tolerance).
void validate_scene_scheme(const SceneSettings& s, const std::string& scheme_spec);

/// A hash (16 hex digits, FNV-1a 64) of everything that decides a render's pixels: the effective
/// scene (after overrides) without output names, threads and progress, plus `extra` (the
/// animation options). Stored as plateau:settings_hash; a sequence re-renders frames whose hash
/// differs.
std::string settings_hash(const SceneSettings& s, const std::string& extra);

/// Header metadata of a render: scheme, nodes, polarisation, seed, timings, version, scene.
std::vector<io::ImageAttribute> render_metadata(const SceneSettings& s, const RenderResult& r);

}  // namespace plateau::render
