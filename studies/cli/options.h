// Plateau command line — parsing of the option values shared by several subcommands.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "spectral/scheme.h"

namespace CLI {
class App;
}

namespace plateau::cli {

/// An angle of incidence in degrees, in [0, 90].
double parse_angle_deg(const std::string& text, const std::string& what);
/// A list of angles in degrees, each in [0, 90].
std::vector<double> parse_angles_deg(const std::string& text, const std::string& what);
/// A film thickness in nm, in [0, 1e6].
double parse_thickness_nm(const std::string& text, const std::string& what);
/// A thickness range START:STOP:STEP in nm, inside [0, 1e6], of at most `max_values` values
/// (counted before any is made).
std::vector<double> parse_thickness_range(const std::string& text, const std::string& what,
                                          size_t max_values = size_t(1e8));
/// A vacuum wavelength in nm, in [200, 2500] (the validity domain of the index models).
double parse_wavelength_nm(const std::string& text, const std::string& what);

/// The options every scheme takes: --illuminant, --observer, --ior, --incoherent-above.
struct SchemeOptionText {
    std::string illuminant = "D65", observer = "1931", ior = "1.33", incoherent_above;
};
void add_scheme_options(CLI::App* sub, SchemeOptionText& text);
spectral::SchemeOptions parse_scheme_options(const SchemeOptionText& text);

/// An image size "WIDTHxHEIGHT" in pixels with min ≤ (width, height) ≤ max; errors name `what`
/// and the whole text ("--size: '10x10': must be between 320x240 and 8192x8192").
std::pair<int, int> parse_size(const std::string& text, const std::string& what, std::pair<int, int> min,
                               std::pair<int, int> max);

/// The extensions an output option's file name may have (--csv: .csv, --exr: .exr, ...; empty
/// for an option that is not in the table).
std::vector<std::string> output_extensions(const std::string& what);
/// Throws if an output file cannot be created (missing directory, a directory given, a name too
/// long) or its extension is not what the option `what` writes (output_extensions).
void check_output_path(const std::string& path, const std::string& what);

}  // namespace plateau::cli
