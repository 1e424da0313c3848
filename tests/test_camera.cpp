// The camera a render uses (raster::choose_camera): overrides change only what they name, and a
// change of projection leaves a camera that can form an image.
#include <doctest/doctest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <glm/geometric.hpp>
#include <string>

#include "cli_support.h"
#include "raster/camera.h"
#include "raster/image.h"

using namespace baryon;
using raster::Projection;

namespace {

// An orthographic camera as a scene file may give it: near behind the eye, its own fov unused.
raster::Camera orthographic_camera() {
    raster::Camera c;
    c.eye = {4.0f, 3.0f, 4.0f};
    c.target = {0.0f, 0.0f, 0.0f};
    c.projection = Projection::orthographic;
    c.ortho_height = 3.0f;
    c.fov_y_degrees = 10.0f;
    c.near = -10.0f;
    c.far = 20.0f;
    return c;
}

const glm::vec3 kLo(-1.0f), kHi(1.0f);

raster::CameraOverrides perspective(std::optional<float> fov = std::nullopt) {
    raster::CameraOverrides o;
    o.projection = Projection::perspective;
    o.fov_y_degrees = fov;
    return o;
}

}  // namespace

TEST_CASE("a camera made perspective keeps its eye and target, with the fov asked for or 45") {
    const raster::Camera ortho = orthographic_camera();
    const raster::Camera p = raster::choose_camera(ortho, kLo, kHi, 1.5f, perspective());
    CHECK(p.projection == Projection::perspective);
    CHECK(p.eye == ortho.eye);
    CHECK(p.target == ortho.target);
    CHECK(p.up == ortho.up);
    CHECK(p.fov_y_degrees == 45.0f);
    CHECK(raster::choose_camera(ortho, kLo, kHi, 1.5f, perspective(30.0f)).fov_y_degrees == 30.0f);
}

TEST_CASE("a camera made perspective gets near and far refitted around the scene, near > 0") {
    const raster::Camera p =
        raster::choose_camera(orthographic_camera(), kLo, kHi, 1.5f, perspective());
    CHECK_NOTHROW(raster::check_camera(p));
    CHECK(p.near > 0.0f);
    // The box's corners lie between near and far along the view axis.
    const glm::vec3 forward = glm::normalize(p.target - p.eye);
    for (int i = 0; i < 8; ++i) {
        const glm::vec3 corner(i & 1 ? kHi.x : kLo.x, i & 2 ? kHi.y : kLo.y, i & 4 ? kHi.z : kLo.z);
        const float depth = glm::dot(corner - p.eye, forward);
        CHECK(depth > p.near);
        CHECK(depth < p.far);
    }
    // Near and far given with the switch win over the refit.
    raster::CameraOverrides o = perspective();
    o.near = 0.5f;
    o.far = 9.0f;
    const raster::Camera given = raster::choose_camera(orthographic_camera(), kLo, kHi, 1.5f, o);
    CHECK(given.near == 0.5f);
    CHECK(given.far == 9.0f);
}

TEST_CASE("asking a perspective camera for perspective changes nothing") {
    raster::Camera c;
    c.eye = {1.0f, 2.0f, 6.0f};
    c.fov_y_degrees = 33.0f;
    c.near = 0.7f;
    c.far = 70.0f;
    const raster::Camera p = raster::choose_camera(c, kLo, kHi, 1.5f, perspective());
    CHECK(p.eye == c.eye);
    CHECK(p.fov_y_degrees == 33.0f);
    CHECK(p.near == 0.7f);
    CHECK(p.far == 70.0f);
}

TEST_CASE(
    "--perspective renders a scene's orthographic camera in perspective, with "
    "--orthographic it is bad usage") {
    using namespace baryon::test;
    const std::filesystem::path scene = scratch("ortho.json");
    std::ofstream(scene) << R"({"baryon": 1,
      "camera": {"eye": [4, 3, 4], "target": [0, 0, 0], "projection": "orthographic",
                 "height": 3, "near": -10, "far": 20},
      "meshes": {"box": {"cube": {}}}, "nodes": [{"mesh": "box"}]})";
    const std::filesystem::path ortho = scratch("ortho.png"), persp = scratch("persp.png"),
                                narrow = scratch("narrow.png");
    const std::string common = scene.string() + " --size 64x48 -o ";
    REQUIRE(run_baryon("render " + common + ortho.string()).code == 0);
    REQUIRE(run_baryon("render " + common + persp.string() + " --perspective").code == 0);
    REQUIRE(run_baryon("render " + common + narrow.string() + " --perspective --fov 20").code == 0);
    const raster::Image a = raster::read_png(ortho), b = raster::read_png(persp),
                        c = raster::read_png(narrow);
    CHECK(a.pixels != b.pixels);
    CHECK(b.pixels != c.pixels);
    // A narrower field of view from the same eye: the box fills more of the picture.
    const auto covered = [](const raster::Image& image) {
        // The corner shows the background in every one of these views.
        const std::uint8_t* corner = image.at(0, 0);
        int n = 0;
        for (int y = 0; y < image.height; ++y)
            for (int x = 0; x < image.width; ++x)
                if (!std::equal(corner, corner + 3, image.at(x, y))) ++n;
        return n;
    };
    CHECK(covered(c) > covered(b));

    for (const char* args :
         {"--orthographic --perspective", "--perspective --orthographic", "--perspective=1"}) {
        CAPTURE(std::string(args));
        const std::filesystem::path out = scratch("bad.png");
        const Run r = run_baryon("render " + scene.string() + " " + args + " -o " + out.string());
        CHECK(r.code == 2);
        CHECK(r.err.find("--perspective") != std::string::npos);
        CHECK_FALSE(std::filesystem::exists(out));
    }
}
