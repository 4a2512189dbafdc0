#include "render/distributed.h"

#include <cstdlib>
#include <iterator>

#include "cli/mpi_session.h"
#include "common/error.h"

namespace plateau::cli {

render::RenderResult render_distributed(const render::CameraSettings& camera, const render::FilmScene& scene,
                                        const spectral::Scheme& scheme, render::RenderSettings rs,
                                        DistributedStats* stats) {
    const double t0 = mpi::wtime();
    if (!mpi::active() || mpi::size() == 1) {
        auto r = render::render_image(camera, scene, scheme, rs);
        if (stats) *stats = {mpi::wtime() - t0, 0, 0};
        return r;
    }
    rs.tile_rank = mpi::rank();
    rs.tile_ranks = mpi::size();
    // Test hook: make one rank fail in the middle of a distributed render, to check that the
    // whole run fails with that rank's message instead of hanging (tests/cli/mpi.cmake).
    if (const char* f = std::getenv("PLATEAU_TEST_FAIL_RANK"); f && std::atoi(f) == mpi::rank())
        throw Error("injected failure on this rank (PLATEAU_TEST_FAIL_RANK)");
    rs.progress = rs.progress && mpi::is_root();
    render::RenderResult r = render::render_image(camera, scene, scheme, rs);
    const double t1 = mpi::wtime();

    const render::TileGrid grid(r.width, r.height);
    const size_t ns = r.spectral_lambda_nm.size();
    // My tiles, in tile order: xyz, AOVs, spectral per pixel; then my counters.
    std::vector<float> mine;
    size_t own = 0;  // reserved exactly: growing by doubling would hold up to 1.5 times the tiles
    for (long t = 0; t < grid.count(); ++t)
        if (grid.owner(t, mpi::size()) == mpi::rank()) grid.for_each_pixel(t, [&](size_t) { ++own; });
    mine.reserve(own * (3 + r.aovs.size() + ns));
    for (long t = 0; t < grid.count(); ++t)
        if (grid.owner(t, mpi::size()) == mpi::rank())
            grid.for_each_pixel(t, [&](size_t p) {
                for (int c = 0; c < 3; ++c) mine.push_back(r.xyz[3 * p + size_t(c)]);
                for (const auto& a : r.aovs) mine.push_back(a.second[p]);
                for (size_t k = 0; k < ns; ++k) mine.push_back(r.spectral[p * ns + k]);
            });
    const std::vector<float> all = mpi::gather_floats(mine);
    // The counters travel as integers (a float is exact only to 2^24 hits). Each rank counts the
    // rays and refined pixels of its own tiles (the halo pixels re-traced for pooling apart).
    render::RenderTimings& tally = r.timings;
    constexpr auto& kCounts = render::RenderTimings::kCounts;
    const std::vector<std::int64_t> counts = mpi::gather_int64s(pack_counters(r));
    if (mpi::is_root()) {
        size_t i = 0;
        for (int k = 0; k < mpi::size(); ++k)
            for (long t = 0; t < grid.count(); ++t)
                if (grid.owner(t, mpi::size()) == k)
                    grid.for_each_pixel(t, [&](size_t p) {
                        for (int c = 0; c < 3; ++c) r.xyz[3 * p + size_t(c)] = all[i++];
                        for (auto& a : r.aovs) a.second[p] = all[i++];
                        for (size_t s = 0; s < ns; ++s) r.spectral[p * ns + s] = all[i++];
                    });
        const size_t n = std::size(kCounts);
        PLATEAU_CHECK(i == all.size() && counts.size() == n * size_t(mpi::size()));
        for (size_t c = 0; c < n; ++c) {
            tally.*kCounts[c] = 0;
            for (size_t k = c; k < counts.size(); k += n) tally.*kCounts[c] += counts[k];
        }
    }
    const double t2 = mpi::wtime();
    tally.render_s = t2 - t0;
    if (stats) *stats = {t2 - t0, t2 - t1, double(all.size() - mine.size()) * sizeof(float)};
    return r;
}

std::vector<float> pack_render(const render::RenderResult& r) {
    std::vector<float> out = r.xyz;
    for (const auto& a : r.aovs) out.insert(out.end(), a.second.begin(), a.second.end());
    out.insert(out.end(), r.spectral.begin(), r.spectral.end());
    out.push_back(float(r.timings.render_s));
    return out;
}

std::vector<std::int64_t> pack_counters(const render::RenderResult& r) {
    std::vector<std::int64_t> out;
    for (auto count : render::RenderTimings::kCounts) out.push_back(r.timings.*count);
    return out;
}

render::RenderResult unpack_render(const std::vector<float>& d, const std::vector<std::int64_t>& counters,
                                   const render::RenderResult& shape) {
    render::RenderResult r = shape;
    size_t i = 0;
    for (auto& v : r.xyz) v = d[i++];
    for (auto& a : r.aovs)
        for (auto& v : a.second) v = d[i++];
    for (auto& v : r.spectral) v = d[i++];
    r.timings.render_s = d[i++];
    constexpr auto& kCounts = render::RenderTimings::kCounts;
    PLATEAU_CHECK(i == d.size() && counters.size() == std::size(kCounts));
    for (size_t c = 0; c < counters.size(); ++c) r.timings.*kCounts[c] = counters[c];
    return r;
}

}  // namespace plateau::cli
