// The renderer against closed forms: one film reproduces the chart, K films the product
// formula; determinism across thread counts; AOVs and the EXR layout.
#include "render/renderer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <memory>
#include <numbers>
#include <utility>

#include "colour/colorimetry.h"
#include "common/error.h"
#include "io/image_io.h"
#include "optics/thin_film.h"
#include "render/output.h"
#include "spectral/chart.h"

using namespace plateau;
using namespace plateau::render;
using Imath::V3d;

namespace {

// Planes z = z_j (films j), infinite, normal +z.
class Planes : public AnalyticFilms {
public:
    std::vector<double> z;
    size_t count() const override { return z.size(); }
    Imath::Box3d bounds(size_t i) const override { return {V3d(-1e3, -1e3, z[i] - 1e-3), V3d(1e3, 1e3, z[i] + 1e-3)}; }
    int intersect(size_t i, const V3d& o, const V3d& d, double tmin, double tmax, SurfaceHit out[2]) const override {
        if (d.z == 0) return 0;
        const double t = (z[i] - o.z) / d.z;
        if (!(t > tmin && t < tmax)) return 0;
        out[0].t = t;
        out[0].position = o + d * t;
        out[0].normal = V3d(0, 0, 1);
        out[0].film = int(i);
        return 1;
    }
};

// Daylight (D65, luminance 1) from every direction with d.z > 0, black elsewhere: a film seen
// from +z reflects daylight and transmits black.
class HalfSky : public Environment {
public:
    HalfSky() {
        std::vector<double> v;
        for (int l = 360; l <= 830; ++l) v.push_back(colour::Illuminant::D65()(l));
        m_emitters = {{"sky", colour::TabulatedSpectrum({360, 830, 1}, v)}};
    }
    EnvSample lookup(const V3d&, const V3d& d) const override {
        EnvSample s;
        s.count = 1;
        s.weight[0] = d.z > 0 ? 1.0f : 0.0f;
        return s;
    }
    std::string describe() const override { return "half sky"; }
};

CameraSettings looking_down_z(double angle_deg, int w = 4, int h = 4) {
    CameraSettings c;
    const double a = angle_deg * std::numbers::pi / 180;
    c.position = V3d(0, -10 * std::sin(a), 10 * std::cos(a));
    c.look_at = V3d(0, 0, 0);
    c.up = std::abs(angle_deg) < 1e-9 ? V3d(0, 1, 0) : V3d(0, 0, 1);
    c.fov_deg = 1e-3;  // a near-parallel bundle: every pixel sees the film at the same angle
    c.width = w;
    c.height = h;
    return c;
}

}  // namespace

TEST(Renderer, SingleFilmReproducesTheChartColour) {
    Planes planes;
    planes.z = {0};
    RayTracer tracer(&planes, nullptr);
    HalfSky sky;
    for (double d_nm : {120.0, 333.0, 870.0})
        for (double angle : {0.0, 40.0}) {
            FilmScene scene{&tracer, &sky, [&](int, const V3d&) { return d_nm; }};
            spectral::SchemeOptions o;
            auto full = spectral::make_scheme("full", o);
            const RenderResult r = render_image(looking_down_z(angle), scene, *full, {});
            const auto chart = spectral::compute_chart({"full"}, {d_nm}, {angle}, o);
            const colour::XYZ want = chart.rows[0].samples[0].R;
            EXPECT_NEAR(r.xyz[0], want.x, 2e-6) << d_nm << " nm at " << angle;
            EXPECT_NEAR(r.xyz[1], want.y, 2e-6);
            EXPECT_NEAR(r.xyz[2], want.z, 2e-6);
        }
}

TEST(Renderer, KFlatFilmsEqualTheProductFormula) {
    // L(λ) = Σ_j (Π_{i<j} T_i) R_j E_sky(λ) with the sky seen in every reflection and black
    // behind; the unpolarised throughput multiplies the s/p averages (render.polarisation =
    // averaged), or s and p separately (tracked).
    Planes planes;
    planes.z = {0, -1, -2, -3};
    const double thick[4] = {150, 420, 610, 980};
    RayTracer tracer(&planes, nullptr);
    HalfSky sky;
    FilmScene scene{&tracer, &sky, [&](int f, const V3d&) { return thick[f]; }};
    spectral::SchemeOptions o;
    auto full = spectral::make_scheme("full", o);
    const auto* path = spectral::as_spectral_path(*full);
    const double angle = 35, ci = std::cos(angle * std::numbers::pi / 180);
    for (bool tracked : {false, true}) {
        colour::XYZ want(0, 0, 0);
        for (size_t k = 0; k < path->nodes_nm().size(); ++k) {
            const double l = path->nodes_nm()[k];
            double L = 0, tau = 1, ts = 1, tp = 1;
            for (double d : thick) {
                const auto rt = optics::thin_film(d, ci, 1.33, l);
                if (tracked) {
                    L += 0.5 * (ts * rt.Rs + tp * rt.Rp);
                    ts *= rt.Ts, tp *= rt.Tp;
                } else {
                    L += tau * rt.R();
                    tau *= rt.T();
                }
            }
            want += path->weights()[k] * L;  // E_sky/S = 1 at every node
        }
        RenderSettings rs;
        rs.polarisation_tracked = tracked;
        const RenderResult r = render_image(looking_down_z(angle), scene, *full, rs);
        EXPECT_NEAR(r.xyz[0], want.x, 5e-6) << tracked;
        EXPECT_NEAR(r.xyz[1], want.y, 5e-6);
        EXPECT_NEAR(r.xyz[2], want.z, 5e-6);
    }
}

