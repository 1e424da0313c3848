// The scenes of the golden-image suite, shared with the renderer cross-check: the default scene,
// a coarse and a fine sphere, an instanced scene, a scene that crosses the near plane and a bent
// skinned tube, each with its own fixed camera and lights.
#pragma once

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <string>

#include "raster/camera.h"
#include "raster/lighting.h"
#include "raster/triangle_soup.h"
#include "scenegraph/default_scene.h"
#include "scenegraph/deform.h"
#include "scenegraph/flatten.h"
#include "scenegraph/primitives.h"

namespace baryon::test {

struct GoldenScene {
    scene::Scene graph;
    raster::TriangleSoup soup;
    raster::Camera camera;
    raster::Lighting lighting;
};

inline raster::Material material(glm::vec3 color, float specular = 0.5f, float shininess = 24.0f) {
    raster::Material m;
    m.base_color = color;
    m.specular = specular;
    m.shininess = shininess;
    return m;
}

inline GoldenScene default_scene() {
    scene::Scene s = scene::make_default_scene();
    raster::Camera camera = *s.camera;
    raster::Lighting lighting = *s.lighting;
    raster::TriangleSoup soup = scene::flatten(s).soup;
    return {std::move(s), std::move(soup), camera, lighting};
}

inline GoldenScene sphere(int segments, int rings) {
    scene::Scene s;
    scene::Mesh mesh = scene::make_uv_sphere(1.0f, segments, rings);
    mesh.material = s.add_material(material({0.85f, 0.35f, 0.2f}, 0.7f, 30.0f));
    s.add_instance(s.add_node("sphere"), s.add_mesh(std::move(mesh)));
    raster::Camera camera;
    camera.eye = {0.0f, 0.6f, 3.2f};
    camera.near = 1.0f;
    camera.far = 6.0f;
    raster::TriangleSoup soup = scene::flatten(s).soup;
    return {std::move(s), std::move(soup), camera, raster::Lighting::default_lighting()};
}

// One cone mesh under a 4x4 grid of nodes: turned, stretched and one mirrored.
inline GoldenScene instanced() {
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
    raster::TriangleSoup soup = scene::flatten(s).soup;
    return {std::move(s), std::move(soup), camera, raster::Lighting::default_lighting()};
}

// A floor that runs far behind the eye, and boxes close to the camera that the near plane cuts.
inline GoldenScene near_plane_crossing() {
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
    raster::TriangleSoup soup = scene::flatten(s).soup;
    return {std::move(s), std::move(soup), camera, raster::Lighting::default_lighting()};
}

// A tube (a stretched sphere) skinned to two joints at its middle, the upper one turned 50
// degrees about +Z; the weights blend over the middle third, so the bend is smooth and its
// normals come from the blended matrices.
inline GoldenScene bent_tube() {
    scene::Scene s;
    scene::Mesh tube = scene::make_uv_sphere(1.0f, 24, 24);
    const glm::vec3 stretch(0.35f, 1.2f, 0.35f);
    scene::JointSet set;
    for (std::size_t i = 0; i < tube.positions.size(); ++i) {
        tube.positions[i] *= stretch;
        tube.normals[i] = glm::normalize(tube.normals[i] / stretch);
        const float t = glm::clamp((tube.positions[i].y + 0.4f) / 0.8f, 0.0f, 1.0f);
        const float upper = t * t * (3.0f - 2.0f * t);
        set.joints.emplace_back(0, 1, 0, 0);
        set.weights.emplace_back(1.0f - upper, upper, 0.0f, 0.0f);
    }
    tube.joint_sets.push_back(std::move(set));
    tube.material = s.add_material(material({0.75f, 0.45f, 0.85f}, 0.6f, 30.0f));
    const scene::NodeId lower = s.add_node("lower");
    const scene::NodeId upper =
        s.add_node("upper",
                   scene::LocalTransform::from_trs(
                       {0, 0, 0}, glm::angleAxis(glm::radians(50.0f), glm::vec3(0, 0, 1))),
                   lower);
    const scene::NodeId body = s.add_node("body");
    s.add_instance(body, s.add_mesh(std::move(tube)));
    // Both joints are bound where they stand unposed, at the origin: identity inverse binds.
    s.skins.push_back(scene::Skin{"tube", {lower, upper}, {glm::mat4(1.0f), glm::mat4(1.0f)}, {}});
    s.nodes[body].skin = 0;
    scene::apply_skins_and_morphs(s);
    raster::Camera camera;
    camera.eye = {0.0f, 0.3f, 4.5f};
    camera.target = {-0.2f, 0.3f, 0.0f};
    camera.near = 2.0f;
    camera.far = 8.0f;
    raster::TriangleSoup soup = scene::flatten(s).soup;
    return {std::move(s), std::move(soup), camera, raster::Lighting::default_lighting()};
}

}  // namespace baryon::test
