// plateau cluster evolve DATAFILE.fe [--commands "..."] [--dump OUT.dmp] [--evolver PATH]
//                                    [--timeout S] [--json]
// Runs Surface Evolver on the datafile (geometry/evolver_run.h), shows its iteration lines as
// progress on stderr, imports the dump and prints what `cluster info` prints, with Evolver's
// own area, volumes and pressures beside Plateau's.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <regex>

#include "cli/options.h"
#include "cluster/cluster_info.h"
#include "common/error.h"
#include "common/parse.h"
#include "geometry/evolver_run.h"
#include "io/atomic_file.h"

namespace plateau::cli {

namespace {

struct EvolveOptions {
    std::string datafile, commands, dump, evolver, timeout = "600";
    bool json = false, quiet = false;
};

/// Lines worth showing while Evolver works: iterations, refinements, warnings and errors.
bool progress_line(const std::string& l) {
    static const std::regex iteration(R"(^\s*\d+\.\s+area:)");
    return std::regex_search(l, iteration) || l.rfind("Vertices:", 0) == 0 || l.find("WARNING") != std::string::npos ||
           l.find("ERROR") != std::string::npos;
}

int run_evolve(const EvolveOptions& o) {
    if (!std::filesystem::is_regular_file(o.datafile))
        throw Error("cluster evolve: '" + o.datafile + "': no such datafile");
    if (!o.dump.empty()) check_output_path(o.dump, "--dump");
    geometry::EvolverRunOptions ro;
    ro.commands = o.commands;
    ro.evolver = o.evolver;
    ro.timeout_s = parse_double(o.timeout, "--timeout");
    if (!(ro.timeout_s > 0 && ro.timeout_s <= 1e6))
        throw Error("--timeout: '" + o.timeout + "': expected seconds in (0, 1e6]");
    if (!o.quiet)
        ro.on_line = [](const std::string& l) {
            if (progress_line(l)) std::fprintf(stderr, "evolver: %s\n", l.c_str());
        };
    if (!o.quiet)
        std::fprintf(stderr, "evolver: running %s on %s: %s\n", geometry::evolver_program(ro).c_str(),
                     o.datafile.c_str(), o.commands.empty() ? geometry::kDefaultEvolverCommands : o.commands.c_str());
    geometry::EvolvedSurface e = geometry::evolve_datafile(o.datafile, ro);
    EvolverRunSummary run{e.run.program, o.datafile, e.run.commands, o.dump, e.run.seconds};
    geometry::Placement placement;
    placement.fit = geometry::Placement::Fit::None;
    const auto cluster = geometry::build_evolver_cluster(
        std::move(e.surface), std::filesystem::path(o.datafile).filename().string(), placement);
    if (!o.dump.empty()) io::write_text_file(o.dump, e.run.dump_text);
    print_cluster_info(*cluster, o.json, &run);
    if (!o.dump.empty() && !o.json) std::printf("wrote %s (Evolver's dump)\n", o.dump.c_str());
    return 0;
}

}  // namespace

void register_cluster_evolve(CLI::App* cl, Action& chosen) {
    auto o = std::make_shared<EvolveOptions>();
    auto* e = cl->add_subcommand("evolve",
                                 "run Surface Evolver on a datafile, import the result and report it beside "
                                 "Evolver's own area, volumes and pressures");
    e->add_option("datafile", o->datafile, "Surface Evolver datafile (.fe)")->required();
    e->add_option(
        "--commands", o->commands,
        std::string("Evolver commands separated by ';' (default: ") + geometry::kDefaultEvolverCommands + ")");
    e->add_option("--dump", o->dump, "write Evolver's dump of the result here (.dmp; reload with cluster info)");
    e->add_option("--evolver", o->evolver,
                  "the Evolver program (default: $PLATEAU_EVOLVER, else evolver-nox-d on PATH)");
    e->add_option("--timeout", o->timeout, "seconds before Evolver is stopped and the run fails")
        ->capture_default_str();
    e->add_flag("--json", o->json, "print the report as JSON (keys as cluster info --json)");
    e->add_flag("--quiet", o->quiet, "do not show Evolver's progress on stderr");
    e->callback([&chosen, o] { chosen = [o] { return run_evolve(*o); }; });
}

}  // namespace plateau::cli
