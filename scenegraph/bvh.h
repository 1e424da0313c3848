// Bounding volume hierarchies for ray casting. One builder (binned SAH over boxes) serves both
// levels: a mesh's triangles in model space (MeshBvh, built once per mesh and shared by its
// instances) and a scene's instances in world space (raycast.cpp). Build and traversal use
// explicit, bounded stacks: no recursion, no allocation while tracing.
#pragma once

#include <cassert>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <glm/vec3.hpp>
#include <span>
#include <vector>

#include "scenegraph/mesh.h"

namespace baryon::scene {

// An axis-aligned box; the default one is empty (lo > hi), so growing it by anything gives that.
struct Aabb {
    glm::vec3 lo{INFINITY};
    glm::vec3 hi{-INFINITY};

    void grow(const glm::vec3& p);
    void grow(const Aabb& b);
    bool empty() const { return !(lo.x <= hi.x && lo.y <= hi.y && lo.z <= hi.z); }
    glm::vec3 centre() const { return 0.5f * (lo + hi); }
    // Half the surface area: the SAH's probability that a ray hitting the parent hits this box,
    // up to the parent's own half area. 0 for an empty box.
    float half_area() const;
};

// One node in 32 bytes. Inner nodes (count == 0) have their two children at `index` and
// `index + 1`; a leaf holds the `count` items at slots [index, index + count) of Bvh::order.
struct BvhNode {
    glm::vec3 lo;
    std::uint32_t index;
    glm::vec3 hi;
    std::uint32_t count;

    bool is_leaf() const { return count != 0; }
};
static_assert(sizeof(BvhNode) == 32, "a BVH node is 32 bytes: two to a cache line");

// A leaf is forced at this depth, so that a traversal stack of kBvhStackSize entries (one per
// level plus the root) can never overflow, whatever the input.
inline constexpr int kBvhMaxDepth = 60;
inline constexpr int kBvhStackSize = 64;
static_assert(kBvhStackSize > kBvhMaxDepth + 1);

struct Bvh {
    // nodes[0] is the root; nodes[1] is unused, so that every pair of siblings starts at an even
    // index and shares one 64-byte line. Empty when there are no items.
    std::vector<BvhNode> nodes;
    std::vector<std::uint32_t> order;  // leaf slot -> index of the item in the builder's input
    int depth = 0;                     // deepest level reached (the root is level 0)
};

// Binned SAH (16 bins along the longest axis of the items' centroids): a node becomes a leaf when
// it holds at most 4 items, when no split is cheaper than the leaf, or at kBvhMaxDepth. A node of
// more than 16 items that no binned split improves (all centroids together) is split at the
// median instead, so that leaves stay small.
Bvh build_bvh(std::span<const Aabb> boxes);

// A ray set up once for one space: the inverse direction for slab tests and the shear into ray
// space of the watertight triangle test (Woop, Benthin, Wald 2013).
struct PreparedRay {
    float origin[3];
    float direction[3];
    float inv_direction[3];  // 1/d, +-inf for a zero component
    bool negative[3];        // the sign bit of 1/d: the ray meets the box's `hi` plane first
    int kx, ky, kz;          // kz: the dominant axis of the direction; kx, ky keep the winding
    float sx, sy, sz;        // the shear d[kx]/d[kz], d[ky]/d[kz] and the scale 1/d[kz]
    bool valid;              // a finite origin and a finite, non-zero direction
    bool finite_inverse;     // no component of inv_direction is infinite

