// Surface Evolver datafiles and dumps: lexer (comments, splicing, macros, Evolver's signed-number
// rule), constant expressions, the element sections, and the conversion to triangles with
// regions. The conventions are those of Evolver's manual (datafile format, general syntax).
#include "geometry/evolver_io.h"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <optional>
#include <set>
#include <sstream>
#include <unordered_map>

#include "common/error.h"

namespace plateau::geometry {

namespace {

// ---- Lexer ------------------------------------------------------------------------------------

struct Tok {
    enum Kind : unsigned char { Num, Ident, Str, Op, Comma };
    Kind kind = Op;
    bool integer = false;  ///< an integer literal (no '.', no exponent)
    bool sign = false;     ///< a number carrying its own sign ("-3" after whitespace), or such a sign
                           ///< before a name ("-rad"): it starts an expression, never continues one
    double value = 0;
    std::string text;  ///< identifiers lower-cased, operators, string contents, numbers as written
    long line = 0;
    std::string raw;  ///< identifiers as written (macro names are case-sensitive)
};

Tok make_tok(Tok::Kind kind, std::string text, long line) {
    Tok t;
    t.kind = kind;
    t.text = std::move(text);
    t.line = line;
    return t;
}

/// A logical line: physical lines joined by trailing backslashes, comments removed (and kept).
struct Line {
    long line = 0;
    std::vector<Tok> toks;
    std::vector<std::string> comments;
};

std::string printable(std::string_view s, size_t max = 40) {
    std::string out;
    for (char c : s.substr(0, max)) out += (c >= 32 && c < 127) ? c : '?';
    if (s.size() > max) out += "...";
    return out;
}

std::string lower(std::string s) {
    for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

bool ident_start(char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; }
bool ident_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }
bool digit(char c) { return c >= '0' && c <= '9'; }

class Lexer {
public:
    Lexer(std::string_view text, const std::string& file) : m_s(text), m_file(file) {}

    std::vector<Line> run() {
        Line cur;
        cur.line = m_line;
        bool spaced = true;  // whitespace (or the line start) before the current position
        auto finish = [&] {
            if (!cur.toks.empty() || !cur.comments.empty()) m_out.push_back(std::move(cur));
            cur = Line();
            cur.line = m_line;
            spaced = true;
        };
        while (m_i < m_s.size()) {
            const char c = m_s[m_i];
            if (c == '\n' || c == '\r') {
                newline();
                finish();
                continue;
            }
            if (c == ' ' || c == '\t' || c == ':' || c == ';' || c == '\f' || c == '\v' || c == '\x1a') {
                ++m_i;
                spaced = true;
                continue;
            }
            if (c == '\\') {
                // Line splicing: a backslash that ends the physical line (blanks may follow).
                size_t j = m_i + 1;
                while (j < m_s.size() && (m_s[j] == ' ' || m_s[j] == '\t')) ++j;
                if (j >= m_s.size())
                    throw FileError(m_file, m_line,
                                    "the file ends after a line continued with a backslash: the file is truncated");
                if (m_s[j] == '\n' || m_s[j] == '\r') {
                    const long at = m_line;
                    m_i = j;
                    newline();
                    if (m_s.find_first_not_of(" \t\r\n", m_i) == std::string_view::npos)
                        throw FileError(m_file, at,
                                        "the file ends after a line continued with a backslash: the file is truncated");
                    spaced = true;
                    continue;
                }
                throw FileError(m_file, m_line, "unexpected '\\' (a backslash continues a line only at its end)");
            }
            if (c == '/' && peek(1) == '/') {
                const size_t end = m_s.find_first_of("\r\n", m_i);
                cur.comments.emplace_back(
                    m_s.substr(m_i + 2, (end == std::string_view::npos ? m_s.size() : end) - m_i - 2));
                m_i = end == std::string_view::npos ? m_s.size() : end;
                continue;
            }
            if (c == '/' && peek(1) == '*') {
                const long start = m_line;
                const size_t end = m_s.find("*/", m_i + 2);
                if (end == std::string_view::npos)
                    throw FileError(m_file, start, "unterminated comment: '/*' without a closing '*/'");
                for (size_t k = m_i; k < end; ++k)
                    if (m_s[k] == '\n' || (m_s[k] == '\r' && (k + 1 >= m_s.size() || m_s[k + 1] != '\n'))) ++m_line;
                cur.comments.emplace_back(m_s.substr(m_i + 2, end - m_i - 2));
                m_i = end + 2;
                spaced = true;
                continue;
            }
            if (c == '#' && cur.toks.empty()) {
                directive();
                continue;
            }
            const bool was_spaced = spaced;
            spaced = false;
            if (c == ',') {
                push(cur, make_tok(Tok::Comma, ",", m_line));
                ++m_i;
                spaced = true;
                continue;
            }
            if (digit(c) || (c == '.' && digit(peek(1)))) {
                cur.toks.push_back(number(false));
                continue;
            }
            if ((c == '-' || c == '+') && was_spaced && (digit(peek(1)) || (peek(1) == '.' && digit(peek(2))))) {
                // Evolver: a sign preceded by whitespace and followed by a number is part of it.
                cur.toks.push_back(number(true));
                continue;
            }
            if (ident_start(c)) {
                size_t j = m_i;
                while (j < m_s.size() && ident_char(m_s[j])) ++j;
                const std::string raw(m_s.substr(m_i, j - m_i));
                m_i = j;
                if (m_raw_identifiers) {
                    Tok t = make_tok(Tok::Ident, lower(raw), m_line);
                    t.raw = raw;
                    push(cur, std::move(t));
                } else {
                    expand(cur, raw, 0);
                }
                continue;
            }
            if (c == '"') {
                std::string s;
                size_t j = m_i + 1;
                for (; j < m_s.size() && m_s[j] != '"' && m_s[j] != '\n' && m_s[j] != '\r'; ++j) {
                    if (m_s[j] == '\\' && j + 1 < m_s.size()) ++j;
                    s += m_s[j];
                }
                if (j >= m_s.size() || m_s[j] != '"')
                    throw FileError(m_file, m_line, "unterminated string: '\"' without a closing '\"'");
                m_i = j + 1;
                push(cur, make_tok(Tok::Str, s, m_line));
                continue;
            }
            static const char* two[] = {"**", "==", "!=", "<=", ">=", "&&", "||", ":=", "+=", "-=", "*=", "/="};
            bool matched = false;
            for (const char* op : two)
                if (c == op[0] && peek(1) == op[1]) {
                    push(cur, make_tok(Tok::Op, std::string(op) == "**" ? "^" : op, m_line));
                    m_i += 2;
                    matched = true;
                    break;
                }
            if (matched) continue;
            if (std::strchr("+-*/^()[]{}=<>!?%&|.@'`~$", c) && c != '\0') {
                Tok t = make_tok(Tok::Op, std::string(1, c), m_line);
                // A sign after whitespace and directly before its operand ("0 -rad 0") starts a
                // new expression, as a signed number does; it is never a binary operator.
                const char n = peek(1);
                t.sign = (c == '-' || c == '+') && was_spaced && n != ' ' && n != '\t' && n != '\n' && n != '\r';
                push(cur, std::move(t));
                ++m_i;
                continue;
            }
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\x%02X", static_cast<unsigned char>(c));
            throw FileError(m_file, m_line,
                            std::string("unexpected character '") + (c >= 32 && c < 127 ? std::string(1, c) : buf) +
                                "': this is not an Evolver datafile or dump");
        }
        finish();
        return std::move(m_out);
    }

private:
    char peek(size_t k) const { return m_i + k < m_s.size() ? m_s[m_i + k] : '\0'; }
    void newline() {
        if (m_s[m_i] == '\r' && peek(1) == '\n') ++m_i;
        ++m_i;
        ++m_line;
    }
    static void push(Line& l, Tok t) { l.toks.push_back(std::move(t)); }

    Tok number(bool with_sign) {
        Tok t;
        t.kind = Tok::Num;
        t.line = m_line;
        t.sign = with_sign;
        const size_t start = m_i;
        bool negative = false;
        if (with_sign) {
            negative = m_s[m_i] == '-';
            ++m_i;
        }
        const size_t body = m_i;
        if (peek(0) == '0' && (peek(1) == 'x' || peek(1) == 'X')) {
            m_i += 2;
            const size_t h = m_i;
            while (m_i < m_s.size() && std::isxdigit(static_cast<unsigned char>(m_s[m_i]))) ++m_i;
            unsigned long long v = 0;
            auto [p, ec] = std::from_chars(m_s.data() + h, m_s.data() + m_i, v, 16);
            if (h == m_i || ec != std::errc())
                throw FileError(m_file, m_line,
                                "bad hexadecimal number '" + printable(m_s.substr(start, m_i - start)) + "'");
            t.value = negative ? -double(v) : double(v);
            t.integer = true;
            t.text = std::string(m_s.substr(start, m_i - start));
            return t;
        }
        size_t j = m_i;
        while (j < m_s.size() && digit(m_s[j])) ++j;
        // Binary integers: 1101b.
        if (j < m_s.size() && (m_s[j] == 'b' || m_s[j] == 'B') && (j + 1 >= m_s.size() || !ident_char(m_s[j + 1])) &&
            std::all_of(m_s.begin() + long(m_i), m_s.begin() + long(j),
                        [](char ch) { return ch == '0' || ch == '1'; })) {
            unsigned long long v = 0;
            std::from_chars(m_s.data() + m_i, m_s.data() + j, v, 2);
            m_i = j + 1;
            t.value = negative ? -double(v) : double(v);
            t.integer = true;
            t.text = std::string(m_s.substr(start, m_i - start));
            return t;
        }
        bool integer = true;
        if (j < m_s.size() && m_s[j] == '.') {
            integer = false;
            ++j;
            while (j < m_s.size() && digit(m_s[j])) ++j;
        }
        std::string digits(m_s.substr(body, j - body));
        if (j < m_s.size() && (m_s[j] == 'e' || m_s[j] == 'E' || m_s[j] == 'd' || m_s[j] == 'D')) {
            size_t k = j + 1;
            if (k < m_s.size() && (m_s[k] == '+' || m_s[k] == '-')) ++k;
            if (k < m_s.size() && digit(m_s[k])) {
                while (k < m_s.size() && digit(m_s[k])) ++k;
                std::string e(m_s.substr(j, k - j));
                e[0] = 'e';
                digits += e;
                integer = false;
                j = k;
            }
        }
        m_i = j;
        double v = 0;
        auto [p, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), v);
        if (ec == std::errc::result_out_of_range || !std::isfinite(v))
            throw FileError(m_file, m_line,
                            "number '" + printable(m_s.substr(start, m_i - start)) + "' is out of range");
        if (ec != std::errc() || p != digits.data() + digits.size())
            throw FileError(m_file, m_line, "bad number '" + printable(m_s.substr(start, m_i - start)) + "'");
        t.value = negative ? -v : v;
        t.integer = integer;
        t.text = std::string(m_s.substr(start, m_i - start));
        return t;
    }

