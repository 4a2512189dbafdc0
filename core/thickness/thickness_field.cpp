#include "thickness/thickness_field.h"

#include <algorithm>
#include <cmath>

#include "common/error.h"
#include "common/parse.h"
#include "common/random.h"
#include "thickness/gradient_noise.h"

namespace plateau::thickness {

namespace {

/// Standard deviation of one octave of gradient_noise over random points (measured: 0.270 over
/// 2·10⁵ samples).
constexpr double kOctaveRms = 0.27;

[[noreturn]] void bad(std::string_view what, const std::string& key, const std::string& value, const std::string& why) {
    throw Error(std::string(what) + ": " + key + "=" + value + ": " + why);
}

void check_range(std::string_view what, const char* key, double v, double lo, double hi) {
    if (!(v >= lo && v <= hi))
        bad(what, key, format_shortest(v), "must be in [" + format_shortest(lo) + ", " + format_shortest(hi) + "]");
}

void validate(const ThicknessParams& p, std::string_view what) {
    check_range(what, "base_nm", p.base_nm, 0, 1e6);
    check_range(what, "amplitude_nm", p.amplitude_nm, 0, 1e6);
    check_range(what, "top_nm", p.top_nm, 0, 1e6);
    check_range(what, "bottom_nm", p.bottom_nm, 0, 1e6);
    check_range(what, "anisotropy", p.anisotropy, 1e-3, 1e3);
    check_range(what, "octaves", p.octaves, 1, 16);
    check_range(what, "lacunarity", p.lacunarity, 1, 16);
    check_range(what, "gain", p.gain, 0, 1);
    check_range(what, "warp", p.warp, 0, 100);
    if (!(p.frequency > 0 && p.frequency <= 1e6))
        bad(what, "frequency", format_shortest(p.frequency), "must be in (0, 1e6]");
    if (!(p.up.length() > 0) || !std::isfinite(p.up.length())) bad(what, "up", "0:0:0", "must be a non-zero vector");
    check_range(what, "time_s", p.time_s, 0, 1e10);
    if (p.model == ThicknessModel::Noise && p.time_s != 0)
        bad(what, "time_s", format_shortest(p.time_s), "the noise field does not evolve; set model=drainage");
    const DrainageParams& d = p.drainage;
    const auto positive = [&](const char* key, double v, double hi) {
        if (!(v > 0 && v <= hi)) bad(what, key, format_shortest(v), "must be in (0, " + format_shortest(hi) + "]");
    };
    check_range(what, "initial_nm", d.initial_nm, 0, 1e6);
    positive("viscosity_mPa_s", d.viscosity_mPa_s, 1e9);
    positive("density_kg_m3", d.density_kg_m3, 1e5);
    check_range(what, "gravity_m_s2", d.gravity_m_s2, 0, 1e4);
    check_range(what, "slip_nm", d.slip_nm, 0, 1e9);
    check_range(what, "floor_nm", d.floor_nm, 0, 1e5);
    check_range(what, "evaporation_nm_s", d.evaporation_nm_s, 0, 1e6);
    check_range(what, "drip_nm", d.drip_nm, 0, 1e9);
    if (d.drip_nm > 0 && d.drip_nm <= d.floor_nm)
        bad(what, "drip_nm", format_shortest(d.drip_nm),
            "must be above floor_nm=" + format_shortest(d.floor_nm) + " (or 0: never)");
    if (d.drip_nm > 0 && d.initial == DrainageParams::Initial::Uniform && d.initial_nm > d.drip_nm)
        bad(what, "initial_nm", format_shortest(d.initial_nm), "is above drip_nm=" + format_shortest(d.drip_nm));
    positive("unit_m", d.unit_m, 1e3);
    check_range(what, "mesh_resolution", d.mesh_resolution, 0, 256);
    check_range(what, "order", d.order, 1, 2);
    if (!(d.cfl > 0 && d.cfl <= 1))
        bad(what, "cfl", format_shortest(d.cfl),
            "must be in (0, 1]: the explicit upwind scheme is monotone, and keeps the thickness at or above "
            "floor_nm, only for steps up to the step rule's limit");
    check_range(what, "step_s", d.step_s, 0, 1e10);
    if (d.initial == DrainageParams::Initial::Uniform && d.initial_nm < d.floor_nm)
        bad(what, "initial_nm", format_shortest(d.initial_nm),
            "is below floor_nm=" + format_shortest(d.floor_nm) + " (the black film is the thinnest state)");
}

}  // namespace

BubbleFrame bubble_frame(const Imath::Box3d& b, const Vec3& up_in) {
    BubbleFrame f;
    if (b.isEmpty()) return f;
    const Vec3 up = up_in.normalized();
    f.centre = b.center();
    const Vec3 s = b.size();
    const double h = 0.5 * (std::abs(up.x) * s.x + std::abs(up.y) * s.y + std::abs(up.z) * s.z);
    f.half_height = h > 0 && std::isfinite(h) ? h : 1.0;
    return f;
}

namespace {
/// Film `id`'s own seed of the noise.
std::uint64_t film_seed_of(std::uint64_t seed, int id) {
    return splitmix64(seed ^ splitmix64(static_cast<std::uint64_t>(id) + 0x632BE59BD9B4E019ull));
}
constexpr int kSeedTable = 4096;
}  // namespace

ThicknessField::ThicknessField(const ThicknessParams& params) : m_p(params) {
    validate(m_p, "thickness field");
    m_p.up = m_p.up.normalized();
    const Vec3 helper = std::abs(m_p.up.x) < 0.9 ? Vec3(1, 0, 0) : Vec3(0, 0, 1);
    m_h1 = helper.cross(m_p.up).normalized();
    m_h2 = m_p.up.cross(m_h1).normalized();
    // Octaves are nearly independent, so the fBm's variance is Σ gain²ⁱ times one octave's;
    // scale the sum to a standard deviation of 1/3 (then |n| > 1, clamped, is rare).
    double var = 0, amp = 1;
    for (int o = 0; o < m_p.octaves; ++o, amp *= m_p.gain) var += amp * amp;
    m_norm = 1 / (3 * kOctaveRms * std::sqrt(var));
    // G(u) = top (1−u)(1−2u) + base 4u(1−u) + bottom u(2u−1), expanded.
    m_qa = 2 * m_p.top_nm - 4 * m_p.base_nm + 2 * m_p.bottom_nm;
    m_qb = -3 * m_p.top_nm + 4 * m_p.base_nm - m_p.bottom_nm;
    m_qc = m_p.top_nm;
    double gmin = std::min(m_p.top_nm, m_p.bottom_nm), gmax = std::max(m_p.top_nm, m_p.bottom_nm);
    if (m_qa != 0) {
        const double u = -m_qb / (2 * m_qa);
        if (u > 0 && u < 1) {
            const double g = (m_qa * u + m_qb) * u + m_qc;
            gmin = std::min(gmin, g);
            gmax = std::max(gmax, g);
        }
    }
    m_min = std::max(0.0, gmin - m_p.amplitude_nm);
    m_max = std::max(0.0, gmax + m_p.amplitude_nm);
    m_film_seeds.resize(kSeedTable);
    for (int id = 0; id < kSeedTable; ++id) m_film_seeds[size_t(id)] = film_seed_of(m_p.seed, id);
}

double ThicknessField::gravity_nm(double h) const {
    h = std::clamp(h, -1.0, 1.0);
    const double u = 0.5 * (1 - h);
    return (m_qa * u + m_qb) * u + m_qc;
}

double ThicknessField::noise(int film_id, const Vec3& p, const BubbleFrame& frame) const {
    const std::uint64_t film_seed = film_id >= 0 && film_id < int(m_film_seeds.size())
                                        ? m_film_seeds[size_t(film_id)]
                                        : film_seed_of(m_p.seed, film_id);
    const auto s0 = static_cast<std::uint32_t>(film_seed), s1 = static_cast<std::uint32_t>(film_seed >> 32);
    const Vec3 d = m_p.relative ? (p - frame.centre) / frame.half_height : p;
    const double f = m_p.frequency, fh = m_p.frequency / m_p.anisotropy;
    double x = fh * d.dot(m_h1), y = f * d.dot(m_p.up), z = fh * d.dot(m_h2);
    if (m_p.warp > 0) {
        // Three noises at one point: one lattice cell for all three seeds.
        const std::uint32_t seeds[3] = {s1 ^ 0xA511E9B3u, s1 ^ 0x63D83595u, s1 ^ 0x1B873593u};
        double w[3];
        cell_noise3(lattice_cell(x, y, z), seeds, w);
        x += m_p.warp * w[0];
        y += m_p.warp * w[1];
        z += m_p.warp * w[2];
    }
    return std::clamp(fbm(x, y, z, s0, m_p.octaves, m_p.gain, m_p.lacunarity) * m_norm, -1.0, 1.0);
}

double ThicknessField::thickness_nm(int film_id, const Vec3& p, const BubbleFrame& frame) const {
    const double h = (p - frame.centre).dot(m_p.up) / frame.half_height;
    const double g = gravity_nm(h);
    const double n = m_p.amplitude_nm > 0 ? noise(film_id, p, frame) : 0.0;
    return std::max(0.0, g + m_p.amplitude_nm * n);
}

const std::vector<std::string>& thickness_param_keys() {
    // The noise field's keys, then the model's and the drainage model's.
    // clang-format off
    static const std::vector<std::string> keys{
        "base_nm", "amplitude_nm", "top_nm", "bottom_nm", "anisotropy", "octaves", "lacunarity", "gain", "warp",
        "frequency", "relative", "seed", "up", "model", "time_s", "initial", "initial_nm", "viscosity_mPa_s",
        "density_kg_m3", "gravity_m_s2", "slip_nm", "floor_nm", "evaporation_nm_s", "drip_nm", "unit_m",
        "mesh_resolution", "order", "cfl", "step_s"};
    // clang-format on
    return keys;
}

ThicknessParams parse_thickness_params(std::string_view text, std::string_view what, ThicknessParams p) {
    std::vector<std::string> seen;
    for (const auto& item : split_list(text, what)) {
        const auto eq = item.find('=');
        if (eq == std::string::npos)
            throw Error(std::string(what) + ": '" + item + "': expected key=value (keys: base_nm, amplitude_nm, ...)");
        std::string key = item.substr(0, eq), value = item.substr(eq + 1);
        while (!key.empty() && key.back() == ' ') key.pop_back();
        while (!value.empty() && value.front() == ' ') value.erase(value.begin());
        if (value.empty()) bad(what, key, value, "missing value");
        if (std::find(seen.begin(), seen.end(), key) != seen.end()) bad(what, key, value, "key given twice");
        seen.push_back(key);
        const std::string label = std::string(what) + ": " + key;
        if (key == "base_nm")
            p.base_nm = parse_double(value, label);
        else if (key == "amplitude_nm")
            p.amplitude_nm = parse_double(value, label);
        else if (key == "top_nm")
            p.top_nm = parse_double(value, label);
        else if (key == "bottom_nm")
            p.bottom_nm = parse_double(value, label);
        else if (key == "anisotropy")
            p.anisotropy = parse_double(value, label);
        else if (key == "octaves")
            p.octaves = static_cast<int>(parse_int(value, label, 1, 16));
        else if (key == "lacunarity")
            p.lacunarity = parse_double(value, label);
        else if (key == "gain")
            p.gain = parse_double(value, label);
        else if (key == "warp")
            p.warp = parse_double(value, label);
        else if (key == "frequency")
            p.frequency = parse_double(value, label);
        else if (key == "seed")
            p.seed = static_cast<std::uint64_t>(parse_int(value, label, 0, 9'007'199'254'740'992L));
        else if (key == "relative") {
            if (value == "1" || value == "true" || value == "yes")
                p.relative = true;
            else if (value == "0" || value == "false" || value == "no")
                p.relative = false;
            else
                bad(what, key, value, "expected 0 or 1");
        } else if (key == "up") {
            static const std::pair<const char*, Vec3> axes[] = {
                {"x", {1, 0, 0}},   {"+x", {1, 0, 0}}, {"-x", {-1, 0, 0}}, {"y", {0, 1, 0}},  {"+y", {0, 1, 0}},
                {"-y", {0, -1, 0}}, {"z", {0, 0, 1}},  {"+z", {0, 0, 1}},  {"-z", {0, 0, -1}}};
            bool found = false;
            for (const auto& [name, v] : axes)
                if (value == name) {
                    p.up = v;
                    found = true;
                }
            if (!found) {
                const auto parts = split_list(value, label, ':');
                if (parts.size() != 3) bad(what, key, value, "expected x, y, z, -x, -y, -z or X:Y:Z");
                for (int k = 0; k < 3; ++k) p.up[k] = parse_double(parts[k], label);
            }
        } else if (key == "model") {
            if (value == "noise")
                p.model = ThicknessModel::Noise;
            else if (value == "drainage")
                p.model = ThicknessModel::Drainage;
            else
                bad(what, key, value, "expected noise or drainage");
        } else if (key == "time_s")
            p.time_s = parse_double(value, label);
        else if (key == "initial") {
            if (value == "uniform")
                p.drainage.initial = DrainageParams::Initial::Uniform;
            else if (value == "noise")
                p.drainage.initial = DrainageParams::Initial::Noise;
            else
                bad(what, key, value, "expected uniform or noise");
        } else if (key == "initial_nm")
            p.drainage.initial_nm = parse_double(value, label);
        else if (key == "viscosity_mPa_s")
            p.drainage.viscosity_mPa_s = parse_double(value, label);
        else if (key == "density_kg_m3")
            p.drainage.density_kg_m3 = parse_double(value, label);
        else if (key == "gravity_m_s2")
            p.drainage.gravity_m_s2 = parse_double(value, label);
        else if (key == "slip_nm")
            p.drainage.slip_nm = parse_double(value, label);
        else if (key == "floor_nm") {
            // The two equilibrium black films (Exerowa & Kruglyakov, "Foam and Foam Films", 1998).
            if (value == "common")
                p.drainage.floor_nm = 30;
            else if (value == "newton")
                p.drainage.floor_nm = 5;
            else
                p.drainage.floor_nm = parse_double(value, label);
        } else if (key == "evaporation_nm_s")
            p.drainage.evaporation_nm_s = parse_double(value, label);
        else if (key == "drip_nm")
            p.drainage.drip_nm = parse_double(value, label);
        else if (key == "unit_m")
            p.drainage.unit_m = parse_double(value, label);
        else if (key == "mesh_resolution")
            p.drainage.mesh_resolution = static_cast<int>(parse_int(value, label, 0, 256));
        else if (key == "order")
            p.drainage.order = static_cast<int>(parse_int(value, label, 1, 2));
        else if (key == "cfl")
            p.drainage.cfl = parse_double(value, label);
        else if (key == "step_s")
            p.drainage.step_s = parse_double(value, label);
        else {
            std::string keys;
            for (const auto& k : thickness_param_keys()) keys += (keys.empty() ? "" : ", ") + k;
            throw Error(std::string(what) + ": unknown key '" + key + "' (keys: " + keys + ")");
        }
    }
    validate(p, what);
    return p;
}

std::string format_thickness_params(const ThicknessParams& p) {
    auto f = format_shortest;
    std::string s = "base_nm=" + f(p.base_nm) + ",amplitude_nm=" + f(p.amplitude_nm) + ",top_nm=" + f(p.top_nm) +
                    ",bottom_nm=" + f(p.bottom_nm) + ",anisotropy=" + f(p.anisotropy) +
                    ",octaves=" + std::to_string(p.octaves) + ",lacunarity=" + f(p.lacunarity) + ",gain=" + f(p.gain) +
                    ",warp=" + f(p.warp) + ",frequency=" + f(p.frequency) + ",relative=" + (p.relative ? "1" : "0") +
                    ",seed=" + std::to_string(p.seed) + ",up=" + f(p.up.x) + ":" + f(p.up.y) + ":" + f(p.up.z);
    if (p.model == ThicknessModel::Drainage) {
        s += ',';
        s += format_drainage_params(p);
    }
    return s;
}

std::string format_drainage_params(const ThicknessParams& p) {
    auto f = format_shortest;
    const DrainageParams& d = p.drainage;
    return "model=drainage,time_s=" + f(p.time_s) +
           ",initial=" + (d.initial == DrainageParams::Initial::Noise ? "noise" : "uniform") +
           ",initial_nm=" + f(d.initial_nm) + ",viscosity_mPa_s=" + f(d.viscosity_mPa_s) +
           ",density_kg_m3=" + f(d.density_kg_m3) + ",gravity_m_s2=" + f(d.gravity_m_s2) + ",slip_nm=" + f(d.slip_nm) +
           ",floor_nm=" + f(d.floor_nm) + ",evaporation_nm_s=" + f(d.evaporation_nm_s) + ",drip_nm=" + f(d.drip_nm) +
           ",unit_m=" + f(d.unit_m) + ",mesh_resolution=" + std::to_string(d.mesh_resolution) +
           ",order=" + std::to_string(d.order) + ",cfl=" + f(d.cfl) + ",step_s=" + f(d.step_s);
}

}  // namespace plateau::thickness
