// Ray casting through the hierarchy, as the lecture does it: the world ray is taken into each
// instance's model space by M^-1 (positions) and M_L^-1 (the direction, NOT renormalised, so the
// ray parameter t means the same point in every space), intersected there with the mesh's BVH
// (built once per mesh, shared by all its instances), and the hit is brought back: position by
// M, normals by M_L^-T, renormalised. Distance in world units is reported beside t; the two
// agree only when the world direction has unit length.
//
// Instances are found by the same walk as flatten() (for_each_instance), so an instance's id
// here is the object id the rasterizer's soup carries. A top-level BVH over the instances'
// world bounds culls whole groups of instances and is visited nearest first.
#pragma once

#include <cmath>
#include <cstdint>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "scenegraph/ray.h"
#include "scenegraph/scene.h"
#include "scenegraph/transform.h"

namespace baryon::scene {

struct Hit {
    std::vector<NodeId> path;  // node ids from the root to the node holding the mesh
    std::string path_names;    // the same, as "root/arm/hand"
    std::uint32_t object = 0;  // instance id (= flatten()'s object id)
    MeshId mesh = 0;
    std::uint32_t triangle = 0;   // index into the mesh's own triangles
    glm::vec3 barycentric{0.0f};  // (alpha, beta, gamma) for the mesh triangle's corners 0, 1, 2
    float t = 0.0f;               // ray parameter: hit = origin + t * direction, in every space
    float distance = 0.0f;        // world units from the origin: t * |direction|
    glm::vec3 position{0.0f};     // world space
    glm::vec3 geometric_normal{0.0f};  // world, unit, outward (mirrors accounted for)
    // World, unit: the barycentric blend of the triangle's world vertex normals (each moved by
    // the scene's NormalTransform, M_L^-T unless asked otherwise, and made unit, as flatten()
    // writes them), made unit: what the image is shaded with.
    glm::vec3 shading_normal{0.0f};
    std::uint32_t material = 0;
    // The texture coordinates at the hit: the barycentric blend of the corners' uvs, of the set
    // flatten() writes into the soup for this material (uv_set(): TEXCOORD_1 when the material's
    // base_color_texture.tex_coord is 1, else TEXCOORD_0); empty when the mesh has no such set.
    // glTF's convention (raster/texture.h: v down), before the binding's UvTransform.
    std::optional<glm::vec2> uv;
};

// The steps from a model-space hit to its world-space shading normal, in the lecture's order
// (`pick --trace` prints them): the triangle's corners in both spaces, the rendering normals at
// its corners brought to world space, and their barycentric blend before normalising.
struct HitSteps {
    glm::vec3 corners_model[3];  // the mesh triangle's corners 0, 1, 2
    glm::vec3 corners_world[3];  // M p
    // Each corner's model-space rendering normal by M_L^-T (Transform::normal), renormalised:
    // exactly the normals flatten() writes, so the blend below is what the rasterizer shades.
    glm::vec3 vertex_normals_world[3];
    // alpha n1 + beta n2 + gamma n3, before normalising; Hit::shading_normal is it normalised.
    glm::vec3 blended_normal;
};

// One instance whose world box a ray entered, and what the ray did there (RaycastScene::trace).
struct InstanceTrace {
    std::uint32_t object = 0;  // flatten()'s object id
    std::vector<NodeId> path;
    std::string path_names;
    MeshId mesh = 0;
    Transform world_from_model;  // M
    float box_t = 0.0f;          // where the ray enters the instance's world box (clipped to t_min)
    glm::vec3 model_origin{0.0f};     // M^-1 o
    glm::vec3 model_direction{0.0f};  // M_L^-1 d, not renormalised: t is the same in both spaces
    float model_direction_length = 0.0f;  // |M_L^-1 d|
    // The nearest hit on this instance alone (t within the ray's range), with its steps.
    std::optional<Hit> hit;
    std::optional<HitSteps> steps;
    glm::vec3 model_point{0.0f};  // with a hit: M^-1 o + t M_L^-1 d, the hit in model space
    float model_distance = 0.0f;  // with a hit: t |M_L^-1 d|, the distance in model units
    bool nearest = false;         // this hit is the scene's nearest one, raycast()'s
};

// A per-mesh bounding volume hierarchy in model space (binned SAH), with a watertight
// ray/triangle test: a ray through an edge or vertex shared by triangles of a closed mesh hits
// exactly one of them.
class MeshBvh;

// An instance that cannot be hit, and why (a singular transform: scale 0 on some axis).
struct SkippedInstance {
    std::vector<NodeId> path;
    std::string reason;
};

class RaycastScene {
  public:
    // Builds one BVH per mesh that some node instances, and the top-level structure. Throws
    // baryon::Error as flatten() does (cycles, bad indices). Keeps a reference to `scene`,
    // which must outlive this object. `normals` moves the hits' shading normals as flatten()'s
    // FlattenOptions::normals moves the soup's (the geometric normal never depends on it).
    explicit RaycastScene(const Scene& scene,
                          NormalTransform normals = NormalTransform::inverse_transpose);
    ~RaycastScene();
    RaycastScene(RaycastScene&&) noexcept;
    RaycastScene& operator=(RaycastScene&&) noexcept;

    // The nearest hit with t in [t_min, t_max] (both ends included), if any; at equal t the
    // lower object id, then the lower triangle, exactly as raycast_brute_force(). A ray with a
    // zero or non-finite direction, a non-finite origin, or a NaN or inverted t range hits
    // nothing. Thread-safe (const).
    std::optional<Hit> raycast(const Ray& ray) const;
    // Every hit along the ray, sorted by t (ties by object, then triangle).
    std::vector<Hit> raycast_all(const Ray& ray) const;
    // Every hittable instance whose world box the ray enters within [t_min, t_max], by the t at
    // which it enters (ties by object), each with the ray in its model space and its own nearest
    // hit; the one holding raycast()'s hit is marked `nearest`. For explaining one ray: it tests
    // every instance's box, without the top-level hierarchy.
    std::vector<InstanceTrace> trace(const Ray& ray) const;

    // The same as raycast() but without filling the path (cheap: for rendering many rays).
    // Allocates nothing.
    struct FastHit {
        std::uint32_t object;
        std::uint32_t triangle;
        glm::vec3 barycentric;
        float t;
    };
    std::optional<FastHit> intersect(const Ray& ray) const;

    const std::vector<SkippedInstance>& skipped() const;
    // Every instance the walk found, skipped ones included (as flatten() numbers them): object
    // ids are below this.
    std::size_t instance_count() const;
    const Scene& scene() const;

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

// Brute force: every triangle of every instance, no BVH. The reference the BVH is tested
// against; O(triangles) per ray.
std::optional<Hit> raycast_brute_force(
    const Scene& scene, const Ray& ray,
    NormalTransform normals = NormalTransform::inverse_transpose);

}  // namespace baryon::scene
