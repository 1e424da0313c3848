// The texture library: decoding PNG and JPEG to linear RGBA (every channel count, 16-bit PNGs),
// the cache (one decode per file or key), the errors for hostile and broken images and for the
// memory limit, the built-in checker, the mip chain (GL's sizes, the box filter in linear light,
// exact for odd sides), and KHR_texture_transform.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "core/error.h"
#include "raster/color_space.h"
#include "raster/texture.h"
#include "temp_dir.h"
#include "texture_images.h"

using namespace baryon::raster;
using baryon::test::Bytes;

namespace {

std::string as_string(const Bytes& b) {
    return std::string(b.begin(), b.end());
}

TextureSource source_of(Bytes bytes, std::string name = "logo.png",
                        std::string origin = "material 'Logo'") {
    return {std::move(name), std::move(origin), std::move(bytes)};
}

template <typename Action>
std::string error_of(Action&& action) {
    try {
        action();
    } catch (const baryon::Error& e) {
        return e.what();
    }
    return {};
}

bool contains(const std::string& text, const std::string& part) {
    return text.find(part) != std::string::npos;
}

Bytes random_pixels(int w, int h, int channels, unsigned seed) {
    std::mt19937 rng(seed);
    Bytes p(std::size_t(w) * std::size_t(h) * std::size_t(channels));
    for (auto& b : p) b = std::uint8_t(rng() & 0xFF);
    return p;
}

TextureLevel level_of(int w, int h, const std::vector<glm::vec4>& texels) {
    TextureLevel l;
    l.width = w, l.height = h, l.texels = texels;
    return l;
}

glm::dvec4 mean_of(const TextureLevel& l) {
    glm::dvec4 sum(0.0);
    for (const glm::vec4& t : l.texels) sum += glm::dvec4(t);
    return sum / double(l.texels.size());
}

}  // namespace

TEST_CASE("each texel of an RGBA PNG decodes to the sRGB-decoded bytes, alpha byte / 255") {
    const Bytes pixels = random_pixels(5, 3, 4, 1);
    TextureCache cache;
    const auto t = cache.load_bytes(source_of(baryon::test::png_file(5, 3, 4, pixels)), "k");
    REQUIRE(t->width() == 5);
    REQUIRE(t->height() == 3);
    for (int y = 0; y < 3; ++y)
        for (int x = 0; x < 5; ++x) {
            const std::uint8_t* p = &pixels[(std::size_t(y) * 5 + std::size_t(x)) * 4];
            const glm::vec4 texel = t->base().at(x, y);
            CHECK(texel.x == linear_from_srgb_byte(p[0]));
            CHECK(texel.y == linear_from_srgb_byte(p[1]));
            CHECK(texel.z == linear_from_srgb_byte(p[2]));
            CHECK(texel.w == float(p[3]) / 255.0f);
        }
}

TEST_CASE("grey, grey + alpha and RGB PNGs become RGBA: grey copied to r, g, b, alpha 1 if none") {
    for (const int channels : {1, 2, 3}) {
        CAPTURE(channels);
        const Bytes pixels = random_pixels(4, 4, channels, 2 + unsigned(channels));
        TextureCache cache;
        const auto t =
            cache.load_bytes(source_of(baryon::test::png_file(4, 4, channels, pixels)), "k");
        for (int i = 0; i < 16; ++i) {
            const std::uint8_t* p = &pixels[std::size_t(i) * std::size_t(channels)];
            const glm::vec4 texel = t->base().texels[std::size_t(i)];
            const bool grey = channels < 3;
            CHECK(texel.x == linear_from_srgb_byte(p[0]));
            CHECK(texel.y == linear_from_srgb_byte(grey ? p[0] : p[1]));
            CHECK(texel.z == linear_from_srgb_byte(grey ? p[0] : p[2]));
            CHECK(texel.w == (channels == 2 ? float(p[1]) / 255.0f : 1.0f));
        }
    }
}

TEST_CASE("the sRGB byte 188 decodes to 0.5 in linear light, to within the byte's step") {
    const Bytes pixels = {188, 188, 188, 188};
    TextureCache cache;
    const auto t = cache.load_bytes(source_of(baryon::test::png_file(1, 1, 4, pixels)), "k");
    CHECK(std::abs(t->base().at(0, 0).x - 0.5f) < 0.004f);
    CHECK(t->base().at(0, 0).w == doctest::Approx(188.0 / 255.0));
}