TEST(Renderer, IsBitIdenticalForAnyThreadCount) {
    Planes planes;
    planes.z = {0, -0.5};
    RayTracer tracer(&planes, nullptr);
    HalfSky sky;
    FilmScene scene{&tracer, &sky, [](int f, const V3d& p) { return 200 + 300 * f + 100 * std::sin(3 * p.x + p.y); }};
    CameraSettings cam;
    cam.position = V3d(0.3, -2, 3);
    cam.look_at = V3d(0, 0, 0);
    cam.up = V3d(0, 0, 1);
    cam.fov_deg = 50;
    cam.width = 67, cam.height = 41;
    for (const char* spec : {"full", "rgb2", "hero4"}) {
        auto s = spectral::make_scheme(spec, {});
        RenderSettings one, two;
        one.threads = 1, two.threads = 2;
        one.samples_per_pixel = two.samples_per_pixel = 2;
        const auto a = render_image(cam, scene, *s, one), b = render_image(cam, scene, *s, two);
        ASSERT_EQ(a.xyz.size(), b.xyz.size());
        EXPECT_EQ(0, std::memcmp(a.xyz.data(), b.xyz.data(), a.xyz.size() * sizeof(float))) << spec;
    }
}

// Two films seen low over the horizon (a hard edge of the sky), their thickness varying fast:
// some pixels need anti-aliasing, most do not.
struct HorizonScene {
    HorizonScene() = default;
    HorizonScene(const HorizonScene&) = delete;  // the tracer and the scene point at members
    static Planes two_planes() {
        Planes p;
        p.z = {0, -0.5};
        return p;
    }
    Planes planes = two_planes();
    RayTracer tracer{&planes, nullptr};
    HalfSky sky;
    FilmScene scene{&tracer, &sky, [](int f, const V3d& p) { return 200 + 300 * f + 100 * std::sin(9 * p.x + p.y); }};
    CameraSettings cam = [] {
        CameraSettings c;
        c.position = V3d(0.3, -2, 0.4);
        c.look_at = V3d(0, 0, 0);
        c.up = V3d(0, 0, 1);
        c.fov_deg = 60;
        c.width = 50, c.height = 37;
        return c;
    }();
};

// Anti-aliasing (render/pixel_samples.h): the adaptive pass decides from first-pass values only,
// and the pooled pass re-traces the refined pixels of other ranks it reads, so splitting the image
// into blocks of tiles across ranks renders every pixel the same, spectra included.
TEST(AntiAliasing, AdaptiveImageIsBitIdenticalForAnyTileSplit) {
    HorizonScene h;
    h.cam.width = 150, h.cam.height = 100;  // 3 × 2 blocks of 64 × 64: each rank borders the others
    const FilmScene& scene = h.scene;
    const CameraSettings& cam = h.cam;
    auto s = spectral::make_scheme("uniform8", {});
    // The defaults (the centre, refined, pooled), two steps, own samples only, a 2-sample first
    // pass, and the pooled spectra.
    RenderSettings dflt, stepped, own, two, spectra;
    stepped.adaptive_step = 4;
    own.adaptive_pool = false;
    two.samples_per_pixel = 2;
    spectra.spectral = true;
    for (const RenderSettings& whole : {dflt, stepped, own, two, spectra}) {
        ASSERT_GT(whole.adaptive_spp, whole.samples_per_pixel);
        const auto a = render_image(cam, scene, *s, whole);
        EXPECT_GT(a.timings.refined_pixels, 0);
        EXPECT_LT(a.timings.refined_pixels, long(cam.width) * cam.height);
        const TileGrid grid(cam.width, cam.height);
        const size_t n = a.spectral_lambda_nm.size();
        long long refined = 0, refined_to_max = 0, rays = 0;  // summed over the ranks
        for (int rank = 0; rank < 3; ++rank) {
            RenderSettings part = whole;
            part.tile_rank = rank, part.tile_ranks = 3;
            part.threads = 1 + rank % 2;
            const auto b = render_image(cam, scene, *s, part);
            refined += b.timings.refined_pixels, refined_to_max += b.timings.refined_to_max, rays += b.timings.rays;
            long checked = 0;
            for (long t = 0; t < grid.count(); ++t)
                if (grid.owner(t, 3) == rank)
                    grid.for_each_pixel(t, [&](size_t p) {
                        ++checked;
                        EXPECT_EQ(0, std::memcmp(&a.xyz[3 * p], &b.xyz[3 * p], 3 * sizeof(float)))
                            << whole.samples_per_pixel << "+" << whole.adaptive_step << " pool " << whole.adaptive_pool
                            << " rank " << rank << " pixel " << p;
                        if (n) {
                            EXPECT_EQ(0, std::memcmp(&a.spectral[n * p], &b.spectral[n * p], n * sizeof(float))) << p;
                        }
                    });
            EXPECT_GT(checked, 0) << rank;
        }
        // Each rank counts its own pixels' work (on its threads), so the counts add up to the
        // whole image's.
        EXPECT_EQ(refined, a.timings.refined_pixels);
        EXPECT_EQ(refined_to_max, a.timings.refined_to_max);
        EXPECT_EQ(rays, a.timings.rays);
    }
}

