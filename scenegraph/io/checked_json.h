// The words of the JSON loaders (glTF and Baryon's JSON scenes), in one place so that the same
// mistake reads the same in both: JSON paths ("nodes[3].mesh", `meshes["odd key"]`), what a
// misplaced value is ("a string (\"big\")"), and typed reads with their range checks.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>

namespace baryon::scene {

using Json = nlohmann::json;

// `text` as a JSON string literal, invalid UTF-8 replaced: "\"forearm\"".
std::string quote(const std::string& text);

// A key that reads back unambiguously after a dot: letters, digits, '_' and '-', not starting
// with a digit.
bool is_plain_key(const std::string& key);

// The step of a JSON path to `key`: ".key", or `["odd key"]`; a plain key at the start of a
// path has no dot.
std::string key_step(const std::string& key, bool at_start = false);
// "[3]".
std::string index_step(std::size_t index);

// What was found where something else belonged: "an object", "an array", "null",
// "a string (\"big\")", "a boolean (true)", "a number (3)"; long values are shortened.
std::string describe(const Json& value);

// "expected `what`, got " + describe(value).
std::string expected(const std::string& what, const Json& value);

// `v` as the shortest text a reader expects ("1e+39", "0.5").
std::string number_text(double v);

// Types as the glTF schema names them, for values tinygltf keeps in ints: an integer that fits
// an int; an id, in [0, INT_MAX]; a byte size, a non-negative integer.
bool is_int(const Json& value);
bool is_index(const Json& value);
bool is_size(const Json& value);

// "must be between 1 and 16384, got 20000", or "must be at most 10, got 11" when lo is INT_MIN.
std::string int_range_problem(std::int64_t lo, std::int64_t hi, const std::string& value);

// The typed reads. Each returns the value, or calls `fail(words)`, which must throw.

// A double that must fit a float: the JSON parser refuses NaN and infinities, but a finite
// double may still be beyond what a float holds (1e39).
template <typename Fail>
float checked_float(double v, Fail&& fail) {
    if (!std::isfinite(v) || std::abs(v) > double(std::numeric_limits<float>::max()))
        fail(number_text(v) + " is out of range (not finite as a 32-bit float)");
    return static_cast<float>(v);
}

template <typename Fail>
float read_float(const Json& j, Fail&& fail) {
    if (!j.is_number()) fail(expected("a number", j));
    return checked_float(j.get<double>(), fail);
}

// An integer in [lo, hi]; 32.0, from a tool that writes every number as a double, is still 32.
// With lo = INT_MIN only the upper bound is named, as for counts that leave their minimum to
// whoever uses them.
template <typename Fail>
int read_int(const Json& j, std::int64_t lo, std::int64_t hi, Fail&& fail) {
    const auto out_of_range = [&](const std::string& value) {
        fail(int_range_problem(lo, hi, value));
    };
    if (j.is_number_unsigned()) {
        const auto v = j.get<std::uint64_t>();
        if (v > static_cast<std::uint64_t>(hi)) out_of_range(std::to_string(v));
        return static_cast<int>(v);
    }
    if (j.is_number_integer()) {
        const auto v = j.get<std::int64_t>();
        if (v < lo || v > hi) out_of_range(std::to_string(v));
        return static_cast<int>(v);
    }
    if (j.is_number_float()) {
        const double v = j.get<double>();
        if (v != std::floor(v)) fail("expected an integer, got " + number_text(v));
        if (!(v >= double(lo) && v <= double(hi))) out_of_range(number_text(v));
        return static_cast<int>(v);
    }
    fail(expected("an integer", j));
    return 0;  // not reached: fail throws
}

}  // namespace baryon::scene
