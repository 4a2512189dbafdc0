#include "render/environment.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "colour/colorimetry.h"
#include "common/error.h"
#include "common/random.h"
#include "io/image_io.h"

namespace plateau::render {

using Imath::V3d;

namespace {

constexpr double kFirst = 360, kLast = 830;

/// Tabulates f over 360–830 nm at 1 nm and scales it so that its luminance is `luminance`
/// (Y = Σ ȳ L / Σ ȳ D65, CIE 1931 2°).
colour::TabulatedSpectrum tabulate_with_luminance(const std::function<double(double)>& f, double luminance) {
    const auto& cmf = colour::Cmfs::get(colour::Observer::CIE1931_2deg);
    const auto d65 = colour::Illuminant::D65();
    std::vector<double> v;
    double y = 0, k = 0;
    for (double l = kFirst; l <= kLast; l += 1) {
        v.push_back(f(l));
        y += cmf(l).y * v.back();
        k += cmf(l).y * d65(l);
    }
    const double s = y > 0 ? luminance * k / y : 0.0;
    for (auto& x : v) x *= s;
    return colour::TabulatedSpectrum({kFirst, kLast, 1}, std::move(v));
}

double smoothstep(double a, double b, double x) {
    const double t = std::clamp((x - a) / (b - a), 0.0, 1.0);
    return t * t * (3 - 2 * t);
}

class Room final : public Environment {
public:
    enum Class : std::uint16_t { kSky, kLight, kWall, kFloor, kCeiling, kFrame };

    explicit Room(RoomSettings s) : m_s(std::move(s)) {
        if (m_s.windows.empty()) m_s.windows = RoomSettings::defaults().windows;
        for (const auto& w : m_s.windows) m_window_wall.push_back(wall_index(w.wall));
        const auto win = colour::Illuminant::parse(m_s.window_spectrum, "environment.window_spectrum");
        const auto lamp = colour::Illuminant::parse(m_s.light_spectrum, "environment.light_spectrum");
        // The light falling on walls, floor and ceiling: window and lamp light (each normalised
        // to Y = 1) mixed in proportion to what each source emits, area × luminance.
        const auto winn = tabulate_with_luminance([&](double l) { return win(l); }, 1.0);
        const auto lampn = tabulate_with_luminance([&](double l) { return lamp(l); }, 1.0);
        double window_flux = 0;
        for (const auto& w : m_s.windows) window_flux += w.width * w.height * m_s.window_radiance;
        const double lamp_flux =
            m_s.light_grid_x * m_s.light_grid_z * m_s.light_size * m_s.light_size * m_s.light_radiance;
        m_daylight_share = window_flux + lamp_flux > 0 ? window_flux / (window_flux + lamp_flux) : 0.5;
        const auto ambient = [&](double l) { return m_daylight_share * winn(l) + (1 - m_daylight_share) * lampn(l); };
        m_emitters = {
            {"window (" + win.name() + ")",
             tabulate_with_luminance([&](double l) { return win(l); }, m_s.window_radiance)},
            {"ceiling light (" + lamp.name() + ")",
             tabulate_with_luminance([&](double l) { return lamp(l); }, m_s.light_radiance)},
            {"wall (warm off-white)",
             tabulate_with_luminance([&](double l) { return (0.72 + 0.12 * smoothstep(450, 650, l)) * ambient(l); },
                                     m_s.wall_radiance)},
            {"floor (wood)",
             tabulate_with_luminance([&](double l) { return (0.08 + 0.32 * smoothstep(480, 700, l)) * ambient(l); },
                                     m_s.floor_radiance)},
            {"ceiling (white)",
             tabulate_with_luminance([&](double l) { return 0.85 * ambient(l); }, m_s.ceiling_radiance)},
            {"window bars (dark)", tabulate_with_luminance(ambient, 0.25 * m_s.wall_radiance)},
        };
    }

