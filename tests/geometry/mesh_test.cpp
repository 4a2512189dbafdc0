// Mesh clusters: the Surface Evolver double bubble, topology of tessellated polytopes, file
// round trips and bad input.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "common/error.h"
#include "common/parse.h"
#include "geometry/cluster_factory.h"
#include "geometry/mesh_io.h"
#include "geometry/polytope.h"
#include "support/error_of.h"

using namespace plateau;
using namespace plateau::geometry;
namespace fs = std::filesystem;

namespace {

const std::string kEvolverOff = std::string(PLATEAU_DATA_DIR) + "/evolver/double_bubble_equal.off";

std::vector<double> all_angles(const Cluster& c) {
    std::vector<double> a;
    for (const auto& b : c.borders())
        for (const auto& s : b.sector_angles_deg) a.insert(a.end(), s.begin(), s.end());
    return a;
}

class TempDir {
public:
    TempDir() {
        m_path = fs::temp_directory_path() / ("plateau_mesh_test_" + std::to_string(::getpid()));
        fs::create_directories(m_path);
    }
    ~TempDir() { fs::remove_all(m_path); }
    std::string write(const std::string& name, const std::string& text) const {
        const auto p = m_path / name;
        std::ofstream(p) << text;
        return p.string();
    }
    std::string path(const std::string& name) const { return (m_path / name).string(); }

private:
    fs::path m_path;
};

/// A closed tetrahedron, body 1 inside, right-hand normals outward.
const char* kTetraOff = "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
const char* kTetraCsv = "facet_index,frontbody,backbody\n0,1,0\n1,1,0\n2,1,0\n3,1,0\n";

using plateau::test::error_of;

}  // namespace

// Reference values: data/evolver/double_bubble_equal.meta.txt (Surface Evolver 2.30c export
// and an independent script): 2 bodies of volume 1, 32 triple-junction edges, 96 angles between
// films with min 118.125°, median 118.889°, max 123.751°.
TEST(EvolverMesh, DoubleBubbleLoadsWithTheReferenceVolumesAndAngles) {
    const auto c = make_cluster(kEvolverOff);
    ASSERT_TRUE(c->as_mesh());
    EXPECT_EQ(c->bounded_region_count(), 2);
    EXPECT_NEAR(c->regions()[1].volume, 1.0, 1e-6);
    EXPECT_NEAR(c->regions()[2].volume, 1.0, 1e-6);
    EXPECT_EQ(c->films().size(), 3u);
    EXPECT_EQ(c->borders().size(), 1u);
    EXPECT_TRUE(c->junctions().empty());
    EXPECT_EQ(c->borders()[0].sector_angles_deg.size(), 32u);
    EXPECT_EQ(c->borders()[0].regions, (std::array<int, 3>{0, 1, 2}));
    const AngleStats s = angle_stats(all_angles(*c));
    EXPECT_EQ(s.count, 96u);
    EXPECT_NEAR(s.min, 118.125, 1e-3);
    EXPECT_NEAR(s.median, 118.889, 1e-3);
    EXPECT_NEAR(s.max, 123.751, 1e-3);
    const auto* m = c->as_mesh();
    EXPECT_EQ(m->mesh().triangle_count(), 2816u);
    EXPECT_EQ(m->open_edge_count(), 0u);
    EXPECT_EQ(m->orientation_conflict_count(), 0u);
    EXPECT_EQ(m->inconsistent_edge_count(), 0u);
    // Files keep their own units: the box of the data file.
    EXPECT_NEAR(c->bounds().min.y, 0.0, 0.02);
    EXPECT_NEAR(c->bounds().max.y, 2.0, 0.02);
}

TEST(EvolverMesh, ShadingNormalsAreInterpolatedAndPointOutOfFront) {
    const auto c = make_cluster(kEvolverOff);
    const auto& m = c->as_mesh()->mesh();
    for (size_t t = 0; t < m.triangles.size(); ++t) {
        const auto& T = m.triangles[t];
        const Vec3 g =
            (m.positions[T[1]] - m.positions[T[0]]).cross(m.positions[T[2]] - m.positions[T[0]]).normalized();
        for (int v : T) {
            EXPECT_NEAR(m.normals[v].length(), 1, 1e-12);
            EXPECT_GT(m.normals[v].dot(g), 0.9);
        }
    }
    // Outer films: normals point away from the cluster's middle (out of the bubble).
    const Vec3 mid = c->bounds().center();
    for (size_t v = 0; v < m.positions.size(); ++v)
        if (c->films()[m.vertex_film[v]].region_back == 0) {
            EXPECT_GT(m.normals[v].dot(m.positions[v] - mid), 0);
        }
    // A ray hit carries an interpolated normal that differs from the flat one but not by much.
    const auto h = c->intersect_first({mid + Vec3(0.13, 0.05, -3), {0, 0, 1}}, 0, 10);
    ASSERT_TRUE(h);
    EXPECT_GT(h->normal.dot(h->geometric_normal), 0.99);
    EXPECT_NE(h->normal, h->geometric_normal);
}

