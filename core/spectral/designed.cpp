#include "spectral/designed.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>

#include "common/error.h"
#include "common/json_reader.h"
#include "common/parse.h"
#include "spectral/designed_table.h"
#include "spectral/designer.h"
#include "spectral/scheme_factory.h"

namespace plateau::spectral {

using colour::XYZ;

namespace {

constexpr const char* kFormat = "plateau designed node set";
constexpr int kVersion = 1;
/// The hard bound of the format on any weight, relative to its channel's white.
constexpr double kWeightLimit = 100;

std::vector<double> number_array(JsonObject& o, const std::string& key, bool required) {
    const nlohmann::json* v = o.get_raw(key);
    if (!v) {
        if (required) o.fail(key, "missing (required)");
        return {};
    }
    if (!v->is_array()) o.fail(key, "expected an array of numbers, got " + std::string(v->type_name()));
    std::vector<double> out;
    for (size_t i = 0; i < v->size(); ++i) {
        const auto& x = (*v)[i];
        if (!x.is_number())
            o.fail(key + "[" + std::to_string(i) + "]",
                   "expected a number, got " + std::string(x.type_name()) + " " + x.dump());
        const double d = x.get<double>();
        if (!std::isfinite(d)) o.fail(key + "[" + std::to_string(i) + "]", "must be finite, got " + x.dump());
        out.push_back(d);
    }
    return out;
}

std::pair<double, double> pair_of(JsonObject& o, const std::string& key, double lo, double hi) {
    if (!o.has(key)) o.fail(key, "missing (required)");
    const auto v = o.get_numbers(key, {}, 2);
    if (!(v[0] >= lo && v[1] >= v[0] && v[1] <= hi))
        o.fail(key, "expected [MIN, MAX] with " + format_shortest(lo) + " <= MIN <= MAX <= " + format_shortest(hi) +
                        ", got [" + format_shortest(v[0]) + ", " + format_shortest(v[1]) + "]");
    return {v[0], v[1]};
}

std::string required_string(JsonObject& o, const std::string& key) {
    if (!o.has(key)) o.fail(key, "missing (required)");
    return o.get_string(key, "");
}

DesignedStats read_stats(JsonObject o) {
    DesignedStats s;
    s.count = static_cast<size_t>(o.get_int("count", 0, 0, 1000000000));
    s.max_R = o.get_number("max_dE00_R", -1, -1, 1e6);
    s.p99_R = o.get_number("p99_dE00_R", -1, -1, 1e6);
    s.mean_R = o.get_number("mean_dE00_R", -1, -1, 1e6);
    s.max_T = o.get_number("max_dE00_T", -1, -1, 1e6);
    s.max_at_nm = o.get_number("max_at_nm", -1, -1, 1e7);
    s.max_at_deg = o.get_number("max_at_deg", -1, -1, 90);
    o.finish();
    return s;
}

nlohmann::ordered_json stats_json(const DesignedStats& s) {
    nlohmann::ordered_json j;
    j["count"] = s.count;
    j["max_dE00_R"] = s.max_R;
    j["p99_dE00_R"] = s.p99_R;
    j["mean_dE00_R"] = s.mean_R;
    j["max_dE00_T"] = s.max_T;
    j["max_at_nm"] = s.max_at_nm;
    j["max_at_deg"] = s.max_at_deg;
    return j;
}

bool is_file_spec(std::string_view s) { return s.find('/') != std::string_view::npos || s.ends_with(".json"); }

std::string read_file(const std::string& path, std::string_view what, std::string_view spec) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec))
        throw Error(std::string(what) + ": '" + std::string(spec) + "': no such file '" + path + "'");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(std::string(what) + ": '" + std::string(spec) + "': cannot read '" + path + "'");
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

}  // namespace

XYZ designed_white(const DesignedSet& set) {
    return colour::Colorimeter(colour::parse_observer(set.observer), colour::Illuminant::parse(set.illuminant)).white();
}