// With one first-pass sample a pixel the adaptive test leaves alone is exactly its centre (the
// image without anti-aliasing); every refined pixel takes adaptive_spp samples when there is no
// step; with two steps the same pixels are refined, at most as many go to the maximum, and
// fewer rays are traced.
TEST(AntiAliasing, UnrefinedPixelsAreTheirCentresAndStepsRefineNoMore) {
    const HorizonScene h;
    const FilmScene& scene = h.scene;
    const CameraSettings& cam = h.cam;
    auto s = spectral::make_scheme("uniform8", {});
    RenderSettings dflt, centres, stepped;
    centres.adaptive_spp = 0;
    stepped.adaptive_step = 4;
    const auto a = render_image(cam, scene, *s, dflt), c = render_image(cam, scene, *s, centres),
               st = render_image(cam, scene, *s, stepped);
    long same = 0;
    for (size_t p = 0; p < a.xyz.size() / 3; ++p) same += std::memcmp(&a.xyz[3 * p], &c.xyz[3 * p], 12) == 0;
    EXPECT_GE(same, long(a.xyz.size() / 3) - a.timings.refined_pixels);
    EXPECT_GT(a.timings.refined_pixels, 0);
    EXPECT_EQ(a.timings.refined_to_max, a.timings.refined_pixels);   // no step: all go to 16
    EXPECT_EQ(st.timings.refined_pixels, a.timings.refined_pixels);  // the same first-pass test
    EXPECT_LE(st.timings.refined_to_max, st.timings.refined_pixels);
    EXPECT_LT(st.timings.rays, a.timings.rays);
}

// One film seen obliquely against the half sky, its thickness a fast sine pattern: colour
// varies within pixels over most of the image.
struct SineFilm {
    SineFilm(int width, int height) {
        cam.position = V3d(0.2, -2, 0.5);
        cam.look_at = V3d(0, 0, 0);
        cam.up = V3d(0, 0, 1);
        cam.fov_deg = 60;
        cam.width = width, cam.height = height;
    }
    SineFilm(const SineFilm&) = delete;  // the tracer and the scene point at members
    static Planes one_plane() {
        Planes p;
        p.z = {0};
        return p;
    }
    Planes planes = one_plane();  // before the tracer, which builds from it
    RayTracer tracer{&planes, nullptr};
    HalfSky sky;
    FilmScene scene{&tracer, &sky,
                    [](int, const V3d& p) { return 300 + 250 * std::sin(40 * p.x) * std::cos(30 * p.y); }};
    CameraSettings cam;
};

// The sub-pixel samples converge: against a 256-sample reference with the same filter, the
// default (the centre, refined to 8 pooled filter samples where neighbours differ) is much closer than
// the pixel centres. A box filter
// over a pixel is its average radiance (Pharr, Jakob & Humphreys, PBR 4th ed., §8.8), which
// Owen-scrambled Sobol points integrate at O(N^-3/4) or better for a piecewise smooth image
// with edges (Owen, "Scrambled net variance for integrals of smooth functions", Ann. Stat. 1997).
TEST(AntiAliasing, DefaultSamplesConvergeTowardsTheManySampleReference) {
    SineFilm f(48, 32);
    const FilmScene& scene = f.scene;
    const CameraSettings& cam = f.cam;
    auto s = spectral::make_scheme("uniform8", {});
    RenderSettings ref, centre, dflt;
    ref.samples_per_pixel = 256, ref.adaptive_spp = 0;
    centre.samples_per_pixel = 1, centre.adaptive_spp = 0;
    ref.filter = centre.filter = dflt.filter = PixelFilter::parse("box", "test");
    const auto r = render_image(cam, scene, *s, ref), c = render_image(cam, scene, *s, centre),
               d = render_image(cam, scene, *s, dflt);
    double err_c = 0, err_d = 0;
    for (size_t i = 1; i < r.xyz.size(); i += 3) {
        err_c += std::abs(double(c.xyz[i]) - r.xyz[i]);
        err_d += std::abs(double(d.xyz[i]) - r.xyz[i]);
    }
    EXPECT_GT(err_c, 0);
    EXPECT_LT(err_d, 0.35 * err_c) << err_d << " vs " << err_c;
}

