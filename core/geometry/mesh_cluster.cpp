#include <algorithm>
#include <cmath>
#include <numeric>
#include <set>
#include <unordered_map>

#include "common/error.h"
#include "geometry/cluster.h"
#include "geometry/evolver_io.h"
#include "geometry/sectors.h"

namespace plateau::geometry {

namespace {

struct Dsu {
    std::vector<int> parent;
    explicit Dsu(size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
    int find(int x) {
        while (parent[x] != x) x = parent[x] = parent[parent[x]];
        return x;
    }
    void unite(int a, int b) {
        a = find(a);
        b = find(b);
        if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
};

std::uint64_t edge_key(int a, int b) {
    if (a > b) std::swap(a, b);
    return (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint32_t>(b);
}

/// Does triangle t traverse the edge a → b (rather than b → a)?
bool runs(const std::array<int, 3>& t, int a, int b) {
    for (int i = 0; i < 3; ++i)
        if (t[i] == a && t[(i + 1) % 3] == b) return true;
    return false;
}

}  // namespace

std::unique_ptr<MeshCluster> MeshCluster::build(std::string name, std::vector<Vec3> positions,
                                                std::vector<std::array<int, 3>> tris,
                                                std::vector<std::array<int, 2>> fb, const Placement& placement,
                                                const std::string& source, std::vector<long> lines,
                                                const MeshBuildOptions& options) {
    auto line_of = [&](size_t t) { return t < lines.size() ? lines[t] : 0L; };
    PLATEAU_CHECK(options.up == 'x' || options.up == 'y' || options.up == 'z');
    if (options.up == 'z')
        for (auto& p : positions) p = {p.x, p.z, -p.y};
    if (options.up == 'x')
        for (auto& p : positions) p = {-p.y, p.x, p.z};
    if (tris.size() != fb.size())
        throw FileError(source, 0,
                        std::to_string(tris.size()) + " triangles but " + std::to_string(fb.size()) + " region pairs");
    if (tris.empty()) throw FileError(source, 0, "no facets");
    const int nv = static_cast<int>(positions.size());
    for (int v = 0; v < nv; ++v)
        for (int k = 0; k < 3; ++k)
            if (!std::isfinite(positions[v][k]))
                throw FileError(source, 0, "vertex " + std::to_string(v) + " has a non-finite coordinate");
    int nreg = 0;
    for (size_t t = 0; t < tris.size(); ++t) {
        for (int i = 0; i < 3; ++i)
            if (tris[t][i] < 0 || tris[t][i] >= nv)
                throw FileError(source, line_of(t),
                                "facet " + std::to_string(t) + ": vertex index " + std::to_string(tris[t][i]) +
                                    " out of range [0, " + std::to_string(nv) + ")");
        if (tris[t][0] == tris[t][1] || tris[t][1] == tris[t][2] || tris[t][0] == tris[t][2])
            throw FileError(source, line_of(t), "facet " + std::to_string(t) + " repeats a vertex (degenerate)");
        if (fb[t][0] < 0 || fb[t][1] < 0)
            throw FileError(source, line_of(t), "facet " + std::to_string(t) + ": negative region id");
        if (fb[t][0] == fb[t][1] && fb[t][0] != 0)
            throw FileError(source, line_of(t),
                            "facet " + std::to_string(t) + ": front and back are both region " +
                                std::to_string(fb[t][0]) +
                                " (a film separates two different regions, or is an open film with air (0) on both "
                                "sides)");
        // Orientation convention: front > back; flipping the pair flips the winding.
        if (fb[t][0] < fb[t][1]) {
            std::swap(fb[t][0], fb[t][1]);
            std::swap(tris[t][1], tris[t][2]);
        }
        nreg = std::max(nreg, fb[t][0] + 1);
    }
    {
        std::vector<char> used(nreg, 0);
        for (const auto& p : fb) used[p[0]] = used[p[1]] = 1;
        for (int r = 1; r < nreg; ++r)
            if (!used[r])
                throw FileError(source, 0,
                                "region (body) " + std::to_string(r) + " is used by no facet, but region " +
                                    std::to_string(nreg - 1) + " is: bodies must be numbered 1..B without gaps");
    }

    std::unique_ptr<MeshCluster> cl(new MeshCluster());
    cl->m_name = std::move(name);

    // Edges.
    std::unordered_map<std::uint64_t, std::vector<int>> edges;
    edges.reserve(tris.size() * 2);
    for (size_t t = 0; t < tris.size(); ++t)
        for (int i = 0; i < 3; ++i) edges[edge_key(tris[t][i], tris[t][(i + 1) % 3])].push_back(static_cast<int>(t));
    std::vector<std::uint64_t> keys;
    keys.reserve(edges.size());
    for (const auto& [k, ts] : edges) keys.push_back(k);
    std::sort(keys.begin(), keys.end());  // deterministic order
    Dsu dsu(tris.size());
    double open_length = 0;  // local units
    for (auto k : keys) {
        const auto& ts = edges[k];
        const int a = static_cast<int>(k >> 32), b = static_cast<int>(k & 0xffffffffu);
        if (ts.size() >= 4 && options.allow_many_films_per_edge) {
            ++cl->m_many_film_edges;
            continue;
        }
        if (ts.size() >= 4) {
            std::string which, at;
            for (size_t i = 0; i < ts.size(); ++i) {
                if (i) {
                    which += ", ";
                    at += ", ";
                }
                which += std::to_string(ts[i]);
                at += std::to_string(line_of(ts[i]));
            }
            throw FileError(source, line_of(ts[0]),
                            "edge between vertices " + std::to_string(a) + " and " + std::to_string(b) +
                                " is shared by " + std::to_string(ts.size()) + " facets (" + which + "; lines " + at +
                                "): four or more films meet at one edge, which no soap-film cluster has");
        }
        if (ts.size() == 1) {
            ++cl->m_open_edges;
            open_length += (positions[a] - positions[b]).length();
        }
        if (ts.size() == 2) {
            if (fb[ts[0]] == fb[ts[1]]) {
                dsu.unite(ts[0], ts[1]);
                if (runs(tris[ts[0]], a, b) == runs(tris[ts[1]], a, b)) ++cl->m_orientation_conflicts;
            } else {
                ++cl->m_inconsistent_edges;
            }
        }
    }

    // Films, numbered by their first triangle.
    std::vector<int> film_of_root(tris.size(), -1), tri_film(tris.size());
    for (size_t t = 0; t < tris.size(); ++t) {
        const int root = dsu.find(static_cast<int>(t));
        if (film_of_root[root] < 0) {
            film_of_root[root] = static_cast<int>(cl->m_films.size());
            cl->m_films.push_back({film_of_root[root], fb[t][0], fb[t][1]});
        }
        tri_film[t] = film_of_root[root];
    }
    cl->m_regions.resize(std::max(nreg, 1));
    for (int r = 0; r < static_cast<int>(cl->m_regions.size()); ++r) {
        cl->m_regions[r].id = r;
        cl->m_regions[r].bounded = r > 0;
    }

    // Placement and world positions.
    Box3 local;
    for (const auto& p : positions) local.extendBy(p);
    cl->m_placement = resolve_placement(placement, local);
    std::vector<Vec3> world(positions.size());
    for (size_t v = 0; v < positions.size(); ++v) world[v] = cl->m_placement.to_world(positions[v]);
    cl->m_open_edge_length = open_length * cl->m_placement.scale;

    // Volumes (divergence theorem on the local mesh; each triangle's normal points out of front).
    std::vector<double> vol(cl->m_regions.size(), 0.0);
    for (size_t t = 0; t < tris.size(); ++t) {
        const Vec3 &p0 = positions[tris[t][0]], &p1 = positions[tris[t][1]], &p2 = positions[tris[t][2]];
        const double v = p0.dot(p1.cross(p2)) / 6;
        vol[fb[t][0]] += v;
        vol[fb[t][1]] -= v;
    }
    const double s3 = std::pow(cl->m_placement.scale, 3);
    for (size_t r = 1; r < vol.size(); ++r) cl->m_regions[r].volume = vol[r] * s3;

    // Per-film vertices and angle-weighted interpolated normals.
    TriangleMesh& mesh = cl->m_mesh;
    std::unordered_map<std::uint64_t, int> split;
    auto split_vertex = [&](int film, int v) {
        const std::uint64_t key = (static_cast<std::uint64_t>(film) << 32) | static_cast<std::uint32_t>(v);
        auto [it, fresh] = split.emplace(key, static_cast<int>(mesh.positions.size()));
        if (fresh) {
            mesh.positions.push_back(world[v]);
            mesh.normals.push_back({0, 0, 0});
            mesh.vertex_film.push_back(film);
        }
        return it->second;
    };
    for (auto& f : cl->m_films) f.area = 0;
    for (size_t t = 0; t < tris.size(); ++t) {
        std::array<int, 3> s{};
        for (int i = 0; i < 3; ++i) s[i] = split_vertex(tri_film[t], tris[t][i]);
        cl->m_films[size_t(tri_film[t])].area +=
            0.5 * (world[tris[t][1]] - world[tris[t][0]]).cross(world[tris[t][2]] - world[tris[t][0]]).length();
        mesh.triangles.push_back(s);
        mesh.triangle_film.push_back(tri_film[t]);
        mesh.triangle_front.push_back(fb[t][0]);
        mesh.triangle_back.push_back(fb[t][1]);
        const Vec3 n =
            (world[tris[t][1]] - world[tris[t][0]]).cross(world[tris[t][2]] - world[tris[t][0]]).normalized();
        for (int i = 0; i < 3; ++i) {
            const Vec3 e1 = (world[tris[t][(i + 1) % 3]] - world[tris[t][i]]).normalized();
            const Vec3 e2 = (world[tris[t][(i + 2) % 3]] - world[tris[t][i]]).normalized();
            const double angle = std::atan2(e1.cross(e2).length(), e1.dot(e2));
            mesh.normals[s[i]] += angle * n;
        }
    }
    for (size_t t = 0; t < mesh.triangles.size(); ++t)
        for (int i = 0; i < 3; ++i) {
            Vec3& n = mesh.normals[mesh.triangles[t][i]];
            if (n.length2() == 0) {  // only degenerate triangles around it
                const auto& T = mesh.triangles[t];
                n = (mesh.positions[T[1]] - mesh.positions[T[0]]).cross(mesh.positions[T[2]] - mesh.positions[T[0]]);
            }
        }
    for (auto& n : mesh.normals) n = n.normalized();

    // Plateau borders: chains of triple edges between vertices where their number is not two.
    struct TripleEdge {
        int a, b;
        std::array<int, 3> tris;
    };
    std::vector<TripleEdge> triple;
    for (auto k : keys) {
        const auto& ts = edges[k];
        if (ts.size() == 3)
            triple.push_back({static_cast<int>(k >> 32), static_cast<int>(k & 0xffffffffu), {ts[0], ts[1], ts[2]}});
    }
    std::vector<std::vector<int>> at_vertex(nv);
    for (size_t e = 0; e < triple.size(); ++e) {
        at_vertex[triple[e].a].push_back(static_cast<int>(e));
        at_vertex[triple[e].b].push_back(static_cast<int>(e));
    }
    std::vector<int> junction_of(nv, -1);
    for (int v = 0; v < nv; ++v) {
        const size_t deg = at_vertex[v].size();
        if (deg < 3) continue;
        if (deg != 4) {
            ++cl->m_irregular_junctions;
            continue;
        }
        Junction j;
        j.position = world[v];
        std::set<int> regs;
        for (int e : at_vertex[v])
            for (int t : triple[e].tris) regs.insert({fb[t][0], fb[t][1]});
        std::vector<int> rv(regs.begin(), regs.end());
        for (size_t i = 0; i < 4 && i < rv.size(); ++i) j.regions[i] = rv[i];
        junction_of[v] = static_cast<int>(cl->m_junctions.size());
        cl->m_junctions.push_back(j);
    }
    std::vector<char> done(triple.size(), 0);
    auto other = [&](int e, int v) { return triple[e].a == v ? triple[e].b : triple[e].a; };
    auto walk = [&](int start_vertex, int first_edge) {
        std::vector<int> chain{first_edge};
        done[first_edge] = 1;
        int v = other(first_edge, start_vertex), e = first_edge;
        while (at_vertex[v].size() == 2 && v != start_vertex) {
            const int next = at_vertex[v][0] == e ? at_vertex[v][1] : at_vertex[v][0];
            if (done[next]) break;
            done[next] = 1;
            chain.push_back(next);
            e = next;
            v = other(next, v);
        }
        Border bd;
        std::set<int> films, regs;
        for (int t : triple[first_edge].tris) {
            films.insert(tri_film[t]);
            regs.insert({fb[t][0], fb[t][1]});
        }
        std::vector<int> fv(films.begin(), films.end()), rv(regs.begin(), regs.end());
        for (size_t i = 0; i < 3 && i < fv.size(); ++i) bd.films[i] = fv[i];
        for (size_t i = 0; i < 3; ++i) bd.regions[i] = rv[std::min(i, rv.size() - 1)];
        // Three distinct regions: one sector each. Otherwise (open films) the sectors cannot be
        // told apart by region, and the angles between consecutive films are kept instead.
        const bool by_region = rv.size() == 3;
        const bool closed = v == start_vertex && at_vertex[v].size() == 2;
        if (!closed) bd.junctions = {junction_of[start_vertex], junction_of[v]};
        for (int ce : chain) {
            const TripleEdge& te = triple[ce];
            const Vec3 &p0 = world[te.a], &p1 = world[te.b];
            std::array<Vec3, 3> u;
            std::array<std::array<int, 2>, 3> pairs;
            for (int i = 0; i < 3; ++i) {
                const auto& T = tris[te.tris[i]];
                int opposite = T[0];
                for (int x : T)
                    if (x != te.a && x != te.b) opposite = x;
                u[i] = world[opposite] - p0;
                pairs[i] = fb[te.tris[i]];
            }
            bd.sector_angles_deg.push_back(by_region ? detail::sector_angles_deg(p1 - p0, u, pairs, bd.regions)
                                                     : detail::film_angles_deg(p1 - p0, u));
            bd.length += (p1 - p0).length();
        }
        const int id = static_cast<int>(cl->m_borders.size());
        for (int j : bd.junctions)
            if (j >= 0) cl->m_junctions[j].borders.push_back(id);
        cl->m_borders.push_back(std::move(bd));
    };
    for (int v = 0; v < nv; ++v)
        if (at_vertex[v].size() != 2)
            for (int e : at_vertex[v])
                if (!done[e]) walk(v, e);
    for (size_t e = 0; e < triple.size(); ++e)
        if (!done[e]) walk(triple[e].a, static_cast<int>(e));  // closed loops

    // Bounds, layers, BVH.
    std::vector<Box3> film_boxes(cl->m_films.size()), tri_boxes(mesh.triangles.size());
    for (size_t t = 0; t < mesh.triangles.size(); ++t) {
        for (int i : mesh.triangles[t]) tri_boxes[t].extendBy(mesh.positions[i]);
        film_boxes[mesh.triangle_film[t]].extendBy(tri_boxes[t]);
    }
    cl->finish_regions(film_boxes, true);
    cl->m_bvh.build(tri_boxes);
    const auto open_films =
        std::count_if(cl->m_films.begin(), cl->m_films.end(), [](const FilmInfo& f) { return f.open(); });
    cl->m_description = "triangle mesh: " + std::to_string(nv) + " vertices, " + std::to_string(tris.size()) +
                        " triangles, " + std::to_string(cl->bounded_region_count()) + " bodies" +
                        (open_films ? ", " + std::to_string(open_films) + " open film" + (open_films > 1 ? "s" : "") +
                                          " (air on both sides)"
                                    : std::string());
    return cl;
}

void MeshCluster::attach_evolver_facts(std::shared_ptr<const EvolverFacts> facts) {
    m_evolver = std::move(facts);
    if (!m_evolver) return;
    const double s3 = std::pow(m_placement.scale, 3);
    for (const auto& b : m_evolver->bodies)
        if (b.region > 0 && b.region < static_cast<int>(m_regions.size()))
            m_regions[static_cast<size_t>(b.region)].target_volume = b.target_volume * s3;
    std::string model = m_evolver->model;
    for (char& c : model) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    m_description = std::string("Surface Evolver ") + (m_evolver->dump ? "dump" : "datafile") +
                    (m_evolver->dump && !m_evolver->datafile.empty() ? " of " + m_evolver->datafile : "") + " (" +
                    model + "): " + m_description;
}

bool MeshCluster::intersect_triangle(int tri, const Ray& ray, double tmin, double tmax, Hit& hit) const {
    // Möller & Trumbore, "Fast, minimum storage ray/triangle intersection", JGT 2(1) (1997); the
    // barycentric tests allow 1e-12 so that rays through a shared edge hit at least one triangle.
    constexpr double eps = 1e-12;
    const auto& T = m_mesh.triangles[tri];
    const Vec3 &p0 = m_mesh.positions[T[0]], &p1 = m_mesh.positions[T[1]], &p2 = m_mesh.positions[T[2]];
    const Vec3 e1 = p1 - p0, e2 = p2 - p0;
    const Vec3 pv = ray.direction.cross(e2);
    const double det = e1.dot(pv);
    if (det == 0 || !std::isfinite(det)) return false;
    const double inv = 1 / det;
    const Vec3 tv = ray.origin - p0;
    const double u = tv.dot(pv) * inv;
    if (u < -eps || u > 1 + eps) return false;
    const Vec3 qv = tv.cross(e1);
    const double v = ray.direction.dot(qv) * inv;
    if (v < -eps || u + v > 1 + eps) return false;
    const double t = e2.dot(qv) * inv;
    if (!(t >= tmin && t <= tmax)) return false;
    hit.t = t;
    hit.position = ray.origin + t * ray.direction;
    hit.geometric_normal = e1.cross(e2).normalized();
    hit.normal =
        ((1 - u - v) * m_mesh.normals[T[0]] + u * m_mesh.normals[T[1]] + v * m_mesh.normals[T[2]]).normalized();
    hit.film_id = m_mesh.triangle_film[tri];
    hit.region_front = m_mesh.triangle_front[tri];
    hit.region_back = m_mesh.triangle_back[tri];
    return true;
}

std::optional<Hit> MeshCluster::intersect_first(const Ray& ray, double tmin, double tmax) const {
    std::optional<Hit> best;
    Hit h;
    m_bvh.traverse(ray, tmin, tmax, [&](std::uint32_t tri, double& tfar) {
        if (intersect_triangle(static_cast<int>(tri), ray, tmin, tfar, h)) {
            if (!best || h.t < best->t) {
                best = h;
                tfar = h.t;
            }
        }
    });
    return best;
}

void MeshCluster::intersect_all(const Ray& ray, double tmin, double tmax, std::vector<Hit>& out) const {
    out.clear();
    Hit h;
    m_bvh.traverse(ray, tmin, tmax, [&](std::uint32_t tri, double&) {
        if (intersect_triangle(static_cast<int>(tri), ray, tmin, tmax, h)) out.push_back(h);
    });
    std::sort(out.begin(), out.end(),
              [](const Hit& a, const Hit& b) { return a.t < b.t || (a.t == b.t && a.film_id < b.film_id); });
}

}  // namespace plateau::geometry
