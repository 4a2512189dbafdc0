// Surface Evolver files: dumps and datafiles read against Evolver's own figures, open films and
// wire frames, Evolver's face splitting and orientation rules, its syntax, and bad input.
//
// Independent references: the NAME.evolver.txt beside each dump holds what Surface Evolver 2.70
// printed for the surface it dumped (total_area, body volumes, with 17 significant digits;
// scripts/make-evolver-dumps.sh made them with Evolver itself), and closed forms (a regular
// polygon's perimeter, the cube frame's edge length, boxes of unit cubes).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <set>
#include <sstream>

#include "common/error.h"
#include "geometry/cluster_factory.h"
#include "geometry/evolver_io.h"
#include "geometry/mesh_io.h"
#include "support/error_of.h"

using namespace plateau;
using namespace plateau::geometry;
namespace fs = std::filesystem;
using plateau::test::error_of;

namespace {

const std::string kTests = std::string(PLATEAU_TEST_DATA_DIR) + "/evolver/";
const std::string kData = std::string(PLATEAU_DATA_DIR) + "/evolver/";

/// What Evolver printed for a dump (NAME.evolver.txt).
struct Figures {
    double total_area = NAN;
    std::map<long, double> volume, target, pressure;
    long vertices = -1, edges = -1, facets = -1, bodies = -1;
};

Figures figures(const std::string& path) {
    std::ifstream in(path);
    EXPECT_TRUE(in) << path;
    Figures f;
    std::string line;
    while (std::getline(in, line)) {
        std::istringstream s(line);
        std::string key;
        s >> key;
        if (key == "total_area") s >> f.total_area;
        if (key == "counts") s >> f.vertices >> f.edges >> f.facets >> f.bodies;
        if (key == "body") {
            long id = 0;
            double v = 0, t = 0, p = 0;
            s >> id >> v >> t >> p;
            f.volume[id] = v;
            f.target[id] = t;
            f.pressure[id] = p;
        }
    }
    return f;
}

std::unique_ptr<MeshCluster> load(const std::string& path) {
    Placement none;
    none.fit = Placement::Fit::None;
    return load_evolver_file_cluster(path, none);
}

double total_area(const Cluster& c) {
    double a = 0;
    for (const auto& f : c.films()) a += f.area;
    return a;
}

std::vector<double> all_angles(const Cluster& c) {
    std::vector<double> a;
    for (const auto& b : c.borders())
        for (const auto& s : b.sector_angles_deg) a.insert(a.end(), s.begin(), s.end());
    return a;
}

void expect_rel(double got, double want, double tol, const std::string& what) {
    EXPECT_LE(std::abs(got - want), tol * std::abs(want)) << what << ": " << got << " vs Evolver's " << want;
}

/// Evolver's figures for a dump against Plateau's reading of it: total area and every body's
/// volume to 1e-9 relative, and the element counts.
void expect_matches_evolver(const std::string& dmp, const std::string& txt) {
    SCOPED_TRACE(dmp);
    const Figures f = figures(txt);
    const auto c = load(dmp);
    const EvolverFacts* facts = c->evolver_facts();
    ASSERT_TRUE(facts);
    EXPECT_TRUE(facts->dump);
    expect_rel(total_area(*c), f.total_area, 1e-9, "total area");
    EXPECT_EQ(c->bounded_region_count(), f.bodies);
    EXPECT_EQ(static_cast<long>(facts->file_faces), f.facets);
    EXPECT_EQ(static_cast<long>(facts->file_edges), f.edges);
    for (const auto& b : facts->bodies) {
        ASSERT_TRUE(f.volume.count(b.id));
        expect_rel(c->regions()[size_t(b.region)].volume, f.volume.at(b.id), 1e-9, "body " + std::to_string(b.id));
        expect_rel(b.rule_volume, f.volume.at(b.id), 1e-9, "Evolver's definition, body " + std::to_string(b.id));
        // The dump's own /*actual:*/ volume (15 digits) and its prescribed volume.
        expect_rel(b.volume, f.volume.at(b.id), 1e-12, "dump's actual volume of body " + std::to_string(b.id));
        expect_rel(b.target_volume, f.target.at(b.id), 1e-12, "target volume of body " + std::to_string(b.id));
        expect_rel(c->regions()[size_t(b.region)].target_volume, f.target.at(b.id), 1e-12, "region target");
    }
}

}  // namespace

TEST(EvolverFile, DumpsMatchEvolversAreaAndVolumes) {
    for (const char* name : {"cube_r1", "cat_open", "octa_frame", "skew_box", "tetra_plus", "tetra_minus"})
        expect_matches_evolver(kTests + name + ".dmp", kTests + name + ".evolver.txt");
}

TEST(EvolverFile, ShippedClustersMatchEvolversAreaAndVolumes) {
    for (const char* name : {"cluster5", "cubeframe"})
        expect_matches_evolver(kData + name + ".dmp", kData + name + ".evolver.txt");
}

