#include "raster/texture.h"

#include <stb_image.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <system_error>
#include <utility>

#include "core/error.h"
#include "core/memory.h"
#include "raster/color_space.h"
#include "raster/image.h"

namespace baryon::raster {

// ---- UvTransform -----------------------------------------------------------------------------

glm::vec2 UvTransform::apply(glm::vec2 uv) const {
    // KHR_texture_transform: T * R * S with R = [cos sin; -sin cos] as the extension writes it
    // (its example, offset (0, 1), rotation pi/2, scale 0.5, must map [0,1]^2 onto the lower left
    // quadrant, which only this reading does). Evaluated in this order, always, so that every
    // caller gets the same bits.
    const float c = std::cos(rotation), s = std::sin(rotation);
    const float su = scale.x * uv.x, sv = scale.y * uv.y;
    return {(c * su + s * sv) + offset.x, (c * sv - s * su) + offset.y};
}

// ---- Texture and its mip chain ------------------------------------------------------------------

int mip_level_count(int width, int height) {
    int side = std::max(width, height), count = 1;
    while (side > 1) side /= 2, ++count;
    return count;
}

std::uint64_t mip_chain_bytes(int width, int height) {
    std::uint64_t bytes = 0;
    std::uint64_t w = std::uint64_t(std::max(width, 1)), h = std::uint64_t(std::max(height, 1));
    for (;;) {
        bytes += w * h * sizeof(glm::vec4);
        if (w == 1 && h == 1) break;
        w = std::max<std::uint64_t>(w / 2, 1);
        h = std::max<std::uint64_t>(h / 2, 1);
    }
    return bytes;
}

Texture::Texture(std::string name, TextureLevel base) : name_(std::move(name)) {
    if (base.width < 1 || base.height < 1 || base.width > kMaxTextureSize ||
        base.height > kMaxTextureSize)
        throw Error(name_ + ": a texture of " + std::to_string(base.width) + "x" +
                    std::to_string(base.height) + " texels (1.." + std::to_string(kMaxTextureSize) +
                    " per side)");
    if (base.texels.size() != std::size_t(base.width) * std::size_t(base.height))
        throw Error(name_ + ": " + std::to_string(base.texels.size()) + " texels for a " +
                    std::to_string(base.width) + "x" + std::to_string(base.height) + " texture");
    levels_.reserve(std::size_t(mip_level_count(base.width, base.height)));
    levels_.push_back(std::move(base));
}

namespace {

// The weights of the source texels 2i, 2i + 1, 2i + 2 that make texel i of a side of `to`
// texels from a side of `from`: the box over the source interval [i from/to, (i+1) from/to).
// Even `from` (and from = to = 1): two halves (or a copy); odd from = 2m + 1: (m - i, m, i + 1)
// / (2m + 1).
struct Taps {
    float w[3];
    int count;
};
Taps box_taps(int from, int to, int i) {
    if (from == to) return {{1.0f, 0.0f, 0.0f}, 1};
    if (from % 2 == 0) return {{0.5f, 0.5f, 0.0f}, 2};
    const float n = float(from);
    return {{float(to - i) / n, float(to) / n, float(i + 1) / n}, 3};
}

TextureLevel half_level(const TextureLevel& from) {
    TextureLevel to;
    to.width = std::max(from.width / 2, 1);
    to.height = std::max(from.height / 2, 1);
    to.texels.resize(std::size_t(to.width) * std::size_t(to.height));
    const int step_x = from.width == to.width ? 1 : 2, step_y = from.height == to.height ? 1 : 2;
    for (int y = 0; y < to.height; ++y) {
        const Taps ty = box_taps(from.height, to.height, y);
        for (int x = 0; x < to.width; ++x) {
            const Taps tx = box_taps(from.width, to.width, x);
            glm::vec4 sum(0.0f);
            for (int b = 0; b < ty.count; ++b)
                for (int a = 0; a < tx.count; ++a)
                    sum += from.at(x * step_x + a, y * step_y + b) * (tx.w[a] * ty.w[b]);
            to.texels[std::size_t(y) * std::size_t(to.width) + std::size_t(x)] = sum;
        }
    }
    return to;
}

}  // namespace

const std::vector<TextureLevel>& Texture::levels() const {
    std::call_once(mips_once_, [this] {
        const std::size_t count = std::size_t(mip_level_count(width(), height()));
        while (levels_.size() < count) {
            TextureLevel next = half_level(levels_.back());
            levels_.push_back(std::move(next));
        }
    });
    return levels_;
}

std::uint64_t Texture::memory_bytes() const {
    return mip_chain_bytes(width(), height());
}

// ---- Decoding ---------------------------------------------------------------------------------

namespace {

constexpr std::uint8_t kPngSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};

bool is_png(std::span<const std::uint8_t> b) {
    return b.size() >= 8 && std::memcmp(b.data(), kPngSignature, 8) == 0;
}
bool is_jpeg(std::span<const std::uint8_t> b) {
    return b.size() >= 3 && b[0] == 0xFF && b[1] == 0xD8 && b[2] == 0xFF;
}

std::uint32_t big_endian(const std::uint8_t* p, int n) {
    std::uint32_t v = 0;
    for (int i = 0; i < n; ++i) v = v << 8 | p[i];
    return v;
}

// The Huffman tables of a DHT segment: each a class and index byte, 16 code counts and that many
// symbols. stb_image 2.27 does not check that the counts add up to at most 256 and writes past
// its table when they do not (a fuzz finding), so that is checked here, with the rest.
// Each table it defines sets bit (class * 4 + index) of `defined`.
std::string huffman_tables_problem(std::span<const std::uint8_t> d, unsigned& defined) {
    std::size_t at = 0;
    while (at < d.size()) {
        if (d.size() - at < 17) return "corrupt JPEG (a Huffman table is cut short)";
        if ((d[at] >> 4) > 1 || (d[at] & 15) > 3)
            return "corrupt JPEG (a Huffman table of class " + std::to_string(d[at] >> 4) +
                   " and index " + std::to_string(d[at] & 15) + ")";
        defined |= 1u << ((d[at] >> 4) * 4 + (d[at] & 15));
        std::size_t codes = 0;
        for (int i = 1; i <= 16; ++i) codes += d[at + std::size_t(i)];
        if (codes > 256)
            return "corrupt JPEG (a Huffman table of " + std::to_string(codes) +
                   " codes; at most 256)";
        at += 17;
        if (codes > d.size() - at) return "corrupt JPEG (a Huffman table is cut short)";
        at += codes;
    }
    return {};
}

// A scan header (SOS): every Huffman table its components use must have been defined by a DHT
// segment before it; stb_image 2.27 decodes with the empty table otherwise and stops on an
// assertion (a fuzz finding). A DC table is used unless the scan holds AC coefficients only
// (spectral start > 0) or refines DC bits (successive approximation high > 0); an AC table
// when the scan holds AC coefficients (spectral end > 0).
std::string scan_tables_problem(std::span<const std::uint8_t> d, unsigned defined) {
    if (d.empty() || d.size() < 1 + std::size_t(d[0]) * 2 + 3)
        return "corrupt JPEG (a scan header is cut short)";
    const std::size_t components = d[0];
    const std::uint8_t start = d[1 + components * 2], end = d[2 + components * 2],
                       approximation_high = d[3 + components * 2] >> 4;
    const bool uses_dc = start == 0 && approximation_high == 0, uses_ac = end > 0;
    for (std::size_t c = 0; c < components; ++c) {
        const int dc = d[2 + c * 2] >> 4, ac = d[2 + c * 2] & 15;
        if (uses_dc && (dc > 3 || !(defined & (1u << dc))))
            return "corrupt JPEG (a scan uses DC Huffman table " + std::to_string(dc) +
                   ", which no DHT segment before it defines)";
        if (uses_ac && (ac > 3 || !(defined & (1u << (4 + ac)))))
            return "corrupt JPEG (a scan uses AC Huffman table " + std::to_string(ac) +
                   ", which no DHT segment before it defines)";
    }
    return {};
}

// stb_image decodes a JPEG whose entropy-coded data stops short as if the rest were zeros, so a
// truncated file would pass for a whole one. Walks the markers: every segment must fit in the
// file, and an end-of-image marker must follow the image data. Returns the problem, or "".
std::string jpeg_structure_problem(std::span<const std::uint8_t> b) {
    std::size_t at = 2;  // past SOI
    bool seen_scan = false;
    unsigned huffman_defined = 0;  // huffman_tables_problem()'s bits
    while (true) {
        if (at >= b.size() || b[at] != 0xFF)
            return at >= b.size()
                       ? "truncated JPEG (it ends before its end-of-image marker)"
                       : "not a JPEG image (no marker at byte " + std::to_string(at) + ")";
        while (at < b.size() && b[at] == 0xFF) ++at;  // fill bytes
        if (at >= b.size()) return "truncated JPEG (it ends inside a marker)";
        const std::uint8_t marker = b[at++];
        if (marker == 0xD9) {
            if (!seen_scan) return "a JPEG without image data (end-of-image before any scan)";
            return {};
        }
        if (marker == 0x01 || (marker >= 0xD0 && marker <= 0xD7)) continue;  // no length
        if (b.size() - at < 2) return "truncated JPEG (a segment header is cut short)";
        const std::size_t length = big_endian(&b[at], 2);
        if (length < 2 || length > b.size() - at)
            return "truncated JPEG (a segment at byte " + std::to_string(at - 2) + " claims " +
                   std::to_string(length) + " bytes, " + std::to_string(b.size() - at) + " follow)";
        if (marker == 0xC4)
            if (std::string problem =
                    huffman_tables_problem(b.subspan(at + 2, length - 2), huffman_defined);
                !problem.empty())
                return problem;
        if (marker == 0xDA)
            if (std::string problem =
                    scan_tables_problem(b.subspan(at + 2, length - 2), huffman_defined);
                !problem.empty())
                return problem;
        at += length;
        if (marker != 0xDA) continue;
        // Entropy-coded data: a 0xFF in it is followed by 0x00 (a stuffed byte) or a restart
        // marker; any other marker ends the scan.
        seen_scan = true;
        while (true) {
            if (at >= b.size()) return "truncated JPEG (the image data is cut short)";
            if (b[at] != 0xFF) {
                ++at;
                continue;
            }
            if (at + 1 >= b.size()) return "truncated JPEG (the image data is cut short)";
            const std::uint8_t next = b[at + 1];
            if (next == 0x00 || (next >= 0xD0 && next <= 0xD7) || next == 0xFF) {
                at += next == 0xFF ? 1 : 2;
                continue;
            }
            break;  // a marker: back to the segment walk
        }
    }
}

// Whether `file_bytes` can hold a w x h image at all, so that a small file declaring a large
// image (a decompression bomb, or a truncated file) is refused before stb_image allocates and
// fills it. Deflate expands at most 1032:1 (a 258-byte match in 2 bits), and a PNG's raw data has
// at least h (1 + ceil(w * bits per pixel / 8)) bytes. Every 8 x 8 block of a JPEG's first
// component costs at least one bit (its DC Huffman code, in baseline and progressive files).
bool could_hold(std::span<const std::uint8_t> b, bool png, std::uint64_t w, std::uint64_t h) {
    const std::uint64_t n = b.size();
    if (png) {
        // IHDR comes first: bit depth at byte 24, colour type at 25.
        if (n < 33) return false;
        const std::uint64_t depth = b[24];
        const std::uint64_t channels = b[25] == 0 || b[25] == 3 ? 1
                                       : b[25] == 2             ? 3
                                       : b[25] == 4             ? 2
                                                                : 4;
        const std::uint64_t raw =
            h * (1 + (w * channels * std::max<std::uint64_t>(depth, 1) + 7) / 8);
        return raw <= 1032 * n + 1032;
    }
    const std::uint64_t blocks = ((w + 7) / 8) * ((h + 7) / 8);
    return blocks <= 8 * n;
}

std::string with_origin(const std::string& name, std::string_view origin) {
    return origin.empty() ? name : name + " (" + std::string(origin) + ")";
}

// The decoded RGBA channels as linear texels: colour through the sRGB curve, alpha as it is.
TextureLevel linear_level_8(const unsigned char* p, int w, int h) {
    TextureLevel level;
    level.width = w, level.height = h;
    level.texels.resize(std::size_t(w) * std::size_t(h));
    for (std::size_t i = 0; i < level.texels.size(); ++i, p += 4)
        level.texels[i] = {linear_from_srgb_byte(p[0]), linear_from_srgb_byte(p[1]),
                           linear_from_srgb_byte(p[2]), float(p[3]) / 255.0f};
    return level;
}
TextureLevel linear_level_16(const std::uint16_t* p, int w, int h) {
    // Sixty-five thousand curve evaluations are cheaper than one per channel of a large image.
    std::vector<float> decoded(65536);
    for (std::size_t v = 0; v < decoded.size(); ++v)
        decoded[v] = float(linear_from_srgb(double(v) / 65535.0));
    TextureLevel level;
    level.width = w, level.height = h;
    level.texels.resize(std::size_t(w) * std::size_t(h));
    for (std::size_t i = 0; i < level.texels.size(); ++i, p += 4)
        level.texels[i] = {decoded[p[0]], decoded[p[1]], decoded[p[2]], float(p[3]) / 65535.0f};
    return level;
}

std::vector<std::uint8_t> read_file(const std::filesystem::path& path, const std::string& where) {
    std::error_code ec;
    const std::filesystem::file_status status = std::filesystem::status(path, ec);
    if (status.type() == std::filesystem::file_type::not_found)
        throw Error(where + ": cannot read texture: no such file");
    if (std::filesystem::is_directory(status))
        throw Error(where + ": cannot read texture: it is a directory");
    // A pipe or a device could block or never end; images are files.
    if (!std::filesystem::is_regular_file(status))
        throw Error(where + ": cannot read texture: not a regular file");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(where + ": cannot read texture: " + std::strerror(errno));
    std::vector<std::uint8_t> bytes{std::istreambuf_iterator<char>(in),
                                    std::istreambuf_iterator<char>()};
    if (in.bad()) throw Error(where + ": cannot read texture: read error");
    return bytes;
}

// "builtin:checker:N" -> N, or 0 when the spec is not exactly that with 1 <= N <= 256.
int checker_count(std::string_view spec) {
    constexpr std::string_view prefix = "builtin:checker:";
    if (spec.substr(0, prefix.size()) != prefix) return 0;
    const std::string_view digits = spec.substr(prefix.size());
    if (digits.empty() || digits.size() > 3 || digits[0] == '0') return 0;
    int n = 0;
    for (const char c : digits) {
        if (c < '0' || c > '9') return 0;
        n = n * 10 + (c - '0');
    }
    return n <= 256 ? n : 0;
}

}  // namespace

