#include "common/statistics.h"

#include <vector>

#include "common/error.h"

namespace plateau {

DeltaEStats delta_e_stats(std::span<const double> v, std::span<const double> positions) {
    PLATEAU_CHECK(positions.empty() || positions.size() == v.size());
    DeltaEStats s;
    s.count = v.size();
    if (v.empty()) return s;
    double sum = 0;
    for (size_t i = 0; i < v.size(); ++i) {
        sum += v[i];
        if (v[i] > s.max || i == 0) {
            s.max = v[i];
            if (!positions.empty()) s.max_at = positions[i];
        }
    }
    s.mean = sum / static_cast<double>(v.size());
    std::vector<double> sorted(v.begin(), v.end());
    std::sort(sorted.begin(), sorted.end());
    const std::span<const double> all(sorted);
    s.p50 = percentile_of_sorted(all, 0.50);
    s.p95 = percentile_of_sorted(all, 0.95);
    s.p99 = percentile_of_sorted(all, 0.99);
    return s;
}

DeltaEStats delta_e_stats(std::span<const float> values) {
    const std::vector<double> v(values.begin(), values.end());
    return delta_e_stats(v);
}

}  // namespace plateau