// Evolver's cat.fe relaxed as its own gogo4 sets it up (zmax 0.55, rmax cosh(zmax)), refined
// twice: one open film, no bodies, its two rings of fixed boundary vertices (coordinates from
// the dump's /* ( x y z ) */ comments) the free edges: 6·2² = 24 per ring, on circles of
// radius rmax — each ring nearly a regular 24-gon of perimeter 2·24·rmax·sin(π/24) (Evolver
// extrapolates the parameters of new boundary vertices, so they are not exactly evenly
// spaced; the perimeter is stationary under such shifts, hence within 1e-9).
TEST(EvolverFile, OpenCatenoidLoadsWithItsFreeEdgesCounted) {
    const auto c = load(kTests + "cat_open.dmp");
    EXPECT_EQ(c->bounded_region_count(), 0);
    ASSERT_EQ(c->films().size(), 1u);
    EXPECT_TRUE(c->films()[0].open());
    EXPECT_EQ(c->films()[0].region_front, 0);
    EXPECT_EQ(c->open_edge_count(), 48u);
    const double rmax = std::cosh(0.55);
    const double perimeters = 2 * 24 * 2 * rmax * std::sin(std::numbers::pi / 24);
    EXPECT_NEAR(c->open_edge_length(), perimeters, 1e-9 * perimeters);
    EXPECT_TRUE(c->borders().empty());  // no edge where three films meet: no angles
    EXPECT_EQ(c->orientation_conflict_count(), 0u);
    // Every ring vertex lies on its circle (|z| = zmax, x² + y² = rmax²).
    const auto& m = c->mesh();
    size_t on_rings = 0;
    for (const auto& p : m.positions)
        if (std::abs(std::abs(p.z) - 0.55) < 1e-12) {
            EXPECT_NEAR(std::hypot(p.x, p.y), rmax, 1e-12);
            ++on_rings;
        }
    EXPECT_EQ(on_rings, 48u);
}

// The film on a cube frame: 13 open films meeting in threes along 12 Plateau borders, four of
// them at each corner of the central square; the frame's 12 edges of length 2 are the free
// edges (total 24), refined three times (96 edges).
TEST(EvolverFile, FrameFilmMeasuresAnglesOnlyWhereThreeFilmsMeet) {
    const auto c = load(kData + "cubeframe.dmp");
    EXPECT_EQ(c->bounded_region_count(), 0);
    EXPECT_EQ(c->films().size(), 13u);
    for (const auto& f : c->films()) EXPECT_TRUE(f.open());
    EXPECT_EQ(c->borders().size(), 12u);
    EXPECT_EQ(c->junctions().size(), 4u);
    EXPECT_EQ(c->open_edge_count(), 96u);
    EXPECT_NEAR(c->open_edge_length(), 24.0, 1e-12);
    size_t triple_edges = 0;
    for (const auto& b : c->borders()) {
        EXPECT_EQ(b.regions, (std::array<int, 3>{0, 0, 0}));
        triple_edges += b.sector_angles_deg.size();
        for (const auto& s : b.sector_angles_deg) EXPECT_NEAR(s[0] + s[1] + s[2], 360.0, 1e-9);
    }
    const AngleStats s = angle_stats(all_angles(*c));
    EXPECT_EQ(s.count, 3 * triple_edges);
    // Plateau's 120°, to the flat-triangle error of this triangulation.
    EXPECT_NEAR(s.median, 120.0, 1.0);
    EXPECT_LT(s.max_deviation_from_120, 8.0);
}

// Faces of more than three edges: Evolver adds a vertex at the mean of the face's vertices and
// one triangle per edge. Evolver's own area and volume of skew_box.fe right after loading
// (skew_box.evolver.txt) need exactly that split (the faces are not planar).
TEST(EvolverFile, FacesOfFourOrMoreEdgesAreSplitAsEvolverSplitsThem) {
    const Figures f = figures(kTests + "skew_box.evolver.txt");
    const auto c = load(kTests + "skew_box.fe");
    const EvolverFacts* facts = c->evolver_facts();
    ASSERT_TRUE(facts);
    EXPECT_FALSE(facts->dump);
    EXPECT_EQ(facts->added_centres, 6u);
    EXPECT_EQ(c->mesh().triangle_count(), 5u + 4 + 4 + 4 + 4 + 5);
    EXPECT_EQ(static_cast<long>(c->mesh().triangle_count()), f.facets);
    expect_rel(total_area(*c), f.total_area, 1e-12, "area");
    expect_rel(c->regions()[1].volume, f.volume.at(1), 1e-12, "volume");
    EXPECT_EQ(c->regions()[1].target_volume, 2.2);
    EXPECT_EQ(facts->parameters.size(), 1u);
    EXPECT_EQ(facts->parameters[0].first, "height");
}

// Evolver's rule: a face listed with + in a body has its right-hand normal pointing out of the
// body; with −, into it. tetra_minus.fe reverses face 1's loop and lists it with −: the same
// surface as tetra_plus.fe, the volume Evolver printed for both.
TEST(EvolverFile, MinusSignInABodyFlipsThatFace) {
    const EvolverSurface plus = read_evolver_file(kTests + "tetra_plus.fe");
    const EvolverSurface minus = read_evolver_file(kTests + "tetra_minus.fe");
    ASSERT_EQ(plus.face_ids[0], 1);
    ASSERT_EQ(minus.face_ids[0], 1);
    EXPECT_EQ(plus.front_back[0], (std::array<int, 2>{1, 0}));   // + : body 1 is its front
    EXPECT_EQ(minus.front_back[0], (std::array<int, 2>{0, 1}));  // − : body 1 is its back
    for (const char* name : {"tetra_plus", "tetra_minus"}) {
        SCOPED_TRACE(name);
        const Figures f = figures(kTests + name + ".evolver.txt");
        const auto c = load(kTests + name + ".fe");
        expect_rel(c->regions()[1].volume, 1.0 / 6, 1e-15, "volume");
        expect_rel(c->regions()[1].volume, f.volume.at(1), 1e-12, "Evolver's volume");
        // After loading, face 1 (on z = 1) has its normal out of body 1, along −z.
        const auto& m = c->mesh();
        const auto& T = m.triangles[0];
        const Vec3 n = (m.positions[T[1]] - m.positions[T[0]]).cross(m.positions[T[2]] - m.positions[T[0]]);
        EXPECT_LT(n.z, 0);
        EXPECT_EQ(m.triangle_front[0], 1);
        EXPECT_EQ(c->orientation_conflict_count(), 0u);
    }
}

