// Text: the font found at run time, lines drawn anti-aliased with a dark halo, wrapping, and
// captions in a strip under an image.
#include <doctest/doctest.h>

#include <fstream>

#include "cli_support.h"
#include "core/error.h"
#include "raster/caption.h"
#include "raster/render_options.h"
#include "raster/text.h"

using namespace baryon;

namespace {

const raster::Font& font() {
    static const raster::Font f = raster::Font::load(raster::find_font(std::nullopt));
    return f;
}

raster::Image grey(int w, int h) {
    raster::Image image(w, h);
    std::fill(image.pixels.begin(), image.pixels.end(), std::uint8_t(128));
    return image;
}

}  // namespace

TEST_CASE("the font is DejaVu Sans from the standard paths, or the file named") {
    const std::filesystem::path found = raster::find_font(std::nullopt);
    CHECK(found.filename() == "DejaVuSans.ttf");
    CHECK(raster::find_font(found) == found);
    CHECK_THROWS_AS(raster::find_font(std::filesystem::path("/nonexistent/font.ttf")),
                    baryon::Error);
    const std::filesystem::path junk = baryon::test::scratch("junk.ttf");
    {
        std::ofstream f(junk);
        f << "not a font";
    }
    CHECK_THROWS_WITH_AS(raster::Font::load(junk), doctest::Contains("junk.ttf"), baryon::Error);
}

TEST_CASE("text is drawn anti-aliased in its colour with a dark halo around it") {
    raster::Image image = grey(120, 40);
    raster::TextStyle style;
    style.pixel_height = 20.0f;
    font().draw(image, 5.0f, 28.0f, "Hello", style);
    int white = 0, between = 0, darker = 0;
    for (std::size_t i = 0; i < image.pixels.size(); i += 3) {
        const int v = image.pixels[i];
        white += v == 255;
        between += v > 128 && v < 255;
        darker += v < 100;
    }
    CHECK(white > 30);
    CHECK(between > 30);  // edges blend
    CHECK(darker > 60);   // the halo
    // Nothing outside the line's box.
    for (int x = 0; x < 120; ++x) CHECK(image.at(x, 0)[0] == 128);
}

TEST_CASE("text is clipped to the image, however long and wherever it starts") {
    raster::Image image = grey(30, 20);
    raster::TextStyle style;
    font().draw(image, -50.0f, 15.0f, std::string(5000, 'W'), style);
    font().draw(image, 1e9f, 15.0f, "far away", style);
    font().draw(image, 0.0f, -1e9f, "far up", style);
    font().draw(image, 2.0f, 15.0f, "\xff\xfe broken UTF-8 \xc3", style);
    CHECK(image.width == 30);
}

TEST_CASE("wrapping breaks at spaces into lines that fit, and long words between characters") {
    const float px = 14.0f;
    const std::string text = "the normal matrix is the inverse transpose of the linear part";
    const float width = 120.0f;
    const std::vector<std::string> lines = font().wrap(text, px, width);
    CHECK(lines.size() > 2);
    std::string joined;
    for (const std::string& l : lines) {
        CHECK(font().line_width(l, px) <= width);
        joined += (joined.empty() ? "" : " ") + l;
    }
    CHECK(joined == text);
    const std::vector<std::string> word = font().wrap(std::string(60, 'm'), px, 50.0f);
    CHECK(word.size() > 3);
    for (const std::string& l : word) CHECK(font().line_width(l, px) <= 50.0f);
    CHECK(font().wrap("", px, 50.0f).size() == 1);
}

TEST_CASE("a caption is a strip under the image, panels captioned together keep one height") {
    const raster::Image image = grey(160, 90);
    raster::CaptionStyle style;
    style.text.pixel_height = 14.0f;
    const raster::Image captioned = raster::add_caption(image, "phong", font(), style);
    CHECK(captioned.width == 160);
    CHECK(captioned.height == 90 + raster::caption_strip_height(font(), 14.0f, 1));
    CHECK(std::equal(image.pixels.begin(), image.pixels.end(), captioned.pixels.begin()));
    int bright = 0;
    for (int y = 90; y < captioned.height; ++y)
        for (int x = 0; x < 160; ++x) bright += captioned.at(x, y)[0] > 200;
    CHECK(bright > 20);

    const std::vector<raster::Image> panels = raster::add_captions(
        {image, image}, {"short", "a much longer caption that needs two lines or more here"},
        font(), style);
    CHECK(panels[0].height == panels[1].height);
    CHECK(panels[0].height > captioned.height);

    const raster::Image tall(4, raster::kMaxImageDimension - 2);
    CHECK_THROWS_AS(raster::add_caption(tall, "x", font(), style), baryon::Error);
}
