#include "render/aov.h"

namespace plateau::render {

AovValues evaluate_aov(Aov aov, const FirstHit& h) {
    switch (aov) {
        case Aov::ThicknessNm:
            return {"thickness_nm", "thickness of the first film hit (nm), 0 for a miss", 1,
                    {float(h.any ? h.thickness_nm : 0.0)}};
        case Aov::Hits:
            return {"hits", "films the camera ray crosses", 1, {float(h.hits)}};
        case Aov::Depth:
            return {"depth", "distance to the first film hit, 0 for a miss", 1, {float(h.any ? h.depth : 0.0)}};
        case Aov::FilmId:
            return {"film_id", "index of the first film hit, -1 for a miss", 1, {float(h.any ? h.film : -1)}};
        case Aov::Normal:
            return {"normal",
                    "unit normal of the first film hit, 0 for a miss",
                    3,
                    {h.any ? float(h.normal.x) : 0.0f, h.any ? float(h.normal.y) : 0.0f,
                     h.any ? float(h.normal.z) : 0.0f}};
        case Aov::Count:
            break;
    }
    return {};
}

std::vector<Aov> all_aovs() {
    std::vector<Aov> v;
    for (int a = 0; a < int(Aov::Count); ++a) v.push_back(Aov(a));
    return v;
}

std::optional<Aov> find_aov(std::string_view name) {
    for (Aov a : all_aovs())
        if (evaluate_aov(a, {}).name == name) return a;
    return std::nullopt;
}

std::vector<std::string> aov_names() {
    std::vector<std::string> v;
    for (Aov a : all_aovs()) v.emplace_back(evaluate_aov(a, {}).name);
    return v;
}

std::string aov_name_list() {
    std::string s;
    for (const auto& n : aov_names()) s += (s.empty() ? "" : ", ") + n;
    return s;
}

std::vector<std::string> aov_channel_names(Aov aov) {
    const AovValues v = evaluate_aov(aov, {});
    if (v.channels == 1) return {std::string(v.name)};
    std::vector<std::string> out;
    for (const char* c : {".X", ".Y", ".Z"}) out.push_back(std::string(v.name) + c);
    return out;
}

}  // namespace plateau::render