// A QUADRATIC dump: the midpoint vertices are dropped, the note says so, and the flat
// triangles' area is below Evolver's curved one (a convex body: each flat triangle is inside
// its curved patch), within 10 % for this coarse surface (96 faces).
TEST(EvolverFile, QuadraticDumpKeepsTheCornerVertices) {
    const Figures f = figures(kTests + "cube_quadratic.evolver.txt");
    const auto c = load(kTests + "cube_quadratic.dmp");
    const EvolverFacts* facts = c->evolver_facts();
    ASSERT_TRUE(facts);
    EXPECT_EQ(facts->model, "quadratic");
    ASSERT_FALSE(facts->notes.empty());
    EXPECT_NE(facts->notes[0].find("QUADRATIC model: the films are the flat triangles between the corner vertices"),
              std::string::npos);
    // Corners only: V − E + F = 2 for the sphere-like surface.
    const long V = static_cast<long>(c->mesh().vertex_count()), F = static_cast<long>(c->mesh().triangle_count());
    EXPECT_EQ(V - f.edges + F, 2);
    EXPECT_LT(total_area(*c), f.total_area);
    EXPECT_GT(total_area(*c), 0.9 * f.total_area);
}

// The datafile of the shipped cluster: boxes of unit cubes, so volumes 1, 1, 2, 4, 4 exactly.
TEST(EvolverFile, ClusterDatafileHasTheVolumesOfItsBoxes) {
    const auto c = load(kData + "cluster5.fe");
    ASSERT_EQ(c->bounded_region_count(), 5);
    const double v[] = {1, 1, 2, 4, 4}, target[] = {0.6, 1.0, 1.5, 2.6, 3.4};
    for (int r = 1; r <= 5; ++r) {
        EXPECT_NEAR(c->regions()[size_t(r)].volume, v[r - 1], 1e-14) << r;
        EXPECT_EQ(c->regions()[size_t(r)].target_volume, target[r - 1]) << r;
    }
    EXPECT_EQ(c->films().size(), 13u);
    EXPECT_EQ(c->borders().size(), 14u);
    EXPECT_EQ(c->junctions().size(), 7u);
    EXPECT_EQ(c->open_edge_count(), 0u);
    EXPECT_EQ(c->orientation_conflict_count(), 0u);
}

// Evolver's lexical rules (manual, "General syntax"): /* */ and // comments, a trailing
// backslash splicing lines, commas, colons and semicolons as whitespace, case-insensitive
// keywords, #define macros, a sign after whitespace starting a new expression ("0 -rad 0"),
// D exponents, hex numbers, expressions with PARAMETERs and pi.
TEST(EvolverFile, ReadsEvolversSyntax) {
    const char* text =
        "// a datafile\n"
        "PARAMETER rad = 2   /* radius */\n"
        "parameter half = rad/2\n"
        "#define TOP 0x3\n"
        "Vertices\n"
        "1  rad 0 0  fixed  // comment\n"
        "2  0 -rad 0 constraint 1 2\n"
        "3, 0, 0, TOP\n"
        "4  -half*2 +0.5D1 sqrt(4)-2\n"
        "EDGES\n"
        "1 1 2 ;\n"
        "2 2 3 :\n"
        "3 3 1 color red\n"
        "4 1 4\n"
        "5 4 2 tension 0\n"
        "Facets\n"
        "1 1 2 3 \\\n"
        "  color green\n"
        "2 -1 4 5\n"
        "read\n"
        "this is not read: g 5\n";
    EvolverSurface s;
    ASSERT_EQ(error_of([&] { s = parse_evolver_file(text, "syntax.fe"); }), "(no error)");
    ASSERT_EQ(s.positions.size(), 4u);
    EXPECT_EQ(s.positions[0], Vec3(2, 0, 0));
    EXPECT_EQ(s.positions[1], Vec3(0, -2, 0));
    EXPECT_EQ(s.positions[2], Vec3(0, 0, 3));
    EXPECT_EQ(s.positions[3], Vec3(-2, 5, 0));
    ASSERT_EQ(s.triangles.size(), 2u);
    EXPECT_EQ(s.triangles[1], (std::array<int, 3>{1, 0, 3}));  // −1 runs 2 → 1
    EXPECT_EQ(s.lines[0], 17);
    EXPECT_EQ(s.lines[1], 19);
    EXPECT_EQ(s.facts.open_faces, 2u);
    ASSERT_EQ(s.facts.parameters.size(), 2u);
    EXPECT_EQ(s.facts.parameters[1].second, 1.0);
}

