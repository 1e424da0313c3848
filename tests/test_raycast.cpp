#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/matrix.hpp>
#include <glm/trigonometric.hpp>
#include <numbers>
#include <random>
#include <set>
#include <string>
#include <thread>
#include <tuple>

#include "core/error.h"
#include "scenegraph/bvh.h"
#include "scenegraph/default_scene.h"
#include "scenegraph/flatten.h"
#include "scenegraph/primitives.h"
#include "scenegraph/raycast.h"

using namespace baryon;
using namespace baryon::scene;

namespace {

glm::quat about(float degrees, const glm::vec3& axis) {
    return glm::angleAxis(glm::radians(degrees), glm::normalize(axis));
}

bool finite(const glm::vec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// One mesh under one node.
Scene single(Mesh mesh, const LocalTransform& local, const std::string& name = "shape") {
    Scene s;
    s.add_instance(s.add_node(name, local), s.add_mesh(std::move(mesh)));
    return s;
}

Ray ray_through(const glm::vec3& origin, const glm::vec3& target) {
    Ray r;
    r.origin = origin;
    r.direction = target - origin;
    return r;
}

std::string last_name(const std::string& path) {
    const auto slash = path.rfind('/');
    return slash == std::string::npos ? path : path.substr(slash + 1);
}

// A unit vector uniformly on the sphere.
glm::vec3 random_unit(std::mt19937& rng) {
    std::normal_distribution<float> n(0.0f, 1.0f);
    for (;;) {
        const glm::vec3 v(n(rng), n(rng), n(rng));
        const float length = glm::length(v);
        if (length > 1e-3f) return v / length;
    }
}

// Several instances of a sphere, a torus and a cube: rotated, scaled unevenly, mirrored and
// nested under a rotated, mirrored group.
Scene mixed_scene() {
    Scene s;
    const MeshId sphere = s.add_mesh(make_uv_sphere(1.0f, 24, 12));
    const MeshId torus = s.add_mesh(make_torus(1.0f, 0.3f, 32, 16));
    const MeshId cube = s.add_mesh(make_cube(1.0f));
    s.add_instance(s.add_node("sphere_a", LocalTransform::from_trs({-3, 0, 0})), sphere);
    s.add_instance(s.add_node("sphere_b", LocalTransform::from_trs({2, 1, -1}, about(30, {1, 1, 0}),
                                                                   {1.5f, 0.5f, 1.0f})),
                   sphere);
    s.add_instance(
        s.add_node("torus_a", LocalTransform::from_trs({0, -2, 1}, about(70, {1, 0, 0}))), torus);
    s.add_instance(s.add_node("cube_a", LocalTransform::from_trs({0, 2.5f, 0}, about(45, {0, 1, 1}),
                                                                 {2.0f, 0.4f, 1.0f})),
                   cube);
    const NodeId group = s.add_node(
        "mirror", LocalTransform::from_trs({0, 0, 3}, about(20, {0, 0, 1}), {-1.0f, 1.0f, 1.0f}));
    s.add_instance(
        s.add_node("torus_m", LocalTransform::from_trs({1.5f, 0, 0}, about(35, {1, 2, 3})), group),
        torus);
    const NodeId inner = s.add_node(
        "inner",
        LocalTransform::from_trs({-1.5f, 0.5f, 0}, about(-25, {0, 1, 0}), {0.8f, 1.2f, 0.8f}),
        group);
    s.add_instance(inner, cube);
    s.add_instance(
        s.add_node("sphere_m",
                   LocalTransform::from_trs({0, -1, 0}, {1, 0, 0, 0}, {0.5f, 0.7f, -0.6f}), inner),
        sphere);
    return s;
}

}  // namespace

TEST_CASE("hits on a non-uniformly scaled sphere lie on the ellipsoid with its analytic normal") {
    const glm::vec3 scale(3.0f, 1.0f, 0.5f);
    const Scene s =
        single(make_uv_sphere(1.0f, 128, 64), LocalTransform::from_trs({}, {1, 0, 0, 0}, scale));
    const RaycastScene rs(s);
    std::vector<glm::vec3> directions;
    for (int x = -1; x <= 1; ++x)
        for (int y = -1; y <= 1; ++y)
            for (int z = -1; z <= 1; ++z)
                if (x || y || z) directions.push_back(glm::normalize(glm::vec3(x, y, z)));
    std::mt19937 rng(7);
    for (int i = 0; i < 40; ++i) directions.push_back(random_unit(rng));
    double worst_geometric = 1.0, worst_shading = 1.0;
    for (const glm::vec3& d : directions) {
        Ray ray;
        ray.origin = 10.0f * d;
        ray.direction = -d;
        const std::optional<Hit> hit = rs.raycast(ray);
        REQUIRE(hit);
        const glm::vec3 p = hit->position;
        // On the tessellation, which is inscribed in the ellipsoid: at most the sagitta of a
        // face inside it ((pi/64)^2 / 2 in the implicit value).
        const float implicit = p.x * p.x / 9.0f + p.y * p.y + p.z * p.z / 0.25f;
        CHECK(implicit <= 1.0f + 1e-5f);
        CHECK(implicit >= 0.997f);
        const glm::vec3 gradient = glm::normalize(glm::vec3(p.x / 9.0f, p.y, p.z / 0.25f));
        worst_geometric =
            std::min(worst_geometric, double(glm::dot(hit->geometric_normal, gradient)));
        worst_shading = std::min(worst_shading, double(glm::dot(hit->shading_normal, gradient)));
        CHECK(glm::length(hit->geometric_normal) == doctest::Approx(1.0f).epsilon(1e-5));
        CHECK(glm::length(hit->shading_normal) == doctest::Approx(1.0f).epsilon(1e-5));
        CHECK(hit->distance == doctest::Approx(glm::length(p - ray.origin)).epsilon(1e-5));
        CHECK(hit->distance == doctest::Approx(hit->t * glm::length(ray.direction)).epsilon(1e-6));
        // The world formula (origin + t * dir) agrees with M * (the model-space hit point).
        const Mesh& mesh = s.meshes[hit->mesh];
        const glm::uvec3 tri = mesh.triangles[hit->triangle];
        const glm::vec3 model = hit->barycentric.x * mesh.positions[tri.x] +
                                hit->barycentric.y * mesh.positions[tri.y] +
                                hit->barycentric.z * mesh.positions[tri.z];
        const glm::vec3 by_m = scale * model;
        CHECK(glm::length(by_m - p) <= 1e-5f * 3.0f);
    }
    // Interpolating unit vertex normals of a sphere gives exactly the direction of the model
    // hit point, so through M_L^-T the shading normal is the ellipsoid's gradient up to float
    // rounding. A facet's normal is off by up to half the diagonal of a (pi/64)^2 cell in model
    // space, an angle that the 6:1 anisotropy of the scale can stretch up to 6 times.
    const double half_cell_diagonal = std::numbers::pi / 64.0 / std::sqrt(2.0);
    CHECK(worst_shading > 1.0 - 1e-5);
    CHECK(std::acos(worst_geometric) < 6.0 * half_cell_diagonal);
    CHECK(std::acos(worst_geometric) > 0.01);  // the facets are there
    CHECK(1.0 - worst_shading < 0.01 * (1.0 - worst_geometric));
}

TEST_CASE("t equals the distance for a unit direction and is scaled by |direction| otherwise") {
    const Scene s = single(
        make_uv_sphere(1.0f, 32, 16),
        LocalTransform::from_trs({0.5f, 0.25f, 0}, about(30, {1, 1, 1}), {2.0f, 1.0f, 0.5f}));
    const RaycastScene rs(s);
    const glm::vec3 origins[3] = {{0.3f, 0.2f, 6.0f}, {-7.0f, 0.1f, 0.2f}, {0.4f, 5.0f, -0.1f}};
    const glm::vec3 units[3] = {{0, 0, -1}, {1, 0, 0}, {0, -1, 0}};  // exactly unit length
    for (int i = 0; i < 3; ++i) {
        Ray unit;
        unit.origin = origins[i];
        unit.direction = units[i];
        Ray longer = unit;
        longer.direction = 2.5f * units[i];
        const std::optional<Hit> a = rs.raycast(unit);
        const std::optional<Hit> b = rs.raycast(longer);
        REQUIRE(a);
        REQUIRE(b);
        CHECK(a->t == a->distance);
        CHECK(b->distance == doctest::Approx(b->t * 2.5f).epsilon(1e-6));
        CHECK(b->t == doctest::Approx(a->t / 2.5f).epsilon(1e-5));
        CHECK(b->distance == doctest::Approx(a->distance).epsilon(1e-5));
        CHECK(glm::length(a->position - b->position) < 1e-5f);
        CHECK(a->object == b->object);
        CHECK(a->triangle == b->triangle);
    }
}

TEST_CASE("a mirrored instance has outward geometric and shading normals all around") {
    Scene s;
    const MeshId sphere = s.add_mesh(make_uv_sphere(1.0f, 32, 16));
    const MeshId cube = s.add_mesh(make_cube(1.0f));
    const glm::vec3 centres[3] = {{0, 0, 0}, {5, 0, 0}, {-5, 1, 0}};
    s.add_instance(s.add_node("mirror_x", LocalTransform::from_trs(centres[0], {1, 0, 0, 0},
                                                                   {-1.0f, 1.0f, 1.0f})),
                   sphere);
    s.add_instance(
        s.add_node("mirror_stretched",
                   LocalTransform::from_trs(centres[1], about(40, {1, 2, 0}), {-2.0f, 1.0f, 0.7f})),
        sphere);
    s.add_instance(
        s.add_node("mirror_cube",
                   LocalTransform::from_trs(centres[2], about(25, {0, 1, 1}), {1.0f, -1.5f, 1.0f})),
        cube);
    const RaycastScene rs(s);
    const Flattened flat = flatten(s);
    std::mt19937 rng(11);
    for (std::uint32_t object = 0; object < 3; ++object) {
        REQUIRE(flat.instances[object].world_from_model.flips_handedness());
        for (int i = 0; i < 200; ++i) {
            const glm::vec3 d = random_unit(rng);
            Ray ray;
            ray.origin = centres[object] + 2.4f * d;  // outside this shape, clear of the others
            ray.direction = -d;
            const std::optional<Hit> hit = rs.raycast(ray);
            REQUIRE(hit);
            REQUIRE(hit->object == object);
            const glm::vec3 out = hit->position - centres[object];
            CHECK(glm::dot(hit->geometric_normal, out) > 0.0f);
            CHECK(glm::dot(hit->shading_normal, out) > 0.0f);
            // The same facing as flatten()'s winding-flipped world triangle.
            const glm::uvec3 t =
                flat.soup.triangles[flat.instances[object].first_triangle + hit->triangle];
            const glm::vec3 soup_normal =
                glm::normalize(glm::cross(flat.soup.positions[t.y] - flat.soup.positions[t.x],
                                          flat.soup.positions[t.z] - flat.soup.positions[t.x]));
            CHECK(glm::dot(soup_normal, hit->geometric_normal) > 0.9999f);
        }
    }
}

TEST_CASE("rays from the robot arm's camera through its parts hit those parts") {
    const Scene s = make_default_scene();
    const Flattened flat = flatten(s);
    const RaycastScene rs(s);
    REQUIRE(s.camera);
    const raster::Camera& camera = *s.camera;
    const int width = 640, height = 480;
    const glm::mat4 clip_from_world = camera.clip_from_world(float(width) / float(height));
    const glm::mat4 world_from_clip = glm::inverse(clip_from_world);
    // The ray from the eye through the centre of the pixel that `p` projects into.
    const auto pixel_ray = [&](const glm::vec3& p) {
        const glm::vec4 clip = clip_from_world * glm::vec4(p, 1.0f);
        const glm::vec2 ndc = glm::vec2(clip) / clip.w;
        const float px = std::floor((ndc.x + 1.0f) * 0.5f * width) + 0.5f;
        const float py = std::floor((1.0f - ndc.y) * 0.5f * height) + 0.5f;
        const glm::vec4 far = world_from_clip * glm::vec4(2.0f * px / width - 1.0f,
                                                          1.0f - 2.0f * py / height, 1.0f, 1.0f);
        return ray_through(camera.eye, glm::vec3(far) / far.w);
    };
    const char* parts[] = {"base_shape", "lower_arm_shape", "upper_arm_shape", "torus_0",
                           "torus_1",    "torus_2",         "torus_3",         "torus_4"};
    int total_on_part = 0, total_targets = 0;
    for (const std::string part : parts) {
        CAPTURE(part);
        const auto it = std::find_if(flat.instances.begin(), flat.instances.end(),
                                     [&](const Instance& instance) {
                                         return last_name(path_string(s, instance.path)) == part;
                                     });
        REQUIRE(it != flat.instances.end());
        const auto object = static_cast<std::uint32_t>(it - flat.instances.begin());
        // Targets: the part's centre, then the centroids of its triangles that face the eye.
        std::vector<glm::vec3> targets{it->world_from_model.point({0, 0, 0})};
        for (std::uint32_t i = 0; i < it->triangle_count;
             i += std::max(1u, it->triangle_count / 40)) {
            const glm::uvec3 t = flat.soup.triangles[it->first_triangle + i];
            const glm::vec3 a = flat.soup.positions[t.x], b = flat.soup.positions[t.y],
                            c = flat.soup.positions[t.z];
            const glm::vec3 centroid = (a + b + c) / 3.0f;
            if (glm::dot(glm::cross(b - a, c - a), camera.eye - centroid) > 0.0f)
                targets.push_back(centroid);
        }
        int on_part = 0;
        for (std::size_t k = 0; k < targets.size(); ++k) {
            // Straight at a surface point (t = 1 there): the nearest hit is never beyond it.
            if (k > 0) {
                const std::optional<Hit> direct = rs.raycast(ray_through(camera.eye, targets[k]));
                REQUIRE(direct);
                CHECK(direct->t <= 1.0f + 1e-4f);
            }
            const std::optional<Hit> hit = rs.raycast(pixel_ray(targets[k]));
            if (!hit || last_name(hit->path_names) != part) continue;
            ++on_part;
            CHECK(hit->object == object);
            CHECK(hit->path == it->path);
            CHECK(hit->material == s.meshes[it->mesh].material);
        }
        // Some points of every part are in view (torus_1 is two thirds behind torus_2); the rest
        // hit an occluder, nearer than the point by the check above.
        CHECK(on_part >= 1);
        total_on_part += on_part;
        total_targets += int(targets.size());
    }
    CHECK(total_on_part * 4 > total_targets * 3);
}

TEST_CASE("the BVH finds the same nearest hit as brute force on 2000 random rays") {
    const Scene s = mixed_scene();
    const RaycastScene rs(s);
    const Flattened flat = flatten(s);
    REQUIRE(rs.instance_count() == flat.instances.size());
    std::mt19937 rng(2024);
    std::uniform_real_distribution<float> coordinate(-7.0f, 7.0f), jitter(-1.0f, 1.0f),
        length(0.2f, 3.0f), unit(0.0f, 1.0f);
    int hits = 0;
    for (int i = 0; i < 2000; ++i) {
        Ray ray;
        ray.origin = {coordinate(rng), coordinate(rng), coordinate(rng)};
        if (i % 3 != 0) {
            // Aimed near an instance, so that most rays hit something.
            const Instance& target = flat.instances[i % flat.instances.size()];
            const glm::vec3 aim =
                target.world_from_model.point({jitter(rng), jitter(rng), jitter(rng)});
            ray.direction = glm::normalize(aim - ray.origin);
        } else {
            ray.direction = random_unit(rng);
        }
        ray.direction *= length(rng);
        if (i % 5 == 0) ray.t_max = 4.0f * unit(rng);
        if (i % 7 == 0) ray.t_min = 2.0f * unit(rng);
        CAPTURE(i);
        const std::optional<Hit> bvh = rs.raycast(ray);
        const std::optional<Hit> brute = raycast_brute_force(s, ray);
        const std::optional<RaycastScene::FastHit> fast = rs.intersect(ray);
        const std::vector<Hit> all = rs.raycast_all(ray);
        REQUIRE(bool(bvh) == bool(brute));
        REQUIRE(bool(bvh) == bool(fast));
        REQUIRE(bvh.has_value() == !all.empty());
        for (std::size_t k = 1; k < all.size(); ++k) {
            const Hit& a = all[k - 1];
            const Hit& b = all[k];
            CHECK((a.t < b.t ||
                   (a.t == b.t &&
                    (a.object < b.object || (a.object == b.object && a.triangle < b.triangle)))));
        }
        for (const Hit& h : all) CHECK((h.t >= ray.t_min && h.t <= ray.t_max));
        if (!bvh) continue;
        ++hits;
        CHECK(bvh->object == brute->object);
        CHECK(bvh->triangle == brute->triangle);
        CHECK(bvh->t == doctest::Approx(brute->t).epsilon(1e-5));
        CHECK(bvh->path == brute->path);
        CHECK(bvh->path_names == brute->path_names);
        CHECK(glm::dot(bvh->shading_normal, brute->shading_normal) > 0.99999f);
        CHECK(fast->object == bvh->object);
        CHECK(fast->triangle == bvh->triangle);
        CHECK(fast->t == bvh->t);
        CHECK(all.front().object == bvh->object);
        CHECK(all.front().triangle == bvh->triangle);
        CHECK(all.front().t == bvh->t);
        CHECK(bvh->path == flat.instances[bvh->object].path);
    }
    CHECK(hits > 600);
}

TEST_CASE(
    "rays through shared vertices and edges of closed meshes cross the surface exactly twice") {
    const Mesh meshes[2] = {make_cube(1.0f), make_uv_sphere(1.0f, 16, 8)};
    const LocalTransform transforms[3] = {
        LocalTransform{},
        LocalTransform::from_trs({0.3f, -0.2f, 0.1f}, about(33, {1, 2, 3}), {1.5f, 0.8f, 1.1f}),
        LocalTransform::from_trs({}, about(-50, {0, 1, 0}), {-1.0f, 1.0f, 2.0f})};
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> inside(-0.25f, 0.25f);
    for (const Mesh& mesh : meshes) {
        // Every vertex position and every edge midpoint, from the mesh's own positions.
        std::set<std::tuple<float, float, float>> unique;
        for (const glm::uvec3& t : mesh.triangles)
            for (int k = 0; k < 3; ++k) {
                const glm::vec3 a = mesh.positions[t[k]], b = mesh.positions[t[(k + 1) % 3]];
                const glm::vec3 mid = 0.5f * (a + b);
                unique.insert({a.x, a.y, a.z});
                unique.insert({mid.x, mid.y, mid.z});
            }
        for (const LocalTransform& local : transforms) {
            const Scene s = single(mesh, local);
            const RaycastScene rs(s);
            const Transform m(local.parent_from_local());
            for (const auto& [x, y, z] : unique) {
                const glm::vec3 p = m.point({x, y, z});
                for (int k = 0; k < 3; ++k) {
                    // From outside, through p and on through an inner point: in and out once.
                    const glm::vec3 q = m.point({inside(rng), inside(rng), inside(rng)});
                    const glm::vec3 origin = p + 3.0f * (p - q);
                    CAPTURE(p);
                    CHECK(rs.raycast_all(ray_through(origin, p)).size() == 2);
                }
            }
        }
    }
    // Exactly through vertices and a face diagonal, along the axes: the ray-space corners are
    // exact, so the edge functions are exactly 0 and the tie rule alone decides.
    const Scene sphere = single(make_uv_sphere(1.0f, 16, 8), LocalTransform{});
    const RaycastScene rs_sphere(sphere);
    Ray down;
    down.origin = {0, 5, 0};
    down.direction = {0, -1, 0};  // through both poles, each shared by a fan of 16
    CHECK(rs_sphere.raycast_all(down).size() == 2);
    const Scene cube = single(make_cube(1.0f), LocalTransform{});
    const RaycastScene rs_cube(cube);
    for (const glm::vec3& d : {glm::vec3(0, 0, -1), glm::vec3(1, 0, 0), glm::vec3(0, -1, 0)}) {
        Ray through_faces;  // the centre of each face is on its diagonal
        through_faces.origin = -5.0f * d;
        through_faces.direction = d;
        CHECK(rs_cube.raycast_all(through_faces).size() == 2);
    }
    Ray across_edges;  // in at the edge x = y = 0.5, out at x = y = -0.5
    across_edges.origin = {3, 3, 0.1f};
    across_edges.direction = {-1, -1, 0};
    CHECK(rs_cube.raycast_all(across_edges).size() == 2);
    Ray corner_to_corner;  // in and out at opposite corners, each shared by 6 triangles
    corner_to_corner.origin = {2, 2, 2};
    corner_to_corner.direction = {-1, -1, -1};
    CHECK(rs_cube.raycast_all(corner_to_corner).size() == 2);
}

TEST_CASE("rays through a quad's shared diagonal hit exactly one of its two triangles") {
    const Mesh quad = make_plane(2.0f, 1);
    REQUIRE(quad.triangle_count() == 2);
    // The two corners the triangles share.
    std::vector<std::uint32_t> shared;
    for (int k = 0; k < 3; ++k)
        for (int j = 0; j < 3; ++j)
            if (quad.triangles[0][k] == quad.triangles[1][j])
                shared.push_back(quad.triangles[0][k]);
    REQUIRE(shared.size() == 2);
    const glm::vec3 a = quad.positions[shared[0]], b = quad.positions[shared[1]];
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> along(0.0f, 1.0f), spread(-4.0f, 4.0f);
    for (const LocalTransform& local :
         {LocalTransform{},
          LocalTransform::from_trs({1, 2, 3}, about(37, {2, 1, 1}), {1.3f, 1, 0.6f})}) {
        const Scene s = single(quad, local);
        const RaycastScene rs(s);
        const Transform m(local.parent_from_local());
        int per_triangle[2] = {0, 0};
        for (int i = 0; i < 600; ++i) {
            const glm::vec3 p = m.point(a + along(rng) * (b - a));
            glm::vec3 origin;
            if (i % 3 == 0) {
                origin = p + m.direction({0, i % 2 ? 2.0f : -2.0f, 0});  // along the normal
            } else {
                origin = m.point({spread(rng), i % 2 ? 3.0f : -3.0f, spread(rng)});
            }
            const std::vector<Hit> hits = rs.raycast_all(ray_through(origin, p));
            CAPTURE(i);
            REQUIRE(hits.size() == 1);
            ++per_triangle[hits[0].triangle];
        }
        // The rule is no bias towards one triangle: which one wins depends on the ray.
        CHECK(per_triangle[0] > 0);
        CHECK(per_triangle[1] > 0);
    }
}

TEST_CASE("an instance under a singular transform is skipped with its path, the others hit") {
    Scene s;
    const MeshId cube = s.add_mesh(make_cube(1.0f));
    const MeshId sphere = s.add_mesh(make_uv_sphere(1.0f, 16, 8));
    const NodeId group = s.add_node("group");
    s.add_instance(s.add_node("flat", LocalTransform::from_trs({}, {1, 0, 0, 0}, {1, 0, 1}), group),
                   cube);
    s.add_instance(s.add_node("ball", LocalTransform::from_trs({3, 0, 0}), group), sphere);
    const RaycastScene rs(s);
    REQUIRE(rs.skipped().size() == 1);
    CHECK(path_string(s, rs.skipped()[0].path) == "group/flat");
    CHECK(rs.skipped()[0].reason.find("group/flat") != std::string::npos);
    CHECK(rs.skipped()[0].reason.find("singular") != std::string::npos);
    CHECK(rs.instance_count() == 2);
    std::mt19937 rng(9);
    for (int i = 0; i < 100; ++i) {
        const glm::vec3 d = random_unit(rng);
        for (const glm::vec3& centre : {glm::vec3(0.0f), glm::vec3(3, 0, 0)}) {
            const Ray ray = ray_through(centre + 4.0f * d, centre);
            const std::optional<Hit> hit = rs.raycast(ray);
            const std::optional<Hit> brute = raycast_brute_force(s, ray);
            REQUIRE(bool(hit) == bool(brute));
            for (const Hit& h : rs.raycast_all(ray)) CHECK(h.object == 1);
            if (!hit) continue;
            CHECK(hit->object == 1);  // flatten()'s id: the skipped instance still counts
            CHECK(brute->object == 1);
            CHECK(std::isfinite(hit->t));
            CHECK(finite(hit->position));
            CHECK(finite(hit->geometric_normal));
            CHECK(finite(hit->shading_normal));
            CHECK(finite(hit->barycentric));
        }
    }
    const std::optional<Hit> ball = rs.raycast(ray_through({3, 0, 5}, {3, 0, 0}));
    REQUIRE(ball);
    CHECK(ball->path_names == "group/ball");
    CHECK(ball->distance == doctest::Approx(4.0f).epsilon(1e-2));
}

TEST_CASE("misses, rays from inside, axis-aligned rays, t limits and a zero direction") {
    const Scene s = single(make_cube(1.0f), LocalTransform{}, "box");
    const RaycastScene rs(s);

    SUBCASE("a ray pointing away from everything misses") {
        const Ray away = ray_through({0, 0, 5}, {0, 0, 6});
        CHECK_FALSE(rs.raycast(away));
        CHECK_FALSE(rs.intersect(away));
        CHECK(rs.raycast_all(away).empty());
        CHECK_FALSE(raycast_brute_force(s, away));
        CHECK_FALSE(rs.raycast(ray_through({0, 3, 5}, {0, 3, 0})));  // passes above
    }
    SUBCASE("a ray from inside hits the wall it leaves through, facing outward") {
        Ray from_centre;
        from_centre.origin = {0.1f, -0.05f, 0.0f};
        from_centre.direction = {0.3f, 0.4f, 1.2f};
        const std::optional<Hit> hit = rs.raycast(from_centre);
        REQUIRE(hit);
        CHECK(hit->position.z == doctest::Approx(0.5f));
        CHECK(glm::dot(hit->geometric_normal, glm::vec3(0, 0, 1)) == doctest::Approx(1.0f));
        CHECK(rs.raycast_all(from_centre).size() == 1);
    }
    SUBCASE("axis-aligned rays: zero direction components, even on a face's plane") {
        Ray straight;
        straight.origin = {0.2f, 0.3f, 5.0f};
        straight.direction = {0, 0, -1};
        const std::optional<Hit> hit = rs.raycast(straight);
        REQUIRE(hit);
        CHECK(hit->t == 4.5f);
        CHECK(hit->position == glm::vec3(0.2f, 0.3f, 0.5f));
        CHECK(hit->geometric_normal == glm::vec3(0, 0, 1));
        CHECK(rs.raycast_all(straight).size() == 2);
        // In the plane of the +x face (0 * inf in the slab test): whatever it finds is finite.
        for (const glm::vec3& origin : {glm::vec3(0.5f, 0.0f, 5.0f), glm::vec3(0.5f, 0.5f, 5.0f),
                                        glm::vec3(-0.5f, 0.2f, 5.0f)}) {
            straight.origin = origin;
            if (const std::optional<Hit> grazing = rs.raycast(straight)) {
                CHECK(std::isfinite(grazing->t));
                CHECK(finite(grazing->position));
                CHECK(finite(grazing->geometric_normal));
            }
            CHECK(bool(rs.raycast(straight)) == bool(raycast_brute_force(s, straight)));
        }
    }
    SUBCASE("t_min and t_max bound the hits, inclusively") {
        Ray limited;
        limited.origin = {0.2f, 0.3f, 5.0f};
        limited.direction = {0, 0, -1};
        limited.t_max = 4.4f;
        CHECK_FALSE(rs.raycast(limited));
        CHECK(rs.raycast_all(limited).empty());
        limited.t_max = 4.5f;
        CHECK(rs.raycast(limited));
        limited.t_min = 4.6f;
        CHECK_FALSE(rs.raycast(limited));
        limited.t_max = 10.0f;
        const std::optional<Hit> back = rs.raycast(limited);
        REQUIRE(back);
        CHECK(back->t == 5.5f);  // the back face, from inside
        CHECK(rs.raycast_all(limited).size() == 1);
    }
    SUBCASE("a zero, infinite or NaN direction, a NaN origin or an inverted range hit nothing") {
        Ray bad;
        bad.origin = {0, 0, 5};
        bad.direction = {0, 0, 0};
        CHECK_FALSE(rs.raycast(bad));
        CHECK_FALSE(rs.intersect(bad));
        CHECK(rs.raycast_all(bad).empty());
        CHECK_FALSE(raycast_brute_force(s, bad));
        bad.direction = {0, 0, -INFINITY};
        CHECK_FALSE(rs.raycast(bad));
        bad.direction = {0, NAN, -1};
        CHECK_FALSE(rs.raycast(bad));
        bad.direction = {0, 0, -1};
        bad.origin = {NAN, 0, 5};
        CHECK_FALSE(rs.raycast(bad));
        bad.origin = {0, 0, 5};
        bad.t_min = 6.0f;
        bad.t_max = 1.0f;
        CHECK_FALSE(rs.raycast(bad));
        CHECK(rs.raycast_all(bad).empty());
    }
}

TEST_CASE("an instance 100 000 levels deep is built and hit") {
    Scene s;
    const MeshId cube = s.add_mesh(make_cube(1.0f));
    std::optional<NodeId> parent;
    const int depth = 100000;
    for (int i = 0; i < depth; ++i) {
        std::string name = "n";
        name += std::to_string(i);  // not "n" + ...: a false -Wrestrict in GCC 12
        parent = s.add_node(std::move(name), LocalTransform::from_trs({0.001f, 0, 0}), parent);
    }
    s.add_instance(*parent, cube);
    const RaycastScene rs(s);
    CHECK(rs.instance_count() == 1);
    CHECK(rs.skipped().empty());
    Ray ray;
    ray.origin = {100, 0, 5};
    ray.direction = {0, 0, -1};
    const std::optional<Hit> hit = rs.raycast(ray);
    REQUIRE(hit);
    CHECK(hit->path.size() == std::size_t(depth));
    CHECK(last_name(hit->path_names) == "n99999");
    CHECK(hit->t == doctest::Approx(4.5f));
    REQUIRE(rs.intersect(ray));
    CHECK(rs.intersect(ray)->t == hit->t);
}

TEST_CASE("a mesh BVH is a partition of the triangles into leaves inside their nodes' boxes") {
    std::mt19937 rng(1);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    Mesh soup;  // random small triangles, plus many copies of one (centroids that coincide)
    for (int i = 0; i < 3000; ++i) {
        const glm::vec3 c(u(rng), u(rng), u(rng));
        for (int k = 0; k < 3; ++k)
            soup.positions.push_back(c + 0.05f * glm::vec3(u(rng), u(rng), u(rng)));
        soup.triangles.emplace_back(3 * i, 3 * i + 1, 3 * i + 2);
    }
    for (int i = 0; i < 500; ++i) soup.triangles.emplace_back(0, 1, 2);
    for (const Mesh& mesh : {make_uv_sphere(1.0f, 64, 32), soup}) {
        const MeshBvh bvh(mesh);
        const Bvh& tree = bvh.bvh();
        CHECK(tree.depth <= kBvhMaxDepth);
        std::vector<int> seen(mesh.triangle_count(), 0);
        for (std::size_t i = 0; i < tree.nodes.size(); ++i) {
            if (i == 1) continue;  // the alignment slot
            const BvhNode& node = tree.nodes[i];
            const auto inside = [&](const glm::vec3& p) {
                return glm::all(glm::lessThanEqual(node.lo, p)) &&
                       glm::all(glm::lessThanEqual(p, node.hi));
            };
            if (!node.is_leaf()) {
                CHECK(node.index % 2 == 0);  // siblings share a cache line
                for (std::uint32_t c = node.index; c < node.index + 2; ++c)
                    CHECK((inside(tree.nodes[c].lo) && inside(tree.nodes[c].hi)));
                continue;
            }
            CHECK(node.count <= 16);
            for (std::uint32_t slot = node.index; slot < node.index + node.count; ++slot) {
                const std::uint32_t t = tree.order[slot];
                ++seen[t];
                for (int k = 0; k < 3; ++k) CHECK(inside(mesh.positions[mesh.triangles[t][k]]));
            }
        }
        CHECK(std::all_of(seen.begin(), seen.end(), [](int n) { return n == 1; }));
    }
    // 501 copies of triangle 0 at one t: the lowest index wins, in the BVH as in brute force.
    const MeshBvh bvh(soup);
    const glm::vec3 centre = (soup.positions[0] + soup.positions[1] + soup.positions[2]) / 3.0f;
    const glm::vec3 normal =
        glm::cross(soup.positions[1] - soup.positions[0], soup.positions[2] - soup.positions[0]);
    TriangleHit hit;
    REQUIRE(bvh.intersect(PreparedRay(centre + normal, -normal), 0.0f, INFINITY, hit));
    CHECK(hit.triangle == 0);
    std::vector<TriangleHit> all;
    bvh.intersect_all(PreparedRay(centre + normal, -normal), 0.0f, INFINITY, all);
    CHECK(std::count_if(all.begin(), all.end(),
                        [&](const TriangleHit& h) { return h.t == hit.t; }) >= 501);
}

TEST_CASE("queries from many threads at once give the single-threaded answers") {
    const Scene s = mixed_scene();
    const RaycastScene rs(s);
    std::mt19937 rng(77);
    std::vector<Ray> rays(4000);
    for (Ray& ray : rays) {
        ray.origin = 8.0f * random_unit(rng);
        ray.direction = -ray.origin + 2.0f * random_unit(rng);
    }
    std::vector<std::optional<RaycastScene::FastHit>> expected;
    for (const Ray& ray : rays) expected.push_back(rs.intersect(ray));
    std::vector<int> mismatches(4, 0);
    std::vector<std::thread> threads;
    for (int k = 0; k < 4; ++k)
        threads.emplace_back([&, k] {
            for (std::size_t i = 0; i < rays.size(); ++i) {
                const auto got = rs.intersect(rays[i]);
                const auto& want = expected[i];
                if (bool(got) != bool(want) ||
                    (got && (got->object != want->object || got->triangle != want->triangle ||
                             got->t != want->t)))
                    ++mismatches[k];
                if (i % 16 == 0 && bool(rs.raycast(rays[i])) != bool(want)) ++mismatches[k];
            }
        });
    for (std::thread& t : threads) t.join();
    CHECK(mismatches == std::vector<int>(4, 0));
}
