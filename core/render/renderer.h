// Plateau — the renderer: every film a camera ray crosses contributes its reflection of the
// environment and filters what lies behind it (docs/design.md §6, after Almgren & Sullivan 1990):
//
//   for the hits of the ray, sorted front to back:
//       L += τ ⊙ R ⊙ Env(reflected direction);   τ ⊙= T
//   L += τ ⊙ Env(ray direction)                       (no reflections of reflections)
//
// Spectral-path schemes carry one throughput per wavelength node (two with polarisation
// tracked: s and p), so nested films compose exactly per wavelength. Light is carried relative
// to the scheme's illuminant S: node k carries L(λ_k)/S(λ_k), and XYZ = Σ_k w_k L_k with the
// scheme's weights (which contain S). RGB schemes (rgb1, rgb2, rgbK) follow the paper instead:
// their nodes carry the light's white-balanced RGB channel, so lights and backgrounds are exact
// and only the films are sampled at the scheme's wavelengths. Per-film schemes composite white-balanced linear-sRGB
// factors instead. Output XYZ is in the environment's units (a D65 emitter of scale 1 has Y = 1).
//
// Determinism: every pixel is computed on its own from (seed, pixel, sample) with a fixed
// order of operations, so the image is bit-identical for any thread count.
#pragma once

#include <Imath/ImathVec.h>

#include <algorithm>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "render/aov.h"
#include "render/camera.h"
#include "render/environment.h"
#include "render/pixel_samples.h"
#include "render/ray_tracer.h"
#include "spectral/scheme.h"

