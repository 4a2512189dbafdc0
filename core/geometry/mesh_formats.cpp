// Mesh files other than OFF: PLY (ASCII and binary) and Wavefront OBJ readers, and the choice of
// reader by file extension.
#include <algorithm>
#include <bit>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "common/error.h"
#include "geometry/evolver_io.h"
#include "geometry/mesh_io.h"

namespace plateau::geometry {

namespace {

std::string read_all(const std::string& path, const char* what) {
    std::error_code ec;
    const auto status = std::filesystem::status(path, ec);
    if (ec || !std::filesystem::exists(status))
        throw FileError(path, 0, std::string("cannot open ") + what + ": no such file");
    if (!std::filesystem::is_regular_file(status))
        throw FileError(path, 0, std::string("cannot open ") + what + ": not a regular file");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw FileError(path, 0, std::string("cannot open ") + what + ": " + std::strerror(errno));
    std::ostringstream ss;
    ss << in.rdbuf();
    if (in.bad()) throw FileError(path, 0, std::string("cannot read ") + what);
    return ss.str();
}

std::string shown(std::string_view tok) {
    std::string out;
    for (char c : tok.substr(0, 40)) out += (c >= 32 && c < 127) ? c : '?';
    if (tok.size() > 40) out += "...";
    return out;
}

std::vector<std::string_view> split_ws(std::string_view line) {
    std::vector<std::string_view> out;
    size_t i = 0;
    while (i < line.size()) {
        while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
        size_t j = i;
        while (j < line.size() && !std::isspace(static_cast<unsigned char>(line[j]))) ++j;
        if (j > i) out.push_back(line.substr(i, j - i));
        i = j;
    }
    return out;
}

double to_double(std::string_view t, const std::string& path, long line, const std::string& what) {
    double v = 0;
    const char* b = t.data() + (t.size() > 1 && t[0] == '+' ? 1 : 0);
    auto [p, ec] = std::from_chars(b, t.data() + t.size(), v);
    if (ec != std::errc() || p != t.data() + t.size())
        throw FileError(path, line, what + ": '" + shown(t) + "' is not a number");
    if (!std::isfinite(v)) throw FileError(path, line, what + ": '" + shown(t) + "' is not a finite number");
    return v;
}

long to_long(std::string_view t, const std::string& path, long line, const std::string& what) {
    long v = 0;
    const char* b = t.data() + (t.size() > 1 && t[0] == '+' ? 1 : 0);
    auto [p, ec] = std::from_chars(b, t.data() + t.size(), v);
    if (ec != std::errc() || p != t.data() + t.size())
        throw FileError(path, line, what + ": '" + shown(t) + "' is not an integer");
    return v;
}

/// Appends the fan triangles of polygon `poly` (at least 3 vertices).
void add_polygon(EvolverMesh& m, const std::vector<int>& poly, std::array<int, 2> fb, long line) {
    for (size_t j = 1; j + 1 < poly.size(); ++j) {
        m.triangles.push_back({poly[0], poly[j], poly[j + 1]});
        m.front_back.push_back(fb);
        m.lines.push_back(line);
    }
    ++m.facet_count;
}

// ---- PLY --------------------------------------------------------------------------------------

enum class PlyType { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

bool ply_type(std::string_view s, PlyType& t) {
    static const std::pair<const char*, PlyType> names[] = {
        {"char", PlyType::Int8},      {"int8", PlyType::Int8},       {"uchar", PlyType::UInt8},
        {"uint8", PlyType::UInt8},    {"short", PlyType::Int16},     {"int16", PlyType::Int16},
        {"ushort", PlyType::UInt16},  {"uint16", PlyType::UInt16},   {"int", PlyType::Int32},
        {"int32", PlyType::Int32},    {"uint", PlyType::UInt32},     {"uint32", PlyType::UInt32},
        {"float", PlyType::Float32},  {"float32", PlyType::Float32}, {"double", PlyType::Float64},
        {"float64", PlyType::Float64}};
    for (const auto& [n, v] : names)
        if (s == n) {
            t = v;
            return true;
        }
    return false;
}

size_t ply_size(PlyType t) {
    switch (t) {
        case PlyType::Int8:
        case PlyType::UInt8:
            return 1;
        case PlyType::Int16:
        case PlyType::UInt16:
            return 2;
        case PlyType::Int32:
        case PlyType::UInt32:
        case PlyType::Float32:
            return 4;
        case PlyType::Float64:
            return 8;
    }
    return 0;
}

struct PlyProperty {
    std::string name;
    bool list = false;
    PlyType count_type = PlyType::UInt8, type = PlyType::Float32;
};
struct PlyElement {
    std::string name;
    size_t count = 0;
    long line = 0;
    std::vector<PlyProperty> props;
};

/// Reads values one at a time from the body of a PLY file (ASCII tokens or binary).
class PlyBody {
public:
    PlyBody(const std::string& text, size_t pos, int format, const std::string& path, long line)
        : m_t(text), m_pos(pos), m_format(format), m_path(path), m_line(line) {}
    long line() const { return m_line; }

