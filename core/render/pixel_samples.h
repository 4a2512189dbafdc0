// Plateau — where a pixel's camera rays go and how they are weighted: anti-aliasing by
// stratified sub-pixel samples and a reconstruction filter.
//
// Sample positions: the first two dimensions of the Sobol sequence (a (0, 2)-sequence: every
// power-of-two prefix of 2^m points is a (0, m, 2)-net, one point in every elementary box of area
// 2^-m), Owen-scrambled per pixel with Burley's hash, so pixels are decorrelated while each keeps
// its stratification; the scrambled points are a pure function of (seed, pixel, index), so the
// image does not depend on thread scheduling or MPI ranks.
// Reference: Sobol', USSR Comput. Math. Math. Phys. 7(4), 1967; Owen, "Randomly permuted
// (t,m,s)-nets and (t,s)-sequences", 1995; Burley, "Practical hash-based Owen scrambling", JCGT
// 9(4), 2020.
//
// Filter: each pixel value is (1/N) Σ w_i L(x_i) over its N samples x_i, drawn by filter
// importance sampling — offsets distributed as |f| (separable, f(x, y) = f(x) f(y)) over the
// filter's support, which reaches into the neighbouring pixels, with weights
// w = sign(f) (∫|f| / ∫f)² (1 for filters without negative lobes) — so every pixel is computed
// from its own samples alone and the reconstruction is exactly the filter in expectation.
// Reference: Ernst, Stamminger & Greiner, "Filter importance sampling", IEEE Symposium on
// Interactive Ray Tracing 2006; Pharr, Jakob & Humphreys, "Physically Based Rendering", 4th ed.,
// §8.8 (FilterSampler).
#pragma once

#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace plateau::render {

/// A separable pixel reconstruction filter of radius r (pixels): f(x, y) = f1(x) f1(y).
struct PixelFilter {
    enum class Kind { Box, Triangle, Gaussian, BlackmanHarris, Mitchell };
    Kind kind = Kind::BlackmanHarris;
    double radius = 1.5;
    /// "box", "triangle", "gaussian", "blackman-harris", "mitchell", optionally ":RADIUS"
    /// (defaults 0.5, 1, 1.5, 1.5, 2); errors name `what` and the value.
    static PixelFilter parse(std::string_view text, std::string_view what);
    std::string name() const;  ///< "blackman-harris:1.5"
    /// The one-dimensional filter at offset x (pixels); 0 outside [−r, r].
    ///   box 1; triangle 1 − |x|/r; gaussian exp(−x²/(2σ²)) − exp(−r²/(2σ²)) with σ = r/3;
    ///   blackman-harris the 4-term window (Harris 1978) over [−r, r]; mitchell B = C = 1/3 scaled
    ///   to [−r, r] (Mitchell & Netravali, "Reconstruction filters in computer graphics", 1988).
    double eval(double x) const;
};

/// Draws sub-pixel offsets distributed as |f| of a filter, by the inverse of its tabulated CDF.
class FilterSampler {
public:
    explicit FilterSampler(const PixelFilter& filter);
    /// Offset from the pixel centre for u ∈ [0, 1) (one dimension) and the sign of f there.
    double offset(double u, double& sign) const;
    const PixelFilter& filter() const { return m_filter; }
    /// The density offset() draws x from (|f| binned, normalised to 1), times the sign of f
    /// there; 0 outside [−r, r].
    double signed_pdf(double x) const {
        const double b = (x + m_filter.radius) * m_inv_bin;
        return b >= 0 && b < double(m_pdf.size()) ? m_pdf[size_t(b)] : 0.0;
    }

private:
    PixelFilter m_filter;
    std::vector<double> m_cdf, m_sign;  // bins over [−r, r]
    std::vector<int> m_guide;           // u step → first candidate bin
    std::vector<double> m_pdf;          // signed_pdf per bin
    double m_inv_bin = 0;               // bins per pixel
};

/// The i-th point of pixel `pixel_seed`'s Owen-scrambled Sobol sequence in [0, 1)².
void sobol_owen_2d(std::uint64_t pixel_seed, std::uint32_t index, double& u, double& v);

/// The colour space in which the renderer decides where a pixel needs more samples: CIE 1976
/// L*a*b* of XYZ compressed as XYZ/(1 + Y) (so highlights far above white differ as they look on
/// a display that rolls them off), against the D65 white.
void display_lab(const double xyz[3], double lab[3]);

/// The cube root as display_lab takes it: to 1e-10 relative for x > 2^-1000, 5× cheaper than
/// std::cbrt.
double decision_cbrt(double x);

/// CIE 1976 ΔE*ab between two display_lab colours.
template <class T, class U>
double lab_distance(const T a[3], const U b[3]) {
    const double d0 = double(a[0]) - double(b[0]), d1 = double(a[1]) - double(b[1]), d2 = double(a[2]) - double(b[2]);
    return std::sqrt(d0 * d0 + d1 * d1 + d2 * d2);
}

}  // namespace plateau::render
