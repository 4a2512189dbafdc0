// Plateau — strict reading of JSON documents (scene files) with errors that name the file, the
// key path and the value, suggest the nearest valid key for unknown keys, and give line and
// column for syntax errors. Include only in .cpp files (it pulls in nlohmann/json).
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace plateau {

/// Parses JSON text (comments allowed); syntax errors throw "file:line:col: invalid JSON: ...".
/// Documents larger than limits::kMaxJsonBytes, nested deeper than limits::kMaxJsonDepth or
/// with numbers beyond the range of a double are refused the same way.
nlohmann::json parse_json_text(const std::string& text, const std::string& filename);

/// Levenshtein distance, for "did you mean" suggestions.
size_t edit_distance(const std::string& a, const std::string& b);
/// The candidate nearest to `name` by edit distance ("" when there are none) and that distance.
std::pair<std::string, size_t> nearest_name(const std::string& name, const std::vector<std::string>& candidates);

/// A view of one JSON object at a key path ("camera", "render.shortcuts"). Every get_* marks the
/// key as known; finish() throws for keys that were never asked for.
class JsonObject {
public:
    JsonObject(const nlohmann::json& value, std::string path, std::string filename);

    bool has(const std::string& key) const;
    double get_number(const std::string& key, double fallback, double lo, double hi, bool lo_open = false,
                      bool hi_open = false);
    long get_int(const std::string& key, long fallback, long lo, long hi);
    bool get_bool(const std::string& key, bool fallback);
    std::string get_string(const std::string& key, const std::string& fallback);
    /// A string from a fixed set of choices.
    std::string get_choice(const std::string& key, const std::string& fallback,
                           const std::vector<std::string>& choices);
    /// An array of exactly n numbers.
    std::vector<double> get_numbers(const std::string& key, const std::vector<double>& fallback, size_t n);
    std::vector<std::string> get_strings(const std::string& key, const std::vector<std::string>& fallback);
    /// A nested object (empty object when absent).
    JsonObject get_object(const std::string& key);
    /// The raw value (marks the key as known), or nullptr.
    const nlohmann::json* get_raw(const std::string& key);
    /// A number or null: nullopt when absent or null.
    std::optional<double> get_optional_number(const std::string& key, double lo, double hi);

    /// Throws for any key never asked for, suggesting the nearest asked-for key.
    void finish() const;
    /// "camera.fov_deg"
    std::string where(const std::string& key) const;
    /// The file named in errors.
    const std::string& file() const { return m_file; }
    [[noreturn]] void fail(const std::string& key, const std::string& message) const;

private:
    const nlohmann::json* find(const std::string& key);
    const nlohmann::json& m_value;
    static const nlohmann::json& empty_object();
    std::string m_path, m_file;
    std::set<std::string> m_known;
};

/// Nesting depth: 0 for a scalar, 1 for [] or {"a": 1}, 2 for [[1]] (iterative, any depth).
int json_depth(const nlohmann::json& value);

/// Applies "a.b.c=VALUE" to a JSON document: VALUE is parsed as JSON when it is valid JSON
/// (numbers, true/false, null, [..], {..}, "quoted"), otherwise taken as a string.
void apply_json_override(nlohmann::json& doc, const std::string& assignment);

}  // namespace plateau
