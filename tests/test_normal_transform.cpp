// The normal transform as a choice: M_L^-T (right), M_L like a direction (the lecture's mistake)
// and none, in flatten(), in the ray caster, and on the command line.
#include <doctest/doctest.h>

#include <algorithm>
#include <cstring>
#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/trigonometric.hpp>

#include "cli_support.h"
#include "raster/image.h"
#include "raster/rasterizer.h"
#include "scenegraph/flatten.h"
#include "scenegraph/mesh.h"
#include "scenegraph/primitives.h"
#include "scenegraph/raycast.h"
#include "scenegraph/raycast_renderer.h"

using namespace baryon;
using namespace baryon::scene;
using baryon::test::run_baryon;
using baryon::test::scratch;

namespace {

constexpr NormalTransform kAll[] = {NormalTransform::inverse_transpose, NormalTransform::direction,
                                    NormalTransform::none};

// The lecture's example: a sphere under the non-uniform scale (2, 0.5, 1), turned and moved.
LocalTransform stretched() {
    return LocalTransform::from_trs({0.3f, -0.2f, 0.1f},
                                    glm::angleAxis(glm::radians(30.0f), glm::vec3(0, 0, 1)),
                                    {2.0f, 0.5f, 1.0f});
}

Scene ellipsoid(Mesh mesh) {
    Scene s;
    s.add_instance(s.add_node("ellipsoid", stretched()), s.add_mesh(std::move(mesh)));
    return s;
}

Flattened flat_with(const Scene& s, NormalTransform how) {
    return flatten(s, FlattenOptions{0, how});
}

// The largest |cos| between a corner's rendering normal and the two world edges of its triangle
// that meet there, over every corner of every triangle.
float largest_edge_cosine(const raster::TriangleSoup& soup) {
    float largest = 0.0f;
    for (const glm::uvec3& t : soup.triangles)
        for (int k = 0; k < 3; ++k) {
            const glm::vec3 p = soup.positions[t[k]];
            const glm::vec3 n = soup.normals[t[k]];
            for (const int other : {(k + 1) % 3, (k + 2) % 3}) {
                const glm::vec3 edge = glm::normalize(soup.positions[t[other]] - p);
                largest = std::max(largest, std::abs(glm::dot(n, edge)));
            }
        }
    return largest;
}

bool same_bytes(const std::vector<glm::vec3>& a, const std::vector<glm::vec3>& b) {
    return a.size() == b.size() &&
           std::memcmp(a.data(), b.data(), a.size() * sizeof(glm::vec3)) == 0;
}

}  // namespace

TEST_CASE("normal transform names read back: inverse-transpose, direction, none") {
    for (const NormalTransform how : kAll) CHECK(parse_normal_transform(to_string(how)) == how);
    CHECK(std::string(to_string(NormalTransform::inverse_transpose)) == "inverse-transpose");
    CHECK_FALSE(parse_normal_transform("inverse_transpose"));
    CHECK_FALSE(parse_normal_transform(""));
}

TEST_CASE(
    "normal transform: inverse-transpose normals stay perpendicular to the edges of an "
    "ellipsoid, direction normals do not") {
    // Every corner of a faceted sphere carries its face's normal, which is perpendicular to the
    // face's edges in model space: the lecture's claim is exactly which transform keeps it so.
    const Scene s = ellipsoid(faceted(make_uv_sphere(1.0f, 24, 12)));
    CHECK(largest_edge_cosine(flat_with(s, NormalTransform::inverse_transpose).soup) < 1e-4f);
    CHECK(largest_edge_cosine(flat_with(s, NormalTransform::direction).soup) > 0.5f);
    CHECK(largest_edge_cosine(flat_with(s, NormalTransform::none).soup) > 0.5f);
}

TEST_CASE(
    "normal transform: under a uniform scale and a rotation direction equals "
    "inverse-transpose") {
    // M_L = s R: M_L n and M_L^-T n differ only in length, so after renormalising they agree.
    Scene s;
    s.add_instance(s.add_node("turned", LocalTransform::from_trs(
                                            {1, 2, 3}, glm::angleAxis(0.7f, glm::vec3(0, 1, 0)),
                                            glm::vec3(2.5f))),
                   s.add_mesh(make_torus(1.0f, 0.3f, 16, 8)));
    const Flattened right = flat_with(s, NormalTransform::inverse_transpose);
    const Flattened direction = flat_with(s, NormalTransform::direction);
    for (std::size_t i = 0; i < right.soup.normals.size(); ++i)
        CHECK(glm::dot(right.soup.normals[i], direction.soup.normals[i]) ==
              doctest::Approx(1.0f).epsilon(1e-5));
}

