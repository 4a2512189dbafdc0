// Plateau command line — a render split across MPI ranks by tiles (tile t on rank t mod K),
// gathered on rank 0. Every pixel is computed exactly as in a single-process render, so the
// gathered image is bit-identical for any K.
#pragma once

#include <cstdint>
#include <vector>

#include "render/renderer.h"

namespace plateau::cli {

struct DistributedStats {
    double wall_s = 0;    ///< render + gather, as rank 0 sees it
    double gather_s = 0;  ///< the gather alone
    double bytes = 0;     ///< payload gathered on rank 0 from the other ranks
};

/// Renders with every rank's share of the tiles and returns the whole image on rank 0 (other
/// ranks return their partial result). Without MPI (or with one rank) it is render_image.
render::RenderResult render_distributed(const render::CameraSettings& camera, const render::FilmScene& scene,
                                        const spectral::Scheme& scheme, render::RenderSettings settings,
                                        DistributedStats* stats = nullptr);

/// Packs a finished frame into one float buffer and its counters (RenderTimings::kCounts) into
/// integers, for sending to rank 0, and back.
std::vector<float> pack_render(const render::RenderResult& r);
std::vector<std::int64_t> pack_counters(const render::RenderResult& r);
render::RenderResult unpack_render(const std::vector<float>& data, const std::vector<std::int64_t>& counters,
                                   const render::RenderResult& shape);

}  // namespace plateau::cli
