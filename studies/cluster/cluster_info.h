// Plateau command line — what `plateau cluster info` prints (text or JSON, keys in
// docs/cluster.md), shared with `plateau cluster evolve`.
#pragma once

#include <string>

#include "cli/command.h"
#include "geometry/cluster.h"

namespace plateau::cli {

/// How the cluster came from an Evolver run (cluster evolve), for the report.
struct EvolverRunSummary {
    std::string program, datafile, commands, dump;  ///< dump: the file written ("" = none)
    double seconds = 0;
};

/// Prints the report of `cluster info` on stdout: text, or one JSON object. With `run`, the
/// JSON's "evolver" object gets a "run" member and the text a line about the run.
void print_cluster_info(const geometry::Cluster& cluster, bool json, const EvolverRunSummary* run = nullptr);

/// Adds `plateau cluster evolve` to the `cluster` subcommand (studies/cluster/evolve_command.cpp).
void register_cluster_evolve(CLI::App* cluster, Action& chosen);

}  // namespace plateau::cli