    /// Pushes an identifier, replacing #define'd names (case-sensitive) by their tokens.
    void expand(Line& cur, const std::string& raw, int depth) {
        const auto it = m_macros.find(raw);
        if (it == m_macros.end()) {
            Tok t = make_tok(Tok::Ident, lower(raw), m_line);
            t.raw = raw;
            push(cur, std::move(t));
            return;
        }
        if (depth > 32) throw FileError(m_file, m_line, "macro '" + printable(raw) + "' expands into itself");
        for (const Tok& t : it->second) {
            if (t.kind == Tok::Ident) {
                expand(cur, t.raw, depth + 1);
                continue;
            }
            Tok u = t;
            u.line = m_line;
            push(cur, std::move(u));
        }
    }

    /// #define NAME text, #include (refused), anything else (refused).
    void directive() {
        size_t end = m_s.find_first_of("\r\n", m_i);
        if (end == std::string_view::npos) end = m_s.size();
        std::string text(m_s.substr(m_i + 1, end - m_i - 1));
        const long line = m_line;
        m_i = end;
        if (const size_t c = text.find("//"); c != std::string::npos) text.resize(c);
        size_t k = 0;
        while (k < text.size() && std::isspace(static_cast<unsigned char>(text[k]))) ++k;
        size_t w = k;
        while (w < text.size() && ident_char(text[w])) ++w;
        const std::string word = lower(text.substr(k, w - k));
        if (word == "include")
            throw FileError(m_file, line,
                            "#include is not supported: Plateau reads one file (paste the included file in, or let "
                            "Evolver read it: plateau cluster evolve)");
        if (word != "define")
            throw FileError(m_file, line,
                            "unknown directive '#" + printable(word) + "' (Evolver datafiles know #define)");
        size_t n = w;
        while (n < text.size() && std::isspace(static_cast<unsigned char>(text[n]))) ++n;
        size_t ne = n;
        while (ne < text.size() && ident_char(text[ne])) ++ne;
        if (ne == n || !ident_start(text[n])) throw FileError(m_file, line, "#define needs a name");
        const std::string name = text.substr(n, ne - n);
        // The body, lexed on its own (comments removed).
        std::string body = text.substr(ne);
        if (const size_t c = body.find("/*"); c != std::string::npos) {
            const size_t ce = body.find("*/", c);
            body.erase(c, ce == std::string::npos ? std::string::npos : ce + 2 - c);
        }
        // Identifiers stay unexpanded (raw) until the macro is used.
        Lexer sub(body, m_file);
        sub.m_line = line;
        sub.m_raw_identifiers = true;
        std::vector<Tok> toks;
        for (auto& l : sub.run())
            for (auto& t : l.toks) toks.push_back(std::move(t));
        m_macros[name] = std::move(toks);
    }

    std::string_view m_s;
    const std::string& m_file;
    size_t m_i = 0;
    long m_line = 1;
    std::vector<Line> m_out;
    std::map<std::string, std::vector<Tok>> m_macros;
    bool m_raw_identifiers = false;  ///< lexing a macro body: no expansion
};

// ---- Constant expressions ---------------------------------------------------------------------

/// Thrown when an expression uses something that is not plain arithmetic.
struct Unsupported {
    std::string what;
};

struct ExprEnv {
    const std::map<std::string, double>* params = nullptr;
    const std::vector<double>* p = nullptr;  ///< boundary parameters p1, p2, ...
    const Vec3* xyz = nullptr;               ///< the point of an integrand: x, y, z (or x1, x2, x3)
};

/// The coordinate an integrand's identifier names (x/x1 0, y/x2 1, z/x3 2), or −1.
int coordinate_index(const std::string& s) {
    if (s == "x" || s == "x1") return 0;
    if (s == "y" || s == "x2") return 1;
    if (s == "z" || s == "x3") return 2;
    return -1;
}

bool is_function(const std::string& s) {
    static const std::set<std::string> f = {"abs",   "sqr",   "sqrt", "sin",  "cos",   "tan",     "asin",   "acos",
                                            "atan",  "atan2", "log",  "exp",  "sinh",  "cosh",    "tanh",   "asinh",
                                            "acosh", "atanh", "pow",  "ceil", "floor", "minimum", "maximum"};
    return f.count(s) > 0;
}

/// Recursive descent over Evolver's arithmetic precedence: ^ (left) above unary − above
/// * / % above + −. Stops at the first token that cannot continue the expression.
class Expr {
public:
    Expr(const std::vector<Tok>& t, size_t pos, const ExprEnv& env) : m_t(t), m_pos(pos), m_env(env) {}
    size_t pos() const { return m_pos; }

    /// Can token i start an expression?
    static bool can_start(const std::vector<Tok>& t, size_t i, const ExprEnv& env) {
        if (i >= t.size()) return false;
        const Tok& k = t[i];
        if (k.kind == Tok::Num) return true;
        if (k.kind == Tok::Op) return k.text == "(" || k.text == "-" || k.text == "+";
        if (k.kind != Tok::Ident) return false;
        if (k.text == "pi") return true;
        if (env.xyz && coordinate_index(k.text) >= 0) return true;
        if (env.params && env.params->count(k.text)) return true;
        if (is_function(k.text) && i + 1 < t.size() && t[i + 1].kind == Tok::Op && t[i + 1].text == "(") return true;
        if (env.p && param_index(k.text) > 0) return true;
        return false;
    }

    double parse() {
        double v = additive();
        return v;
    }

private:
    static int param_index(const std::string& s) {
        if (s.size() < 2 || s[0] != 'p') return 0;
        for (size_t i = 1; i < s.size(); ++i)
            if (!digit(s[i])) return 0;
        return std::atoi(s.c_str() + 1);
    }
    const Tok* at() const { return m_pos < m_t.size() ? &m_t[m_pos] : nullptr; }
    bool op(const char* s) const {
        const Tok* k = at();
        return k && k->kind == Tok::Op && k->text == s;
    }
    [[noreturn]] void fail_here(const std::string& expected) const {
        const Tok* k = at();
        if (!k) throw Unsupported{"the expression ends early (" + expected + ")"};
        throw Unsupported{"'" + printable(k->text) + "' where " + expected};
    }
    double additive() {
        double v = multiplicative();
        while ((op("+") || op("-")) && !at()->sign) {
            const bool plus = op("+");
            ++m_pos;
            const double w = multiplicative();
            v = plus ? v + w : v - w;
        }
        return v;
    }
    double multiplicative() {
        double v = unary();
        for (;;) {
            if (op("*")) {
                ++m_pos;
                v *= unary();
            } else if (op("/")) {
                ++m_pos;
                v /= unary();
            } else if (op("%")) {
                ++m_pos;
                const double w = unary();
                v = v - std::floor(v / w) * w;
            } else {
                return v;
            }
        }
    }
    double unary() {
        if (op("-")) {
            ++m_pos;
            return -unary();
        }
        if (op("+")) {
            ++m_pos;
            return unary();
        }
        return power();
    }
    double power() {
        double v = primary();
        while (op("^")) {
            ++m_pos;
            double sign = 1;
            while (op("-") || op("+")) {
                if (op("-")) sign = -sign;
                ++m_pos;
            }
            v = std::pow(v, sign * primary());
        }
        return v;
    }
    double primary() {
        const Tok* k = at();
        if (!k) fail_here("a number was expected");
        if (k->kind == Tok::Num) {
            ++m_pos;
            return k->value;
        }
        if (op("(")) {
            ++m_pos;
            const double v = additive();
            if (!op(")")) fail_here("')' was expected");
            ++m_pos;
            return v;
        }
        if (k->kind == Tok::Ident) {
            const std::string& name = k->text;
            ++m_pos;
            if (name == "pi") return std::numbers::pi;
            if (m_env.xyz)
                if (const int c = coordinate_index(name); c >= 0) return (*m_env.xyz)[c];
            if (m_env.params) {
                const auto it = m_env.params->find(name);
                if (it != m_env.params->end()) return it->second;
            }
            if (m_env.p) {
                const int i = param_index(name);
                if (i > 0) {
                    if (i > static_cast<int>(m_env.p->size()))
                        throw Unsupported{"'" + name + "' (the boundary has " + std::to_string(m_env.p->size()) +
                                          " parameter" + (m_env.p->size() == 1 ? "" : "s") + ")"};
                    return (*m_env.p)[size_t(i - 1)];
                }
            }
            if (is_function(name) && op("(")) {
                ++m_pos;
                const double a = additive();
                double b = 0;
                const bool two = name == "atan2" || name == "pow" || name == "minimum" || name == "maximum";
                if (two) {
                    if (at() && at()->kind == Tok::Comma) ++m_pos;
                    b = additive();
                }
                if (!op(")"))
                    fail_here("')' was expected after the argument" + std::string(two ? "s" : "") + " of " + name);
                ++m_pos;
                return apply(name, a, b);
            }
            m_pos--;
            throw Unsupported{"'" + printable(name) + "', which is not a number, a PARAMETER, pi or a math function"};
        }
        fail_here("a number was expected");
    }
    static double apply(const std::string& f, double a, double b) {
        if (f == "abs") return std::abs(a);
        if (f == "sqr") return a * a;
        if (f == "sqrt") return std::sqrt(a);
        if (f == "sin") return std::sin(a);
        if (f == "cos") return std::cos(a);
        if (f == "tan") return std::tan(a);
        if (f == "asin") return std::asin(std::clamp(a, -1.0, 1.0));
        if (f == "acos") return std::acos(std::clamp(a, -1.0, 1.0));
        if (f == "atan") return std::atan(a);
        if (f == "atan2") return std::atan2(a, b);
        if (f == "log") return std::log(a);
        if (f == "exp") return std::exp(a);
        if (f == "sinh") return std::sinh(a);
        if (f == "cosh") return std::cosh(a);
        if (f == "tanh") return std::tanh(a);
        if (f == "asinh") return std::asinh(a);
        if (f == "acosh") return std::acosh(a);
        if (f == "atanh") return std::atanh(a);
        if (f == "pow") return std::pow(a, b);
        if (f == "ceil") return std::ceil(a);
        if (f == "floor") return std::floor(a);
        if (f == "minimum") return std::min(a, b);
        return std::max(a, b);  // maximum
    }

