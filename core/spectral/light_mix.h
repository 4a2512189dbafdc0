// Plateau — what one look-up of the light sees: a few emitter classes with weights. An
// environment answers a ray with one (render/environment.h); a film-stack accumulator turns it
// into light at its nodes or in RGB from tables it builds once per emitter
// (spectral/film_stack.h), so a look-up costs no spectral work.
#pragma once

#include <array>
#include <cstdint>

namespace plateau::spectral {

/// Up to three emitter classes (indices into the emitters an accumulator was made with) with
/// weights (radiance scale factors).
struct LightMix {
    std::array<std::uint16_t, 3> emitter{0, 0, 0};
    std::array<float, 3> weight{0, 0, 0};
    int count = 0;
};

}  // namespace plateau::spectral
