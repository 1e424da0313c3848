// Colour as a user meets it: "#rrggbb" in scene files and flags arrives as the byte it names on
// an sRGB image; the two encodings of one render are different bytes to `baryon compare`;
// `--compare color-space=...` shows them side by side; and what is set on an image for people to
// read (captions, labels, panel borders) is the same bytes in either encoding.
#include <doctest/doctest.h>

#include <filesystem>
#include <optional>
#include <string>

#include "baryon/testing/golden.h"
#include "cli_support.h"
#include "raster/caption.h"
#include "raster/color_space.h"
#include "raster/compare.h"
#include "raster/image.h"
#include "raster/panels.h"
#include "raster/text.h"
#include "temp_dir.h"

namespace fs = std::filesystem;
using namespace baryon::test;
using baryon::raster::ColorSpace;
using baryon::raster::Image;

namespace {

// One unlit triangle far larger than the view, so that every pixel shows the material's colour
// (times white vertex colours), in front of a background of another colour.
std::string unlit_scene(const std::string& color) {
    return R"({"baryon": 1,
      "image": {"width": 16, "height": 12, "shading": "unlit", "background": [0, 0, 1]},
      "camera": {"eye": [0, 0, 3], "target": [0, 0, 0], "fov": 60},
      "materials": {"paint": {"color": )" +
           color + R"(}},
      "meshes": {"tri": {"vertices": [[-50, -50, 0], [50, -50, 0], [0, 50, 0]],
                         "triangles": [[0, 1, 2]], "material": "paint"}},
      "nodes": [{"mesh": "tri"}]})";
}

// The colour of the image's centre pixel.
glm::ivec3 centre(const fs::path& png) {
    const Image image = baryon::raster::read_png(png);
    const std::uint8_t* p = image.at(image.width / 2, image.height / 2);
    return {p[0], p[1], p[2]};
}

const baryon::raster::Font& font() {
    static const baryon::raster::Font f =
        baryon::raster::Font::load(baryon::raster::find_font(std::nullopt));
    return f;
}

// A picture with every byte value somewhere, in the given encoding.
Image ramp(ColorSpace encoding) {
    Image image(64, 48);
    image.encoding = encoding;
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x)
            for (int c = 0; c < 3; ++c)
                image.at(x, y)[c] = std::uint8_t((x * 4 + y * 16 + c) % 256);
    return image;
}

}  // namespace

TEST_CASE("a JSON \"#808080\" is linear 0.2158 and renders as byte 128 on an sRGB image") {
    const TempDir dir;
    const fs::path scene = dir.write("grey.json", unlit_scene("\"#808080\""));
    const fs::path out = scratch("grey_srgb.png");
    REQUIRE(run_baryon("render " + scene.string() + " -o " + out.string()).code == 0);
    CHECK(centre(out) == glm::ivec3(128));
    // Linear output writes the linear value itself: round(0.2158 * 255).
    const fs::path linear = scratch("grey_linear.png");
    REQUIRE(run_baryon("render " + scene.string() + " --color-space linear -o " + linear.string())
                .code == 0);
    CHECK(centre(linear) == glm::ivec3(55));
    // The array form is linear: [0.2158605, ...] is the same colour.
    const fs::path same = dir.write("same.json", unlit_scene("[0.2158605, 0.2158605, 0.2158605]"));
    const fs::path out2 = scratch("grey_array.png");
    REQUIRE(run_baryon("render " + same.string() + " -o " + out2.string()).code == 0);
    CHECK(centre(out2) == glm::ivec3(128));
}

TEST_CASE("a malformed colour in a scene file exits 1 naming the file and the JSON path") {
    const TempDir dir;
    const fs::path scene = dir.write("bad.json", unlit_scene("\"#80808\""));
    const fs::path out = scratch("bad_colour.png");
    const Run r = run_baryon("render " + scene.string() + " -o " + out.string());
    CHECK(r.code == 1);
    CHECK(r.err.find("bad.json: materials.paint.color: expected a colour") != std::string::npos);
    CHECK(r.err.find("\"#80808\"") != std::string::npos);
    CHECK_FALSE(fs::exists(out));
}

