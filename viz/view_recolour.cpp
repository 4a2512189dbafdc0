#include "view_recolour.h"

#include <chrono>
#include <cstdio>

#include "common/error.h"
#include "io/display_colour.h"

namespace plateau::viz {

namespace {
using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
}  // namespace

double view_auto_exposure(const render::ThicknessMesh& mesh, render::VertexColouring& colouring) {
    colouring.update(mesh, Imath::V3d(0, 0, 0), true);
    const auto& ref = colouring.reference_xyz();
    std::vector<float> xyz(3 * ref.size());
    for (size_t i = 0; i < ref.size(); ++i)
        for (int c = 0; c < 3; ++c) xyz[3 * i + static_cast<size_t>(c)] = static_cast<float>(ref[i][c]);
    return io::auto_exposure_to_unit(io::xyz_to_linear_rec709(xyz));
}

std::vector<float> packed_xyz(const std::vector<colour::XYZ>& xyz) {
    std::vector<float> out(3 * xyz.size());
    for (size_t i = 0; i < xyz.size(); ++i) {
        out[3 * i] = static_cast<float>(xyz[i].x);
        out[3 * i + 1] = static_cast<float>(xyz[i].y);
        out[3 * i + 2] = static_cast<float>(xyz[i].z);
    }
    return out;
}

RecolourFrame compute_frame(const ViewerSource& source, render::VertexColouring& colouring,
                            std::shared_ptr<const render::ThicknessMesh> mesh, int mesh_step, const RecolourRequest& rq,
                            std::optional<double>& exposure) {
    const auto t0 = Clock::now();
    RecolourFrame f;
    f.id = rq.id;
    f.step = mesh_step;
    auto t = Clock::now();
    if (!mesh || rq.step != mesh_step) {
        try {
            mesh = std::make_shared<const render::ThicknessMesh>(source.build(rq.step));
            f.step = rq.step;
        } catch (const Error& e) {
            f.error = "4D rotation step " + std::to_string(rq.step) + " skipped: " + e.what();
            if (!mesh) throw;
        }
    }
    f.mesh = mesh;
    f.normal_incidence = rq.normal_incidence;
    f.timing.mesh_s = seconds_since(t);
    t = Clock::now();
    if (!exposure) exposure = view_auto_exposure(*mesh, colouring);
    f.timing.exposure_s = seconds_since(t);
    colouring.update(*mesh, rq.eye, rq.normal_incidence);
    f.timing.spectral = colouring.timings();
    t = Clock::now();
    f.rgb_full = io::display_rgb8(io::xyz_to_linear_rec709(packed_xyz(colouring.reference_xyz())), *exposure);
    for (const auto& s : colouring.schemes()) {
        f.rgb.push_back(io::display_rgb8(io::xyz_to_linear_rec709(packed_xyz(s.xyz)), *exposure));
        f.dE.emplace_back(s.dE00.begin(), s.dE00.end());
        f.stats.push_back(s.stats);
    }
    f.timing.display_s = seconds_since(t);
    f.timing.total_s = seconds_since(t0);
    return f;
}

void RecolourWorker::start(std::shared_ptr<const render::ThicknessMesh> mesh, int step) {
    m_mesh = std::move(mesh);
    m_step = step;
    m_thread = std::thread([this] { loop(); });
}

void RecolourWorker::stop() {
    if (!m_thread.joinable()) return;
    {
        std::lock_guard lock(m_mutex);
        m_stop = true;
    }
    m_cv.notify_one();
    m_thread.join();
}

void RecolourWorker::post(const RecolourRequest& rq) {
    {
        std::lock_guard lock(m_mutex);
        m_pending = rq;
    }
    m_cv.notify_one();
}

std::optional<RecolourFrame> RecolourWorker::take() {
    std::lock_guard lock(m_mutex);
    std::optional<RecolourFrame> f = std::move(m_done);
    m_done.reset();
    return f;
}

void RecolourWorker::loop() {
    for (;;) {
        RecolourRequest rq;
        {
            std::unique_lock lock(m_mutex);
            m_cv.wait(lock, [this] { return m_stop || m_pending; });
            if (m_stop) return;
            rq = *m_pending;
            m_pending.reset();
        }
        std::optional<RecolourFrame> f;
        try {
            f = compute_frame(m_source, m_colouring, m_mesh, m_step, rq, m_exposure);
            m_mesh = f->mesh;
            m_step = f->step;
        } catch (const std::exception& e) {
            std::fprintf(stderr, "plateau view: recolouring failed: %s\n", e.what());
        }
        std::lock_guard lock(m_mutex);
        if (f) m_done = std::move(f);  // a newer result replaces an older one not yet shown
    }
}

}  // namespace plateau::viz
