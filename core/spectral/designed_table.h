// Plateau — internal: the designed node sets shipped in data/designed/*.json, compiled in by
// cmake/EmbedDesigned.cmake (name = file stem, text = the file).
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace plateau::spectral {

const std::vector<std::pair<std::string, std::string>>& designed_table();

}  // namespace plateau::spectral
