// Fuzz target: a Surface Evolver OFF mesh and its bodies CSV, read and built into a cluster as
// `plateau cluster info FILE.off` does. The input is the OFF text, a line "%%bodies%%", then
// the CSV text (without that line, the whole input is the OFF file and the CSV is empty).
// The reader takes file names, so each input is written to two files in a private directory.
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>

#include "fuzz_target.h"
#include "geometry/mesh_io.h"

namespace {

// The directory lives until exit (never destroyed, so the exit handler can still use it).
const std::string& directory() {
    static const std::string* const dir = [] {
        char tmpl[] = "/tmp/plateau-fuzz-off-XXXXXX";
        const char* d = ::mkdtemp(tmpl);
        if (!d) std::abort();
        auto* s = new std::string(d);
        std::atexit([] {
            std::remove((*dir + "/m.off").c_str());
            std::remove((*dir + "/m.bodies.csv").c_str());
            ::rmdir(dir->c_str());
        });
        return s;
    }();
    return *dir;
}

void write(const std::string& path, const std::string& text) {
    std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text = plateau::fuzz::as_text(data, size);
    const std::string sep = "\n%%bodies%%\n";
    const size_t at = text.find(sep);
    const std::string off = directory() + "/m.off", bodies = directory() + "/m.bodies.csv";
    write(off, text.substr(0, at));
    write(bodies, at == std::string::npos ? std::string() : text.substr(at + sep.size()));
    plateau::fuzz::expect_only_plateau_errors([&] {
        plateau::geometry::Placement placement;
        const auto cluster = plateau::geometry::load_evolver_cluster(off, bodies, placement);
        (void)cluster->films().size();
    });
    return 0;
}