// A datafile's boundary formulas (plain arithmetic in p1 and PARAMETERs) place its boundary
// vertices, as in Evolver's cat.fe: x = RMAX cos p1, y = RMAX sin p1, z = ±ZMAX.
TEST(EvolverFile, DatafileBoundaryFormulasPlaceTheirVertices) {
    const char* text =
        "PARAMETER RMAX = 1.5088795\nPARAMETER ZMAX = 1.0\n"
        "boundary 1 parameters 1\nx1: RMAX * cos(p1)\nx2: RMAX * sin(p1)\nx3: ZMAX\n"
        "boundary 2 parameters 1 x1: RMAX * cos(p1) x2: RMAX * sin(p1) x3: -ZMAX\n"
        "vertices\n1 0.00 boundary 1 fixed\n2 2*pi/3 boundary 1 fixed\n3 4*pi/3 boundary 1 fixed\n"
        "4 0.00 boundary 2 fixed\n5 2*pi/3 boundary 2 fixed\n6 4*pi/3 boundary 2 fixed\n"
        "edges\n1 1 2 boundary 1 fixed\n2 2 3 boundary 1\n3 3 1 boundary 1\n4 4 5 boundary 2\n5 5 6 boundary 2\n"
        "6 6 4 boundary 2\n7 1 4\n8 2 5\n9 3 6\n"
        "faces\n1 1 8 -4 -7\n2 2 9 -5 -8\n3 3 7 -6 -9\n";
    EvolverSurface s;
    ASSERT_EQ(error_of([&] { s = parse_evolver_file(text, "rings.fe"); }), "(no error)");
    const double R = 1.5088795;
    for (int k = 0; k < 3; ++k) {
        const double a = 2 * std::numbers::pi * k / 3;
        EXPECT_NEAR(s.positions[size_t(k)].x, R * std::cos(a), 1e-15);
        EXPECT_NEAR(s.positions[size_t(k)].y, R * std::sin(a), 1e-15);
        EXPECT_EQ(s.positions[size_t(k)].z, 1.0);
    }
    EXPECT_EQ(s.triangles.size(), 12u);  // three quads split at their centres
    EXPECT_EQ(s.facts.added_centres, 3u);
    // A formula that is not plain arithmetic is refused, naming the line and pointing to Evolver.
    const std::string bad = std::string(text).replace(std::string(text).find("x3: ZMAX"), 8, "x3: zfix");
    EXPECT_EQ(error_of([&] { parse_evolver_file(bad, "rings.fe"); }),
              "rings.fe:9: vertex 1 is on boundary 1, whose formula X3 (line 6) Plateau cannot evaluate: 'zfix', "
              "which is not a number, a PARAMETER, pi or a math function. Plateau evaluates plain arithmetic "
              "(numbers, + - * / ^, math functions, pi, PARAMETERs, p1..); let Evolver place the vertices: plateau "
              "cluster evolve rings.fe");
}

// Malformed files: one error naming the file and line (Plateau never guesses).
TEST(EvolverFile, MalformedFilesNameTheFileAndLine) {
    const std::string head = "vertices\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n";
    const std::string edges = "edges\n1 1 2\n2 2 3\n3 3 1\n";
    auto err = [](const std::string& t) { return error_of([&] { parse_evolver_file(t, "bad.fe"); }); };
    EXPECT_EQ(err(head + edges + "faces\n1 1 2 3\n"), "(no error)");
    // A truncated section, a truncated file.
    EXPECT_EQ(err(head + edges + "faces\n"), "bad.fe:10: the faces section is empty: the file ends there (truncated?)");
    EXPECT_EQ(err(head + edges),
              "bad.fe:9: no faces: the file ends after its edges (Plateau needs the faces section; a "
              "truncated file?)");
    EXPECT_EQ(err(head + edges + "faces\n1 1 2 3\nbodies\n1 1 \\\n"),
              "bad.fe:13: the file ends after a line continued with a backslash: the file is truncated");
    // References to missing elements.
    EXPECT_EQ(err(head + "edges\n1 1 2\n2 2 9\n"), "bad.fe:8: edge 2: vertex 9 is not defined");
    EXPECT_EQ(err(head + edges + "faces\n1 1 2 7\n"), "bad.fe:11: face 1: edge 7 is not defined");
    EXPECT_EQ(err(head + edges + "faces\n1 1 2 3\nbodies\n1 1 2\n"), "bad.fe:13: body 1: face 2 is not defined");
    // Element numbers beyond any element (and beyond the range of long, found by fuzzing).
    const std::string huge = "99999999999999999999";
    EXPECT_EQ(err(head + "edges\n1 1 " + huge + "\n"), "bad.fe:7: edge 1: number " + huge + " is too large");
    EXPECT_EQ(err(head + edges + "faces\n1 1 2 " + huge + "\n"), "bad.fe:11: face 1: number " + huge + " is too large");
    EXPECT_EQ(err(head + edges + "faces\n1 1 2 3\nbodies\n1 -" + huge + "\n"),
              "bad.fe:13: body 1: number -" + huge + " is too large");
    // A face loop that does not close.
    EXPECT_EQ(err(head + edges + "faces\n1 1 -2 3\n"),
              "bad.fe:11: face 1: the edge loop does not close: edge 1 ends at vertex 2 but the next edge -2 starts at "
              "vertex 3");
    EXPECT_EQ(err(head + edges + "faces\n1 1 2\n"), "bad.fe:11: face 1 has 2 edges: a face needs at least 3");
    // Unknown and unsupported model keywords.
    EXPECT_EQ(err("QUADRATC\n" + head + edges + "faces\n1 1 2 3\n"),
              "bad.fe:1: unknown keyword 'quadratc' in the top section (did you mean 'quadratic'?)");
    EXPECT_EQ(err("TORUS\n" + head),
              "bad.fe:1: the torus model (TORUS) is not supported: Plateau reads soapfilm "
              "surfaces in ordinary 3D space (no torus, no symmetry group, no string model)");
    EXPECT_NE(err("symmetry_group \"rotate\"\n" + head).find("bad.fe:1: a symmetry group (SYMMETRY_GROUP)"),
              std::string::npos);
    EXPECT_NE(err("STRING\n" + head).find("bad.fe:1: the string model (STRING) is not supported"), std::string::npos);
    EXPECT_NE(err("space_dimension 4\n" + head).find("bad.fe:1: a space of dimension other than 3 (SPACE_DIMENSION 4)"),
              std::string::npos);
    // Bodies: a face listed twice with the same sign, or with both signs.
    EXPECT_EQ(err(head + edges + "faces\n1 1 2 3\nbodies\n1 1\n2 1\n"),
              "bad.fe:14: body 2: face 1 is already listed with + in body 1 (one body on each side of a face)");
    EXPECT_EQ(err(head + edges + "faces\n1 1 2 3\nbodies\n1 1 -1\n"),
              "bad.fe:13: body 1 lists face 1 with both signs (a face separates two different bodies)");
    // Lexical errors and numbers.
    EXPECT_EQ(err("/* never closed\n" + head), "bad.fe:1: unterminated comment: '/*' without a closing '*/'");
    EXPECT_EQ(err("vertices\n1 0 0\n"), "bad.fe:2: vertex 1: expected 3 coordinates, found 2");
    EXPECT_EQ(err("vertices\n1 0 0 0\n1 1 0 0\n"), "bad.fe:3: vertex 1 is defined twice (first at line 2)");
    EXPECT_EQ(err("vertices\n1 0 rmax 0\n"),
              "bad.fe:2: vertex 1: expected 3 coordinates, found 1 before 'rmax' (not a number, PARAMETER or vertex "
              "attribute)");
    EXPECT_EQ(err("vertices\n1 0 0 1e999\n"), "bad.fe:2: number '1e999' is out of range");
    EXPECT_EQ(err("#include \"other.fe\"\n"),
              "bad.fe:1: #include is not supported: Plateau reads one file (paste the included file in, or let Evolver "
              "read it: plateau cluster evolve)");
    EXPECT_EQ(err(std::string("vertices\n1 0 0 0\x01\n")),
              "bad.fe:2: unexpected character '\\x01': this is not an Evolver datafile or dump");
    EXPECT_EQ(err(""), "bad.fe: empty file: not an Evolver datafile or dump");
    EXPECT_EQ(err(head + "faces\n1 1 2 3\nedges\n"), "bad.fe:7: face 1: edge 1 is not defined");
    EXPECT_EQ(err(head + edges + "bodies\n1 1\nfaces\n1 1 2 3\n"), "bad.fe:11: body 1: face 1 is not defined");
}