TextureCache::TextureCache(std::uint64_t memory_limit)
    : memory_limit_(resolve_memory_limit(memory_limit)) {}

void TextureCache::reserve(std::uint64_t bytes, const std::string& where) {
    if (bytes > memory_limit_ || bytes_used_ > memory_limit_ - bytes)
        throw Error(where + ": the texture needs " + format_bytes(bytes) +
                    " decoded with its mip chain, over the memory limit of " +
                    format_bytes(memory_limit_) +
                    (bytes_used_ ? " (" + format_bytes(bytes_used_) + " taken by other textures)"
                                 : std::string()));
    bytes_used_ += bytes;
}

std::shared_ptr<const Texture> TextureCache::decode(std::span<const std::uint8_t> bytes,
                                                    const std::string& name,
                                                    std::string_view origin) {
    const std::string where = with_origin(name, origin);
    const auto fail = [&](const std::string& problem) -> Error {
        return Error(where + ": " + problem);
    };
    // stb_image takes the length as an int.
    if (bytes.size() > std::size_t(std::numeric_limits<int>::max()))
        throw fail("the image is larger than 2 GiB");
    const bool png = is_png(bytes);
    if (!png && !is_jpeg(bytes))
        throw fail(bytes.empty() ? "an empty file, not a PNG/JPEG image"
                                 : "not a PNG/JPEG image (no PNG or JPEG signature)");
    std::vector<std::uint8_t> cleaned;
    if (png) {
        bool complete = false;
        cleaned = detail::checked_png_chunks(bytes, where, &complete);
        if (!complete) throw fail("truncated PNG (it ends before its IEND chunk)");
        if (!cleaned.empty()) bytes = cleaned;
    } else if (const std::string problem = jpeg_structure_problem(bytes); !problem.empty()) {
        throw fail(problem);
    }
    const auto size_text = [](std::uint64_t w, std::uint64_t h) {
        return std::to_string(w) + "x" + std::to_string(h);
    };
    const auto check_size = [&](std::uint64_t w, std::uint64_t h) {
        if (w < 1 || h < 1 || w > std::uint64_t(kMaxTextureSize) ||
            h > std::uint64_t(kMaxTextureSize))
            throw fail("its size " + size_text(w, h) + " is outside 1.." +
                       std::to_string(kMaxTextureSize) + " per side");
    };
    // A PNG's size straight from its IHDR chunk (always the first), since stb_image's header pass
    // refuses a very large one only as an "unknown image type".
    if (png && bytes.size() >= 33 && std::memcmp(&bytes[12], "IHDR", 4) == 0)
        check_size(big_endian(&bytes[16], 4), big_endian(&bytes[20], 4));
    const int length = static_cast<int>(bytes.size());
    const auto stb_reason = [] {
        const char* reason = stbi_failure_reason();
        return std::string(reason ? reason : "unknown");
    };
    int w = 0, h = 0, channels = 0;
    if (!stbi_info_from_memory(bytes.data(), length, &w, &h, &channels))
        throw fail("truncated or not a PNG/JPEG image (stb_image: " + stb_reason() + ")");
    check_size(std::uint64_t(std::max(w, 0)), std::uint64_t(std::max(h, 0)));
    if (!could_hold(bytes, png, std::uint64_t(w), std::uint64_t(h)))
        throw fail("truncated or corrupt: " + std::to_string(bytes.size()) +
                   " bytes cannot hold the " + size_text(w, h) + " image its header declares");
    reserve(mip_chain_bytes(w, h), where);
    // From here on a failure must give the bytes back.
    struct Refund {
        std::uint64_t& used;
        std::uint64_t bytes;
        bool keep = false;
        ~Refund() {
            if (!keep) used -= bytes;
        }
    } refund{bytes_used_, mip_chain_bytes(w, h)};

    const int header_w = w, header_h = h;
    const bool sixteen = png && stbi_is_16_bit_from_memory(bytes.data(), length);
    void* data =
        sixteen
            ? static_cast<void*>(
                  stbi_load_16_from_memory(bytes.data(), length, &w, &h, &channels, 4))
            : static_cast<void*>(stbi_load_from_memory(bytes.data(), length, &w, &h, &channels, 4));
    if (!data) throw fail("truncated or not a PNG/JPEG image (stb_image: " + stb_reason() + ")");
    // The decoder's own size, checked again: the header pass and the decoder are separate code.
    if (w != header_w || h != header_h) {
        stbi_image_free(data);
        throw fail("the decoder reports a size of " + size_text(w, h) + ", the header " +
                   size_text(header_w, header_h));
    }
    TextureLevel level;
    try {
        level = sixteen ? linear_level_16(static_cast<const std::uint16_t*>(data), w, h)
                        : linear_level_8(static_cast<const unsigned char*>(data), w, h);
    } catch (...) {
        stbi_image_free(data);
        throw;
    }
    stbi_image_free(data);
    auto texture = std::make_shared<const Texture>(name, std::move(level));
    refund.keep = true;
    return texture;
}

