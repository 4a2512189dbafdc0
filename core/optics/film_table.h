// Plateau — reflectance and transmittance of one film over a grid of thicknesses, angles and
// wavelengths (`plateau film` with ranges or lists), evaluated in parallel and written as CSV or
// JSON in grid order: thickness slowest, then angle, wavelength fastest. Each row is exactly what
// the single-point `plateau film` computes for that point (optics::thin_film in double).
#pragma once

#include <cstdint>
#include <functional>
#include <string_view>
#include <vector>

#include "optics/ior.h"

namespace plateau::optics {

struct FilmGrid {
    std::vector<double> thickness_nm, angle_deg, wavelength_nm;
    std::uint64_t size() const {
        return std::uint64_t(thickness_nm.size()) * angle_deg.size() * wavelength_nm.size();
    }
};

enum class FilmTableFormat { Csv, Json };

/// The CSV header / the JSON "columns": thickness_nm, angle_deg, wavelength_nm, Rs, Rp, Ts, Tp, R, T.
const std::vector<std::string_view>& film_table_columns();

/// Evaluates every grid point and passes the formatted text to `sink` in order, block by block
/// (blocks are computed and formatted in parallel while earlier ones are written). Numbers are
/// the shortest decimal form that reads back as the same double. CSV: a header line, one row a
/// line. JSON: {"columns": [...], "ior": "<model>", "count": N, "rows": [[d, angle, λ, Rs, Rp,
/// Ts, Tp, R, T], ...]}.
void write_film_table(const FilmGrid& grid, const IorModel& ior, FilmTableFormat format,
                      const std::function<void(std::string_view)>& sink);

}  // namespace plateau::optics
