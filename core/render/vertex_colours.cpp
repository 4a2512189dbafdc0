#include "render/vertex_colours.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <tuple>

#include "colour/delta_e.h"
#include "common/error.h"
#include "common/parse.h"
#include "geometry/cluster.h"
#include "optics/thin_film.h"
#include "spectral/film_stack.h"
#include "spectral/hero.h"
#include "thickness/thickness_field.h"

namespace plateau::render {

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

template <class F>
void parallel_over(size_t n, F&& f) {
    tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 512), [&](const tbb::blocked_range<size_t>& r) {
        for (size_t i = r.begin(); i != r.end(); ++i) f(i);
    });
}

}  // namespace

ThicknessMesh tessellate_with_thickness(const geometry::Cluster& cluster, int resolution,
                                        const std::function<double(int, const geometry::Vec3&)>& thickness_nm) {
    ThicknessMesh out;
    out.mesh = cluster.as_mesh() ? subdivide_triangles(cluster.tessellate(resolution), resolution)
                                 : cluster.tessellate(resolution);
    const auto& m = out.mesh;
    PLATEAU_CHECK(m.vertex_film.size() == m.positions.size());
    out.thickness_nm.resize(m.positions.size());
    parallel_over(m.positions.size(),
                  [&](size_t i) { out.thickness_nm[i] = thickness_nm(m.vertex_film[i], m.positions[i]); });
    return out;
}

ThicknessMesh tessellate_with_thickness(const geometry::Cluster& cluster, int resolution,
                                        const thickness::ThicknessField& field) {
    const auto& films = cluster.films();
    std::vector<thickness::BubbleFrame> frames(films.size());
    for (size_t f = 0; f < films.size(); ++f)
        frames[f] = thickness::bubble_frame(cluster.film_bubble_bounds(static_cast<int>(f)), field.params().up);
    return tessellate_with_thickness(cluster, resolution, [&](int film, const geometry::Vec3& p) {
        return field.thickness_nm(film, p, frames[static_cast<size_t>(film)]);
    });
}

geometry::TriangleMesh subdivide_triangles(const geometry::TriangleMesh& in, int n) {
    if (n < 1) throw Error("subdivision: must be at least 1 (got " + std::to_string(n) + ")");
    if (n == 1) return in;
    geometry::TriangleMesh out;
    out.positions = in.positions;
    out.normals = in.normals;
    out.vertex_film = in.vertex_film;
    // Edge points are keyed by (lower vertex, higher vertex, step from the lower one), so the
    // two triangles of a film that share an edge share its points.
    std::map<std::tuple<int, int, int>, int> edge_points;
    auto add = [&](const geometry::Vec3& p, const geometry::Vec3& nrm, int film) {
        out.positions.push_back(p);
        const double len = nrm.length();
        out.normals.push_back(len > 0 ? nrm / len : nrm);
        out.vertex_film.push_back(film);
        return static_cast<int>(out.positions.size()) - 1;
    };
    std::vector<int> grid;
    for (size_t t = 0; t < in.triangles.size(); ++t) {
        const auto& tri = in.triangles[t];
        const int film = in.triangle_film[t];
        // grid(i, j): barycentric (1 − (i + j)/n, i/n, j/n) on corners (v0, v1, v2).
        grid.assign(static_cast<size_t>((n + 1) * (n + 1)), -1);
        auto at = [&](int i, int j) -> int& { return grid[static_cast<size_t>(i * (n + 1) + j)]; };
        auto point = [&](int i, int j) {
            int& id = at(i, j);
            if (id >= 0) return id;
            const int k = n - i - j;
            if (i == 0 && j == 0) return id = tri[0];
            if (i == n) return id = tri[1];
            if (j == n) return id = tri[2];
            // On an edge: (corner a, corner b, steps from a).
            int a = -1, b = -1, q = 0;
            if (j == 0)
                a = tri[0], b = tri[1], q = i;
            else if (i == 0)
                a = tri[0], b = tri[2], q = j;
            else if (k == 0)
                a = tri[1], b = tri[2], q = j;
            const double wa = 1.0 - (i + j) / static_cast<double>(n), w1 = i / static_cast<double>(n),
                         w2 = j / static_cast<double>(n);
            const geometry::Vec3 p = wa * in.positions[tri[0]] + w1 * in.positions[tri[1]] + w2 * in.positions[tri[2]];
            const geometry::Vec3 nrm = wa * in.normals[tri[0]] + w1 * in.normals[tri[1]] + w2 * in.normals[tri[2]];
            if (a < 0) return id = add(p, nrm, film);
            const auto key = a < b ? std::tuple{a, b, q} : std::tuple{b, a, n - q};
            auto it = edge_points.find(key);
            if (it == edge_points.end()) it = edge_points.emplace(key, add(p, nrm, film)).first;
            return id = it->second;
        };
        auto emit = [&](int a, int b, int c) {
            out.triangles.push_back({a, b, c});
            out.triangle_film.push_back(film);
            out.triangle_front.push_back(in.triangle_front[t]);
            out.triangle_back.push_back(in.triangle_back[t]);
        };
        // Both sub-triangles keep the winding of (v0, v1, v2).
        for (int i = 0; i < n; ++i)
            for (int j = 0; j + i < n; ++j) {
                const int a = point(i, j), b = point(i + 1, j), c = point(i, j + 1);
                emit(a, b, c);
                if (i + j + 1 < n) emit(b, point(i + 1, j + 1), c);
            }
    }
    return out;
}