    PreparedRay(const glm::vec3& origin, const glm::vec3& direction);
};

// The ray's parameter interval inside the box, clipped to [t_min, t_max]; false when empty. The
// box is closed: a ray along a face counts as inside. The far end is widened by 2*gamma(3)
// (pbrt's bound on the rounding error of the slab test), so that a ray through an edge or a
// vertex lying on a box face is never culled.
// kInfiniteInverse: some 1/d is infinite, so (lo - o) * 1/d can be 0 * inf = NaN; rays without
// one (PreparedRay::finite_inverse) take the version without the check.
template <bool kInfiniteInverse = true>
inline bool ray_box(const PreparedRay& ray, const glm::vec3& lo, const glm::vec3& hi, float t_min,
                    float t_max, float& t_entry) {
    constexpr float kFarWidening = 1.0f + 2.0f * (3.0f * 0x1p-24f) / (1.0f - 3.0f * 0x1p-24f);
    float t_near = t_min, t_far = t_max;
    for (int a = 0; a < 3; ++a) {
        // The plane the ray meets first is known from the sign of its direction, so there is no
        // data-dependent swap (rounding is monotonic: t0 <= t1 still holds).
        const bool negative = ray.negative[a];
        const float t0 = ((negative ? hi[a] : lo[a]) - ray.origin[a]) * ray.inv_direction[a];
        const float t1 = ((negative ? lo[a] : hi[a]) - ray.origin[a]) * ray.inv_direction[a];
        // 0 * inf: a zero direction component and the origin on this slab's plane, so the ray
        // runs inside the closed slab. Merely ignoring the NaN would keep the other bound, +-inf,
        // and cull the box.
        if constexpr (kInfiniteInverse)
            if (std::isnan(t0) || std::isnan(t1)) continue;
        t_near = t0 > t_near ? t0 : t_near;
        t_far = std::min(t_far, t1 * kFarWidening);
    }
    t_entry = t_near;
    return t_near <= t_far;
}

struct TriangleHit {
    std::uint32_t triangle = 0;  // index into the mesh's triangles
    glm::vec3 barycentric{0.0f};
    float t = 0.0f;
};

// Nearest-first traversal of a BVH (the mesh BVHs and the top level over instances share it):
// visits the leaves that the ray reaches with t in [t_min, best], the nearer child first, and
// calls leaf(node) for each; leaf lowers `best` when it finds something nearer, which prunes the
// rest. At most one pending sibling per level: the build caps the depth at kBvhMaxDepth.
template <bool kInfiniteInverse, class Leaf>
inline void traverse_nearest(const BvhNode* nodes, const PreparedRay& ray, float t_min, float& best,
                             Leaf&& leaf) {
    float t_entry;
    if (!ray_box<kInfiniteInverse>(ray, nodes[0].lo, nodes[0].hi, t_min, best, t_entry)) return;
    struct Pending {
        std::uint32_t node;
        float t_entry;
    };
    Pending stack[kBvhStackSize];
    int size = 0;
    std::uint32_t node = 0;
    for (;;) {
        const BvhNode& current = nodes[node];
        if (current.is_leaf()) {
            leaf(current);
        } else {
            float t_a, t_b;
            const BvhNode& a = nodes[current.index];
            const BvhNode& b = nodes[current.index + 1];
            const bool hit_a = ray_box<kInfiniteInverse>(ray, a.lo, a.hi, t_min, best, t_a);
            const bool hit_b = ray_box<kInfiniteInverse>(ray, b.lo, b.hi, t_min, best, t_b);
            if (hit_a && hit_b) {
                const bool a_first = t_a <= t_b;
                assert(size < kBvhStackSize);
                stack[size++] =
                    a_first ? Pending{current.index + 1, t_b} : Pending{current.index, t_a};
                node = a_first ? current.index : current.index + 1;
                continue;
            }
            if (hit_a || hit_b) {
                node = hit_a ? current.index : current.index + 1;
                continue;
            }
        }
        // The next pending node that can still hold something nearer than the best hit.
        for (;;) {
            if (size == 0) return;
            const Pending next = stack[--size];
            if (next.t_entry <= best) {
                node = next.node;
                break;
            }
        }
    }
}

// Watertight ray/triangle intersection (Woop, Benthin, Wald 2013): corners sheared into ray
// space, edge functions U, V, W (recomputed in double when one is exactly 0, where their sign is
// then exact), hit when all three have one sign; both facings are hit. A point exactly on an edge
// (its edge function exactly 0) is decided as if it were moved by an infinitesimal
// (+e, +e^2) in ray-space (x, y): the edge counts as inside for exactly one of the two triangles
// that share it with opposite directions, and a vertex for exactly one triangle of its fan. So a
// ray through an edge or vertex of a closed mesh crosses it exactly once.
// On a hit with t in [t_min, t_max]: barycentric = (alpha, beta, gamma) for corners p0, p1, p2.
bool intersect_triangle(const PreparedRay& ray, const float p0[3], const float p1[3],
                        const float p2[3], float t_min, float t_max, glm::vec3& barycentric,
                        float& t);
bool intersect_triangle(const PreparedRay& ray, const glm::vec3& p0, const glm::vec3& p1,
                        const glm::vec3& p2, float t_min, float t_max, glm::vec3& barycentric,
                        float& t);

// A mesh's triangles in model space under a BVH. Stores its own copy of the corners, in leaf
// order, so a traversal reads them sequentially.
class MeshBvh {
  public:
    explicit MeshBvh(const Mesh& mesh);

    // The box of every triangle (empty for a mesh without triangles).
    Aabb bounds() const;
    const Bvh& bvh() const { return bvh_; }
    std::size_t triangle_count() const { return corners_.size(); }

    // The nearest hit with t in [t_min, t_max] (equal t: the lower triangle index), children
    // visited front to back. No allocation.
    bool intersect(const PreparedRay& ray, float t_min, float t_max, TriangleHit& hit) const {
        return ray.finite_inverse ? nearest<false>(ray, t_min, t_max, hit)
                                  : nearest<true>(ray, t_min, t_max, hit);
    }
    // Appends every hit with t in [t_min, t_max], in no particular order.
    void intersect_all(const PreparedRay& ray, float t_min, float t_max,
                       std::vector<TriangleHit>& hits) const;

  private:
    template <bool kInfiniteInverse>
    bool nearest(const PreparedRay& ray, float t_min, float t_max, TriangleHit& hit) const;

    struct Corners {
        float p[3][3];
    };
    Bvh bvh_;
    std::vector<Corners> corners_;  // corners_[slot] = the triangle bvh_.order[slot]
};

}  // namespace baryon::scene
