// Notebook 4 — soap-bubble clusters: the 120-cell's layers, the hypercube, and Plateau's angles
// checked numerically. Run: build/bin/nb_04_clusters --out DIR
#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include "figure.h"
#include "geometry/cluster_factory.h"
#include "geometry/polytope.h"
#include "notebook.h"
#include "render/cluster_tracer.h"

using namespace plateau;
using geometry::Vec3;

// %% [markdown]
// # 4. Soap-bubble clusters
//
// Almgren & Sullivan's colour plate is a cluster of 119 bubbles: the regular 120-cell, a
// four-dimensional polytope, projected stereographically into space. Its cells are the
// spherical Voronoi regions of 120 points on the 3-sphere S³; the film between two
// neighbouring cells lies on a great 2-sphere, which the projection maps to a sphere (or a
// plane). The projection is conformal, so the angles at which the films meet survive it, and
// the cluster is a valid soap foam: **Plateau's laws** hold — three films meet along each
// edge (a *Plateau border*) at 120°, and four borders meet at each vertex at the tetrahedral
// angle arccos(−1/3) = 109.4712°.
//
// `geometry::make_cluster(name)` builds one (`core/geometry/cluster_factory.h`): `5cell`,
// `8cell` (alias `hypercube`), `120cell`, `bubble`, `double-bubble[:ratio]`, or a Surface
// Evolver mesh. The cell that contains the projection pole becomes the unbounded outside,
// region 0. First the counts. A regular 4-polytope's cells, faces, edges and vertices are
// its regions, films, borders and vertices here; expect Coxeter's numbers (*Regular
// Polytopes*, Table I): the 5-cell 5 cells, 10 faces, 10 edges, 5 vertices; the hypercube 8,
// 24, 32, 16; the 120-cell 120, 720, 1200, 600. And expect Euler's relation for a
// 4-polytope, V − E + F − C = 0, to hold for each.

// %% [markdown]
// The helpers below read what a cluster stores: `layer_counts` (regions per layer, as
// `plateau cluster info` counts them), `sector_angles` (every sector angle of every Plateau
// border) and `vertex_angles` (the six angles between the four borders at each four-fold
// vertex, from the film normals there). Then the counts.

// %%
namespace {

// Regions per layer, from the outside (layer 0) inward — as `plateau cluster info` counts them.
std::vector<int> layer_counts(const geometry::Cluster& c) {
    std::vector<int> counts;
    for (const auto& r : c.regions()) {
        if (r.layer < 0) continue;
        if (r.layer >= int(counts.size())) counts.resize(size_t(r.layer) + 1, 0);
        ++counts[size_t(r.layer)];
    }
    return counts;
}

std::string join(const std::vector<int>& v) {
    std::string s;
    for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + std::to_string(v[i]);
    return s;
}

// Every sector angle of every Plateau border (`Border::sector_angles_deg`, sampled on the exact
// films, as `plateau cluster info` reports them).
std::vector<double> sector_angles(const geometry::Cluster& c) {
    std::vector<double> a;
    for (const auto& b : c.borders())
        for (const auto& s : b.sector_angles_deg) a.insert(a.end(), s.begin(), s.end());
    return a;
}

// The angles between the four borders at every four-fold vertex. A border where films f0, f1
// meet runs along n0 × n1 (n: the films' normals at the vertex); of the two directions it takes
// the one leaving the fourth region of the vertex (the region it does not touch): the border
// {a, b, c} lies on a's side of the film between a and the fourth region d.
std::vector<double> vertex_angles(const geometry::Cluster& c) {
    const auto* an = c.as_analytic();
    std::map<std::pair<int, int>, int> film_of;
    for (const auto& f : c.films()) film_of[{f.region_back, f.region_front}] = f.id;
    std::vector<double> out;
    for (const auto& j : c.junctions()) {
        std::vector<Vec3> dirs;
        for (int bi : j.borders) {
            const auto& b = c.borders()[size_t(bi)];
            int fourth = -1;
            for (int r : j.regions)
                if (std::find(b.regions.begin(), b.regions.end(), r) == b.regions.end()) fourth = r;
            Vec3 t = an->film_surface(b.films[0])
                         .normal_at(j.position)
                         .cross(an->film_surface(b.films[1]).normal_at(j.position));
            t.normalize();
            const int a = b.regions[0];
            const int f = film_of.at({std::min(a, fourth), std::max(a, fourth)});
            // The film's normal points out of its front region into its back region.
            const double toward_back = t.dot(an->film_surface(f).normal_at(j.position));
            const bool a_is_back = c.films()[size_t(f)].region_back == a;
            if ((toward_back > 0) != a_is_back) t = -t;
            dirs.push_back(t);
        }
        for (size_t p = 0; p < dirs.size(); ++p)
            for (size_t q = p + 1; q < dirs.size(); ++q)
                out.push_back(std::acos(std::clamp(dirs[p].dot(dirs[q]), -1.0, 1.0)) * 180 / std::numbers::pi);
    }
    return out;
}

double max_deviation(const std::vector<double>& v, double target) {
    double m = 0;
    for (double x : v) m = std::max(m, std::abs(x - target));
    return m;
}

}  // namespace
// %% [end]