    const std::vector<Tok>& m_t;
    size_t m_pos;
    ExprEnv m_env;
};

// ---- Keywords ---------------------------------------------------------------------------------

/// Top-section keywords of Evolver 2.70 (datafile declarations, dump headers, toggles).
const std::set<std::string>& top_keywords() {
    static const std::set<std::string> k = {"parameter",
                                            "optimizing_parameter",
                                            "optimising_parameter",
                                            "constraint",
                                            "boundary",
                                            "quantity",
                                            "method_instance",
                                            "surface_dimension",
                                            "space_dimension",
                                            "define",
                                            "quadratic",
                                            "linear",
                                            "lagrange",
                                            "lagrange_order",
                                            "gravity_constant",
                                            "torus",
                                            "torus_filled",
                                            "periods",
                                            "view_matrix",
                                            "view_transforms",
                                            "view_transform_generators",
                                            "scale_limit",
                                            "function",
                                            "procedure",
                                            "gap_constant",
                                            "spring_constant",
                                            "symmetric_content",
                                            "keep_originals",
                                            "keep_macros",
                                            "squared_curvature",
                                            "square_curvature",
                                            "constraint_tolerance",
                                            "evolver_version",
                                            "version",
                                            "metric",
                                            "conformal_metric",
                                            "klein_metric",
                                            "simplex_representation",
                                            "symmetry_group",
                                            "length_method_name",
                                            "area_method_name",
                                            "volume_method_name",
                                            "hessian_special_normal_vector",
                                            "wulff",
                                            "diffusion",
                                            "phasefile",
                                            "pressure",
                                            "interp_bdry_param",
                                            "everything_quantities",
                                            "mobility",
                                            "mobility_tensor",
                                            "merit_factor",
                                            "squared_gaussian_curvature",
                                            "square_gaussian_curvature",
                                            "sqgauss",
                                            "zoom_vertex",
                                            "zoom_radius",
                                            "load_library",
                                            "suppress_warning",
                                            "unsuppress_warning",
                                            "vertices_predicted",
                                            "edges_predicted",
                                            "facets_predicted",
                                            "facetedges_predicted",
                                            "bodies_predicted",
                                            "quantities_predicted",
                                            "method_instances_predicted",
                                            "soapfilm",
                                            "string",
                                            "scale",
                                            "total_time",
                                            "integral_order",
                                            "integral_order_1d",
                                            "integral_order_2d",
                                            "slice_coeff",
                                            "clip_coeff",
                                            "hessian_slant_cutoff",
                                            "autochop_length",
                                            "curvature_power",
                                            "square_gauss_modulus",
                                            "ambient_pressure",
                                            "gravity",
                                            "hessian_epsilon",
                                            "target_tolerance",
                                            "last_eigenvalue",
                                            "last_hessian_scale",
                                            "thickness",
                                            "brightness",
                                            "background",
                                            "breakflag",
                                            "jiggle_temperature",
                                            "random_seed",
                                            "linear_metric_mix",
                                            "quadratic_metric_mix",
                                            "string_curve_tolerance",
                                            "dihedral_tolerance",
                                            "autopop_length",
                                            "gravity_constant_value",
                                            "zener_coeff",
                                            "high_boundary",
                                            "high_constraint"};
    static const std::set<std::string> toggles = {"approx_curv",
                                                  "approx_curvature",
                                                  "approximate_curvature",
                                                  "area_normalization",
                                                  "assume_oriented",
                                                  "augmented_hessian",
                                                  "autochop",
                                                  "autodisplay",
                                                  "autopop",
                                                  "autopop_quartic",
                                                  "autorecalc",
                                                  "backcull",
                                                  "bezier_basis",
                                                  "big_endian",
                                                  "blas_flag",
                                                  "boundary_curvature",
                                                  "break_after_warning",
                                                  "break_on_warning",
                                                  "bunch_kauffman",
                                                  "bunch_kaufman",
                                                  "calculate_in_3d",
                                                  "check_increase",
                                                  "circular_arc_draw",
                                                  "clip_view",
                                                  "clipped",
                                                  "clipped_cells",
                                                  "colorfile",
                                                  "colormap",
                                                  "conf_edge",
                                                  "conj_grad",
                                                  "connected",
                                                  "connected_cells",
                                                  "crossingflag",
                                                  "debug",
                                                  "detorus_sticky",
                                                  "deturck",
                                                  "dirichlet_mode",
                                                  "edge_pop_attribute",
                                                  "effective_area",
                                                  "ergb",
                                                  "estimate",
                                                  "facet_colors",
                                                  "fbrgb",
                                                  "force_deletion",
                                                  "force_edgeswap",
                                                  "frgb",
                                                  "full_bounding_box",
                                                  "function_quantity_sparse",
                                                  "gridflag",
                                                  "gv_binary",
                                                  "hessian_diff",
                                                  "hessian_double_normal",
                                                  "hessian_normal",
                                                  "hessian_normal_one",
                                                  "hessian_normal_perp",
                                                  "hessian_quiet",
                                                  "hessian_special_normal",
                                                  "homothety",
                                                  "immediate_autopop",
                                                  "interp_normals",
                                                  "itdebug",
                                                  "jiggle",
                                                  "k_altitude_mode",
                                                  "kraynikpopedge",
                                                  "kraynikpopvertex",
                                                  "kusner",
                                                  "labelflag",
                                                  "linear_metric",
                                                  "little_endian",
                                                  "memdebug",
                                                  "metis_factor",
                                                  "metric_conversion",
                                                  "metric_convert",
                                                  "no_dump",
                                                  "normal_curvature",
                                                  "normal_motion",
                                                  "old_area",
                                                  "pinning",
                                                  "pop_disjoin",
                                                  "pop_enjoin",
                                                  "pop_to_edge",
                                                  "pop_to_face",
                                                  "post_project",
                                                  "ps_cmykflag",
                                                  "ps_colorflag",
                                                  "ps_crossingflag",
                                                  "ps_gridflag",
                                                  "ps_labelflag",
                                                  "pscolorflag",
                                                  "quantities_only",
                                                  "quiet",
                                                  "quietgo",
                                                  "quietload",
                                                  "raw_cells",
                                                  "rgb_colors",
                                                  "ribiere",
                                                  "rotate_lights",
                                                  "runge_kutta",
                                                  "self_similar",
                                                  "septum_flag",
                                                  "shading",
                                                  "show_all_edges",
                                                  "show_all_quantities",
                                                  "show_bounding_box",
                                                  "show_inner",
                                                  "show_outer",
                                                  "slice_view",
                                                  "smooth_graph",
                                                  "sobolev_mode",
                                                  "sparse_constraints",
                                                  "squared_gradient",
                                                  "star_finagling",
                                                  "thicken",
                                                  "transforms",
                                                  "verbose",
                                                  "view_4d",
                                                  "view_transforms_use_unique_point",
                                                  "visibility_test",
                                                  "volgrads_every",
                                                  "ysmp",
                                                  "zener_drag"};
    static const std::set<std::string> all = [] {
        std::set<std::string> a = k;
        a.insert(toggles.begin(), toggles.end());
        return a;
    }();
    return all;
}

/// Words that may start a continuation line inside a multi-line declaration.
bool block_word(const std::string& block, const std::string& w) {
    static const std::set<std::string> level_set = {"formula",      "function",    "equation",    "energy", "content",
                                                    "convex",       "nonnegative", "nonpositive", "global", "nonwall",
                                                    "content_rank", "x",           "y",           "z",      "w"};
    static const std::set<std::string> quantity = {"method",
                                                   "global_method",
                                                   "scalar_integrand",
                                                   "vector_integrand",
                                                   "form_integrand",
                                                   "k_form_order",
                                                   "parameter_1",
                                                   "modulus",
                                                   "element_modulus",
                                                   "global",
                                                   "lagrange_multiplier",
                                                   "tolerance",
                                                   "energy",
                                                   "fixed",
                                                   "conserved",
                                                   "info_only",
                                                   "function",
                                                   "target",
                                                   "volconst",
                                                   "value"};
    auto indexed = [&](char c) {
        return w.size() >= 2 && w[0] == c && std::all_of(w.begin() + 1, w.end(), [](char ch) { return digit(ch); });
    };
    if (block == "constraint" || block == "boundary" || block == "hessian_special_normal_vector")
        return level_set.count(w) || indexed('x') || indexed('e') || indexed('c');
    if (block == "quantity" || block == "method_instance") return quantity.count(w) || indexed('q');
    if (block == "view_transforms" || block == "view_transform_generators")
        return w == "color" || w == "swap_colors" || indexed('x');
    if (block == "metric" || block == "mobility_tensor" || block == "mobility" || block == "conformal_metric")
        return w == "x" || w == "y" || w == "z" || w == "w" || indexed('x') || is_function(w) || w == "pi";
    return false;
}

// ---- The reader -------------------------------------------------------------------------------

/// A CONTENT integrand (c1, c2, c3): the vector field whose integral along an edge on the
/// constraint or boundary Evolver adds to the volumes of the bodies the edge bounds.
struct Content {
    std::array<std::vector<Tok>, 3> c;
    std::array<long, 3> line{0, 0, 0};  ///< where each is given
    bool given() const { return !c[0].empty() || !c[1].empty() || !c[2].empty(); }
};

struct Boundary {
    int nparams = 0;
    long line = 0;
    std::array<std::vector<Tok>, 3> x;  ///< formulas for x1, x2, x3
    std::array<long, 3> x_line{0, 0, 0};
    bool content = false;
    Content integrand;
};

struct Constraint {
    Content integrand;
};

struct Vertex {
    Vec3 p{0, 0, 0};
    long line = 0;
    bool constraint = false;
};
struct Edge {
    long tail = 0, head = 0;
    long line = 0;
    std::vector<std::string> constraints;  ///< the level-set constraints it is on
    std::string boundary;                  ///< the parametric boundary it is on ("" = none)
};
struct Face {
    std::vector<long> loop;  ///< signed edge ids (or vertex ids in the simplex model)
    long line = 0;
    bool zero_tension = false;
    long front = 0, back = 0;  ///< bodies (Evolver ids) that list the face with + and −
};
struct Body {
    std::vector<long> faces;
    long line = 0;
    EvolverBody stated;
};

class Reader {
public:
    Reader(std::string_view text, const std::string& file) : m_file(file), m_lines(Lexer(text, file).run()) {
        m_facts.path = file;
    }

