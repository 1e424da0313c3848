#include "scenegraph/raycast.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <limits>
#include <optional>
#include <span>

#include "core/error.h"
#include "scenegraph/bvh.h"
#include "scenegraph/flatten.h"
#include "scenegraph/traverse.h"

namespace baryon::scene {

namespace {

bool finite(const glm::vec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// A ray that can hit anything: finite origin and direction, a direction that is not zero, and
// a t range that is not NaN or inverted. Every query answers "no hit" for any other ray.
bool usable(const Ray& ray) {
    return finite(ray.origin) && finite(ray.direction) && ray.direction != glm::vec3(0.0f) &&
           !std::isnan(ray.t_min) && !std::isnan(ray.t_max) && ray.t_min <= ray.t_max;
}

// The world ray in model space (Transform::apply_inverse: t names the same point in both
// spaces), prepared for the mesh's BVH.
PreparedRay model_ray(const Transform& world_from_model, const Ray& ray) {
    const Ray model = world_from_model.apply_inverse(ray);
    return PreparedRay(model.origin, model.direction);
}

glm::vec3 unit_or(const glm::vec3& v, const glm::vec3& fallback) {
    const float length = glm::length(v);
    return length > 0.0f && std::isfinite(length) ? v / length : fallback;
}

// A rendering normal in world space, as flatten() writes it: by the chosen normal transform
// (M_L^-T unless asked otherwise), renormalised.
glm::vec3 world_vertex_normal(const glm::mat3& normal_matrix, const glm::vec3& n) {
    return unit_normal(normal_matrix * n).value_or(glm::vec3(0, 0, 1));
}

HitSteps hit_steps(const Mesh& mesh, std::span<const glm::vec3> normals,
                   const Transform& world_from_model, NormalTransform how, const Hit& hit) {
    HitSteps steps;
    const glm::mat3 normal_matrix = rendering_normal_matrix(world_from_model, how);
    const glm::uvec3& tri = mesh.triangles[hit.triangle];
    steps.blended_normal = glm::vec3(0.0f);
    for (int k = 0; k < 3; ++k) {
        steps.corners_model[k] = mesh.positions[tri[k]];
        steps.corners_world[k] = world_from_model.point(steps.corners_model[k]);
        steps.vertex_normals_world[k] = world_vertex_normal(normal_matrix, normals[tri[k]]);
        steps.blended_normal += hit.barycentric[k] * steps.vertex_normals_world[k];
    }
    return steps;
}

// Everything a Hit says beyond (object, triangle, barycentric, t), brought back to world space.
void complete_hit(const Mesh& mesh, std::span<const glm::vec3> normals,
                  const std::vector<raster::Material>& materials, const Transform& world_from_model,
                  NormalTransform how, const Ray& ray, Hit& hit) {
    hit.position = ray.origin + hit.t * ray.direction;
    hit.distance = hit.t * glm::length(ray.direction);
    const glm::uvec3& tri = mesh.triangles[hit.triangle];
    const glm::vec3& p0 = mesh.positions[tri.x];
    const glm::vec3& p1 = mesh.positions[tri.y];
    const glm::vec3& p2 = mesh.positions[tri.z];
    // Normals by M_L^-T (sign(det) * cofactor): outward in the model stays outward in the world,
    // mirrors included, so the model-space winding is used as it is.
    const glm::vec3 model_geometric = glm::cross(p1 - p0, p2 - p0);
    hit.geometric_normal = unit_or(world_from_model.normal(model_geometric), glm::vec3(0, 0, 1));
    // The world vertex normals blended, as the rasterizer blends flatten()'s: so a pick reports
    // the normal the image is shaded with. Only the rendering normals follow `how`; the
    // geometric normal is the triangle's own.
    hit.shading_normal =
        unit_normal(hit_steps(mesh, normals, world_from_model, how, hit).blended_normal)
            .value_or(hit.geometric_normal);
    if (const std::vector<glm::vec2>* uvs = uv_set(mesh, materials, hit.material))
        hit.uv = hit.barycentric.x * (*uvs)[tri.x] + hit.barycentric.y * (*uvs)[tri.y] +
                 hit.barycentric.z * (*uvs)[tri.z];
}

struct MeshRecord {
    std::optional<MeshBvh> bvh;               // built when some node instances the mesh
    std::vector<glm::vec3> computed_normals;  // area-weighted, for a mesh without normals
    std::span<const glm::vec3> normals;       // the mesh's own, or computed_normals
};

struct InstanceRecord {
    std::uint32_t object;  // flatten()'s object id
    MeshId mesh;
    Transform world_from_model;
    std::vector<NodeId> path;
};

struct Candidate {
    std::uint32_t instance;  // index into Impl::instances
    TriangleHit hit;
};

}  // namespace

struct RaycastScene::Impl {
    const Scene* scene = nullptr;
    std::vector<MeshRecord> meshes;
    std::vector<InstanceRecord> instances;  // the hittable ones
    Bvh top;                                // over the instances' world boxes
    std::vector<SkippedInstance> skipped;
    std::size_t instance_total = 0;
    NormalTransform normals = NormalTransform::inverse_transpose;

