// How the commands that describe things (info, pick) print vectors: as text and as JSON arrays.
#pragma once

#include <cstdio>
#include <glm/vec3.hpp>
#include <nlohmann/json.hpp>
#include <string>

namespace baryon::cli {

// "x, y, z" with 6 significant digits, or with 9 (enough to read the float back exactly).
inline std::string vec_text(const glm::vec3& v, bool exact = false) {
    char buffer[128];
    std::snprintf(buffer, sizeof buffer, exact ? "%.9g, %.9g, %.9g" : "%g, %g, %g", v.x, v.y, v.z);
    return buffer;
}

inline nlohmann::json json_vec(const glm::vec3& v) {
    return {v.x, v.y, v.z};
}

}  // namespace baryon::cli