// Pooling: a refined pixel's samples also estimate its refined neighbours' pixels (their filters
// overlap), each weighted by the balance heuristic over the refined pixels that could have drawn
// it (Veach & Guibas, SIGGRAPH 1995: unbiased whenever the pixel's own density covers its
// filter). Against a 256-sample reference with the same filter, 8 pooled samples per refined pixel
// come closer than 8 of its own, and unrefined pixels stay their centres either way.
TEST(AntiAliasing, PooledSamplesAreCloserToTheReferenceThanOwnSamples) {
    SineFilm f(64, 40);
    const FilmScene& scene = f.scene;
    const CameraSettings& cam = f.cam;
    auto s = spectral::make_scheme("uniform8", {});
    RenderSettings ref, pooled, own;
    ref.samples_per_pixel = 256, ref.adaptive_spp = 0;
    pooled.adaptive_spp = own.adaptive_spp = 8;
    pooled.adaptive_threshold = own.adaptive_threshold = 2;  // refine most of the image
    own.adaptive_pool = false;
    const auto r = render_image(cam, scene, *s, ref), a = render_image(cam, scene, *s, pooled),
               b = render_image(cam, scene, *s, own);
    ASSERT_EQ(a.timings.refined_pixels, b.timings.refined_pixels);
    ASSERT_GT(a.timings.refined_pixels, long(cam.width) * cam.height / 2);
    double err_a = 0, err_b = 0;
    long same = 0;
    for (size_t i = 1; i < r.xyz.size(); i += 3) {
        err_a += std::abs(double(a.xyz[i]) - r.xyz[i]);
        err_b += std::abs(double(b.xyz[i]) - r.xyz[i]);
        same += a.xyz[i] == b.xyz[i];
    }
    EXPECT_LT(err_a, 0.8 * err_b) << err_a << " vs " << err_b;
    EXPECT_GE(same, long(cam.width) * cam.height - a.timings.refined_pixels);
}

// A daylight sky whose display lightness L* (render/pixel_samples.h: CIELAB of XYZ/(1 + Y)) is
// linear in u = d.x / d.y, which a pinhole camera looking along +y maps linearly to the pixel
// column; with `step`, L* jumps by 30 where u > 0.02.
class RampSky : public Environment {
public:
    explicit RampSky(bool step) : m_step(step) {
        std::vector<double> v;
        for (int l = 360; l <= 830; ++l) v.push_back(colour::Illuminant::D65()(l));
        m_emitters = {{"sky", colour::TabulatedSpectrum({360, 830, 1}, v)}};
    }
    EnvSample lookup(const V3d&, const V3d& d) const override {
        const double u = d.x / d.y, L = 40 + 70 * u + (m_step && u > 0.02 ? 30 : 0);
        const double yd = std::pow((L + 16) / 116, 3);  // CIE 1976 L* inverted (L* > 8)
        EnvSample s;
        s.count = 1;
        s.weight[0] = float(yd / (1 - yd));  // undo the display compression Y/(1 + Y)
        return s;
    }
    std::string describe() const override { return "ramp sky"; }

private:
    bool m_step;
};

// The curvature test leaves a linear ramp to its pixel centres (a symmetric filter's mean over a
// linear function is its value at the centre), where the contrast test refines every pixel of a
// ramp steeper than the threshold; both refine the two columns beside a step (for a step between
// two pixels the second difference equals the step).
TEST(AntiAliasing, CurvatureTestRefinesStepsButNotLinearRamps) {
    Planes none;
    RayTracer tracer(&none, nullptr);
    CameraSettings cam;
    cam.position = V3d(0, 0, 0);
    cam.look_at = V3d(0, 1, 0);
    cam.up = V3d(0, 0, 1);
    cam.fov_deg = 10;  // vertical; u from −0.29 to 0.29: L* 20 to 60, 2 per column
    cam.width = 20, cam.height = 6;
    auto s = spectral::make_scheme("uniform16", {});
    RenderSettings curvature, contrast;
    curvature.adaptive_threshold = contrast.adaptive_threshold = 1;
    contrast.adaptive_test = AdaptiveTest::Contrast;
    const long npix = long(cam.width) * cam.height;
    for (bool step : {false, true}) {
        const RampSky sky(step);
        const FilmScene scene{&tracer, &sky, [](int, const V3d&) { return 300.0; }};
        const auto a = render_image(cam, scene, *s, curvature), b = render_image(cam, scene, *s, contrast);
        EXPECT_EQ(b.timings.refined_pixels, npix) << step;
        EXPECT_EQ(a.timings.refined_pixels, step ? 2 * cam.height : 0);
    }
}

