#include "common/error.h"

#include <cstdio>
#include <cstdlib>

namespace plateau {

std::string one_line(const std::string& message) {
    std::string out;
    out.reserve(message.size());
    for (unsigned char c : message) {
        if (c == '\n')
            out += "\\n";
        else if (c == '\r')
            out += "\\r";
        else if (c == '\t')
            out += "\\t";
        else if (c < 0x20 || c == 0x7f) {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\x%02x", c);
            out += buf;
        } else
            out += static_cast<char>(c);
    }
    return out;
}

}  // namespace plateau

namespace plateau::detail {

void check_failed(const char* expr, const char* file, int line, const char* msg) {
    std::fprintf(stderr, "plateau: internal check failed: %s at %s:%d %s\n", expr, file, line, msg);
    std::abort();
}

}  // namespace plateau::detail
