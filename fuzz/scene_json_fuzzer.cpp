// Fuzz target: a scene file (JSON text) through the strict scene parser, as `plateau render
// FILE` reads it, and the settings hash a sequence stores.
#include "fuzz_target.h"
#include "render/scene.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text = plateau::fuzz::as_text(data, size);
    plateau::fuzz::expect_only_plateau_errors([&] {
        const plateau::render::SceneSettings s = plateau::render::parse_scene(text, "fuzz.json", "", {});
        (void)plateau::render::settings_hash(s, "");
    });
    return 0;
}
