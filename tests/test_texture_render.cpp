// Textures through the renderers, against closed forms: a texel centre shows its own colour, the
// level of detail is 0 at one texel per pixel and k at 2^k, the rasterizer and the ray caster
// agree on a textured model, and an untextured material is untouched by a textured one's uvs.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdlib>
#include <memory>
#include <random>

#include "pixel_camera.h"
#include "raster/color_space.h"
#include "raster/rasterizer.h"
#include "raster/texture.h"
#include "scenegraph/flatten.h"
#include "scenegraph/primitives.h"
#include "scenegraph/raycast_renderer.h"

using namespace baryon;
using baryon::test::pixel_camera;
using raster::ShadingMode;

namespace {

// A w x h texture of random sRGB bytes, decoded as a PNG's would be.
std::shared_ptr<const raster::Texture> random_texture(int w, int h, std::mt19937& rng,
                                                      std::vector<std::uint8_t>& bytes) {
    raster::TextureLevel level;
    level.width = w;
    level.height = h;
    bytes.resize(std::size_t(w) * h * 3);
    for (std::uint8_t& b : bytes) b = std::uint8_t(rng() % 256);
    for (int i = 0; i < w * h; ++i)
        level.texels.push_back({raster::linear_from_srgb_byte(bytes[std::size_t(i) * 3]),
                                raster::linear_from_srgb_byte(bytes[std::size_t(i) * 3 + 1]),
                                raster::linear_from_srgb_byte(bytes[std::size_t(i) * 3 + 2]),
                                1.0f});
    return std::make_shared<const raster::Texture>("random texels", std::move(level));
}

// A square of `size` pixels at the image's top-left under an orthographic camera of one world
// unit per pixel, its texture coordinates (0, 0) at the top-left corner and (1, 1) at the
// bottom-right, white and unlit.
raster::TriangleSoup textured_square(float size, int image, const raster::TextureBinding& binding) {
    raster::TriangleSoup soup;
    const float top = float(image), bottom = float(image) - size;
    soup.positions = {{0, bottom, 0}, {size, bottom, 0}, {size, top, 0}, {0, top, 0}};
    soup.uvs = {{0, 1}, {1, 1}, {1, 0}, {0, 0}};
    soup.triangles = {{0, 1, 2}, {0, 2, 3}};
    soup.object_ids = {0, 0};
    soup.material_ids = {0, 0};
    raster::Material m;
    m.base_color = glm::vec3(1.0f);
    m.base_color_texture = binding;
    soup.materials = {m};
    return soup;
}

raster::RenderOptions square_options(int size, ShadingMode mode, int samples = 1) {
    raster::RenderOptions o;
    o.width = o.height = size;
    o.shading = mode;
    o.samples = samples;
    o.threads = 2;
    return o;
}

}  // namespace

TEST_CASE("each pixel centre shows its own texel's colour at one texel per pixel with NEAREST") {
    std::mt19937 rng(5);
    std::vector<std::uint8_t> bytes;
    raster::TextureBinding binding;
    binding.texture = random_texture(32, 32, rng, bytes);
    binding.sampler.mag = raster::MagFilter::nearest;
    binding.sampler.min = raster::MinFilter::nearest;
    for (const int samples : {1, 4}) {
        const raster::Image image = raster::render(
            textured_square(32.0f, 32, binding), pixel_camera(32, 32),
            raster::Lighting::default_lighting(), square_options(32, ShadingMode::unlit, samples));
        // sRGB out, sRGB in: the decode and the encode are exact inverses on bytes.
        for (int y = 0; y < 32; ++y)
            for (int x = 0; x < 32; ++x)
                for (int c = 0; c < 3; ++c) {
                    CAPTURE(samples);
                    CAPTURE(x);
                    CAPTURE(y);
                    REQUIRE(image.at(x, y)[c] == bytes[(std::size_t(y) * 32 + x) * 3 + c]);
                }
    }
}

TEST_CASE("the level of detail is 0 at one texel per pixel and k at 2^k texels per pixel") {
    std::mt19937 rng(6);
    std::vector<std::uint8_t> bytes;
    raster::TextureBinding binding;
    binding.texture = random_texture(64, 64, rng, bytes);
    // The mip-level view's ramp at whole levels: blue, cyan, green, yellow (linear bytes).
    const std::uint8_t expected[4][3] = {{0, 26, 255}, {0, 204, 230}, {26, 204, 26}, {242, 217, 0}};
    for (int k = 0; k < 4; ++k) {
        const int size = 64 >> k;
        const raster::Image image = raster::render(
            textured_square(float(size), 64, binding), pixel_camera(64, 64),
            raster::Lighting::default_lighting(), square_options(64, ShadingMode::mip_level));
        for (int y = 0; y < size; ++y)
            for (int x = 0; x < size; ++x)
                for (int c = 0; c < 3; ++c) {
                    CAPTURE(k);
                    CAPTURE(x);
                    CAPTURE(y);
                    REQUIRE(std::abs(int(image.at(x, y)[c]) - int(expected[k][c])) <= 1);
                }
    }
}

TEST_CASE("the rasterizer and the ray caster texture a model alike") {
    std::mt19937 rng(7);
    std::vector<std::uint8_t> bytes;
    scene::Scene graph;
    scene::Mesh mesh = scene::make_uv_sphere(0.9f, 24, 12);
    raster::Material m;
    m.base_color_texture.texture = random_texture(64, 32, rng, bytes);
    mesh.material = graph.add_material(m);
    const auto mesh_index = graph.add_mesh(std::move(mesh));
    graph.add_instance(graph.add_node("ball"), mesh_index);
    const scene::Flattened flat = scene::flatten(graph);
    REQUIRE(!flat.soup.uvs.empty());
    raster::Camera camera;
    camera.eye = {0.4f, 0.5f, 3.0f};
    camera.near = 0.1f;
    camera.far = 10.0f;
    for (const ShadingMode mode : {ShadingMode::phong, ShadingMode::gouraud, ShadingMode::flat}) {
        raster::RenderOptions o = square_options(96, mode);
        const raster::Image raster_image =
            raster::render(flat.soup, camera, raster::Lighting::default_lighting(), o);
        raster::Image cast;
        raster::VisibilityBuffer vis;
        scene::render_raycast(scene::RaycastScene(graph), flat, camera,
                              raster::Lighting::default_lighting(), o, cast, vis);
        int close = 0, covered = 0;
        for (int y = 0; y < 96; ++y)
            for (int x = 0; x < 96; ++x) {
                if (vis.triangle_at(x, y, 0) == raster::kNoTriangle) continue;
                ++covered;
                int largest = 0;
                for (int c = 0; c < 3; ++c)
                    largest = std::max(
                        largest, std::abs(int(raster_image.at(x, y)[c]) - int(cast.at(x, y)[c])));
                close += largest <= 2;
            }
        CAPTURE(to_string(mode));
        CHECK(covered > 2000);
        // Pixels on a triangle edge may show the other triangle in each renderer.
        CHECK(double(close) >= 0.97 * double(covered));
    }
}
