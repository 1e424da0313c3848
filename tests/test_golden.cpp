// Golden images: a fixed set of scenes x modes rendered and compared with the reference PNGs in
// golden/. On a mismatch the actual image and a difference image are written to the build
// folder and their paths printed. `BARYON_UPDATE_GOLDEN=1 make test` rewrites the references;
// a missing reference fails (it is never created silently).
#include <doctest/doctest.h>

#include <cstdlib>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "raster/compare.h"
#include "raster/panels.h"
#include "raster/rasterizer.h"
#include "scenegraph/default_scene.h"
#include "scenegraph/flatten.h"
#include "scenegraph/primitives.h"

using namespace baryon;
using raster::ShadingMode;
namespace fs = std::filesystem;

namespace {

struct GoldenScene {
    raster::TriangleSoup soup;
    raster::Camera camera;
    raster::Lighting lighting;
};

raster::Material material(glm::vec3 color, float specular = 0.5f, float shininess = 24.0f) {
    raster::Material m;
    m.base_color = color;
    m.specular = specular;
    m.shininess = shininess;
    return m;
}

GoldenScene default_scene() {
    const scene::Scene s = scene::make_default_scene();
    return {scene::flatten(s).soup, *s.camera, *s.lighting};
}

GoldenScene sphere(int segments, int rings) {
    scene::Scene s;
    scene::Mesh mesh = scene::make_uv_sphere(1.0f, segments, rings);
    mesh.material = s.add_material(material({0.85f, 0.35f, 0.2f}, 0.7f, 30.0f));
    s.add_instance(s.add_node("sphere"), s.add_mesh(std::move(mesh)));
    raster::Camera camera;
    camera.eye = {0.0f, 0.6f, 3.2f};
    camera.near = 1.0f;
    camera.far = 6.0f;
    return {scene::flatten(s).soup, camera, raster::Lighting::default_lighting()};
}

// One cone mesh under a 4x4 grid of nodes: turned, stretched and one mirrored.
GoldenScene instanced() {
    scene::Scene s;
    scene::Mesh cone = scene::make_cone(0.4f, 0.9f, 24);
    cone.material = s.add_material(material({0.3f, 0.65f, 0.35f}));
    const scene::MeshId mesh = s.add_mesh(std::move(cone));
    for (int i = 0; i < 16; ++i) {
        const float x = float(i % 4) - 1.5f, z = float(i / 4) - 1.5f;
        const glm::quat turn =
            glm::angleAxis(0.4f * float(i), glm::normalize(glm::vec3(1, 0.5f, 0.2f)));
        const glm::vec3 scale(1.0f, 0.6f + 0.1f * float(i % 5), i == 5 ? -1.0f : 1.0f);
        s.add_instance(s.add_node("cone_" + std::to_string(i),
                                  scene::LocalTransform::from_trs({x, 0, z}, turn, scale)),
                       mesh);
    }
    raster::Camera camera;
    camera.eye = {3.5f, 3.0f, 4.5f};
    camera.target = {0, 0, 0};
    camera.near = 2.0f;
    camera.far = 12.0f;
    return {scene::flatten(s).soup, camera, raster::Lighting::default_lighting()};
}

// A floor that runs far behind the eye, and boxes close to the camera that the near plane cuts.
GoldenScene near_plane_crossing() {
    scene::Scene s;
    scene::Mesh floor = scene::make_plane(40.0f, 4);
    floor.material = s.add_material(material({0.6f, 0.6f, 0.65f}, 0.1f, 8.0f));
    const scene::MeshId floor_mesh = s.add_mesh(std::move(floor));
    scene::Mesh box = scene::make_cube(1.0f);
    box.material = s.add_material(material({0.2f, 0.4f, 0.85f}));
    const scene::MeshId box_mesh = s.add_mesh(std::move(box));
    s.add_instance(s.add_node("floor"), floor_mesh);
    const glm::vec3 spots[] = {
        {0.0f, 0.5f, 0.0f}, {-1.2f, 0.5f, 3.0f}, {1.0f, 0.6f, 3.6f}, {2.5f, 0.5f, -3.0f}};
    for (int i = 0; i < 4; ++i)
        s.add_instance(
            s.add_node("box_" + std::to_string(i), scene::LocalTransform::from_trs(spots[i])),
            box_mesh);
    raster::Camera camera;
    camera.eye = {0.3f, 0.9f, 4.0f};
    camera.target = {0.0f, 0.4f, -2.0f};
    camera.near = 0.3f;
    camera.far = 50.0f;
    return {scene::flatten(s).soup, camera, raster::Lighting::default_lighting()};
}

raster::RenderOptions options(ShadingMode mode, int w = 256, int h = 192) {
    raster::RenderOptions o;
    o.width = w;
    o.height = h;
    o.shading = mode;
    o.threads = 2;
    return o;
}

raster::Image render(const GoldenScene& g, const raster::RenderOptions& o) {
    raster::Renderer renderer(o.threads);
    raster::Image image;
    renderer.render(g.soup, g.camera, g.lighting, o, image);
    return image;
}

// Debug and Release builds give identical bits today (no FMA contraction, no fast-math); the
// tolerance leaves room only for last-bit differences of libm between machines.
const raster::Tolerance kTolerance{2.0f / 255.0f, std::nullopt, 0.0005};

void check_golden(const std::string& name, const raster::Image& actual) {
    const fs::path golden = fs::path(BARYON_SOURCE_DIR) / "golden" / (name + ".png");
    const char* update = std::getenv("BARYON_UPDATE_GOLDEN");
    if (update && std::string(update) == "1") {
        raster::write_png(actual, golden);
        MESSAGE("updated " << golden.string());
        return;
    }
    if (!fs::exists(golden)) {
        FAIL_CHECK("missing golden " << golden.string()
                                     << " (create it with BARYON_UPDATE_GOLDEN=1 make test)");
        return;
    }
    const raster::Image expected = raster::read_png(golden);
    REQUIRE(expected.width == actual.width);
    REQUIRE(expected.height == actual.height);
    const raster::ImageDifference d = raster::compare(expected, actual, kTolerance.threshold);
    if (raster::within(d, kTolerance)) return;
    const fs::path dir = fs::path(BARYON_TEST_TMP) / "golden";
    fs::create_directories(dir);
    const fs::path actual_path = dir / (name + ".actual.png");
    const fs::path diff_path = dir / (name + ".diff.png");
    raster::write_png(actual, actual_path);
    raster::write_png(
        raster::side_by_side(expected, actual,
                             raster::difference_image(expected, actual, kTolerance.threshold)),
        diff_path);
    FAIL_CHECK(name << ": " << d.bad_pixels << " pixels differ by more than "
                    << kTolerance.threshold << " (largest " << d.max_difference << ", PSNR "
                    << d.psnr_db << " dB)\n  expected: " << golden.string()
                    << "\n  actual:   " << actual_path.string()
                    << "\n  diff:     " << diff_path.string() << " (expected | actual | diff)");
}

const ShadingMode kLitModes[] = {ShadingMode::flat, ShadingMode::gouraud, ShadingMode::phong,
                                 ShadingMode::unlit};

void check_all_modes(const std::string& name, const GoldenScene& scene) {
    for (ShadingMode mode : kLitModes) {
        CAPTURE(raster::to_string(mode));
        check_golden(name + "_" + raster::to_string(mode), render(scene, options(mode)));
    }
}

}  // namespace

