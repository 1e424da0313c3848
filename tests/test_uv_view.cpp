// The uv teaching view and --texture-interpolation: texture coordinates interpolated with the
// perspective-correct barycentric coordinates agree with the ray caster's (which finds them on
// the triangle in world space); affine interpolation agrees on a plane facing the camera and
// bends where the plane recedes.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdlib>
#include <vector>

#include "raster/rasterizer.h"
#include "scenegraph/flatten.h"
#include "scenegraph/raycast_renderer.h"

using namespace baryon;
using raster::ShadingMode;
using raster::TextureInterpolation;

namespace {

// A quad of two triangles with texture coordinates spanning [0, 1]^2 once (no seam inside).
struct UvQuad {
    scene::Scene graph;
    scene::Flattened flat;
    UvQuad(const glm::vec3 corner[4]) {
        scene::Mesh mesh;
        mesh.positions.assign(corner, corner + 4);
        mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
        graph.add_instance(graph.add_node("quad"), graph.add_mesh(std::move(mesh)));
        flat = scene::flatten(graph);
        // flatten() keeps a single instance's vertices in order.
        REQUIRE(flat.soup.positions.size() == 4);
        flat.soup.uvs = {{0.0f, 1.0f}, {1.0f, 1.0f}, {1.0f, 0.0f}, {0.0f, 0.0f}};
    }
};

raster::RenderOptions uv_options(TextureInterpolation interpolation) {
    raster::RenderOptions o;
    o.width = 96;
    o.height = 72;
    o.shading = ShadingMode::uv;
    o.texture_interpolation = interpolation;
    o.threads = 2;
    return o;
}

raster::Image raster_image(const UvQuad& q, const raster::Camera& camera,
                           TextureInterpolation interpolation) {
    return raster::render(q.flat.soup, camera, raster::Lighting::default_lighting(),
                          uv_options(interpolation));
}

raster::Image raycast_image(const UvQuad& q, const raster::Camera& camera) {
    const scene::RaycastScene rays(q.graph);
    raster::Image image;
    raster::VisibilityBuffer vis;
    scene::render_raycast(rays, q.flat, camera, raster::Lighting::default_lighting(),
                          uv_options(TextureInterpolation::perspective), image, vis);
    return image;
}

// The largest difference of a red or green byte over pixels both images cover, and how many
// such pixels there are.
int largest_difference(const raster::Image& a, const raster::Image& b, int& covered) {
    int largest = 0;
    covered = 0;
    for (int y = 0; y < a.height; ++y)
        for (int x = 0; x < a.width; ++x) {
            const std::uint8_t* p = a.at(x, y);
            const std::uint8_t* r = b.at(x, y);
            // Background is (0.08, 0.09, 0.11) in linear bytes: blue 28, where uv has blue 0.
            if (p[2] != 0 || r[2] != 0) continue;
            ++covered;
            for (int c = 0; c < 2; ++c)
                largest = std::max(largest, std::abs(int(p[c]) - int(r[c])));
        }
    return largest;
}

}  // namespace

TEST_CASE("the uv view shows (u, v) at each pixel centre under an orthographic camera") {
    // One world unit per pixel; the quad spans the image, u across and v down.
    const glm::vec3 corner[4] = {{0, 0, 0}, {96, 0, 0}, {96, 72, 0}, {0, 72, 0}};
    const UvQuad quad(corner);
    raster::Camera camera;
    camera.projection = raster::Projection::orthographic;
    camera.eye = {48, 36, 5};
    camera.target = {48, 36, 0};
    camera.ortho_height = 72;
    camera.near = 1;
    camera.far = 10;
    for (const TextureInterpolation mode :
         {TextureInterpolation::perspective, TextureInterpolation::affine}) {
        const raster::Image image = raster_image(quad, camera, mode);
        for (int y = 0; y < 72; ++y)
            for (int x = 0; x < 96; ++x) {
                const float u = (float(x) + 0.5f) / 96.0f, v = (float(y) + 0.5f) / 72.0f;
                CAPTURE(x);
                CAPTURE(y);
                REQUIRE(std::abs(int(image.at(x, y)[0]) - int(std::lround(u * 255.0f))) <= 1);
                REQUIRE(std::abs(int(image.at(x, y)[1]) - int(std::lround(v * 255.0f))) <= 1);
                REQUIRE(int(image.at(x, y)[2]) == 0);
            }
    }
}

TEST_CASE("perspective-correct uv agrees with the ray caster, affine bends on a receding floor") {
    // A floor seen at a grazing angle: its far end is many times smaller on screen than its
    // near end, which is where screen-space interpolation goes wrong.
    const glm::vec3 corner[4] = {{-1, 0, 0.5f}, {1, 0, 0.5f}, {1, 0, -6}, {-1, 0, -6}};
    const UvQuad floor(corner);
    raster::Camera camera;
    camera.eye = {0.0f, 0.6f, 1.6f};
    camera.target = {0.0f, 0.0f, -1.5f};
    camera.near = 0.1f;
    camera.far = 20.0f;
    const raster::Image cast = raycast_image(floor, camera);
    int covered = 0;
    const int perspective = largest_difference(
        raster_image(floor, camera, TextureInterpolation::perspective), cast, covered);
    CHECK(covered > 1500);
    CHECK(perspective <= 2);
    const int affine = largest_difference(raster_image(floor, camera, TextureInterpolation::affine),
                                          cast, covered);
    CHECK(affine > 40);
}

TEST_CASE("affine and perspective-correct uv agree on a plane facing the camera") {
    const glm::vec3 corner[4] = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
    const UvQuad quad(corner);
    raster::Camera camera;
    camera.eye = {0.0f, 0.0f, 3.0f};
    camera.target = {0.0f, 0.0f, 0.0f};
    camera.near = 0.1f;
    camera.far = 10.0f;
    int covered = 0;
    const int difference =
        largest_difference(raster_image(quad, camera, TextureInterpolation::perspective),
                           raster_image(quad, camera, TextureInterpolation::affine), covered);
    CHECK(covered > 1500);
    CHECK(difference <= 1);
}
