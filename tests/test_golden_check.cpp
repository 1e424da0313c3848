// baryon::testing::check_golden, the golden-image helper of Baryon's and its users' suites: what
// passes, what a failure writes and says, that a missing golden is never created by a check, and
// that BARYON_UPDATE_GOLDEN=1 rewrites only what changed.
#include <doctest/doctest.h>
#include <stdlib.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "baryon/testing/golden.h"
#include "raster/image.h"
#include "temp_dir.h"

using namespace baryon;
using baryon::testing::check_golden;
using baryon::testing::GoldenOptions;
using baryon::testing::GoldenOutcome;
using baryon::testing::GoldenResult;
namespace fs = std::filesystem;

namespace {

// A 32x24 gradient: every pixel different from its neighbours.
raster::Image gradient() {
    raster::Image image(32, 24);
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) {
            std::uint8_t* p = image.at(x, y);
            p[0] = std::uint8_t(x * 8);
            p[1] = std::uint8_t(y * 10);
            p[2] = std::uint8_t(100 + x + y);
        }
    return image;
}

// Sets BARYON_UPDATE_GOLDEN for the life of the object. CTest runs each test case in a process
// of its own, so no other test sees it.
class UpdateMode {
  public:
    UpdateMode() { ::setenv("BARYON_UPDATE_GOLDEN", "1", 1); }
    ~UpdateMode() { ::unsetenv("BARYON_UPDATE_GOLDEN"); }
    UpdateMode(const UpdateMode&) = delete;
    UpdateMode& operator=(const UpdateMode&) = delete;
};

struct Fixture {
    test::TempDir dir;
    fs::path golden = dir.path() / "golden" / "gradient.png";
    GoldenOptions options{2.0f / 255.0f, 0, std::nullopt, dir.path() / "out"};

    Fixture() {
        ::unsetenv("BARYON_UPDATE_GOLDEN");
        fs::create_directories(golden.parent_path());
    }
};

}  // namespace

TEST_CASE_FIXTURE(Fixture, "an image with the golden's pixels matches, and nothing is written") {
    raster::write_png(gradient(), golden);
    const GoldenResult r = check_golden(gradient(), golden, options);
    CHECK(r.outcome == GoldenOutcome::matched);
    CHECK(r.passed());
    REQUIRE(r.difference);
    CHECK(r.difference->bad_pixels == 0);
    CHECK(r.actual.empty());
    CHECK(r.diff.empty());
    CHECK_FALSE(fs::exists(options.output_dir / "gradient.actual.png"));
    CHECK(describe(r).find("matches") != std::string::npos);
}

TEST_CASE_FIXTURE(Fixture, "pixels over the threshold pass only up to max_bad") {
    raster::write_png(gradient(), golden);
    raster::Image nudged = gradient();
    for (int x = 0; x < 3; ++x) nudged.at(x, 5)[1] ^= 0x20;
    CHECK_FALSE(check_golden(nudged, golden, options).passed());
    options.max_bad = 3;
    CHECK(check_golden(nudged, golden, options).passed());
    options.max_bad = 2;
    CHECK_FALSE(check_golden(nudged, golden, options).passed());
    // A threshold above the change (0x20 = 32/255) lets every pixel through.
    options.threshold = 40.0f / 255.0f;
    CHECK(check_golden(nudged, golden, options).passed());
    // A fraction replaces the count: 3 of 768 pixels is 0.39%.
    options = GoldenOptions{2.0f / 255.0f, 0, 0.005, options.output_dir};
    CHECK(check_golden(nudged, golden, options).passed());
    options.max_bad_fraction = 0.003;
    CHECK_FALSE(check_golden(nudged, golden, options).passed());
}

