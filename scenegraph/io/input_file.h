// How every loader reads a file, and the files it refers to (.bin buffers, .mtl libraries): the
// path is checked (it exists, it is not a folder, it is a regular file: a pipe or a device could
// block or never end), then read once into memory. Parsers are handed these bytes, never the path.
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <istream>
#include <optional>
#include <span>
#include <streambuf>
#include <string>
#include <string_view>

namespace baryon::scene {

// Why `path` cannot be read as an input file.
struct InputProblem {
    enum class Kind { missing, unknown_status, directory, not_regular };
    Kind kind;
    std::string detail;  // the system's words, for unknown_status
};

// Nothing when `path` is a regular file that exists.
std::optional<InputProblem> input_problem(const std::filesystem::path& path);

// Throws baryon::Error "`where`: cannot open (...)" when input_problem finds one.
void check_openable(const std::filesystem::path& path, const std::string& where);

// An input file, checked and opened; read() takes its bytes.
class InputFile {
  public:
    // Throws baryon::Error naming `where` when the file cannot be opened.
    InputFile(const std::filesystem::path& path, std::string where);

    std::uintmax_t size() const { return size_; }

    // The whole file. Throws baryon::Error {`where`, `failure`} when fewer than size() bytes
    // could be read.
    std::string read(const char* failure = "cannot read the whole file");
    // The same into `out`, which holds size() bytes: for a caller that owns its buffer.
    void read_into(std::span<char> out, const char* failure = "cannot read the whole file");

  private:
    std::string where_;
    std::ifstream in_;
    std::uintmax_t size_ = 0;
};

// InputFile(path, where).read().
std::string read_input_file(const std::filesystem::path& path, const std::string& where);

// A std::istream over bytes already in memory, for parsers that read streams; unlike
// std::istringstream it does not copy them. The bytes must outlive the stream.
class MemoryStream : public std::istream {
  public:
    explicit MemoryStream(std::string_view bytes) : std::istream(nullptr), buffer_(bytes) {
        rdbuf(&buffer_);
    }

  private:
    struct Buffer : std::streambuf {
        explicit Buffer(std::string_view bytes) {
            // std::streambuf's get area is of char*; it is only read.
            char* first = const_cast<char*>(bytes.data());
            setg(first, first, first + bytes.size());
        }
    };
    Buffer buffer_;
};

}  // namespace baryon::scene
