// Plateau command line — the list of subcommands (one register_* per folder of studies/).
#pragma once

#include "cli/command.h"

namespace plateau::cli {

void register_film(CLI::App& root, Action& chosen);          // studies/film
void register_color(CLI::App& root, Action& chosen);         // studies/color
void register_chart(CLI::App& root, Action& chosen);         // studies/chart
void register_cluster(CLI::App& root, Action& chosen);       // studies/cluster
void register_thickness(CLI::App& root, Action& chosen);     // studies/thickness
void register_render(CLI::App& root, Action& chosen);        // studies/render
void register_schemes(CLI::App& root, Action& chosen);       // studies/schemes
void register_study(CLI::App& root, Action& chosen);         // studies/sampling (study sampling)
void register_stress(CLI::App& root, Action& chosen);        // studies/stress
void register_design(CLI::App& root, Action& chosen);        // studies/design
void register_study_images(CLI::App& root, Action& chosen);  // studies/images (study images)
void register_view(CLI::App& root, Action& chosen);          // studies/view
void register_figures(CLI::App& root, Action& chosen);       // studies/figures

/// The `study` parent subcommand: created on first call, returned as is afterwards, so every
/// study (sampling, images, ...) adds itself as a child of the same `plateau study`.
CLI::App* study_command(CLI::App& root);

}  // namespace plateau::cli
