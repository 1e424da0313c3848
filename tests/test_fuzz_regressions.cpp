// Every input that ever made a fuzz target crash, hang or trip a sanitizer
// (tests/fuzz/regressions/<target>/), and the seed corpus (tests/fuzz/corpus/<target>/), fed
// through the very functions the fuzz targets call (tests/fuzz/fuzz_*.cpp): each must end in a
// result or a baryon::Error, nothing else. Under the sanitizer build this is the fuzzers'
// verdict again, without clang or libFuzzer. A few findings also get a test of the message a
// user now sees.
#include <doctest/doctest.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#define BARYON_FUZZ_NO_MAIN
#include "tests/fuzz/fuzz_png.cpp"
#include "tests/fuzz/fuzz_rasterizer.cpp"
#include "tests/fuzz/fuzz_raycast.cpp"
#include "tests/fuzz/fuzz_scene_file.cpp"
#include "tests/fuzz/fuzz_texture.cpp"

#include "core/error.h"
#include "raster/image.h"
#include "scenegraph/io/obj.h"
#include "temp_dir.h"

namespace {

namespace fs = std::filesystem;

const fs::path kFuzzDir = fs::path(BARYON_SOURCE_DIR) / "tests" / "fuzz";

std::vector<std::uint8_t> read_bytes(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The files of regressions/<target> and corpus/<target>, in a fixed order.
std::vector<fs::path> inputs_of(const std::string& target) {
    std::vector<fs::path> files;
    for (const char* kind : {"regressions", "corpus"}) {
        const fs::path dir = kFuzzDir / kind / target;
        if (!fs::is_directory(dir)) continue;
        for (const auto& entry : fs::directory_iterator(dir))
            if (entry.is_regular_file()) files.push_back(entry.path());
    }
    std::sort(files.begin(), files.end());
    return files;
}

template <typename Run>
void run_all(const std::string& target, Run&& run) {
    const std::vector<fs::path> files = inputs_of(target);
    CHECK(!files.empty());
    for (const fs::path& file : files) {
        INFO(file.string());
        const std::vector<std::uint8_t> bytes = read_bytes(file);
        CHECK(run(bytes.data(), bytes.size()) == 0);
    }
}

std::string error_of(const auto& action) {
    try {
        action();
    } catch (const baryon::Error& e) {
        return e.what();
    }
    return {};
}

}  // namespace

TEST_CASE("every OBJ fuzz finding and seed loads or is refused with a baryon::Error") {
    run_all("obj", [](const std::uint8_t* d, std::size_t n) {
        return baryon::fuzz::scene_file_input(".obj", d, n);
    });
}

TEST_CASE("every glTF fuzz finding and seed loads or is refused with a baryon::Error") {
    run_all("gltf", [](const std::uint8_t* d, std::size_t n) {
        return baryon::fuzz::scene_file_input(".gltf", d, n);
    });
}

TEST_CASE("every GLB fuzz finding and seed loads or is refused with a baryon::Error") {
    run_all("glb", [](const std::uint8_t* d, std::size_t n) {
        return baryon::fuzz::scene_file_input(".glb", d, n);
    });
}

TEST_CASE("every JSON scene fuzz finding and seed loads or is refused with a baryon::Error") {
    run_all("json_scene", [](const std::uint8_t* d, std::size_t n) {
        return baryon::fuzz::scene_file_input(".json", d, n);
    });
}

TEST_CASE("every image fuzz finding and seed is read and compared or refused") {
    run_all("png", baryon::fuzz::png_input);
}

TEST_CASE("every texture fuzz finding and seed decodes and samples alike or is refused") {
    run_all("texture", baryon::fuzz::texture_input);
}

TEST_CASE("every rasterizer fuzz finding and seed renders or is refused") {
    run_all("rasterizer", baryon::fuzz::rasterizer_input);
}

TEST_CASE("every ray caster fuzz finding and seed renders or is refused") {
    run_all("raycast", baryon::fuzz::raycast_input);
}

TEST_CASE("an image file of another format than PNG is refused, however short") {
    // A 66-byte TGA header that stb_image would have grown into an 8224 x 8224 image of zeros.
    const std::vector<std::uint8_t> tga = read_bytes(kFuzzDir / "regressions" / "png" / "tga_bomb");
    REQUIRE(tga.size() > 1);
    const std::string message = error_of(
        [&] { baryon::raster::decode_png(std::span(tga.data() + 1, tga.size() - 1), "bomb.tga"); });
    CHECK(message == "bomb.tga: cannot read image: not a PNG file");
}

TEST_CASE("an empty IDAT chunk in a PNG is skipped") {
    baryon::raster::Image image(3, 2);
    for (std::size_t i = 0; i < image.pixels.size(); ++i) image.pixels[i] = std::uint8_t(i * 40);
    std::vector<std::uint8_t> png = baryon::raster::encode_png(image);
    // An empty IDAT chunk (length 0, type, CRC) right after the 8-byte signature and the
    // 25-byte IHDR chunk, before the real data.
    const std::uint8_t empty_idat[12] = {0, 0, 0, 0, 'I', 'D', 'A', 'T', 0x35, 0xaf, 0x06, 0x1e};
    png.insert(png.begin() + 33, std::begin(empty_idat), std::end(empty_idat));
    const baryon::raster::Image back = baryon::raster::decode_png(png, "empty_idat.png");
    CHECK(back.width == 3);
    CHECK(back.height == 2);
    CHECK(back.pixels == image.pixels);
}

TEST_CASE("a PNG header claiming a huge image is refused before decoding") {
    const std::vector<std::uint8_t> bytes =
        read_bytes(kFuzzDir / "corpus" / "png" / "huge_header.png");
    REQUIRE(bytes.size() > 1);
    const std::string message = error_of([&] {
        baryon::raster::decode_png(std::span(bytes.data() + 1, bytes.size() - 1), "huge.png");
    });
    // stb_image's own header check ("too large") or ours, whichever comes first.
    INFO(message);
    CHECK(message.starts_with("huge.png: cannot read image: "));
}

TEST_CASE("a PNG wider than kMaxImageDimension is refused before decoding") {
    // The signature and an IHDR chunk for 16385 x 1, 8-bit RGB; no image data at all.
    const std::vector<std::uint8_t> png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n', 0,    0, 0,
                                           13,   'I', 'H', 'D', 'R',  0,    0,    0x40, 0x01, 0, 0,
                                           0,    1,   8,   2,   0,    0,    0,    0,    0,    0, 0};
    CHECK(error_of([&] { baryon::raster::decode_png(png, "wide.png"); }) ==
          "wide.png: cannot read image: its size 16385x1 is outside 1..16384 in width or height");
}

TEST_CASE("an OBJ whose mtllib names a device or a folder loads without its materials") {
    baryon::test::TempDir dir;
    fs::create_directories(dir.path() / "folder.mtl");
    const fs::path obj = dir.write("devices.obj",
                                   "mtllib ../../../../../../../../dev/zero\n"
                                   "mtllib folder.mtl\n"
                                   "v 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl red\nf 1 2 3\n");
    std::vector<std::string> warnings;
    const baryon::scene::Scene scene = baryon::scene::load_obj(obj, &warnings);
    CHECK(scene.meshes.size() == 1);
    const auto mentions = [&](const std::string& part) {
        return std::any_of(warnings.begin(), warnings.end(),
                           [&](const std::string& w) { return w.find(part) != std::string::npos; });
    };
    CHECK(mentions("dev/zero' is not a regular file"));
    CHECK(mentions("folder.mtl' is not a regular file"));
}
