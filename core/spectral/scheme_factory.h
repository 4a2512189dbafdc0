// Plateau — internal: the factory of every scheme family, one per row of the registry
// (spectral/scheme_registry.cpp), each defined in its family's file. A factory receives the spec
// already matched to its row (the name form and the presence of ':' arguments are checked) and
// parses and checks the parameters.
#pragma once

#include "spectral/scheme_registry.h"

namespace plateau::spectral {

// path_schemes.cpp
std::unique_ptr<Scheme> make_full_scheme(const SchemeName& name, const SchemeOptions& options);
std::unique_ptr<Scheme> make_uniform_scheme(const SchemeName& name, const SchemeOptions& options);
std::unique_ptr<Scheme> make_plain_scheme(const SchemeName& name, const SchemeOptions& options);
std::unique_ptr<Scheme> make_rgb1_scheme(const SchemeName& name, const SchemeOptions& options);
std::unique_ptr<Scheme> make_rgb2_scheme(const SchemeName& name, const SchemeOptions& options);
std::unique_ptr<Scheme> make_rgbk_scheme(const SchemeName& name, const SchemeOptions& options);
std::unique_ptr<Scheme> make_wavenumber_scheme(const SchemeName& name, const SchemeOptions& options);
std::unique_ptr<Scheme> make_gauss_scheme(const SchemeName& name, const SchemeOptions& options);
std::unique_ptr<Scheme> make_hero_scheme(const SchemeName& name, const SchemeOptions& options);
// designed.cpp
std::unique_ptr<Scheme> make_designed_family_scheme(const SchemeName& name, const SchemeOptions& options);
// per_film_schemes.cpp
std::unique_ptr<Scheme> make_incoherent_scheme(const SchemeName& name, const SchemeOptions& options);
std::unique_ptr<Scheme> make_fourier_scheme(const SchemeName& name, const SchemeOptions& options);
std::unique_ptr<Scheme> make_fourier_table_scheme(const SchemeName& name, const SchemeOptions& options);
std::unique_ptr<Scheme> make_lut_scheme(const SchemeName& name, const SchemeOptions& options);
// adaptive.cpp
std::unique_ptr<Scheme> make_adaptive_family_scheme(const SchemeName& name, const SchemeOptions& options);

}  // namespace plateau::spectral
