#include "raster/image.h"

#include <libdeflate.h>
#include <stb_image.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <system_error>
#include <thread>

#include "core/error.h"
#include "core/memory.h"
#include "raster/detail/deflate_join.h"
#include "raster/render_options.h"

namespace baryon::raster {

namespace {

// A PNG is the filtered rows as one zlib stream. One filter for every row, Sub (each byte minus
// the one three to its left), suits rendered images, runs of similar colours along a row, as well
// as trying all five per row does, at a fraction of the time; libdeflate compresses the whole
// buffer at once, several times faster than zlib or stb_image_write at a like size
// (README, "PNG output").
constexpr std::uint8_t kPngFilterSub = 1;
constexpr std::uint8_t kPngSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};

void put_u32(std::vector<std::uint8_t>& out, std::uint32_t v) {
    for (int shift = 24; shift >= 0; shift -= 8) out.push_back(std::uint8_t(v >> shift));
}

// Appends a chunk: length, type, data, and the CRC-32 of type and data.
void put_chunk(std::vector<std::uint8_t>& out, const char (&type)[5],
               std::span<const std::uint8_t> data) {
    put_u32(out, std::uint32_t(data.size()));
    const std::size_t start = out.size();
    out.insert(out.end(), type, type + 4);
    out.insert(out.end(), data.begin(), data.end());
    put_u32(out, std::uint32_t(libdeflate_crc32(0, &out[start], data.size() + 4)));
}

// One image row of `row` bytes as its filter type and the Sub-filtered bytes, row + 1 bytes. The
// buffers never overlap, which lets the loop be vectorised.
void sub_filter_row(const std::uint8_t* __restrict in, std::uint8_t* __restrict out,
                    std::size_t row) {
    out[0] = kPngFilterSub;
    std::copy_n(in, 3, out + 1);
    for (std::size_t i = 3; i < row; ++i) out[1 + i] = std::uint8_t(in[i] - in[i - 3]);
}

// One compressor per level and thread, made once: making one costs more than encoding a
// thumbnail.
libdeflate_compressor* compressor_for(int level) {
    struct Compressors {
        libdeflate_compressor* at[kMaxPngLevel + 1] = {};
        ~Compressors() {
            for (libdeflate_compressor* c : at)
                if (c) libdeflate_free_compressor(c);
        }
    };
    thread_local Compressors compressors;
    libdeflate_compressor*& c = compressors.at[level];
    if (!c) c = libdeflate_alloc_compressor(level);
    if (!c) throw Error("PNG encoding: cannot make a compressor (out of memory)");
    return c;
}

// One zlib stream of `size` bytes, compressed whole.
std::vector<std::uint8_t> whole_zlib_stream(const std::uint8_t* data, std::size_t size, int level) {
    libdeflate_compressor* compressor = compressor_for(level);
    const std::size_t bound = libdeflate_zlib_compress_bound(compressor, size);
    // Written only as far as the compressed size: plain pages, faulted as they are reached.
    const auto stream = std::make_unique_for_overwrite<std::uint8_t[]>(bound);
    const std::size_t compressed =
        libdeflate_zlib_compress(compressor, data, size, stream.get(), bound);
    if (compressed == 0) throw Error("PNG encoding failed");
    return std::vector<std::uint8_t>(stream.get(), stream.get() + compressed);
}

// A band of the filtered rows compressed as raw DEFLATE into its part of a shared buffer, and
// where its final block lies.
struct CompressedBand {
    std::uint8_t* bytes = nullptr;
    std::size_t bound = 0, size = 0;
    detail::FinalBlock final;
    bool joinable = false;
};

void compress_band(const std::uint8_t* data, std::size_t size, int level, bool last,
                   CompressedBand& band) {
    band.size =
        libdeflate_deflate_compress(compressor_for(level), data, size, band.bytes, band.bound);
    // The last band ends the stream as it is; every other one is joined to the next.
    band.joinable = band.size != 0 && (last || detail::find_final_block(
                                                   std::span(band.bytes, band.size), band.final));
}

int png_threads() {
    return std::max(1, int(std::thread::hardware_concurrency()));
}

}  // namespace