TEST_CASE_FIXTURE(Fixture, "a failure writes the actual image and expected | actual | diff") {
    raster::write_png(gradient(), golden);
    raster::Image changed = gradient();
    for (int y = 0; y < changed.height; ++y) changed.at(7, y)[0] ^= 0x80;
    const GoldenResult r = check_golden(changed, golden, options);
    CHECK(r.outcome == GoldenOutcome::different);
    CHECK_FALSE(r);
    REQUIRE(r.difference);
    CHECK(r.difference->bad_pixels == 24);
    CHECK(r.actual == fs::absolute(options.output_dir / "gradient.actual.png"));
    CHECK(r.diff == fs::absolute(options.output_dir / "gradient.diff.png"));
    CHECK(raster::read_png(r.actual).pixels == changed.pixels);
    const raster::Image panels = raster::read_png(r.diff);
    CHECK(panels.width == 3 * changed.width);
    CHECK(panels.height == changed.height);
    // The middle panel is the actual image.
    CHECK(std::equal(changed.at(0, 3), changed.at(0, 3) + 3 * changed.width,
                     panels.at(changed.width, 3)));
    // The message names all three files, the count and how to accept the image.
    const std::string text = describe(r);
    for (const std::string& part :
         {golden.string(), r.actual.string(), r.diff.string(), std::string("24 of 768"),
          std::string("BARYON_UPDATE_GOLDEN=1")})
        CHECK_MESSAGE(text.find(part) != std::string::npos, part);
    std::ostringstream printed;
    printed << r;
    CHECK(printed.str() == text);

    // Passing again removes the earlier failure's pictures.
    CHECK(check_golden(gradient(), golden, options).passed());
    CHECK_FALSE(fs::exists(r.actual));
    CHECK_FALSE(fs::exists(r.diff));
}

TEST_CASE_FIXTURE(Fixture, "a missing golden fails, is not created, and the message says how") {
    const GoldenResult r = check_golden(gradient(), golden, options);
    CHECK(r.outcome == GoldenOutcome::missing);
    CHECK_FALSE(r.passed());
    CHECK_FALSE(fs::exists(golden));
    CHECK(raster::read_png(r.actual).pixels == gradient().pixels);
    CHECK(r.diff.empty());
    const std::string text = describe(r);
    CHECK(text.find("missing golden " + golden.string()) != std::string::npos);
    CHECK(text.find("rerun with BARYON_UPDATE_GOLDEN=1") != std::string::npos);
}

TEST_CASE_FIXTURE(Fixture, "a golden of another size or not a PNG fails with both named") {
    raster::write_png(raster::Image(16, 16), golden);
    GoldenResult r = check_golden(gradient(), golden, options);
    CHECK(r.outcome == GoldenOutcome::size_mismatch);
    CHECK(describe(r).find("is 16x16, the image 32x24") != std::string::npos);
    CHECK(fs::exists(r.actual));

    dir.write("golden/gradient.png", "not a png");
    r = check_golden(gradient(), golden, options);
    CHECK(r.outcome == GoldenOutcome::unreadable);
    CHECK(describe(r).find("cannot read golden " + golden.string()) != std::string::npos);
    CHECK(fs::exists(r.actual));
}

TEST_CASE_FIXTURE(Fixture,
                  "BARYON_UPDATE_GOLDEN=1 writes a new golden and rewrites a changed one") {
    const fs::path fresh = dir.path() / "new" / "folder" / "fresh.png";
    {
        const UpdateMode update;
        const GoldenResult r = check_golden(gradient(), fresh, options);
        CHECK(r.outcome == GoldenOutcome::updated);
        CHECK(r.passed());
        CHECK(r.rewritten);
        CHECK(describe(r).find("updated golden " + fresh.string()) != std::string::npos);
    }
    CHECK(raster::read_png(fresh).pixels == gradient().pixels);
    CHECK(check_golden(gradient(), fresh, options).passed());

    raster::Image changed = gradient();
    changed.at(3, 3)[2] ^= 0xff;
    CHECK_FALSE(check_golden(changed, fresh, options).passed());
    {
        const UpdateMode update;
        CHECK(check_golden(changed, fresh, options).outcome == GoldenOutcome::updated);
    }
    CHECK(raster::read_png(fresh).pixels == changed.pixels);
    CHECK(check_golden(changed, fresh, options).passed());
}

TEST_CASE_FIXTURE(Fixture,
                  "BARYON_UPDATE_GOLDEN=1 leaves a golden with the same pixels untouched") {
    // The same pixels in other bytes (as another encoder would write them): here, bytes after
    // the PNG's end, which readers skip. An update must keep the file as it is.
    const std::vector<std::uint8_t> png = raster::encode_png(gradient());
    const std::string bytes = std::string(png.begin(), png.end()) + "other encoder";
    dir.write("golden/gradient.png", bytes);
    REQUIRE(check_golden(gradient(), golden, options).passed());
    const UpdateMode update;
    const GoldenResult r = check_golden(gradient(), golden, options);
    CHECK(r.outcome == GoldenOutcome::updated);
    CHECK_FALSE(r.rewritten);
    CHECK(describe(r).find("already has these pixels, left as it is") != std::string::npos);
    std::ifstream in(golden, std::ios::binary);
    CHECK(std::string(std::istreambuf_iterator<char>(in), {}) == bytes);
}