TEST_CASE("normal transform none leaves the model-space normals as they are, renormalised") {
    Mesh mesh = make_uv_sphere(1.0f, 12, 6);
    for (glm::vec3& n : mesh.normals) n *= 3.0f;  // not unit: flatten renormalises
    const std::vector<glm::vec3> model = mesh.normals;
    const Flattened f = flat_with(ellipsoid(std::move(mesh)), NormalTransform::none);
    REQUIRE(f.soup.normals.size() == model.size());
    for (std::size_t i = 0; i < model.size(); ++i)
        CHECK(f.soup.normals[i] == model[i] / glm::length(model[i]));
}

TEST_CASE(
    "normal transform: inverse-transpose is flatten's default, and the choice changes "
    "only the rendering normals") {
    const Scene s = ellipsoid(make_uv_sphere(1.0f, 16, 8));
    const Flattened plain = flatten(s);
    const Flattened right = flat_with(s, NormalTransform::inverse_transpose);
    CHECK(same_bytes(plain.soup.normals, right.soup.normals));
    for (const NormalTransform how : kAll) {
        CAPTURE(to_string(how));
        const Flattened f = flat_with(s, how);
        // Positions, winding and so the geometric normal are the triangle's own.
        CHECK(same_bytes(f.soup.positions, plain.soup.positions));
        CHECK(f.soup.triangles == plain.soup.triangles);
        CHECK(f.soup.material_ids == plain.soup.material_ids);
        if (how != NormalTransform::inverse_transpose)
            CHECK_FALSE(same_bytes(f.soup.normals, plain.soup.normals));
    }
}

TEST_CASE(
    "normal transform: a mirrored instance keeps outward normals with inverse-transpose "
    "and direction") {
    Scene s;
    s.add_instance(s.add_node("mirror", LocalTransform::from_trs({}, {1, 0, 0, 0}, {-2, 1, 0.5f})),
                   s.add_mesh(make_uv_sphere(1.0f, 16, 8)));
    for (const NormalTransform how :
         {NormalTransform::inverse_transpose, NormalTransform::direction}) {
        const Flattened f = flat_with(s, how);
        for (std::size_t i = 0; i < f.soup.positions.size(); ++i)
            CHECK(glm::dot(f.soup.normals[i], f.soup.positions[i]) > 0.0f);
    }
}

TEST_CASE(
    "normal transform: the ray caster's shading normal follows the option, its geometric "
    "normal does not") {
    const Scene s = ellipsoid(make_uv_sphere(1.0f, 32, 16));
    Ray ray;
    ray.origin = {0.9f, 1.5f, 5.0f};
    ray.direction = glm::vec3(0.8f, 0.1f, 0.0f) - ray.origin;
    std::optional<Hit> hits[3];
    for (int i = 0; i < 3; ++i) {
        const RaycastScene rays(s, kAll[i]);
        hits[i] = rays.raycast(ray);
        REQUIRE(hits[i]);
        // The same hit as the brute-force reference with the same option.
        const std::optional<Hit> brute = raycast_brute_force(s, ray, kAll[i]);
        REQUIRE(brute);
        CHECK(brute->shading_normal == hits[i]->shading_normal);
        // The vertex normals moved by the chosen matrix and renormalised, as flatten() writes
        // them, then blended as the rasterizer blends them.
        const Mesh& mesh = s.meshes[hits[i]->mesh];
        const glm::uvec3 t = mesh.triangles[hits[i]->triangle];
        const glm::vec3 b = hits[i]->barycentric;
        const Transform world(s.nodes[0].local.parent_from_local());
        const glm::mat3 n = rendering_normal_matrix(world, kAll[i]);
        const glm::vec3 expected = glm::normalize(b.x * glm::normalize(n * mesh.normals[t.x]) +
                                                  b.y * glm::normalize(n * mesh.normals[t.y]) +
                                                  b.z * glm::normalize(n * mesh.normals[t.z]));
        CHECK(glm::dot(hits[i]->shading_normal, expected) == doctest::Approx(1.0f).epsilon(1e-6));
    }
    for (int i = 1; i < 3; ++i) {
        CHECK(hits[i]->triangle == hits[0]->triangle);
        CHECK(hits[i]->geometric_normal == hits[0]->geometric_normal);
        CHECK(glm::dot(hits[i]->shading_normal, hits[0]->shading_normal) < 0.99f);
    }
}

