#include "geometry/sectors.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace plateau::geometry::detail {

std::array<double, 3> sector_angles_deg(const Vec3& tangent, const std::array<Vec3, 3>& in_film,
                                        const std::array<std::array<int, 2>, 3>& pairs,
                                        const std::array<int, 3>& regions) {
    constexpr double nan = std::numeric_limits<double>::quiet_NaN();
    std::array<double, 3> out{nan, nan, nan};
    const Vec3 e = tangent.normalized();
    // Directions projected on the plane perpendicular to the border.
    std::array<Vec3, 3> u;
    for (int f = 0; f < 3; ++f) u[f] = (in_film[f] - in_film[f].dot(e) * e).normalized();
    const Vec3 b1 = u[0];
    const Vec3 b2 = e.cross(b1);
    std::array<double, 3> phi{};
    for (int f = 0; f < 3; ++f) {
        phi[f] = std::atan2(u[f].dot(b2), u[f].dot(b1));
        if (phi[f] < 0) phi[f] += 2 * std::numbers::pi;
    }
    phi[0] = 0;
    std::array<int, 3> order{0, 1, 2};
    std::sort(order.begin(), order.end(), [&](int a, int b) { return phi[a] < phi[b]; });
    for (int s = 0; s < 3; ++s) {
        const int f = order[s], g = order[(s + 1) % 3];
        // The angle from film f to film g (counter-clockwise about e), computed from the vectors
        // themselves so that it does not inherit the rounding of the sort keys.
        double angle = std::atan2(u[f].cross(u[g]).dot(e), u[f].dot(u[g]));
        if (angle < 0) angle += 2 * std::numbers::pi;
        int shared = -1, nshared = 0;
        for (int a : pairs[f])
            for (int b : pairs[g])
                if (a == b) {
                    shared = a;
                    ++nshared;
                }
        if (nshared != 1) continue;
        for (int r = 0; r < 3; ++r)
            if (regions[r] == shared) out[r] = angle * 180.0 / std::numbers::pi;
    }
    return out;
}

std::array<double, 3> film_angles_deg(const Vec3& tangent, const std::array<Vec3, 3>& in_film) {
    const Vec3 e = tangent.normalized();
    std::array<Vec3, 3> u;
    for (int f = 0; f < 3; ++f) u[f] = (in_film[f] - in_film[f].dot(e) * e).normalized();
    std::array<double, 3> phi{};
    for (int f = 1; f < 3; ++f) {
        phi[f] = std::atan2(u[0].cross(u[f]).dot(e), u[0].dot(u[f]));
        if (phi[f] < 0) phi[f] += 2 * std::numbers::pi;
    }
    std::array<int, 3> order{0, 1, 2};
    std::sort(order.begin(), order.end(), [&](int a, int b) { return phi[a] < phi[b]; });
    std::array<double, 3> out{};
    for (int s = 0; s < 3; ++s) {
        const int f = order[s], g = order[(s + 1) % 3];
        double angle = std::atan2(u[f].cross(u[g]).dot(e), u[f].dot(u[g]));
        if (angle < 0) angle += 2 * std::numbers::pi;
        out[s] = angle * 180.0 / std::numbers::pi;
    }
    return out;
}

void gauss_legendre_01(int n, std::vector<double>& nodes, std::vector<double>& weights) {
    nodes.assign(n, 0);
    weights.assign(n, 0);
    for (int i = 0; i < n; ++i) {
        // Newton iteration on P_n from the Chebyshev-like initial guess.
        double x = std::cos(std::numbers::pi * (i + 0.75) / (n + 0.5));
        double dp = 1;
        for (int it = 0; it < 100; ++it) {
            double p0 = 1, p1 = x;
            for (int k = 2; k <= n; ++k) {
                const double p2 = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k;
                p0 = p1;
                p1 = p2;
            }
            const double p = n == 1 ? x : p1;
            const double pm1 = n == 1 ? 1 : p0;
            dp = n * (x * p - pm1) / (x * x - 1);
            const double dx = p / dp;
            x -= dx;
            if (std::abs(dx) < 1e-16) break;
        }
        nodes[i] = 0.5 * (1 - x);
        weights[i] = 1.0 / ((1 - x * x) * dp * dp);  // = (2/((1−x²)P'²)) / 2 on [0, 1]
    }
}

}  // namespace plateau::geometry::detail