    EnvSample lookup(const V3d& origin_in, const V3d& dir) const override {
        const V3d lo = m_s.center - m_s.size * 0.5, hi = m_s.center + m_s.size * 0.5;
        V3d o = origin_in;
        if (!(o.x > lo.x && o.x < hi.x && o.y > lo.y && o.y < hi.y && o.z > lo.z && o.z < hi.z)) o = m_s.center;
        double t = std::numeric_limits<double>::infinity();
        int axis = 0;
        bool positive = true;
        for (int k = 0; k < 3; ++k) {
            if (dir[k] > 0) {
                const double tk = (hi[k] - o[k]) / dir[k];
                if (tk < t) t = tk, axis = k, positive = true;
            } else if (dir[k] < 0) {
                const double tk = (lo[k] - o[k]) / dir[k];
                if (tk < t) t = tk, axis = k, positive = false;
            }
        }
        const V3d p = o + dir * t;
        EnvSample s;
        s.count = 1;
        s.weight[0] = 1.0f;
        if (axis == 1) {
            s.emitter[0] = positive ? ceiling_class(p) : static_cast<std::uint16_t>(kFloor);
            if (!positive) s.weight[0] = static_cast<float>(floorboard(p));
            return s;
        }
        // Wall: horizontal coordinate u along the wall, vertical v relative to the room centre.
        const int wall = wall_index(axis, positive);
        const double u = axis == 0 ? p.z - m_s.center.z : p.x - m_s.center.x;
        const double v = p.y - m_s.center.y;
        s.emitter[0] = kWall;
        for (size_t i = 0; i < m_s.windows.size(); ++i) {
            if (m_window_wall[i] != wall) continue;
            const auto& w = m_s.windows[i];
            const double du = u - (w.u - 0.5 * w.width), dv = v - (w.v - 0.5 * w.height);
            if (du < 0 || dv < 0 || du > w.width || dv > w.height) continue;
            // Bars: the frame and the mullions between panes, 0.07 room units wide.
            const double bar = 0.07;
            const double pu = w.width / w.panes_x, pv = w.height / w.panes_y;
            const double fu = std::fmod(du, pu), fv = std::fmod(dv, pv);
            const bool on_bar = fu < 0.5 * bar || fu > pu - 0.5 * bar || fv < 0.5 * bar || fv > pv - 0.5 * bar ||
                                du < bar || dv < bar || du > w.width - bar || dv > w.height - bar;
            s.emitter[0] = on_bar ? kFrame : kSky;
            break;
        }
        return s;
    }

    std::string describe() const override {
        char buf[200];
        std::snprintf(buf, sizeof buf, "room %gx%gx%g: %zu windows (%s, %g), %dx%d ceiling lights (%s, %g), walls %g",
                      m_s.size.x, m_s.size.y, m_s.size.z, m_s.windows.size(), m_s.window_spectrum.c_str(),
                      m_s.window_radiance, m_s.light_grid_x, m_s.light_grid_z, m_s.light_spectrum.c_str(),
                      m_s.light_radiance, m_s.wall_radiance);
        return buf;
    }

private:
    /// The wall a ray leaving along `axis` (0 = x, 2 = z) towards + or − meets: 0 right (+x),
    /// 1 left (−x), 2 front (+z), 3 back (−z) — as windows name them, compared per lookup as ints.
    static int wall_index(int axis, bool positive) { return (axis == 0 ? 0 : 2) + (positive ? 0 : 1); }
    static int wall_index(const std::string& name) {
        return name == "right" ? 0 : name == "left" ? 1 : name == "front" ? 2 : name == "back" ? 3 : -1;
    }

    /// The floor's brightness at p relative to its mean: boards 0.3 wide running front to back,
    /// 2.4 long with staggered joints, each a shade of its own (0.85–1.15, from a hash of the
    /// board) — so that the floor, in view and in the films, reads as a floor and shows the
    /// perspective (a few operations per lookup: a grain of sines cost 5 % of a render). No dark gaps: their thin
    /// high-contrast lines would send most floor pixels to the anti-aliasing's refinement.
    static double floorboard(const V3d& p) {
        constexpr double width = 0.3, length = 2.4;
        const auto column = static_cast<std::int64_t>(std::floor(p.x / width));
        // Joints staggered by a third of a board from one column to the next.
        const auto row = static_cast<std::int64_t>(std::floor(p.z / length + double(((column % 3) + 3) % 3) / 3.0));
        const std::uint64_t h = splitmix64(static_cast<std::uint64_t>(column * 1000003 + row));
        return 0.85 + 0.3 * static_cast<double>(h >> 11) * 0x1.0p-53;
    }

