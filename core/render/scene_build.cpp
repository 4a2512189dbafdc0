// Plateau — scenes: SceneSettings to the cluster, tracer, environment and thickness field a
// render needs, the scene's scheme, and the metadata written with a render.
#include <chrono>
#include <filesystem>
#include <map>

#include "common/error.h"
#include "common/parse.h"
#include "common/version.h"
#include "geometry/cluster.h"
#include "geometry/cluster_factory.h"
#include "geometry/polytope.h"
#include "geometry/vec4.h"
#include "optics/ior.h"
#include "render/auto_scheme.h"
#include "render/cluster_tracer.h"
#include "render/scene.h"
#include "thickness/drainage.h"

namespace plateau::render {

namespace fs = std::filesystem;
using Imath::V3d;

namespace {
spectral::SchemeOptions scene_scheme_options(const SceneSettings& s) {
    spectral::SchemeOptions o;
    o.illuminant = colour::Illuminant::parse(s.illuminant, "render.illuminant");
    o.observer = colour::parse_observer(s.observer, "render.observer");
    o.ior = optics::IorModel::parse(s.ior, "film.ior");
    o.incoherent_above_nm = s.incoherent_above_nm.value_or(-1.0);
    o.seed = s.render.seed;
    return o;
}
}  // namespace

std::unique_ptr<spectral::Scheme> make_scene_scheme(const SceneSettings& s, const std::string& spec) {
    if (is_auto_scheme(spec)) {
        parse_auto_tolerance(spec, "render.scheme");
        throw Error("render.scheme: '" + spec +
                    "': auto:TOL is chosen from a built scene (plateau render, study images)");
    }
    return spectral::make_scheme(spec, scene_scheme_options(s), "render.scheme");
}

std::unique_ptr<spectral::Scheme> make_scene_scheme(const SceneSettings& s, const BuiltScene& b,
                                                    const std::string& spec, std::string* explanation) {
    if (explanation) explanation->clear();
    if (!is_auto_scheme(spec)) return make_scene_scheme(s, spec);
    const double tol = parse_auto_tolerance(spec, "render.scheme");
    const spectral::SchemeOptions o = scene_scheme_options(s);
    const SceneFilmRange range = probe_film_range(s.camera, b.scene(), b.field->min_nm(), b.field->max_nm());
    const AutoChoice choice = choose_scheme_for_range(range, tol, o);
    if (explanation) *explanation = choice.explanation;
    return spectral::make_scheme(choice.spec, o, "render.scheme");
}

void validate_scene_scheme(const SceneSettings& s, const std::string& spec) {
    if (is_auto_scheme(spec))
        parse_auto_tolerance(spec, "render.scheme");
    else
        make_scene_scheme(s, spec);
}

BuiltScene::BuiltScene() = default;
BuiltScene::~BuiltScene() = default;
BuiltScene::BuiltScene(BuiltScene&&) noexcept = default;

FilmScene BuiltScene::scene() const {
    FilmScene fs;
    fs.tracer = &tracer->tracer();
    fs.environment = environment.get();
    const thickness::ThicknessField* f = field.get();
    const std::vector<thickness::BubbleFrame>* frames = &film_frames;
    if (drainage) {
        const thickness::DrainageField* d = drainage.get();
        const thickness::DrainageState* st = drainage_state.get();
        if (to_material) {
            const std::vector<int>* ref = &reference_film;
            const auto* map = &to_material;
            fs.thickness_nm = [d, st, ref, map](int film, const V3d& p) {
                return d->thickness_nm((*ref)[size_t(film)], (*map)(p), *st);
            };
        } else {
            fs.thickness_nm = [d, st](int film, const V3d& p) { return d->thickness_nm(film, p, *st); };
        }
        return fs;
    }
    if (to_material) {
        const std::vector<int>* ref = &reference_film;
        const auto* map = &to_material;
        fs.thickness_nm = [f, frames, ref, map](int film, const V3d& p) {
            return f->thickness_nm((*ref)[size_t(film)], (*map)(p), (*frames)[size_t(film)]);
        };
    } else {
        fs.thickness_nm = [f, frames](int film, const V3d& p) {
            return f->thickness_nm(film, p, (*frames)[size_t(film)]);
        };
    }
    return fs;
}

namespace {

geometry::ClusterOptions cluster_options(const ClusterSettings& c) {
    geometry::ClusterOptions co;
    co.scale = c.scale;
    co.translation = c.position;
    co.pole_cell = c.pole;
    co.rotate4d_deg = c.rotate4d_deg;
    co.left_quaternion = c.quaternion;
    co.bodies_path = c.bodies;
    co.evolve = c.evolve;
    co.up = c.up;
    if (c.fit == "unit") co.fit = geometry::Placement::Fit::Unit;
    if (c.fit == "none") co.fit = geometry::Placement::Fit::None;
    co.evolve_timeout_s = c.evolve_timeout_s;
    return co;
}

/// Everything of build_scene after the cluster: tracer, environment, field, film frames.
void finish_scene(const SceneSettings& s, BuiltScene& b) {
    b.tracer = std::make_unique<ClusterTracer>(*b.cluster);
    b.environment = s.environment_type == "room" ? make_room(s.room) : make_latlong(s.latlong);
    b.field = std::make_unique<thickness::ThicknessField>(s.thickness);
}

geometry::Mat4 cluster_rotation(const ClusterSettings& c, const std::array<double, 6>& angles) {
    return geometry::left_multiplication(c.quaternion) * geometry::rotation4d_deg(angles);
}

}  // namespace

BuiltScene build_scene(const SceneSettings& s, const AnimationFrame& af) {
    PLATEAU_CHECK(af.reference && af.reference->cluster);
    const BuiltScene& ref = *af.reference;
    std::array<double, 6> angles = s.cluster.rotate4d_deg;
    for (size_t i = 0; i < 6; ++i) angles[i] += af.frame * af.rotate4d_per_frame_deg[i];
    geometry::ClusterOptions co = cluster_options(s.cluster);
    co.rotate4d_deg = angles;
    // Keep frame 0's placement: a fitted cluster would otherwise change size as it swirls.
    co.fit = geometry::Placement::Fit::None;
    co.scale = ref.cluster->placement().scale;
    co.translation = ref.cluster->placement().translation;
    BuiltScene b;
    b.cluster = geometry::make_cluster(s.cluster.spec, co);
    finish_scene(s, b);

    // Films by their pair of cells (stable under rotation) → frame-0 film.
    const auto* pf = dynamic_cast<const geometry::PolytopeCluster*>(b.cluster.get());
    const auto* p0 = dynamic_cast<const geometry::PolytopeCluster*>(ref.cluster.get());
    const size_t nf = b.cluster->film_count();
    b.reference_film.resize(nf);
    b.film_frames.resize(nf);
    if (pf && p0) {
        std::map<std::pair<int, int>, int> by_cells;
        const auto key = [](const geometry::PolytopeCluster& c, int film) {
            const auto [front, back] = c.film_regions(film);
            const int a = c.region_cells()[size_t(front)], d = c.region_cells()[size_t(back)];
            return std::pair{std::min(a, d), std::max(a, d)};
        };
        for (size_t f = 0; f < ref.cluster->film_count(); ++f) by_cells[key(*p0, int(f))] = int(f);
        for (size_t f = 0; f < nf; ++f) {
            const auto it = by_cells.find(key(*pf, int(f)));
            PLATEAU_CHECK(it != by_cells.end());
            b.reference_film[f] = it->second;
            b.film_frames[f] = ref.film_frames[size_t(it->second)];
        }
        // World point → S³ → undo this frame's rotation, redo frame 0's → world point of frame 0.
        const geometry::Mat4 back =
            cluster_rotation(s.cluster, s.cluster.rotate4d_deg) * cluster_rotation(s.cluster, angles).transposed();
        const geometry::Similarity place = b.cluster->placement();
        const V3d shift = s.thickness.up * (af.drift_per_frame * af.frame);
        b.to_material = [back, place, shift](const V3d& p) {
            const geometry::Vec4 x = geometry::inverse_stereographic(place.to_local(p));
            return place.to_world(geometry::stereographic((back * x).normalized())) + shift;
        };
    } else {
        // Rigid clusters (meshes, analytic bubbles) do not swirl; only the drift moves.
        PLATEAU_CHECK(nf == ref.cluster->film_count());
        for (size_t f = 0; f < nf; ++f) b.reference_film[f] = int(f);
        b.film_frames = ref.film_frames;
        const V3d shift = s.thickness.up * (af.drift_per_frame * af.frame);
        b.to_material = [shift](const V3d& p) { return p + shift; };
    }
    if (ref.drainage) {
        const auto t0 = std::chrono::steady_clock::now();
        b.drainage = ref.drainage;
        b.drainage_state = ref.drainage->solve(af.time_s.value_or(s.thickness.time_s));
        b.drainage_solve_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
    return b;
}

BuiltScene build_scene(const SceneSettings& s) {
    BuiltScene b;
    b.cluster = geometry::make_cluster(s.cluster.spec, cluster_options(s.cluster));
    finish_scene(s, b);
    for (size_t f = 0; f < b.cluster->film_count(); ++f)
        b.film_frames.push_back(thickness::bubble_frame(b.cluster->film_bubble_bounds(int(f)), s.thickness.up));
    if (s.thickness.model == thickness::ThicknessModel::Drainage) {
        const auto t0 = std::chrono::steady_clock::now();
        b.drainage = thickness::make_drainage_field(*b.cluster, s.thickness);
        b.drainage_state = b.drainage->solve(s.thickness.time_s);
        b.drainage_solve_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
    return b;
}

std::vector<io::ImageAttribute> render_metadata(const SceneSettings& s, const RenderResult& r) {
    const auto& rs = s.render;
    std::string shortcuts;
    const auto add = [&](const char* name, bool on) {
        shortcuts += std::string(shortcuts.empty() ? "" : ",") + name + "=" + (on ? "on" : "off");
    };
    for (const auto& sh : shortcut_table()) add(sh.name, rs.shortcuts.*sh.flag);
    return {
        {"plateau:version", std::string(PLATEAU_VERSION_STRING) + " (" + PLATEAU_GIT_DESCRIBE + ")"},
        {"plateau:scene", s.source},
        {"plateau:cluster", s.cluster.spec},
        {"plateau:scheme", r.scheme},
        {"plateau:nodes", int(r.nodes)},
        {"plateau:polarisation", std::string(rs.polarisation_tracked ? "tracked" : "averaged")},
        {"plateau:illuminant", s.illuminant},
        {"plateau:observer", s.observer},
        {"plateau:ior", s.ior},
        {"plateau:seed", std::to_string(rs.seed)},
        {"plateau:samples_per_pixel", rs.samples_per_pixel},
        {"plateau:pixel_filter", rs.filter.name()},
        {"plateau:adaptive_spp",
         rs.adaptive_spp > rs.samples_per_pixel
             ? std::to_string(rs.adaptive_spp) + " where display dE*ab " +
                   (rs.adaptive_test == AdaptiveTest::Contrast ? "to a neighbour" : "curvature") + " > " +
                   format_shortest(rs.adaptive_threshold) +
                   (rs.active_adaptive_step() ? ", in steps of " + std::to_string(rs.adaptive_step) : std::string()) +
                   (rs.adaptive_pool && rs.samples_per_pixel == 1 ? ", samples pooled" : std::string()) + " (" +
                   std::to_string(r.timings.refined_pixels) + " pixels, " + std::to_string(r.timings.refined_to_max) +
                   " to the maximum)"
             : std::string("off")},
        {"plateau:throughput_cutoff", rs.throughput_cutoff},
        {"plateau:shortcuts", shortcuts},
        {"plateau:thickness", thickness::format_thickness_params(s.thickness)},
        {"plateau:environment", r.environment},
        {"plateau:render_time_s", r.timings.render_s},
        {"plateau:setup_time_s", r.timings.setup_s},
        {"plateau:film_hits", std::to_string(r.timings.film_hits)},
        {"plateau:scene_json", s.canonical_json},
    };
}

}  // namespace plateau::render
