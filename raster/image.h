// An 8-bit RGB image, row 0 at the top, and its PNG file.
#pragma once

#include <cstdint>
#include <filesystem>
#include <glm/vec3.hpp>
#include <span>
#include <string>
#include <vector>

#include "core/memory.h"
#include "core/output_file.h"
#include "raster/color_space.h"

namespace baryon::raster {

struct Image {
    int width = 0;
    int height = 0;
    // The bytes' container: a std::vector whose block, from 2 MiB up, lies in whole huge pages
    // (PageAllocator), which makes a fresh frame's first writes several times cheaper.
    using Pixels = std::vector<std::uint8_t, PageAllocator<std::uint8_t>>;
    Pixels pixels;  // width * height * 3, row-major from the top
    // How the bytes encode linear colour: what draws over the image (overlays) decodes, blends
    // in linear light and encodes again. compare() and PNG files see the bytes only.
    ColorSpace encoding = ColorSpace::linear;

    Image() = default;
    Image(int w, int h) : width(w), height(h) {
        pixels.resize(std::size_t(w) * std::size_t(h) * 3);
    }

    std::uint8_t* at(int x, int y) { return &pixels[(std::size_t(y) * width + x) * 3]; }
    const std::uint8_t* at(int x, int y) const { return &pixels[(std::size_t(y) * width + x) * 3]; }
    glm::vec3 color(int x, int y) const {
        const std::uint8_t* p = at(x, y);
        return glm::vec3(p[0], p[1], p[2]) / 255.0f;
    }
};

// The image `factor` times as wide and as tall, each pixel a factor x factor block (nearest
// neighbour, no smoothing): single pixels become visible on a slide. Throws baryon::Error for a
// factor below 1 or a result larger than kMaxImageDimension.
Image magnify(const Image& image, int factor);

// PNG compression levels, libdeflate's 0 (stored) to 9. The default is 2: on rendered images it
// is both faster and smaller than 1, whose different match finder pays off only on other data;
// higher levels make smaller files, slower (README, "PNG output").
constexpr int kDefaultPngLevel = 2;
constexpr int kMaxPngLevel = 9;

// Encodes the image as PNG into memory (8-bit RGB, every row Sub-filtered), an image of 2 MiB
// and more in bands on up to `threads` threads (0: one per hardware thread; the file is the
// same for any number). Throws baryon::Error for an empty image or a level outside
// 0..kMaxPngLevel.
std::vector<std::uint8_t> encode_png(const Image& image, int level = kDefaultPngLevel,
                                     int threads = 0);

// Reads a PNG (any bit depth, palette, grey or alpha, which is dropped) as 8-bit RGB. Throws
// baryon::Error naming the path for anything else, also for other image formats and for images
// wider or taller than kMaxImageDimension (checked before decoding).
Image read_png(const std::filesystem::path& path);
// Whether `path` is a regular file that read_png() reads: the output an earlier run finished
// (--resume of sequences and batches).
bool is_whole_png(const std::filesystem::path& path);
// The same for a file already in memory; `where` names it in messages.
Image decode_png(std::span<const std::uint8_t> bytes, const std::string& where);

namespace detail {
// The zlib stream of a PNG's filtered rows, `size` bytes in rows of `row`: compressed whole, or,
// from two bands up, in bands of whole rows (kMinPngBand bytes or more, kMaxPngBands at most)
// compressed on up to `threads` threads and joined into one stream (raster/detail/deflate_join.h).
// The bytes depend on the data and the level alone, not on the threads.
constexpr std::size_t kMinPngBand = std::size_t{1} << 20;
constexpr std::size_t kMaxPngBands = 16;
std::vector<std::uint8_t> zlib_stream(const std::uint8_t* data, std::size_t size, std::size_t row,
                                      int level, int threads);

// The checks decode_png() makes of a PNG's chunks before stb_image sees them, for other readers
// of PNGs (textures): a chunk running past the end of the file is refused (Error naming
// `where`), since stb_image would first allocate the length it claims. Returns the file without
// its empty IDAT chunks (stb_image mishandles them), or an empty vector when it has none.
// `saw_end`, when given, says whether an IEND chunk ends the walk.
std::vector<std::uint8_t> checked_png_chunks(std::span<const std::uint8_t> png,
                                             const std::string& where, bool* saw_end = nullptr);
}  // namespace detail

// A PNG file that appears at its path whole or not at all: an OutputFile (see there) that
// commit() encodes the image into.
class PngOutput {
  public:
    // Throws baryon::Error naming the path when the folder is missing, the target is a folder,
    // or the temporary file cannot be created. `level`, `threads`: encode_png()'s.
    explicit PngOutput(std::filesystem::path path, int level = kDefaultPngLevel, int threads = 0);

    // Throws baryon::Error naming the path when writing fails (a full disk, a file size limit)
    // or the rename does; the temporary file is removed first. At most once.
    void commit(const Image& image);

    const std::filesystem::path& path() const { return file_.path(); }
    const std::filesystem::path& temporary_path() const { return file_.temporary_path(); }

  private:
    OutputFile file_;
    int level_;
    int threads_;
};

// PngOutput(path).commit(image): the PNG written to a temporary file beside `path` and renamed
// into place, so a failure never leaves a partial or stale file behind.
void write_png(const Image& image, const std::filesystem::path& path, int level = kDefaultPngLevel);

}  // namespace baryon::raster
