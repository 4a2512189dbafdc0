// The scheme registry (spectral/scheme_registry.h) and make_scheme, which parses a spec against it.
#include "spectral/scheme_registry.h"

#include <algorithm>
#include <cctype>

#include "common/error.h"
#include "common/json_reader.h"
#include "common/parse.h"
#include "spectral/scheme_factory.h"

namespace plateau::spectral {

namespace {

using Form = SchemeFamily::Form;
using Args = SchemeFamily::Args;
constexpr Family kPerFilm = Family::PerFilm;

// One row per family. To add a family: write its scheme and its factory (one .cpp file, the
// factory declared in spectral/scheme_factory.h) and add its row here; docs/schemes.md
// ("Adding a scheme") walks through an example.
// Rows name only the fields that differ from SchemeFamily's defaults.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
std::vector<SchemeFamily> make_rows() {
    return {
        {.stem = "full",
         .pattern = "full",
         .description = "1 nm node sum over 380–780 nm (401 nodes): the reference",
         .nodes = "401",
         .examples = {"full"},
         .make = &make_full_scheme},
        {.stem = "uniform",
         .form = Form::WordN,
         .pattern = "uniformN",
         .parameters = "N = 2..4001",
         .description = "N nodes evenly spaced in λ over 380–780 nm (uniform41 = 10 nm); the X, Y and Z weight rows "
                        "are each scaled to the 1 nm white, so a constant spectrum gives it exactly",
         .nodes = "N",
         .examples = {"uniform41", "uniform16"},
         .make = &make_uniform_scheme},
        {.stem = "plain",
         .form = Form::WordN,
         .pattern = "plainN",
         .parameters = "N = 2..4001",
         .description = "the plain N-point rule: uniformN's nodes, weights S·x̄ȳz̄·Δλ/K (K of the 1 nm reference), "
                        "not scaled to the white",
         .nodes = "N",
         .examples = {"plain41", "plain81"},
         .make = &make_plain_scheme,
         .exact_white = false},
        {.stem = "rgb1",
         .args = Args::Optional,
         .pattern = "rgb1[:lR,lG,lB]",
         .parameters = "3 wavelengths in nm (630,530,450)",
         .description = "one wavelength per sRGB channel",
         .nodes = "3",
         .examples = {"rgb1", "rgb1:650,550,470"},
         .make = &make_rgb1_scheme},
        {.stem = "rgb2",
         .args = Args::Optional,
         .pattern = "rgb2[:l1,..,l6]",
         .parameters = "6 wavelengths in nm (650,610,550,510,470,430)",
         .description = "the 1990 paper: two wavelengths per sRGB channel, channel = their mean",
         .nodes = "6",
         .examples = {"rgb2", "rgb2:640,600,560,520,480,440"},
         .make = &make_rgb2_scheme},
        {.stem = "rgbK",
         .args = Args::Required,
         .pattern = "rgbK:K",
         .parameters = "K = 1..64",
         .description = "K wavelengths per sRGB channel across the paper's 80 nm bands",
         .nodes = "3K",
         .examples = {"rgbK:3"},
         .make = &make_rgbk_scheme},
        {.stem = "wavenumber",
         .form = Form::WordN,
         .pattern = "wavenumberN",
         .parameters = "N = 2..4001",
         .description = "N nodes evenly spaced in wavenumber 1/780..1/380 nm⁻¹ (trapezoid; the kernel uses a cosine "
                        "recurrence)",
         .nodes = "N",
         .examples = {"wavenumber32", "wavenumber64"},
         .make = &make_wavenumber_scheme},
        {.stem = "gauss",
         .form = Form::WordN,
         .pattern = "gaussN",
         .parameters = "N = 1..1024",
         .description = "N Gauss–Legendre nodes and weights over 380–780 nm",
         .nodes = "N",
         .examples = {"gauss8", "gauss16"},
         .make = &make_gauss_scheme},
        {.stem = "hero",
         .form = Form::WordN,
         .args = Args::Optional,
         .pattern = "heroN[:SPP]",
         .parameters = "N = 1..401 per draw, SPP = 1..65536 draws (1)",
         .description = "stochastic hero wavelengths (Wilkie et al. 2014) over full's nodes, seeded (--seed); "
                        "unbiased for full",
         .nodes = "N·SPP",
         .examples = {"hero4", "hero8:16"},
         .make = &make_hero_scheme,
         .exact_white = false},
        {.stem = "designed",
         .args = Args::Required,
         .pattern = "designed:NAME|FILE.json",
         .parameters = "a shipped set (data/designed) or a file",
         .description = "nodes and XYZ weights optimised for thin films by 'plateau design nodes' (docs/schemes.md)",
         .nodes = "set",
         .examples = {"designed:d1um"},
         .make = &make_designed_family_scheme},
        {.stem = "incoherent",
         .pattern = "incoherent",
         .description = "per film: the phase-averaged (incoherent) limit 2r²/(1+r²) per polarisation, integrated at "
                        "1 nm",
         .family = kPerFilm,
         .nodes = "–",
         .examples = {"incoherent"},
         .make = &make_incoherent_scheme},
        {.stem = "fourier",
         .pattern = "fourier",
         .description = "per film: Belcour & Barla 2017 Airy series with Gaussian fits of the weighted CMFs",
         .family = kPerFilm,
         .nodes = "–",
         .examples = {"fourier"},
         .make = &make_fourier_scheme},
        {.stem = "fourier-table",
         .pattern = "fourier-table",
         .description = "per film: the same series with exact tabulated transforms of the weighted CMFs",
         .family = kPerFilm,
         .nodes = "–",
         .examples = {"fourier-table"},
         .make = &make_fourier_table_scheme},
        {.stem = "lut",
         .args = Args::Optional,
         .pattern = "lut[:DU,NCOS,UMAX]",
         .parameters = "DU nm step of optical path (4), NCOS cos nodes (65), UMAX nm (24000)",
         .description = "per film: exact 1 nm integrals tabulated over optical path and √cos θ (Catmull–Rom), built "
                        "once",
         .family = kPerFilm,
         .nodes = "–",
         .examples = {"lut", "lut:8,17,4000"},
         .make = &make_lut_scheme},
        {.stem = "adaptive",
         .args = Args::Required,
         .pattern = "adaptive:TOL",
         .parameters = "TOL = ΔE00 bound, 0.01..50",
         .description = "per film: per evaluation the cheapest node set keeping ΔE00 ≤ TOL against full (calibrated, "
                        "then verified)",
         .family = kPerFilm,
         .nodes = "8–21",
         .examples = {"adaptive:1"},
         .make = &make_adaptive_family_scheme},
    };
}
#pragma GCC diagnostic pop

bool all_digits(std::string_view s) {
    return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

/// Whether `head` is one of the row's names; writes N's digits for an N-family.
bool names_of(const SchemeFamily& f, std::string_view head, std::string_view& digits) {
    if (f.form == Form::Word) return head == f.stem;
    if (!head.starts_with(f.stem) || !all_digits(head.substr(f.stem.size()))) return false;
    digits = head.substr(f.stem.size());
    return true;
}

/// The registry's invariant: no head is a name of two rows. Two Word rows clash when their stems
/// are equal; a Word row and an N-family when the word is the stem plus digits; two N-families
/// when one stem is the other plus digits.
void check_rows(const std::vector<SchemeFamily>& rows) {
    for (size_t i = 0; i < rows.size(); ++i) {
        PLATEAU_CHECK(rows[i].make && !rows[i].examples.empty() && !rows[i].stem.empty());
        for (size_t j = 0; j < rows.size(); ++j) {
            if (i == j) continue;
            const SchemeFamily &a = rows[i], &b = rows[j];
            std::string_view d;
            if (a.form == Form::Word) PLATEAU_CHECK(!names_of(b, a.stem, d));
            if (a.form == Form::WordN && b.form == Form::WordN && b.stem.starts_with(a.stem))
                PLATEAU_CHECK(!all_digits(b.stem.substr(a.stem.size())) && a.stem != b.stem);
        }
    }
}

std::string_view head_of(std::string_view spec) { return spec.substr(0, spec.find(':')); }

/// The one error for a HEAD that names no row: what was expected, and the nearest pattern when
/// one is close ("gausian8" → gaussN, "heroic" → heroN, "uniform" → uniformN).
[[noreturn]] void unknown_scheme(const SchemeName& name, std::string_view head) {
    for (const auto& f : scheme_registry())
        if (f.form == Form::WordN && head == f.stem)
            name.fail("expected " + std::string(f.pattern) + " (" + std::string(f.parameters) + ")");
    // Compare with each row's name as the head would be written: an N-family's stem with the
    // head's trailing digits.
    size_t k = head.size();
    while (k > 0 && head[k - 1] >= '0' && head[k - 1] <= '9') --k;
    const std::string trailing(head.substr(k));
    const SchemeFamily* nearest = nullptr;
    size_t best = 0;
    for (const auto& f : scheme_registry()) {
        const std::string candidate = std::string(f.stem) + (f.form == Form::WordN ? trailing : "");
        const size_t d = edit_distance(std::string(head), candidate);
        if (!nearest || d < best) {
            nearest = &f;
            best = d;
        }
    }
    std::string hint;
    if (nearest && best <= std::max<size_t>(3, head.size() / 3))
        hint = "did you mean " + std::string(nearest->pattern) + "? ";
    name.fail("unknown scheme (" + hint + "run 'plateau schemes' for the list)");
}

}  // namespace

void SchemeName::fail(const std::string& why) const {
    throw Error(std::string(what) + ": '" + std::string(spec) + "': " + why);
}

long SchemeName::n(std::string_view pattern, long lo, long hi) const {
    return parse_int(digits, std::string(what) + " (" + std::string(pattern) + ")", lo, hi);
}

const std::vector<SchemeFamily>& scheme_registry() {
    static const std::vector<SchemeFamily> rows = [] {
        auto r = make_rows();
        check_rows(r);
        return r;
    }();
    return rows;
}

const SchemeFamily* find_scheme_family(std::string_view spec) {
    const std::string_view head = head_of(spec);
    std::string_view digits;
    for (const auto& f : scheme_registry())
        if (names_of(f, head, digits)) return &f;
    return nullptr;
}

std::unique_ptr<Scheme> make_scheme(std::string_view spec, const SchemeOptions& o, std::string_view what) {
    SchemeName name;
    name.spec = spec;
    name.what = what;
    const auto colon = spec.find(':');
    name.has_args = colon != std::string_view::npos;
    if (name.has_args) name.args = spec.substr(colon + 1);
    const std::string_view head = head_of(spec);
    const SchemeFamily* family = nullptr;
    for (const auto& f : scheme_registry())
        if (names_of(f, head, name.digits)) {
            family = &f;
            break;
        }
    if (!family) unknown_scheme(name, head);
    if (family->args == Args::None && name.has_args)
        name.fail(std::string(family->pattern) + " takes no parameters after ':'");
    if (family->args == Args::Required && !name.has_args)
        name.fail("expected " + std::string(family->pattern) + " (" + std::string(family->parameters) + ")");
    if (name.has_args && name.args.empty())
        name.fail("nothing after ':' (expected " + std::string(family->pattern) + ")");
    return family->make(name, o);
}

std::string scheme_table_markdown() {
    // A '|' inside a cell would end it (GitHub tables), even in code: written as "\|".
    const auto cell = [](std::string_view text) {
        std::string out;
        for (char c : text) {
            if (c == '|') out += '\\';
            out += c;
        }
        return out;
    };
    std::string s = "| spec | family | nodes | parameters | how the colour is formed |\n|---|---|---:|---|---|\n";
    for (const auto& f : scheme_registry()) {
        std::string_view description = f.description;
        if (description.starts_with("per film: ")) description.remove_prefix(10);
        s += "| `" + cell(f.pattern) + "` | " + (f.family == Family::SpectralPath ? "path" : "per film") + " | " +
             cell(f.nodes) + " | " + (f.parameters.empty() ? "–" : cell(f.parameters)) + " | " + cell(description) +
             " |\n";
    }
    return s;
}

}  // namespace plateau::spectral
