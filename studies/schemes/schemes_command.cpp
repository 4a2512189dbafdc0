// plateau schemes — lists every spectral sampling scheme with its parameters and a one-line
// description (the reference is docs/schemes.md).
#include <cstdio>

#include "cli/commands.h"
#include "spectral/designed.h"
#include "spectral/scheme.h"

namespace plateau::cli {

namespace {
int run_schemes() {
    std::printf("Spectral sampling schemes (use with --schemes; a list is comma-separated):\n\n");
    std::printf("Spectral-path schemes (nodes + 3xN XYZ weights; films compose per node):\n");
    bool per_film_header = false;
    for (const auto& d : spectral::describe_schemes()) {
        const bool per_film = d.description.starts_with("per film");
        if (per_film && !per_film_header) {
            std::printf("\nPer-film integrated schemes (XYZ per film; films compose in RGB):\n");
            per_film_header = true;
        }
        std::printf("  %-22s %s\n", d.spec.c_str(), d.description.c_str());
        if (!d.parameters.empty()) std::printf("  %-22s   parameters: %s\n", "", d.parameters.c_str());
    }
    std::printf("\nShipped designed node sets (designed:NAME; data/designed/NAME.json, compiled in):\n");
    for (const auto& name : spectral::shipped_designed_sets()) {
        const auto set = spectral::load_designed_set(name, "designed");
        std::printf("  %-10s %3zu nodes  films %g-%g nm at %g-%g deg, %s, CIE %s, n = %s: held-out max dE00 %.3g\n",
                    name.c_str(), set.nodes_nm.size(), set.thickness_min_nm, set.thickness_max_nm, set.angle_min_deg,
                    set.angle_max_deg, set.illuminant.c_str(), set.observer.c_str(), set.ior.c_str(),
                    set.held_out.max_R);
    }
    std::printf(
        "\nOptions of every scheme: --illuminant D65|A|E|blackbody:K, --observer 1931|1964,\n"
        "--ior 1.33|4/3|water|cauchy:A,B, --incoherent-above NM (default off), --seed S (heroN).\n");
    return 0;
}
}  // namespace

void register_schemes(CLI::App& root, Action& chosen) {
    auto* sub = root.add_subcommand("schemes", "list the spectral sampling schemes, their parameters and descriptions");
    sub->callback([&chosen] { chosen = [] { return run_schemes(); }; });
}

}  // namespace plateau::cli
