// Image comparison: metrics computed by hand for known perturbations, the strict threshold, the
// tolerances, the diff images, the JSON, and `baryon compare` as a user meets it.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include "cli_support.h"
#include "core/error.h"
#include "raster/compare.h"
#include "raster/image.h"

namespace fs = std::filesystem;
using namespace baryon::test;
using baryon::raster::Image;
using baryon::raster::ImageDifference;
using baryon::raster::Tolerance;

namespace {

// Every pixel a different colour, no channel near 0 or 255, so perturbations never clamp.
Image pattern(int w, int h) {
    Image image(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            std::uint8_t* p = image.at(x, y);
            p[0] = std::uint8_t(10 + (x * 20) % 200);
            p[1] = std::uint8_t(10 + (y * 20) % 200);
            p[2] = 100;
        }
    return image;
}

Image with_pixel_changed(Image image, int x, int y, int channel, int delta) {
    image.at(x, y)[channel] = std::uint8_t(image.at(x, y)[channel] + delta);
    return image;
}

bool is_grey(const std::uint8_t* p) {
    return p[0] == p[1] && p[1] == p[2];
}
int brightness(const std::uint8_t* p) {
    return p[0] + p[1] + p[2];
}

// The number after "key": in a JSON object; NaN when the key is missing.
double json_number(const std::string& json, const std::string& key) {
    const std::string quoted = "\"" + key + "\": ";
    const auto at = json.find(quoted);
    if (at == std::string::npos) return std::numeric_limits<double>::quiet_NaN();
    return std::strtod(json.c_str() + at + quoted.size(), nullptr);
}

bool has_key(const std::string& json, const std::string& key) {
    return json.find("\"" + key + "\": ") != std::string::npos;
}

const char* const kJsonKeys[] = {"width",   "height",     "max_difference", "mean_absolute_error",
                                 "psnr_db", "bad_pixels", "bad_fraction",   "threshold",
                                 "passed"};

fs::path png_file(const std::string& name, const Image& image) {
    const fs::path p = scratch(name);
    baryon::raster::write_png(image, p);
    return p;
}

Run run_compare(const std::string& args) {
    return run_baryon("compare " + args);
}

}  // namespace

TEST_CASE("identical images have no difference, infinite PSNR, and are within tolerance") {
    const Image a = pattern(16, 8);
    const ImageDifference d = baryon::raster::compare(a, a, 0.0f);
    CHECK(d.width == 16);
    CHECK(d.height == 8);
    CHECK(d.max_difference == 0.0f);
    CHECK(d.mean_absolute_error == 0.0);
    CHECK(d.psnr_db == std::numeric_limits<double>::infinity());
    CHECK(d.bad_pixels == 0);
    CHECK(d.bad_fraction == 0.0);
    CHECK(baryon::raster::within(d, Tolerance{}));
}

TEST_CASE("one channel of one pixel off by 10/255 gives the metrics computed by hand") {
    const Image a = pattern(4, 4);
    for (const int delta : {10, -10}) {
        CAPTURE(delta);
        const Image b = with_pixel_changed(a, 2, 1, 1, delta);
        const ImageDifference d = baryon::raster::compare(a, b, 2.0f / 255.0f);
        CHECK(d.max_difference == 10.0f / 255.0f);
        // 16 pixels, 48 channels, one of them off by 10/255.
        CHECK(d.mean_absolute_error == doctest::Approx(10.0 / 255.0 / 48.0));
        CHECK(d.mean_absolute_error == doctest::Approx(0.000816993464));
        // MSE = (10/255)^2 / 48; PSNR = 10 log10(1 / MSE) = 10 log10(48 * 255^2 / 100).
        CHECK(d.psnr_db == doctest::Approx(44.943215982));
        CHECK(d.bad_pixels == 1);
        CHECK(d.bad_fraction == doctest::Approx(1.0 / 16.0));
        CHECK_FALSE(baryon::raster::within(d, Tolerance{}));
    }
}

