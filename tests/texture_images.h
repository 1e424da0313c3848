// Small image files made in memory for the texture tests: PNG and JPEG of any channel count by
// stb_image_write, a 16-bit PNG written by hand (stb_image_write has no 16-bit PNG), and PNG
// headers that claim whatever size a test needs.
#pragma once

#include <stb_image_write.h>

#include <cstdint>
#include <string>
#include <vector>

namespace baryon::test {

using Bytes = std::vector<std::uint8_t>;

inline void append_to(void* context, void* data, int size) {
    auto* out = static_cast<Bytes*>(context);
    const auto* p = static_cast<const std::uint8_t*>(data);
    out->insert(out->end(), p, p + size);
}

// `pixels`: w x h x channels bytes, rows top first.
inline Bytes png_file(int w, int h, int channels, const Bytes& pixels) {
    Bytes out;
    stbi_write_png_to_func(append_to, &out, w, h, channels, pixels.data(), w * channels);
    return out;
}
inline Bytes jpeg_file(int w, int h, int channels, const Bytes& pixels, int quality = 100) {
    Bytes out;
    stbi_write_jpg_to_func(append_to, &out, w, h, channels, pixels.data(), quality);
    return out;
}

inline std::uint32_t crc32_of(const std::uint8_t* p, std::size_t n) {
    std::uint32_t c = 0xFFFFFFFFu;
    for (std::size_t i = 0; i < n; ++i) {
        c ^= p[i];
        for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
    }
    return c ^ 0xFFFFFFFFu;
}
inline void put32(Bytes& out, std::uint32_t v) {
    for (int s = 24; s >= 0; s -= 8) out.push_back(std::uint8_t(v >> s));
}
inline void put_chunk(Bytes& out, const char* type, const Bytes& data) {
    put32(out, std::uint32_t(data.size()));
    const std::size_t start = out.size();
    out.insert(out.end(), type, type + 4);
    out.insert(out.end(), data.begin(), data.end());
    put32(out, crc32_of(&out[start], out.size() - start));
}
inline Bytes ihdr(std::uint32_t w, std::uint32_t h, int depth, int colour_type) {
    Bytes d;
    put32(d, w);
    put32(d, h);
    d.insert(d.end(), {std::uint8_t(depth), std::uint8_t(colour_type), 0, 0, 0});
    return d;
}
inline Bytes png_signature() {
    return {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
}

// A 16-bit RGBA PNG (colour type 6) of w x h texels, `values` 4 per texel, stored uncompressed
// (deflate's stored blocks) so that no compressor is needed.
inline Bytes png16_rgba_file(int w, int h, const std::vector<std::uint16_t>& values) {
    Bytes raw;
    for (int y = 0; y < h; ++y) {
        raw.push_back(0);  // filter: none
        for (int i = 0; i < w * 4; ++i) {
            const std::uint16_t v = values[std::size_t(y) * std::size_t(w) * 4 + std::size_t(i)];
            raw.push_back(std::uint8_t(v >> 8));
            raw.push_back(std::uint8_t(v));
        }
    }
    Bytes z = {0x78, 0x01};
    for (std::size_t at = 0; at < raw.size();) {
        const std::size_t n = std::min<std::size_t>(65535, raw.size() - at);
        z.push_back(at + n == raw.size() ? 1 : 0);
        z.push_back(std::uint8_t(n));
        z.push_back(std::uint8_t(n >> 8));
        z.push_back(std::uint8_t(~n));
        z.push_back(std::uint8_t(~n >> 8));
        z.insert(z.end(), raw.begin() + long(at), raw.begin() + long(at + n));
        at += n;
    }
    std::uint32_t a = 1, b = 0;
    for (const std::uint8_t c : raw) a = (a + c) % 65521, b = (b + a) % 65521;
    put32(z, b << 16 | a);
    Bytes out = png_signature();
    put_chunk(out, "IHDR", ihdr(std::uint32_t(w), std::uint32_t(h), 16, 6));
    put_chunk(out, "IDAT", z);
    put_chunk(out, "IEND", {});
    return out;
}

// A PNG that is only a header claiming w x h 8-bit RGBA, a few bytes of (bad) image data and an
// end: what a hostile file declaring a huge image looks like.
inline Bytes png_claiming(std::uint32_t w, std::uint32_t h) {
    Bytes out = png_signature();
    put_chunk(out, "IHDR", ihdr(w, h, 8, 6));
    put_chunk(out, "IDAT", {0x78, 0x01, 0x01, 0x00});
    put_chunk(out, "IEND", {});
    return out;
}

}  // namespace baryon::test