std::shared_ptr<const Texture> TextureCache::load_file(const std::filesystem::path& path,
                                                       std::string_view origin) {
    const std::string name = path.string();
    const std::string where = with_origin(name, origin);
    // One entry per file however it is named ("a/../t.png", a link to it); a file that does not
    // exist yet keys by its absolute path and fails in read_file() below.
    std::error_code ec;
    std::filesystem::path canonical = std::filesystem::weakly_canonical(path, ec);
    if (ec) canonical = std::filesystem::absolute(path, ec);
    const std::string key = "file:" + canonical.string();
    if (const auto found = loaded_.find(key); found != loaded_.end()) return found->second;
    const std::vector<std::uint8_t> bytes = read_file(path, where);
    auto texture = decode(bytes, name, origin);
    loaded_.emplace(key, texture);
    return texture;
}

std::shared_ptr<const Texture> TextureCache::load_bytes(const TextureSource& source,
                                                        const std::string& key) {
    const std::string full_key = "bytes:" + key;
    if (const auto found = loaded_.find(full_key); found != loaded_.end()) return found->second;
    auto texture = decode(source.bytes, source.name, source.origin);
    loaded_.emplace(full_key, texture);
    return texture;
}

std::shared_ptr<const Texture> TextureCache::builtin(std::string_view spec,
                                                     std::string_view origin) {
    const std::string name(spec);
    const int n = checker_count(spec);
    if (n == 0)
        throw Error(with_origin("\"" + name + "\"", origin) +
                    ": not a built-in texture (the built-in textures are \"builtin:checker:N\", "
                    "N from 1 to 256 in decimal)");
    const std::string key = "builtin:checker:" + std::to_string(n);
    if (const auto found = loaded_.find(key); found != loaded_.end()) return found->second;
    constexpr int kSquare = 64;
    const int side = n * kSquare;
    const std::uint64_t bytes = mip_chain_bytes(side, side);
    reserve(bytes, with_origin(name, origin));
    TextureLevel level;
    try {
        level.width = level.height = side;
        level.texels.resize(std::size_t(side) * std::size_t(side));
        const glm::vec4 light(0.75f, 0.75f, 0.75f, 1.0f), dark(0.0625f, 0.0625f, 0.0625f, 1.0f);
        for (int y = 0; y < side; ++y)
            for (int x = 0; x < side; ++x)
                level.texels[std::size_t(y) * std::size_t(side) + std::size_t(x)] =
                    ((x / kSquare + y / kSquare) % 2 == 0) ? light : dark;
    } catch (...) {
        bytes_used_ -= bytes;
        throw;
    }
    auto texture = std::make_shared<const Texture>(name, std::move(level));
    loaded_.emplace(key, texture);
    return texture;
}

}  // namespace baryon::raster
