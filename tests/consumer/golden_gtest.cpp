// A user's GoogleTest suite guarding a render with a golden image (baryon/testing/gtest.h).
#include <baryon/testing/gtest.h>

#include <filesystem>

#include "render_scene.h"

TEST(DefaultScene, RendersAsItsGoldenImage) {
    BARYON_EXPECT_GOLDEN(render_default_scene(), GOLDEN_DIR "/default_phong.png");
}

TEST(DefaultScene, ChangedPictureFailsItsGolden) {
    // Against a golden of our own in the build folder, so that Baryon's is never touched.
    const baryon::raster::Image image = render_default_scene();
    baryon::raster::write_png(image, "consumer_golden_gtest.png");
    baryon::raster::Image changed = image;
    for (int y = 0; y < 30; ++y) changed.at(100, y)[1] ^= 0x80;
    const ::testing::AssertionResult result =
        baryon::testing::matches_golden(changed, "consumer_golden_gtest.png");
    EXPECT_FALSE(result);
    EXPECT_NE(std::string(result.message()).find("30 of 49152 pixels differ"), std::string::npos)
        << result.message();
    EXPECT_TRUE(std::filesystem::exists("golden-output/consumer_golden_gtest.diff.png"));
}
