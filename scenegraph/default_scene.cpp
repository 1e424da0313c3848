#include "scenegraph/default_scene.h"

#include <glm/gtc/quaternion.hpp>
#include <glm/trigonometric.hpp>

#include "core/error.h"
#include "scenegraph/primitives.h"

namespace baryon::scene {

namespace {

raster::Material material(const char* name, glm::vec3 color, float specular, float shininess) {
    raster::Material m;
    m.name = name;
    m.base_color = color;
    m.specular = specular;
    m.shininess = shininess;
    return m;
}

glm::quat about(float degrees, const glm::vec3& axis) {
    return glm::angleAxis(glm::radians(degrees), axis);
}

Mesh with_material(Mesh mesh, std::uint32_t m) {
    mesh.material = m;
    return mesh;
}

}  // namespace

void pose_robot_arm(Scene& scene, const RobotArmPose& pose) {
    const glm::vec3 y(0, 1, 0), z(0, 0, 1);
    for (const auto& [name, rotation] : {std::pair{"base", about(pose.base_yaw_degrees, y)},
                                         std::pair{"lower_arm", about(-pose.shoulder_degrees, z)},
                                         std::pair{"upper_arm", about(-pose.elbow_degrees, z)}}) {
        const std::optional<NodeId> joint = scene.find(name);
        if (!joint) throw Error(std::string("the robot arm has no joint '") + name + "'");
        LocalTransform& local = scene.nodes[*joint].local;
        local.rotation = rotation;
        local.authored_axis_angle.reset();
    }
}

Scene make_default_scene(const RobotArmPose& pose) {
    Scene s;
    const glm::vec3 x(1, 0, 0), y(0, 1, 0), z(0, 0, 1);
    const auto ground_mat = s.add_material(material("ground", {0.55f, 0.57f, 0.6f}, 0.05f, 8.0f));
    const auto steel = s.add_material(material("steel", {0.35f, 0.38f, 0.45f}, 0.6f, 48.0f));
    const auto paint = s.add_material(material("paint", {0.95f, 0.45f, 0.1f}, 0.4f, 32.0f));
    const auto brass = s.add_material(material("brass", {0.2f, 0.6f, 0.75f}, 0.7f, 64.0f));

    const MeshId ground = s.add_mesh(with_material(make_plane(30.0f, 8), ground_mat));
    const MeshId pedestal = s.add_mesh(with_material(make_cylinder(1.0f, 1.0f, 40), steel));
    const MeshId beam = s.add_mesh(with_material(make_cube(1.0f), paint));
    const MeshId joint = s.add_mesh(with_material(make_uv_sphere(1.0f, 32, 16), steel));
    const MeshId fingertip = s.add_mesh(with_material(make_cone(1.0f, 1.0f, 32), steel));
    const MeshId torus = s.add_mesh(with_material(make_torus(1.0f, 0.3f, 48, 24), brass));

    s.add_instance(s.add_node("ground"), ground);

    // Each joint is a node whose transform is the joint's motion; the geometry it carries sits in
    // a "_shape" child, scaled non-uniformly from the shared unit meshes. Normals of those shapes
    // go through M_L^-T, which is what keeps them perpendicular to the stretched surfaces.
    const float lower_length = 2.2f, upper_length = 1.8f;
    const NodeId robot = s.add_node("robot", LocalTransform::from_trs({-0.8f, 0.0f, -0.4f}));
    const NodeId base =
        s.add_node("base", LocalTransform::from_trs({}, about(pose.base_yaw_degrees, y)), robot);
    s.add_instance(
        s.add_node("base_shape",
                   LocalTransform::from_trs({0, 0.25f, 0}, {1, 0, 0, 0}, {0.9f, 0.5f, 0.9f}), base),
        pedestal);
    const NodeId lower =
        s.add_node("lower_arm",
                   LocalTransform::from_trs({0, 0.5f, 0}, about(-pose.shoulder_degrees, z)), base);
    s.add_instance(s.add_node("lower_arm_shape",
                              LocalTransform::from_trs({0, lower_length / 2, 0}, {1, 0, 0, 0},
                                                       {0.36f, lower_length, 0.36f}),
                              lower),
                   beam);
    s.add_instance(s.add_node("shoulder_shape",
                              LocalTransform::from_trs({}, {1, 0, 0, 0}, glm::vec3(0.3f)), lower),
                   joint);
    const NodeId upper = s.add_node(
        "upper_arm", LocalTransform::from_trs({0, lower_length, 0}, about(-pose.elbow_degrees, z)),
        lower);
    s.add_instance(s.add_node("upper_arm_shape",
                              LocalTransform::from_trs({0, upper_length / 2, 0}, {1, 0, 0, 0},
                                                       {0.26f, upper_length, 0.26f}),
                              upper),
                   beam);
    s.add_instance(s.add_node("elbow_shape",
                              LocalTransform::from_trs({}, {1, 0, 0, 0}, glm::vec3(0.24f)), upper),
                   joint);
    const NodeId hand = s.add_node("hand", LocalTransform::from_trs({0, upper_length, 0}), upper);
    s.add_instance(
        s.add_node("hand_shape",
                   LocalTransform::from_trs({0, 0.2f, 0}, {1, 0, 0, 0}, {0.18f, 0.4f, 0.18f}),
                   hand),
        fingertip);

    // One torus mesh, five instances: moved, turned, scaled unevenly, and one mirrored
    // (negative scale), whose winding flatten() flips so that it still faces outward.
    const glm::vec3 spots[5] = {{1.6f, 0.15f, -1.9f},
                                {2.7f, 0.32f, -0.6f},
                                {3.0f, 0.62f, 1.0f},
                                {2.2f, 0.15f, 2.4f},
                                {0.4f, 0.3f, 2.6f}};
    const glm::quat turns[5] = {
        {1, 0, 0, 0}, about(12, z), about(80, x) * about(30, z), {1, 0, 0, 0}, about(40, y)};
    const glm::vec3 scales[5] = {glm::vec3(0.5f),
                                 {0.55f, 0.6f, 0.55f},
                                 glm::vec3(0.5f),
                                 {0.6f, 0.5f, -0.6f},
                                 {0.45f, 1.0f, 0.45f}};
    for (int i = 0; i < 5; ++i)
        s.add_instance(s.add_node("torus_" + std::to_string(i),
                                  LocalTransform::from_trs(spots[i], turns[i], scales[i])),
                       torus);

    raster::Camera camera;
    camera.eye = {5.6f, 4.6f, 8.4f};
    camera.target = {0.9f, 1.1f, 0.3f};
    camera.fov_y_degrees = 40.0f;
    camera.near = 0.5f;
    camera.far = 40.0f;
    s.camera = camera;

    raster::Lighting lighting;
    lighting.ambient = glm::vec3(0.12f);
    lighting.lights.push_back({{0.4f, 0.8f, 0.45f}, glm::vec3(0.9f)});
    lighting.lights.push_back({{-0.7f, 0.3f, -0.2f}, glm::vec3(0.25f)});
    s.lighting = lighting;
    return s;
}

}  // namespace baryon::scene