    std::uint16_t ceiling_class(const V3d& p) const {
        const double sx = m_s.size.x / (m_s.light_grid_x + 1), sz = m_s.size.z / (m_s.light_grid_z + 1);
        const double x = p.x - (m_s.center.x - 0.5 * m_s.size.x), z = p.z - (m_s.center.z - 0.5 * m_s.size.z);
        const double ix = std::round(x / sx), iz = std::round(z / sz);
        if (ix < 1 || ix > m_s.light_grid_x || iz < 1 || iz > m_s.light_grid_z) return kCeiling;
        const bool inside =
            std::abs(x - ix * sx) < 0.5 * m_s.light_size && std::abs(z - iz * sz) < 0.5 * m_s.light_size;
        return inside ? kLight : kCeiling;
    }

    RoomSettings m_s;
    std::vector<int> m_window_wall;  ///< wall_index of each window's wall
    double m_daylight_share = 0.5;
};

class LatLong final : public Environment {
public:
    explicit LatLong(LatLongSettings s) : m_s(std::move(s)) {
        const io::FloatImage img = io::read_image(m_s.file);
        const int r = img.channel_index("R"), g = img.channel_index("G"), b = img.channel_index("B");
        if (r < 0 || g < 0 || b < 0)
            throw Error(m_s.file + ": environment map needs R, G, B channels (has " + std::to_string(img.nchannels()) +
                        " channels)");
        if (img.width < 2 || img.height < 2) throw Error(m_s.file + ": environment map is smaller than 2x2 pixels");
        m_w = img.width;
        m_h = img.height;
        m_rgb.resize(static_cast<size_t>(m_w) * m_h * 3);
        for (int y = 0; y < m_h; ++y)
            for (int x = 0; x < m_w; ++x)
                for (int c = 0; c < 3; ++c) {
                    const float v = img.at(x, y, c == 0 ? r : c == 1 ? g : b);
                    if (!std::isfinite(v))
                        throw Error(m_s.file + ": pixel (" + std::to_string(x) + ", " + std::to_string(y) +
                                    ") is not finite");
                    m_rgb[(static_cast<size_t>(y) * m_w + x) * 3 + c] = std::max(0.0f, v) * float(m_s.intensity);
                }
        const auto basis = make_rgb_basis();
        m_emitters = {{"map red basis", basis[0]}, {"map green basis", basis[1]}, {"map blue basis", basis[2]}};
    }

    EnvSample lookup(const V3d&, const V3d& d) const override {
        const double rot = m_s.rotation_deg * std::numbers::pi / 180.0;
        const double phi = std::atan2(d.x, -d.z) - rot;
        double u = phi / (2 * std::numbers::pi) + 0.5;
        u -= std::floor(u);
        const double v = std::acos(std::clamp(d.y, -1.0, 1.0)) / std::numbers::pi;
        // Bilinear, wrapping in u, clamped in v.
        const double fx = u * m_w - 0.5, fy = std::clamp(v * m_h - 0.5, 0.0, m_h - 1.0);
        const int x0 = static_cast<int>(std::floor(fx)), y0 = static_cast<int>(fy);
        const double ax = fx - x0, ay = fy - y0;
        EnvSample s;
        s.count = 3;
        for (int c = 0; c < 3; ++c) {
            const auto at = [&](int x, int y) {
                x = ((x % m_w) + m_w) % m_w;
                y = std::clamp(y, 0, m_h - 1);
                return m_rgb[(static_cast<size_t>(y) * m_w + x) * 3 + c];
            };
            const double top = (1 - ax) * at(x0, y0) + ax * at(x0 + 1, y0);
            const double bot = (1 - ax) * at(x0, y0 + 1) + ax * at(x0 + 1, y0 + 1);
            s.emitter[c] = static_cast<std::uint16_t>(c);
            s.weight[c] = static_cast<float>((1 - ay) * top + ay * bot);
        }
        return s;
    }