std::vector<std::uint8_t> detail::zlib_stream(const std::uint8_t* data, std::size_t size,
                                              std::size_t row, int level, int threads) {
    // Bands of whole rows, at least kMinPngBand bytes each: their number depends on the size
    // alone, so the file is the same whatever the thread count.
    const std::size_t rows = size / row;
    const std::size_t bands = std::clamp<std::size_t>(size / kMinPngBand, 1, kMaxPngBands);
    if (bands == 1) return whole_zlib_stream(data, size, level);
    std::vector<CompressedBand> compressed(bands);
    const auto band_rows = [&](std::size_t b) { return rows * b / bands; };
    const auto band_size = [&](std::size_t b) { return (band_rows(b + 1) - band_rows(b)) * row; };
    // One buffer for every band's output, each written only as far as its compressed size: plain
    // pages, faulted as they are reached (huge ones would each be cleared and kept whole).
    libdeflate_compressor* sizing = compressor_for(level);
    std::size_t bounds = 0;
    for (std::size_t b = 0; b < bands; ++b) {
        compressed[b].bound = libdeflate_deflate_compress_bound(sizing, band_size(b));
        bounds += compressed[b].bound;
    }
    const auto output = std::make_unique_for_overwrite<std::uint8_t[]>(bounds);
    for (std::size_t b = 0, at = 0; b < bands; at += compressed[b++].bound)
        compressed[b].bytes = output.get() + at;
    const auto run = [&](std::size_t first, std::size_t step) {
        for (std::size_t b = first; b < bands; b += step)
            compress_band(data + band_rows(b) * row, band_size(b), level, b + 1 == bands,
                          compressed[b]);
    };
    const std::size_t workers = std::min<std::size_t>(std::max(threads, 1), bands) - 1;
    {
        // A compressor failing to allocate throws; the workers' bands then stay unjoinable.
        std::vector<std::jthread> pool;
        for (std::size_t w = 1; w <= workers; ++w)
            pool.emplace_back([&, w] {
                try {
                    run(w, workers + 1);
                } catch (const Error&) {
                }
            });
        run(0, workers + 1);
    }
    std::size_t total = 0;
    for (const CompressedBand& band : compressed) {
        if (!band.joinable) return whole_zlib_stream(data, size, level);
        total += band.size + 5;
    }
    // The zlib header libdeflate writes for this level (RFC 1950: deflate with a 32 KiB window,
    // the level's class, the check bits), the joined bands, and the Adler-32 of all the data.
    std::vector<std::uint8_t> stream;
    reserve_for_writing(stream, total + 6);
    const int level_class = level < 2 ? 0 : level < 6 ? 1 : level == 6 ? 2 : 3;
    const unsigned header = 0x78u << 8 | unsigned(level_class) << 6;
    stream.push_back(0x78);
    stream.push_back(std::uint8_t((header | ((31 - header % 31) % 31)) & 0xff));
    for (std::size_t b = 0; b < bands; ++b) {
        const CompressedBand& band = compressed[b];
        const std::span<const std::uint8_t> bytes(band.bytes, band.size);
        if (b + 1 < bands)
            detail::append_continued(stream, bytes, band.final);
        else
            stream.insert(stream.end(), bytes.begin(), bytes.end());
    }
    put_u32(stream, libdeflate_adler32(1, data, size));
    return stream;
}

Image magnify(const Image& image, int factor) {
    if (factor < 1 || std::int64_t(image.width) * factor > kMaxImageDimension ||
        std::int64_t(image.height) * factor > kMaxImageDimension)
        throw Error("magnify: " + std::to_string(image.width) + "x" + std::to_string(image.height) +
                    " by " + std::to_string(factor) + " is outside 1x1 .. " +
                    std::to_string(kMaxImageDimension) + "x" + std::to_string(kMaxImageDimension));
    Image out(image.width * factor, image.height * factor);
    out.encoding = image.encoding;
    for (int y = 0; y < out.height; ++y) {
        std::uint8_t* row = out.at(0, y);
        for (int x = 0; x < image.width; ++x)
            for (int i = 0; i < factor; ++i)
                std::copy_n(image.at(x, y / factor), 3, row + (std::size_t(x) * factor + i) * 3);
    }
    return out;
}