DesignedSet parse_designed_set(const std::string& text, const std::string& filename) {
    nlohmann::json doc;
    try {
        doc = parse_json_text(text, filename);
    } catch (const nlohmann::json::exception& e) {
        // e.g. a number too large for a double ("1e999"): out of range, not a syntax error.
        throw Error(filename + ": invalid JSON: " + e.what());
    }
    JsonObject root(doc, "", filename);
    DesignedSet s;
    if (!root.has("format")) root.fail("format", "missing (required): expected \"" + std::string(kFormat) + "\"");
    if (root.get_string("format", "") != kFormat)
        root.fail("format", "expected \"" + std::string(kFormat) + "\" (is this a designed node set?)");
    if (!root.has("version")) root.fail("version", "missing (required)");
    if (root.get_int("version", 0, 0, 1000) != kVersion)
        root.fail("version", "this program reads version " + std::to_string(kVersion));
    s.nodes_nm = number_array(root, "nodes_nm", true);
    if (s.nodes_nm.empty()) root.fail("nodes_nm", "must hold at least one node");
    if (s.nodes_nm.size() > 4001) root.fail("nodes_nm", "more than 4001 nodes");
    for (size_t k = 0; k < s.nodes_nm.size(); ++k) {
        const double l = s.nodes_nm[k];
        if (!(l >= 380 && l <= 780))
            root.fail("nodes_nm[" + std::to_string(k) + "]", format_shortest(l) + " nm is outside [380, 780] nm");
        if (k > 0 && !(l > s.nodes_nm[k - 1]))
            root.fail("nodes_nm[" + std::to_string(k) + "]", "nodes must be ascending and distinct (" +
                                                                 format_shortest(s.nodes_nm[k - 1]) + " then " +
                                                                 format_shortest(l) + " nm)");
    }
    {
        if (!root.has("weights"))
            root.fail("weights", "missing (required): {\"X\": [...], \"Y\": [...], \"Z\": [...]}");
        JsonObject w = root.get_object("weights");
        const auto X = number_array(w, "X", true), Y = number_array(w, "Y", true), Z = number_array(w, "Z", true);
        for (const auto& [key, v] : {std::pair{"X", &X}, std::pair{"Y", &Y}, std::pair{"Z", &Z}})
            if (v->size() != s.nodes_nm.size())
                w.fail(key, std::to_string(v->size()) + " weights for " + std::to_string(s.nodes_nm.size()) + " nodes");
        w.finish();
        for (size_t k = 0; k < X.size(); ++k) s.weights.push_back(XYZ(X[k], Y[k], Z[k]));
    }
    {
        if (!root.has("design")) root.fail("design", "missing (required)");
        JsonObject d = root.get_object("design");
        s.illuminant = required_string(d, "illuminant");
        s.observer = required_string(d, "observer");
        try {
            s.illuminant = colour::Illuminant::parse(s.illuminant, "illuminant").name();
        } catch (const Error& e) {
            d.fail("illuminant", e.what());
        }
        try {
            colour::parse_observer(s.observer, "observer");
        } catch (const Error& e) {
            d.fail("observer", e.what());
        }
        s.ior = d.get_string("ior", s.ior);
        try {
            optics::IorModel::parse(s.ior, "ior");
        } catch (const Error& e) {
            d.fail("ior", e.what());
        }
        s.polarisation = d.get_choice("polarisation", s.polarisation, {"averaged"});
        std::tie(s.thickness_min_nm, s.thickness_max_nm) = pair_of(d, "thickness_nm", 0, 1e6);
        std::tie(s.angle_min_deg, s.angle_max_deg) = pair_of(d, "angles_deg", 0, 90);
        s.thickness_step_nm = d.get_number("thickness_step_nm", 0, 0, 1e4);
        s.angle_step_deg = d.get_number("angle_step_deg", s.angle_step_deg, 0, 90, true);
        s.min_spacing_nm = d.get_number("min_spacing_nm", s.min_spacing_nm, 0, 400, true);
        s.weight_bound = d.get_number("weight_bound", s.weight_bound, 0, kWeightLimit, true);
        s.percentile = d.get_number("percentile", s.percentile, 50, 100);
        s.seed = static_cast<std::uint64_t>(d.get_number("seed", 1, 0, 9.2e18));
        s.starts = static_cast<int>(d.get_int("starts", 0, 0, 1000000));
        s.optimiser = d.get_string("optimiser", "");
        d.finish();
    }
    if (root.has("achieved")) {
        JsonObject a = root.get_object("achieved");
        if (a.has("design_grid")) s.design_grid = read_stats(a.get_object("design_grid"));
        if (a.has("held_out")) s.held_out = read_stats(a.get_object("held_out"));
        a.finish();
    }
    s.description = root.get_string("description", "");
    s.command = root.get_string("command", "");
    s.plateau_version = root.get_string("plateau_version", "");
    root.finish();

    // The white: a constant spectrum integrates to it; every weight bounded.
    const XYZ white = designed_white(s);
    XYZ sum(0, 0, 0);
    for (const auto& w : s.weights) sum += w;
    static const char* names[] = {"X", "Y", "Z"};
    for (int c = 0; c < 3; ++c) {
        if (!(std::abs(sum[c] - white[c]) <= 1e-12 * white[c]))
            throw Error(filename + ": weights." + names[c] + ": the weights sum to " + format_g17(sum[c]) +
                        ", not to the white " + format_g17(white[c]) + " of " + s.illuminant + " / CIE " + s.observer +
                        " (a constant spectrum must integrate to the white)");
        for (size_t k = 0; k < s.weights.size(); ++k)
            if (!(std::abs(s.weights[k][c]) <= kWeightLimit * white[c]))
                throw Error(filename + ": weights." + names[c] + "[" + std::to_string(k) +
                            "]: " + format_shortest(s.weights[k][c]) + " exceeds the bound " +
                            format_shortest(kWeightLimit) + " x white");
    }
    return s;
}

