#include "common/json_reader.h"

#include <algorithm>
#include <cmath>

#include "common/error.h"
#include "common/limits.h"
#include "common/parse.h"

namespace plateau {

namespace {

/// Line and column (1-based) of byte `byte` of `text`.
std::string line_col(const std::string& text, size_t byte) {
    byte = std::min(byte, text.size());
    long line = 1, col = 1;
    for (size_t i = 0; i < byte; ++i) {
        if (text[i] == '\n')
            ++line, col = 1;
        else
            ++col;
    }
    return std::to_string(line) + ":" + std::to_string(col);
}

/// nlohmann's message without its "[json.exception.xxx.nnn] " prefix.
std::string bare_message(const nlohmann::json::exception& e) {
    std::string msg = e.what();
    if (auto p = msg.find("] "); p != std::string::npos && msg[0] == '[') msg = msg.substr(p + 2);
    return msg;
}

/// Thrown by the parser callback when the document nests too deeply.
struct TooDeep {};

}  // namespace

nlohmann::json parse_json_text(const std::string& text, const std::string& filename) {
    if (text.size() > limits::kMaxJsonBytes)
        throw Error(filename + ": the document has " + std::to_string(text.size()) + " bytes; at most " +
                    std::to_string(limits::kMaxJsonBytes) + " are accepted");
    // The callback sees every value with its depth; refusing deep nesting here keeps every later
    // recursive walk of the document (dump, comparison, destruction) shallow.
    // The depth given with an object or array start is that of the enclosing container.
    const nlohmann::json::parser_callback_t depth_check = [](int depth, nlohmann::json::parse_event_t event,
                                                             nlohmann::json&) {
        using E = nlohmann::json::parse_event_t;
        if ((event == E::object_start || event == E::array_start) && depth >= limits::kMaxJsonDepth) throw TooDeep{};
        return true;
    };
    try {
        return nlohmann::json::parse(text, depth_check, true, /*ignore_comments=*/true);
    } catch (const TooDeep&) {
        throw Error(filename + ": invalid JSON: nested deeper than " + std::to_string(limits::kMaxJsonDepth) +
                    " levels");
    } catch (const nlohmann::json::parse_error& e) {
        // e.byte is the 1-based offset of the offending character.
        const size_t byte = e.byte == 0 ? 0 : e.byte - 1;
        std::string msg = e.what();
        if (auto p = msg.find("syntax error"); p != std::string::npos) msg = msg.substr(p);
        throw Error(filename + ":" + line_col(text, byte) + ": invalid JSON: " + msg);
    } catch (const nlohmann::json::exception& e) {
        // A number too large for a double ("number overflow parsing '1e999'"): find the token.
        const std::string msg = bare_message(e);
        std::string where;
        if (auto q = msg.find('\''); q != std::string::npos) {
            const std::string token = msg.substr(q + 1, msg.rfind('\'') - q - 1);
            if (auto at = text.find(token); !token.empty() && at != std::string::npos) where = ":" + line_col(text, at);
        }
        throw Error(filename + where + ": invalid JSON: " + msg + " (numbers must fit a double)");
    }
}

size_t edit_distance(const std::string& a, const std::string& b) {
    std::vector<size_t> prev(b.size() + 1), cur(b.size() + 1);
    for (size_t j = 0; j <= b.size(); ++j) prev[j] = j;
    for (size_t i = 1; i <= a.size(); ++i) {
        cur[0] = i;
        for (size_t j = 1; j <= b.size(); ++j)
            cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
        std::swap(prev, cur);
    }
    return prev[b.size()];
}

std::pair<std::string, size_t> nearest_name(const std::string& name, const std::vector<std::string>& candidates) {
    std::string best;
    size_t best_d = std::string::npos;
    for (const auto& c : candidates)
        if (const size_t d = edit_distance(name, c); d < best_d) best_d = d, best = c;
    return {best, best_d};
}

const nlohmann::json& JsonObject::empty_object() {
    static const nlohmann::json e = nlohmann::json::object();
    return e;
}

JsonObject::JsonObject(const nlohmann::json& value, std::string path, std::string filename)
    : m_value(value.is_null() ? empty_object() : value), m_path(std::move(path)), m_file(std::move(filename)) {
    if (!m_value.is_object())
        throw Error(m_file + ": " + (m_path.empty() ? std::string("the document") : m_path) +
                    ": expected an object {...}, got " + std::string(m_value.type_name()));
}

std::string JsonObject::where(const std::string& key) const { return m_path.empty() ? key : m_path + "." + key; }

void JsonObject::fail(const std::string& key, const std::string& message) const {
    throw Error(m_file + ": " + where(key) + ": " + message);
}

bool JsonObject::has(const std::string& key) const { return m_value.contains(key); }

const nlohmann::json* JsonObject::find(const std::string& key) {
    m_known.insert(key);
    auto it = m_value.find(key);
    return it == m_value.end() ? nullptr : &*it;
}

const nlohmann::json* JsonObject::get_raw(const std::string& key) { return find(key); }

namespace {
std::string shown(const nlohmann::json& v) {
    std::string s = v.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
    if (s.size() > 60) s = s.substr(0, 57) + "...";
    return s;
}
}  // namespace

double JsonObject::get_number(const std::string& key, double fallback, double lo, double hi, bool lo_open,
                              bool hi_open) {
    const auto* v = find(key);
    if (!v) return fallback;
    if (!v->is_number()) fail(key, "expected a number, got " + std::string(v->type_name()) + " " + shown(*v));
    const double x = v->get<double>();
    const bool bad_lo = lo_open ? !(x > lo) : !(x >= lo);
    const bool bad_hi = hi_open ? !(x < hi) : !(x <= hi);
    if (!std::isfinite(x) || bad_lo || bad_hi)
        fail(key, format_shortest(x) + " is out of range " + (lo_open ? "(" : "[") + format_shortest(lo) + ", " +
                      format_shortest(hi) + (hi_open ? ")" : "]"));
    return x;
}

long JsonObject::get_int(const std::string& key, long fallback, long lo, long hi) {
    const auto* v = find(key);
    if (!v) return fallback;
    if (!v->is_number_integer() && !(v->is_number_float() && std::floor(v->get<double>()) == v->get<double>()))
        fail(key, "expected an integer, got " + std::string(v->type_name()) + " " + shown(*v));
    const double x = v->get<double>();
    if (x < double(lo) || x > double(hi))
        fail(key, format_shortest(x) + " is out of range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return static_cast<long>(x);
}

bool JsonObject::get_bool(const std::string& key, bool fallback) {
    const auto* v = find(key);
    if (!v) return fallback;
    if (!v->is_boolean()) fail(key, "expected true or false, got " + std::string(v->type_name()) + " " + shown(*v));
    return v->get<bool>();
}

std::string JsonObject::get_string(const std::string& key, const std::string& fallback) {
    const auto* v = find(key);
    if (!v) return fallback;
    if (v->is_number()) return format_shortest(v->get<double>());  // "ior": 1.33 is fine
    if (!v->is_string()) fail(key, "expected a string, got " + std::string(v->type_name()) + " " + shown(*v));
    return v->get<std::string>();
}

std::string JsonObject::get_choice(const std::string& key, const std::string& fallback,
                                   const std::vector<std::string>& choices) {
    const std::string s = get_string(key, fallback);
    if (std::find(choices.begin(), choices.end(), s) == choices.end()) {
        std::string list;
        for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
        fail(key, "'" + s + "' is not one of " + list);
    }
    return s;
}

std::vector<double> JsonObject::get_numbers(const std::string& key, const std::vector<double>& fallback, size_t n) {
    const auto* v = find(key);
    if (!v) return fallback;
    if (!v->is_array() || v->size() != n)
        fail(key, "expected an array of " + std::to_string(n) + " numbers, got " + shown(*v));
    std::vector<double> out;
    for (const auto& x : *v) {
        if (!x.is_number()) fail(key, "expected an array of " + std::to_string(n) + " numbers, got " + shown(*v));
        if (!std::isfinite(x.get<double>())) fail(key, "numbers must be finite");
        out.push_back(x.get<double>());
    }
    return out;
}

std::vector<std::string> JsonObject::get_strings(const std::string& key, const std::vector<std::string>& fallback) {
    const auto* v = find(key);
    if (!v) return fallback;
    if (!v->is_array()) fail(key, "expected an array of strings, got " + shown(*v));
    std::vector<std::string> out;
    for (const auto& x : *v) {
        if (!x.is_string()) fail(key, "expected an array of strings, got " + shown(*v));
        out.push_back(x.get<std::string>());
    }
    return out;
}

JsonObject JsonObject::get_object(const std::string& key) {
    const auto* v = find(key);
    if (v && !v->is_object() && !v->is_null())
        fail(key, "expected an object {...}, got " + std::string(v->type_name()) + " " + shown(*v));
    return JsonObject(v ? *v : empty_object(), where(key), m_file);
}

std::optional<double> JsonObject::get_optional_number(const std::string& key, double lo, double hi) {
    const auto* v = find(key);
    if (!v || v->is_null()) return std::nullopt;
    m_known.insert(key);
    return get_number(key, 0, lo, hi);
}

void JsonObject::finish() const {
    for (auto it = m_value.begin(); it != m_value.end(); ++it) {
        if (m_known.count(it.key())) continue;
        const auto [best, best_d] = nearest_name(it.key(), {m_known.begin(), m_known.end()});
        std::string msg = "unknown key";
        if (!best.empty() && best_d <= std::max<size_t>(3, it.key().size() / 2))
            msg += " (did you mean '" + best + "'?)";
        else if (!m_known.empty()) {
            msg += "; valid keys:";
            for (const auto& k : m_known) msg += " " + k;
        }
        fail(it.key(), msg);
    }
}

int json_depth(const nlohmann::json& value) {
    // Iterative: the value may come from anywhere, and a recursive walk is what must not happen.
    int deepest = 0;
    std::vector<std::pair<const nlohmann::json*, int>> stack{{&value, 0}};
    while (!stack.empty()) {
        const auto [v, d] = stack.back();
        stack.pop_back();
        if (!v->is_structured()) continue;
        deepest = std::max(deepest, d + 1);
        for (const auto& child : *v) stack.emplace_back(&child, d + 1);
    }
    return deepest;
}

void apply_json_override(nlohmann::json& doc, const std::string& assignment) {
    const auto eq = assignment.find('=');
    if (eq == std::string::npos || eq == 0) throw Error("--set: '" + assignment + "': expected key.path=value");
    const std::string path = assignment.substr(0, eq), text = assignment.substr(eq + 1);
    if (assignment.size() > limits::kMaxJsonBytes)
        throw Error("--set: the assignment has " + std::to_string(assignment.size()) + " bytes; at most " +
                    std::to_string(limits::kMaxJsonBytes) + " are accepted");
    const std::string shown_assignment = assignment.size() > 80 ? assignment.substr(0, 77) + "..." : assignment;
    nlohmann::json value;
    try {
        value = parse_json_text(text, "--set");
    } catch (const Error& e) {
        // Not JSON: the text itself is the (string) value, unless it is JSON that breaks a limit.
        const std::string why = e.what();
        if (why.find("nested deeper") != std::string::npos || why.find("numbers must fit") != std::string::npos)
            throw Error("--set: '" + shown_assignment + "': " + why.substr(why.find("invalid JSON")));
        value = text;
    }
    nlohmann::json* node = &doc;
    size_t start = 0;
    int depth = 0;
    while (true) {
        const size_t dot = path.find('.', start);
        const std::string key = path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
        if (key.empty()) throw Error("--set: '" + assignment + "': empty key in '" + path + "'");
        if (!node->is_object())
            throw Error("--set: '" + assignment + "': '" + path.substr(0, start - 1) + "' is not an object");
        if (++depth + json_depth(value) > limits::kMaxJsonDepth)
            throw Error("--set: '" + shown_assignment + "': nested deeper than " +
                        std::to_string(limits::kMaxJsonDepth) + " levels");
        if (dot == std::string::npos) {
            (*node)[key] = value;
            return;
        }
        node = &(*node)[key];
        if (node->is_null()) *node = nlohmann::json::object();
        start = dot + 1;
    }
}

}  // namespace plateau