// Files through the cluster factory: the right reader by extension, errors naming the file.
// Evolver's volume of a body is the facet integral ∫ z dx dy (or (x, y, z)/3 · n under
// SYMMETRIC_CONTENT), the CONTENT edge integrals and VOLCONST (Evolver's manual, "Body volume").
// Every expected volume below is Evolver's own: Surface Evolver 2.70 (evolver-nox-d -x) loading
// the datafile shown and printing body[1].volume with 17 digits.
namespace {
/// Evolver's tankex.fe (SYMMETRIC_CONTENT, a tank wall of constraint 2 with CONTENT, a flat
/// base) without its energies, named quantity and READ section, with `extra` prepended and the
/// wall's edge lines and the face lines given.
std::string tank(const std::string& extra, const std::string& edges, const std::string& faces) {
    return extra + R"(
SYMMETRIC_CONTENT
PARAMETER ENDT = 0.707
PARAMETER WALLT = 0.707
#define TR 1.00
constraint 1
function: y = 0
#define vstuff (TR^2/3*y/(x^2 + z^2))
constraint 2 CONVEX
function: x^2 + z^2 = TR^2
content:
c1: vstuff*z - z*y/6 + vstuff*z/2
c2: 0
c3: -vstuff*x + x*y/6 - vstuff*x/2
vertices
1 0.5 0.0 0.5 constraint 1
2 0.5 0.0 -0.5 constraint 1
3 -0.5 0.0 -0.5 constraint 1
4 -0.5 0.0 0.5 constraint 1
5 1.0 0.5 0.0 constraint 2
6 0.0 0.5 -1.0 constraint 2
7 -1.0 0.5 0.0 constraint 2
8 0.0 0.5 1.0 constraint 2
edges
1 2 1 constraint 1
2 1 4 constraint 1
3 4 3 constraint 1
4 3 2 constraint 1
)" + edges +
           R"(
9 1 8
10 1 5
11 2 5
12 2 6
13 3 6
14 3 7
15 4 7
16 4 8
faces
)" + faces +
           R"(
bodies
1 1 2 3 4 5 6 7 8 volume 0.6
)";
}
const std::string kWall = "5 5 6 constraint 2\n6 6 7 constraint 2\n7 7 8 constraint 2\n8 8 5 constraint 2";
const std::string kTankFaces =
    "1 13 6 -14\n2 3 14 -15\n3 15 7 -16\n4 2 16 -9\n5 9 8 -10\n6 1 10 -11\n7 11 5 -12\n8 4 12 -13";
double tank_volume(const std::string& text) {
    const EvolverSurface s = parse_evolver_file(text, "tank.fe");
    EXPECT_EQ(s.facts.bodies.size(), 1u);
    return s.facts.bodies.at(0).rule_volume;
}
}  // namespace

