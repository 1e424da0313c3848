// Command-line parsing helpers: strict numbers (the whole text must parse, and be finite), lists
// like "X,Y,Z" and "WxH", and a cursor over the arguments that accepts "--flag value" and
// "--flag=value". Anything malformed throws UsageError, which the CLI turns into exit code 2.
#pragma once

#include <cstdint>
#include <glm/vec3.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace baryon::cli {

class UsageError : public std::runtime_error {
  public:
    explicit UsageError(const std::string& message) : std::runtime_error(message) {}
};

// "a,b,,c" -> {"a", "b", "", "c"}; a trailing separator gives a last empty part.
std::vector<std::string> split(const std::string& text, char separator);
float parse_float(const std::string& flag, const std::string& text);
int parse_int(const std::string& flag, const std::string& text);
glm::vec3 parse_vec3(const std::string& flag, const std::string& text);
// A colour: "R,G,B", linear components as the library takes them, or "#rrggbb" / "#rgb", sRGB
// bytes as a colour picker gives them, converted to linear.
glm::vec3 parse_color(const std::string& flag, const std::string& text);
// A number of bytes: "4G", "512M", "1.5GiB", "65536" (K, M, G, T: powers of 1024), above 0.
std::uint64_t parse_bytes(const std::string& flag, const std::string& text);
// "WxH", both in 1..max.
void parse_size(const std::string& flag, const std::string& text, int max, int& width, int& height);

class Args {
  public:
    explicit Args(std::vector<std::string> args) : args_(std::move(args)) {}

    bool done() const { return index_ >= args_.size(); }
    // How many arguments have been taken so far (a flag and its value count as two).
    std::size_t position() const { return index_; }
    // The next argument; for "--flag=value", only "--flag" (the value is kept for value()).
    std::string next();
    // The value of the flag just returned by next(): the "=value" part, or the next argument.
    std::string value(const std::string& flag);
    // Throws if the flag just returned came with "=value" but takes none.
    void no_value(const std::string& flag) const;

  private:
    std::vector<std::string> args_;
    std::size_t index_ = 0;
    std::optional<std::string> inline_value_;
};

}  // namespace baryon::cli