TEST_CASE("a 16-bit PNG is read at full depth: linear_from_srgb(v / 65535), alpha v / 65535") {
    const std::vector<std::uint16_t> values = {0, 0x8000, 0xFFFF, 0x8001, 1, 2, 3, 65534};
    TextureCache cache;
    const auto t = cache.load_bytes(source_of(baryon::test::png16_rgba_file(2, 1, values)), "k");
    for (int i = 0; i < 2; ++i) {
        const glm::vec4 texel = t->base().at(i, 0);
        for (int c = 0; c < 3; ++c)
            CHECK(texel[c] ==
                  float(linear_from_srgb(double(values[std::size_t(i * 4 + c)]) / 65535.0)));
        CHECK(texel.w == float(values[std::size_t(i * 4 + 3)]) / 65535.0f);
    }
    // 0x8000 and 0x8001 differ: the low byte is not dropped.
    CHECK(t->base().at(0, 0).y != t->base().at(1, 0).x);
}

TEST_CASE("a uniform JPEG decodes to its colour, grey or RGB, within one byte") {
    for (const int channels : {1, 3}) {
        CAPTURE(channels);
        const Bytes pixels(16 * 16 * std::size_t(channels), 120);
        TextureCache cache;
        const auto t = cache.load_bytes(
            source_of(baryon::test::jpeg_file(16, 16, channels, pixels), "a.jpg"), "k");
        REQUIRE(t->width() == 16);
        for (const glm::vec4& texel : t->base().texels) {
            CHECK(texel.x >= linear_from_srgb_byte(119));
            CHECK(texel.x <= linear_from_srgb_byte(121));
            CHECK(texel.w == 1.0f);
        }
    }
}

TEST_CASE("the cache decodes a file once however its path is written, and bytes once per key") {
    const baryon::test::TempDir dir;
    const Bytes png = baryon::test::png_file(2, 2, 3, random_pixels(2, 2, 3, 7));
    const auto path = dir.write("textures/t.png", as_string(png));
    TextureCache cache;
    const auto a = cache.load_file(path, "material 'A'");
    const auto b = cache.load_file(dir.path() / "textures" / "." / ".." / "textures" / "t.png",
                                   "material 'B'");
    CHECK(a == b);
    CHECK(cache.bytes_used() == a->memory_bytes());
    const auto c = cache.load_bytes(source_of(png), "box.gltf: image 0");
    const auto d = cache.load_bytes(source_of(png), "box.gltf: image 0");
    const auto e = cache.load_bytes(source_of(png), "box.gltf: image 1");
    CHECK(c == d);
    CHECK(c != e);
    CHECK(c != a);
    CHECK(cache.bytes_used() == 3 * a->memory_bytes());
}

TEST_CASE("a missing file is an error naming the file and the material") {
    TextureCache cache;
    const std::string message =
        error_of([&] { cache.load_file("no/such/logo.png", "material 'Logo'"); });
    CHECK(contains(message, "no/such/logo.png (material 'Logo')"));
    CHECK(contains(message, "no such file"));
    const baryon::test::TempDir dir;
    CHECK(contains(error_of([&] { cache.load_file(dir.path(), "material 'Logo'"); }), "directory"));
}

TEST_CASE("a truncated PNG is refused wherever it is cut, naming the image and the material") {
    const Bytes png = baryon::test::png_file(8, 8, 3, random_pixels(8, 8, 3, 3));
    TextureCache cache;
    int refused = 0;
    for (std::size_t cut = 0; cut < png.size(); ++cut) {
        CAPTURE(cut);
        const Bytes part(png.begin(), png.begin() + long(cut));
        const std::string message = error_of([&] { cache.load_bytes(source_of(part), "k"); });
        CHECK(contains(message, "logo.png (material 'Logo'): "));
        refused += !message.empty();
    }
    CHECK(refused == int(png.size()));
    CHECK(cache.bytes_used() == 0);
}

