// Plateau geometry — Surface Evolver's own files: datafiles (.fe) and dumps (.dmp, written by
// Evolver's `dump` command) of the soapfilm model (docs/cluster.md, "Surface Evolver files").
//
// What is read: the `vertices`, `edges`, `faces` (or `facets`) and `bodies` sections, PARAMETERs,
// #define macros, parametric BOUNDARY declarations, and what a dump states about the surface
// (`// Total energy:`, `SCALE:`, body `volume`, `/*actual: V*/`, `lagrange_multiplier`). Comments
// (`/* */`, `//`), line splicing (a trailing backslash), and attributes after the numbers are
// handled as Evolver's lexer does; declarations Plateau does not need are skipped, and the READ
// section (commands) is not run.
//
// Conventions (Evolver's, kept exactly):
//   * A face is a loop of signed edges (−e: edge e run from head to tail); the head of each edge
//     is the tail of the next. Its right-hand normal (counter-clockwise loop) is its orientation.
//   * A face listed with + in a body's face list has its normal pointing out of that body (the
//     body is its frontbody); with − it points into it (backbody). Faces in no body have air on
//     both sides: region_front = region_back = 0 (open films, wire frames).
//   * Faces of more than three edges are split as Evolver splits them when it loads a datafile:
//     a new vertex at the mean of the face's vertices and one triangle per edge
//     (edge tail, edge head, centre), each keeping the face's orientation and bodies.
//   * QUADRATIC and LAGRANGE surfaces keep only their corner vertices (the edge ends): the films
//     become flat triangles, so their areas and volumes differ slightly from Evolver's, which
//     integrate over the curved elements; the notes say so.
//   * Vertices on a parametric boundary are given by parameter values. A dump also prints their
//     coordinates in a `/* ( x y z ) */` comment, which is used; otherwise the boundary's
//     formulas are evaluated when they are plain arithmetic (numbers, + − * / ^, parentheses,
//     math functions, pi, PARAMETERs and the boundary parameters p1, p2, …).
//   * Torus, symmetry-group, string, simplex-of-other-dimension and non-3D models are refused
//     with an error naming the keyword.
#pragma once

#include <limits>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "geometry/cluster.h"

namespace plateau::geometry {

/// What an Evolver file (or an Evolver run) states about one body. NaN where nothing is stated.
struct EvolverBody {
    long id = 0;     ///< the body's number in the file
    int region = 0;  ///< the Plateau region it became (bodies in order of their numbers: 1..B)
    long line = 0;   ///< where the file defines it
    double target_volume = std::numeric_limits<double>::quiet_NaN();  ///< `volume` (prescribed)
    double volume = std::numeric_limits<double>::quiet_NaN();  ///< Evolver's computed volume (dump `/*actual:*/`, run)
    double volconst = 0;                                       ///< `volconst`, added by Evolver to its volume
    /// The volume as Evolver defines it, evaluated by Plateau from the file: the facet integral
    /// (∫ z dx dy, or (x, y, z)/3 · n under SYMMETRIC_CONTENT), the CONTENT edge integrals and
    /// `volconst`. For a body its faces close, without content or volconst, the enclosed volume.
    double rule_volume = std::numeric_limits<double>::quiet_NaN();
    double pressure = std::numeric_limits<double>::quiet_NaN();  ///< `pressure` or `lagrange_multiplier`
    bool pressure_prescribed = false;                            ///< the datafile prescribes the pressure
};

/// What an Evolver file states beyond its geometry, and what was simplified on reading it.
struct EvolverFacts {
    std::string path;              ///< the file read
    bool dump = false;             ///< written by Evolver's dump command
    std::string datafile;          ///< a dump's `// datafilename:` (the datafile it came from)
    std::string model = "linear";  ///< "linear", "quadratic" or "lagrange N"
    double energy = std::numeric_limits<double>::quiet_NaN();      ///< a dump's total energy
    double total_area = std::numeric_limits<double>::quiet_NaN();  ///< Evolver's total_area (runs only)
    double scale = std::numeric_limits<double>::quiet_NaN();       ///< a dump's SCALE (last step size)
    std::vector<std::pair<std::string, double>> parameters;        ///< PARAMETERs, as declared
    std::vector<EvolverBody> bodies;
    size_t file_vertices = 0, file_edges = 0, file_faces = 0;  ///< element counts in the file
    size_t added_centres = 0;        ///< vertices added to split faces of more than three edges
    size_t open_faces = 0;           ///< faces in no body (air on both sides)
    std::vector<std::string> notes;  ///< one line each: what Plateau simplified or ignored
};

/// A surface read from an Evolver file: welded vertices (only those the faces use, plus the
/// centres of split faces), triangles with their (front, back) regions, and per triangle the
/// file line of the face it came from and that face's number.
struct EvolverSurface {
    std::vector<Vec3> positions;
    std::vector<std::array<int, 3>> triangles;
    std::vector<std::array<int, 2>> front_back;
    std::vector<long> lines;
    std::vector<long> face_ids;
    EvolverFacts facts;
};

/// True for the names Plateau reads as Evolver files: `.fe`, `.dmp` (any case).
bool is_evolver_file_name(const std::string& path);

/// Parses the text of an Evolver datafile or dump. `filename` names the file in messages
/// ("file:line: message"). Throws plateau::FileError for anything it cannot read: unsupported
/// models (naming the keyword), unknown top-section keywords, elements referring to missing
/// elements, face loops that do not close, faces with fewer than three edges, bodies listing a
/// face twice, boundary formulas that are not plain arithmetic (pointing to
/// `plateau cluster evolve`), unterminated comments and truncated sections. Never reads files.
EvolverSurface parse_evolver_file(std::string_view text, const std::string& filename);

/// Reads and parses a file (errors name the path).
EvolverSurface read_evolver_file(const std::string& path);

/// read_evolver_file + MeshCluster::build (four or more films may meet along an edge: Evolver
/// datafiles often start that way) with the facts attached. The cluster's name is the file name.
/// `options.allow_many_films_per_edge` is set whatever it says.
std::unique_ptr<MeshCluster> load_evolver_file_cluster(const std::string& path, const Placement& placement,
                                                       MeshBuildOptions options = {});
/// The same from an already parsed surface (e.g. a dump written by an Evolver run).
std::unique_ptr<MeshCluster> build_evolver_cluster(EvolverSurface surface, const std::string& name,
                                                   const Placement& placement, MeshBuildOptions options = {});

}  // namespace plateau::geometry
