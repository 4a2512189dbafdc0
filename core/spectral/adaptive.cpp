#include "spectral/adaptive.h"

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "colour/delta_e.h"
#include "common/error.h"
#include "common/parse.h"
#include "optics/thin_film.h"
#include "spectral/scheme_factory.h"
#include "spectral/table_cache.h"

namespace plateau::spectral {

namespace {
/// Cell edges in optical path u (nm); the last cell extends to infinity.
std::vector<double> u_edges() {
    std::vector<double> e;
    for (double u = 0; u < 2000; u += 25) e.push_back(u);
    for (double u = 2000; u < 10000; u += 100) e.push_back(u);
    for (double u = 10000; u <= 40000; u += 500) e.push_back(u);
    return e;  // cells [e_i, e_{i+1}); the last starts at 40000
}
/// Angle-band edges in degrees.
const double kAngleEdges[] = {0, 20, 40, 55, 65, 75, 82, 87, 90};
constexpr int kAngleBands = 8;
}  // namespace

struct AdaptiveScheme::Calibration {
    std::vector<std::unique_ptr<Scheme>> candidates;  // cheapest first
    std::vector<double> edges;
    std::vector<int> choice;  // [cell_u * kAngleBands + band]
    double cos_edges[kAngleBands + 1];
};

namespace {

/// The candidates (cheapest first), the cells and the angle bands, without the choices.
std::shared_ptr<AdaptiveScheme::Calibration> calibration_frame(const SchemeOptions& o) {
    auto cal = std::make_shared<AdaptiveScheme::Calibration>();
    SchemeOptions plain = o;
    plain.incoherent_above_nm = -1;
    cal->candidates.push_back(make_scheme("incoherent", plain));
    for (int n : {3, 4, 5, 6, 8, 10, 12, 16, 20, 24, 32, 40, 48, 64, 80, 96, 128, 160, 200, 256, 320}) {
        cal->candidates.push_back(make_scheme("gauss" + std::to_string(n), plain));
        if (n >= 4) cal->candidates.push_back(make_scheme("wavenumber" + std::to_string(n), plain));
    }
    cal->candidates.push_back(make_scheme("full", plain));
    cal->edges = u_edges();
    for (int b = 0; b <= kAngleBands; ++b) cal->cos_edges[b] = std::cos(kAngleEdges[b] * std::numbers::pi / 180.0);
    cal->cos_edges[kAngleBands] = 0.0;
    cal->choice.assign(cal->edges.size() * kAngleBands, static_cast<int>(cal->candidates.size()) - 1);
    return cal;
}

/// Per (cell, band) the cheapest candidate within tol/2 of `full` on a grid of samples.
std::shared_ptr<const AdaptiveScheme::Calibration> calibrate(const SchemeOptions& o, double tol,
                                                             const colour::XYZ& white, double n0) {
    auto cal = calibration_frame(o);
    const Scheme& full = *cal->candidates.back();
    const size_t ncell = cal->edges.size();
    // Isolated: its threads must not pick up outer tasks while other callers wait for this table.
    tbb::this_task_arena::isolate([&] {
        tbb::parallel_for(size_t(0), ncell * kAngleBands, [&](size_t cell) {
            const size_t iu = cell / kAngleBands;
            const int band = static_cast<int>(cell % kAngleBands);
            const double u0 = cal->edges[iu];
            const double u1 = iu + 1 < ncell ? cal->edges[iu + 1] : 120000.0;
            const double spacing = iu + 1 < ncell ? 20.0 : 500.0;
            const int nu = std::max(2, static_cast<int>(std::ceil((u1 - u0) / spacing))) + 1;
            struct Sample {
                double d, ci;
                colour::Lab R, T;
            };
            std::vector<Sample> samples;
            const double th0 = kAngleEdges[band], th1 = kAngleEdges[band + 1];
            for (double th : {th0, 0.5 * (th0 + th1), th1}) {
                const double ci = std::max(0.0, std::cos(th * std::numbers::pi / 180.0));
                const double path = optics::optical_path_per_nm(ci, n0);
                for (int k = 0; k < nu; ++k) {
                    const double u = u0 + (u1 - u0) * k / (nu - 1);
                    const double d = path > 0 ? u / path : 0.0;
                    const FilmColour f = full.film(d, ci);
                    samples.push_back({d, ci, colour::XYZ_to_Lab(f.R, white), colour::XYZ_to_Lab(f.T, white)});
                }
            }
            for (size_t c = 0; c + 1 < cal->candidates.size(); ++c) {
                bool ok = true;
                for (const auto& s : samples) {
                    const FilmColour f = cal->candidates[c]->film(s.d, s.ci);
                    const double e = std::max(colour::delta_E_CIE2000(s.R, colour::XYZ_to_Lab(f.R, white)),
                                              colour::delta_E_CIE2000(s.T, colour::XYZ_to_Lab(f.T, white)));
                    if (!(e <= 0.5 * tol)) {
                        ok = false;
                        break;
                    }
                }
                if (ok) {
                    cal->choice[cell] = static_cast<int>(c);
                    break;
                }
            }
        });
    });
    return cal;
}

/// On disk the calibration is its choices; the candidates and cells are rebuilt.
TableCodec<AdaptiveScheme::Calibration> calibration_codec(const SchemeOptions& o) {
    return {[](const AdaptiveScheme::Calibration& c) {
                TableWriter w;
                w.vector(c.choice);
                return std::move(w).bytes();
            },
            [o](std::span<const char> bytes) -> std::shared_ptr<const AdaptiveScheme::Calibration> {
                TableReader r(bytes);
                auto choice = r.vector<int>();
                auto cal = calibration_frame(o);
                if (!r.ok() || choice.size() != cal->choice.size()) return nullptr;
                for (int c : choice)
                    if (c < 0 || c >= static_cast<int>(cal->candidates.size())) return nullptr;
                cal->choice = std::move(choice);
                return cal;
            }};
}

}  // namespace

AdaptiveScheme::AdaptiveScheme(const SchemeOptions& o, double tol) : PerFilmScheme(o), m_tol(tol) {
    m_n0 = optics::FilmModel(o.ior).table_index();
    const std::string key =
        colour::to_string(o.observer) + "|" + o.illuminant.name() + "|" + o.ior.to_string() + "|" + format_g17(tol);
    m_cal = cached_table<Calibration>(
        key,
        "the adaptive:" + format_shortest(tol) + " calibration (" + o.illuminant.name() + ", " +
            colour::to_string(o.observer) + ", n = " + o.ior.to_string() + ")",
        [&] { return calibrate(o, tol, m_white, m_n0); }, calibration_codec(o));
}

std::string AdaptiveScheme::name() const { return "adaptive:" + format_shortest(m_tol); }

const Scheme& AdaptiveScheme::choose(double d, double cos_i) const {
    const Calibration& C = *m_cal;
    cos_i = std::clamp(cos_i, 0.0, 1.0);
    const double u = optics::optical_path_per_nm(cos_i, m_n0) * std::max(d, 0.0);
    const size_t iu = static_cast<size_t>(std::upper_bound(C.edges.begin(), C.edges.end(), u) - C.edges.begin()) - 1;
    int band = 0;
    while (band + 1 < kAngleBands && cos_i < C.cos_edges[band + 1]) ++band;
    return *C.candidates[static_cast<size_t>(C.choice[std::min(iu, C.edges.size() - 1) * kAngleBands + band])];
}

FilmColourSP AdaptiveScheme::film_sp(double d, double cos_i) const {
    if (m_options.incoherent_above_nm >= 0 && d >= m_options.incoherent_above_nm)
        return m_cal->candidates.front()->film_sp(d, cos_i);
    return choose(d, cos_i).film_sp(d, cos_i);
}

FilmColour AdaptiveScheme::film(double d, double cos_i) const {
    if (m_options.incoherent_above_nm >= 0 && d >= m_options.incoherent_above_nm)
        return m_cal->candidates.front()->film(d, cos_i);
    return choose(d, cos_i).film(d, cos_i);
}

std::unique_ptr<Scheme> make_adaptive_scheme(std::string_view spec, const SchemeOptions& o, std::string_view what) {
    if (!spec.starts_with("adaptive:"))
        throw Error(std::string(what) + ": '" + std::string(spec) +
                    "': expected adaptive:TOL (a dE00 bound, e.g. adaptive:1)");
    const double tol = parse_double(spec.substr(9), std::string(what) + " (adaptive:TOL)");
    if (!(tol >= 0.01 && tol <= 50))
        throw Error(std::string(what) + ": '" + std::string(spec) + "': TOL must be in [0.01, 50] dE00");
    return std::make_unique<AdaptiveScheme>(o, tol);
}

}  // namespace plateau::spectral
