// Plateau — sample statistics, with one definition of a percentile for the whole program: the
// ΔE00 summaries of `study sampling`, `study images` and `view`, and the automatic exposures
// of `chart`, `render` and `view`.
//
// Percentile (nearest rank): the q-percentile of n values (q ∈ [0, 1]) is the k-th smallest,
// k = ⌈q·n⌉ clamped to [1, n] — the smallest value with at least a fraction q of the values at
// or below it. It is always one of the values (no interpolation); q = 1 gives the maximum, and the
// median of an even count is the lower of the two middle values.
// Reference: R. J. Hyndman, Y. Fan, "Sample quantiles in statistical packages", The American
// Statistician 50(4), 361–365 (1996), definition 1 (the inverse of the empirical distribution
// function).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <span>

namespace plateau {

/// The 0-based index of the q-percentile in n sorted values: ⌈q·n⌉ − 1, clamped to [0, n − 1]
/// (n ≥ 1).
inline size_t percentile_index(size_t n, double q) {
    const double k = std::ceil(std::clamp(q, 0.0, 1.0) * static_cast<double>(n));
    return std::clamp<size_t>(static_cast<size_t>(k), 1, n) - 1;
}

/// The q-percentile of values sorted in ascending order (0 when there are none).
template <class T>
T percentile_of_sorted(std::span<const T> sorted, double q) {
    return sorted.empty() ? T(0) : sorted[percentile_index(sorted.size(), q)];
}

/// The q-percentile of values in any order (0 when there are none); reorders `values`
/// (std::nth_element: linear time, for one percentile of many values).
template <class T>
T select_percentile(std::span<T> values, double q) {
    if (values.empty()) return T(0);
    const auto k = values.begin() + static_cast<std::ptrdiff_t>(percentile_index(values.size(), q));
    std::nth_element(values.begin(), k, values.end());
    return *k;
}

/// Summary of a list of colour differences (ΔE00 of points, vertices or pixels).
struct DeltaEStats {
    size_t count = 0;
    double mean = 0;
    double p50 = 0, p95 = 0, p99 = 0;  ///< percentiles as defined above
    double max = 0;
    double max_at = 0;  ///< the position of the (first) maximum, when positions are given
};

/// The summary of `values`; `positions` (empty, or one per value) give DeltaEStats::max_at
/// (e.g. the thickness of each point of the sampling study).
DeltaEStats delta_e_stats(std::span<const double> values, std::span<const double> positions = {});
DeltaEStats delta_e_stats(std::span<const float> values);

}  // namespace plateau