    double next(PlyType t, const std::string& what) {
        if (m_format == 0) {
            const std::string_view tok = token(what);
            return to_double(tok, m_path, m_line, what);
        }
        const size_t n = ply_size(t);
        if (m_pos + n > m_t.size())
            throw FileError(m_path, 0, "unexpected end of the binary data (" + what + "): the file is truncated");
        unsigned char b[8];
        std::memcpy(b, m_t.data() + m_pos, n);
        m_pos += n;
        const bool little = m_format == 1;
        if (little != (std::endian::native == std::endian::little)) std::reverse(b, b + n);
        switch (t) {
            case PlyType::Int8:
                return static_cast<double>(static_cast<std::int8_t>(b[0]));
            case PlyType::UInt8:
                return b[0];
            case PlyType::Int16: {
                std::int16_t v;
                std::memcpy(&v, b, 2);
                return v;
            }
            case PlyType::UInt16: {
                std::uint16_t v;
                std::memcpy(&v, b, 2);
                return v;
            }
            case PlyType::Int32: {
                std::int32_t v;
                std::memcpy(&v, b, 4);
                return v;
            }
            case PlyType::UInt32: {
                std::uint32_t v;
                std::memcpy(&v, b, 4);
                return v;
            }
            case PlyType::Float32: {
                float v;
                std::memcpy(&v, b, 4);
                return v;
            }
            case PlyType::Float64: {
                double v;
                std::memcpy(&v, b, 8);
                return v;
            }
        }
        return 0;
    }
    /// ASCII: each element on its own line.
    void end_element() {
        if (m_format != 0) return;
        while (m_pos < m_t.size() && m_t[m_pos] != '\n') {
            if (!std::isspace(static_cast<unsigned char>(m_t[m_pos])))
                throw FileError(m_path, m_line, "more values on the line than the header's properties declare");
            ++m_pos;
        }
        if (m_pos < m_t.size()) {
            ++m_pos;
            ++m_line;
        }
    }
    bool at_end() {
        if (m_format != 0) return m_pos >= m_t.size();
        while (m_pos < m_t.size() && std::isspace(static_cast<unsigned char>(m_t[m_pos]))) {
            if (m_t[m_pos] == '\n') ++m_line;
            ++m_pos;
        }
        return m_pos >= m_t.size();
    }

private:
    std::string_view token(const std::string& what) {
        // Skip blanks; a newline starts the next element's line.
        while (m_pos < m_t.size() && std::isspace(static_cast<unsigned char>(m_t[m_pos]))) {
            if (m_t[m_pos] == '\n') ++m_line;
            ++m_pos;
        }
        if (m_pos >= m_t.size())
            throw FileError(m_path, m_line, "unexpected end of file (" + what + "): the file is truncated");
        size_t j = m_pos;
        while (j < m_t.size() && !std::isspace(static_cast<unsigned char>(m_t[j]))) ++j;
        std::string_view tok(m_t.data() + m_pos, j - m_pos);
        m_pos = j;
        return tok;
    }

