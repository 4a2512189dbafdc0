// Mesh files without bodies (open films) and the PLY and OBJ readers: what `cluster export`
// writes reads back with the same films and regions; files without regions are open films.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "common/error.h"
#include "geometry/cluster_factory.h"
#include "geometry/mesh_io.h"
#include "support/error_of.h"

using namespace plateau;
using namespace plateau::geometry;
namespace fs = std::filesystem;
using plateau::test::error_of;

namespace {

class TempDir {
public:
    TempDir() {
        m_path = fs::temp_directory_path() / ("plateau_mesh_formats_test_" + std::to_string(::getpid()));
        fs::create_directories(m_path);
    }
    ~TempDir() { fs::remove_all(m_path); }
    std::string write(const std::string& name, const std::string& text) const {
        const auto p = m_path / name;
        std::ofstream(p, std::ios::binary) << text;
        return p.string();
    }
    std::string path(const std::string& name) const { return (m_path / name).string(); }

private:
    fs::path m_path;
};

/// A unit square in z = 0 as two triangles, and a tetrahedron's four faces.
const char* kSquareOff = "OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n";

}  // namespace

TEST(MeshFiles, OffWithoutBodiesLoadsAsOpenFilms) {
    TempDir dir;
    const auto c = make_cluster(dir.write("square.off", kSquareOff));
    ASSERT_TRUE(c->as_mesh());
    EXPECT_EQ(c->bounded_region_count(), 0);
    ASSERT_EQ(c->films().size(), 1u);
    EXPECT_TRUE(c->films()[0].open());
    EXPECT_DOUBLE_EQ(c->films()[0].area, 1.0);
    EXPECT_EQ(c->as_mesh()->open_edge_count(), 4u);
    EXPECT_DOUBLE_EQ(c->as_mesh()->open_edge_length(), 4.0);
    // An open film keeps the winding of its file: the right-hand normal of 0 1 2 3 is +z.
    for (const auto& n : c->as_mesh()->mesh().normals) EXPECT_NEAR(n.z, 1.0, 1e-15);
    // A bodies CSV given explicitly must exist.
    ClusterOptions o;
    o.bodies_path = dir.path("none.csv");
    EXPECT_EQ(error_of([&] { make_cluster(dir.path("square.off"), o); }),
              dir.path("none.csv") + ": cannot open bodies CSV: no such file");
    // 0,0 rows are open films; other equal pairs are still errors.
    dir.write("sq.off", kSquareOff);
    dir.write("sq.bodies.csv", "facet_index,frontbody,backbody\n0,0,0\n");
    EXPECT_TRUE(make_cluster(dir.path("sq.off"))->films()[0].open());
    dir.write("sq.bodies.csv", "facet_index,frontbody,backbody\n0,1,1\n");
    EXPECT_EQ(error_of([&] { make_cluster(dir.path("sq.off")); }),
              dir.path("sq.bodies.csv") +
                  ":2: facet 0: frontbody and backbody are both 1 (a film separates two different bodies; 0,0 is an "
                  "open film with air on both sides)");
}

TEST(MeshFiles, PlyAndObjWrittenByExportReadBackWithTheirRegions) {
    TempDir dir;
    const auto db = make_cluster("double-bubble:0.5");
    const TriangleMesh t = db->tessellate(8);
    const WeldedMesh w = weld(t);
    write_ply(dir.path("db.ply"), w);
    write_obj(dir.path("db.obj"), t);
    write_evolver(dir.path("db.off"), "", w);
    const auto off = make_cluster(dir.path("db.off"));
    for (const char* name : {"db.ply", "db.obj"}) {
        SCOPED_TRACE(name);
        const auto c = make_cluster(dir.path(name));
        ASSERT_TRUE(c->as_mesh());
        EXPECT_EQ(c->films().size(), 3u);
        EXPECT_EQ(c->borders().size(), 1u);
        EXPECT_EQ(c->bounded_region_count(), 2);
        EXPECT_EQ(c->as_mesh()->mesh().triangle_count(), t.triangle_count());
        EXPECT_EQ(c->as_mesh()->open_edge_count(), 0u);
        for (int r = 1; r <= 2; ++r)
            EXPECT_NEAR(c->regions()[size_t(r)].volume, off->regions()[size_t(r)].volume, 1e-12);
    }
}

TEST(MeshFiles, PlyAndObjWithoutRegionsLoadAsOpenFilms) {
    TempDir dir;
    const std::string ply_header =
        "ply\nformat ascii 1.0\ncomment a square\nelement vertex 4\nproperty float x\nproperty float y\n"
        "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
    const auto a = make_cluster(dir.write("sq.ply", ply_header + "0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n"));
    ASSERT_EQ(a->films().size(), 1u);
    EXPECT_TRUE(a->films()[0].open());
    EXPECT_DOUBLE_EQ(a->films()[0].area, 1.0);
    // The same square as binary little-endian PLY with double coordinates.
    std::string bin =
        "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty double x\nproperty double y\n"
        "property double z\nelement face 1\nproperty list uchar uint vertex_indices\nend_header\n";
    const double xyz[4][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    for (const auto& p : xyz)
        for (double v : p) bin.append(reinterpret_cast<const char*>(&v), 8);
    bin += '\x04';
    for (std::uint32_t i : {0u, 1u, 2u, 3u}) bin.append(reinterpret_cast<const char*>(&i), 4);
    const auto b = make_cluster(dir.write("sqb.ply", bin));
    EXPECT_TRUE(b->films()[0].open());
    EXPECT_DOUBLE_EQ(b->films()[0].area, 1.0);
    // OBJ: v/vt/vn indices, a negative (relative) index, comments and groups.
    const auto o = make_cluster(dir.write("sq.obj",
                                          "# square\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 0 1\n"
                                          "g top\nf 1//1 2//1 3//1 -1//1\n"));
    EXPECT_TRUE(o->films()[0].open());
    EXPECT_DOUBLE_EQ(o->films()[0].area, 1.0);
    // Bad input names the file and line.
    EXPECT_EQ(
        error_of([&] { make_cluster(dir.write("bad.ply", ply_header + "0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 9\n")); }),
        dir.path("bad.ply") + ":15: face 0: vertex index 9 out of range [0, 4)");
    EXPECT_EQ(error_of([&] { make_cluster(dir.write("short.ply", ply_header + "0 0 0\n1 0 0\n")); }),
              dir.path("short.ply") + ":13: unexpected end of file (vertex 2 x): the file is truncated");
    EXPECT_EQ(error_of([&] { make_cluster(dir.write("bad.obj", "v 0 0 0\nv 1 0 0\nf 1 2 3\n")); }),
              dir.path("bad.obj") + ":3: face vertex index 3 out of range (2 vertices so far)");
    EXPECT_EQ(error_of([&] { make_cluster(dir.write("x.stl", "solid\n")); }),
              dir.path("x.stl") +
                  ": unknown mesh format '.stl': expected a Surface Evolver datafile (.fe) or dump (.dmp), or .off, "
                  ".ply, .obj");
}
