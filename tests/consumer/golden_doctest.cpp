// A user's doctest suite guarding a render with a golden image (baryon/testing/doctest.h).
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <baryon/testing/doctest.h>

#include <filesystem>

#include "render_scene.h"

TEST_CASE("the default scene renders as its golden image") {
    BARYON_CHECK_GOLDEN(render_default_scene(), GOLDEN_DIR "/default_phong.png");
}

TEST_CASE("a changed picture fails its golden, with the pictures written") {
    // Against a golden of our own in the build folder, so that Baryon's is never touched.
    const baryon::raster::Image image = render_default_scene();
    baryon::raster::write_png(image, "consumer_golden.png");
    baryon::raster::Image changed = image;
    for (int x = 0; x < 64; ++x) changed.at(x, 20)[0] ^= 0x80;
    const baryon::testing::GoldenResult result =
        baryon::testing::check_golden(changed, "consumer_golden.png", {2.0f / 255.0f, 10});
    CHECK_FALSE(result.passed());
    CHECK(result.difference->bad_pixels == 64);
    CHECK(std::filesystem::exists(result.diff));
    CHECK(baryon::raster::read_png(result.actual).pixels == changed.pixels);
}

// Built with -Werror: -Wall, if Baryon's own flags leaked into this project, would make this
// unused variable an error.
void compiled_without_baryons_warnings() {
    int unused = 0;
}
