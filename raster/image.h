// An 8-bit RGB image, row 0 at the top, and its PNG file.
#pragma once

#include <cstdint>
#include <filesystem>
#include <glm/vec3.hpp>
#include <span>
#include <string>
#include <vector>

#include "raster/memory.h"

namespace baryon::raster {

struct Image {
    int width = 0;
    int height = 0;
    std::vector<std::uint8_t> pixels;  // width * height * 3, row-major from the top

    Image() = default;
    Image(int w, int h) : width(w), height(h) {
        resize_for_writing(pixels, std::size_t(w) * std::size_t(h) * 3);
    }

    std::uint8_t* at(int x, int y) { return &pixels[(std::size_t(y) * width + x) * 3]; }
    const std::uint8_t* at(int x, int y) const { return &pixels[(std::size_t(y) * width + x) * 3]; }
    glm::vec3 color(int x, int y) const {
        const std::uint8_t* p = at(x, y);
        return glm::vec3(p[0], p[1], p[2]) / 255.0f;
    }
};

// A linear colour component as a byte: value * 255, rounded, clamped (NaN becomes 0).
inline std::uint8_t to_byte(float v) {
    if (!(v > 0.0f)) return 0;
    if (v >= 1.0f) return 255;
    return static_cast<std::uint8_t>(v * 255.0f + 0.5f);
}

// The image `factor` times as wide and as tall, each pixel a factor x factor block (nearest
// neighbour, no smoothing): single pixels become visible on a slide. Throws baryon::Error for a
// factor below 1 or a result larger than kMaxImageDimension.
Image magnify(const Image& image, int factor);

// Encodes the image as PNG into memory.
std::vector<std::uint8_t> encode_png(const Image& image);

// Reads a PNG (any bit depth, palette, grey or alpha, which is dropped) as 8-bit RGB. Throws
// baryon::Error naming the path for anything else, also for other image formats and for images
// wider or taller than kMaxImageDimension (checked before decoding).
Image read_png(const std::filesystem::path& path);
// The same for a file already in memory; `where` names it in messages.
Image decode_png(std::span<const std::uint8_t> bytes, const std::string& where);

// A PNG file that appears at its path whole or not at all. The constructor creates a temporary
// file beside the target at once (so a missing or unwritable folder is reported before any long
// work); commit() writes the PNG into it, flushes it to disk and renames it over the target.
// Until then the target is untouched: an exception, a destructor that runs before commit(), or
// SIGINT/SIGTERM/SIGHUP with remove_partial_outputs_on_signals() installed, removes the
// temporary file and leaves whatever was at the target before.
class PngOutput {
  public:
    // Throws baryon::Error naming the path when the folder is missing, the target is a folder,
    // or the temporary file cannot be created.
    explicit PngOutput(std::filesystem::path path);
    ~PngOutput();
    PngOutput(const PngOutput&) = delete;
    PngOutput& operator=(const PngOutput&) = delete;

    // Throws baryon::Error naming the path when writing fails (a full disk, a file size limit)
    // or the rename does; the temporary file is removed first. At most once.
    void commit(const Image& image);

    const std::filesystem::path& path() const { return path_; }
    const std::filesystem::path& temporary_path() const { return temp_; }

  private:
    void discard() noexcept;

    std::filesystem::path path_;
    std::filesystem::path temp_;
    int fd_ = -1;
    int slot_ = -1;  // the entry that lets a signal handler find temp_, or -1
    bool done_ = false;
};

// PngOutput(path).commit(image): the PNG written to a temporary file beside `path` and renamed
// into place, so a failure never leaves a partial or stale file behind.
void write_png(const Image& image, const std::filesystem::path& path);

// Installs handlers for SIGINT, SIGTERM and SIGHUP (unless the signal is ignored, as under
// nohup) that remove the temporary file of every PngOutput not yet committed and then end the
// process by the same signal, so the caller sees the usual status (130 for SIGINT, 143 for
// SIGTERM). For programs; the library never installs handlers by itself.
void remove_partial_outputs_on_signals();

}  // namespace baryon::raster
