#include "geometry/mesh_io.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "common/error.h"
#include "common/limits.h"
#include "io/atomic_file.h"

namespace plateau::geometry {

namespace {

std::vector<std::string> read_lines(const std::string& path, const char* what) {
    std::error_code ec;
    const auto status = std::filesystem::status(path, ec);
    if (ec || !std::filesystem::exists(status))
        throw FileError(path, 0, std::string("cannot open ") + what + ": no such file");
    if (!std::filesystem::is_regular_file(status))
        throw FileError(path, 0, std::string("cannot open ") + what + ": not a regular file");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw FileError(path, 0, std::string("cannot open ") + what + ": " + std::strerror(errno));
    std::vector<std::string> lines;
    std::string line;
    while (std::getline(in, line)) {
        if (!line.empty() && line.back() == '\r') line.pop_back();
        lines.push_back(line);
    }
    if (in.bad()) throw FileError(path, 0, std::string("cannot read ") + what);
    return lines;
}

/// Whitespace-separated tokens before any '#' comment.
std::vector<std::string> tokens(const std::string& line) {
    std::vector<std::string> out;
    std::string cur;
    for (char ch : line) {
        if (ch == '#') break;
        if (std::isspace(static_cast<unsigned char>(ch))) {
            if (!cur.empty()) out.push_back(std::move(cur));
            cur.clear();
        } else {
            cur += ch;
        }
    }
    if (!cur.empty()) out.push_back(std::move(cur));
    return out;
}

std::string trim(const std::string& s) {
    size_t a = 0, b = s.size();
    while (a < b && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
    while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1]))) --b;
    return s.substr(a, b - a);
}

/// A token as it may appear in a one-line message: control and non-ASCII bytes become '?',
/// long tokens are cut (binary garbage must not garble the terminal).
std::string printable(const std::string& tok) {
    std::string out;
    for (char c : tok.substr(0, 40)) out += (c >= 32 && c < 127) ? c : '?';
    if (tok.size() > 40) out += "...";
    return out;
}

double number(const std::string& tok, const std::string& path, long line, const std::string& what) {
    double v = 0;
    const char* b = tok.data() + (tok.size() > 1 && tok[0] == '+' ? 1 : 0);
    auto [p, ec] = std::from_chars(b, tok.data() + tok.size(), v);
    if (ec != std::errc() || p != tok.data() + tok.size()) {
        if (ec == std::errc::result_out_of_range)
            throw FileError(path, line, what + ": '" + printable(tok) + "' is out of range");
        throw FileError(path, line, what + ": '" + printable(tok) + "' is not a number");
    }
    if (!std::isfinite(v)) throw FileError(path, line, what + ": '" + printable(tok) + "' is not a finite number");
    return v;
}

long integer(const std::string& tok, const std::string& path, long line, const std::string& what, long lo, long hi) {
    long v = 0;
    const std::string t = trim(tok);
    auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    if (t.empty() || ec != std::errc() || p != t.data() + t.size())
        throw FileError(path, line, what + ": '" + printable(t) + "' is not an integer");
    if (v < lo || v > hi)
        throw FileError(
            path, line,
            what + " " + std::to_string(v) + " out of range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return v;
}

std::string g17(double v) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return buf;
}

}  // namespace

std::string default_bodies_path(const std::string& off_path) {
    std::filesystem::path p(off_path);
    if (p.extension() == ".off" || p.extension() == ".OFF") p.replace_extension("");
    return p.string() + ".bodies.csv";
}

