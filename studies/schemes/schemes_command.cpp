// plateau schemes — lists every spectral sampling scheme with its parameters and a one-line
// description, from the scheme registry (spectral/scheme_registry.h; the reference is
// docs/schemes.md).
#include <cstdio>
#include <memory>
#include <string>

#include "cli/commands.h"
#include "spectral/designed.h"
#include "spectral/scheme_registry.h"

namespace plateau::cli {

namespace {
int run_schemes() {
    std::printf("Spectral sampling schemes (use with --schemes; a list is comma-separated):\n\n");
    std::printf("Spectral-path schemes (nodes + 3xN XYZ weights; films compose per node):\n");
    bool per_film_header = false;
    for (const auto& f : spectral::scheme_registry()) {
        if (f.family == spectral::Family::PerFilm && !per_film_header) {
            std::printf("\nPer-film integrated schemes (XYZ per film; films compose in RGB):\n");
            per_film_header = true;
        }
        std::printf("  %-24s %s\n", std::string(f.pattern).c_str(), std::string(f.description).c_str());
        if (!f.parameters.empty()) std::printf("  %-24s   parameters: %s\n", "", std::string(f.parameters).c_str());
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
    auto markdown = std::make_shared<bool>(false);
    sub->add_flag("--markdown", *markdown, "print the registry as the README's Markdown scheme table");
    sub->callback([&chosen, markdown] {
        chosen = [markdown] {
            if (!*markdown) return run_schemes();
            std::fputs(spectral::scheme_table_markdown().c_str(), stdout);
            return 0;
        };
    });
}

}  // namespace plateau::cli
