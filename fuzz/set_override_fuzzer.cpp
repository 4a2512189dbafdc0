// Fuzz target: `--set key.path=value` assignments (one per line of the input) applied to a
// preset, as `plateau render --preset hypercube --set ... --set ...` does.
#include <vector>

#include "fuzz_target.h"
#include "render/scene.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text = plateau::fuzz::as_text(data, size);
    std::vector<std::string> sets;
    for (size_t start = 0; start <= text.size() && sets.size() < 64;) {
        const size_t end = std::min(text.find('\n', start), text.size());
        sets.push_back(text.substr(start, end - start));
        start = end + 1;
    }
    plateau::fuzz::expect_only_plateau_errors([&] {
        const plateau::render::SceneSettings s = plateau::render::load_preset("hypercube", sets);
        (void)plateau::render::settings_hash(s, "");
    });
    return 0;
}
