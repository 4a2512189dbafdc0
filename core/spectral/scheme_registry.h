// Plateau — the scheme registry: one row per scheme family {name pattern, parameters,
// description, factory}. It is the only list of schemes: make_scheme() parses a spec against it,
// `plateau schemes` prints it, the parameterised scheme tests build every row's examples, and a
// test checks the README's scheme table against it (docs/schemes.md, "Adding a scheme").
//
// Names are parsed exactly. A spec is HEAD or HEAD:ARGS; HEAD must be a row's stem ("full",
// "fourier-table") or, for an N-family, its stem followed by decimal digits only ("gauss8",
// "hero4"). No row's names can be read as another's, which the registry checks when it is first
// used, so a new family never swallows or is swallowed by an existing one.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "spectral/scheme.h"

namespace plateau::spectral {

/// A spec as a factory receives it, already matched to its row.
struct SchemeName {
    std::string_view spec;    ///< the whole spec, for messages ("hero4:64")
    std::string_view digits;  ///< N of an N-family as written ("4"); empty otherwise
    std::string_view args;    ///< the text after the first ':' ("64"); empty when there is none
    bool has_args = false;    ///< a ':' was given
    std::string_view what;    ///< the option or key being parsed ("--schemes", "render.scheme")

    /// "WHAT: 'SPEC': why" as a plateau::Error.
    [[noreturn]] void fail(const std::string& why) const;
    /// N of an N-family, checked to lie in [lo, hi] (the error names the pattern).
    long n(std::string_view pattern, long lo, long hi) const;
};

using SchemeFactory = std::unique_ptr<Scheme> (*)(const SchemeName& name, const SchemeOptions& options);

struct SchemeFamily {
    enum class Form {
        Word,   ///< the name is the stem itself ("full", "lut")
        WordN,  ///< the stem followed by a decimal number N ("uniform41", "hero4")
    };
    enum class Args {
        None,      ///< no ':' allowed
        Optional,  ///< "stem" or "stem:ARGS"
        Required,  ///< only "stem:ARGS"
    };
    std::string_view stem;
    Form form = Form::Word;
    Args args = Args::None;
    std::string_view pattern;      ///< as users write it: "heroN[:SPP]"
    std::string_view parameters;   ///< ranges and defaults, "" when there are none
    std::string_view description;  ///< one line for `plateau schemes`
    Family family = Family::SpectralPath;
    std::string_view nodes;  ///< wavelength nodes per film, for the README table ("N", "401", "–")
    /// Specs the parameterised tests build (every row has at least one; each is canonical, i.e.
    /// make_scheme(example)->name() == example).
    std::vector<std::string_view> examples;
    SchemeFactory make = nullptr;
    /// A constant spectrum gives exactly the integration white (the weights are scaled so);
    /// false for rules that estimate it (plainN) or draw nodes at random (heroN).
    bool exact_white = true;
};

/// Every scheme family, in the order `plateau schemes` lists them (spectral-path families first).
const std::vector<SchemeFamily>& scheme_registry();

/// The row whose names include `spec`'s HEAD, or nullptr.
const SchemeFamily* find_scheme_family(std::string_view spec);

/// The registry as the Markdown table of the README (between the markers
/// "<!-- schemes:begin -->" and "<!-- schemes:end -->"; a test keeps the two equal).
std::string scheme_table_markdown();

}  // namespace plateau::spectral