    EvolverSurface run() {
        detect_dump();
        top_section();
        element_sections();
        return build();
    }

private:
    [[noreturn]] void fail(long line, const std::string& msg) const { throw FileError(m_file, line, msg); }

    ExprEnv env() const { return ExprEnv{&m_params, nullptr}; }

    /// Evaluates the expression at toks[i], advancing i; `what` names it in errors.
    double value(const Line& l, size_t& i, const std::string& what) const {
        try {
            Expr e(l.toks, i, env());
            const double v = e.parse();
            i = e.pos();
            if (!std::isfinite(v)) fail(l.line, what + " is not a finite number");
            return v;
        } catch (const Unsupported& u) {
            fail(l.line, what + ": cannot evaluate " + u.what);
        }
    }

    void detect_dump() {
        for (size_t k = 0; k < m_lines.size() && k < 3; ++k)
            for (const auto& c : m_lines[k].comments)
                if (c.find("Dump of structure") != std::string::npos) m_facts.dump = true;
    }

    /// Comments of a dump header: datafile name and total energy.
    void header_comment(const std::string& c) {
        auto after = [&](const char* key) -> std::optional<std::string> {
            const size_t k = c.find(key);
            if (k == std::string::npos) return std::nullopt;
            std::string s = c.substr(k + std::strlen(key));
            const size_t a = s.find_first_not_of(" \t");
            const size_t b = s.find_last_not_of(" \t");
            return a == std::string::npos ? std::string() : s.substr(a, b - a + 1);
        };
        if (auto s = after("datafilename:")) m_facts.datafile = *s;
        if (auto s = after("Total energy:")) {
            double v = 0;
            auto [p, ec] = std::from_chars(s->data(), s->data() + s->size(), v);
            if (ec == std::errc()) m_facts.energy = v;
        }
    }

    void refuse_model(const Line& l, const std::string& keyword, const std::string& what) const {
        fail(l.line, what + " (" + keyword + ") is not supported: Plateau reads soapfilm surfaces in ordinary 3D " +
                         "space (no torus, no symmetry group, no string model)");
    }

    void top_section() {
        std::string block;  // the multi-line declaration being continued
        int braces = 0;
        for (; m_li < m_lines.size(); ++m_li) {
            const Line& l = m_lines[m_li];
            if (m_facts.dump)
                for (const auto& c : l.comments) header_comment(c);
            if (l.toks.empty()) continue;
            const Tok& first = l.toks[0];
            if (braces > 0) {
                for (const auto& t : l.toks)
                    if (t.kind == Tok::Op) braces += t.text == "{" ? 1 : t.text == "}" ? -1 : 0;
                continue;
            }
            if (first.kind == Tok::Ident && is_section(first.text)) return;
            if (first.kind != Tok::Ident) {
                if (block.empty())
                    fail(l.line, "unexpected '" + printable(first.text) +
                                     "' at the start of a line in the top section (expected a keyword such as "
                                     "PARAMETER or vertices)");
                continue;  // a row of a matrix or a continued declaration
            }
            const std::string& w = first.text;
            if (block == "boundary" && boundary_line(l)) continue;
            if (block == "constraint" && w == "content") m_content_decl = true;
            if (block == "constraint" && constraint_line(l)) continue;
            if (!block.empty() && block_word(block, w)) continue;
            if (!block.empty() && (m_params.count(w) || w == "pi") &&
                (block == "metric" || block == "view_matrix" || block == "view_transforms" ||
                 block == "view_transform_generators" || block == "mobility_tensor"))
                continue;
            block.clear();
            if (!top_keywords().count(w)) {
                std::string hint;
                size_t best = 99;
                for (const auto& k : top_keywords()) {
                    const size_t d = edit_distance(w, k);
                    if (d < best) best = d, hint = k;
                }
                fail(l.line, "unknown keyword '" + printable(w) + "' in the top section" +
                                 (best <= 2 ? " (did you mean '" + hint + "'?)" : ""));
            }
            keyword(l, w, block);
            for (const auto& t : l.toks)
                if (t.kind == Tok::Op) braces += t.text == "{" ? 1 : t.text == "}" ? -1 : 0;
            if (braces < 0) braces = 0;
        }
    }

    static bool is_section(const std::string& w) {
        return w == "vertices" || w == "edges" || w == "faces" || w == "facets" || w == "bodies" || w == "read";
    }

    static size_t edit_distance(const std::string& a, const std::string& b) {
        std::vector<size_t> d(b.size() + 1);
        for (size_t j = 0; j <= b.size(); ++j) d[j] = j;
        for (size_t i = 1; i <= a.size(); ++i) {
            size_t prev = d[0];
            d[0] = i;
            for (size_t j = 1; j <= b.size(); ++j) {
                const size_t cur = d[j];
                d[j] = std::min({d[j] + 1, d[j - 1] + 1, prev + (a[i - 1] == b[j - 1] ? 0 : 1)});
                prev = cur;
            }
        }
        return d[b.size()];
    }

    long int_at(const Line& l, size_t i, const std::string& what) const {
        if (i >= l.toks.size() || l.toks[i].kind != Tok::Num || !l.toks[i].integer)
            fail(l.line, what + ": expected an integer" +
                             (i < l.toks.size() ? ", found '" + printable(l.toks[i].text) + "'" : ""));
        return to_long(l, l.toks[i], what);
    }

    // An integer token as a long. Element numbers stop far below 1e15 (element_id); a larger
    // integer names nothing, and one beyond the range of long would not even convert.
    long to_long(const Line& l, const Tok& t, const std::string& what) const {
        if (std::fabs(t.value) > 1e15) fail(l.line, what + ": number " + printable(t.text) + " is too large");
        return static_cast<long>(t.value);
    }

