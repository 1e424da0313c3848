#include "cli/args.h"

#include <cctype>
#include <charconv>
#include <cmath>
#include <sstream>

#include "raster/color_space.h"

namespace baryon::cli {

std::vector<std::string> split(const std::string& text, char separator) {
    std::vector<std::string> parts;
    std::string part;
    std::istringstream in(text);
    while (std::getline(in, part, separator)) parts.push_back(part);
    if (!text.empty() && text.back() == separator) parts.push_back("");
    return parts;
}

float parse_float(const std::string& flag, const std::string& text) {
    float value = 0.0f;
    const char* end = text.data() + text.size();
    const auto [ptr, ec] = std::from_chars(text.data(), end, value);
    if (text.empty() || ec != std::errc() || ptr != end || !std::isfinite(value))
        throw UsageError(flag + ": '" + text + "' is not a finite number");
    return value;
}

int parse_int(const std::string& flag, const std::string& text) {
    int value = 0;
    const char* end = text.data() + text.size();
    const auto [ptr, ec] = std::from_chars(text.data(), end, value);
    if (text.empty() || ec != std::errc() || ptr != end)
        throw UsageError(flag + ": '" + text + "' is not a whole number");
    return value;
}

glm::vec3 parse_vec3(const std::string& flag, const std::string& text) {
    const std::vector<std::string> parts = split(text, ',');
    if (parts.size() != 3) throw UsageError(flag + ": expected X,Y,Z, got '" + text + "'");
    return glm::vec3(parse_float(flag, parts[0]), parse_float(flag, parts[1]),
                     parse_float(flag, parts[2]));
}

glm::vec3 parse_color(const std::string& flag, const std::string& text) {
    if (!text.starts_with('#')) return parse_vec3(flag, text);
    const std::optional<glm::vec3> color = raster::linear_from_hex(text);
    if (!color)
        throw UsageError(flag + ": '" + text + "' is not a colour (expected R,G,B, linear, or " +
                         raster::kHexColorForms + ")");
    return *color;
}

std::uint64_t parse_bytes(const std::string& flag, const std::string& text) {
    const auto bad = [&] {
        return UsageError(flag + ": '" + text +
                          "' is not a size in bytes (a number, optionally with K, M, G or T: 4G)");
    };
    double value = 0.0;
    const char* end = text.data() + text.size();
    const auto [ptr, ec] = std::from_chars(text.data(), end, value);
    if (text.empty() || ec != std::errc()) throw bad();
    std::string unit(ptr, end);
    if (unit.size() == 3 && unit.substr(1) == "iB") unit.resize(1);  // GiB
    if (unit.size() == 2 && unit[1] == 'B') unit.resize(1);          // GB, taken as GiB
    const std::string units = "KMGT";
    double scale = 1.0;
    if (unit.size() == 1 && units.find(char(std::toupper(unit[0]))) != std::string::npos)
        scale = std::ldexp(1.0, 10 * int(1 + units.find(char(std::toupper(unit[0])))));
    else if (!unit.empty())
        throw bad();
    const double bytes = value * scale;
    if (!(bytes >= 1.0) || bytes >= 1.8e19) throw bad();
    return static_cast<std::uint64_t>(bytes);
}

void parse_size(const std::string& flag, const std::string& text, int max, int& width,
                int& height) {
    const std::vector<std::string> parts = split(text, 'x');
    if (parts.size() != 2) throw UsageError(flag + ": expected WxH, got '" + text + "'");
    width = parse_int(flag, parts[0]);
    height = parse_int(flag, parts[1]);
    if (width < 1 || height < 1 || width > max || height > max)
        throw UsageError(flag + ": " + text + " is outside 1x1 .. " + std::to_string(max) + "x" +
                         std::to_string(max));
}

std::string Args::next() {
    inline_value_.reset();
    std::string arg = args_[index_++];
    const auto eq = arg.find('=');
    if (arg.rfind("--", 0) == 0 && eq != std::string::npos) {
        inline_value_ = arg.substr(eq + 1);
        arg.resize(eq);
    }
    return arg;
}

std::string Args::value(const std::string& flag) {
    if (inline_value_) {
        std::string v = *inline_value_;
        inline_value_.reset();
        return v;
    }
    if (done()) throw UsageError(flag + " needs a value");
    return args_[index_++];
}

void Args::no_value(const std::string& flag) const {
    if (inline_value_) throw UsageError(flag + " takes no value");
}

}  // namespace baryon::cli