std::vector<std::uint8_t> encode_png(const Image& image, int level, int threads) {
    if (image.width <= 0 || image.height <= 0) throw Error("cannot encode an empty image as PNG");
    if (level < 0 || level > kMaxPngLevel)
        throw Error("PNG encoding: level " + std::to_string(level) + " is outside 0.." +
                    std::to_string(kMaxPngLevel));
    // The filtered rows are fresh memory on every call, written before they are read: left
    // uninitialised, and in whole huge pages (allocate_for_writing()), so that their first writes
    // fault a few times instead of once per 4 KiB (which on a thumbnail took as long as the
    // compression).
    const std::size_t row = std::size_t(image.width) * 3;
    const std::size_t filtered_size = (row + 1) * std::size_t(image.height);
    const auto filtered = buffer_for_writing<std::uint8_t>(filtered_size);
    for (int y = 0; y < image.height; ++y)
        sub_filter_row(image.at(0, y), &filtered[(row + 1) * std::size_t(y)], row);
    const std::vector<std::uint8_t> stream = detail::zlib_stream(
        filtered.get(), filtered_size, row + 1, level, threads > 0 ? threads : png_threads());
    std::vector<std::uint8_t> bytes(std::begin(kPngSignature), std::end(kPngSignature));
    bytes.reserve(stream.size() + 64);
    std::vector<std::uint8_t> header;
    put_u32(header, std::uint32_t(image.width));
    put_u32(header, std::uint32_t(image.height));
    // 8 bits per channel, RGB, deflate, adaptive filtering, no interlacing.
    for (const int b : {8, 2, 0, 0, 0}) header.push_back(std::uint8_t(b));
    put_chunk(bytes, "IHDR", header);
    put_chunk(bytes, "IDAT", stream);
    put_chunk(bytes, "IEND", {});
    return bytes;
}

namespace {

std::uint32_t big_endian_u32(const std::uint8_t* p) {
    return std::uint32_t(p[0]) << 24 | std::uint32_t(p[1]) << 16 | std::uint32_t(p[2]) << 8 | p[3];
}

}  // namespace

// Walks the chunks up to IEND. A chunk that runs past the end of the file makes it unreadable
// (IEND cannot follow), and is refused here: stb_image would first allocate the length the chunk
// claims, up to 4 GiB, for a file of a few bytes. Returns the file without its empty IDAT
// chunks, or an empty vector when it has none: stb_image copies the data of the first IDAT
// chunk into a buffer it has not allocated yet when that chunk is empty (memcpy to a null
// pointer: undefined behaviour), and an empty chunk holds no image data.
std::vector<std::uint8_t> detail::checked_png_chunks(std::span<const std::uint8_t> png,
                                                     const std::string& where, bool* saw_end) {
    if (saw_end) *saw_end = false;
    std::vector<std::size_t> empty;  // offsets of the empty IDAT chunks
    std::size_t at = 8;
    while (at < png.size()) {
        if (png.size() - at < 12)
            throw Error(where + ": cannot read image: truncated PNG (a chunk at byte " +
                        std::to_string(at) + " is cut short)");
        const std::uint32_t length = big_endian_u32(&png[at]);
        const std::string type(reinterpret_cast<const char*>(&png[at + 4]), 4);
        if (length > png.size() - at - 12)
            throw Error(where + ": cannot read image: truncated PNG (chunk " + std::to_string(at) +
                        " claims " + std::to_string(length) + " bytes, " +
                        std::to_string(png.size() - at - 12) + " follow)");
        if (length == 0 && type == "IDAT") empty.push_back(at);
        at += 12 + std::size_t(length);
        if (type == "IEND") {
            if (saw_end) *saw_end = true;
            break;
        }
    }
    if (empty.empty()) return {};
    std::vector<std::uint8_t> out;
    out.reserve(png.size() - 12 * empty.size());
    std::size_t from = 0;
    for (const std::size_t chunk : empty) {
        out.insert(out.end(), png.begin() + from, png.begin() + chunk);
        from = chunk + 12;
    }
    out.insert(out.end(), png.begin() + from, png.end());
    return out;
}