TEST_CASE("colour flags take #rrggbb and #rgb as sRGB, and R,G,B as linear") {
    const TempDir dir;
    const fs::path scene = dir.write("flags.json", unlit_scene("[1, 1, 1]"));
    const std::string base = "render " + scene.string() + " --color-space linear ";
    const auto rendered = [&](const std::string& flags) {
        const fs::path out = scratch("flags.png");
        const Run r = run_baryon(base + flags + " -o " + out.string());
        REQUIRE(r.code == 0);
        return centre(out);
    };
    // On a linear image an sRGB byte b arrives as round(255 * linear(b)): #808080 as 55.
    CHECK(rendered("--color '#808080'") == glm::ivec3(55));
    CHECK(rendered("--color=#888") == rendered("--color=#888888"));
    CHECK(rendered("--color=#ff8000") == glm::ivec3(255, 55, 0));
    CHECK(rendered("--color 0.5,0.5,0.5") == glm::ivec3(128));
    // The background: an empty view (the camera turned away from the triangle).
    CHECK(rendered("--background=#808080 --eye 0,0,-3 --target 0,0,-6") == glm::ivec3(55));
    // Values of --compare may be hex colours too: two panels.
    const fs::path grid = scratch("flags_compare.png");
    REQUIRE(run_baryon(base + "--compare color=#000,#fff -o " + grid.string()).code == 0);
    CHECK(baryon::raster::read_png(grid).width > 2 * 16);
}

TEST_CASE("a malformed colour flag exits 2 naming the flag and the value") {
    const fs::path out = scratch("bad_flag.png");
    for (const char* flags :
         {"--background '#12'", "--color=#zzzzzz", "--wireframe-color '#1234567'",
          "--color '#ff8000ff'", "--background '#,1,1'"}) {
        CAPTURE(flags);
        const Run r =
            run_baryon(std::string("render --size 16x12 ") + flags + " -o " + out.string());
        CHECK(r.code == 2);
        const std::string flag =
            std::string(flags).substr(0, std::string(flags).find_first_of(" ="));
        CHECK(r.err.find(flag + ": '#") != std::string::npos);
        CHECK(r.err.find("is not a colour") != std::string::npos);
        CHECK_FALSE(fs::exists(out));
    }
}

TEST_CASE("the sRGB and the linear encoding of one render are different bytes to compare") {
    const fs::path srgb = scratch("enc_srgb.png"), linear = scratch("enc_linear.png");
    REQUIRE(run_baryon("render --size 64x48 --color-space srgb -o " + srgb.string()).code == 0);
    REQUIRE(run_baryon("render --size 64x48 --color-space linear -o " + linear.string()).code == 0);
    const Run r = run_baryon("compare " + srgb.string() + " " + linear.string());
    CHECK(r.code == 1);
    CHECK(r.out.find("result: DIFFERENT") != std::string::npos);
    // The library's comparison sees the bytes too: sRGB is brighter wherever light is dim.
    const Image a = baryon::raster::read_png(srgb), b = baryon::raster::read_png(linear);
    const baryon::raster::ImageDifference d = baryon::raster::compare(a, b, 0.0f);
    CHECK(d.bad_pixels > 0);
    CHECK(d.max_difference > 0.1f);
    // Each agrees with itself.
    CHECK(run_baryon("compare " + srgb.string() + " " + srgb.string()).code == 0);
    // So does the golden helper: the sRGB render does not match a golden of the linear one.
    const baryon::testing::GoldenResult golden = baryon::testing::check_golden(
        a, linear, baryon::testing::GoldenOptions(2.0f / 255.0f, 0, std::nullopt, scratch("gold")));
    CHECK(golden.outcome == baryon::testing::GoldenOutcome::different);
    CHECK(baryon::testing::check_golden(a, srgb, baryon::testing::GoldenOptions()).passed());
}

