// The command line every example shares: --help, --size WxH and the camera flags (--eye,
// --target, --up, --fov, --near, --far), parsed strictly, so that a typo is reported before any
// picture is written. Each example adds its own arguments through a callback. Only the public
// API is used (raster::CameraOverrides, which raster::choose_camera applies), as a program
// outside the project would.
#pragma once

#include <charconv>
#include <cmath>
#include <cstdio>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include <glm/vec3.hpp>

#include "raster/camera.h"
#include "raster/render_options.h"

namespace baryon::example {

// Bad usage: the example prints the message and its usage, and exits 2.
class UsageError : public std::runtime_error {
  public:
    explicit UsageError(const std::string& message) : std::runtime_error(message) {}
};

// The shared flags' lines for an example's usage text.
inline constexpr const char* kCommonHelp =
    R"(  --size WxH         image size in pixels (default: %SIZE%)
  --eye X,Y,Z        camera position (default: the example's camera)
  --target X,Y,Z     point the camera looks at
  --up X,Y,Z         camera up direction
  --fov DEG          vertical field of view in degrees, between 0 and 180
  --near N, --far F  clipping distances (default: fitted around the scene when the eye or
                     target moves)
  -h, --help         print this and exit
)";

struct CommonFlags {
    int width = 0, height = 0;
    raster::CameraOverrides camera;
};

// The arguments one at a time; "--flag=value" is the same as "--flag value".
class ArgCursor {
  public:
    ArgCursor(int argc, char** argv) : argc_(argc), argv_(argv) {}
    bool done() const { return index_ >= argc_; }
    std::string next() {
        inline_value_.reset();
        std::string arg = argv_[index_++];
        const std::size_t eq = arg.find('=');
        if (arg.rfind("--", 0) == 0 && eq != std::string::npos) {
            inline_value_ = arg.substr(eq + 1);
            arg.resize(eq);
        }
        return arg;
    }
    // The value of the flag just returned by next().
    std::string value(const std::string& flag) {
        if (inline_value_) return *std::exchange(inline_value_, std::nullopt);
        if (done()) throw UsageError(flag + " needs a value");
        return argv_[index_++];
    }
    // A flag that takes no value must not come as "--flag=value".
    void no_value(const std::string& flag) const {
        if (inline_value_) throw UsageError(flag + " takes no value");
    }

  private:
    int argc_;
    char** argv_;
    int index_ = 1;
    std::optional<std::string> inline_value_;
};

// The whole text as one finite number, else UsageError naming the flag.
inline float parse_number(const std::string& flag, const std::string& text) {
    float value = 0.0f;
    const char* end = text.data() + text.size();
    const auto [ptr, ec] = std::from_chars(text.data(), end, value);
    if (text.empty() || ec != std::errc() || ptr != end || !std::isfinite(value))
        throw UsageError(flag + ": '" + text + "' is not a finite number");
    return value;
}

// A whole number in [lo, hi].
inline int parse_count(const std::string& flag, const std::string& text, int lo, int hi) {
    int value = 0;
    const char* end = text.data() + text.size();
    const auto [ptr, ec] = std::from_chars(text.data(), end, value);
    if (text.empty() || ec != std::errc() || ptr != end || value < lo || value > hi)
        throw UsageError(flag + ": '" + text + "' is not a whole number in " + std::to_string(lo) +
                         ".." + std::to_string(hi));
    return value;
}

inline glm::vec3 parse_point(const std::string& flag, const std::string& text) {
    glm::vec3 v;
    std::size_t start = 0;
    for (int i = 0; i < 3; ++i) {
        const std::size_t comma = text.find(',', start);
        if ((i < 2) == (comma == std::string::npos))
            throw UsageError(flag + ": expected X,Y,Z, got '" + text + "'");
        v[i] = parse_number(flag, text.substr(start, comma - start));
        start = comma + 1;
    }
    return v;
}

// If `flag` is one of the shared flags, consumes its value into `flags` and returns true.
inline bool parse_common_flag(const std::string& flag, ArgCursor& args, CommonFlags& flags) {
    if (flag == "--size") {
        const std::string text = args.value(flag);
        const std::size_t x = text.find('x');
        if (x == std::string::npos) throw UsageError(flag + ": expected WxH, got '" + text + "'");
        const int max = raster::kMaxImageDimension;
        flags.width = parse_count(flag, text.substr(0, x), 1, max);
        flags.height = parse_count(flag, text.substr(x + 1), 1, max);
    } else if (flag == "--eye") {
        flags.camera.eye = parse_point(flag, args.value(flag));
    } else if (flag == "--target") {
        flags.camera.target = parse_point(flag, args.value(flag));
    } else if (flag == "--up") {
        flags.camera.up = parse_point(flag, args.value(flag));
    } else if (flag == "--fov") {
        const float fov = parse_number(flag, args.value(flag));
        if (!(fov > 0.0f && fov < 180.0f))
            throw UsageError(flag + " must be between 0 and 180 degrees");
        flags.camera.fov_y_degrees = fov;
    } else if (flag == "--near") {
        flags.camera.near = parse_number(flag, args.value(flag));
    } else if (flag == "--far") {
        flags.camera.far = parse_number(flag, args.value(flag));
    } else {
        return false;
    }
    return true;
}

// Walks the command line: --help prints `usage` (its "%COMMON%" replaced by the shared flags'
// lines) to stdout; the shared flags go into `flags` (whose width and height are the
// defaults); every other argument goes to own(arg, args), which returns false when it does not
// know it (or throws UsageError); then check() sees the whole (it may throw UsageError too).
// Returns the exit status to end with (0 after --help, 2 after bad usage, with the message on
// stderr), or nothing when the example should go on.
template <class Own, class Check>
std::optional<int> parse_example_args(int argc, char** argv, std::string usage, CommonFlags& flags,
                                      Own&& own, Check&& check) {
    usage.replace(usage.find("%COMMON%"), 8, kCommonHelp);
    const std::string size = std::to_string(flags.width) + "x" + std::to_string(flags.height);
    usage.replace(usage.find("%SIZE%"), 6, size);
    try {
        ArgCursor args(argc, argv);
        while (!args.done()) {
            const std::string arg = args.next();
            if (arg == "-h" || arg == "--help") {
                std::fputs(usage.c_str(), stdout);
                return 0;
            }
            if (parse_common_flag(arg, args, flags)) continue;
            if (!own(arg, args)) {
                if (!arg.empty() && arg[0] == '-') throw UsageError("unknown option '" + arg + "'");
                throw UsageError("unexpected argument '" + arg + "'");
            }
        }
        check();
    } catch (const UsageError& e) {
        const std::string program = argc > 0 ? argv[0] : "example";
        const std::string name = program.substr(program.find_last_of('/') + 1);
        std::fprintf(stderr, "%s: %s (see %s --help)\n", name.c_str(), e.what(), name.c_str());
        return 2;
    }
    return std::nullopt;
}

// The same, for an example without checks across its arguments.
template <class Own>
std::optional<int> parse_example_args(int argc, char** argv, std::string usage, CommonFlags& flags,
                                      Own&& own) {
    return parse_example_args(argc, argv, std::move(usage), flags, std::forward<Own>(own), [] {});
}

}  // namespace baryon::example