// Tessellated polytopes as meshes: the mesh topology code finds the polytope's films, borders
// and vertices, and the flat-triangle angle error shrinks with refinement.
TEST(MeshTopology, TessellatedPolytopesHaveThePolytopeTopology) {
    const auto exact = PolytopeCluster::build(Polytope::Cell120);
    double prev = 1e9;
    for (int n : {2, 4, 8}) {
        const WeldedMesh w = weld(exact->tessellate(n));
        std::vector<std::array<int, 2>> fb;
        for (size_t t = 0; t < w.triangles.size(); ++t) fb.push_back({w.triangle_front[t], w.triangle_back[t]});
        Placement none;
        none.fit = Placement::Fit::None;
        const auto m = MeshCluster::build("120cell-mesh", w.positions, w.triangles, fb, none);
        EXPECT_EQ(m->films().size(), 720u);
        EXPECT_EQ(m->borders().size(), 1200u);
        EXPECT_EQ(m->junctions().size(), 600u);
        EXPECT_EQ(m->open_edge_count(), 0u);
        EXPECT_EQ(m->orientation_conflict_count(), 0u);
        EXPECT_EQ(m->irregular_junction_count(), 0u);
        for (const auto& j : m->junctions()) EXPECT_EQ(j.borders.size(), 4u);
        const double err = angle_stats(all_angles(*m)).max_deviation_from_120;
        EXPECT_LT(err, prev) << "n=" << n;
        prev = err;
        if (n == 8) {
            for (int r = 1; r < 120; ++r)
                EXPECT_NEAR(m->regions()[r].volume, exact->regions()[r].volume, 0.02 * exact->regions()[r].volume);
        }
        RecordProperty("max_angle_error_deg_n" + std::to_string(n), format_g17(err));
    }
    EXPECT_LT(prev, 4.0);
}

TEST(MeshIo, EvolverExportRoundTrips) {
    TempDir dir;
    const auto c = make_cluster("double-bubble:0.5");
    double prev = 1e9;
    WeldedMesh w;
    for (int n : {8, 16, 32}) {
        w = weld(c->tessellate(n));
        const std::string off = dir.path("db.off");
        write_evolver(off, "", w);
        EXPECT_TRUE(fs::exists(dir.path("db.bodies.csv")));
        const auto back = make_cluster(off);
        EXPECT_EQ(back->films().size(), 3u);
        EXPECT_EQ(back->borders().size(), 1u);
        EXPECT_EQ(back->bounded_region_count(), 2);
        EXPECT_NEAR(back->regions()[2].volume / back->regions()[1].volume, 0.5, 0.01);
        // Flat triangles next to the border tilt by about half their angular size: the measured
        // angles approach 120° as the tessellation is refined.
        const double err = angle_stats(all_angles(*back)).max_deviation_from_120;
        EXPECT_LT(err, 0.7 * prev) << "n=" << n;
        prev = err;
    }
    EXPECT_LT(prev, 3.0);
    // PLY and OBJ carry the region pairs too.
    const std::string ply = format_ply(w);
    EXPECT_NE(ply.find("property int region_front"), std::string::npos);
    EXPECT_NE(ply.find("element face " + std::to_string(w.triangles.size())), std::string::npos);
    const std::string obj = format_obj(c->tessellate(2));
    EXPECT_NE(obj.find("g film_2\n# film 2: region_front 2 region_back 1"), std::string::npos);
}