TEST_CASE("a block of pixels off by 1/255 on every channel gives the metrics computed by hand") {
    const Image a = pattern(8, 8);
    Image b = a;
    for (int y = 3; y < 5; ++y)
        for (int x = 2; x < 4; ++x)
            for (int c = 0; c < 3; ++c) b.at(x, y)[c] = std::uint8_t(b.at(x, y)[c] + 1);

    const ImageDifference d = baryon::raster::compare(a, b, 2.0f / 255.0f);
    CHECK(d.max_difference == 1.0f / 255.0f);
    // 4 pixels x 3 channels off by 1/255, over 64 x 3 channels.
    CHECK(d.mean_absolute_error == doctest::Approx(12.0 / 255.0 / 192.0));
    // MSE = 12 / 255^2 / 192 = 1 / (16 * 255^2).
    CHECK(d.psnr_db == doctest::Approx(10.0 * std::log10(16.0 * 255.0 * 255.0)));
    CHECK(d.psnr_db == doctest::Approx(60.172003435));
    CHECK(d.bad_pixels == 0);  // under the default threshold of 2/255
    CHECK(baryon::raster::within(d, Tolerance{}));

    const ImageDifference strict = baryon::raster::compare(a, b, 0.0f);
    CHECK(strict.bad_pixels == 4);
    CHECK(strict.bad_fraction == doctest::Approx(4.0 / 64.0));
    CHECK(strict.mean_absolute_error == d.mean_absolute_error);
}

TEST_CASE("a difference exactly at the threshold is not over it") {
    const Image a = pattern(4, 4);
    const Image at = with_pixel_changed(a, 0, 0, 2, 10);
    const Image over = with_pixel_changed(a, 0, 0, 2, 11);
    CHECK(baryon::raster::compare(a, at, 10.0f / 255.0f).bad_pixels == 0);
    CHECK(baryon::raster::compare(a, over, 10.0f / 255.0f).bad_pixels == 1);
    // The default threshold, 2/255, lets a difference of 2 pass and not 3.
    CHECK(baryon::raster::compare(a, with_pixel_changed(a, 1, 1, 0, 2), Tolerance{}.threshold)
              .bad_pixels == 0);
    CHECK(baryon::raster::compare(a, with_pixel_changed(a, 1, 1, 0, 3), Tolerance{}.threshold)
              .bad_pixels == 1);
    // Threshold 1: nothing can be over it.
    Image black(4, 4), white(4, 4);
    std::fill(white.pixels.begin(), white.pixels.end(), std::uint8_t(255));
    const ImageDifference extreme = baryon::raster::compare(black, white, 1.0f);
    CHECK(extreme.max_difference == 1.0f);
    CHECK(extreme.bad_pixels == 0);
    CHECK(extreme.psnr_db == doctest::Approx(0.0));
    CHECK(extreme.mean_absolute_error == doctest::Approx(1.0));
}

TEST_CASE("a pixel counts once however many of its channels differ") {
    const Image a = pattern(4, 4);
    Image b = with_pixel_changed(a, 3, 3, 0, 20);
    b = with_pixel_changed(b, 3, 3, 1, 30);
    b = with_pixel_changed(b, 3, 3, 2, -5);
    const ImageDifference d = baryon::raster::compare(a, b, 0.0f);
    CHECK(d.bad_pixels == 1);
    CHECK(d.max_difference == 30.0f / 255.0f);
    CHECK(d.mean_absolute_error == doctest::Approx(55.0 / 255.0 / 48.0));
}

TEST_CASE("max_bad_pixels and max_bad_fraction allow that many pixels over the threshold") {
    ImageDifference d;
    d.width = 10;
    d.height = 10;
    d.bad_pixels = 3;
    d.bad_fraction = 0.03;

    CHECK_FALSE(baryon::raster::within(d, Tolerance{}));  // neither set: none may be over

    Tolerance pixels;
    pixels.max_bad_pixels = 3;
    CHECK(baryon::raster::within(d, pixels));
    pixels.max_bad_pixels = 2;
    CHECK_FALSE(baryon::raster::within(d, pixels));

    Tolerance fraction;
    fraction.max_bad_fraction = 0.03;
    CHECK(baryon::raster::within(d, fraction));
    fraction.max_bad_fraction = 0.02;
    CHECK_FALSE(baryon::raster::within(d, fraction));

    // With both set, the pixel count decides.
    Tolerance both;
    both.max_bad_pixels = 5;
    both.max_bad_fraction = 0.0;
    CHECK(baryon::raster::within(d, both));
}