namespace plateau::render {

/// Shortcuts of docs/design.md §7; each is switchable so that its cost and its error can be
/// measured (`plateau study images --shortcuts`, docs/render.md).
struct Shortcuts {
    bool skip_misses = true;          ///< rays that hit no film never touch spectral code
    bool early_termination = true;    ///< stop a ray when every throughput < throughput_cutoff
    bool single_polarisation = true;  ///< averaged polarisation: one s/p average per node
    bool recurrence = true;           ///< cosine recurrence for nodes even in wavenumber
    bool skip_unused_aovs = true;     ///< AOVs not asked for are not computed
};

/// The shortcuts by name: the scene keys render.shortcuts.NAME, the EXR header, the studies.
struct ShortcutInfo {
    const char* name;
    bool Shortcuts::*flag;
    /// What switching it on changes in the image (docs/design.md §7 gives the argument).
    const char* effect;
};
const std::vector<ShortcutInfo>& shortcut_table();

/// Where the adaptive pass refines, from the first-pass colours of a pixel and its neighbours
/// (render/renderer.cpp, docs/render.md "Anti-aliasing").
enum class AdaptiveTest {
    Curvature,  ///< the second difference along the row or the column exceeds the threshold
    Contrast,   ///< the colour differs from one of the 4 neighbours by more than the threshold
};
const char* adaptive_test_name(AdaptiveTest t);

struct RenderSettings {
    bool polarisation_tracked = false;
    double throughput_cutoff = 1e-4;
    /// Anti-aliasing (render/pixel_samples.h): samples per pixel of the first pass, the
    /// reconstruction filter, and adaptive refinement up to `adaptive_spp` samples where the
    /// pixel's samples differ, or its neighbourhood passes `adaptive_test`, by more than
    /// `adaptive_threshold` (lab_distance of display_lab colours), in two steps when
    /// `adaptive_step` lies between:
    /// `adaptive_step` samples first, the rest only where those differ by more than the threshold.
    /// A one-sample first pass is the pixel centre; a refined pixel then drops it for
    /// `adaptive_spp` filter samples. One sample without refinement: no anti-aliasing.
    /// The defaults are the scene files' (render/scene_file.cpp, docs/render.md).
    int samples_per_pixel = 1;
    PixelFilter filter;
    int adaptive_spp = 8;
    int adaptive_step = 0;
    double adaptive_threshold = 12.0;
    AdaptiveTest adaptive_test = AdaptiveTest::Curvature;
    /// With a centre first pass: each refined pixel is estimated from its own samples and those
    /// of the refined pixels near it (render/renderer.cpp, pass 3); off = its own samples only.
    bool adaptive_pool = true;
    /// adaptive_step when it is in use (between spp and adaptive_spp), else 0.
    int active_adaptive_step() const {
        return adaptive_step > samples_per_pixel && adaptive_step < adaptive_spp ? adaptive_step : 0;
    }
    int threads = 0;  ///< 0 = all cores
    std::uint64_t seed = 1;
    int max_hits = 256;
    Shortcuts shortcuts;
    bool progress = false;
    std::vector<std::string> aovs;  ///< AOV names (render/aov.h: thickness_nm, hits, depth, film_id, normal)
    bool spectral = false;          ///< keep per-node spectral radiance (spectral EXR)
    /// Distributed rendering: render only the tiles with TileGrid::owner(t, tile_ranks) ==
    /// tile_rank (the others stay zero). Every pixel is computed the same way whichever rank
    /// renders it.
    int tile_rank = 0, tile_ranks = 1;
};

/// The renderer's tile size and the tiles of an image (row-major), for distributed rendering.
inline constexpr int kRenderTile = 16;
/// Distributed rendering hands out square blocks of this many tiles a side (64 × 64 pixels):
/// anti-aliasing reads a few pixels beyond a rank's own (the adaptive test's neighbours, the
/// pooled samples), which a rank re-traces, and large blocks keep that margin small.
inline constexpr int kOwnerBlockTiles = 4;
struct TileGrid {
    int width, height, tiles_x, tiles_y;
    explicit TileGrid(int w, int h)
        : width(w),
          height(h),
          tiles_x((w + kRenderTile - 1) / kRenderTile),
          tiles_y((h + kRenderTile - 1) / kRenderTile) {}
    long count() const { return long(tiles_x) * tiles_y; }
    /// Blocks of kOwnerBlockTiles × kOwnerBlockTiles tiles, row by row (the last ones clipped).
    long blocks_x() const { return (tiles_x + kOwnerBlockTiles - 1) / kOwnerBlockTiles; }
    long block_count() const { return blocks_x() * ((tiles_y + kOwnerBlockTiles - 1) / kOwnerBlockTiles); }
    /// The rank (of `ranks`) that renders block b: round-robin.
    int block_owner(long b, int ranks) const { return ranks <= 1 ? 0 : int(b % ranks); }
    /// The rank (of `ranks`) that renders tile t: its block's.
    int owner(long t, int ranks) const {
        return block_owner((t / tiles_x) / kOwnerBlockTiles * blocks_x() + (t % tiles_x) / kOwnerBlockTiles, ranks);
    }
    /// The tile holding pixel p.
    long tile_of(size_t p) const {
        return long(p / size_t(width)) / kRenderTile * tiles_x + long(p % size_t(width)) / kRenderTile;
    }
    /// Calls f(pixel index) for every pixel of tile t, row by row.
    template <class F>
    void for_each_pixel(long t, F&& f) const {
        const int tx = int(t % tiles_x), ty = int(t / tiles_x);
        for (int y = ty * kRenderTile; y < std::min(height, (ty + 1) * kRenderTile); ++y)
            for (int x = tx * kRenderTile; x < std::min(width, (tx + 1) * kRenderTile); ++x)
                f(size_t(y) * size_t(width) + size_t(x));
    }
};

/// What the renderer needs of a scene.
struct FilmScene {
    const RayTracer* tracer = nullptr;
    const Environment* environment = nullptr;
    /// Film thickness in nm at a point of a film (evaluated only at hit points).
    std::function<double(int film, const Imath::V3d& position)> thickness_nm;
};

struct RenderTimings {
    double setup_s = 0, render_s = 0;
    long long rays = 0, film_hits = 0, terminated_early = 0;
    long long refined_pixels = 0;  ///< pixels that took the adaptive second pass
    long long refined_to_max = 0;  ///< of those, the pixels that went on to adaptive_spp samples
    /// Rays traced again for another rank's pixels (tile_ranks > 1): the first pass and the
    /// refinement of its refined pixels near this rank's tiles, which pooling reads. Not in `rays`.
    long long halo_rays = 0;
    /// The counts above, for code that adds up renders (stereo eyes, MPI ranks) counter by counter.
    static constexpr long long RenderTimings::*kCounts[] = {
        &RenderTimings::rays,           &RenderTimings::film_hits,      &RenderTimings::terminated_early,
        &RenderTimings::refined_pixels, &RenderTimings::refined_to_max, &RenderTimings::halo_rays};
};

struct RenderResult {
    int width = 0, height = 0;
    std::vector<float> xyz;  ///< 3 per pixel, CIE XYZ in environment units
    /// Requested AOVs, one plane per name (normal: 3 planes "normal.X/Y/Z").
    std::vector<std::pair<std::string, std::vector<float>>> aovs;
    std::vector<double> spectral_lambda_nm;  ///< nodes of `spectral`, if kept
    std::vector<float> spectral;             ///< per pixel, per node radiance (D65-relative units)
    RenderTimings timings;
    std::string scheme, environment;
    size_t nodes = 0;
};

/// The AOVs a render computes, in channel order: those asked for, or every one without
/// skip_unused_aovs (names are not checked here: render_image refuses unknown ones).
std::vector<Aov> computed_aovs(const RenderSettings& settings);

RenderResult render_image(const CameraSettings& camera, const FilmScene& scene, const spectral::Scheme& scheme,
                          const RenderSettings& settings);

}  // namespace plateau::render
