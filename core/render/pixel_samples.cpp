#include "render/pixel_samples.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>

#include "common/error.h"
#include "common/parse.h"
#include "common/random.h"

namespace plateau::render {

PixelFilter PixelFilter::parse(std::string_view text, std::string_view what) {
    const std::string w(what), t(text);
    const auto colon = t.find(':');
    const std::string kind = t.substr(0, colon);
    PixelFilter f;
    if (kind == "box")
        f.kind = Kind::Box, f.radius = 0.5;
    else if (kind == "triangle" || kind == "tent")
        f.kind = Kind::Triangle, f.radius = 1.0;
    else if (kind == "gaussian")
        f.kind = Kind::Gaussian, f.radius = 1.5;
    else if (kind == "blackman-harris")
        f.kind = Kind::BlackmanHarris, f.radius = 1.5;
    else if (kind == "mitchell")
        f.kind = Kind::Mitchell, f.radius = 2.0;
    else
        throw Error(w + ": '" + t + "': unknown filter (box, triangle, gaussian, blackman-harris, mitchell[:RADIUS])");
    if (colon != std::string::npos) {
        f.radius = parse_double(t.substr(colon + 1), w);
        if (!(f.radius >= 0.5 && f.radius <= 4))
            throw Error(w + ": '" + t + "': the radius must be in [0.5, 4] pixels");
    }
    return f;
}

std::string PixelFilter::name() const {
    static const char* names[] = {"box", "triangle", "gaussian", "blackman-harris", "mitchell"};
    return std::string(names[int(kind)]) + ":" + format_shortest(radius);
}

double PixelFilter::eval(double x) const {
    const double a = std::abs(x);
    if (a > radius) return 0;
    switch (kind) {
        case Kind::Box:
            return 1;
        case Kind::Triangle:
            return 1 - a / radius;
        case Kind::Gaussian: {
            const double s = radius / 3;
            return std::exp(-x * x / (2 * s * s)) - std::exp(-radius * radius / (2 * s * s));
        }
        case Kind::BlackmanHarris: {
            // Harris, "On the use of windows for harmonic analysis with the discrete Fourier
            // transform", Proc. IEEE 66(1), 1978: the minimum 4-term window.
            const double t = 2 * std::numbers::pi * (x + radius) / (2 * radius);
            return 0.35875 - 0.48829 * std::cos(t) + 0.14128 * std::cos(2 * t) - 0.01168 * std::cos(3 * t);
        }
        case Kind::Mitchell: {
            constexpr double B = 1.0 / 3, C = 1.0 / 3;
            const double u = 2 * a / radius;  // the filter on [−2, 2]
            if (u < 1) return ((12 - 9 * B - 6 * C) * u * u * u + (-18 + 12 * B + 6 * C) * u * u + (6 - 2 * B)) / 6;
            return ((-B - 6 * C) * u * u * u + (6 * B + 30 * C) * u * u + (-12 * B - 48 * C) * u + (8 * B + 24 * C)) /
                   6;
        }
    }
    return 0;
}

namespace {
constexpr int kBins = 2048;
constexpr int kGuide = 4096;
}  // namespace

FilterSampler::FilterSampler(const PixelFilter& f) : m_filter(f) {
    m_cdf.assign(kBins + 1, 0.0);
    m_sign.assign(kBins, 1.0);
    const double h = 2 * f.radius / kBins;
    for (int i = 0; i < kBins; ++i) {
        // |f| integrated over the bin by Simpson's rule.
        const double x0 = -f.radius + i * h, x1 = x0 + h;
        const double v = (std::abs(f.eval(x0)) + 4 * std::abs(f.eval(0.5 * (x0 + x1))) + std::abs(f.eval(x1))) / 6;
        m_sign[size_t(i)] = f.eval(0.5 * (x0 + x1)) < 0 ? -1.0 : 1.0;
        m_cdf[size_t(i) + 1] = m_cdf[size_t(i)] + v * h;
    }
    const double total = m_cdf.back();
    PLATEAU_CHECK(total > 0);
    for (double& c : m_cdf) c /= total;
    m_inv_bin = 1 / h;
    m_pdf.resize(kBins);
    for (int i = 0; i < kBins; ++i)
        m_pdf[size_t(i)] = (m_cdf[size_t(i) + 1] - m_cdf[size_t(i)]) / h * m_sign[size_t(i)];
    // Guide table (Chen & Asau 1974): for each of kGuide equal steps of u, the last bin whose CDF
    // start lies at or below it, so that offset() walks a few bins instead of bisecting.
    m_guide.resize(kGuide);
    for (int g = 0; g < kGuide; ++g) {
        const auto it = std::upper_bound(m_cdf.begin(), m_cdf.end(), double(g) / kGuide);
        m_guide[size_t(g)] = std::clamp(int(it - m_cdf.begin()) - 1, 0, kBins - 1);
    }
}

double FilterSampler::offset(double u, double& sign) const {
    // The bin whose CDF interval holds u, then linear within it (|f| is piecewise constant there).
    // The same bin as the bisection upper_bound(u) − 1: start from the guide, walk forward.
    int i = m_guide[size_t(std::clamp(int(u * kGuide), 0, kGuide - 1))];
    while (i < kBins - 1 && m_cdf[size_t(i) + 1] <= u) ++i;
    const double lo = m_cdf[size_t(i)], hi = m_cdf[size_t(i) + 1];
    const double t = hi > lo ? (u - lo) / (hi - lo) : 0.5;
    sign = m_sign[size_t(i)];
    const double h = 2 * m_filter.radius / kBins;
    return -m_filter.radius + (i + t) * h;
}

namespace {

std::uint32_t reverse_bits(std::uint32_t x) {
    x = ((x >> 1) & 0x55555555u) | ((x & 0x55555555u) << 1);
    x = ((x >> 2) & 0x33333333u) | ((x & 0x33333333u) << 2);
    x = ((x >> 4) & 0x0F0F0F0Fu) | ((x & 0x0F0F0F0Fu) << 4);
    x = ((x >> 8) & 0x00FF00FFu) | ((x & 0x00FF00FFu) << 8);
    return (x >> 16) | (x << 16);
}

// Burley 2020, listing 2: the Laine–Karras permutation with his improved constants; on
// bit-reversed input it is a nested uniform (Owen) scramble.
std::uint32_t laine_karras(std::uint32_t x, std::uint32_t seed) {
    x ^= x * 0x3d20adeau;
    x += seed;
    x *= (seed >> 16) | 1u;
    x ^= x * 0x05526c56u;
    x ^= x * 0x53a22864u;
    return x;
}

std::uint32_t owen_scramble(std::uint32_t x, std::uint32_t seed) {
    return reverse_bits(laine_karras(reverse_bits(x), seed));
}

// The first two Sobol dimensions: the van der Corput sequence (bit reversal) and the
// dimension whose direction numbers are v_k = v_{k−1} ⊕ (v_{k−1} >> 1), v_0 = 2^31.
std::uint32_t sobol_dim1(std::uint32_t i) {
    std::uint32_t r = 0, v = 0x80000000u;
    for (; i; i >>= 1, v ^= v >> 1)
        if (i & 1u) r ^= v;
    return r;
}

}  // namespace

void sobol_owen_2d(std::uint64_t pixel_seed, std::uint32_t index, double& u, double& v) {
    const std::uint64_t h = splitmix64(pixel_seed);
    // The index is Owen-scrambled too (a permutation within every aligned power-of-two block, so
    // prefixes of 2^m points stay nets), then each dimension gets its own scramble.
    const std::uint32_t i = owen_scramble(index, std::uint32_t(h));
    const std::uint32_t x = owen_scramble(reverse_bits(i), std::uint32_t(h >> 32));
    const std::uint32_t y = owen_scramble(sobol_dim1(i), std::uint32_t(splitmix64(h)));
    u = x * 0x1.0p-32;
    v = y * 0x1.0p-32;
}

double decision_cbrt(double x) {
    // The exponent divided by three in the bit pattern (within 4 % of the root for normal x > 0),
    // then three Newton steps x_{k+1} = x_k − (x_k³ − t)/(3 x_k²): the relative error squares at
    // each step, 4e-2 → 2e-3 → 4e-6 → 2e-11. Only for the renderer's decisions (a few per pixel),
    // where std::cbrt was a tenth of the render time.
    if (!(x > 0x1p-1000)) return std::cbrt(x);
    std::uint64_t i;
    std::memcpy(&i, &x, sizeof i);
    i = i / 3 + 0x2A9F7893782DA1CEull;
    double y;
    std::memcpy(&y, &i, sizeof y);
    for (int k = 0; k < 3; ++k) y -= (y * y * y - x) / (3 * y * y);
    return y;
}

void display_lab(const double xyz[3], double lab[3]) {
    const double k = 1.0 / (1.0 + std::max(0.0, xyz[1]));
    // D65 white (CIE 15:2004): Xn = 0.95047, Yn = 1, Zn = 1.08883.
    const auto f = [](double t) { return t > 216.0 / 24389 ? decision_cbrt(t) : (24389.0 / 27 * t + 16) / 116; };
    const double fx = f(std::max(0.0, xyz[0]) * k / 0.95047), fy = f(std::max(0.0, xyz[1]) * k),
                 fz = f(std::max(0.0, xyz[2]) * k / 1.08883);
    lab[0] = 116 * fy - 16;
    lab[1] = 500 * (fx - fy);
    lab[2] = 200 * (fy - fz);
}

}  // namespace plateau::render