    void keyword(const Line& l, const std::string& w, std::string& block) {
        if (w == "torus" || w == "torus_filled") refuse_model(l, upper(w), "the torus model");
        if (w == "periods") refuse_model(l, "PERIODS", "the torus model");
        if (w == "symmetry_group") refuse_model(l, "SYMMETRY_GROUP", "a symmetry group");
        if (w == "string") refuse_model(l, "STRING", "the string model");
        if (w == "surface_dimension") {
            size_t i = 1;
            const double d = value(l, i, "SURFACE_DIMENSION");
            if (d != 2)
                refuse_model(l, "SURFACE_DIMENSION " + format(d),
                             d == 1 ? "the string model" : "a surface of dimension other than 2");
            return;
        }
        if (w == "space_dimension") {
            size_t i = 1;
            const double d = value(l, i, "SPACE_DIMENSION");
            if (d != 3) refuse_model(l, "SPACE_DIMENSION " + format(d), "a space of dimension other than 3");
            return;
        }
        if (w == "simplex_representation") {
            m_simplex = true;
            return;
        }
        if (w == "quadratic") {
            m_model = Model::Quadratic;
            m_facts.model = "quadratic";
            return;
        }
        if (w == "lagrange") {
            m_model = Model::Lagrange;
            m_facts.model = "lagrange";
            return;
        }
        if (w == "lagrange_order") {
            m_model = Model::Lagrange;
            size_t i = 1;
            const long n = int_at(l, i, "LAGRANGE_ORDER");
            m_facts.model = "lagrange " + std::to_string(n);
            return;
        }
        if (w == "linear") {
            m_model = Model::Linear;
            m_facts.model = "linear";
            return;
        }
        if (w == "parameter" || w == "optimizing_parameter" || w == "optimising_parameter") {
            if (l.toks.size() < 2 || l.toks[1].kind != Tok::Ident) fail(l.line, "PARAMETER needs a name");
            const std::string name = l.toks[1].text;
            if (name.size() < 2)
                fail(l.line, "PARAMETER '" + name +
                                 "': Evolver names have at least two characters (one letter is a "
                                 "command)");
            size_t i = 2;
            if (i < l.toks.size() && l.toks[i].kind == Tok::Op && l.toks[i].text == "[") return;  // an array
            if (i < l.toks.size() && l.toks[i].kind == Tok::Op && l.toks[i].text == "=") ++i;
            if (i < l.toks.size() && l.toks[i].kind == Tok::Str) return;  // a string variable
            double v = 0;
            if (i < l.toks.size()) v = value(l, i, "PARAMETER " + name);
            m_params[name] = v;
            m_facts.parameters.emplace_back(name, v);
            return;
        }
        if (w == "scale") {
            size_t i = 1;
            if (i < l.toks.size() && Expr::can_start(l.toks, i, env())) m_facts.scale = value(l, i, "SCALE");
            return;
        }
        if (w == "boundary") {
            Boundary b;
            b.line = l.line;
            if (l.toks.size() < 4) fail(l.line, "BOUNDARY: expected 'BOUNDARY n PARAMETERS k'");
            const std::string name = key_of(l.toks[1], l);
            if (l.toks[2].text != "parameters" && l.toks[2].text != "parameter")
                fail(l.line, "BOUNDARY " + name + ": expected PARAMETERS after the boundary number, found '" +
                                 printable(l.toks[2].text) + "'");
            b.nparams = static_cast<int>(int_at(l, 3, "BOUNDARY " + name + " PARAMETERS"));
            if (b.nparams < 1 || b.nparams > 9) fail(l.line, "BOUNDARY " + name + ": PARAMETERS must be 1..9");
            if (m_boundaries.count(name))
                fail(l.line, "BOUNDARY " + name + " is declared twice (first at line " +
                                 std::to_string(m_boundaries[name].line) + ")");
            m_boundaries[name] = std::move(b);
            m_current_boundary = name;
            // Formulas may follow on the same line.
            Line rest;
            rest.line = l.line;
            for (size_t i = 4; i < l.toks.size(); ++i)
                if (l.toks[i].text != "convex") rest.toks.push_back(l.toks[i]);
            if (!rest.toks.empty()) boundary_line(rest);
            block = "boundary";
            return;
        }
        if (w == "constraint") {
            // Level-set constraints: vertices on them keep their coordinates; content integrals
            // add to Evolver's volumes.
            for (const auto& t : l.toks)
                if (t.kind == Tok::Ident && t.text == "content") m_content_decl = true;
            if (l.toks.size() < 2) fail(l.line, "CONSTRAINT needs a number or a name");
            m_current_constraint = key_of(l.toks[1], l);
            m_constraints[m_current_constraint];
            block = "constraint";
            return;
        }
        if (w == "symmetric_content") {
            m_symmetric_content = true;
            return;
        }
        if (w == "integral_order_1d" || w == "integration_order_1d") {
            size_t i = 1;
            while (i < l.toks.size() && l.toks[i].kind == Tok::Op && l.toks[i].text == "=") ++i;
            const double d = value(l, i, upper(w));
            if (!(d >= 0 && d <= 99)) fail(l.line, upper(w) + " must be in [0, 99], not " + format(d));
            m_order_1d = static_cast<int>(d);
            return;
        }
        if (w == "wulff") {
            note_once(
                "the file declares a WULFF crystalline integrand: Evolver's area is then the crystalline "
                "energy; Plateau's is the geometric area");
            return;
        }
        if (w == "metric" || w == "conformal_metric" || w == "klein_metric") {
            note_once("the file declares a " + upper(w) +
                      ": Plateau measures lengths, areas and volumes in the Euclidean metric of the coordinates");
            block = w == "klein_metric" ? "" : "metric";
            return;
        }
        if (w == "quantity" || w == "method_instance" || w == "view_matrix" || w == "view_transforms" ||
            w == "view_transform_generators" || w == "mobility" || w == "mobility_tensor" ||
            w == "hessian_special_normal_vector" || w == "define") {
            block = w;
            return;
        }
        // Everything else carries nothing Plateau needs.
    }

    /// Inside a BOUNDARY declaration: X1/X2/X3 formulas (one per line, or several on one line),
    /// ENERGY and CONTENT integrands. Returns false when the line is not part of the boundary.
    bool boundary_line(const Line& l) {
        Boundary& b = m_boundaries[m_current_boundary];
        size_t i = 0;
        bool any = false;
        while (i < l.toks.size()) {
            const Tok& t = l.toks[i];
            if (t.kind != Tok::Ident) return any;
            const std::string& w = t.text;
            int axis = -1;
            if (w == "x1" || w == "x") axis = 0;
            if (w == "x2" || w == "y") axis = 1;
            if (w == "x3" || w == "z") axis = 2;
            if (axis >= 0) {
                size_t j = i + 1;
                // The formula runs to the next Xk label (or the end of the line).
                while (j < l.toks.size() &&
                       !(l.toks[j].kind == Tok::Ident &&
                         (l.toks[j].text == "x1" || l.toks[j].text == "x2" || l.toks[j].text == "x3") &&
                         j + 1 < l.toks.size()))
                    ++j;
                b.x[size_t(axis)].assign(l.toks.begin() + long(i + 1), l.toks.begin() + long(j));
                b.x_line[size_t(axis)] = l.line;
                i = j;
                any = true;
                continue;
            }
            if (w == "content") {
                b.content = true;
                content_formulas(l, i + 1, b.integrand);
                return true;
            }
            if (content_formulas(l, i, b.integrand)) return true;
            if (block_word("boundary", w)) return true;  // energy integrands: not needed
            return any;
        }
        return true;
    }

    /// Inside a CONSTRAINT declaration: the CONTENT line and its c1/c2/c3 formulas. Returns
    /// false for the constraint's other lines (formula, energy, e1 ...).
    bool constraint_line(const Line& l) {
        Content& c = m_constraints[m_current_constraint].integrand;
        if (l.toks[0].text == "content") {
            content_formulas(l, 1, c);
            return true;
        }
        return content_formulas(l, 0, c);
    }

    /// The c1/c2/c3 formulas on line l from token i, each running to the next c-label or the end
    /// of the line. True when the line starts with one.
    static bool content_formulas(const Line& l, size_t i, Content& out) {
        const auto label = [&](size_t k) -> int {
            const Tok& t = l.toks[k];
            return t.kind == Tok::Ident && t.text.size() == 2 && t.text[0] == 'c' && t.text[1] >= '1' &&
                           t.text[1] <= '3'
                       ? t.text[1] - '1'
                       : -1;
        };
        bool any = false;
        while (i < l.toks.size()) {
            const int k = label(i);
            if (k < 0) return any;
            size_t j = i + 1;
            while (j < l.toks.size() && !(label(j) >= 0 && j + 1 < l.toks.size())) ++j;
            out.c[size_t(k)].assign(l.toks.begin() + long(i + 1), l.toks.begin() + long(j));
            out.line[size_t(k)] = l.line;
            any = true;
            i = j;
        }
        return any;
    }

    static std::string upper(std::string s) {
        for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
        return s;
    }
    static std::string format(double v) {
        char buf[40];
        std::snprintf(buf, sizeof buf, "%.15g", v);
        return buf;
    }
    /// The name a declaration or an element gives a boundary or constraint: an identifier, or a
    /// whole number (as text).
    std::string key_of(const Tok& t, const Line& l) const {
        if (t.kind == Tok::Ident) return t.text;
        if (t.kind != Tok::Num || !t.integer)
            fail(l.line, "expected a number or a name, found '" + printable(t.text) + "'");
        return std::to_string(to_long(l, t, "name"));
    }
    void note_once(const std::string& n) {
        if (std::find(m_facts.notes.begin(), m_facts.notes.end(), n) == m_facts.notes.end()) m_facts.notes.push_back(n);
    }

    // ---- Element sections ----