TEST(Renderer, SkippingMissesChangesNothing) {
    Planes planes;
    planes.z = {0};
    RayTracer tracer(&planes, nullptr);
    auto room = make_room(RoomSettings::defaults());
    FilmScene scene{&tracer, room.get(), [](int, const V3d&) { return 300.0; }};
    CameraSettings cam;
    cam.position = V3d(0, 3, 0.5);  // looking along the plane: half the rays miss it
    cam.look_at = V3d(0, 0, 0.2);
    cam.width = 24, cam.height = 16;
    auto s = spectral::make_scheme("uniform41", {});
    RenderSettings on, off;
    off.shortcuts.skip_misses = false;
    const auto a = render_image(cam, scene, *s, on), b = render_image(cam, scene, *s, off);
    for (size_t i = 0; i < a.xyz.size(); ++i) EXPECT_NEAR(a.xyz[i], b.xyz[i], 1e-6 * (1 + std::abs(b.xyz[i])));
}

TEST(Renderer, AovsAndSpectralChannelsHaveTheDocumentedNames) {
    Planes planes;
    planes.z = {0, -1};
    RayTracer tracer(&planes, nullptr);
    HalfSky sky;
    FilmScene scene{&tracer, &sky, [](int f, const V3d&) { return 250.0 + f; }};
    auto s = spectral::make_scheme("uniform5", {});
    RenderSettings rs;
    rs.aovs = {"thickness_nm", "hits", "depth", "film_id", "normal"};
    rs.spectral = true;
    const auto r = render_image(looking_down_z(0), scene, *s, rs);
    const auto img = render_exr_image(r, "lin_rec709", {{"plateau:scheme", std::string("uniform5")}});
    const std::vector<std::string> expect = {"R",
                                             "G",
                                             "B",
                                             "thickness_nm",
                                             "hits",
                                             "depth",
                                             "film_id",
                                             "normal.X",
                                             "normal.Y",
                                             "normal.Z",
                                             "S0.380,000000nm",
                                             "S0.480,000000nm",
                                             "S0.580,000000nm",
                                             "S0.680,000000nm",
                                             "S0.780,000000nm"};
    EXPECT_EQ(img.channels, expect);
    EXPECT_EQ(img.at(0, 0, img.channel_index("hits")), 2.0f);
    EXPECT_EQ(img.at(0, 0, img.channel_index("film_id")), 0.0f);
    EXPECT_EQ(img.at(0, 0, img.channel_index("thickness_nm")), 250.0f);
    EXPECT_NEAR(img.at(0, 0, img.channel_index("depth")), 10.0f, 1e-4);
    EXPECT_EQ(spectral_channel_name(550.5), "S0.550,500000nm");
    // Unknown AOVs are an error naming the AOV.
    rs.aovs = {"albedo"};
    EXPECT_THROW(render_image(looking_down_z(0), scene, *s, rs), Error);
}

TEST(RenderOutput, WritesThroughATemporaryFileAndLeavesNothingOnFailure) {
    Planes planes;
    planes.z = {0};
    RayTracer tracer(&planes, nullptr);
    HalfSky sky;
    FilmScene scene{&tracer, &sky, [](int, const V3d&) { return 300.0; }};
    auto s = spectral::make_scheme("rgb2", {});
    const auto r = render_image(looking_down_z(0, 8, 8), scene, *s, {});
    namespace fs = std::filesystem;
    const fs::path dir = fs::temp_directory_path() / ("plateau_render_out_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    OutputSettings o;
    o.exr = (dir / "a.exr").string();
    o.png = (dir / "a.png").string();
    o.ocio = (dir / "plateau.ocio").string();
    write_render_outputs(r, o, {});
    EXPECT_TRUE(fs::exists(o.exr) && fs::exists(o.png) && fs::exists(o.ocio));
    for (const auto& e : fs::directory_iterator(dir))
        EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos);
    o.exr = (dir / "missing" / "b.exr").string();
    o.png.clear(), o.ocio.clear();
    EXPECT_THROW(write_render_outputs(r, o, {}), Error);
    EXPECT_FALSE(fs::exists(dir / "missing"));
}