EvolverMesh read_evolver(const std::string& off_path, const std::string& bodies_arg) {
    EvolverMesh m;
    m.off_path = off_path;
    m.bodies_path = bodies_arg.empty() ? default_bodies_path(off_path) : bodies_arg;
    const std::string& path = off_path;
    const auto lines = read_lines(path, "OFF mesh");
    size_t i = 0;
    std::vector<std::string> tok;
    auto next = [&]() {
        while (i < lines.size()) {
            tok = tokens(lines[i++]);
            if (!tok.empty()) return true;
        }
        return false;
    };
    const auto at = [&] { return static_cast<long>(i); };  // 1-based number of the current line
    if (!next()) throw FileError(path, 0, "empty file: expected the header 'OFF'");
    if (tok[0] != "OFF") throw FileError(path, at(), "expected the header 'OFF', found '" + printable(tok[0]) + "'");
    tok.erase(tok.begin());
    if (tok.empty() && !next())
        throw FileError(path, at(), "unexpected end of file: expected the counts 'vertices faces edges'");
    if (tok.size() != 3)
        throw FileError(
            path, at(),
            "expected three counts 'vertices faces edges', found " + std::to_string(tok.size()) + " values");
    const long nv = integer(tok[0], path, at(), "vertex count", 0, limits::kMaxMeshVertices);
    const long nf = integer(tok[1], path, at(), "face count", 0, limits::kMaxMeshFaces);
    integer(tok[2], path, at(), "edge count", 0, 1'000'000'000);
    if (nv < 3)
        throw FileError(path, at(), "vertex count " + std::to_string(nv) + ": a mesh needs at least 3 vertices");
    if (nf < 1) throw FileError(path, at(), "face count 0: the mesh has no facets");
    // Every vertex and face takes a line: refuse impossible counts before allocating for them.
    if (static_cast<size_t>(nv + nf) > lines.size() - i)
        throw FileError(path, at(),
                        "the header declares " + std::to_string(nv) + " vertices and " + std::to_string(nf) +
                            " faces but only " + std::to_string(lines.size() - i) + " lines follow");
    m.positions.reserve(nv);
    for (long k = 0; k < nv; ++k) {
        if (!next())
            throw FileError(path, static_cast<long>(lines.size()),
                            "unexpected end of file after " + std::to_string(k) + " of the " + std::to_string(nv) +
                                " vertices the header declares");
        if (tok.size() != 3)
            throw FileError(path, at(),
                            "vertex " + std::to_string(k) + ": expected 3 coordinates, found " +
                                std::to_string(tok.size()) + " values");
        Vec3 p;
        for (int c = 0; c < 3; ++c) p[c] = number(tok[c], path, at(), "vertex " + std::to_string(k) + " coordinate");
        m.positions.push_back(p);
    }
    std::vector<long> face_line(nf);
    std::vector<std::vector<int>> faces(nf);
    std::vector<long> seen_in_face(static_cast<size_t>(nv), -1);  // repeated-vertex check in O(n) per face
    for (long k = 0; k < nf; ++k) {
        if (!next())
            throw FileError(path, static_cast<long>(lines.size()),
                            "unexpected end of file after " + std::to_string(k) + " of the " + std::to_string(nf) +
                                " faces the header declares");
        const std::string what = "face " + std::to_string(k);
        const long n = integer(tok[0], path, at(), what + " vertex count", 3, limits::kMaxPolygonVertices);
        if (static_cast<long>(tok.size()) != n + 1)
            throw FileError(path, at(),
                            what + ": the line says " + std::to_string(n) + " vertices but lists " +
                                std::to_string(tok.size() - 1));
        for (long j = 1; j <= n; ++j) {
            const long v = integer(tok[j], path, at(), what + ": vertex index", 0, nv - 1);
            if (seen_in_face[static_cast<size_t>(v)] == k)
                throw FileError(path, at(), what + ": vertex " + std::to_string(v) + " appears twice");
            seen_in_face[static_cast<size_t>(v)] = k;
            faces[k].push_back(static_cast<int>(v));
        }
        face_line[k] = at();
    }
    if (next())
        throw FileError(path, at(),
                        "unexpected content after the " + std::to_string(nf) + " faces the header declares: '" +
                            printable(tok[0]) + "'");
    m.facet_count = static_cast<size_t>(nf);

    if (bodies_arg.empty() && !std::filesystem::exists(m.bodies_path)) {
        // No bodies CSV beside the OFF file: every facet is an open film (air on both sides).
        m.bodies_path.clear();
        for (long k = 0; k < nf; ++k)
            for (size_t j = 1; j + 1 < faces[k].size(); ++j) {
                m.triangles.push_back({faces[k][0], faces[k][j], faces[k][j + 1]});
                m.front_back.push_back({0, 0});
                m.lines.push_back(face_line[k]);
            }
        return m;
    }

    // Bodies CSV.
    const std::string& bpath = m.bodies_path;
    const auto blines = read_lines(bpath, "bodies CSV");
    std::vector<std::array<int, 2>> body(nf, {-1, -1});
    std::vector<long> body_line(nf, 0);
    long rows = 0, last = 0;
    bool header_seen = false;
    for (size_t li = 0; li < blines.size(); ++li) {
        const std::string line = trim(blines[li]);
        const long ln = static_cast<long>(li + 1);
        if (line.empty() || line[0] == '#') continue;
        last = ln;
        if (!header_seen && rows == 0 &&
            std::any_of(line.begin(), line.end(), [](char c) { return std::isalpha(static_cast<unsigned char>(c)); })) {
            std::string compact;
            for (char c : line)
                if (!std::isspace(static_cast<unsigned char>(c))) compact += static_cast<char>(std::tolower(c));
            if (compact != "facet_index,frontbody,backbody")
                throw FileError(
                    bpath, ln, "expected the header 'facet_index,frontbody,backbody', found '" + printable(line) + "'");
            header_seen = true;
            continue;
        }
        std::vector<std::string> f;
        std::stringstream ss(line);
        std::string item;
        while (std::getline(ss, item, ',')) f.push_back(trim(item));
        if (!line.empty() && line.back() == ',') f.push_back("");
        if (f.size() != 3)
            throw FileError(
                bpath, ln,
                "expected 3 comma-separated values facet_index,frontbody,backbody, found " + std::to_string(f.size()));
        if (rows >= nf)
            throw FileError(bpath, ln,
                            "more rows than the " + std::to_string(nf) + " facets of " + off_path +
                                " (the bodies CSV must have one row per facet)");
        const long idx = integer(f[0], bpath, ln, "facet_index", 0, nf - 1);
        const long front = integer(f[1], bpath, ln, "frontbody", 0, limits::kMaxBodyIndex);
        const long back = integer(f[2], bpath, ln, "backbody", 0, limits::kMaxBodyIndex);
        if (body_line[idx])
            throw FileError(bpath, ln,
                            "facet_index " + std::to_string(idx) + " appears twice (first at line " +
                                std::to_string(body_line[idx]) + ")");
        if (front == back && front != 0)
            throw FileError(bpath, ln,
                            "facet " + std::to_string(idx) + ": frontbody and backbody are both " +
                                std::to_string(front) +
                                " (a film separates two different bodies; 0,0 is an open film with air on both sides)");
        body[idx] = {static_cast<int>(front), static_cast<int>(back)};
        body_line[idx] = ln;
        ++rows;
    }
    if (rows != nf) {
        long missing = 0;
        while (missing < nf && body_line[missing]) ++missing;
        throw FileError(bpath, last,
                        "has " + std::to_string(rows) + " facet rows but " + off_path + " has " + std::to_string(nf) +
                            " facets (facet_index " + std::to_string(missing) + " is missing)");
    }
    int maxb = 0;
    for (const auto& b : body) maxb = std::max({maxb, b[0], b[1]});
    std::vector<char> used(maxb + 1, 0);
    for (const auto& b : body) used[b[0]] = used[b[1]] = 1;
    for (int r = 1; r <= maxb; ++r)
        if (!used[r])
            throw FileError(bpath, 0,
                            "body " + std::to_string(r) + " is used by no facet, but body " + std::to_string(maxb) +
                                " is: bodies must be numbered 1..B without gaps");

    for (long k = 0; k < nf; ++k)
        for (size_t j = 1; j + 1 < faces[k].size(); ++j) {
            m.triangles.push_back({faces[k][0], faces[k][j], faces[k][j + 1]});
            m.front_back.push_back(body[k]);
            m.lines.push_back(face_line[k]);
        }
    return m;
}

std::unique_ptr<MeshCluster> load_evolver_cluster(const std::string& off_path, const std::string& bodies_path,
                                                  const Placement& placement) {
    EvolverMesh m = read_evolver(off_path, bodies_path);
    auto cl =
        MeshCluster::build(std::filesystem::path(off_path).filename().string(), std::move(m.positions),
                           std::move(m.triangles), std::move(m.front_back), placement, off_path, std::move(m.lines));
    return cl;
}

std::string format_off(const WeldedMesh& mesh) {
    std::string s =
        "OFF\n" + std::to_string(mesh.positions.size()) + " " + std::to_string(mesh.triangles.size()) + " 0\n";
    for (const auto& p : mesh.positions) s += g17(p.x) + " " + g17(p.y) + " " + g17(p.z) + "\n";
    for (const auto& t : mesh.triangles)
        s += "3 " + std::to_string(t[0]) + " " + std::to_string(t[1]) + " " + std::to_string(t[2]) + "\n";
    return s;
}

std::string format_bodies_csv(const WeldedMesh& mesh) {
    std::string s = "facet_index,frontbody,backbody\n";
    for (size_t t = 0; t < mesh.triangles.size(); ++t)
        s += std::to_string(t) + "," + std::to_string(mesh.triangle_front[t]) + "," +
             std::to_string(mesh.triangle_back[t]) + "\n";
    return s;
}

void write_evolver(const std::string& off_path, const std::string& bodies_path, const WeldedMesh& mesh) {
    io::write_text_file(off_path, format_off(mesh));
    io::write_text_file(bodies_path.empty() ? default_bodies_path(off_path) : bodies_path, format_bodies_csv(mesh));
}

std::string format_ply(const WeldedMesh& mesh) {
    std::string s =
        "ply\nformat ascii 1.0\ncomment plateau cluster export: film_id, region_front, region_back per face; "
        "the right-hand normal points out of region_front\n";
    s += "element vertex " + std::to_string(mesh.positions.size()) +
         "\nproperty double x\nproperty double y\nproperty double z\n";
    s += "element face " + std::to_string(mesh.triangles.size()) +
         "\nproperty list uchar int vertex_indices\nproperty int film_id\nproperty int region_front\nproperty int "
         "region_back\nend_header\n";
    for (const auto& p : mesh.positions) s += g17(p.x) + " " + g17(p.y) + " " + g17(p.z) + "\n";
    for (size_t t = 0; t < mesh.triangles.size(); ++t) {
        const auto& f = mesh.triangles[t];
        s += "3 " + std::to_string(f[0]) + " " + std::to_string(f[1]) + " " + std::to_string(f[2]) + " " +
             std::to_string(mesh.triangle_film[t]) + " " + std::to_string(mesh.triangle_front[t]) + " " +
             std::to_string(mesh.triangle_back[t]) + "\n";
    }
    return s;
}

void write_ply(const std::string& path, const WeldedMesh& mesh) { io::write_text_file(path, format_ply(mesh)); }

std::string format_obj(const TriangleMesh& mesh) {
    std::string s = "# plateau cluster export: one group per film; the right-hand normal points out of region_front\n";
    for (const auto& p : mesh.positions) s += "v " + g17(p.x) + " " + g17(p.y) + " " + g17(p.z) + "\n";
    for (const auto& n : mesh.normals) s += "vn " + g17(n.x) + " " + g17(n.y) + " " + g17(n.z) + "\n";
    std::map<int, std::vector<size_t>> by_film;
    for (size_t t = 0; t < mesh.triangles.size(); ++t) by_film[mesh.triangle_film[t]].push_back(t);
    for (const auto& [film, ts] : by_film) {
        s += "g film_" + std::to_string(film) + "\n# film " + std::to_string(film) + ": region_front " +
             std::to_string(mesh.triangle_front[ts[0]]) + " region_back " + std::to_string(mesh.triangle_back[ts[0]]) +
             "\n";
        for (size_t t : ts) {
            s += "f";
            for (int v : mesh.triangles[t]) {
                const std::string k = std::to_string(v + 1);
                s += ' ';
                s += k;
                s += "//";
                s += k;
            }
            s += "\n";
        }
    }
    return s;
}

void write_obj(const std::string& path, const TriangleMesh& mesh) { io::write_text_file(path, format_obj(mesh)); }

}  // namespace plateau::geometry