TEST_CASE(
    "normal transform: the ray-cast renderer shades with the chosen soup, identically for "
    "1 and 3 threads") {
    const Scene s = ellipsoid(make_uv_sphere(1.0f, 24, 12));
    raster::Camera camera;
    camera.eye = {0, 0, 5};
    camera.near = 1.0f;
    camera.far = 10.0f;
    const raster::Lighting lighting = raster::Lighting::default_lighting();
    raster::RenderOptions o;
    o.width = 64;
    o.height = 48;
    std::vector<raster::Image> images;
    for (const NormalTransform how : kAll)
        for (const int threads : {1, 3}) {
            const Flattened f = flat_with(s, how);
            const RaycastScene rays(s, how);
            o.threads = threads;
            raster::Image image;
            raster::VisibilityBuffer visibility;
            render_raycast(rays, f, camera, lighting, o, image, visibility);
            // The rasterizer draws the same soup with the same normals.
            raster::Renderer renderer(threads);
            raster::Image rastered;
            renderer.render(f.soup, camera, lighting, o, rastered);
            images.push_back(image);
            images.push_back(rastered);
        }
    for (std::size_t i = 0; i < 3; ++i) {
        CHECK(images[4 * i].pixels == images[4 * i + 2].pixels);      // raycast, 1 vs 3 threads
        CHECK(images[4 * i + 1].pixels == images[4 * i + 3].pixels);  // raster, 1 vs 3 threads
    }
    CHECK(images[0].pixels != images[4].pixels);  // direction looks different
    CHECK(images[0].pixels != images[8].pixels);  // and so does none
}

TEST_CASE("--normal-transform changes render and pick, an unknown one exits 2 naming the three") {
    const std::string ellipsoid =
        std::string(BARYON_SOURCE_DIR) + "/examples/scenes/ellipsoid.json";
    const auto out = scratch("nt.png");
    std::vector<raster::Image::Pixels> images;
    for (const char* how : {"inverse-transpose", "direction", "none"}) {
        for (const char* renderer : {"raster", "raycast"}) {
            REQUIRE(run_baryon("render " + ellipsoid + " --size 80x60 --renderer " + renderer +
                               " --normal-transform " + how + " -o " + out.string())
                        .code == 0);
            images.push_back(raster::read_png(out).pixels);
        }
    }
    CHECK(images[0] != images[2]);
    CHECK(images[0] != images[4]);
    CHECK(images[1] != images[3]);
    CHECK(images[1] != images[5]);
    // The default is inverse-transpose.
    REQUIRE(run_baryon("render " + ellipsoid + " --size 80x60 -o " + out.string()).code == 0);
    CHECK(raster::read_png(out).pixels == images[0]);

    const std::string pick = "pick " + ellipsoid + " --pixel 230,130 --json";
    const auto right = run_baryon(pick);
    const auto wrong = run_baryon(pick + " --normal-transform direction");
    REQUIRE(right.code == 0);
    REQUIRE(wrong.code == 0);
    REQUIRE(right.out.find("\"hit\": true") != std::string::npos);
    const auto field = [](const std::string& json, const std::string& key) {
        const auto at = json.find("\"" + key + "\"");
        return json.substr(at, json.find(']', at) - at);
    };
    CHECK(field(right.out, "normal") == field(wrong.out, "normal"));
    CHECK(field(right.out, "shading_normal") != field(wrong.out, "shading_normal"));
    CHECK(field(right.out, "position") == field(wrong.out, "position"));

    const auto crosscheck = run_baryon("render " + ellipsoid +
                                       " --size 80x60 --crosscheck --crosscheck-threshold 0.99 "
                                       "--normal-transform none -o " +
                                       out.string());
    CHECK(crosscheck.code == 0);

    std::filesystem::remove(out);
    const auto bad = run_baryon("render --normal-transform transpose -o " + out.string());
    CHECK(bad.code == 2);
    CHECK(bad.err.find("inverse-transpose, direction, none") != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(out));
    CHECK(run_baryon("pick --ray 0,5,0,0,-1,0 --normal-transform").code == 2);
    CHECK(
        run_baryon("bench builtin:sphere:200 --frames 1 --size 16x16 --normal-transform direction")
            .code == 0);
}