TEST(EvolverFile, ContentIntegralsUseEvolversQuadrature) {
    // The wall's content is not a polynomial along a chord of the cylinder: Evolver's 2-point
    // Gauss rule (INTEGRAL_ORDER_1D 3) gives 0.2917 per wall edge, the exact integral 0.3094.
    EXPECT_NEAR(tank_volume(tank("", kWall, kTankFaces)), 0.6666666666666663, 1e-14);
    // Three points with INTEGRAL_ORDER_1D 5.
    EXPECT_NEAR(tank_volume(tank("integral_order_1d 5", kWall, kTankFaces)), 0.75, 1e-14);
    // Without SYMMETRIC_CONTENT the facets' ∫ z dx dy replaces their (x, y, z)/3 · n.
    std::string plain = tank("", kWall, kTankFaces);
    plain.erase(plain.find("SYMMETRIC_CONTENT"), 17);
    EXPECT_NEAR(tank_volume(plain), 0.33333333333333304, 1e-14);
    // A wall edge FIXED still counts; an edge reversed (and used reversed) is the same edge.
    EXPECT_NEAR(
        tank_volume(tank("", "5 5 6 constraint 2 fixed\n6 6 7 constraint 2\n7 7 8 constraint 2\n8 8 5 constraint 2",
                         kTankFaces)),
        0.6666666666666663, 1e-14);
    std::string faces = kTankFaces;
    faces.replace(faces.find("7 11 5 -12"), 10, "7 11 -5 -12");
    EXPECT_NEAR(
        tank_volume(tank("", "5 6 5 constraint 2\n6 6 7 constraint 2\n7 7 8 constraint 2\n8 8 5 constraint 2", faces)),
        0.6666666666666663, 1e-14);
}

TEST(EvolverFile, BoundaryContentEntersWithEvolversSign) {
    // Evolver's column.fe without its energies and READ section: a skewed hexagonal column
    // between two rings, open at the top, where boundary 1's CONTENT ZH·x dy stands for the
    // missing lid (ZH times its area, 3√3/2 RAD²: 0.00051961524227066). Evolver 2.70 prints
    // 0.00051961524227066313, also with the first top edge reversed (and used reversed): a
    // boundary's content enters with the sign opposite to the constraints' rule.
    const auto column = [](bool reversed) {
        std::string t = R"(
parameter RAD = 0.05
parameter ZH = 0.08
parameter SHIFT = 0.025
BOUNDARY 1 PARAMETERS 1
X1: RAD*cos(P1)
X2: RAD*sin(P1) + SHIFT
X3: ZH
CONTENT
c1: 0
c2: ZH*x
c3: 0
BOUNDARY 2 PARAMETERS 1
X1: RAD*cos(P1)
X2: RAD*sin(P1)
X3: 0
vertices
)";
        for (int ring = 0; ring < 2; ++ring)
            for (int k = 0; k < 6; ++k)
                t += std::to_string(6 * ring + k + 1) + " " + std::to_string(k) + "*pi/3 boundary " +
                     std::to_string(ring + 1) + " fixed\n";
        t += "edges\n";
        for (int ring = 0; ring < 2; ++ring)
            for (int k = 0; k < 6; ++k) {
                int a = 6 * ring + k + 1, b = 6 * ring + (k + 1) % 6 + 1;
                if (reversed && ring == 0 && k == 0) std::swap(a, b);
                t += std::to_string(6 * ring + k + 1) + " " + std::to_string(a) + " " + std::to_string(b) +
                     " boundary " + std::to_string(ring + 1) + " fixed\n";
            }
        for (int k = 0; k < 6; ++k)
            t += std::to_string(k + 13) + " " + std::to_string(k + 1) + " " + std::to_string(k + 7) + "\n";
        t += "faces\n";
        for (int k = 0; k < 6; ++k)
            t += std::to_string(k + 1) + " " + (reversed && k == 0 ? "" : "-") + std::to_string(k + 1) + " " +
                 std::to_string(k + 13) + " " + std::to_string(k + 7) + " -" + std::to_string((k + 1) % 6 + 13) + "\n";
        return t + "bodies\n1 1 2 3 4 5 6 volume 0.00045\n";
    };
    for (bool reversed : {false, true}) {
        SCOPED_TRACE(reversed ? "first top edge reversed" : "as in column.fe");
        const EvolverSurface s = parse_evolver_file(column(reversed), "column.fe");
        ASSERT_EQ(s.facts.bodies.size(), 1u);
        EXPECT_NEAR(s.facts.bodies[0].rule_volume, 0.00051961524227066313, 1e-18);
        EXPECT_NEAR(s.facts.bodies[0].rule_volume, 0.08 * 1.5 * std::sqrt(3.0) * 0.05 * 0.05, 1e-18);
    }
}

TEST(EvolverFile, ContentPlateauCannotEvaluateLeavesTheVolumeOutWithANote) {
    std::string text = tank("", kWall, kTankFaces);
    text.replace(text.find("c2: 0"), 5, "c2: quantity_value");
    EvolverSurface s;
    ASSERT_EQ(error_of([&] { s = parse_evolver_file(text, "tank.fe"); }), "(no error)");  // it still loads
    EXPECT_TRUE(std::isnan(s.facts.bodies.at(0).rule_volume));
    const auto has_note = [](const EvolverFacts& f, const std::string& what) {
        return std::any_of(f.notes.begin(), f.notes.end(),
                           [&](const std::string& n) { return n.find(what) != std::string::npos; });
    };
    std::string notes;
    for (const auto& n : s.facts.notes) notes += n + "\n";
    EXPECT_TRUE(has_note(s.facts, "the CONTENT integrand on edge 6 (line 30) cannot be evaluated")) << notes;
    EXPECT_TRUE(has_note(s.facts, "c2 (line 13): 'quantity_value'")) << notes;
}

