// How the commands that describe things (info, pick) print numbers, vectors and matrices: as
// text and as JSON. No number is ever printed as "-0": a sign on zero means nothing to a reader
// (a 180-degree rotation turns 0 into -0, which is still 0), so every helper here drops it.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace baryon::cli {

// -0 becomes +0 (x + 0 is +0 for x = -0 in round-to-nearest); every other value is unchanged.
inline float unsigned_zero(float x) {
    return x + 0.0f;
}
inline double unsigned_zero(double x) {
    return x + 0.0;
}

// One number with 6 significant digits, or with 9 (enough to read the float back exactly).
inline std::string num_text(double x, bool exact = false) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, exact ? "%.9g" : "%g", unsigned_zero(x));
    return buffer;
}

// "x, y, z" with 6 significant digits, or with 9.
inline std::string vec_text(const glm::vec3& v, bool exact = false) {
    return num_text(v.x, exact) + ", " + num_text(v.y, exact) + ", " + num_text(v.z, exact);
}

inline nlohmann::json json_vec(const glm::vec3& v) {
    return {unsigned_zero(v.x), unsigned_zero(v.y), unsigned_zero(v.z)};
}

// A matrix as JSON: a list of rows (row i, column j), so a 4x4 affine matrix has its translation
// in the last column. glm stores columns: m[j][i] is row i, column j.
template <int N>
nlohmann::json json_matrix(const glm::mat<N, N, float, glm::defaultp>& m) {
    nlohmann::json rows = nlohmann::json::array();
    for (int i = 0; i < N; ++i) {
        nlohmann::json row = nlohmann::json::array();
        for (int j = 0; j < N; ++j) row.push_back(unsigned_zero(m[j][i]));
        rows.push_back(std::move(row));
    }
    return rows;
}

// A matrix as text: N lines "[ a  b  c  d ]", columns right-aligned. Entries below 1e-6 of the
// matrix's largest one are float rounding (cos 90 deg is -4.4e-8 in float) and print as 0; the
// JSON output keeps every float as it is.
template <int N>
std::vector<std::string> matrix_lines(const glm::mat<N, N, float, glm::defaultp>& m) {
    float largest = 0.0f;
    for (int j = 0; j < N; ++j)
        for (int i = 0; i < N; ++i) largest = std::max(largest, std::abs(m[j][i]));
    std::string cells[N][N];
    std::size_t width[N] = {};
    for (int i = 0; i < N; ++i)
        for (int j = 0; j < N; ++j) {
            const float x = std::abs(m[j][i]) < 1e-6f * largest ? 0.0f : m[j][i];
            cells[i][j] = num_text(x);
            width[j] = std::max(width[j], cells[i][j].size());
        }
    std::vector<std::string> lines;
    for (int i = 0; i < N; ++i) {
        std::string line = "[";
        for (int j = 0; j < N; ++j)
            line += std::string(width[j] + 2 - cells[i][j].size(), ' ') + cells[i][j];
        lines.push_back(line + " ]");
    }
    return lines;
}

// `doc` as text (indented by `indent`, or on one line when it is negative), with every -0.0 in
// it made +0 first: one place for every command's JSON. Iterative: no recursion on the nesting.
inline std::string json_text(nlohmann::json doc, int indent = 2) {
    std::vector<nlohmann::json*> pending{&doc};
    while (!pending.empty()) {
        nlohmann::json* j = pending.back();
        pending.pop_back();
        if (j->is_number_float())
            *j = unsigned_zero(j->get<double>());
        else if (j->is_structured())
            for (nlohmann::json& child : *j) pending.push_back(&child);
    }
    return doc.dump(indent);
}

}  // namespace baryon::cli