    bool nearest(const Ray& ray, Candidate& best) const;
    void all(const Ray& ray, std::vector<Candidate>& out) const;
    Hit to_hit(const Candidate& c, const Ray& ray, bool with_path) const;
};

namespace {

// A box around the images of the box's corners under M, widened by a bound on the rounding of
// M * p (a few ulps of the terms summed) and of the ray's trip into model space, so that the
// world box never culls a ray that the model-space test would accept.
Aabb world_bounds(const Aabb& model, const glm::mat4& m) {
    Aabb out;
    float magnitude = 0.0f;
    for (int i = 0; i < 8; ++i) {
        const glm::vec3 corner(i & 1 ? model.hi.x : model.lo.x, i & 2 ? model.hi.y : model.lo.y,
                               i & 4 ? model.hi.z : model.lo.z);
        out.grow(glm::vec3(m * glm::vec4(corner, 1.0f)));
        glm::vec3 terms = glm::abs(glm::vec3(m[3]));
        for (int c = 0; c < 3; ++c) terms += glm::abs(glm::vec3(m[c]) * corner[c]);
        magnitude = std::max({magnitude, terms.x, terms.y, terms.z});
    }
    const glm::vec3 pad(1e-5f * magnitude + std::numeric_limits<float>::min());
    out.lo -= pad;
    out.hi += pad;
    return out;
}

}  // namespace

RaycastScene::RaycastScene(const Scene& scene, NormalTransform normals)
    : impl_(std::make_unique<Impl>()) {
    check_scene_meshes(scene);
    Impl& impl = *impl_;
    impl.scene = &scene;
    impl.normals = normals;
    impl.meshes.resize(scene.meshes.size());
    std::vector<Aabb> boxes;
    std::uint32_t object = 0;
    for_each_instance(scene, [&](std::span<const NodeId> path, MeshId mesh_id,
                                 const Transform& world) {
        const std::uint32_t id = object++;
        if (world.is_singular()) {
            impl.skipped.push_back(
                SkippedInstance{{path.begin(), path.end()},
                                "singular transform (determinant 0): " + path_string(scene, path)});
            return;
        }
        const Mesh& mesh = scene.meshes[mesh_id];
        MeshRecord& record = impl.meshes[mesh_id];
        if (!record.bvh) {
            record.bvh.emplace(mesh);
            if (mesh.normals.empty()) {
                record.computed_normals = area_weighted_normals(mesh);
                record.normals = record.computed_normals;
            } else {
                record.normals = mesh.normals;
            }
        }
        if (mesh.triangles.empty()) return;  // nothing to hit; the id is still used up
        impl.instances.push_back(InstanceRecord{id, mesh_id, world, {path.begin(), path.end()}});
        boxes.push_back(world_bounds(record.bvh->bounds(), world.matrix()));
    });
    impl.instance_total = object;
    impl.top = build_bvh(boxes);
}

RaycastScene::~RaycastScene() = default;
RaycastScene::RaycastScene(RaycastScene&&) noexcept = default;
RaycastScene& RaycastScene::operator=(RaycastScene&&) noexcept = default;

bool RaycastScene::Impl::nearest(const Ray& ray, Candidate& best) const {
    if (top.nodes.empty() || !usable(ray)) return false;
    const PreparedRay world(ray.origin, ray.direction);
    bool found = false;
    float best_t = ray.t_max;
    traverse_nearest<true>(top.nodes.data(), world, ray.t_min, best_t, [&](const BvhNode& leaf) {
        for (std::uint32_t slot = leaf.index; slot < leaf.index + leaf.count; ++slot) {
            const std::uint32_t index = top.order[slot];
            const InstanceRecord& instance = instances[index];
            TriangleHit hit;
            if (!meshes[instance.mesh].bvh->intersect(model_ray(instance.world_from_model, ray),
                                                      ray.t_min, best_t, hit))
                continue;
            // Equal t: the lower object id, as the brute-force loop in object order finds.
            if (found && !(hit.t < best_t) && instance.object > instances[best.instance].object)
                continue;
            found = true;
            best_t = hit.t;
            best = Candidate{index, hit};
        }
    });
    return found;
}

void RaycastScene::Impl::all(const Ray& ray, std::vector<Candidate>& out) const {
    if (top.nodes.empty() || !usable(ray)) return;
    const PreparedRay world(ray.origin, ray.direction);
    std::vector<TriangleHit> hits;
    std::uint32_t stack[kBvhStackSize];
    int size = 0;
    stack[size++] = 0;
    while (size > 0) {
        const BvhNode& current = top.nodes[stack[--size]];
        float t_entry;
        if (!ray_box(world, current.lo, current.hi, ray.t_min, ray.t_max, t_entry)) continue;
        if (!current.is_leaf()) {
            assert(size + 2 <= kBvhStackSize);
            stack[size++] = current.index + 1;
            stack[size++] = current.index;
            continue;
        }
        for (std::uint32_t slot = current.index; slot < current.index + current.count; ++slot) {
            const std::uint32_t index = top.order[slot];
            const InstanceRecord& instance = instances[index];
            hits.clear();
            meshes[instance.mesh].bvh->intersect_all(model_ray(instance.world_from_model, ray),
                                                     ray.t_min, ray.t_max, hits);
            for (const TriangleHit& hit : hits) out.push_back(Candidate{index, hit});
        }
    }
}

Hit RaycastScene::Impl::to_hit(const Candidate& c, const Ray& ray, bool with_path) const {
    const InstanceRecord& instance = instances[c.instance];
    const Mesh& mesh = scene->meshes[instance.mesh];
    Hit hit;
    if (with_path) {
        hit.path = instance.path;
        hit.path_names = path_string(*scene, instance.path);
    }
    hit.object = instance.object;
    hit.mesh = instance.mesh;
    hit.triangle = c.hit.triangle;
    hit.barycentric = c.hit.barycentric;
    hit.t = c.hit.t;
    hit.material = instance_material(*scene, instance.path, instance.mesh);
    complete_hit(mesh, meshes[instance.mesh].normals, scene->materials, instance.world_from_model,
                 normals, ray, hit);
    return hit;
}

std::optional<Hit> RaycastScene::raycast(const Ray& ray) const {
    Candidate best;
    if (!impl_->nearest(ray, best)) return std::nullopt;
    return impl_->to_hit(best, ray, true);
}

std::vector<Hit> RaycastScene::raycast_all(const Ray& ray) const {
    std::vector<Candidate> candidates;
    impl_->all(ray, candidates);
    std::vector<Hit> hits;
    hits.reserve(candidates.size());
    for (const Candidate& c : candidates) hits.push_back(impl_->to_hit(c, ray, true));
    std::sort(hits.begin(), hits.end(), [](const Hit& a, const Hit& b) {
        if (a.t != b.t) return a.t < b.t;
        if (a.object != b.object) return a.object < b.object;
        return a.triangle < b.triangle;
    });
    return hits;
}

std::optional<RaycastScene::FastHit> RaycastScene::intersect(const Ray& ray) const {
    Candidate best;
    if (!impl_->nearest(ray, best)) return std::nullopt;
    return FastHit{impl_->instances[best.instance].object, best.hit.triangle, best.hit.barycentric,
                   best.hit.t};
}

std::vector<InstanceTrace> RaycastScene::trace(const Ray& ray) const {
    std::vector<InstanceTrace> out;
    if (!usable(ray)) return out;
    const Impl& impl = *impl_;
    const PreparedRay world(ray.origin, ray.direction);
    for (std::uint32_t index = 0; index < impl.instances.size(); ++index) {
        const InstanceRecord& instance = impl.instances[index];
        const MeshRecord& record = impl.meshes[instance.mesh];
        const Aabb box = world_bounds(record.bvh->bounds(), instance.world_from_model.matrix());
        float box_t;
        if (!ray_box(world, box.lo, box.hi, ray.t_min, ray.t_max, box_t)) continue;
        InstanceTrace entry;
        entry.object = instance.object;
        entry.path = instance.path;
        entry.path_names = path_string(*impl.scene, instance.path);
        entry.mesh = instance.mesh;
        entry.world_from_model = instance.world_from_model;
        entry.box_t = box_t;
        const Ray in_model = instance.world_from_model.apply_inverse(ray);
        entry.model_origin = in_model.origin;
        entry.model_direction = in_model.direction;
        entry.model_direction_length = glm::length(entry.model_direction);
        const PreparedRay model(in_model.origin, in_model.direction);
        TriangleHit hit;
        if (record.bvh->intersect(model, ray.t_min, ray.t_max, hit)) {
            entry.hit = impl.to_hit(Candidate{index, hit}, ray, true);
            entry.steps = hit_steps(impl.scene->meshes[instance.mesh], record.normals,
                                    instance.world_from_model, impl.normals, *entry.hit);
            entry.model_point = entry.model_origin + hit.t * entry.model_direction;
            entry.model_distance = hit.t * entry.model_direction_length;
        }
        out.push_back(std::move(entry));
    }
    // The nearest hit as raycast() chooses it: the lowest t, at equal t the lower object.
    InstanceTrace* nearest = nullptr;
    for (InstanceTrace& entry : out)
        if (entry.hit && (!nearest || entry.hit->t < nearest->hit->t ||
                          (entry.hit->t == nearest->hit->t && entry.object < nearest->object)))
            nearest = &entry;
    if (nearest) nearest->nearest = true;
    std::stable_sort(out.begin(), out.end(), [](const InstanceTrace& a, const InstanceTrace& b) {
        return a.box_t != b.box_t ? a.box_t < b.box_t : a.object < b.object;
    });
    return out;
}

const std::vector<SkippedInstance>& RaycastScene::skipped() const {
    return impl_->skipped;
}

std::size_t RaycastScene::instance_count() const {
    return impl_->instance_total;
}

const Scene& RaycastScene::scene() const {
    return *impl_->scene;
}

std::optional<Hit> raycast_brute_force(const Scene& scene, const Ray& ray,
                                       NormalTransform normals) {
    check_scene_meshes(scene);
    std::optional<Hit> best;
    std::uint32_t object = 0;
    std::vector<std::vector<glm::vec3>> computed(scene.meshes.size());
    for_each_instance(
        scene, [&](std::span<const NodeId> path, MeshId mesh_id, const Transform& world) {
            const std::uint32_t id = object++;
            if (world.is_singular() || !usable(ray)) return;
            const Mesh& mesh = scene.meshes[mesh_id];
            const PreparedRay model = model_ray(world, ray);
            if (!model.valid) return;
            bool improved = false;
            for (std::uint32_t i = 0; i < mesh.triangles.size(); ++i) {
                const glm::uvec3& tri = mesh.triangles[i];
                glm::vec3 barycentric;
                float t;
                const float t_max = best ? best->t : ray.t_max;
                if (!intersect_triangle(model, mesh.positions[tri.x], mesh.positions[tri.y],
                                        mesh.positions[tri.z], ray.t_min, t_max, barycentric, t))
                    continue;
                // Strictly nearer only: in object and triangle order, the first of equal t wins.
                if (best && !(t < best->t)) continue;
                if (!best) best.emplace();
                best->object = id;
                best->mesh = mesh_id;
                best->triangle = i;
                best->barycentric = barycentric;
                best->t = t;
                improved = true;
            }
            if (!improved) return;
            best->path.assign(path.begin(), path.end());
            if (mesh.normals.empty() && computed[mesh_id].empty())
                computed[mesh_id] = area_weighted_normals(mesh);
            best->path_names = path_string(scene, path);
            best->material = instance_material(scene, path, mesh_id);
            complete_hit(mesh, mesh.normals.empty() ? computed[mesh_id] : mesh.normals,
                         scene.materials, world, normals, ray, *best);
        });
    return best;
}

}  // namespace baryon::scene