std::vector<double> cos_incidence_from(const geometry::TriangleMesh& mesh, const Imath::V3d& eye) {
    std::vector<double> c(mesh.positions.size());
    for (size_t i = 0; i < c.size(); ++i) {
        const Imath::V3d v = eye - mesh.positions[i];
        const double len = v.length();
        c[i] = len > 0 ? std::min(1.0, std::abs(mesh.normals[i].dot(v)) / len) : 1.0;
    }
    return c;
}

std::vector<colour::XYZ> reflected_xyz(const spectral::Scheme& scheme, std::span<const double> d,
                                       std::span<const double> cos_i) {
    PLATEAU_CHECK(d.size() == cos_i.size());
    std::vector<colour::XYZ> out(d.size());
    // The scheme's accumulator lit by its white: one film per vertex, seen from the viewpoint.
    const auto prototype = scheme.film_stack(spectral::StackSettings{});
    tbb::parallel_for(tbb::blocked_range<size_t>(0, d.size(), 512), [&](const tbb::blocked_range<size_t>& r) {
        const auto stack = prototype->clone();
        for (size_t i = r.begin(); i != r.end(); ++i) {
            stack->begin(spectral::stream_for(d[i], cos_i[i]));
            stack->add_film(d[i], cos_i[i]);
            out[i] = stack->finish().R;
        }
    });
    return out;
}

std::vector<double> delta_e00(std::span<const colour::XYZ> ref, std::span<const colour::XYZ> test,
                              const colour::XYZ& white) {
    PLATEAU_CHECK(ref.size() == test.size());
    std::vector<double> out(ref.size());
    parallel_over(ref.size(), [&](size_t i) {
        out[i] = colour::delta_E_CIE2000(colour::XYZ_to_Lab(ref[i], white), colour::XYZ_to_Lab(test[i], white));
    });
    return out;
}

// --- TabulatedReference -----------------------------------------------------------------------

TabulatedReference::TabulatedReference(const spectral::Scheme& full, double max_thickness_nm)
    : m_full(&full), m_max_d(max_thickness_nm) {
    if (!(max_thickness_nm >= 0))
        throw Error("tabulated reference: the maximum thickness (" + std::to_string(max_thickness_nm) +
                    " nm) must be non-negative");
    m_n = full.options().ior(550.0);
    // The lut's optical path is 2 n d cos θt ≤ 2 n d: UMAX = 2 n max covers every angle.
    const double u_max = std::max(2.0, std::ceil(2.0 * m_n * m_max_d));
    if (u_max > 2e6)
        throw Error("tabulated reference: films up to " + format_shortest(max_thickness_nm) +
                    " nm thick are beyond the table (at most " + format_shortest(std::floor(2e6 / (2.0 * m_n))) +
                    " nm); evaluate the reference directly");
    m_lut = spectral::make_scheme("lut:2,65," + format_shortest(u_max), full.options(), "tabulated reference");
}

TabulatedReference::~TabulatedReference() = default;

