// Textures: decoded images in linear light with their mip chains, glTF's sampler state, and the
// binding of a texture to a material (which texture coordinate set, KHR_texture_transform).
//
// Texture coordinates follow glTF: (0, 0) is the top-left corner of the image's first (top) row
// and v grows downward, so texel (i, j) of a W x H level has its centre at
// ((i + 0.5) / W, (j + 0.5) / H).
#pragma once

#include <cstdint>
#include <filesystem>
#include <glm/vec2.hpp>
#include <glm/vec4.hpp>
#include <memory>
#include <mutex>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace baryon::raster {

// glTF sampler state (the GL enums of glTF's sampler object, by name).
enum class Wrap : std::uint8_t { repeat, clamp_to_edge, mirrored_repeat };
enum class MagFilter : std::uint8_t { nearest, linear };
enum class MinFilter : std::uint8_t {
    nearest,
    linear,
    nearest_mipmap_nearest,
    linear_mipmap_nearest,
    nearest_mipmap_linear,
    linear_mipmap_linear,
};

// The default where a format has no sampler (OBJ, a JSON scene without one): REPEAT, LINEAR
// magnification, LINEAR_MIPMAP_LINEAR minification.
struct Sampler {
    Wrap wrap_s = Wrap::repeat;
    Wrap wrap_t = Wrap::repeat;
    MagFilter mag = MagFilter::linear;
    MinFilter min = MinFilter::linear_mipmap_linear;
};

// KHR_texture_transform: uv' = T(offset) * R(rotation) * S(scale) * uv, rotation in radians
// counter-clockwise in uv space as the extension defines it: u' = cos r su + sin r sv + ox,
// v' = -sin r su + cos r sv + oy with (su, sv) = scale * uv. The map is affine, so applying it to
// the vertices' coordinates before interpolating (perspective-correct or not) gives the same
// coordinates, and derivatives, as applying it per pixel; apply() evaluates cos and sin each time.
struct UvTransform {
    glm::vec2 offset{0.0f, 0.0f};
    float rotation = 0.0f;
    glm::vec2 scale{1.0f, 1.0f};

    bool is_identity() const {
        return offset == glm::vec2(0.0f) && rotation == 0.0f && scale == glm::vec2(1.0f);
    }
    glm::vec2 apply(glm::vec2 uv) const;
};

// One level of a texture: linear-light RGBA, rows top first.
struct TextureLevel {
    int width = 0, height = 0;
    std::vector<glm::vec4> texels;
    const glm::vec4& at(int x, int y) const {
        return texels[std::size_t(y) * std::size_t(width) + std::size_t(x)];
    }
};

// How many levels a full mip chain of a width x height image has: 1 + floor(log2(max side)),
// down to 1 x 1, each level's sides floor(side / 2) of the last (at least 1), as in GL.
int mip_level_count(int width, int height);
// The bytes of all the levels of that chain (16 per texel: four floats), about 4/3 of level 0.
std::uint64_t mip_chain_bytes(int width, int height);

// A decoded image. Immutable once made, except that its mip chain is built (box filter in linear
// light) the first time levels() is asked for, once, safely from any number of threads.
//
// Level k + 1 is made from level k by GL's floor(size / 2) rule. An even side takes the plain
// 2-texel box; an odd side 2m + 1 becomes m texels each of which averages exactly the 2 + 1/m
// source texels under it (the 3-tap polyphase box: weights (m - i, m, i + 1) / (2m + 1) for
// texel i), so every level is the area average of level 0 and no row or column is dropped.
class Texture {
  public:
    // `name` says where it came from in messages: a file path, or "scene.gltf: image 2".
    // Throws baryon::Error when the level is empty, over kMaxTextureSize on a side, or its texels
    // do not number width x height.
    Texture(std::string name, TextureLevel base);

