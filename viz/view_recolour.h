// Plateau viz — the recolouring of `plateau view`, apart from VTK: one request (viewpoint, normal
// incidence, 4D rotation step) gives one self-contained frame of display colours and per-vertex
// ΔE00. A frame is computed on the caller's thread (the first frame, scripted keys) or on the
// worker thread that keeps the window responsive while the camera moves. Internal to viz/.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "viewer.h"

namespace plateau::viz {

/// What to recolour for.
struct RecolourRequest {
    long id = 0;
    int step = 0;  ///< 4D rotation step of the mesh
    Imath::V3d eye{0, 0, 0};
    bool normal_incidence = false;
};

/// Everything the views need from one recolouring, self-contained (the main thread never reads
/// the VertexColouring while the worker may be writing it).
struct RecolourFrame {
    long id = 0;
    int step = 0;
    std::shared_ptr<const render::ThicknessMesh> mesh;
    bool normal_incidence = false;
    std::vector<std::uint8_t> rgb_full;
    std::vector<std::vector<std::uint8_t>> rgb;  ///< per scheme
    std::vector<std::vector<float>> dE;          ///< per scheme
    std::vector<DeltaEStats> stats;
    RecolourTiming timing;
    std::string error;  ///< a 4D rotation step that could not be built
};

/// XYZ values packed as floats (x, y, z per value).
std::vector<float> packed_xyz(const std::vector<colour::XYZ>& xyz);

/// One recolouring: builds the mesh of `rq.step` when it differs from `mesh_step` (a step that
/// cannot be built keeps `mesh` and reports the error in the frame, unless there is no mesh yet),
/// fixes the automatic exposure on the first call (`exposure` unset), updates `colouring` and
/// converts its colours to display colours.
RecolourFrame compute_frame(const ViewerSource& source, render::VertexColouring& colouring,
                            std::shared_ptr<const render::ThicknessMesh> mesh, int mesh_step, const RecolourRequest& rq,
                            std::optional<double>& exposure);

/// The worker thread of the interactive window: the newest posted request replaces an older one
/// not yet started, and the newest finished frame replaces one not yet taken.
class RecolourWorker {
public:
    /// `exposure` must already be fixed (the first frame is computed synchronously).
    RecolourWorker(const ViewerSource& source, render::VertexColouring& colouring, std::optional<double>& exposure)
        : m_source(source), m_colouring(colouring), m_exposure(exposure) {}
    ~RecolourWorker() { stop(); }
    RecolourWorker(const RecolourWorker&) = delete;
    RecolourWorker& operator=(const RecolourWorker&) = delete;

    /// Starts the thread from the mesh on screen.
    void start(std::shared_ptr<const render::ThicknessMesh> mesh, int step);
    /// Stops and joins the thread (nothing when it is not running).
    void stop();
    void post(const RecolourRequest& rq);
    /// The newest finished frame, if any.
    std::optional<RecolourFrame> take();

private:
    void loop();

    const ViewerSource& m_source;
    render::VertexColouring& m_colouring;
    std::optional<double>& m_exposure;
    std::thread m_thread;
    std::mutex m_mutex;
    std::condition_variable m_cv;
    std::optional<RecolourRequest> m_pending;
    std::optional<RecolourFrame> m_done;
    bool m_stop = false;
    std::shared_ptr<const render::ThicknessMesh> m_mesh;  ///< the worker's current mesh
    int m_step = 0;
};

}  // namespace plateau::viz
