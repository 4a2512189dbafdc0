// Fuzz target: a Surface Evolver datafile (.fe) or dump (.dmp), parsed and built into a cluster
// as `plateau cluster info FILE.fe` does (geometry/evolver_io.h). The parser reads text, so no
// file is written.
#include "fuzz_target.h"
#include "geometry/evolver_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text = plateau::fuzz::as_text(data, size);
    plateau::fuzz::expect_only_plateau_errors([&] {
        plateau::geometry::EvolverSurface surface = plateau::geometry::parse_evolver_file(text, "fuzz.fe");
        const plateau::geometry::Placement placement;
        const auto cluster = plateau::geometry::build_evolver_cluster(std::move(surface), "fuzz.fe", placement);
        (void)cluster->films().size();
    });
    return 0;
}