std::string designed_set_json(const DesignedSet& s) {
    nlohmann::ordered_json j;
    j["format"] = kFormat;
    j["version"] = kVersion;
    if (!s.description.empty()) j["description"] = s.description;
    j["nodes_nm"] = s.nodes_nm;
    std::vector<double> X, Y, Z;
    for (const auto& w : s.weights) {
        X.push_back(w.x);
        Y.push_back(w.y);
        Z.push_back(w.z);
    }
    j["weights"] = {{"X", X}, {"Y", Y}, {"Z", Z}};
    nlohmann::ordered_json d;
    d["illuminant"] = s.illuminant;
    d["observer"] = s.observer;
    d["ior"] = s.ior;
    d["polarisation"] = s.polarisation;
    d["thickness_nm"] = {s.thickness_min_nm, s.thickness_max_nm};
    d["angles_deg"] = {s.angle_min_deg, s.angle_max_deg};
    d["thickness_step_nm"] = s.thickness_step_nm;
    d["angle_step_deg"] = s.angle_step_deg;
    d["min_spacing_nm"] = s.min_spacing_nm;
    d["weight_bound"] = s.weight_bound;
    d["percentile"] = s.percentile;
    d["seed"] = s.seed;
    d["starts"] = s.starts;
    if (!s.optimiser.empty()) d["optimiser"] = s.optimiser;
    j["design"] = d;
    if (s.design_grid.count > 0 || s.held_out.count > 0)
        j["achieved"] = {{"design_grid", stats_json(s.design_grid)}, {"held_out", stats_json(s.held_out)}};
    if (!s.command.empty()) j["command"] = s.command;
    if (!s.plateau_version.empty()) j["plateau_version"] = s.plateau_version;
    return j.dump(2) + "\n";
}

std::vector<std::string> shipped_designed_sets() {
    std::vector<std::string> out;
    for (const auto& [name, text] : designed_table()) out.push_back(name);
    std::sort(out.begin(), out.end());
    return out;
}