bool is_whole_png(const std::filesystem::path& path) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) return false;
    try {
        read_png(path);
        return true;
    } catch (const Error&) {
        return false;
    }
}

Image decode_png(std::span<const std::uint8_t> bytes, const std::string& where) {
    // stb_image takes the length as an int.
    if (bytes.size() > std::size_t(std::numeric_limits<int>::max()))
        throw Error(where + ": cannot read image: the file is larger than 2 GiB");
    // PNG only, although stb_image reads more: its other decoders accept files far shorter than
    // the image they claim (a 66-byte TGA header makes an 8224 x 8224 image of zeros), and
    // goldens and renders are PNGs.
    if (bytes.size() < sizeof kPngSignature ||
        std::memcmp(bytes.data(), kPngSignature, sizeof kPngSignature) != 0)
        throw Error(where + ": cannot read image: not a PNG file");
    const std::vector<std::uint8_t> cleaned = detail::checked_png_chunks(bytes, where);
    if (!cleaned.empty()) bytes = cleaned;
    const int length = static_cast<int>(bytes.size());
    // The size from the header first, so that a file claiming a huge image is refused before
    // stb_image allocates for it.
    int w = 0, h = 0, channels = 0;
    if (!stbi_info_from_memory(bytes.data(), length, &w, &h, &channels))
        throw Error(where + ": cannot read image: " + stbi_failure_reason());
    const auto size_in_range = [&] {
        return w > 0 && h > 0 && w <= kMaxImageDimension && h <= kMaxImageDimension;
    };
    if (!size_in_range())
        throw Error(where + ": cannot read image: its size " + std::to_string(w) + "x" +
                    std::to_string(h) + " is outside 1.." + std::to_string(kMaxImageDimension) +
                    " in width or height");
    unsigned char* data = stbi_load_from_memory(bytes.data(), length, &w, &h, &channels, 3);
    if (!data) throw Error(where + ": cannot read image: " + stbi_failure_reason());
    // The decoder's own size, checked again: the header pass and the decoder are separate code.
    if (!size_in_range()) {
        stbi_image_free(data);
        throw Error(where + ": cannot read image: the decoder reports a size of " +
                    std::to_string(w) + "x" + std::to_string(h));
    }
    Image image(w, h);
    std::memcpy(image.pixels.data(), data, image.pixels.size());
    stbi_image_free(data);
    return image;
}

Image read_png(const std::filesystem::path& path) {
    const std::string where = path.string();
    std::error_code ec;
    const std::filesystem::file_status status = std::filesystem::status(path, ec);
    if (status.type() == std::filesystem::file_type::not_found)
        throw Error(where + ": cannot read image: no such file");
    if (std::filesystem::is_directory(status))
        throw Error(where + ": cannot read image: it is a directory");
    // A pipe or a device could block or never end; images are files.
    if (!std::filesystem::is_regular_file(status))
        throw Error(where + ": cannot read image: not a regular file");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(where + ": cannot read image: " + std::strerror(errno));
    const std::vector<std::uint8_t> bytes{std::istreambuf_iterator<char>(in),
                                          std::istreambuf_iterator<char>()};
    if (in.bad()) throw Error(where + ": cannot read image: read error");
    return decode_png(bytes, where);
}

// ---- writing -----------------------------------------------------------------------------------

PngOutput::PngOutput(std::filesystem::path path, int level, int threads)
    : file_(std::move(path)), level_(level), threads_(threads) {}

void PngOutput::commit(const Image& image) {
    std::vector<std::uint8_t> bytes;
    try {
        bytes = encode_png(image, level_, threads_);
    } catch (...) {
        file_.discard();
        throw;
    }
    file_.append(bytes);
    file_.commit();
}

void write_png(const Image& image, const std::filesystem::path& path, int level) {
    PngOutput(path, level).commit(image);
}

}  // namespace baryon::raster