TEST_CASE("a truncated JPEG is refused wherever it is cut") {
    const Bytes jpeg = baryon::test::jpeg_file(16, 16, 3, random_pixels(16, 16, 3, 4), 90);
    TextureCache cache;
    for (std::size_t cut = 0; cut + 1 < jpeg.size(); ++cut) {
        CAPTURE(cut);
        const Bytes part(jpeg.begin(), jpeg.begin() + long(cut));
        const std::string message =
            error_of([&] { cache.load_bytes(source_of(part, "a.jpg"), "k"); });
        CHECK(contains(message, "a.jpg (material 'Logo'): "));
    }
    CHECK(cache.bytes_used() == 0);
}

TEST_CASE("a JPEG Huffman table of more than 256 codes is refused before stb_image builds it") {
    Bytes jpeg = baryon::test::jpeg_file(8, 8, 3, random_pixels(8, 8, 3, 9));
    std::size_t dht = 2;
    while (dht + 1 < jpeg.size() && !(jpeg[dht] == 0xFF && jpeg[dht + 1] == 0xC4)) ++dht;
    REQUIRE(dht + 21 < jpeg.size());
    jpeg[dht + 5 + 15] = 255;  // the count of 16-bit codes of the first table
    TextureCache cache;
    const std::string message = error_of([&] { cache.load_bytes(source_of(jpeg, "a.jpg"), "k"); });
    CHECK(contains(message, "a.jpg (material 'Logo'): corrupt JPEG (a Huffman table of "));
    CHECK(contains(message, "codes; at most 256)"));
}

TEST_CASE("a PNG declaring 100000 x 100000 texels is refused from its header, before decoding") {
    TextureCache cache;
    const std::string message = error_of(
        [&] { cache.load_bytes(source_of(baryon::test::png_claiming(100000, 100000)), "k"); });
    CHECK(contains(message, "100000x100000 is outside 1..16384 per side"));
    // Within 16384 but far more than a few bytes can hold: a bomb or a truncated file.
    const std::string bomb = error_of(
        [&] { cache.load_bytes(source_of(baryon::test::png_claiming(16384, 16384)), "k"); });
    CHECK(contains(bomb, "cannot hold the 16384x16384 image"));
    CHECK(cache.bytes_used() == 0);
}

TEST_CASE("a PNG declaring zero width or height is refused") {
    TextureCache cache;
    for (const auto& size : {std::pair{0u, 4u}, std::pair{4u, 0u}, std::pair{0u, 0u}}) {
        const Bytes png = baryon::test::png_claiming(size.first, size.second);
        const std::string message = error_of([&] { cache.load_bytes(source_of(png), "k"); });
        CHECK(contains(message, "logo.png (material 'Logo'): "));
    }
}

