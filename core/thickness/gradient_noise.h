#pragma once
// 3D gradient noise (Perlin, "Improving noise", SIGGRAPH 2002: quintic fade, the 12 cube-edge
// gradients) over a hashed integer lattice, the building block of the thickness field's fBm.
//
// A lattice cell (its corner, offsets and fades) is computed once and may serve several seeds
// (the domain warp's three noises share one point). cell_noise() evaluates the eight corners
// together with AVX2 when the build targets it, else one corner at a time, and fbm() runs four
// octaves across the lanes where the CPU has AVX-512VL; all paths compute the same products,
// sums and blends in the same order, so they agree bit for bit
// (tests/thickness/gradient_noise_test.cpp).

#include <cstdint>

namespace plateau::thickness {

/// The lattice cell of a point: its integer corner, the offsets inside it and their fades.
struct LatticeCell {
    std::uint32_t X, Y, Z;
    double x, y, z;  ///< offsets from the corner, in [0, 1)
    double u, v, w;  ///< their fades 6t⁵ − 15t⁴ + 10t³
};

LatticeCell lattice_cell(double x, double y, double z);

/// Gradient noise in a cell for one seed, about [−1, 1]: the eight corners' gradients dotted
/// with the offsets, blended along x, then y, then z.
double cell_noise(const LatticeCell& c, std::uint32_t seed);
/// cell_noise for three seeds at one point (the domain warp's three noises), each result equal
/// to cell_noise's.
void cell_noise3(const LatticeCell& c, const std::uint32_t seeds[3], double out[3]);
/// The same, one corner at a time (the reference the vector path is tested against).
double cell_noise_scalar(const LatticeCell& c, std::uint32_t seed);
/// True when cell_noise() takes the AVX2 path in this build.
bool cell_noise_is_vectorised();

/// Fractal Brownian motion: Σₒ gainᵒ · gradient_noise(lacunarityᵒ · (x, y, z), seed + 0x9E3779B9·o)
/// over o = 0 … octaves − 1, each term fused into the sum in octave order. On CPUs with
/// AVX-512VL four octaves run at once, one per vector lane.
double fbm(double x, double y, double z, std::uint32_t seed, int octaves, double gain, double lacunarity);
/// The same sum one octave and one corner at a time (the reference fbm() is tested against).
double fbm_by_octave(double x, double y, double z, std::uint32_t seed, int octaves, double gain, double lacunarity);
/// True when fbm() runs octaves across vector lanes on this CPU.
bool fbm_is_octave_vectorised();

/// 3D gradient noise at a point, about [−1, 1]; 0 at lattice points.
inline double gradient_noise(double x, double y, double z, std::uint32_t seed) {
    return cell_noise(lattice_cell(x, y, z), seed);
}

}  // namespace plateau::thickness