TEST_CASE("--compare color-space=linear,srgb renders two labelled panels of the two encodings") {
    const fs::path grid = scratch("spaces.png");
    const Run r =
        run_baryon("render --size 160x120 --compare color-space=linear,srgb -o " + grid.string());
    REQUIRE(r.code == 0);
    const Image image = baryon::raster::read_png(grid);
    REQUIRE(image.width == 2 * 160 + 3 * 2);
    REQUIRE(image.height == 120 + 2 * 2);
    const fs::path linear = scratch("space_linear.png"), srgb = scratch("space_srgb.png");
    REQUIRE(run_baryon("render --size 160x120 --color-space linear -o " + linear.string()).code ==
            0);
    REQUIRE(run_baryon("render --size 160x120 --color-space srgb -o " + srgb.string()).code == 0);
    const Image panels[] = {baryon::raster::read_png(linear), baryon::raster::read_png(srgb)};
    for (int i = 0; i < 2; ++i) {
        CAPTURE(i);
        const int ox = 2 + i * (160 + 2), oy = 2;
        // Below the label, each panel is its own render, byte for byte.
        bool same = true;
        for (int y = 40; y < 120; ++y)
            for (int x = 0; x < 160; ++x)
                for (int c = 0; c < 3; ++c)
                    same = same && image.at(ox + x, oy + y)[c] == panels[i].at(x, y)[c];
        CHECK(same);
        // The label, white on its dark backing, sits in the panel's top-left corner.
        int white = 0;
        for (int y = 0; y < 24; ++y)
            for (int x = 0; x < 120; ++x) {
                const std::uint8_t* p = image.at(ox + x, oy + y);
                white += p[0] == 255 && p[1] == 255 && p[2] == 255;
            }
        CHECK(white > 20);
    }
    // And the two panels differ.
    CHECK(baryon::raster::compare(panels[0], panels[1], 0.0f).bad_pixels > 0);
}

TEST_CASE("a caption is the same bytes on an sRGB and on a linear image") {
    const baryon::raster::CaptionStyle style;
    const Image srgb =
        baryon::raster::add_caption(ramp(ColorSpace::srgb), "sRGB or linear", font(), style);
    const Image linear =
        baryon::raster::add_caption(ramp(ColorSpace::linear), "sRGB or linear", font(), style);
    CHECK(srgb.pixels == linear.pixels);
    // The image keeps its encoding under its caption.
    CHECK(srgb.encoding == ColorSpace::srgb);
    CHECK(linear.encoding == ColorSpace::linear);
    // The strip is the style's colour as a display value: 0.06 is byte 15, not sRGB's 69.
    const std::uint8_t* corner = srgb.at(0, srgb.height - 1);
    CHECK(int(corner[0]) == baryon::raster::display_byte(style.background.x));
    CHECK(int(corner[0]) == 15);
}

TEST_CASE("labels, text and panel borders are the same bytes in either encoding") {
    Image a = ramp(ColorSpace::srgb), b = ramp(ColorSpace::linear);
    baryon::raster::draw_label(a, 3, 3, "label", 2, glm::vec3(0.5f));
    baryon::raster::draw_label(b, 3, 3, "label", 2, glm::vec3(0.5f));
    baryon::raster::TextStyle text;
    text.color = glm::vec3(0.5f, 0.25f, 1.0f);
    font().draw(a, 4.0f, 40.0f, "text", text);
    font().draw(b, 4.0f, 40.0f, "text", text);
    CHECK(a.pixels == b.pixels);
    CHECK(a.pixels != ramp(ColorSpace::srgb).pixels);
    // A label's grey 0.5 is byte 128 on both, where sRGB would have encoded it as 188.
    bool grey = false;
    for (int y = 0; y < 30; ++y)
        for (int x = 0; x < 60; ++x) grey = grey || a.at(x, y)[0] == 128;
    CHECK(grey);

    const Image grid_srgb = baryon::raster::compose_panels(
        {ramp(ColorSpace::srgb), ramp(ColorSpace::srgb)}, {"a", "b"}, 2, 2, glm::vec3(0.5f));
    const Image grid_linear = baryon::raster::compose_panels(
        {ramp(ColorSpace::linear), ramp(ColorSpace::linear)}, {"a", "b"}, 2, 2, glm::vec3(0.5f));
    CHECK(grid_srgb.pixels == grid_linear.pixels);
    CHECK(int(grid_srgb.at(0, 0)[0]) == 128);
    CHECK(grid_srgb.encoding == ColorSpace::srgb);
    CHECK(grid_linear.encoding == ColorSpace::linear);
}