TEST_CASE("formats other than PNG and JPEG, and empty input, are refused") {
    TextureCache cache;
    const Bytes bmp = {'B', 'M', 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
    CHECK(
        contains(error_of([&] { cache.load_bytes(source_of(bmp), "k"); }), "not a PNG/JPEG image"));
    CHECK(contains(error_of([&] { cache.load_bytes(source_of({}), "k"); }), "empty"));
}

TEST_CASE("a texture over the memory limit is refused, counting the whole mip chain") {
    const Bytes png = baryon::test::png_file(16, 16, 3, random_pixels(16, 16, 3, 5));
    const std::uint64_t chain = mip_chain_bytes(16, 16);
    CHECK(chain == 16 * (256 + 64 + 16 + 4 + 1));
    {
        TextureCache cache(chain - 1);
        const std::string message = error_of([&] { cache.load_bytes(source_of(png), "k"); });
        CHECK(contains(message, "logo.png (material 'Logo'): "));
        CHECK(contains(message, "memory limit"));
        CHECK(cache.bytes_used() == 0);
    }
    TextureCache cache(chain + chain / 2);
    const auto first = cache.load_bytes(source_of(png), "one");
    CHECK(cache.bytes_used() == chain);
    CHECK(contains(error_of([&] { cache.load_bytes(source_of(png), "two"); }), "memory limit"));
    CHECK(cache.bytes_used() == chain);
    CHECK(cache.load_bytes(source_of(png), "one") == first);  // a cached texture costs nothing
}

TEST_CASE("builtin:checker:N is N x N squares of 64 texels, top-left light, decoded once") {
    TextureCache cache;
    const auto t = cache.builtin("builtin:checker:3", "material 'Floor'");
    REQUIRE(t->width() == 192);
    REQUIRE(t->height() == 192);
    const glm::vec4 light(0.75f, 0.75f, 0.75f, 1.0f), dark(0.0625f, 0.0625f, 0.0625f, 1.0f);
    CHECK(t->base().at(0, 0) == light);
    CHECK(t->base().at(63, 63) == light);
    CHECK(t->base().at(64, 0) == dark);
    CHECK(t->base().at(0, 64) == dark);
    CHECK(t->base().at(64, 64) == light);
    CHECK(t->base().at(191, 191) == light);
    CHECK(cache.builtin("builtin:checker:3", "material 'Other'") == t);
    // The largest, 16384 x 16384 (5.7 GB with its chain), is a valid spec: refused by the limit.
    TextureCache small(1u << 20);
    CHECK(contains(error_of([&] { small.builtin("builtin:checker:256", "m"); }), "memory limit"));
}

TEST_CASE("a bad built-in texture spec is an error naming the spec and the material") {
    TextureCache cache(1u << 20);
    for (const char* spec :
         {"builtin:checker:0", "builtin:checker:257", "builtin:checker:08", "builtin:checker:+8",
          "builtin:checker:-1", "builtin:checker:", "builtin:checker:8 ", "builtin:checker:1e2",
          "builtin:checkers:8", "builtin:checker:99999999999", "checker:8", ""}) {
        CAPTURE(spec);
        const std::string message = error_of([&] { cache.builtin(spec, "material 'Floor'"); });
        std::string quoted = "\"";  // appended, not added: GCC 12 warns falsely on "" + spec
        quoted.append(spec).append("\" (material 'Floor')");
        CHECK(contains(message, quoted));
        CHECK(contains(message, "builtin:checker:N"));
    }
    // A valid spec over the limit is refused by the limit.
    CHECK(contains(error_of([&] { cache.builtin("builtin:checker:8", "m"); }), "memory limit"));
}

TEST_CASE("the mip chain halves each side by GL's floor rule down to 1 x 1") {
    const Texture t("t", level_of(5, 3, std::vector<glm::vec4>(15, glm::vec4(1.0f))));
    const auto& levels = t.levels();
    REQUIRE(levels.size() == 3);
    CHECK(mip_level_count(5, 3) == 3);
    CHECK(levels[1].width == 2);
    CHECK(levels[1].height == 1);
    CHECK(levels[2].width == 1);
    CHECK(levels[2].height == 1);
    CHECK(mip_level_count(1, 1) == 1);
    CHECK(mip_level_count(16384, 1) == 15);
    CHECK(mip_level_count(1024, 1024) == 11);
    std::uint64_t bytes = 0;
    for (const auto& l : levels) bytes += l.texels.size() * sizeof(glm::vec4);
    CHECK(t.memory_bytes() == bytes);
    CHECK(&t.levels()[0] == &t.base());
}

TEST_CASE("the box filter of a 2 x 2 level is the average of its four texels") {
    const std::vector<glm::vec4> texels = {{0.0f, 0.25f, 1.0f, 1.0f},
                                           {1.0f, 0.25f, 0.0f, 0.5f},
                                           {0.5f, 0.75f, 0.0f, 0.0f},
                                           {0.5f, 0.75f, 1.0f, 0.5f}};
    const Texture t("t", level_of(2, 2, texels));
    CHECK(t.levels()[1].at(0, 0) == glm::vec4(0.5f, 0.5f, 0.5f, 0.5f));
}

TEST_CASE("an odd side is filtered by the exact box: 3 x 1 to 1 x 1 is the mean of the three") {
    const Texture t("t", level_of(3, 1, {glm::vec4(0.0f), glm::vec4(0.75f), glm::vec4(1.5f)}));
    CHECK(t.levels()[1].at(0, 0).x == doctest::Approx(0.75f));
}

TEST_CASE("every level of any size has the mean of level 0 (the box filter keeps area)") {
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> value(0.0f, 1.0f);
    for (int trial = 0; trial < 40; ++trial) {
        const int w = 1 + int(rng() % 37), h = 1 + int(rng() % 37);
        CAPTURE(w);
        CAPTURE(h);
        std::vector<glm::vec4> texels(std::size_t(w) * std::size_t(h));
        for (auto& v : texels) v = {value(rng), value(rng), value(rng), value(rng)};
        const Texture t("t", level_of(w, h, texels));
        const glm::dvec4 mean = mean_of(t.base());
        REQUIRE(int(t.levels().size()) == mip_level_count(w, h));
        for (const TextureLevel& l : t.levels())
            for (int c = 0; c < 4; ++c)
                CHECK(mean_of(l)[c] == doctest::Approx(mean[c]).epsilon(1e-5));
    }
}

TEST_CASE("the checker's level 6 alternates texel by texel and every level past it is uniform") {
    TextureCache cache;
    const auto t = cache.builtin("builtin:checker:4", "m");
    const auto& levels = t->levels();
    REQUIRE(levels.size() == 9);  // 256 .. 1
    const TextureLevel& six = levels[6];
    REQUIRE(six.width == 4);
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 4; ++x) CHECK(six.at(x, y).x == ((x + y) % 2 == 0 ? 0.75f : 0.0625f));
    for (std::size_t k = 7; k < levels.size(); ++k)
        for (const glm::vec4& texel : levels[k].texels)
            CHECK(texel == glm::vec4(0.40625f, 0.40625f, 0.40625f, 1.0f));
}