TEST(EvolverFile, BodyVolumesFollowEvolversFacetIntegralAndVolconst) {
    // The six vertical sides of a hexagonal prism of circumradius 1 and height 1.1 (Evolver's
    // catbody.fe, its vertices given as coordinates), oriented outwards, the rest of the volume
    // in VOLCONST 2π rmax² zmax. ∫ z dx dy vanishes on vertical sides: the volume is VOLCONST,
    // as Evolver 2.70 prints for catbody.fe (3.4557519189487729).
    std::string prism = R"(
parameter rmax = 1
parameter zmax = 0.55
vertices
)";
    for (int ring = 0; ring < 2; ++ring)
        for (int k = 0; k < 6; ++k)
            prism += std::to_string(6 * ring + k + 1) + " rmax*cos(" + std::to_string(k) + "*pi/3) rmax*sin(" +
                     std::to_string(k) + "*pi/3) " + (ring ? "-zmax" : "zmax") + "\n";
    prism += "edges\n";
    for (int k = 0; k < 6; ++k)
        prism += std::to_string(k + 1) + " " + std::to_string(k + 1) + " " + std::to_string((k + 1) % 6 + 1) + "\n";
    for (int k = 0; k < 6; ++k)
        prism += std::to_string(k + 7) + " " + std::to_string(k + 7) + " " + std::to_string((k + 1) % 6 + 7) + "\n";
    for (int k = 0; k < 6; ++k)
        prism += std::to_string(k + 13) + " " + std::to_string(k + 1) + " " + std::to_string(k + 7) + "\n";
    prism += "faces\n";
    for (int k = 0; k < 6; ++k)
        prism += std::to_string(k + 1) + " " + std::to_string(k + 13) + " " + std::to_string(k + 7) + " -" +
                 std::to_string((k + 1) % 6 + 13) + " -" + std::to_string(k + 1) + "\n";
    prism += "bodies\n1 1 2 3 4 5 6 volconst 2*pi*rmax^2*zmax volume 1.1\n";
    const double volconst = 2 * std::numbers::pi * 0.55;
    const EvolverSurface s = parse_evolver_file(prism, "prism.fe");
    ASSERT_EQ(s.facts.bodies.size(), 1u);
    EXPECT_NEAR(s.facts.bodies[0].rule_volume, 3.4557519189487729, 1e-14);
    EXPECT_NEAR(s.facts.bodies[0].rule_volume, volconst, 1e-14);
    // SYMMETRIC_CONTENT: each side adds (distance of its plane from the axis × its area) / 3 =
    // sin(π/3) · 1.1 / 3; Evolver 2.70 on catbody.fe with the keyword: 5.3610078072745377.
    const EvolverSurface sym = parse_evolver_file("SYMMETRIC_CONTENT\n" + prism, "prism.fe");
    EXPECT_NEAR(sym.facts.bodies[0].rule_volume, 5.3610078072745377, 1e-14);
    EXPECT_NEAR(sym.facts.bodies[0].rule_volume, volconst + 6 * std::sin(std::numbers::pi / 3) * 1.1 / 3, 1e-14);
}

TEST(EvolverFile, FactoryReadsEvolverFilesByExtension) {
    const auto c = make_cluster(kData + "cluster5.dmp");
    ASSERT_TRUE(c->as_mesh());
    ASSERT_TRUE(c->as_mesh()->evolver_facts());
    EXPECT_EQ(c->name(), "cluster5.dmp");
    EXPECT_EQ(error_of([&] { make_cluster(kTests + "missing.fe"); }),
              kTests + "missing.fe: cannot open Evolver file: no such file");
    ClusterOptions b;
    b.bodies_path = "x.csv";
    EXPECT_NE(
        error_of([&] { make_cluster(kData + "cluster5.dmp", b); }).find("a bodies CSV applies only to an OFF file"),
        std::string::npos);
    ClusterOptions e;
    e.evolve = "g 5";
    const std::string off = std::string(PLATEAU_DATA_DIR) + "/evolver/double_bubble_equal.off";
    EXPECT_EQ(error_of([&] { make_cluster(off, e); }),
              "cluster '" + off + "': evolve commands apply only to a Surface Evolver datafile or dump (.fe, .dmp)");
    // The up axis rotates the file: z-up Evolver coordinates become y-up, volumes kept.
    ClusterOptions z;
    z.up = 'z';
    const auto up = make_cluster(kTests + "cat_open.dmp", z);
    EXPECT_NEAR(up->bounds().max.y, 0.55, 1e-12);
    EXPECT_NEAR(up->bounds().min.y, -0.55, 1e-12);
}