    void element_sections() {
        enum class Sec { None, Vertices, Edges, Faces, Bodies } sec = Sec::None;
        long section_line = 0;
        size_t in_section = 0;
        auto close = [&](Sec s, bool at_end) {
            if (in_section || s == Sec::None || s == Sec::Bodies || (s == Sec::Edges && m_simplex)) return;
            const char* n = s == Sec::Vertices ? "vertices" : s == Sec::Edges ? "edges" : "faces";
            fail(section_line,
                 std::string("the ") + n + " section is empty" + (at_end ? ": the file ends there (truncated?)" : ""));
        };
        for (; m_li < m_lines.size(); ++m_li) {
            const Line& l = m_lines[m_li];
            if (l.toks.empty()) continue;
            const Tok& first = l.toks[0];
            if (first.kind == Tok::Ident) {
                const std::string& w = first.text;
                if (w == "read") {
                    close(sec, false);
                    m_read_section = true;
                    break;
                }
                Sec next = w == "vertices"                   ? Sec::Vertices
                           : w == "edges"                    ? Sec::Edges
                           : (w == "faces" || w == "facets") ? Sec::Faces
                           : w == "bodies"                   ? Sec::Bodies
                                                             : Sec::None;
                if (next == Sec::None) {
                    if (sec == Sec::None)
                        fail(l.line, "unexpected '" + printable(w) + "': expected the vertices section");
                    fail(l.line, "unexpected '" + printable(w) +
                                     "' in an element section: expected an element number, the next section (edges, "
                                     "faces, bodies) or read");
                }
                if (next <= sec)
                    fail(l.line, "section '" + w + "' out of order (Evolver's order: vertices, edges, faces, bodies)");
                close(sec, false);
                sec = next;
                section_line = l.line;
                in_section = 0;
                if (l.toks.size() > 1)
                    fail(l.line, "unexpected '" + printable(l.toks[1].text) + "' after the keyword " + w);
                continue;
            }
            if (sec == Sec::None)
                fail(l.line, "unexpected '" + printable(first.text) + "': expected the vertices section");
            ++in_section;
            switch (sec) {
                case Sec::Vertices:
                    vertex_line(l);
                    break;
                case Sec::Edges:
                    edge_line(l);
                    break;
                case Sec::Faces:
                    face_line(l);
                    break;
                case Sec::Bodies:
                    body_line(l);
                    break;
                case Sec::None:
                    break;
            }
        }
        if (m_li >= m_lines.size()) close(sec, true);
        if (m_vertices.empty())
            fail(m_lines.empty() ? 0 : m_lines.back().line,
                 m_lines.empty() ? "empty file: not an Evolver datafile or dump" : "no vertices section");
        if (m_faces.empty())
            fail(m_lines.back().line, std::string("no faces: the file ends after its ") +
                                          (m_edges.empty() ? "vertices" : "edges") +
                                          " (Plateau needs the faces section; a truncated file?)");
    }

    long element_id(const Line& l, const char* what) const {
        const Tok& t = l.toks[0];
        if (t.kind != Tok::Num || !t.integer || t.value < 1)
            fail(l.line,
                 std::string("expected a ") + what + " number (a positive integer), found '" + printable(t.text) + "'");
        if (t.value > 1e15) fail(l.line, std::string(what) + " number " + printable(t.text) + " is too large");
        return static_cast<long>(t.value);
    }

    template <class Map>
    void check_new(const Map& m, long id, const Line& l, const char* what) const {
        const auto it = m.find(id);
        if (it != m.end())
            fail(l.line, std::string(what) + " " + std::to_string(id) + " is defined twice (first at line " +
                             std::to_string(it->second.line) + ")");
    }

    /// The coordinates of a dump's `/* ( x y z ) */` comment, if the line has one.
    static std::optional<Vec3> comment_coordinates(const Line& l) {
        for (const auto& c : l.comments) {
            const size_t a = c.find('('), b = c.find(')');
            if (a == std::string::npos || b == std::string::npos || b < a) continue;
            std::istringstream in(c.substr(a + 1, b - a - 1));
            Vec3 p;
            if (in >> p.x >> p.y >> p.z) {
                std::string rest;
                if (!(in >> rest)) return p;
            }
        }
        return std::nullopt;
    }

    void vertex_line(const Line& l) {
        const long id = element_id(l, "vertex");
        check_new(m_vertices, id, l, "vertex");
        const std::string what = "vertex " + std::to_string(id);
        std::vector<double> v;
        size_t i = 1;
        while (i < l.toks.size()) {
            if (l.toks[i].kind == Tok::Comma) {
                ++i;
                continue;
            }
            if (!Expr::can_start(l.toks, i, env())) break;
            v.push_back(value(l, i, what + " coordinate " + std::to_string(v.size() + 1)));
        }
        Vertex vx;
        vx.line = l.line;
        std::string boundary;
        for (size_t k = i; k < l.toks.size(); ++k) {
            const Tok& t = l.toks[k];
            if (t.kind != Tok::Ident) continue;
            if ((t.text == "boundary") && k + 1 < l.toks.size()) boundary = key_of(l.toks[k + 1], l);
            if (t.text == "constraint" || t.text == "constraints") vx.constraint = true;
        }
        if (!boundary.empty()) {
            const auto it = m_boundaries.find(boundary);
            if (it == m_boundaries.end())
                fail(l.line, what + " is on boundary " + boundary + ", which is not declared");
            const Boundary& b = it->second;
            if (static_cast<int>(v.size()) != b.nparams)
                fail(l.line, what + " is on boundary " + boundary + " of " + std::to_string(b.nparams) + " parameter" +
                                 (b.nparams == 1 ? "" : "s") + " but gives " + std::to_string(v.size()) + " value" +
                                 (v.size() == 1 ? "" : "s"));
            if (auto p = comment_coordinates(l)) {
                vx.p = *p;
            } else {
                for (int a = 0; a < 3; ++a) {
                    const auto& f = b.x[size_t(a)];
                    const std::string label = "X" + std::to_string(a + 1);
                    if (f.empty())
                        fail(b.line, "BOUNDARY " + boundary + " has no formula " + label + " (needed by " + what +
                                         " at line " + std::to_string(l.line) + ")");
                    ExprEnv e{&m_params, &v};
                    try {
                        Expr ex(f, 0, e);
                        const double c = ex.parse();
                        if (ex.pos() != f.size())
                            throw Unsupported{"'" + printable(f[ex.pos()].text) + "' after the end of the formula"};
                        if (!std::isfinite(c)) throw Unsupported{"a non-finite value"};
                        vx.p[a] = c;
                    } catch (const Unsupported& u) {
                        fail(l.line,
                             what + " is on boundary " + boundary + ", whose formula " + label + " (line " +
                                 std::to_string(b.x_line[size_t(a)]) + ") Plateau cannot evaluate: " + u.what +
                                 ". Plateau evaluates plain arithmetic (numbers, + - * / ^, math functions, pi, "
                                 "PARAMETERs, p1..); let Evolver place the vertices: plateau cluster evolve " +
                                 std::filesystem::path(m_file).filename().string());
                    }
                }
            }
            if (b.content) m_boundary_content = true;
        } else {
            if (v.size() != 3) {
                std::string after = i < l.toks.size() ? " before '" + printable(l.toks[i].text) + "'" : "";
                fail(l.line,
                     what + ": expected 3 coordinates, found " + std::to_string(v.size()) + after +
                         (i < l.toks.size() && l.toks[i].kind == Tok::Ident && !is_vertex_attribute(l.toks[i].text)
                              ? " (not a number, PARAMETER or vertex attribute)"
                              : ""));
            }
            vx.p = {v[0], v[1], v[2]};
        }
        if (vx.constraint) ++m_constraint_vertices;
        m_vertices.emplace(id, vx);
        m_vertex_order.push_back(id);
    }

    static bool is_vertex_attribute(const std::string& w) {
        return w == "fixed" || w == "boundary" || w == "constraint" || w == "constraints" || w == "bare" ||
               w == "axial_point" || w == "original" || w == "triple_point" || w == "tetra_point";
    }

    void edge_line(const Line& l) {
        const long id = element_id(l, "edge");
        check_new(m_edges, id, l, "edge");
        const std::string what = "edge " + std::to_string(id);
        std::vector<long> vs;
        size_t i = 1;
        for (; i < l.toks.size(); ++i) {
            const Tok& t = l.toks[i];
            if (t.kind == Tok::Comma) continue;
            if (t.kind != Tok::Num) break;
            if (!t.integer || t.value < 1) fail(l.line, what + ": '" + printable(t.text) + "' is not a vertex number");
            vs.push_back(to_long(l, t, what));
        }
        if (vs.size() < 2)
            fail(l.line, what + ": expected its two vertices, found " + std::to_string(vs.size()) +
                             (i < l.toks.size() ? " before '" + printable(l.toks[i].text) + "'" : ""));
        const size_t allowed = m_model == Model::Linear ? 2 : m_model == Model::Quadratic ? 3 : 64;
        if (vs.size() > allowed)
            fail(l.line,
                 what + " lists " + std::to_string(vs.size()) + " vertices; a " +
                     (m_model == Model::Linear ? "LINEAR edge has 2" : "QUADRATIC edge has 2 or 3 (a midpoint)"));
        for (long v : vs)
            if (!m_vertices.count(v)) fail(l.line, what + ": vertex " + std::to_string(v) + " is not defined");
        Edge e;
        e.tail = vs[0];
        e.head = m_model == Model::Lagrange ? vs.back() : vs[1];
        e.line = l.line;
        // What the content integrals need: the constraints and the boundary it is on.
        for (size_t k = i; k < l.toks.size(); ++k) {
            const Tok& t = l.toks[k];
            if (t.kind != Tok::Ident) continue;
            if (t.text == "boundary" && k + 1 < l.toks.size()) e.boundary = key_of(l.toks[k + 1], l);
            if (t.text != "constraint" && t.text != "constraints") continue;
            size_t j = k + 1;
            for (; j < l.toks.size(); ++j) {
                const Tok& c = l.toks[j];
                if (c.kind == Tok::Comma) continue;
                if (c.kind == Tok::Num && c.integer)
                    e.constraints.push_back(std::to_string(to_long(l, c, what)));
                else if (c.kind == Tok::Ident && m_constraints.count(c.text))
                    e.constraints.push_back(c.text);
                else
                    break;
            }
            k = j - 1;
        }
        m_edges.emplace(id, e);
    }