TEST_CASE("the mip chain is built once when many threads ask for it at once") {
    std::vector<glm::vec4> texels(64 * 64, glm::vec4(0.5f));
    const Texture t("t", level_of(64, 64, texels));
    const glm::vec4* base_texels = t.base().texels.data();
    std::vector<const std::vector<TextureLevel>*> seen(4);
    std::vector<std::thread> threads;
    for (std::size_t i = 0; i < seen.size(); ++i)
        threads.emplace_back([&, i] { seen[i] = &t.levels(); });
    for (auto& th : threads) th.join();
    for (const auto* s : seen) CHECK(s == seen[0]);
    CHECK(seen[0]->size() == 7);
    CHECK(t.base().texels.data() == base_texels);
}

TEST_CASE("a Texture made from an inconsistent level is refused") {
    CHECK(!error_of([] { Texture("t", level_of(2, 2, std::vector<glm::vec4>(3))); }).empty());
    CHECK(!error_of([] { Texture("t", level_of(0, 2, {})); }).empty());
    CHECK(
        !error_of([] { Texture("t", level_of(16385, 1, std::vector<glm::vec4>(16385))); }).empty());
}

TEST_CASE("KHR_texture_transform: scale, then rotate by [cos sin, -sin cos], then offset") {
    UvTransform identity;
    CHECK(identity.is_identity());
    CHECK(identity.apply({0.3f, -2.5f}) == glm::vec2(0.3f, -2.5f));
    // The extension's example: offset (0, 1), rotation pi/2, scale 0.5 shows the lower left
    // quadrant of the image, rotated.
    UvTransform t;
    t.offset = {0.0f, 1.0f};
    t.rotation = 1.57079632679f;
    t.scale = {0.5f, 0.5f};
    const auto near = [](glm::vec2 a, glm::vec2 b) {
        return std::abs(a.x - b.x) < 1e-6f && std::abs(a.y - b.y) < 1e-6f;
    };
    CHECK(near(t.apply({0.0f, 0.0f}), {0.0f, 1.0f}));
    CHECK(near(t.apply({1.0f, 0.0f}), {0.0f, 0.5f}));
    CHECK(near(t.apply({0.0f, 1.0f}), {0.5f, 1.0f}));
    CHECK(near(t.apply({1.0f, 1.0f}), {0.5f, 0.5f}));
    // Its second example flips v: offset (0, 1), scale (1, -1).
    UvTransform flip;
    flip.offset = {0.0f, 1.0f};
    flip.scale = {1.0f, -1.0f};
    CHECK(flip.apply({0.25f, 0.125f}) == glm::vec2(0.25f, 0.875f));
    // Scale before rotation: a non-uniform scale then a quarter turn.
    UvTransform sr;
    sr.rotation = 1.57079632679f;
    sr.scale = {2.0f, 3.0f};
    CHECK(near(sr.apply({1.0f, 1.0f}), {3.0f, -2.0f}));
}