TEST_CASE("golden: the default scene in every lit mode") {
    check_all_modes("default", default_scene());
}

TEST_CASE("golden: a coarse sphere in every lit mode") {
    check_all_modes("sphere_coarse", sphere(12, 6));
}

TEST_CASE("golden: a fine sphere in every lit mode") {
    check_all_modes("sphere_fine", sphere(64, 32));
}

TEST_CASE("golden: an instanced scene in every lit mode") {
    check_all_modes("instanced", instanced());
}

TEST_CASE("golden: a scene crossing the near plane in every lit mode") {
    check_all_modes("near_plane", near_plane_crossing());
}

TEST_CASE("golden: the teaching views") {
    const GoldenScene coarse = sphere(12, 6);
    const GoldenScene world = default_scene();
    check_golden("teach_barycentric", render(coarse, options(ShadingMode::barycentric)));
    check_golden("teach_normal", render(world, options(ShadingMode::normal)));
    check_golden("teach_depth", render(world, options(ShadingMode::depth)));
    raster::RenderOptions wire = options(ShadingMode::phong);
    wire.wireframe = true;
    check_golden("teach_wireframe", render(coarse, wire));
    wire.shading = ShadingMode::barycentric;
    wire.wireframe_color = glm::vec3(1.0f);
    check_golden("teach_barycentric_wireframe", render(world, wire));

    std::vector<raster::Image> panels;
    std::vector<std::string> labels;
    for (ShadingMode mode : {ShadingMode::flat, ShadingMode::gouraud, ShadingMode::phong}) {
        panels.push_back(render(coarse, options(mode, 160, 160)));
        labels.push_back(raster::to_string(mode));
    }
    check_golden("teach_compare_shading", raster::compose_panels(panels, labels, 3));
}

TEST_CASE("a golden comparison fails for a perturbed image") {
    // The check itself must be able to fail: a render with one mode swapped is not its golden.
    const GoldenScene coarse = sphere(12, 6);
    const raster::Image flat = render(coarse, options(ShadingMode::flat));
    const raster::Image phong = render(coarse, options(ShadingMode::phong));
    CHECK_FALSE(raster::within(raster::compare(flat, phong, kTolerance.threshold), kTolerance));
    raster::Image nudged = phong;
    nudged.at(100, 100)[0] ^= 0x40;
    CHECK(raster::within(raster::compare(phong, nudged, kTolerance.threshold), kTolerance));
    for (int i = 0; i < 200; ++i) nudged.at(i, 96)[1] ^= 0x40;
    CHECK_FALSE(raster::within(raster::compare(phong, nudged, kTolerance.threshold), kTolerance));
}