    std::string describe() const override {
        return "latlong " + m_s.file + " (" + std::to_string(m_w) + "x" + std::to_string(m_h) + ")";
    }

private:
    LatLongSettings m_s;
    int m_w = 0, m_h = 0;
    std::vector<float> m_rgb;
};

}  // namespace

RoomSettings RoomSettings::defaults() {
    // Large windows on every wall, so that the films show their colours over wide reflections
    // of daylight (the paper's room had "several bright windows").
    RoomSettings s;
    s.windows = {
        {"back", -2.8, 0.8, 4.2, 5.0, 3, 4},  {"back", 2.8, 0.8, 4.2, 5.0, 3, 4},  {"left", 0.0, 0.6, 8.0, 4.4, 5, 3},
        {"right", -1.0, 0.8, 5.0, 4.0, 3, 3}, {"front", 0.0, 0.8, 6.0, 4.0, 4, 3},
    };
    return s;
}

std::unique_ptr<Environment> make_room(const RoomSettings& settings) {
    for (double v : {settings.size.x, settings.size.y, settings.size.z})
        if (!(v > 0)) throw Error("environment.size: every extent must be > 0");
    for (double v : {settings.window_radiance, settings.light_radiance, settings.wall_radiance, settings.floor_radiance,
                     settings.ceiling_radiance})
        if (!(v >= 0) || !std::isfinite(v)) throw Error("environment: radiances must be finite and >= 0");
    for (const auto& [text, what] : {std::pair{settings.window_spectrum, "environment.window_spectrum"},
                                     std::pair{settings.light_spectrum, "environment.light_spectrum"}})
        colour::Illuminant::parse(text, what);  // the error names the key and the value
    for (const auto& w : settings.windows) {
        if (w.wall != "back" && w.wall != "front" && w.wall != "left" && w.wall != "right")
            throw Error("environment.windows: wall '" + w.wall + "' is not one of back, front, left, right");
        if (!(w.width > 0 && w.height > 0) || w.panes_x < 1 || w.panes_y < 1)
            throw Error("environment.windows: width, height must be > 0 and panes >= 1");
    }
    return std::make_unique<Room>(settings);
}

std::unique_ptr<Environment> make_latlong(const LatLongSettings& settings) {
    if (!(settings.intensity >= 0) || !std::isfinite(settings.intensity))
        throw Error("environment.intensity: must be finite and >= 0");
    return std::make_unique<LatLong>(settings);
}

std::array<colour::TabulatedSpectrum, 3> make_rgb_basis() {
    const auto& cmf = colour::Cmfs::get(colour::Observer::CIE1931_2deg);
    const auto d65 = colour::Illuminant::D65();
    double k = 0;
    for (double l = kFirst; l <= kLast; l += 1) k += cmf(l).y * d65(l);
    const double centres[3] = {610, 545, 450}, widths[3] = {45, 40, 35};
    const auto g = [&](int j, double l) {
        const double z = (l - centres[j]) / widths[j];
        return std::exp(-0.5 * z * z);
    };
    // XYZ of D65·g_j (columns), then A = XYZ(D65 g)^-1 · M so that XYZ(B_c) = M e_c.
    Imath::M33d G;
    for (int j = 0; j < 3; ++j) {
        V3d xyz(0, 0, 0);
        for (double l = kFirst; l <= kLast; l += 1) xyz += cmf(l) * (d65(l) * g(j, l) / k);
        for (int i = 0; i < 3; ++i) G[i][j] = xyz[i];
    }
    const Imath::M33d A = G.inverse() * colour::sRGB_to_XYZ_matrix();
    std::array<colour::TabulatedSpectrum, 3> out;
    for (int c = 0; c < 3; ++c) {
        std::vector<double> v;
        for (double l = kFirst; l <= kLast; l += 1) {
            double s = 0;
            for (int j = 0; j < 3; ++j) s += A[j][c] * g(j, l);
            v.push_back(d65(l) * s);
        }
        out[static_cast<size_t>(c)] = colour::TabulatedSpectrum({kFirst, kLast, 1}, std::move(v));
    }
    return out;
}

}  // namespace plateau::render