TEST_CASE("images of different sizes are refused with both sizes in the message") {
    const Image a = pattern(256, 256);
    const Image b = pattern(200, 100);
    try {
        (void)baryon::raster::compare(a, b, 0.0f);
        FAIL("compare accepted images of different sizes");
    } catch (const baryon::Error& e) {
        const std::string message = e.what();
        CHECK(message.find("256x256") != std::string::npos);
        CHECK(message.find("200x100") != std::string::npos);
    }
    CHECK_THROWS_AS((void)baryon::raster::difference_image(a, b, 0.0f), baryon::Error);
    CHECK_THROWS_AS((void)baryon::raster::side_by_side(a, b, a), baryon::Error);
    CHECK_THROWS_AS((void)baryon::raster::side_by_side(a, a, b), baryon::Error);
}

TEST_CASE("the difference image keeps unchanged pixels grey and darkened") {
    const Image a = pattern(8, 8);
    const Image b = with_pixel_changed(a, 5, 2, 0, 40);
    const Image diff = baryon::raster::difference_image(a, b, 2.0f / 255.0f);
    REQUIRE(diff.width == 8);
    REQUIRE(diff.height == 8);
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 8; ++x) {
            if (x == 5 && y == 2) continue;
            CAPTURE(x);
            CAPTURE(y);
            const std::uint8_t* p = diff.at(x, y);
            CHECK(is_grey(p));
            const std::uint8_t* e = a.at(x, y);
            CHECK(p[0] < std::max({e[0], e[1], e[2]}));  // darker than the original
        }
    // A difference at or under the threshold stays grey too.
    const Image small =
        baryon::raster::difference_image(a, with_pixel_changed(a, 1, 1, 1, 2), 2.0f / 255.0f);
    CHECK(is_grey(small.at(1, 1)));
}

TEST_CASE("changed pixels are painted in colour, brighter for bigger differences") {
    const Image a(6, 1);  // black, so every pixel can grow by any amount
    Image b = a;
    const int deltas[] = {3, 10, 40, 100, 200, 255};
    for (int x = 0; x < 6; ++x) b.at(x, 0)[1] = std::uint8_t(deltas[x]);
    const Image diff = baryon::raster::difference_image(a, b, 2.0f / 255.0f);
    for (int x = 0; x < 6; ++x) {
        CAPTURE(deltas[x]);
        CHECK(is_grey(diff.at(x, 0)) == (x == 5));  // coloured; only the largest is white
        if (x > 0) CHECK(brightness(diff.at(x, 0)) > brightness(diff.at(x - 1, 0)));
    }
    // Barely over the threshold is already a clear red, brighter than any darkened grey.
    const std::uint8_t* barely = diff.at(0, 0);
    CHECK(barely[0] >= 128);
    CHECK(barely[0] > barely[1]);
    CHECK(barely[0] > barely[2]);
    // The largest possible difference is white.
    CHECK(diff.at(5, 0)[0] == 255);
    CHECK(diff.at(5, 0)[1] == 255);
    CHECK(diff.at(5, 0)[2] == 255);
}

TEST_CASE("side by side is three times as wide and its panels are the inputs") {
    const Image a = pattern(5, 3);
    const Image b = with_pixel_changed(a, 4, 2, 0, 50);
    const Image diff = baryon::raster::difference_image(a, b, 0.0f);
    const Image three = baryon::raster::side_by_side(a, b, diff);
    REQUIRE(three.width == 15);
    REQUIRE(three.height == 3);
    for (int y = 0; y < 3; ++y)
        for (int x = 0; x < 5; ++x)
            for (int c = 0; c < 3; ++c) {
                CHECK(three.at(x, y)[c] == a.at(x, y)[c]);
                CHECK(three.at(x + 5, y)[c] == b.at(x, y)[c]);
                CHECK(three.at(x + 10, y)[c] == diff.at(x, y)[c]);
            }
}

TEST_CASE("to_json writes PSNR of identical images as \"inf\" and has every key") {
    const Image a = pattern(4, 4);
    const std::string json = baryon::raster::to_json(baryon::raster::compare(a, a, 0.0f), true);
    CHECK(json.front() == '{');
    CHECK(json.back() == '}');
    CHECK(json.find("\"psnr_db\": \"inf\"") != std::string::npos);
    CHECK(json.find("\"passed\": true") != std::string::npos);
    for (const char* key : kJsonKeys) {
        CAPTURE(key);
        CHECK(has_key(json, key));
    }
    CHECK(json.find("inf") == json.rfind("inf"));  // no bare infinity anywhere else
}