DesignedSet load_designed_set(std::string_view spec, std::string_view what) {
    const std::string source(spec);
    if (source.empty())
        throw Error(std::string(what) + ": 'designed:': expected designed:NAME (a shipped set) or designed:FILE.json");
    if (!is_file_spec(source)) {
        for (const auto& [name, text] : designed_table())
            if (name == source) return parse_designed_set(text, "designed:" + name);
        std::error_code ec;
        if (!std::filesystem::is_regular_file(source, ec)) {
            std::string list;
            for (const auto& n : shipped_designed_sets()) list += (list.empty() ? "" : ", ") + n;
            throw Error(std::string(what) + ": 'designed:" + source + "': no shipped designed set '" + source +
                        "' (shipped: " + (list.empty() ? "none" : list) + ") and no such file");
        }
    }
    return parse_designed_set(read_file(source, what, "designed:" + source), source);
}

DesignSpec design_spec_of(const DesignedSet& set) {
    DesignSpec s;
    s.nodes = static_cast<int>(set.nodes_nm.size());
    s.thickness_min_nm = set.thickness_min_nm;
    s.thickness_max_nm = set.thickness_max_nm;
    s.angle_min_deg = set.angle_min_deg;
    s.angle_max_deg = std::min(set.angle_max_deg, 89.0);
    s.thickness_step_nm = set.thickness_step_nm;
    s.angle_step_deg = set.angle_step_deg;
    s.min_spacing_nm = set.min_spacing_nm;
    s.weight_bound = set.weight_bound;
    s.percentile = set.percentile;
    s.seed = set.seed;
    s.options.illuminant = colour::Illuminant::parse(set.illuminant);
    s.options.observer = colour::parse_observer(set.observer);
    s.options.ior = optics::IorModel::parse(set.ior);
    return s;
}

std::vector<XYZ> DesignedScheme::weights_for(const SchemeOptions& o, const DesignedSet& set, bool& refitted) {
    const bool same = colour::Illuminant::parse(set.illuminant).name() == o.illuminant.name() &&
                      colour::parse_observer(set.observer) == o.observer;
    refitted = !same;
    if (same) return set.weights;
    // Another illuminant or observer: the same nodes, the weights refitted over the design
    // range. Cached per (nodes, range, illuminant, observer): the fit takes ~0.1 s.
    static std::mutex mutex;
    static std::map<std::string, std::vector<XYZ>> cache;
    std::string key = o.illuminant.name() + "|" + colour::to_string(o.observer) + "|" + set.ior + "|" +
                      format_g17(set.thickness_min_nm) + ":" + format_g17(set.thickness_max_nm) + "|" +
                      format_g17(set.angle_min_deg) + ":" + format_g17(set.angle_max_deg) + "|" +
                      format_g17(set.thickness_step_nm) + "|" + format_g17(set.angle_step_deg) + "|" +
                      format_g17(set.weight_bound) + "|" + format_g17(set.percentile);
    for (double l : set.nodes_nm) {
        key += ',';
        key += format_g17(l);
    }
    std::lock_guard<std::mutex> lock(mutex);
    if (auto it = cache.find(key); it != cache.end()) return it->second;
    // The set's own design (range, grid, criterion) under the requested illuminant and observer.
    DesignSpec spec = design_spec_of(set);
    spec.options = o;
    spec.options.ior = optics::IorModel::parse(set.ior);
    spec.options.incoherent_above_nm = -1;
    auto w = fit_weights(set.nodes_nm, spec);
    cache[key] = w;
    return w;
}

DesignedScheme::DesignedScheme(const SchemeOptions& o, std::string source, DesignedSet set)
    : DesignedScheme(o, std::move(source), set, {}, false) {}

DesignedScheme::DesignedScheme(const SchemeOptions& o, std::string source, DesignedSet set, std::vector<XYZ> w,
                               bool refitted)
    : SpectralPathScheme(o, set.nodes_nm, w.empty() ? weights_for(o, set, refitted) : std::move(w)),
      m_source(std::move(source)),
      m_set(std::move(set)),
      m_refitted(refitted) {}

std::unique_ptr<Scheme> make_designed_family_scheme(const SchemeName& name, const SchemeOptions& o) {
    DesignedSet set = load_designed_set(name.args, name.what);
    return std::make_unique<DesignedScheme>(o, std::string(name.args), std::move(set));
}

}  // namespace plateau::spectral
