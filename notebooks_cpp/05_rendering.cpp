// Notebook 5 — rendering: the 120-cell and the hypercube with rgb2 and with the exact 1 nm
// reference, side by side, with the per-pixel ΔE00 heat map.
// Run: build/bin/nb_05_rendering --out DIR
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "figure.h"
#include "geometry/cluster.h"
#include "io/image_io.h"
#include "notebook.h"
#include "render/image_study.h"
#include "render/output.h"
#include "render/scene.h"

using namespace plateau;

// %% [markdown]
// # 5. Rendering soap-bubble clusters
//
// The renderer (`core/render/`) follows Almgren & Sullivan: for every camera ray it collects
// **all** the films the ray crosses, sorts them front to back and composites
// `L += τ ⊙ R ⊙ Env(reflected direction)`, `τ ⊙= T`, then `L += τ ⊙ Env(ray direction)` —
// every film reflects the room and filters what lies behind it; there are no reflections of
// reflections. The room is the paper's: bright windows (daylight, D65), a grid of ceiling
// lamps (illuminant A) and darker walls. Spectral-path schemes carry one throughput per
// wavelength node; per-film schemes composite RGB factors.
//
// A scene is a JSON document; the presets of the paper's plates are built in.
// `render::load_preset(name, overrides)` parses one (overrides are `key.path=value`, as on
// the command line), `render::build_scene` builds the cluster, the thickness field, the room
// and the ray tracer, `render::make_scene_scheme(scene, spec)` the sampling scheme, and
// `render::render_image(camera, scene, scheme, settings)` renders. Expect the 120-cell
// preset to contain the cluster of notebook 4 (720 films) and the hypercube its 24.

// %% [markdown]
// Two small image helpers: `read_png` reads a PNG back through OpenImageIO, and
// `write_side_by_side` puts images of equal height next to each other.

// %%
namespace {

// 8-bit RGB rows, top to bottom.
struct Rgb8Image {
    int width = 0, height = 0;
    std::vector<std::uint8_t> pixels;
};

Rgb8Image read_png(const std::string& path) {
    const io::FloatImage f = io::read_image(path);
    Rgb8Image out{f.width, f.height, std::vector<std::uint8_t>(size_t(f.width) * size_t(f.height) * 3)};
    const int ch[3] = {f.channel_index("R"), f.channel_index("G"), f.channel_index("B")};
    for (int y = 0; y < f.height; ++y)
        for (int x = 0; x < f.width; ++x)
            for (int c = 0; c < 3; ++c)
                out.pixels[(size_t(y) * size_t(f.width) + size_t(x)) * 3 + size_t(c)] =
                    std::uint8_t(std::lround(std::clamp(f.at(x, y, ch[c]), 0.0f, 1.0f) * 255));
    return out;
}

// Images of equal height side by side with a white gap, written through OpenImageIO.
void write_side_by_side(const std::string& path, const std::vector<Rgb8Image>& images, int gap) {
    int width = gap * int(images.size() - 1);
    for (const auto& im : images) width += im.width;
    const int height = images.front().height;
    std::vector<std::uint8_t> px(size_t(width) * size_t(height) * 3, 255);
    int x0 = 0;
    for (const auto& im : images) {
        for (int y = 0; y < height; ++y)
            std::copy_n(im.pixels.begin() + long(size_t(y) * size_t(im.width) * 3), size_t(im.width) * 3,
                        px.begin() + long((size_t(y) * size_t(width) + size_t(x0)) * 3));
        x0 += im.width + gap;
    }
    io::write_png(path, width, height, 3, px);
}

}  // namespace
// %% [end]