// Every example datafile of Surface Evolver 2.70 (Debian's evolver-doc) as a user would try it:
// it loads and agrees with what Evolver itself reports for it right after loading, or it is
// refused with one line naming the file, the line and the keyword Plateau does not support.
// Independent reference: examples.evolver.txt, Evolver's own total_area, facet and body counts
// and body volumes for each datafile without its READ section (which Plateau does not run),
// printed with 17 digits by scripts/make-evolver-dumps.sh.
namespace {

struct Example {
    const char* name;
    const char* refused;  ///< the error after "NAME.fe:", or nullptr: the file loads
    /// Loads: "closed": every body is enclosed by its faces, whose volume is Evolver's (to 1e-9);
    /// otherwise the note that says what completes Evolver's volume (VOLCONST, CONTENT). Either
    /// way Plateau's evaluation of Evolver's definition (EvolverBody::rule_volume) is Evolver's.
    const char* volumes = "closed";
    /// Loads: the note that says why Evolver's total_area is not the films' area (nullptr: it is).
    const char* area_note = nullptr;
};

const Example kExamples[] = {
    {"100grain", "7: the string model (STRING) is not supported"},
    {"addload_example", nullptr},
    {"cat", nullptr},
    {"catbody", nullptr, "VOLCONST"},
    {"catman", nullptr},
    {"column", nullptr, "CONTENT integrals"},
    {"crystal", nullptr, "closed", "WULFF crystalline integrand"},
    {"cube", nullptr},
    {"knotty", "8: the string model (STRING) is not supported"},
    {"metric", "8: a space of dimension other than 3 (SPACE_DIMENSION 2) is not supported"},
    {"mound", nullptr},
    {"mylarcube", nullptr},
    {"octa", nullptr},
    {"phelanc", "32: the torus model (TORUS_FILLED) is not supported"},
    {"popstr", "4: the string model (STRING) is not supported"},
    {"qmound", nullptr},
    {"quad", nullptr},
    {"quadm", nullptr},
    {"relaxed", "4: a space of dimension other than 3 (SPACE_DIMENSION 5) is not supported"},
    {"simplex3", "7: a space of dimension other than 3 (SPACE_DIMENSION 4) is not supported"},
    {"slidestr", "17: the string model (STRING) is not supported"},
    {"sphere", nullptr, "CONTENT integrals"},
    {"symtest", "7: a symmetry group (SYMMETRY_GROUP) is not supported"},
    {"tankex", nullptr, "CONTENT integrals"},
    {"twointor", "5: the torus model (TORUS_FILLED) is not supported"},
};

/// examples.evolver.txt: "NAME key values..." lines, grouped by NAME.
std::map<std::string, Figures> example_figures() {
    std::ifstream in(kTests + "examples.evolver.txt");
    EXPECT_TRUE(in);
    std::map<std::string, std::string> text;
    std::string line;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#') continue;
        const size_t sp = line.find(' ');
        text[line.substr(0, sp)] += line.substr(sp + 1) + "\n";
    }
    std::map<std::string, Figures> out;
    for (const auto& [name, t] : text) {
        const fs::path tmp = fs::temp_directory_path() / ("plateau_figures_" + std::to_string(::getpid()) + ".txt");
        std::ofstream(tmp) << t;
        out[name] = figures(tmp.string());
        fs::remove(tmp);
    }
    return out;
}

bool has_note(const EvolverFacts& f, const std::string& what) {
    for (const auto& n : f.notes)
        if (n.find(what) != std::string::npos) return true;
    return false;
}

}  // namespace

TEST(EvolverFile, EveryEvolverExampleLoadsAndAgreesWithEvolverOrIsRefusedInOneLine) {
#ifndef PLATEAU_EVOLVER_EXAMPLES
    GTEST_SKIP() << "Evolver's example datafiles (Debian package evolver-doc) are not installed";
#else
    const std::string dir = std::string(PLATEAU_EVOLVER_EXAMPLES) + "/";
    // The table covers every datafile the package ships.
    std::set<std::string> shipped, listed;
    for (const auto& e : fs::directory_iterator(dir))
        if (e.path().extension() == ".fe") shipped.insert(e.path().stem().string());
    for (const auto& x : kExamples) listed.insert(x.name);
    EXPECT_EQ(shipped, listed);
    const auto evolver = example_figures();
    for (const auto& x : kExamples) {
        SCOPED_TRACE(x.name);
        const std::string path = dir + x.name + ".fe";
        if (x.refused) {
            const std::string err = error_of([&] { load(path); });
            EXPECT_EQ(err.rfind(path + ":" + x.refused, 0), 0u) << err;
            EXPECT_EQ(err.find('\n'), std::string::npos) << err;
            continue;
        }
        ASSERT_TRUE(evolver.count(x.name));
        const Figures& f = evolver.at(x.name);
        std::unique_ptr<MeshCluster> c;
        ASSERT_EQ(error_of([&] { c = load(path); }), "(no error)");
        const EvolverFacts* facts = c->evolver_facts();
        ASSERT_TRUE(facts);
        EXPECT_EQ(static_cast<long>(c->mesh().triangle_count()), f.facets);  // faces split as Evolver splits them
        EXPECT_EQ(c->bounded_region_count(), f.bodies);
        if (x.area_note)
            EXPECT_TRUE(has_note(*facts, x.area_note));
        else
            expect_rel(total_area(*c), f.total_area, 1e-9, "total area");
        for (const auto& b : facts->bodies)
            expect_rel(b.rule_volume, f.volume.at(b.id), 1e-9, "Evolver's definition, body " + std::to_string(b.id));
        if (std::string(x.volumes) != "closed") {
            EXPECT_TRUE(has_note(*facts, x.volumes));
            continue;
        }
        for (const auto& b : facts->bodies)
            expect_rel(c->regions()[size_t(b.region)].volume, f.volume.at(b.id), 1e-9, "body " + std::to_string(b.id));
    }
    // crystal.fe: a unit cube (Evolver's area is its crystalline energy): area 6, closed form.
    EXPECT_NEAR(total_area(*load(dir + "crystal.fe")), 6.0, 1e-12);
#endif
}