int main(int argc, char** argv) {
    notebook::Notebook nb("04_clusters", PLATEAU_NOTEBOOK_SOURCE, argc, argv);

    // %%
    NB_CELL(nb);
    struct Expect {
        const char* name;
        int cells, faces, edges, vertices, face_sides;
    };
    for (const Expect& e : {Expect{"5cell", 5, 10, 10, 5, 3}, Expect{"hypercube", 8, 24, 32, 16, 4},
                            Expect{"120cell", 120, 720, 1200, 600, 5}}) {
        const auto c = geometry::make_cluster(e.name);
        nb.printf("%s: %s\n", c->name().c_str(), c->description().c_str());
        const int C = int(c->regions().size()), F = int(c->films().size()), E = int(c->borders().size()),
                  V = int(c->junctions().size());
        nb.expect_near(std::string("  regions (cells)"), C, e.cells, 0);
        nb.expect_near(std::string("  films (faces)"), F, e.faces, 0);
        nb.expect_near(std::string("  Plateau borders (edges)"), E, e.edges, 0);
        nb.expect_near(std::string("  four-fold vertices"), V, e.vertices, 0);
        nb.expect_near(std::string("  V - E + F - C"), V - E + F - C, 0, 0);
        // Every face of the polytope is a regular polygon: triangles, squares, pentagons.
        const auto* poly = dynamic_cast<const geometry::PolytopeCluster*>(c.get());
        bool regular = poly != nullptr;
        for (int f = 0; regular && f < F; ++f) regular = int(poly->film_polygon(f).size()) == e.face_sides;
        nb.expect_true("  every film has " + std::to_string(e.face_sides) + " corners", regular);
    }

    // %% [markdown]
    // ## The layers of the 120-cell
    //
    // Seen from the outer cell, the other 119 cells lie in shells at fixed angular distances on
    // S³. The cell centres of the 120-cell are the vertices of the 600-cell, and the angles from
    // one vertex of the 600-cell to the others are 36°, 60°, 72°, 90°, 108°, 120°, 144° and 180°,
    // with 12, 20, 12, 30, 12, 20, 12 and 1 vertices at those angles (Coxeter, Regular Polytopes,
    // §8.7; docs/design.md §4 lists the layers 1, 12, 20, 12, 30, 12, 20, 12, 1). Each `RegionInfo` carries its `layer`
    // (the rank of that angle) and its `pole_angle_deg`. Expect exactly those layers, every
    // region of a layer at its angle to 1e-9°, and — by the symmetry that maps a layer onto
    // itself — every bubble of a layer to have the same volume (to 1e-9 relative).

    // %%
    NB_CELL(nb);
    const auto c120 = geometry::make_cluster("120cell");
    const std::vector<double> angles = {0, 36, 60, 72, 90, 108, 120, 144, 180};
    nb.printf("layers: %s\n", join(layer_counts(*c120)).c_str());
    nb.expect_true("layers are 1, 12, 20, 12, 30, 12, 20, 12, 1",
                   layer_counts(*c120) == std::vector<int>{1, 12, 20, 12, 30, 12, 20, 12, 1});
    double worst_angle = 0, worst_volume = 0;
    std::vector<double> vmin(9, 1e300), vmax(9, 0);
    for (const auto& r : c120->regions()) {
        worst_angle = std::max(worst_angle, std::abs(r.pole_angle_deg - angles[size_t(r.layer)]));
        if (!r.bounded) continue;
        vmin[size_t(r.layer)] = std::min(vmin[size_t(r.layer)], r.volume);
        vmax[size_t(r.layer)] = std::max(vmax[size_t(r.layer)], r.volume);
    }
    nb.printf("layer  angle  bubbles  volume (unit-box fit)\n");
    for (size_t l = 1; l < 9; ++l) {
        nb.printf("%5zu  %5.0f  %7d  %.9g\n", l, angles[l], layer_counts(*c120)[l], vmin[l]);
        worst_volume = std::max(worst_volume, (vmax[l] - vmin[l]) / vmin[l]);
    }
    nb.expect_near("max |pole angle - layer angle| (deg)", worst_angle, 0, 1e-9);
    nb.expect_near("max relative volume spread within a layer", worst_volume, 0, 1e-9);

    // %% [markdown]
    // The projection magnifies the cells near the pole: the twelve bubbles next to the outside
    // are the largest, the single bubble at the centre (the cell opposite the pole, at 180°) the
    // smallest. The stereographic projection from the unit 3-sphere scales lengths by
    // 2/(1 + cos α) at angular distance α from the point opposite the pole — for a cell centre
    // at pole angle β that is α = 180° − β — so volumes scale by roughly (2/(1 − cos β))³. This
    // is only a rough guide (cells are not small), so expect the order of the volumes to follow
    // the layers: each layer's bubbles smaller than the previous layer's, and the ratio of the
    // first layer's volume to the centre bubble's within a factor 3 of the estimate
    // ((1 − cos 180°)/(1 − cos 36°))³ = 1148.

    // %%
    NB_CELL(nb);
    bool decreasing = true;
    for (size_t l = 2; l < 9; ++l) decreasing = decreasing && vmin[l] < vmin[l - 1];
    nb.expect_true("bubble volume decreases from layer 1 to layer 8", decreasing);
    const double estimate = std::pow(2 / (1 - std::cos(36 * std::numbers::pi / 180)), 3);
    nb.expect_between("volume ratio layer 1 / centre bubble", vmin[1] / vmin[8], estimate / 3, estimate * 3);

    // %% [markdown]
    // ## Plateau's laws, numerically
    //
    // Every border stores its sector angles sampled along it on the exact films
    // (`Border::sector_angles_deg`: at each sample, for each of its three regions, the angle
    // between the two films that bound it). Expect every one to be 120° to rounding (1e-9°).
    // For the vertices we measure the angles between the four borders leaving each four-fold
    // vertex, from the film normals there (the helper `vertex_angles` above): expect every
    // one of the six pairs at every vertex to be arccos(−1/3) = 109.4712206°.

    // %%
    NB_CELL(nb);
    for (const char* name : {"5cell", "hypercube", "120cell"}) {
        const auto c = geometry::make_cluster(name);
        const auto s = sector_angles(*c);
        const auto v = vertex_angles(*c);
        nb.printf("%s: %zu sector angles, %zu vertex angles\n", name, s.size(), v.size());
        nb.expect_near(std::string("  max |sector angle - 120| (deg)"), max_deviation(s, 120), 0, 1e-9);
        nb.expect_near(std::string("  max |vertex angle - 109.4712| (deg)"),
                       max_deviation(v, std::acos(-1.0 / 3) * 180 / std::numbers::pi), 0, 1e-9);
    }

    // %% [markdown]
    // Plateau's laws do not depend on where the pole is. A 4D rotation before the projection
    // makes the cluster "swirl" (the films move over S³ and the projected bubbles change size
    // and shape) — but it is still the stereographic image of the 120-cell, so the angles must
    // stay 120° and 109.47°. Expect that after a rotation by 20° in the xw plane and 10° in yw.

    // %%
    NB_CELL(nb);
    geometry::ClusterOptions swirl;
    swirl.rotate4d_deg = {0, 0, 20, 0, 10, 0};
    const auto c_swirl = geometry::make_cluster("120cell", swirl);
    nb.printf("swirled 120-cell: %zu films, layers %s\n", c_swirl->films().size(),
              join(layer_counts(*c_swirl)).c_str());
    nb.expect_near("max |sector angle - 120| after the swirl (deg)", max_deviation(sector_angles(*c_swirl), 120), 0,
                   1e-9);
    nb.expect_near("max |vertex angle - 109.4712| after the swirl (deg)",
                   max_deviation(vertex_angles(*c_swirl), std::acos(-1.0 / 3) * 180 / std::numbers::pi), 0, 1e-9);

    // %% [markdown]
    // ## The hypercube and the double bubble
    //
    // The hypercube (8-cell) projects to a cube in the middle, six bubbles around it and the
    // outside: layers 1, 6, 1 at pole angles 0°, 90°, 180° (its cell centres are ±e_i, the pole
    // is +e_w). A film lies on the great sphere perpendicular to cᵢ − cⱼ, which passes through
    // the pole N exactly when N·cᵢ = N·cⱼ — for the 12 films between two of the six outer
    // bubbles, whose centres are all at 90° from the pole. Those project to *planes*: expect 12
    // flat films (the flat walls of the paper's plate) and 12 spherical ones (6 against the
    // outside, 6 against the central cube).
    //
    // The simplest cluster with a Plateau border is the standard double bubble: two equal
    // bubbles of radius r whose spheres meet at 120°, so their centres are r apart and the wall
    // between them is flat. Each bubble is a sphere less a cap of height r/2:
    // V = 4πr³/3 − 5πr³/24 = 9πr³/8. Fitted into the unit box (its length is 3r = 2, so
    // r = 2/3), expect V = π/3 = 1.0471976 for each bubble, a flat middle film and 120° at the
    // border.

    // %%
    NB_CELL(nb);
    const auto cube = geometry::make_cluster("hypercube");
    nb.printf("hypercube layers: %s\n", join(layer_counts(*cube)).c_str());
    nb.expect_true("hypercube layers are 1, 6, 1", layer_counts(*cube) == std::vector<int>{1, 6, 1});
    int planes = 0;
    for (const auto& f : cube->films())
        planes += cube->as_analytic()->film_surface(f.id).kind == geometry::FilmSurface::Kind::Plane;
    nb.expect_near("hypercube: flat films", planes, 12, 0);
    nb.expect_near("hypercube: spherical films", int(cube->films().size()) - planes, 12, 0);
    const auto dbl = geometry::make_cluster("double-bubble");
    for (const auto& r : dbl->regions())
        if (r.bounded)
            nb.expect_near("double bubble: volume of bubble " + std::to_string(r.id), r.volume, std::numbers::pi / 3,
                           1e-9);
    int flat = 0;
    for (const auto& f : dbl->films())
        flat += dbl->as_analytic()->film_surface(f.id).kind == geometry::FilmSurface::Kind::Plane;
    nb.expect_near("double bubble: flat films", flat, 1, 0);
    nb.expect_near("double bubble: max |sector angle - 120| (deg)", max_deviation(sector_angles(*dbl), 120), 0, 1e-9);

    // %% [markdown]
    // ## A slice through the 120-cell
    //
    // Finally a picture, made with nothing but the cluster's exact ray queries:
    // `render::ClusterTracer(cluster).all_hits(origin, direction, tmin, tmax, hits)` returns every
    // film a ray crosses (Embree finds the candidates, the cluster intersects them exactly). Rays in
    // the plane z = 0, along x and along y, mark where the films cut that plane; each point is
    // coloured by the outer layer of the two bubbles its film separates. The slice shows the
    // shells of the 120-cell: large bubbles next to the outside, ever smaller ones towards the
    // centre, all meeting three at a time at 120°.

    // %%
    NB_CELL(nb);
    const int lines = nb.fast() ? 240 : 700;
    const auto slice_figure = [&](double half, const std::string& title, const std::string& png) {
        std::vector<viz::Series> by_layer(8);
        const render::ClusterTracer tracer(*c120);
        std::vector<render::SurfaceHit> hits;
        for (int axis = 0; axis < 2; ++axis)
            for (int i = 0; i <= lines; ++i) {
                const double u = -half + 2 * half * i / lines;
                const Vec3 origin = axis == 0 ? Vec3(-2, u, 0) : Vec3(u, -2, 0);
                const Vec3 direction = axis == 0 ? Vec3(1, 0, 0) : Vec3(0, 1, 0);
                tracer.all_hits(origin, direction, 0, 4, hits);
                for (const auto& h : hits) {
                    if (std::abs(h.position.x) > half || std::abs(h.position.y) > half) continue;
                    const auto& film = c120->films()[size_t(h.film)];
                    const int layer = std::min(c120->regions()[size_t(film.region_front)].layer,
                                               c120->regions()[size_t(film.region_back)].layer);
                    by_layer[size_t(layer)].x.push_back(h.position.x);
                    by_layer[size_t(layer)].y.push_back(h.position.y);
                }
            }
        viz::XYPanel slice;
        slice.title = title;
        slice.x_label = "x";
        slice.y_label = "y";
        slice.x_range = slice.y_range = std::pair{-half, half};
        slice.legend_outside = true;
        size_t points = 0;
        for (size_t l = 0; l < by_layer.size(); ++l) {
            if (by_layer[l].x.empty()) continue;
            by_layer[l].label =
                l == 0 ? "films against the outside" : "films whose outer bubble is in layer " + std::to_string(l);
            by_layer[l].style = viz::Series::Style::Points;
            by_layer[l].colour = viz::palette_colour(l);
            by_layer[l].width = 3;
            points += by_layer[l].x.size();
            slice.series.push_back(by_layer[l]);
        }
        viz::Figure fig;
        fig.width = 1200;
        fig.height = 860;
        fig.panels = {slice};
        nb.figure(fig, png);
        return points;
    };
    const size_t n1 = slice_figure(1.05, "The 120-cell cluster cut by the plane z = 0", "04_slice.png");
    const size_t n2 = slice_figure(0.3, "... and its centre, magnified 3.5 times", "04_slice_centre.png");
    nb.printf("%zu + %zu film crossings on 2 x %d rays\n", n1, n2, 2 * (lines + 1));
    // %% [end]
    return nb.finish();
}