    const std::string& m_t;
    size_t m_pos;
    int m_format;  // 0 ascii, 1 little endian, 2 big endian
    const std::string& m_path;
    long m_line;
};

}  // namespace

EvolverMesh read_ply(const std::string& path) {
    const std::string text = read_all(path, "PLY mesh");
    EvolverMesh m;
    m.off_path = path;
    size_t pos = 0;
    long line = 0;
    auto next_line = [&](std::string_view& out) {
        if (pos >= text.size()) return false;
        size_t e = text.find('\n', pos);
        if (e == std::string::npos) e = text.size();
        out = std::string_view(text).substr(pos, e - pos);
        if (!out.empty() && out.back() == '\r') out.remove_suffix(1);
        pos = e + 1;
        ++line;
        return true;
    };
    std::string_view l;
    if (!next_line(l) || l != "ply") throw FileError(path, 1, "expected the header 'ply'");
    int format = -1;
    std::vector<PlyElement> elements;
    bool ended = false;
    while (next_line(l)) {
        const auto t = split_ws(l);
        if (t.empty()) continue;
        if (t[0] == "comment" || t[0] == "obj_info") continue;
        if (t[0] == "end_header") {
            ended = true;
            break;
        }
        if (t[0] == "format") {
            if (t.size() != 3)
                throw FileError(path, line, "expected 'format ascii|binary_little_endian|binary_big_endian 1.0'");
            if (t[1] == "ascii")
                format = 0;
            else if (t[1] == "binary_little_endian")
                format = 1;
            else if (t[1] == "binary_big_endian")
                format = 2;
            else
                throw FileError(path, line, "unknown PLY format '" + shown(t[1]) + "'");
        } else if (t[0] == "element") {
            if (t.size() != 3) throw FileError(path, line, "expected 'element NAME COUNT'");
            const long n = to_long(t[2], path, line, "element count");
            if (n < 0 || n > 100'000'000)
                throw FileError(path, line, "element count " + std::to_string(n) + " out of range");
            elements.push_back({std::string(t[1]), static_cast<size_t>(n), line, {}});
        } else if (t[0] == "property") {
            if (elements.empty()) throw FileError(path, line, "a property before any element");
            PlyProperty p;
            if (t.size() == 5 && t[1] == "list") {
                p.list = true;
                if (!ply_type(t[2], p.count_type) || !ply_type(t[3], p.type))
                    throw FileError(path, line, "unknown property type in '" + shown(l) + "'");
                p.name = std::string(t[4]);
            } else if (t.size() == 3) {
                if (!ply_type(t[1], p.type)) throw FileError(path, line, "unknown property type '" + shown(t[1]) + "'");
                p.name = std::string(t[2]);
            } else {
                throw FileError(path, line, "expected 'property TYPE NAME' or 'property list COUNT_TYPE TYPE NAME'");
            }
            elements.back().props.push_back(p);
        } else {
            throw FileError(path, line, "unknown header line '" + shown(l) + "'");
        }
    }
    if (!ended) throw FileError(path, line, "the header has no end_header");
    if (format < 0) throw FileError(path, line, "the header has no format line");
    PlyBody body(text, pos, format, path, line + 1);
    std::vector<std::vector<int>> faces;
    std::vector<std::array<int, 2>> fb;
    std::vector<long> face_lines;
    bool have_regions = false, have_vertices = false;
    for (const auto& el : elements) {
        const bool vertex = el.name == "vertex", face = el.name == "face";
        int ix = -1, iy = -1, iz = -1, iv = -1, ifr = -1, iba = -1;
        for (int k = 0; k < static_cast<int>(el.props.size()); ++k) {
            const std::string& n = el.props[size_t(k)].name;
            if (n == "x") ix = k;
            if (n == "y") iy = k;
            if (n == "z") iz = k;
            if (n == "vertex_indices" || n == "vertex_index") iv = k;
            if (n == "region_front" || n == "frontbody") ifr = k;
            if (n == "region_back" || n == "backbody") iba = k;
        }
        if (vertex) {
            if (ix < 0 || iy < 0 || iz < 0)
                throw FileError(path, el.line, "the vertex element needs properties x, y and z");
            have_vertices = true;
        }
        if (face) {
            if (iv < 0) throw FileError(path, el.line, "the face element needs a list property vertex_indices");
            if (!el.props[size_t(iv)].list) throw FileError(path, el.line, "vertex_indices must be a list property");
            have_regions = ifr >= 0 && iba >= 0;
        }
        for (size_t i = 0; i < el.count; ++i) {
            const std::string what = el.name + " " + std::to_string(i);
            Vec3 p{0, 0, 0};
            std::vector<int> poly;
            std::array<int, 2> pair{0, 0};
            for (int k = 0; k < static_cast<int>(el.props.size()); ++k) {
                const PlyProperty& pr = el.props[size_t(k)];
                if (pr.list) {
                    const double n = body.next(pr.count_type, what + " list length");
                    if (n < 0 || n > 1'000'000 || n != std::floor(n))
                        throw FileError(path, body.line(), what + ": bad list length " + std::to_string(n));
                    for (long j = 0; j < static_cast<long>(n); ++j) {
                        const double v = body.next(pr.type, what + " " + pr.name);
                        if (face && k == iv) {
                            if (v != std::floor(v) || v < 0 || v >= static_cast<double>(m.positions.size()) ||
                                !have_vertices)
                                throw FileError(path, body.line(),
                                                what + ": vertex index " + std::to_string(static_cast<long>(v)) +
                                                    " out of range [0, " + std::to_string(m.positions.size()) + ")");
                            poly.push_back(static_cast<int>(v));
                        }
                    }
                    continue;
                }
                const double v = body.next(pr.type, what + " " + pr.name);
                if (vertex && (k == ix || k == iy || k == iz)) {
                    if (!std::isfinite(v)) throw FileError(path, body.line(), what + ": non-finite coordinate");
                    p[k == ix ? 0 : k == iy ? 1 : 2] = v;
                }
                if (face && k == ifr) pair[0] = static_cast<int>(v);
                if (face && k == iba) pair[1] = static_cast<int>(v);
            }
            const long at = body.line();
            body.end_element();
            if (vertex) m.positions.push_back(p);
            if (face) {
                if (poly.size() < 3)
                    throw FileError(path, at, what + " has " + std::to_string(poly.size()) + " vertices (at least 3)");
                faces.push_back(std::move(poly));
                fb.push_back(pair);
                face_lines.push_back(format == 0 ? at : 0);
            }
        }
    }
    if (!body.at_end()) throw FileError(path, body.line(), "unexpected data after the elements the header declares");
    if (faces.empty()) throw FileError(path, 0, "no faces");
    for (size_t f = 0; f < faces.size(); ++f)
        add_polygon(m, faces[f], have_regions ? fb[f] : std::array<int, 2>{0, 0}, face_lines[f]);
    return m;
}

EvolverMesh read_obj(const std::string& path) {
    const std::string text = read_all(path, "OBJ mesh");
    EvolverMesh m;
    m.off_path = path;
    std::vector<Vec3> raw;
    std::map<std::array<std::uint64_t, 3>, int> welded;
    std::vector<int> weld_of;
    std::array<int, 2> group_pair{0, 0};
    size_t pos = 0;
    long line = 0;
    std::string logical;
    long logical_line = 0;
    while (pos <= text.size()) {
        size_t e = text.find('\n', pos);
        if (e == std::string::npos) e = text.size();
        std::string_view l = std::string_view(text).substr(pos, e - pos);
        pos = e + 1;
        ++line;
        if (!l.empty() && l.back() == '\r') l.remove_suffix(1);
        if (logical.empty()) logical_line = line;
        if (!l.empty() && l.back() == '\\') {
            logical += l.substr(0, l.size() - 1);
            logical += ' ';
            if (pos > text.size()) throw FileError(path, line, "the file ends after a line continued with a backslash");
            continue;
        }
        logical += l;
        const std::string cur = std::move(logical);
        logical.clear();
        const auto t = split_ws(cur);
        if (t.empty()) continue;
        if (t[0][0] == '#') {
            // `cluster export --obj`: "# film N: region_front A region_back B".
            int film = 0, a = 0, b = 0;
            if (std::sscanf(cur.c_str(), "# film %d: region_front %d region_back %d", &film, &a, &b) == 3)
                group_pair = {a, b};
            continue;
        }
        if (t[0] == "v") {
            if (t.size() < 4 || t.size() > 5)
                throw FileError(path, logical_line,
                                "vertex: expected 'v x y z', found " + std::to_string(t.size() - 1) + " values");
            Vec3 p;
            for (int c = 0; c < 3; ++c) p[c] = to_double(t[size_t(c) + 1], path, logical_line, "vertex coordinate");
            raw.push_back(p);
            std::array<std::uint64_t, 3> key{};
            for (int c = 0; c < 3; ++c) {
                const double v = p[c] == 0 ? 0.0 : p[c];  // -0 and +0 weld
                std::memcpy(&key[size_t(c)], &v, 8);
            }
            auto [it, fresh] = welded.emplace(key, static_cast<int>(m.positions.size()));
            if (fresh) m.positions.push_back(p);
            weld_of.push_back(it->second);
            continue;
        }
        if (t[0] == "g" || t[0] == "o") {
            group_pair = {0, 0};
            continue;
        }
        if (t[0] == "f") {
            std::vector<int> poly;
            for (size_t k = 1; k < t.size(); ++k) {
                const std::string_view idx = t[k].substr(0, t[k].find('/'));
                const long v = to_long(idx, path, logical_line, "face vertex index");
                const long n = static_cast<long>(raw.size());
                const long i = v > 0 ? v - 1 : n + v;
                if (v == 0 || i < 0 || i >= n)
                    throw FileError(path, logical_line,
                                    "face vertex index " + std::to_string(v) + " out of range (" + std::to_string(n) +
                                        " vertices so far)");
                const int w = weld_of[size_t(i)];
                if (std::find(poly.begin(), poly.end(), w) != poly.end())
                    throw FileError(path, logical_line, "face: vertex " + std::to_string(v) + " appears twice");
                poly.push_back(w);
            }
            if (poly.size() < 3)
                throw FileError(path, logical_line,
                                "face with " + std::to_string(poly.size()) + " vertices (at least 3)");
            add_polygon(m, poly, group_pair, logical_line);
            continue;
        }
        // vt, vn, vp, l, p, s, usemtl, mtllib, ...: not needed.
    }
    if (m.triangles.empty()) throw FileError(path, 0, "no faces ('f' lines)");
    return m;
}

std::unique_ptr<MeshCluster> load_mesh_cluster(const std::string& path, const std::string& bodies_path,
                                               const Placement& placement, const MeshBuildOptions& options) {
    std::string ext = std::filesystem::path(path).extension().string();
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) throw FileError(path, 0, "cannot open mesh: not a regular file");
    if (is_evolver_file_name(path)) {
        if (!bodies_path.empty())
            throw Error(path + ": a bodies CSV applies only to an OFF file (Evolver files list their bodies)");
        return load_evolver_file_cluster(path, placement, options);
    }
    if (ext != ".ply" && ext != ".obj" && ext != ".off")
        throw FileError(path, 0,
                        "unknown mesh format '" + shown(ext) +
                            "': expected a Surface Evolver datafile (.fe) or dump (.dmp), or .off, .ply, .obj");
    if (!bodies_path.empty() && ext != ".off") throw Error(path + ": a bodies CSV applies only to an OFF file");
    EvolverMesh m = ext == ".off" ? read_evolver(path, bodies_path) : ext == ".ply" ? read_ply(path) : read_obj(path);
    return MeshCluster::build(std::filesystem::path(path).filename().string(), std::move(m.positions),
                              std::move(m.triangles), std::move(m.front_back), placement, path, std::move(m.lines),
                              options);
}

}  // namespace plateau::geometry