TEST_CASE("to_json writes the metrics as numbers that read back as the same values") {
    const Image a = pattern(4, 4);
    const ImageDifference d =
        baryon::raster::compare(a, with_pixel_changed(a, 2, 1, 1, 10), 2.0f / 255.0f);
    const std::string json = baryon::raster::to_json(d, false);
    CHECK(json_number(json, "width") == 4);
    CHECK(json_number(json, "height") == 4);
    CHECK(float(json_number(json, "max_difference")) == d.max_difference);
    CHECK(json_number(json, "mean_absolute_error") == d.mean_absolute_error);
    CHECK(json_number(json, "psnr_db") == d.psnr_db);
    CHECK(json_number(json, "bad_pixels") == 1);
    CHECK(json_number(json, "bad_fraction") == d.bad_fraction);
    CHECK(float(json_number(json, "threshold")) == d.threshold);
    CHECK(json.find("\"passed\": false") != std::string::npos);
}

TEST_CASE("baryon compare exits 0 for identical images and 1 for images that differ") {
    const Image a = pattern(16, 16);
    const fs::path expected = png_file("expected.png", a);
    const fs::path same = png_file("same.png", a);
    const fs::path changed = png_file("changed.png", with_pixel_changed(a, 3, 4, 0, 6));

    const Run identical = run_compare(expected.string() + " " + same.string());
    CHECK(identical.code == 0);
    CHECK(identical.out.find("PSNR: inf dB") != std::string::npos);
    CHECK(identical.out.find("result: within tolerance") != std::string::npos);

    const Run different = run_compare(expected.string() + " " + changed.string());
    CHECK(different.code == 1);
    CHECK(different.out.find("max difference: 0.02353 (6/255)") != std::string::npos);
    CHECK(different.out.find("pixels over threshold: 1 of 256") != std::string::npos);
    CHECK(different.out.find("result: DIFFERENT") != std::string::npos);

    // The tolerances and the threshold let the same difference pass.
    const std::string pair = expected.string() + " " + changed.string();
    CHECK(run_compare(pair + " --max-bad-pixels 1").code == 0);
    CHECK(run_compare(pair + " --max-bad-fraction=0.004").code == 0);
    CHECK(run_compare(pair + " --max-bad-fraction 0.003").code == 1);
    CHECK(run_compare(pair + " --threshold 0.03").code == 0);
}

TEST_CASE("baryon compare --json prints one object with every key") {
    const Image a = pattern(8, 8);
    const fs::path expected = png_file("json-a.png", a);
    const fs::path actual = png_file("json-b.png", with_pixel_changed(a, 0, 0, 2, 30));
    const Run r = run_compare("--json " + expected.string() + " " + actual.string());
    CHECK(r.code == 1);
    REQUIRE(!r.out.empty());
    CHECK(r.out.front() == '{');
    CHECK(r.out.find('\n') == r.out.size() - 1);  // one line
    for (const char* key : kJsonKeys) {
        CAPTURE(key);
        CHECK(has_key(r.out, key));
    }
    CHECK(json_number(r.out, "bad_pixels") == 1);
    CHECK(r.out.find("\"passed\": false") != std::string::npos);

    const Run same = run_compare(expected.string() + " " + expected.string() + " --json");
    CHECK(same.code == 0);
    CHECK(same.out.find("\"psnr_db\": \"inf\"") != std::string::npos);
}

TEST_CASE("baryon compare --diff writes a readable image of the input size") {
    const Image a = pattern(12, 7);
    const fs::path expected = png_file("diff-a.png", a);
    const fs::path actual = png_file("diff-b.png", with_pixel_changed(a, 6, 3, 1, 90));
    const fs::path diff = scratch("diff.png");
    CHECK(
        run_compare(expected.string() + " " + actual.string() + " --diff " + diff.string()).code ==
        1);
    const Image written = baryon::raster::read_png(diff);
    CHECK(written.width == 12);
    CHECK(written.height == 7);
    CHECK_FALSE(is_grey(written.at(6, 3)));
    CHECK(is_grey(written.at(0, 0)));

    // Written also when the images agree; --side-by-side makes it three panels.
    const fs::path three = scratch("three.png");
    CHECK(run_compare(expected.string() + " " + expected.string() +
                      " --side-by-side --diff=" + three.string())
              .code == 0);
    const Image panels = baryon::raster::read_png(three);
    CHECK(panels.width == 36);
    CHECK(panels.height == 7);
}

