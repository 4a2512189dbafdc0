// Plateau — errors and invariant checks.
//
// Conventions (whole project):
//   * Bad input from a user (command-line values, scene files, meshes, data files) throws
//     plateau::Error with a message that names the option/file/field and the offending value.
//     Each program catches it once in main(), prints one line and exits with status 2.
//   * Programmer errors (broken invariants) use PLATEAU_CHECK, which is always on and aborts
//     with the file and line. PLATEAU_DCHECK is active only in debug builds.
#pragma once

#include <stdexcept>
#include <string>

namespace plateau {

/// A user-facing error: bad input, unreadable file, impossible request.
class Error : public std::runtime_error {
public:
    explicit Error(const std::string& message) : std::runtime_error(message) {}
};

/// Thrown for errors that belong to a file location ("file:line: message").
class FileError : public Error {
public:
    FileError(const std::string& path, long line, const std::string& message)
        : Error(line > 0 ? path + ":" + std::to_string(line) + ": " + message : path + ": " + message),
          m_path(path),
          m_line(line) {}
    const std::string& path() const { return m_path; }
    long line() const { return m_line; }

private:
    std::string m_path;
    long m_line;
};

/// A message made fit for one line of a terminal: control characters (a newline in a key, a
/// tab in a file name) become escapes such as "\n", and invalid or unprintable bytes "\xff".
std::string one_line(const std::string& message);

namespace detail {
[[noreturn]] void check_failed(const char* expr, const char* file, int line, const char* msg);
}  // namespace detail

}  // namespace plateau

#define PLATEAU_CHECK(expr)                                                          \
    do {                                                                             \
        if (!(expr)) ::plateau::detail::check_failed(#expr, __FILE__, __LINE__, ""); \
    } while (0)
#define PLATEAU_CHECK_MSG(expr, msg)                                                  \
    do {                                                                              \
        if (!(expr)) ::plateau::detail::check_failed(#expr, __FILE__, __LINE__, msg); \
    } while (0)
#ifdef NDEBUG
#define PLATEAU_DCHECK(expr) \
    do {                     \
    } while (0)
#else
#define PLATEAU_DCHECK(expr) PLATEAU_CHECK(expr)
#endif