int main(int argc, char** argv) {
    notebook::Notebook nb("05_rendering", PLATEAU_NOTEBOOK_SOURCE, argc, argv);

    // %%
    NB_CELL(nb);
    const int width = nb.fast() ? 160 : 640, height = nb.fast() ? 90 : 360;
    const std::vector<std::string> size = {"camera.width=" + std::to_string(width),
                                           "camera.height=" + std::to_string(height), "render.progress=false"};
    std::map<std::string, render::SceneSettings> scenes;
    std::map<std::string, render::BuiltScene> built;
    for (const std::string preset : {"120cell", "hypercube"}) {
        scenes[preset] = render::load_preset(preset, size);
        scenes[preset].render.aovs = {"hits"};  // films crossed per pixel
        built.emplace(preset, render::build_scene(scenes[preset]));
        const auto& c = *built.at(preset).cluster;
        const auto& t = scenes[preset].thickness;
        nb.printf(
            "%-10s %s; %dx%d pixels; films %.0f nm at the top of a bubble, %.0f in the middle, %.0f at the bottom, "
            "+-%.0f nm noise\n",
            preset.c_str(), c.description().c_str(), width, height, t.top_nm, t.base_nm, t.bottom_nm, t.amplitude_nm);
    }
    nb.expect_near("films of the 120cell preset", double(built["120cell"].cluster->films().size()), 720, 0);
    nb.expect_near("films of the hypercube preset", double(built["hypercube"].cluster->films().size()), 24, 0);

    // %% [markdown]
    // ## The 120-cell: `rgb2` against the 1 nm reference
    //
    // We render the paper's plate twice: with the paper's own sampling, `rgb2` (six
    // wavelengths), and with `full` (401 wavelengths, the reference), and compute the per-pixel
    // CIEDE2000 between them with `render::delta_e_map` — on what a viewer sees, the XYZ at the
    // preset's PNG exposure converted to CIELAB against the display white. What to expect:
    //
    // * **Pixels that see no film** (the room directly): `rgb2` treats the lights as RGB, which
    //   is exact for a light seen directly, so ΔE00 there should be zero up to float rounding —
    //   below 0.1.
    // * **Pixels with films**: in notebook 3 a single `rgb2` film had p95 ΔE00 of 5.1 below
    //   300 nm and 11.9 for 300–1000 nm; the preset's films are 180 nm thick at the top of a
    //   bubble, 420 nm in the middle and 800 nm at the bottom (± 160 nm of noise), so
    //   reflections carry errors of that size. But a pixel mostly shows the room seen
    //   *through* the films (they reflect 4–8 %), which `rgb2` gets nearly right, so expect the
    //   p95 over film pixels between 3 and 15 — large enough to see.

    // %%
    NB_CELL(nb);
    struct Render {
        render::RenderResult image;
        std::string png;
    };
    std::map<std::string, std::map<std::string, Render>> renders;  // preset → scheme → render
    const auto render_with = [&](const std::string& preset, const std::string& spec) {
        const auto& s = scenes[preset];
        const auto scheme = render::make_scene_scheme(s, spec);
        // Pixel centres (no anti-aliasing): a pixel "sees no film" exactly when its one ray does.
        render::RenderSettings rs = s.render;
        rs.samples_per_pixel = 1, rs.adaptive_spp = 0;
        Render r{render::render_image(s.camera, built.at(preset).scene(), *scheme, rs), ""};
        r.png = nb.output_path("05_" + preset + "_" + spec + ".png");
        render::OutputSettings out = s.output;
        out.exr.clear();
        out.png = r.png;
        render::write_render_outputs(r.image, out, render::render_metadata(s, r.image));
        nb.printf("%-10s %-10s %s, %.3f s, %lld film hits (%.2f per ray)\n", preset.c_str(), spec.c_str(),
                  r.image.nodes ? (std::to_string(r.image.nodes) + " nodes").c_str() : "per-film",
                  r.image.timings.render_s, r.image.timings.film_hits,
                  double(r.image.timings.film_hits) / double(r.image.timings.rays));
        renders[preset][spec] = std::move(r);
    };
    // Per-pixel ΔE00 against full, split by whether the pixel's ray crosses a film.
    struct Errors {
        DeltaEStats all, film, room;
        std::vector<float> map;
    };
    const auto errors = [&](const std::string& preset, const std::string& spec) {
        const auto& ref = renders[preset]["full"].image;
        Errors e;
        e.map = render::delta_e_map(renders[preset][spec].image, ref, scenes[preset].output.exposure_stops);
        const auto& hits = ref.aovs.at(0).second;  // the "hits" AOV
        std::vector<float> film, room;
        for (size_t p = 0; p < e.map.size(); ++p) (hits[p] > 0 ? film : room).push_back(e.map[p]);
        e.all = delta_e_stats(e.map);
        e.film = delta_e_stats(film);
        e.room = delta_e_stats(room);
        return e;
    };
    render_with("120cell", "full");
    render_with("120cell", "rgb2");
    const Errors e120 = errors("120cell", "rgb2");
    nb.printf("rgb2 vs full: %zu film pixels: mean %.2f, p95 %.2f, p99 %.2f, max %.2f dE00\n", e120.film.count,
              e120.film.mean, e120.film.p95, e120.film.p99, e120.film.max);
    nb.expect_between("max dE00 over the pixels that see no film", e120.room.max, 0, 0.1);
    nb.expect_between("p95 dE00 over film pixels", e120.film.p95, 3, 15);

    // %% [markdown]
    // Side by side — left `rgb2`, middle `full`, right the ΔE00 heat map (black 0, through
    // purple and orange, to pale yellow at ΔE00 ≥ 5; `render::heat_map_rgb`). The images are
    // the renderer's PNGs (OpenColorIO sRGB display at the preset's exposure). The errors sit
    // where a film reflects something bright — the windows and the ceiling lamps (the small
    // squares): there the film's own colour dominates the pixel. Where a film only filters the
    // dim walls behind it, `rgb2` is nearly right.

    // %%
    NB_CELL(nb);
    const int gap = std::max(4, width / 80);
    const auto heat = [&](const std::vector<float>& map) {
        return Rgb8Image{width, height, render::heat_map_rgb(map, 5.0)};
    };
    write_side_by_side(
        nb.output_path("05_120cell_side_by_side.png"),
        {read_png(renders["120cell"]["rgb2"].png), read_png(renders["120cell"]["full"].png), heat(e120.map)}, gap);
    nb.figure(nb.output_path("05_120cell_side_by_side.png"));
    viz::StripPanel bar;
    bar.title = "Heat map scale";
    bar.x_label = "dE00 (CIEDE2000 against full)";
    bar.x_min = 0;
    bar.x_max = 5;
    std::vector<float> ramp;
    for (int i = 0; i <= 500; ++i) ramp.push_back(float(i) / 100);
    const auto ramp_rgb = render::heat_map_rgb(ramp, 5.0);
    viz::StripPanel::Strip s;
    s.label = "heat map";
    for (size_t i = 0; i < ramp.size(); ++i)
        s.colours.push_back({ramp_rgb[3 * i], ramp_rgb[3 * i + 1], ramp_rgb[3 * i + 2]});
    bar.strips = {s};
    viz::Figure bf;
    bf.width = 900;
    bf.height = 150;
    bf.panels = {bar};
    nb.figure(bf, "05_heat_scale.png");

    // %% [markdown]
    // ## The hypercube
    //
    // The same for the paper's second plate, the hypercube: seven bubbles, flat walls between
    // the six outer ones. Its films are a little thicker (base 450 nm, bottom 850 nm), and fewer
    // films overlap, so more of its pixels see the room directly. Expect the same: no error on
    // the room (below 0.1) and a p95 over film pixels between 3 and 15.

    // %%
    NB_CELL(nb);
    render_with("hypercube", "full");
    render_with("hypercube", "rgb2");
    const Errors ecube = errors("hypercube", "rgb2");
    nb.printf("rgb2 vs full: %zu film pixels: mean %.2f, p95 %.2f, p99 %.2f, max %.2f dE00\n", ecube.film.count,
              ecube.film.mean, ecube.film.p95, ecube.film.p99, ecube.film.max);
    nb.expect_between("max dE00 over the pixels that see no film", ecube.room.max, 0, 0.1);
    nb.expect_between("p95 dE00 over film pixels", ecube.film.p95, 3, 15);
    write_side_by_side(
        nb.output_path("05_hypercube_side_by_side.png"),
        {read_png(renders["hypercube"]["rgb2"].png), read_png(renders["hypercube"]["full"].png), heat(ecube.map)}, gap);
    nb.figure(nb.output_path("05_hypercube_side_by_side.png"));

    // %% [markdown]
    // ## Cheaper accurate schemes
    //
    // `full` is the reference, but a renderer wants something cheaper that looks the same. Two
    // candidates from notebook 3, rendered on both plates:
    //
    // * `uniform41` (41 wavelengths, every 10 nm) composes nested films per wavelength, so a
    //   stack costs it no more than a single film: its single-film error below 1 µm is under
    //   0.09 ΔE00 (notebook 3). Expect p99 over film pixels below 0.5.
    // * `lut` is exact for one film (p95 0.00015), but as a per-film scheme it composites the
    //   films in RGB. `docs/schemes.md` measured that compositing error at p95 ≈ 2 for four
    //   films in a *white* room; the paper's room is coloured (daylight windows, warm lamps), and
    //   multiplying RGB triples is not multiplying spectra, so expect at least that much: a p95
    //   over film pixels between 1 and 10 — `lut` is accurate for a film, not for a cluster.

    // %%
    NB_CELL(nb);
    for (const std::string preset : {"120cell", "hypercube"})
        for (const std::string spec : {"uniform41", "lut"}) render_with(preset, spec);
    nb.printf("\n%-10s %-10s %9s %8s %8s %8s %8s   (dE00 over film pixels)\n", "preset", "scheme", "time (s)", "mean",
              "p95", "p99", "max");
    for (const std::string preset : {"120cell", "hypercube"}) {
        for (const std::string spec : {"rgb2", "uniform41", "lut"}) {
            const Errors e = errors(preset, spec);
            nb.printf("%-10s %-10s %9.3f %8.3f %8.3f %8.3f %8.3f\n", preset.c_str(), spec.c_str(),
                      renders[preset][spec].image.timings.render_s, e.film.mean, e.film.p95, e.film.p99, e.film.max);
            if (spec == "rgb2") continue;
            if (spec == "uniform41")
                nb.expect_between("  " + preset + ": uniform41 p99 over film pixels", e.film.p99, 0, 0.5);
            else
                nb.expect_between("  " + preset + ": lut p95 over film pixels", e.film.p95, 1, 10);
        }
    }
    write_side_by_side(nb.output_path("05_120cell_lut.png"),
                       {read_png(renders["120cell"]["lut"].png), read_png(renders["120cell"]["full"].png),
                        heat(errors("120cell", "lut").map)},
                       gap);
    nb.figure(nb.output_path("05_120cell_lut.png"));

    // %% [markdown]
    // The last figure is `lut` | `full` | heat map: the per-film table is exact film by film,
    // and its error appears only where several films overlap in front of a coloured part of the
    // room. (Timings are printed but not checked: they depend on the machine and its load.
    // `plateau study images` measures render time against error properly, with repeats.)
    // %% [end]
    return nb.finish();
}