    void face_line(const Line& l) {
        const long id = element_id(l, "face");
        check_new(m_faces, id, l, "face");
        const std::string what = "face " + std::to_string(id);
        Face f;
        f.line = l.line;
        size_t i = 1;
        for (; i < l.toks.size(); ++i) {
            const Tok& t = l.toks[i];
            if (t.kind == Tok::Comma) continue;
            if (t.kind != Tok::Num) break;
            if (!t.integer || t.value == 0)
                fail(l.line,
                     what + ": '" + printable(t.text) + "' is not a" + (m_simplex ? " vertex" : "n edge") + " number");
            f.loop.push_back(to_long(l, t, what));
        }
        for (size_t k = i; k + 1 < l.toks.size(); ++k)
            if (l.toks[k].kind == Tok::Ident && (l.toks[k].text == "tension" || l.toks[k].text == "density") &&
                l.toks[k + 1].kind == Tok::Num && l.toks[k + 1].value == 0)
                f.zero_tension = true;
        if (f.loop.size() < 3)
            fail(l.line, what + " has " + std::to_string(f.loop.size()) + (m_simplex ? " vertices" : " edges") +
                             ": a face needs at least 3" +
                             (i < l.toks.size() ? " (then '" + printable(l.toks[i].text) + "')" : ""));
        if (m_simplex) {
            for (long v : f.loop)
                if (v < 0 || !m_vertices.count(v))
                    fail(l.line, what + ": vertex " + std::to_string(v) + " is not defined");
        } else {
            for (long e : f.loop)
                if (!m_edges.count(std::labs(e)))
                    fail(l.line, what + ": edge " + std::to_string(std::labs(e)) + " is not defined");
            // The loop must close: the head of each edge is the tail of the next.
            for (size_t k = 0; k < f.loop.size(); ++k) {
                const long a = f.loop[k], b = f.loop[(k + 1) % f.loop.size()];
                const long end = end_of(a), start = start_of(b);
                if (end != start)
                    fail(l.line, what + ": the edge loop does not close: edge " + std::to_string(a) +
                                     " ends at vertex " + std::to_string(end) + " but the next edge " +
                                     std::to_string(b) + " starts at vertex " + std::to_string(start));
            }
        }
        m_faces.emplace(id, std::move(f));
        m_face_order.push_back(id);
    }

    long start_of(long e) const {
        const Edge& x = m_edges.at(std::labs(e));
        return e > 0 ? x.tail : x.head;
    }
    long end_of(long e) const {
        const Edge& x = m_edges.at(std::labs(e));
        return e > 0 ? x.head : x.tail;
    }

    void body_line(const Line& l) {
        const long id = element_id(l, "body");
        check_new(m_bodies, id, l, "body");
        const std::string what = "body " + std::to_string(id);
        Body b;
        b.line = l.line;
        b.stated.id = id;
        b.stated.line = l.line;
        size_t i = 1;
        for (; i < l.toks.size(); ++i) {
            const Tok& t = l.toks[i];
            if (t.kind == Tok::Comma) continue;
            if (t.kind != Tok::Num) break;
            if (!t.integer || t.value == 0) fail(l.line, what + ": '" + printable(t.text) + "' is not a face number");
            b.faces.push_back(to_long(l, t, what));
        }
        if (b.faces.empty())
            fail(l.line,
                 what + " lists no faces" + (i < l.toks.size() ? " (found '" + printable(l.toks[i].text) + "')" : ""));
        while (i < l.toks.size()) {
            const Tok& t = l.toks[i++];
            if (t.kind != Tok::Ident) continue;
            double* slot = t.text == "volume"                ? &b.stated.target_volume
                           : t.text == "actual_volume"       ? &b.stated.volume
                           : t.text == "volconst"            ? &b.stated.volconst
                           : t.text == "pressure"            ? &b.stated.pressure
                           : t.text == "lagrange_multiplier" ? &b.stated.pressure
                                                             : nullptr;
            if (!slot) continue;
            if (t.text == "pressure") b.stated.pressure_prescribed = true;
            while (i < l.toks.size() && l.toks[i].kind == Tok::Op && l.toks[i].text == "=") ++i;
            if (!Expr::can_start(l.toks, i, env()))
                fail(l.line, what + ": " + upper(t.text) + " needs a value" +
                                 (i < l.toks.size() ? ", found '" + printable(l.toks[i].text) + "'" : ""));
            *slot = value(l, i, what + " " + upper(t.text));
        }
        for (const auto& c : l.comments)
            if (const size_t k = c.find("actual:"); k != std::string::npos) {
                std::istringstream in(c.substr(k + 7));
                double v = 0;
                if (in >> v) b.stated.volume = v;
            }
        for (long f : b.faces) {
            const auto it = m_faces.find(std::labs(f));
            if (it == m_faces.end()) fail(l.line, what + ": face " + std::to_string(std::labs(f)) + " is not defined");
            Face& face = it->second;
            long& side = f > 0 ? face.front : face.back;
            if (side != 0)
                fail(l.line, what + ": face " + std::to_string(std::labs(f)) + " is already listed with " +
                                 (f > 0 ? "+" : "-") + " in body " + std::to_string(side) +
                                 " (one body on each side of a face)");
            if ((f > 0 ? face.back : face.front) == id)
                fail(l.line, what + " lists face " + std::to_string(std::labs(f)) +
                                 " with both signs (a face separates two different bodies)");
            side = id;
        }
        m_bodies.emplace(id, std::move(b));
    }

    // ---- Conversion ----

    EvolverSurface build() {
        EvolverSurface s;
        s.facts = std::move(m_facts);
        EvolverFacts& facts = s.facts;
        facts.file_vertices = m_vertices.size();
        facts.file_edges = m_edges.size();
        facts.file_faces = m_faces.size();
        // Regions: bodies in the order of their numbers.
        std::map<long, int> region_of;
        for (auto& [id, b] : m_bodies) {
            const int r = static_cast<int>(region_of.size()) + 1;
            region_of[id] = r;
            b.stated.region = r;
            facts.bodies.push_back(b.stated);
        }
        // The vertices the faces use, in the file's order (Evolver's ids are not needed after
        // this); the centres of split faces follow them.
        std::unordered_map<long, int> index;
        {
            std::unordered_map<long, char> used;
            for (const auto& [fid, f] : m_faces)
                for (long e : f.loop) {
                    if (m_simplex) {
                        used[e] = 1;
                    } else {
                        used[start_of(e)] = 1;
                        used[end_of(e)] = 1;
                    }
                }
            for (long v : m_vertex_order)
                if (used.count(v)) {
                    index.emplace(v, static_cast<int>(s.positions.size()));
                    s.positions.push_back(m_vertices.at(v).p);
                }
        }
        auto vertex_index = [&](long v) { return index.at(v); };
        size_t split = 0, zero_tension = 0;
        // Each face's part of the volume of a body it bounds with +: Evolver's facet integral
        // over its triangles.
        std::map<long, double> facet_content;
        for (long fid : m_face_order) {
            const Face& f = m_faces.at(fid);
            std::vector<long> loop;
            if (m_simplex) {
                loop = f.loop;
            } else {
                for (long e : f.loop) loop.push_back(start_of(e));
            }
            const std::array<int, 2> fb{f.front ? region_of.at(f.front) : 0, f.back ? region_of.at(f.back) : 0};
            if (fb[0] == 0 && fb[1] == 0) ++facts.open_faces;
            if (f.zero_tension) ++zero_tension;
            auto add = [&](int a, int b, int c) {
                s.triangles.push_back({a, b, c});
                s.front_back.push_back(fb);
                s.lines.push_back(f.line);
                s.face_ids.push_back(fid);
                facet_content[fid] +=
                    facet_integral(s.positions[size_t(a)], s.positions[size_t(b)], s.positions[size_t(c)]);
            };
            if (loop.size() == 3) {
                const int a = vertex_index(loop[0]), b = vertex_index(loop[1]), c = vertex_index(loop[2]);
                add(a, b, c);
                continue;
            }
            // Evolver's split of a longer face: a centre vertex at the mean of the face's
            // vertices, one triangle (tail, head, centre) per edge.
            Vec3 centre{0, 0, 0};
            for (long v : loop) centre += m_vertices.at(v).p;
            centre /= static_cast<double>(loop.size());
            const int c = static_cast<int>(s.positions.size());
            s.positions.push_back(centre);
            ++split;
            for (size_t k = 0; k < loop.size(); ++k) {
                const int a = vertex_index(loop[k]), b = vertex_index(loop[(k + 1) % loop.size()]);
                add(a, b, c);
            }
        }
        facts.added_centres = split;
        body_volumes(facts, facet_content);
        if (m_model != Model::Linear)
            facts.notes.push_back(upper(facts.model) +
                                  " model: the films are the flat triangles between the corner vertices (Evolver's "
                                  "curved elements are not kept, so areas and volumes differ slightly from Evolver's)");
        if (split)
            facts.notes.push_back(std::to_string(split) +
                                  " faces of more than three edges were split at the mean of their vertices, as "
                                  "Evolver splits them when it loads a datafile");
        if (m_constraint_vertices && !facts.dump)
            facts.notes.push_back(std::to_string(m_constraint_vertices) +
                                  " vertices are on level-set constraints: their coordinates are used as given "
                                  "(Evolver projects them onto the constraints when it loads the datafile)");
        if ((m_boundary_content || m_content_decl) && !m_bodies.empty())
            facts.notes.push_back(
                "the file declares CONTENT integrals: Plateau_volume adds them as Evolver does (along the "
                "straight edges on the constraints and boundaries, by Evolver's quadrature); the faces alone "
                "enclose a different volume");
        if (std::any_of(facts.bodies.begin(), facts.bodies.end(), [](const EvolverBody& b) { return b.volconst != 0; }))
            facts.notes.push_back(
                "bodies with a VOLCONST: Plateau_volume includes it, as Evolver's volume does (it stands for what "
                "the faces do not enclose)");
        if (zero_tension)
            facts.notes.push_back(std::to_string(zero_tension) +
                                  " faces have tension 0 (Evolver uses them to close volumes; Plateau renders them)");
        if (m_read_section && !facts.dump)
            facts.notes.push_back(
                "the READ section (commands) was not run: plateau cluster evolve runs the datafile "
                "through Evolver");
        return s;
    }

