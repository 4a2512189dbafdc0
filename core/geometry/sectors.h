// Plateau geometry (internal) — the angles of the three sectors around a Plateau border.
#pragma once

#include <array>
#include <vector>

#include "geometry/types.h"

namespace plateau::geometry::detail {

/// Sector angles around an edge where three films meet.
/// \param tangent  the border direction
/// \param in_film  for each film, a direction in the film, perpendicular to the border (any
///                 length), pointing from the border into the film
/// \param pairs    each film's two regions
/// \param regions  the three regions, in the order of the result
/// \return for each region, the angle in degrees between the two films that bound it (the
///         films are sorted by their angle around the tangent; a sector belongs to the region its
///         two bounding films share). NaN for a region no sector can be given to.
std::array<double, 3> sector_angles_deg(const Vec3& tangent, const std::array<Vec3, 3>& in_film,
                                        const std::array<std::array<int, 2>, 3>& pairs,
                                        const std::array<int, 3>& regions);

/// The three angles in degrees between consecutive films around an edge where three films meet,
/// in their counter-clockwise order about `tangent` starting from film 0 (they add up to 360).
/// For borders whose sectors cannot be told apart by region (open films: air everywhere).
std::array<double, 3> film_angles_deg(const Vec3& tangent, const std::array<Vec3, 3>& in_film);

/// Gauss–Legendre nodes and weights on [0, 1].
void gauss_legendre_01(int n, std::vector<double>& nodes, std::vector<double>& weights);

}  // namespace plateau::geometry::detail
