// Fuzz target: a PLY (input starting with "ply") or Wavefront OBJ mesh, read and built into a
// cluster as `plateau cluster info FILE.ply|FILE.obj` does (geometry/mesh_io.h). The reader takes
// a file name, so each input is written to a file in a private directory.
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
        char tmpl[] = "/tmp/plateau-fuzz-mesh-XXXXXX";
        const char* d = ::mkdtemp(tmpl);
        if (!d) std::abort();
        auto* s = new std::string(d);
        std::atexit([] {
            std::remove((*dir + "/m.ply").c_str());
            std::remove((*dir + "/m.obj").c_str());
            ::rmdir(dir->c_str());
        });
        return s;
    }();
    return *dir;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text = plateau::fuzz::as_text(data, size);
    const std::string path = directory() + (text.rfind("ply", 0) == 0 ? "/m.ply" : "/m.obj");
    std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
    plateau::fuzz::expect_only_plateau_errors([&] {
        const plateau::geometry::Placement placement;
        const auto cluster = plateau::geometry::load_mesh_cluster(path, "", placement);
        (void)cluster->films().size();
    });
    return 0;
}
