// Plateau — AOVs (arbitrary output variables): per-pixel values written beside the colour,
// each read from the record of the camera ray's first film hit. An AOV is one enumerator of Aov
// and one case of evaluate_aov (its name, meaning, channels and values); everything else —
// scene parsing, the renderer, the EXR channels, the error messages — goes through these two.
#pragma once

#include <Imath/ImathVec.h>

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace plateau::render {

/// What the AOVs of a pixel are read from: its first sample's camera ray and the films it
/// crosses, sorted by distance.
struct FirstHit {
    int hits = 0;       ///< films the ray crosses (at most render.max_hits)
    bool any = false;   ///< the ray crosses a film; the fields below describe the nearest one
    double depth = 0;   ///< its distance from the camera along the ray (world units)
    int film = -1;      ///< its film index
    Imath::V3d normal;  ///< its unit normal as the geometry reports it (not turned to the camera)
    double thickness_nm = 0;
};

/// The AOVs, in the order their channels are written. Count is their number (keep it last).
enum class Aov { ThicknessNm, Hits, Depth, FilmId, Normal, Count };

/// One AOV: the name users give in output.aovs, its meaning, its channels (1, or 3 written as
/// NAME.X, NAME.Y, NAME.Z) and, for a first-hit record, the values of the pixel.
struct AovValues {
    std::string_view name, meaning;
    int channels = 1;
    std::array<float, 3> value{0, 0, 0};
};

/// The one switch over the AOVs.
AovValues evaluate_aov(Aov aov, const FirstHit& hit);

/// Every AOV in channel order.
std::vector<Aov> all_aovs();
/// The AOV users call `name`, if there is one.
std::optional<Aov> find_aov(std::string_view name);
/// Their names, and those names as a list for messages ("thickness_nm, hits, …").
std::vector<std::string> aov_names();
std::string aov_name_list();
/// The EXR channel names of an AOV ("thickness_nm"; "normal.X", "normal.Y", "normal.Z").
std::vector<std::string> aov_channel_names(Aov aov);

}  // namespace plateau::render
