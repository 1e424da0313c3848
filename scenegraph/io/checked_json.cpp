#include "scenegraph/io/checked_json.h"

#include <algorithm>
#include <cctype>
#include <climits>
#include <limits>
#include <sstream>

namespace baryon::scene {

std::string quote(const std::string& text) {
    return Json(text).dump(-1, ' ', false, Json::error_handler_t::replace);
}

bool is_plain_key(const std::string& key) {
    if (key.empty() || std::isdigit(static_cast<unsigned char>(key[0]))) return false;
    return std::all_of(key.begin(), key.end(),
                       [](unsigned char c) { return std::isalnum(c) || c == '_' || c == '-'; });
}

std::string key_step(const std::string& key, bool at_start) {
    if (is_plain_key(key)) return at_start ? key : "." + key;
    // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) about "[" + quote(key).
    std::string step = "[";
    step += quote(key);
    step += ']';
    return step;
}

std::string index_step(std::size_t index) {
    std::string step = "[";  // not "[" + ...: GCC 12 warns falsely (-Wrestrict)
    step += std::to_string(index);
    step += ']';
    return step;
}

std::string describe(const Json& value) {
    const auto dumped = [&] {
        std::string text = value.dump(-1, ' ', false, Json::error_handler_t::replace);
        constexpr std::size_t kLimit = 40;
        if (text.size() > kLimit) text = text.substr(0, kLimit) + "...";
        return text;
    };
    switch (value.type()) {
        case Json::value_t::object:
            return "an object";
        case Json::value_t::array:
            return "an array";
        case Json::value_t::string:
            return "a string (" + dumped() + ")";
        case Json::value_t::boolean:
            return "a boolean (" + dumped() + ")";
        case Json::value_t::null:
            return "null";
        default:
            return "a number (" + dumped() + ")";
    }
}

std::string expected(const std::string& what, const Json& value) {
    return "expected " + what + ", got " + describe(value);
}

std::string number_text(double v) {
    std::ostringstream out;
    out << v;
    return out.str();
}

bool is_int(const Json& value) {
    if (!value.is_number_integer()) return false;
    if (value.is_number_unsigned()) return value.get<std::uint64_t>() <= INT_MAX;
    const auto i = value.get<std::int64_t>();
    return i >= INT_MIN && i <= INT_MAX;
}

bool is_index(const Json& value) {
    return is_int(value) && value.get<std::int64_t>() >= 0;
}

bool is_size(const Json& value) {
    return value.is_number_integer() &&
           (value.is_number_unsigned() || value.get<std::int64_t>() >= 0);
}

std::string int_range_problem(std::int64_t lo, std::int64_t hi, const std::string& value) {
    return (lo == std::numeric_limits<int>::min()
                ? "must be at most " + std::to_string(hi)
                : "must be between " + std::to_string(lo) + " and " + std::to_string(hi)) +
           ", got " + value;
}

}  // namespace baryon::scene