TEST(RenderOutput, ConsumingTheResultWritesTheSameFilesAsKeepingIt) {
    // write_render_outputs(RenderResult&&) converts the XYZ plane in place; the files must be
    // those of the copying overload, pixel for pixel, in both EXR colour spaces.
    Planes planes;
    planes.z = {0, -1};
    RayTracer tracer(&planes, nullptr);
    HalfSky sky;
    FilmScene scene{&tracer, &sky, [](int f, const V3d& p) { return 250.0 + 40.0 * f + 30.0 * p.x; }};
    auto s = spectral::make_scheme("uniform5", {});
    RenderSettings rs;
    rs.aovs = {"thickness_nm", "hits"};
    const auto r = render_image(looking_down_z(0, 24, 16), scene, *s, rs);
    namespace fs = std::filesystem;
    const fs::path dir = fs::temp_directory_path() / ("plateau_render_move_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    for (const char* colorspace : {"lin_rec709", "ACEScg"}) {
        const auto files = [&](const char* name) {
            OutputSettings o;
            o.colorspace = colorspace;
            o.exr = (dir / (std::string(name) + ".exr")).string();
            o.png = (dir / (std::string(name) + ".png")).string();
            return o;
        };
        const OutputSettings kept = files("kept"), moved = files("moved");
        const double e1 = write_render_outputs(r, kept, {});
        RenderResult consumed = r;
        const double e2 = write_render_outputs(std::move(consumed), moved, {});
        EXPECT_EQ(e1, e2);
        // In place only when linear Rec.709 is the one colour space written.
        EXPECT_EQ(consumed.xyz.empty(), std::string(colorspace) == "lin_rec709") << colorspace;
        for (const auto& [a, b] : {std::pair{kept.exr, moved.exr}, std::pair{kept.png, moved.png}}) {
            const auto ia = io::read_image(a), ib = io::read_image(b);
            ASSERT_EQ(ia.channels, ib.channels) << a;
            EXPECT_EQ(ia.pixels, ib.pixels) << colorspace << " " << a;
        }
    }
    fs::remove_all(dir);
}

TEST(RenderOutput, DefaultPrecisionStoresColourAndNormalsHalfThicknessDepthAndSpectraFloat) {
    // Half floats (IEEE 754-2008 binary16, 11 significant bits) would round a 1 µm thickness to
    // 0.5 nm steps and a depth of 10 to 0.008: thickness_nm, depth and the spectral channels are
    // written as floats and read back exactly; colour within 2^-11 relative; film ids, whole
    // numbers up to 2^11 = 2048 in magnitude, are half and exact.
    const std::vector<std::string> all = {"R",       "G",        "B",        "thickness_nm", "hits",           "depth",
                                          "film_id", "normal.X", "normal.Y", "normal.Z",     "S0.380,000000nm"};
    EXPECT_EQ(default_half_channels(all),
              (std::vector<std::string>{"R", "G", "B", "hits", "normal.X", "normal.Y", "normal.Z"}));
    EXPECT_EQ(default_half_channels(all, true),
              (std::vector<std::string>{"R", "G", "B", "hits", "film_id", "normal.X", "normal.Y", "normal.Z"}));
    EXPECT_TRUE(whole_numbers_fit_half({-1, 0, 7, 2048}));
    EXPECT_FALSE(whole_numbers_fit_half({0, 2049}));  // 2049 = 2^11 + 1 needs 12 significant bits
    EXPECT_FALSE(whole_numbers_fit_half({0, 0.5f}));

    Planes planes;
    planes.z = {0, -1};
    RayTracer tracer(&planes, nullptr);
    HalfSky sky;
    FilmScene scene{&tracer, &sky, [](int f, const V3d&) { return 1234.567 + f; }};
    auto s = spectral::make_scheme("uniform5", {});
    RenderSettings rs;
    rs.aovs = {"thickness_nm", "depth", "film_id", "normal"};
    rs.spectral = true;
    const auto r = render_image(looking_down_z(0, 8, 8), scene, *s, rs);
    namespace fs = std::filesystem;
    const fs::path dir = fs::temp_directory_path() / ("plateau_render_prec_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    for (const char* precision : {"auto", "float"}) {
        OutputSettings o;
        o.exr = (dir / (std::string(precision) + ".exr")).string();
        o.precision = precision;
        write_render_outputs(r, o, {});
        const auto back = io::read_image(o.exr);
        const auto img = render_exr_image(r, "lin_rec709", {});
        int rounded = 0;
        for (const auto& name : img.channels) {
            const int a = img.channel_index(name), b = back.channel_index(name);
            ASSERT_GE(b, 0) << name;
            const bool half = std::string(precision) == "auto" && (name.size() == 1 || name.rfind("normal.", 0) == 0);
            for (int y = 0; y < 8; ++y)
                for (int x = 0; x < 8; ++x) {
                    const float v = img.at(x, y, a), w = back.at(x, y, b);
                    if (half) {
                        EXPECT_LE(std::abs(w - v), std::abs(v) * 0x1p-11f) << name;
                        rounded += w != v;
                    } else {
                        EXPECT_EQ(w, v) << precision << " " << name;
                    }
                }
        }
        if (std::string(precision) == "auto") {
            EXPECT_GT(rounded, 0);
        }
    }
    OutputSettings o;
    o.exr = (dir / "bad.exr").string();
    o.compression = "zip:12";
    EXPECT_THROW(write_render_outputs(r, o, {}), Error);
    EXPECT_FALSE(fs::exists(o.exr));
}