colour::XYZ TabulatedReference::operator()(double d, double cos_i) const {
    constexpr double kDirectBelow_nm = 20;
    if (!(d >= 0) || d > m_max_d) return m_full->film(d, cos_i).R;
    const double c = std::clamp(cos_i, 0.0, 1.0);
    if (d * optics::cos_refracted(c, m_n) < kDirectBelow_nm) return m_full->film(d, cos_i).R;
    return m_lut->film(d, cos_i).R;
}

// --- statistics -------------------------------------------------------------------------------

Histogram histogram(std::span<const double> values, int bins, double hi) {
    if (bins < 1) throw Error("histogram: at least one bin is needed (got " + std::to_string(bins) + ")");
    if (!(hi > 0)) hi = 1;
    Histogram h;
    h.hi = hi;
    h.counts.assign(static_cast<size_t>(bins), 0);
    for (double x : values) {
        const double b = std::floor(std::max(0.0, x) / hi * bins);
        ++h.counts[static_cast<size_t>(std::clamp(b, 0.0, static_cast<double>(bins - 1)))];
    }
    return h;
}

// --- VertexColouring --------------------------------------------------------------------------

VertexColouring::VertexColouring(const spectral::SchemeOptions& options, const std::vector<std::string>& specs,
                                 ReferenceEvaluation reference, std::string_view what)
    : m_options(options), m_mode(reference) {
    m_full = spectral::make_scheme("full", options, what);
    const colour::Colorimeter ref(options.observer, options.illuminant);
    m_white = ref.white();
    for (const auto& s : specs) {
        m_built.push_back(spectral::make_scheme(s, options, what));
        SchemeColours c;
        c.spec = s;
        c.name = m_built.back()->name();
        c.nodes = m_built.back()->node_count();
        m_schemes.push_back(std::move(c));
    }
}

VertexColouring::~VertexColouring() = default;

std::string VertexColouring::reference_name() const { return m_full->name(); }
size_t VertexColouring::reference_nodes() const { return m_full->node_count(); }

void VertexColouring::update(const ThicknessMesh& tm, const Imath::V3d& eye, bool normal_incidence) {
    const size_t n = tm.mesh.vertex_count();
    PLATEAU_CHECK(tm.thickness_nm.size() == n);
    m_timings = {};
    auto t0 = Clock::now();
    if (normal_incidence)
        m_cos.assign(n, 1.0);
    else
        m_cos = cos_incidence_from(tm.mesh, eye);
    m_timings.cos_s = seconds_since(t0);

    t0 = Clock::now();
    if (m_mode == ReferenceEvaluation::Table) {
        double dmax = 0;
        for (double d : tm.thickness_nm) dmax = std::max(dmax, d);
        if (!m_table || m_table->max_thickness_nm() < dmax)
            m_table = std::make_unique<TabulatedReference>(*m_full, std::ceil(dmax / 100.0) * 100.0 + 100.0);
        m_ref.resize(n);
        parallel_over(n, [&](size_t i) { m_ref[i] = (*m_table)(tm.thickness_nm[i], m_cos[i]); });
    } else {
        m_ref = reflected_xyz(*m_full, tm.thickness_nm, m_cos);
    }
    m_timings.reference_s = seconds_since(t0);

    t0 = Clock::now();
    m_ref_lab.resize(n);
    parallel_over(n, [&](size_t i) { m_ref_lab[i] = colour::XYZ_to_Lab(m_ref[i], m_white); });
    m_timings.delta_e_s += seconds_since(t0);
    for (size_t s = 0; s < m_schemes.size(); ++s) {
        t0 = Clock::now();
        auto& sc = m_schemes[s];
        sc.xyz = reflected_xyz(*m_built[s], tm.thickness_nm, m_cos);
        m_timings.schemes_s += seconds_since(t0);
        t0 = Clock::now();
        sc.dE00.resize(n);
        parallel_over(n, [&](size_t i) {
            sc.dE00[i] = colour::delta_E_CIE2000(m_ref_lab[i], colour::XYZ_to_Lab(sc.xyz[i], m_white));
        });
        sc.stats = delta_e_stats(sc.dE00);
        m_timings.delta_e_s += seconds_since(t0);
    }
}

}  // namespace plateau::render