TEST(MeshIo, BadInputNamesTheFileAndLine) {
    TempDir dir;
    auto load = [&](const std::string& off_text, const std::string& csv_text) {
        const std::string off = dir.write("m.off", off_text);
        dir.write("m.bodies.csv", csv_text);
        return error_of([&] { make_cluster(off); });
    };
    const std::string off = dir.path("m.off"), csv = dir.path("m.bodies.csv");
    EXPECT_EQ(load(kTetraOff, kTetraCsv), "(no error)");

    EXPECT_EQ(error_of([&] { make_cluster(dir.path("missing.off")); }),
              dir.path("missing.off") + ": cannot open OFF mesh: no such file");
    EXPECT_EQ(load("OFX\n4 4 0\n", kTetraCsv), off + ":1: expected the header 'OFF', found 'OFX'");
    EXPECT_EQ(load("OFF\n4 4\n", kTetraCsv), off + ":2: expected three counts 'vertices faces edges', found 2 values");
    EXPECT_EQ(load("OFF\n5 3 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n", kTetraCsv),
              off + ":7: vertex 4: expected 3 coordinates, found 4 values");
    EXPECT_EQ(load("OFF\n4000000 90000000 0\n0 0 0\n", kTetraCsv),
              off + ":2: the header declares 4000000 vertices and 90000000 faces but only 1 lines follow");
    EXPECT_EQ(load("OFF\n4 4 0\n0 0 0\n1 abc 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n", kTetraCsv),
              off + ":4: vertex 1 coordinate: 'abc' is not a number");
    EXPECT_EQ(load("OFF\n4 4 0\n0 0 0\n1 0 0\n0 nan 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n", kTetraCsv),
              off + ":5: vertex 2 coordinate: 'nan' is not a finite number");
    EXPECT_EQ(load("OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 7\n3 0 3 2\n3 1 2 3\n", kTetraCsv),
              off + ":8: face 1: vertex index 7 out of range [0, 3]");
    EXPECT_EQ(load("OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n", kTetraCsv),
              off + ":2: the header declares 4 vertices and 4 faces but only 7 lines follow");
    EXPECT_EQ(load("OFF\n4 4 0\n# a comment\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n", kTetraCsv),
              off + ":10: unexpected end of file after 3 of the 4 faces the header declares");
    EXPECT_EQ(load("OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n3 0 1 2\n", kTetraCsv),
              off + ":11: unexpected content after the 4 faces the header declares: '3'");
    EXPECT_EQ(load("OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n4 0 1 3\n3 0 3 2\n3 1 2 3\n", kTetraCsv),
              off + ":8: face 1: the line says 4 vertices but lists 3");
    // Bodies CSV: length, numbers, ranges, duplicates, equal bodies, a missing file.
    EXPECT_EQ(load(kTetraOff, "facet_index,frontbody,backbody\n0,1,0\n1,1,0\n2,1,0\n"),
              csv + ":4: has 3 facet rows but " + off + " has 4 facets (facet_index 3 is missing)");
    EXPECT_EQ(load(kTetraOff, "facet_index,frontbody,backbody\n0,1,0\n1,1,0\n2,1,0\n3,1,0\n3,1,0\n"),
              csv + ":6: more rows than the 4 facets of " + off + " (the bodies CSV must have one row per facet)");
    EXPECT_EQ(load(kTetraOff, "facet_index,frontbody,backbody\n0,1,0\n1,one,0\n2,1,0\n3,1,0\n"),
              csv + ":3: frontbody: 'one' is not an integer");
    EXPECT_EQ(load(kTetraOff, "facet_index,frontbody,backbody\n0,1,0\n1,1,0\n2,1,0\n9,1,0\n"),
              csv + ":5: facet_index 9 out of range [0, 3]");
    EXPECT_EQ(load(kTetraOff, "facet_index,frontbody,backbody\n0,1,0\n1,1,0\n1,1,0\n3,1,0\n"),
              csv + ":4: facet_index 1 appears twice (first at line 3)");
    EXPECT_EQ(load(kTetraOff, "facet_index,frontbody,backbody\n0,1,0\n1,1,1\n2,1,0\n3,1,0\n"),
              csv +
                  ":3: facet 1: frontbody and backbody are both 1 (a film separates two different bodies; 0,0 is an "
                  "open film with air on both sides)");
    EXPECT_EQ(load(kTetraOff, "facet,front,back\n0,1,0\n"),
              csv + ":1: expected the header 'facet_index,frontbody,backbody', found 'facet,front,back'");
    EXPECT_EQ(load(kTetraOff, "facet_index,frontbody,backbody\n0,2,0\n1,2,0\n2,2,0\n3,2,0\n"),
              csv + ": body 1 is used by no facet, but body 2 is: bodies must be numbered 1..B without gaps");
    // Without a bodies CSV beside it, every facet is an open film (air on both sides).
    fs::remove(csv);
    EXPECT_EQ(make_cluster(off)->bounded_region_count(), 0);
    EXPECT_EQ(error_of([&] { make_cluster(dir.path("")); }), dir.path("") + ": cannot open mesh: not a regular file");
}

// Four films along one edge: the edge (0, 1) is shared by four triangles.
TEST(MeshIo, FourFilmsAtAnEdgeAreAnError) {
    TempDir dir;
    const std::string off = dir.write("n.off",
                                      "OFF\n6 4 0\n0 0 0\n0 0 1\n1 0 0\n0 1 0\n-1 0 0\n0 -1 0\n"
                                      "3 0 1 2\n3 0 1 3\n3 0 1 4\n3 0 1 5\n");
    dir.write("n.bodies.csv", "facet_index,frontbody,backbody\n0,1,0\n1,2,0\n2,3,0\n3,4,0\n");
    EXPECT_EQ(error_of([&] { make_cluster(off); }),
              off +
                  ":9: edge between vertices 0 and 1 is shared by 4 facets (0, 1, 2, 3; lines 9, 10, 11, 12): four or "
                  "more films meet at one edge, which no soap-film cluster has");
}

TEST(MeshIo, UnknownNamesAndOptionsAreErrors) {
    EXPECT_EQ(
        error_of([] { make_cluster("120cel"); }),
        "unknown cluster '120cel': expected 5cell, 8cell (hypercube), 120cell, bubble, double-bubble[:V2/V1], or a "
        "file: a Surface Evolver datafile (.fe) or dump (.dmp), .off (+ bodies CSV), .ply, .obj");
    ClusterOptions o;
    o.pole_cell = 2;
    EXPECT_THROW(make_cluster("bubble", o), Error);
    ClusterOptions b;
    b.bodies_path = "x.csv";
    EXPECT_THROW(make_cluster("5cell", b), Error);
}
