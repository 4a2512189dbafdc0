// Plateau geometry — running Surface Evolver on a datafile: `evolver -x -f COMMANDS DATAFILE`
// with the user's commands, then a dump and Evolver's own figures (total area and energy, body
// volumes, targets and pressures, printed with 17 digits), then `q`. The dump is read with
// geometry/evolver_io.h. Used by `plateau cluster evolve` and by scenes whose cluster is a
// datafile with "evolve" commands.
#pragma once

#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "geometry/evolver_io.h"

namespace plateau::geometry {

/// The relaxation `cluster evolve` runs when no commands are given: iterate, refine twice with
/// equiangulation and vertex averaging between the steps, then iterate to convergence.
extern const char* const kDefaultEvolverCommands;

struct EvolverRunOptions {
    /// The Evolver program: a path or a name looked up on PATH. Empty: $PLATEAU_EVOLVER if set,
    /// else "evolver-nox-d" (Debian's evolver-nox package).
    std::string evolver;
    /// Evolver commands, separated by ';' or newlines, as typed at Evolver's prompt. Empty:
    /// kDefaultEvolverCommands.
    std::string commands;
    /// Seconds before Evolver is stopped (its process group killed) and the run fails.
    double timeout_s = 600;
    /// Called with every line Evolver prints (stdout and stderr, in order), for progress.
    std::function<void(const std::string&)> on_line;
};

/// What Evolver printed about the surface at the end of the run (NaN where not printed).
struct EvolverReported {
    double total_area = std::numeric_limits<double>::quiet_NaN();
    double total_energy = std::numeric_limits<double>::quiet_NaN();
    double scale = std::numeric_limits<double>::quiet_NaN();
    long vertices = -1, edges = -1, facets = -1, bodies = -1;
    struct Body {
        long id = 0;
        double volume = 0, target = 0, pressure = 0;
    };
    std::vector<Body> body;
};

struct EvolverRunResult {
    std::string program;    ///< the Evolver program that ran
    std::string commands;   ///< the user's commands that ran
    std::string dump_text;  ///< the dump Evolver wrote
    EvolverReported reported;
    std::vector<std::string> last_lines;  ///< Evolver's last lines of output
    double seconds = 0;                   ///< wall time of the run
};

/// The program run_evolver would run for `options`.
std::string evolver_program(const EvolverRunOptions& options);

/// Runs Evolver on `datafile` (in the datafile's directory, stdin from /dev/null). Throws
/// plateau::Error with one line naming the datafile and quoting Evolver's last lines when
/// Evolver cannot be started, exits with an error (a datafile or command error: -x makes it
/// exit), is killed, times out, or writes no dump. Never leaves files behind.
EvolverRunResult run_evolver(const std::string& datafile, const EvolverRunOptions& options);

/// run_evolver, the dump parsed (named "<datafile>: evolved dump"), and Evolver's reported
/// figures put into the facts (total_area, energy, scale, body volumes and pressures).
/// Results are cached per (program, datafile path, size and modification time, commands) for
/// the life of the process, so that animation frames and repeated builds run Evolver once.
struct EvolvedSurface {
    EvolverSurface surface;
    EvolverRunResult run;
};
EvolvedSurface evolve_datafile(const std::string& datafile, const EvolverRunOptions& options);

/// evolve_datafile + MeshCluster::build; the cluster's name is the datafile's name.
std::unique_ptr<MeshCluster> load_evolved_cluster(const std::string& datafile, const EvolverRunOptions& options,
                                                  const Placement& placement, const MeshBuildOptions& build = {});

}  // namespace plateau::geometry
