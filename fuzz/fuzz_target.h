// Plateau fuzzing — what every fuzz target shares.
//
// A target feeds arbitrary bytes to one reader. The reader may reject them only with
// plateau::Error (the one-line, exit-2 error of the program); any other exception, a crash, a
// sanitizer report, a hang or a leak is a finding. fuzz/README.md says how to run them.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "common/error.h"

namespace plateau::fuzz {

/// Runs `f`, accepting plateau::Error and nothing else: any other exception escapes, and
/// libFuzzer reports it as a crash.
template <class F>
void expect_only_plateau_errors(F&& f) {
    try {
        f();
    } catch (const plateau::Error&) {
    }
}

inline std::string as_text(const std::uint8_t* data, std::size_t size) {
    return std::string(reinterpret_cast<const char*>(data), size);
}

}  // namespace plateau::fuzz