    /// Evolver's facet part of a body's volume over one flat triangle: ∫ z dx dy, or under
    /// SYMMETRIC_CONTENT ∫ (x dy dz + y dz dx + z dx dy) / 3 (Evolver's manual, "Body volume").
    /// z is linear over the triangle, so the first is the mean z times the signed area projected
    /// on the xy plane; the second is the signed volume of the tetrahedron (0, a, b, c).
    double facet_integral(const Vec3& a, const Vec3& b, const Vec3& c) const {
        if (m_symmetric_content) return a.dot(b.cross(c)) / 6.0;
        const double area_xy = 0.5 * ((b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x));
        return (a.z + b.z + c.z) / 3.0 * area_xy;
    }

    /// ∫ c · dl along the straight edge from a to b, by Gauss-Legendre quadrature exact for
    /// polynomials of degree INTEGRAL_ORDER_1D (default 3: two points), as Evolver evaluates
    /// it: its figures are reproduced, including where the integrand is not such a polynomial
    /// (Evolver's tankex.fe: 0.2917 per wall edge, against 0.3094 for the exact line integral).
    using Rule = std::vector<std::pair<double, double>>;  ///< Gauss-Legendre (node, weight) on [-1, 1]
    double edge_integral(const Content& content, const Vec3& a, const Vec3& b, const Rule& rule) const {
        const Vec3 d = b - a;
        double sum = 0;
        for (const auto& [t, w] : rule) {
            const Vec3 p = a + d * (0.5 * (1.0 + t));
            const ExprEnv e{&m_params, nullptr, &p};
            double dot = 0;
            for (int k = 0; k < 3; ++k) {
                const auto& f = content.c[size_t(k)];
                if (f.empty()) continue;
                try {
                    Expr ex(f, 0, e);
                    const double v = ex.parse();
                    if (ex.pos() != f.size())
                        throw Unsupported{"'" + printable(f[ex.pos()].text) + "' after the end of the formula"};
                    dot += v * d[k];
                } catch (const Unsupported& u) {
                    throw Unsupported{"c" + std::to_string(k + 1) + " (line " +
                                      std::to_string(content.line[size_t(k)]) + "): " + u.what};
                }
            }
            sum += 0.5 * w * dot;
        }
        if (!std::isfinite(sum)) throw Unsupported{"a non-finite value"};
        return sum;
    }

    /// The n-point Gauss-Legendre rule on [-1, 1]: (node, weight) pairs (nodes by Newton's
    /// method on the Legendre polynomial from the Chebyshev guesses; Abramowitz & Stegun 25.4.29).
    static Rule gauss_legendre(int n) {
        // Pn(x) and Pn'(x), by the three-term recurrence.
        const auto legendre = [n](double x) {
            double pm = 1, pn = x;
            for (int k = 2; k <= n; ++k) {
                const double next = ((2 * k - 1) * x * pn - (k - 1) * pm) / k;
                pm = pn, pn = next;
            }
            return std::pair{pn, n * (x * pn - pm) / (x * x - 1)};
        };
        Rule r;
        for (int i = 0; i < n; ++i) {
            double x = std::cos(std::numbers::pi * (i + 0.75) / (n + 0.5));
            for (int it = 0; it < 100; ++it) {
                const auto [p, dp] = legendre(x);
                const double dx = p / dp;
                x -= dx;
                if (std::abs(dx) <= 1e-15) break;
            }
            const double dp = legendre(x).second;
            r.emplace_back(x, 2 / ((1 - x * x) * dp * dp));
        }
        return r;
    }

    /// The content integrals of edge `id` as they enter a body bounded by a face that the edge
    /// runs along positively and that bounds the body positively (Evolver's manual, "Level set
    /// constraints": then the integral along the edge's direction is added). Evolver 2.70 adds a
    /// BOUNDARY's content with the opposite sign (measured: its column.fe, and the same with an
    /// edge reversed); it integrates over FIXED edges too (measured: tankex.fe with a wall edge
    /// FIXED keeps its volume).
    double edge_content(long id, const Rule& rule) const {
        const Edge& e = m_edges.at(id);
        const Vec3 &a = m_vertices.at(e.tail).p, &b = m_vertices.at(e.head).p;
        double sum = 0;
        for (const auto& name : e.constraints)
            if (const auto it = m_constraints.find(name); it != m_constraints.end() && it->second.integrand.given())
                sum += edge_integral(it->second.integrand, a, b, rule);
        if (!e.boundary.empty())
            if (const auto it = m_boundaries.find(e.boundary); it != m_boundaries.end() && it->second.integrand.given())
                sum -= edge_integral(it->second.integrand, a, b, rule);
        return sum;
    }

    /// Every body's volume as Evolver defines it ("Body volume" in its manual): the facet
    /// integral over its faces, the content integrals along their edges (added to the body when
    /// the edge runs positively along a face that bounds it positively) and VOLCONST.
    void body_volumes(EvolverFacts& facts, const std::map<long, double>& facet_content) const {
        const auto has_content = [](const auto& declared) {
            return std::any_of(declared.begin(), declared.end(),
                               [](const auto& named) { return named.second.integrand.given(); });
        };
        // The edges matter only when a constraint or boundary has a CONTENT integrand.
        const bool edges = !m_simplex && (has_content(m_constraints) || has_content(m_boundaries));
        const Rule rule = edges ? gauss_legendre(m_order_1d / 2 + 1) : Rule{};
        std::map<long, double> edge_cache;
        std::string problem;
        for (auto& stated : facts.bodies) {
            const Body& body = m_bodies.at(stated.id);
            double v = stated.volconst;
            bool ok = true;
            for (long signed_face : body.faces) {
                const long fid = std::labs(signed_face);
                const double sign = signed_face > 0 ? 1.0 : -1.0;
                const auto fc = facet_content.find(fid);
                if (fc != facet_content.end()) v += sign * fc->second;
                if (!edges) continue;
                for (long signed_edge : m_faces.at(fid).loop) {
                    const long eid = std::labs(signed_edge);
                    auto it = edge_cache.find(eid);
                    if (it == edge_cache.end()) {
                        double c = 0;
                        try {
                            c = edge_content(eid, rule);
                        } catch (const Unsupported& u) {
                            if (problem.empty())
                                problem = "the CONTENT integrand on edge " + std::to_string(eid) + " (line " +
                                          std::to_string(m_edges.at(eid).line) + ") cannot be evaluated: " + u.what;
                            c = std::numeric_limits<double>::quiet_NaN();
                        }
                        it = edge_cache.emplace(eid, c).first;
                    }
                    v += sign * (signed_edge > 0 ? 1.0 : -1.0) * it->second;
                    ok = ok && std::isfinite(it->second);
                }
            }
            stated.rule_volume = ok ? v : std::numeric_limits<double>::quiet_NaN();
        }
        if (!problem.empty()) facts.notes.push_back(problem + "; Plateau_volume is left out for the bodies it bounds");
    }

    enum class Model { Linear, Quadratic, Lagrange };

    const std::string& m_file;
    std::vector<Line> m_lines;
    size_t m_li = 0;
    EvolverFacts m_facts;
    std::map<std::string, double> m_params;
    std::map<std::string, Boundary> m_boundaries;
    std::string m_current_boundary;
    Model m_model = Model::Linear;
    bool m_simplex = false, m_read_section = false, m_boundary_content = false, m_content_decl = false;
    bool m_symmetric_content = false;
    int m_order_1d = 3;  ///< INTEGRAL_ORDER_1D: the polynomial degree edge integrals are exact for
    std::map<std::string, Constraint> m_constraints;
    std::string m_current_constraint;
    size_t m_constraint_vertices = 0;
    std::map<long, Vertex> m_vertices;
    std::vector<long> m_vertex_order;
    std::map<long, Edge> m_edges;
    std::map<long, Face> m_faces;
    std::vector<long> m_face_order;
    std::map<long, Body> m_bodies;
};

}  // namespace

bool is_evolver_file_name(const std::string& path) {
    const std::string ext = lower(std::filesystem::path(path).extension().string());
    return ext == ".fe" || ext == ".dmp";
}

EvolverSurface parse_evolver_file(std::string_view text, const std::string& filename) {
    return Reader(text, filename).run();
}

EvolverSurface read_evolver_file(const std::string& path) {
    std::error_code ec;
    const auto status = std::filesystem::status(path, ec);
    if (ec || !std::filesystem::exists(status)) throw FileError(path, 0, "cannot open Evolver file: no such file");
    if (!std::filesystem::is_regular_file(status))
        throw FileError(path, 0, "cannot open Evolver file: not a regular file");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw FileError(path, 0, std::string("cannot open Evolver file: ") + std::strerror(errno));
    std::ostringstream ss;
    ss << in.rdbuf();
    if (in.bad()) throw FileError(path, 0, "cannot read Evolver file");
    return parse_evolver_file(ss.str(), path);
}

std::unique_ptr<MeshCluster> build_evolver_cluster(EvolverSurface s, const std::string& name,
                                                   const Placement& placement, MeshBuildOptions o) {
    o.allow_many_films_per_edge = true;
    const std::string source = s.facts.path;
    auto facts = std::make_shared<EvolverFacts>(std::move(s.facts));
    auto cl = MeshCluster::build(name, std::move(s.positions), std::move(s.triangles), std::move(s.front_back),
                                 placement, source, std::move(s.lines), o);
    cl->attach_evolver_facts(std::move(facts));
    return cl;
}

std::unique_ptr<MeshCluster> load_evolver_file_cluster(const std::string& path, const Placement& placement,
                                                       MeshBuildOptions options) {
    return build_evolver_cluster(read_evolver_file(path), std::filesystem::path(path).filename().string(), placement,
                                 options);
}

}  // namespace plateau::geometry