TEST_CASE("baryon compare exits 2, naming the file, for unreadable images and size mismatch") {
    const fs::path good = png_file("good.png", pattern(8, 8));
    const fs::path other_size = png_file("other-size.png", pattern(6, 4));
    const fs::path text = scratch("text.png");
    std::ofstream(text) << "not an image\n";
    const fs::path missing = scratch("missing.png");
    const fs::path diff = scratch("never.png");

    for (const fs::path& bad : {missing, text}) {
        for (const std::string& args :
             {good.string() + " " + bad.string(), bad.string() + " " + good.string()}) {
            CAPTURE(args);
            const Run r = run_compare(args + " --diff " + diff.string());
            CHECK(r.code == 2);
            CHECK(r.err.find("baryon: error: ") != std::string::npos);
            CHECK(r.err.find(bad.filename().string()) != std::string::npos);
            CHECK_FALSE(fs::exists(diff));
        }
    }

    const Run sizes =
        run_compare(good.string() + " " + other_size.string() + " --diff " + diff.string());
    CHECK(sizes.code == 2);
    CHECK(sizes.err.find("8x8") != std::string::npos);
    CHECK(sizes.err.find("6x4") != std::string::npos);
    CHECK(sizes.err.find("other-size.png") != std::string::npos);
    CHECK_FALSE(fs::exists(diff));
}

TEST_CASE("baryon compare exits 2 on bad usage and writes nothing") {
    const fs::path a = png_file("usage-a.png", pattern(4, 4));
    const fs::path diff = scratch("usage-diff.png");
    const std::string pair = a.string() + " " + a.string();
    for (const std::string& args :
         {pair + " --frobnicate", pair + " --threshold abc", pair + " --threshold -0.1",
          pair + " --threshold 1.5", pair + " --threshold nan", pair + " --max-bad-pixels -1",
          pair + " --max-bad-pixels 1.5", pair + " --max-bad-fraction -0.5",
          pair + " --max-bad-fraction 2", pair + " --max-bad-pixels 1 --max-bad-fraction 0.1",
          pair + " --json=yes", pair + " --diff", a.string(), pair + " " + a.string(),
          std::string(""), pair + " --threshold"}) {
        CAPTURE(args);
        const Run r = run_compare("--diff " + diff.string() + " " + args);
        CHECK(r.code == 2);
        CHECK(r.err.find("baryon:") != std::string::npos);
        CHECK_FALSE(fs::exists(diff));
    }
    // --side-by-side only says what --diff writes; alone it is a mistake.
    CHECK(run_compare(pair + " --side-by-side").code == 2);
}

TEST_CASE("baryon compare refuses to write the diff image over an input") {
    const Image image = pattern(4, 4);
    const fs::path a = png_file("self-a.png", image);
    const fs::path b = png_file("self-b.png", with_pixel_changed(image, 0, 0, 0, 50));
    CHECK(run_compare(a.string() + " " + b.string() + " --diff " + b.string()).code == 2);
    CHECK(run_compare(a.string() + " " + b.string() + " --diff " + a.string()).code == 2);
    // The same file by another spelling of its path.
    const fs::path other = a.parent_path() / "." / a.filename();
    CHECK(run_compare(a.string() + " " + b.string() + " --diff " + other.string()).code == 2);
    CHECK(baryon::raster::read_png(a).pixels == image.pixels);
    CHECK(baryon::raster::read_png(b).pixels == with_pixel_changed(image, 0, 0, 0, 50).pixels);
}

TEST_CASE("baryon compare --help exits 0 and explains every option") {
    const Run r = run_compare("--help");
    CHECK(r.code == 0);
    for (const char* option : {"--diff", "--side-by-side", "--threshold", "--max-bad-pixels",
                               "--max-bad-fraction", "--json", "--help", "Exit status"}) {
        CAPTURE(option);
        CHECK(r.out.find(option) != std::string::npos);
    }
}