// --- the shortcuts of docs/design.md §7: bit-identical where exact, a stated bound where not ---

namespace {

// K flat films under the half sky, each with its own thickness pattern so that pixels differ.
struct FlatStack {
    Planes planes;
    std::unique_ptr<RayTracer> tracer;
    HalfSky sky;
    FilmScene scene;
    explicit FlatStack(int films) {
        for (int f = 0; f < films; ++f) planes.z.push_back(-0.05 * f);
        tracer = std::make_unique<RayTracer>(&planes, nullptr);
        scene = {tracer.get(), &sky,
                 [](int f, const V3d& p) { return 180.0 + 47.0 * f + 120.0 * std::sin(7 * p.x + 3 * f + 5 * p.y); }};
    }
};

CameraSettings oblique(double angle_deg, double fov_deg, int w, int h) {
    CameraSettings c = looking_down_z(angle_deg, w, h);
    c.fov_deg = fov_deg;
    return c;
}

bool same_bits(const std::vector<float>& a, const std::vector<float>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

}  // namespace

TEST(Shortcuts, SkippingMissesAgreesToFloatRoundingAndGivesStochasticSchemesTheirExpectedValue) {
    // A miss sees the scheme's own integration of the light, in double; the traced ray forms the
    // same sum from float weights and float light (relative rounding 2⁻²⁴ each), so the two agree
    // to 2⁻²² of the value for deterministic schemes.
    Planes planes;
    planes.z = {0};
    RayTracer tracer(&planes, nullptr);
    auto room = make_room(RoomSettings::defaults());
    FilmScene scene{&tracer, room.get(), [](int, const V3d& p) { return 300.0 + 100 * p.x; }};
    CameraSettings cam;
    cam.position = V3d(0, 3, 0.5);  // looking along the plane: half the rays miss it
    cam.look_at = V3d(0, 0, 0.2);
    cam.width = 32, cam.height = 20;
    RenderSettings on, off;
    off.shortcuts.skip_misses = false;
    for (const char* spec : {"uniform41", "full", "rgb2", "wavenumber200", "lut", "fourier-table"}) {
        auto s = spectral::make_scheme(spec, {});
        const auto a = render_image(cam, scene, *s, on), b = render_image(cam, scene, *s, off);
        for (size_t i = 0; i < a.xyz.size(); ++i)
            EXPECT_NEAR(a.xyz[i], b.xyz[i], 0x1p-22 * std::abs(b.xyz[i]) + 1e-30) << spec << " " << i;
    }
    // hero4 draws its nodes from full's table with the weights of full, so the expected value of a
    // miss is full's integration: with the shortcut, misses are exactly full's misses.
    // Pixel centres only (no anti-aliasing), so a pixel is a miss exactly when its centre ray is.
    RenderSettings centres = on;
    centres.samples_per_pixel = 1, centres.adaptive_spp = 0;
    auto full = spectral::make_scheme("full", {}), hero = spectral::make_scheme("hero4", {});
    const auto f = render_image(cam, scene, *full, centres), h = render_image(cam, scene, *hero, centres);
    size_t misses = 0;
    for (size_t p = 0; p < f.xyz.size() / 3; ++p) {
        const V3d d = PinholeCamera(cam).direction(double(p % 32) + 0.5, double(p / 32) + 0.5);
        std::vector<SurfaceHit> hits;
        tracer.all_hits(cam.position, d, 1e-9, std::numeric_limits<double>::infinity(), hits);
        if (!hits.empty()) continue;
        ++misses;
        for (int c = 0; c < 3; ++c) EXPECT_EQ(f.xyz[3 * p + c], h.xyz[3 * p + c]) << p;
    }
    EXPECT_GT(misses, 100u);
}

TEST(Shortcuts, EarlyTerminationTriggersAndDropsAtMostTheCutoffTimesTheLight) {
    // Sixteen films seen at 80°: each reflects a large part of the light, so the throughput of
    // most rays falls below the cutoff 1e-4 inside the stack. What termination drops is what the
    // films behind would still have returned: per node τ ⊙ (Σ_j Π_{i<j} T_i R_j E_j + Π_i T_i E_b),
    // and since R + T = 1 for every film (no absorption), that is at most τ · max E < cutoff · max E.
    // Here the sky is D65 of luminance 1 (E/S = 1 at every node), so |ΔXYZ| ≤ cutoff · white.
    FlatStack stack(16);
    const CameraSettings cam = oblique(80, 4, 24, 16);
    const double cutoff = RenderSettings{}.throughput_cutoff;
    ASSERT_EQ(cutoff, 1e-4);
    const colour::XYZ white = colour::Colorimeter(colour::Observer::CIE1931_2deg, colour::Illuminant::D65()).white();
    for (const char* spec : {"full", "uniform16", "rgb2", "wavenumber200", "lut"})
        for (bool tracked : {false, true}) {
            auto s = spectral::make_scheme(spec, {});
            RenderSettings on, off;
            on.polarisation_tracked = off.polarisation_tracked = tracked;
            off.shortcuts.early_termination = false;
            const auto a = render_image(cam, stack.scene, *s, on), b = render_image(cam, stack.scene, *s, off);
            EXPECT_GT(a.timings.terminated_early, a.timings.rays / 8) << spec << " tracked " << tracked;
            EXPECT_EQ(b.timings.terminated_early, 0);
            double worst = 0;
            for (size_t p = 0; p < a.xyz.size() / 3; ++p)
                for (int c = 0; c < 3; ++c) {
                    const double err = double(b.xyz[3 * p + c]) - double(a.xyz[3 * p + c]);
                    // Dropped light is never negative (up to the float rounding of the sums).
                    EXPECT_GE(err, -1e-6 * std::abs(b.xyz[3 * p + c])) << spec;
                    EXPECT_LE(err, cutoff * white[c] * (1 + 1e-6)) << spec << " tracked " << tracked << " pixel " << p;
                    worst = std::max(worst, err / white[c]);
                }
            EXPECT_GT(worst, 0.0) << spec << ": termination triggered but dropped nothing";
        }
}

TEST(Shortcuts, SinglePolarisationIsBitIdentical) {
    // Averaged, the kernel's s/p mean 0.5 (Rs + Rp) is the mean the accumulator would form.
    FlatStack stack(4);
    for (double angle : {0.0, 35.0, 70.0})
        for (const char* spec : {"full", "uniform16", "wavenumber200", "rgb2", "hero4", "lut"})
            for (bool tracked : {false, true}) {
                auto s = spectral::make_scheme(spec, {});
                RenderSettings on, off;
                on.polarisation_tracked = off.polarisation_tracked = tracked;
                off.shortcuts.single_polarisation = false;
                const auto cam = oblique(angle, 6, 12, 8);
                EXPECT_TRUE(
                    same_bits(render_image(cam, stack.scene, *s, on).xyz, render_image(cam, stack.scene, *s, off).xyz))
                    << spec << " at " << angle << " tracked " << tracked;
            }
}

TEST(Shortcuts, RecurrenceAgreesWithTheDirectPhaseToFloatRounding) {
    // Both paths evaluate sin²(φ/2) at the same phases: the recurrence in double (within 1e-13),
    // the direct float path from a float phase fraction and a float polynomial (within a few
    // 2⁻²⁴). A film's R moves by dR/d(sin²) ≤ B/A times that, and B/A ≤ 1 up to 60° for n = 1.33,
    // so a pixel's XYZ agree to 1e-6 of the white.
    FlatStack stack(3);
    const colour::XYZ white = colour::Colorimeter(colour::Observer::CIE1931_2deg, colour::Illuminant::D65()).white();
    for (double angle : {0.0, 30.0, 60.0})
        for (const char* spec : {"wavenumber200", "wavenumber401"}) {
            auto s = spectral::make_scheme(spec, {});
            ASSERT_TRUE(spectral::as_spectral_path(*s)->nodes().even_wavenumber);
            RenderSettings on, off;
            off.shortcuts.recurrence = false;
            const auto cam = oblique(angle, 6, 16, 12);
            const auto a = render_image(cam, stack.scene, *s, on), b = render_image(cam, stack.scene, *s, off);
            for (size_t p = 0; p < a.xyz.size() / 3; ++p)
                for (int c = 0; c < 3; ++c)
                    EXPECT_NEAR(a.xyz[3 * p + c], b.xyz[3 * p + c], 1e-6 * white[c]) << spec << " at " << angle;
        }
}

TEST(Shortcuts, SkippingUnusedAovsChangesNoColourAndNoRequestedAov) {
    FlatStack stack(2);
    auto s = spectral::make_scheme("uniform16", {});
    RenderSettings on, off;
    on.aovs = off.aovs = {"depth"};
    off.shortcuts.skip_unused_aovs = false;
    const auto cam = oblique(20, 30, 16, 12);
    const auto a = render_image(cam, stack.scene, *s, on), b = render_image(cam, stack.scene, *s, off);
    EXPECT_TRUE(same_bits(a.xyz, b.xyz));
    ASSERT_EQ(a.aovs.size(), 1u);
    EXPECT_EQ(a.aovs[0].first, "depth");
    // Without the shortcut every AOV is computed and written, the requested one unchanged.
    std::vector<std::string> names;
    for (const auto& [name, plane] : b.aovs) {
        names.push_back(name);
        if (name == "depth") {
            EXPECT_TRUE(same_bits(plane, a.aovs[0].second));
        }
    }
    EXPECT_EQ(names, (std::vector<std::string>{"thickness_nm", "hits", "depth", "film_id", "normal.X", "normal.Y",
                                               "normal.Z"}));
}
