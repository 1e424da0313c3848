// `pick --trace` (RaycastScene::trace), `pick --triangle` and the numbers pick prints: the
// lecture's steps for a hit, t versus distance once M_L scales, and no "-0" anywhere.
#include <doctest/doctest.h>

#include <cmath>
#include <fstream>
#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/trigonometric.hpp>
#include <nlohmann/json.hpp>
#include <random>
#include <regex>
#include <string>

#include "cli_support.h"
#include "scenegraph/default_scene.h"
#include "scenegraph/flatten.h"
#include "scenegraph/primitives.h"
#include "scenegraph/raycast.h"

using namespace baryon;
using namespace baryon::scene;
using namespace baryon::test;

namespace {

// One triangle, (0,0,0), (4,0,0), (0,4,0), facing +z, under a node `transform` (JSON members).
fs::path triangle_scene(const std::string& name, const std::string& transform) {
    write_file("tri.obj", "v 0 0 0\nv 4 0 0\nv 0 4 0\nvn 0 0 1\nf 1//1 2//1 3//1\n");
    return write_file(name, R"({"baryon": 1, "meshes": {"tri": {"file": "tri.obj"}},
      "nodes": [{"name": "big", )" +
                                transform + R"(, "mesh": "tri"}]})");
}

nlohmann::json pick_json(const std::string& args) {
    const Run r = run_baryon("pick " + args + " --json");
    REQUIRE(r.code == 0);
    return nlohmann::json::parse(r.out);
}

nlohmann::json vec(double x, double y, double z) {
    return {x, y, z};
}

// Every number in `text` that reads as zero with a minus sign: "-0", "-0.0", "-0e+00".
std::vector<std::string> negative_zeros(const std::string& text) {
    static const std::regex number(R"(-?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?)");
    std::vector<std::string> out;
    for (auto it = std::sregex_iterator(text.begin(), text.end(), number);
         it != std::sregex_iterator(); ++it) {
        const std::string s = it->str();
        if (s[0] == '-' && std::stod(s) == 0.0) out.push_back(s);
    }
    return out;
}

}  // namespace

TEST_CASE("pick --trace under a scale of 2: t is not distance, model and world distances differ") {
    const fs::path scene = triangle_scene("scaled.json", R"("scale": 2)");
    // World (-2, 2, 5) down -z: the model-space ray starts at (-1, 1, 2.5)... moved to hit inside.
    const nlohmann::json j = pick_json(scene.string() + " --ray 2,2,5,0,0,-1 --trace");
    REQUIRE(j["hit"] == true);
    CHECK(j["node"] == "big/tri/tri");
    CHECK(j["t"] == 5.0);
    CHECK(j["model_origin"] == vec(1, 1, 2.5));      // M^-1 o
    CHECK(j["model_direction"] == vec(0, 0, -0.5));  // M_L^-1 d, not renormalised
    CHECK(j["model_direction_length"] == 0.5);
    CHECK(j["model_distance"] == 2.5);  // t |M_L^-1 d|
    CHECK(j["world_distance"] == 5.0);  // t |d|
    CHECK(j["model_point"] == vec(1, 1, 0));
    CHECK(j["corners_model"] == nlohmann::json{vec(0, 0, 0), vec(4, 0, 0), vec(0, 4, 0)});
    CHECK(j["corners_world"] == nlohmann::json{vec(0, 0, 0), vec(8, 0, 0), vec(0, 8, 0)});
    CHECK(j["vertex_normals_world"] == nlohmann::json{vec(0, 0, 1), vec(0, 0, 1), vec(0, 0, 1)});
    CHECK(j["barycentric"] == vec(0.5, 0.25, 0.25));
    CHECK(j["blended_normal"] == vec(0, 0, 1));
    CHECK(j["shading_normal"] == vec(0, 0, 1));
    REQUIRE(j["instances"].size() == 1);
    const nlohmann::json& entry = j["instances"][0];
    CHECK(entry["nearest"] == true);
    CHECK(entry["hit"] == true);
    CHECK(entry["node"] == "big/tri/tri");
    CHECK(entry["object"] == 0);
    CHECK(entry["box_t"].get<double>() <= 5.0);
    CHECK(entry["model_distance"] == 2.5);

    // With |d| = 2, t halves and both distances stay.
    const nlohmann::json fast = pick_json(scene.string() + " --ray 2,2,5,0,0,-2 --trace");
    CHECK(fast["t"] == 2.5);
    CHECK(fast["model_direction_length"] == 1.0);
    CHECK(fast["model_distance"] == 2.5);
    CHECK(fast["world_distance"] == 5.0);

    // The text is the worked example, one step a line, in the lecture's order.
    const Run text = run_baryon("pick " + scene.string() + " --ray 2,2,5,0,0,-1 --trace");
    REQUIRE(text.code == 0);
    std::size_t at = 0;
    for (const char* step :
         {"1. world -> model, by M^-1", "model origin M^-1 o = 1, 1, 2.5",
          "model direction M_L^-1 d = 0, 0, -0.5", "|M_L^-1 d| = 0.5, |d| = 1",
          "2. intersect in model space", "t = 5 (the same t",
          "barycentric (alpha, beta, gamma) = 0.5, 0.25, 0.25", "model distance t |M_L^-1 d| = 2.5",
          "3. model -> world, by M", "p2 = 8, 0, 0", "world distance t |d| = 5",
          "4. normals to world, by M_L^-T", "blended alpha n1 + beta n2 + gamma n3 = 0, 0, 1",
          "shading normal (the blend made unit: blend / |blend|)"}) {
        const std::size_t found = text.out.find(step, at);
        CHECK_MESSAGE(found != std::string::npos, step);
        if (found != std::string::npos) at = found;
    }
    // A miss traces too: no hit, no steps.
    const nlohmann::json miss = pick_json(scene.string() + " --ray 20,20,5,0,0,-1 --trace");
    CHECK(miss["hit"] == false);
    CHECK(miss["instances"].empty());
    CHECK(run_baryon("pick --ray 0,5,0,0,-1,0 --trace=yes").code == 2);
}

TEST_CASE("trace lists every instance whose box the ray enters, and marks raycast()'s hit") {
    const Scene scene = make_default_scene();
    const RaycastScene rays(scene);
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    int hits = 0;
    for (int i = 0; i < 200; ++i) {
        Ray ray;
        ray.origin = glm::vec3(6 * u(rng), 4 + 2 * u(rng), 6 * u(rng));
        ray.direction = glm::vec3(u(rng), -1.0f, u(rng));
        const std::optional<Hit> hit = rays.raycast(ray);
        const std::vector<InstanceTrace> traced = rays.trace(ray);
        int nearest = 0;
        for (std::size_t k = 0; k < traced.size(); ++k) {
            const InstanceTrace& e = traced[k];
            if (k > 0) CHECK(traced[k - 1].box_t <= e.box_t);
            // The model ray is the world ray by M^-1: back by M it is the world ray.
            const glm::vec3 o = e.world_from_model.point(e.model_origin);
            CHECK(glm::length(o - ray.origin) < 1e-4f * (1.0f + glm::length(ray.origin)));
            if (!e.nearest) continue;
            ++nearest;
            REQUIRE(hit);
            CHECK(e.object == hit->object);
            CHECK(e.hit->triangle == hit->triangle);
            CHECK(e.hit->t == hit->t);
            CHECK(glm::length(e.steps->blended_normal) > 0.0f);
            CHECK(glm::normalize(e.steps->blended_normal).y ==
                  doctest::Approx(hit->shading_normal.y).epsilon(1e-5));
        }
        CHECK(nearest == (hit ? 1 : 0));
        hits += hit ? 1 : 0;
    }
    CHECK(hits > 50);
}

TEST_CASE("pick's shading normal is the blend of flatten's world vertex normals, under any scale") {
    // A sphere squashed non-uniformly: blending model normals and then transforming would give
    // another direction than blending the world normals the rasterizer shades with.
    Scene s;
    const NodeId node =
        s.add_node("egg", LocalTransform::from_trs({0, 0, 0}, glm::quat(1, 0, 0, 0), {1, 3, 0.5f}));
    s.add_instance(node, s.add_mesh(make_uv_sphere(1.0f, 8, 5)));
    const Flattened flat = flatten(s);
    const RaycastScene rays(s);
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    int checked = 0;
    for (int i = 0; i < 100; ++i) {
        // One draw per declaration: the order in which a call's arguments are evaluated is
        // unspecified (GCC takes them right to left on x86-64, left to right on aarch64), and
        // the rays must be the same on every machine. y before x, as x86-64 drew them.
        const float origin_y = 5 * u(rng), origin_x = 5 * u(rng);
        const float direction_y = 0.3f * u(rng), direction_x = 0.3f * u(rng);
        Ray ray;
        ray.origin = glm::vec3(origin_x, origin_y, 5.0f);
        ray.direction = glm::vec3(direction_x, direction_y, -1.0f);
        const std::optional<Hit> hit = rays.raycast(ray);
        if (!hit) continue;
        const glm::uvec3 t = flat.soup.triangles[hit->triangle];  // one instance, not mirrored
        const glm::vec3& b = hit->barycentric;
        const glm::vec3 blend =
            glm::normalize(b.x * flat.soup.normals[t.x] + b.y * flat.soup.normals[t.y] +
                           b.z * flat.soup.normals[t.z]);
        CHECK(glm::dot(blend, hit->shading_normal) > 0.999999f);
        ++checked;
    }
    CHECK(checked > 10);
}

TEST_CASE("pick --triangle: the plane hit and signed weights, inside, outside and parallel") {
    const fs::path scene = triangle_scene("one.json", R"("translate": [0, 0, 1])");
    const nlohmann::json in =
        pick_json(scene.string() + " --ray 1,1,5,0,0,-2 --triangle big/tri/tri:0");
    CHECK(in["plane_t"] == 2.0);
    CHECK(in["plane_point"] == vec(1, 1, 1));
    CHECK(in["signed_barycentric"] == vec(0.5, 0.25, 0.25));
    CHECK(in["inside"] == true);
    CHECK(in["hit"] == true);
    CHECK(in["parallel"] == false);
    CHECK(in["corners_world"][1] == vec(4, 0, 1));
    CHECK(in["corners_model"][1] == vec(4, 0, 0));
    CHECK(in["plane_normal"] == vec(0, 0, 16));
    CHECK(in["in_range"] == true);
    CHECK(in["degenerate"] == false);
    CHECK(in["node"] == "big/tri/tri");
    CHECK(in["triangle"] == 0);

    // Inside the triangle, but behind the ray's origin: the lecture's t < 0 case.
    const nlohmann::json behind =
        pick_json(scene.string() + " --ray 1,1,-5,0,0,-1 --triangle big/tri/tri:0");
    CHECK(behind["plane_t"] == -6.0);
    CHECK(behind["inside"] == true);
    CHECK(behind["in_range"] == false);
    CHECK(behind["hit"] == false);

    const nlohmann::json out =
        pick_json(scene.string() + " --ray 3,3,5,0,0,-1 --triangle big/tri/tri:0");
    CHECK(out["signed_barycentric"] == vec(-0.5, 0.75, 0.75));
    CHECK(out["inside"] == false);
    CHECK(out["hit"] == false);

    const nlohmann::json parallel =
        pick_json(scene.string() + " --ray 1,1,5,1,0,0 --triangle big/tri/tri:0");
    CHECK(parallel["parallel"] == true);
    CHECK(parallel["plane_t"].is_null());
    CHECK(parallel["signed_barycentric"].is_null());
    CHECK(parallel["inside"] == false);

    const Run text =
        run_baryon("pick " + scene.string() + " --ray 3,3,5,0,0,-1 --triangle big/tri/tri:0");
    REQUIRE(text.code == 0);
    CHECK(text.out.find("signed barycentric (alpha, beta, gamma) = -0.5, 0.75, 0.75") !=
          std::string::npos);
    CHECK(text.out.find("inside (alpha, beta, gamma >= 0): no (alpha < 0)") != std::string::npos);
    const Run par =
        run_baryon("pick " + scene.string() + " --ray 1,1,5,1,0,0 --triangle big/tri/tri:0");
    REQUIRE(par.code == 0);
    CHECK(par.out.find("parallel") != std::string::npos);
    // The mesh may be named too, by name or number.
    CHECK(pick_json(scene.string() + " --ray 1,1,5,0,0,-1 --triangle big/tri/tri:0:0")["inside"] ==
          true);
}

TEST_CASE("pick --triangle on a singular instance: the flattened triangle spans no plane") {
    const fs::path scene = triangle_scene("flat.json", R"("scale": [1, 0, 1])");
    const nlohmann::json j =
        pick_json(scene.string() + " --ray 1,0,5,0,0,-1 --triangle big/tri/tri:0");
    CHECK(j["degenerate"] == true);
    CHECK(j["plane_normal"].is_null());
    CHECK(j["plane_t"].is_null());
    CHECK(j["inside"] == false);
    const Run text =
        run_baryon("pick " + scene.string() + " --ray 1,0,5,0,0,-1 --triangle big/tri/tri:0");
    REQUIRE(text.code == 0);
    CHECK(text.out.find("the corners are collinear") != std::string::npos);
}

TEST_CASE("pick --triangle with a bad path or index exits 2 naming what exists") {
    const fs::path scene = triangle_scene("bad.json", R"("translate": [0, 0, 1])");
    const std::string base = "pick " + scene.string() + " --ray 1,1,5,0,0,-1 --triangle ";
    const Run path = run_baryon(base + "big/tru:0");
    CHECK(path.code == 2);
    CHECK(path.err.find("no instance at node path 'big/tru'") != std::string::npos);
    CHECK(path.err.find("big/tri/tri") != std::string::npos);
    const Run index = run_baryon(base + "big/tri/tri:1");
    CHECK(index.code == 2);
    CHECK(index.err.find("has 1 triangles (0..0)") != std::string::npos);
    const Run mesh = run_baryon(base + "big/tri/tri:nope:0");
    CHECK(mesh.code == 2);
    CHECK(mesh.err.find("holds no mesh 'nope'") != std::string::npos);
    for (const std::string bad :
         {"big/tri/tri", "big/tri/tri:", ":0", "big/tri/tri:-1", "big/tri/tri:x"}) {
        CAPTURE(bad);
        CHECK(run_baryon(base + bad).code == 2);
    }
    CHECK(run_baryon(base + "big/tri/tri:0 --trace").code == 2);
}

TEST_CASE("no printed number reads -0 under a 180-degree rotation") {
    for (const char* axis : {"[0, 1, 0]", "[1, 0, 0]", "[0, 0, 1]"}) {
        CAPTURE(axis);
        const fs::path scene = triangle_scene(
            "turned.json", std::string(R"("rotate": {"axis": )") + axis + R"(, "degrees": 180})");
        for (const std::string& args :
             {"pick " + scene.string() + " --ray -1,1,5,0,0,-1",
              "pick " + scene.string() + " --ray -1,1,-5,0,0,1",
              "pick " + scene.string() + " --ray 1,-1,5,0,0,-1",
              "pick " + scene.string() + " --ray -1,1,5,0,0,-1 --trace",
              "pick " + scene.string() + " --ray 1,-1,-5,0,0,1 --trace",
              "pick " + scene.string() + " --ray -1,1,5,0,0,-1 --trace --json",
              "pick " + scene.string() + " --ray 1,-1,-5,0,0,1 --trace --json",
              "pick " + scene.string() + " --ray -1,1,5,0,0,-1 --triangle big/tri/tri:0",
              "pick " + scene.string() + " --ray 1,-1,-5,0,0,1 --triangle big/tri/tri:0 --json",
              "info " + scene.string() + " --world",
              "info " + scene.string() + " --world --json"}) {
            CAPTURE(args);
            const Run r = run_baryon(args);
            REQUIRE(r.code == 0);
            CHECK(negative_zeros(r.out).empty());
        }
    }
    // The check can fail: it sees a -0 where there is one.
    CHECK(negative_zeros("a -0, b -0.0 c 1e-0 -0.5 -1").size() == 2);
}

TEST_CASE("pick --pixel says what t measures: from the eye, or from the near plane") {
    const Run perspective = run_baryon("pick --pixel 400,300");
    REQUIRE(perspective.code == 0);
    CHECK(perspective.out.find("t is the distance from the eye") != std::string::npos);
    const Run ortho = run_baryon("pick --pixel 400,300 --orthographic");
    REQUIRE(ortho.code == 0);
    CHECK(ortho.out.find("t is 0 at the near plane and 1 at the far plane") != std::string::npos);
    CHECK(pick_json("--pixel 400,300 --orthographic")["distance_from"] == "near plane");
    CHECK(pick_json("--pixel 400,300")["distance_from"] == "eye");
    CHECK(pick_json("--ray 0,5,0,0,-1,0")["distance_from"] == "ray origin");
    const Run help = run_baryon("pick --help");
    CHECK(help.out.find("Orthographic camera") != std::string::npos);
    CHECK(help.out.find("--trace") != std::string::npos);
    CHECK(help.out.find("--triangle PATH:INDEX") != std::string::npos);
}