    const std::string& name() const { return name_; }
    int width() const { return levels_.front().width; }
    int height() const { return levels_.front().height; }
    const TextureLevel& base() const { return levels_.front(); }
    // Level 0 (the base) and every smaller one down to 1 x 1 (mip_level_count() of them).
    const std::vector<TextureLevel>& levels() const;
    // Bytes the levels take or will take once built: mip_chain_bytes(width(), height()).
    std::uint64_t memory_bytes() const;

  private:
    std::string name_;
    mutable std::once_flag mips_once_;
    // Level 0 from the start; the smaller ones appended by levels(). The capacity of the whole
    // chain is reserved at construction, so appending never moves level 0 and base() may be
    // read by other threads while the chain is built.
    mutable std::vector<TextureLevel> levels_;
};

// A texture as a material uses it.
struct TextureBinding {
    std::shared_ptr<const Texture> texture;  // null: no texture
    Sampler sampler;
    UvTransform transform;
    int tex_coord = 0;  // which texture coordinate set: TEXCOORD_0 or TEXCOORD_1

    explicit operator bool() const { return texture != nullptr; }
};

// Encoded image bytes (PNG or JPEG) and where they came from, for messages.
struct TextureSource {
    std::string name;    // "textures/logo.png", or "box.gltf: image 0 (buffer view 3)"
    std::string origin;  // what asked for it, for messages: "material 'Logo'"
    std::vector<unsigned char> bytes;
};

// The largest width or height a texture may have.
inline constexpr int kMaxTextureSize = 16384;

// Decodes each distinct image once. Every load counts the decoded size (taken from the image's
// header before decoding, the whole mip chain: mip_chain_bytes()) against `memory_limit`; an
// image that is missing, truncated, undecodable, over kMaxTextureSize on a side or over the
// limit throws baryon::Error naming the image and the material that uses it, as
// "textures/logo.png (material 'Logo'): <problem>".
//
// PNG and JPEG only (other formats stb_image reads are refused: several accept files far shorter
// than the image they claim). Grey, grey + alpha, RGB and RGBA all become RGBA. Base colour is
// sRGB-encoded: each colour channel is decoded to linear light (linear_from_srgb_byte() for
// 8-bit images; linear_from_srgb() of v / 65535 for 16-bit PNGs, which are read at their full
// depth), alpha is linear (v / 255 or v / 65535).
//
// Not thread-safe: scenes are loaded on one thread. The textures it hands out are immutable and
// may be sampled from any number of threads.
class TextureCache {
  public:
    explicit TextureCache(std::uint64_t memory_limit = 0);  // 0: default_memory_limit()

    // A file, read and decoded once per canonical path (a missing file is an Error).
    std::shared_ptr<const Texture> load_file(const std::filesystem::path& path,
                                             std::string_view origin);
    // Bytes from inside a model (a data URI or a buffer view), decoded once per `key` (the
    // caller's unique name for them, e.g. the file and image index).
    std::shared_ptr<const Texture> load_bytes(const TextureSource& source, const std::string& key);
    // A built-in texture: "builtin:checker:N" (1 <= N <= 256), an N x N board of alternating
    // light and dark squares of 64 x 64 texels each, the top-left square light: linear 0.75 and
    // 0.0625 (exact in float, so the averages of the mip chain are too), alpha 1. N is written
    // in decimal without sign or leading zeros; anything else throws an Error naming `origin`.
    std::shared_ptr<const Texture> builtin(std::string_view spec, std::string_view origin);

    std::uint64_t bytes_used() const { return bytes_used_; }
    std::uint64_t memory_limit() const { return memory_limit_; }

  private:
    std::shared_ptr<const Texture> decode(std::span<const std::uint8_t> bytes,
                                          const std::string& name, std::string_view origin);
    // Counts `bytes` against the limit, or throws an Error naming `where`.
    void reserve(std::uint64_t bytes, const std::string& where);

    std::uint64_t memory_limit_;
    std::uint64_t bytes_used_ = 0;
    std::unordered_map<std::string, std::shared_ptr<const Texture>> loaded_;
};

}  // namespace baryon::raster
