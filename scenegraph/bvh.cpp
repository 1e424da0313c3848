#include "scenegraph/bvh.h"

#include <algorithm>
#include <cassert>
#include <glm/common.hpp>
#include <limits>
#include <numeric>

#include "core/error.h"

namespace baryon::scene {

void Aabb::grow(const glm::vec3& p) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
}

void Aabb::grow(const Aabb& b) {
    lo = glm::min(lo, b.lo);
    hi = glm::max(hi, b.hi);
}

float Aabb::half_area() const {
    if (empty()) return 0.0f;
    const glm::vec3 e = hi - lo;
    return e.x * e.y + e.y * e.z + e.z * e.x;
}

namespace {

constexpr int kBins = 16;
constexpr std::uint32_t kLeafSize = 4;
// Above this many items a node that no binned split improves is split at the median anyway.
constexpr std::uint32_t kLargestLeaf = 16;
// The SAH cost of visiting a node, in units of one item test.
constexpr float kTraversalCost = 1.0f;

struct BuildTask {
    std::uint32_t node;
    std::uint32_t begin, end;  // slots in Bvh::order
    int depth;
};

int longest_axis(const glm::vec3& e) {
    return e.x >= e.y && e.x >= e.z ? 0 : (e.y >= e.z ? 1 : 2);
}

// Where the items of [begin, end) split by binned SAH; `end` or `begin` when no split beats
// the leaf.
std::uint32_t sah_split(std::vector<std::uint32_t>& order, std::uint32_t begin, std::uint32_t end,
                        std::span<const Aabb> boxes, const std::vector<glm::vec3>& centroids,
                        const Aabb& node_box, const Aabb& centroid_box, int axis) {
    const float lo = centroid_box.lo[axis];
    const float extent = centroid_box.hi[axis] - lo;
    if (!(extent > 0.0f)) return end;
    const float scale = float(kBins) / extent;
    // Clamped before the conversion: a centroid extent that overflows to infinity (scale 0, and
    // inf * 0) or is denormal (scale infinite) makes the product NaN or infinite, which no int
    // can hold. NaN goes to the first bin.
    const auto bin_of = [&](std::uint32_t item) {
        const float b = (centroids[item][axis] - lo) * scale;
        return static_cast<int>(b >= 0.0f ? std::min(b, float(kBins - 1)) : 0.0f);
    };
    std::uint32_t counts[kBins] = {};
    Aabb bounds[kBins];
    for (std::uint32_t i = begin; i < end; ++i) {
        const int b = bin_of(order[i]);
        ++counts[b];
        bounds[b].grow(boxes[order[i]]);
    }
    // Costs of the right-hand sides, swept from the last bin.
    float right_cost[kBins] = {};
    Aabb right;
    std::uint32_t right_count = 0;
    for (int b = kBins - 1; b > 0; --b) {
        right.grow(bounds[b]);
        right_count += counts[b];
        right_cost[b] = right.half_area() * float(right_count);
    }
    Aabb left;
    std::uint32_t left_count = 0;
    float best_cost = std::numeric_limits<float>::infinity();
    int best_bin = -1;
    const std::uint32_t count = end - begin;
    for (int b = 0; b + 1 < kBins; ++b) {
        left.grow(bounds[b]);
        left_count += counts[b];
        if (left_count == 0 || left_count == count) continue;
        const float cost = left.half_area() * float(left_count) + right_cost[b + 1];
        if (cost < best_cost) {
            best_cost = cost;
            best_bin = b;
        }
    }
    // Both costs are scaled by the node's half area, which the comparison does not need.
    const float area = node_box.half_area();
    if (best_bin < 0 || !(kTraversalCost * area + best_cost < float(count) * area)) return end;
    const auto middle =
        std::partition(order.begin() + begin, order.begin() + end,
                       [&](std::uint32_t item) { return bin_of(item) <= best_bin; });
    return static_cast<std::uint32_t>(middle - order.begin());
}

}  // namespace

Bvh build_bvh(std::span<const Aabb> boxes) {
    Bvh out;
    if (boxes.empty()) return out;
    if (boxes.size() >= std::numeric_limits<std::uint32_t>::max() / 2)
        throw Error("bvh: too many items (" + std::to_string(boxes.size()) + ")");
    const auto n = static_cast<std::uint32_t>(boxes.size());
    std::vector<glm::vec3> centroids(n);
    for (std::uint32_t i = 0; i < n; ++i) centroids[i] = boxes[i].centre();
    out.order.resize(n);
    std::iota(out.order.begin(), out.order.end(), 0u);
    out.nodes.reserve(2 * std::size_t{n});
    out.nodes.resize(2);  // the root, and the unused slot that aligns sibling pairs

    std::vector<BuildTask> work{{0, 0, n, 0}};
    while (!work.empty()) {
        const BuildTask task = work.back();
        work.pop_back();
        Aabb box, centroid_box;
        for (std::uint32_t i = task.begin; i < task.end; ++i) {
            box.grow(boxes[out.order[i]]);
            centroid_box.grow(centroids[out.order[i]]);
        }
        out.nodes[task.node].lo = box.lo;
        out.nodes[task.node].hi = box.hi;
        out.depth = std::max(out.depth, task.depth);
        const std::uint32_t count = task.end - task.begin;
        const auto make_leaf = [&] {
            out.nodes[task.node].index = task.begin;
            out.nodes[task.node].count = count;
        };
        if (count <= kLeafSize || task.depth >= kBvhMaxDepth) {
            make_leaf();
            continue;
        }
        const int axis = longest_axis(centroid_box.hi - centroid_box.lo);
        std::uint32_t middle =
            sah_split(out.order, task.begin, task.end, boxes, centroids, box, centroid_box, axis);
        if (middle == task.begin || middle == task.end) {
            if (count <= kLargestLeaf) {
                make_leaf();
                continue;
            }
            middle = task.begin + count / 2;
            std::nth_element(out.order.begin() + task.begin, out.order.begin() + middle,
                             out.order.begin() + task.end, [&](std::uint32_t a, std::uint32_t b) {
                                 return centroids[a][axis] < centroids[b][axis];
                             });
        }
        const auto first_child = static_cast<std::uint32_t>(out.nodes.size());
        out.nodes.resize(out.nodes.size() + 2);
        out.nodes[task.node].index = first_child;
        out.nodes[task.node].count = 0;
        work.push_back({first_child + 1, middle, task.end, task.depth + 1});
        work.push_back({first_child, task.begin, middle, task.depth + 1});
    }
    return out;
}

PreparedRay::PreparedRay(const glm::vec3& o, const glm::vec3& d) {
    for (int a = 0; a < 3; ++a) {
        origin[a] = o[a];
        direction[a] = d[a];
    }
    const glm::vec3 magnitude = glm::abs(d);
    valid = std::isfinite(o.x) && std::isfinite(o.y) && std::isfinite(o.z) && std::isfinite(d.x) &&
            std::isfinite(d.y) && std::isfinite(d.z) &&
            (magnitude.x > 0.0f || magnitude.y > 0.0f || magnitude.z > 0.0f);
    // Woop et al.: z is the dominant axis; x and y are swapped when d[kz] < 0, which keeps the
    // sign of the edge functions (the winding) as seen along the ray.
    kz = longest_axis(magnitude);
    kx = (kz + 1) % 3;
    ky = (kx + 1) % 3;
    if (d[kz] < 0.0f) std::swap(kx, ky);
    finite_inverse = false;
    for (bool& n : negative) n = false;
    if (!valid) {
        for (float& v : inv_direction) v = 0.0f;
        sx = sy = sz = 0.0f;
        return;
    }
    for (int a = 0; a < 3; ++a) {
        inv_direction[a] = 1.0f / d[a];
        negative[a] = std::signbit(inv_direction[a]);
    }
    finite_inverse = std::isfinite(inv_direction[0]) && std::isfinite(inv_direction[1]) &&
                     std::isfinite(inv_direction[2]);
    sx = d[kx] / d[kz];
    sy = d[ky] / d[kz];
    sz = 1.0f / d[kz];
}

namespace {

// The sign an edge function that is exactly 0 at the ray-space origin takes once the origin is
// moved to (+e, +e^2): for an edge function cross(q, r) of corners q, r (the origin at 0), that
// is the sign of (q - r).y, or of (r - q).x when the edge is horizontal. 0 only when q and r
// coincide in ray space (a triangle seen edge-on, which is never hit).
int tie_sign(float qx, float qy, float rx, float ry) {
    if (qy != ry) return qy > ry ? 1 : -1;
    if (rx != qx) return rx > qx ? 1 : -1;
    return 0;
}

int sign_of(double value, int tie) {
    return value > 0.0 ? 1 : (value < 0.0 ? -1 : tie);
}

// The double-precision path, taken when an edge function is exactly 0 in float: the products of
// floats are exact in double and their difference is rounded once, so the signs are exact, and
// exact zeros are then decided by the tie rule.
[[gnu::noinline]] bool intersect_exact(float ax, float ay, float az, float bx, float by, float bz,
                                       float cx, float cy, float cz, float t_min, float t_max,
                                       glm::vec3& barycentric, float& t) {
    const double u = double(cx) * by - double(cy) * bx;
    const double v = double(ax) * cy - double(ay) * cx;
    const double w = double(bx) * ay - double(by) * ax;
    const int su = sign_of(u, tie_sign(cx, cy, bx, by));
    const int sv = sign_of(v, tie_sign(ax, ay, cx, cy));
    const int sw = sign_of(w, tie_sign(bx, by, ax, ay));
    if (su == 0 || su != sv || su != sw) return false;
    const double det = u + v + w;
    if (det == 0.0) return false;
    const double t_exact = (u * az + v * bz + w * cz) / det;
    const auto t_hit = static_cast<float>(t_exact);
    if (!(t_hit >= t_min && t_hit <= t_max)) return false;
    t = t_hit;
    barycentric = glm::vec3(float(u / det), float(v / det), float(w / det));
    return true;
}

// The float path, forced inline into the traversal loop (measured: 5-10% more rays/s).
[[gnu::always_inline]] inline bool watertight(const PreparedRay& ray, const float p0[3],
                                              const float p1[3], const float p2[3], float t_min,
                                              float t_max, glm::vec3& barycentric, float& t) {
    const int kx = ray.kx, ky = ray.ky, kz = ray.kz;
    const float* o = ray.origin;
    // Corners relative to the origin, then sheared so that the ray runs along +z from (0, 0).
    const float az = p0[kz] - o[kz], bz = p1[kz] - o[kz], cz = p2[kz] - o[kz];
    const float ax = (p0[kx] - o[kx]) - ray.sx * az, ay = (p0[ky] - o[ky]) - ray.sy * az;
    const float bx = (p1[kx] - o[kx]) - ray.sx * bz, by = (p1[ky] - o[ky]) - ray.sy * bz;
    const float cx = (p2[kx] - o[kx]) - ray.sx * cz, cy = (p2[ky] - o[ky]) - ray.sy * cz;
    // Edge functions: u for the edge p1p2 (so alpha, corner 0), v for p2p0, w for p0p1.
    const float u = cx * by - cy * bx;
    const float v = ax * cy - ay * cx;
    const float w = bx * ay - by * ax;
    if (u == 0.0f || v == 0.0f || w == 0.0f)
        return intersect_exact(ax, ay, ray.sz * az, bx, by, ray.sz * bz, cx, cy, ray.sz * cz, t_min,
                               t_max, barycentric, t);
    if ((u < 0.0f || v < 0.0f || w < 0.0f) && (u > 0.0f || v > 0.0f || w > 0.0f)) return false;
    const float det = u + v + w;  // non-zero: three terms of one sign
    const float t_scaled = u * (ray.sz * az) + v * (ray.sz * bz) + w * (ray.sz * cz);
    const float inv_det = 1.0f / det;
    const float t_hit = t_scaled * inv_det;
    if (!(t_hit >= t_min && t_hit <= t_max)) return false;
    t = t_hit;
    barycentric = glm::vec3(u * inv_det, v * inv_det, w * inv_det);
    return true;
}

}  // namespace

bool intersect_triangle(const PreparedRay& ray, const float p0[3], const float p1[3],
                        const float p2[3], float t_min, float t_max, glm::vec3& barycentric,
                        float& t) {
    return watertight(ray, p0, p1, p2, t_min, t_max, barycentric, t);
}

bool intersect_triangle(const PreparedRay& ray, const glm::vec3& p0, const glm::vec3& p1,
                        const glm::vec3& p2, float t_min, float t_max, glm::vec3& barycentric,
                        float& t) {
    const float a[3] = {p0.x, p0.y, p0.z}, b[3] = {p1.x, p1.y, p1.z}, c[3] = {p2.x, p2.y, p2.z};
    return intersect_triangle(ray, a, b, c, t_min, t_max, barycentric, t);
}

MeshBvh::MeshBvh(const Mesh& mesh) {
    std::vector<Aabb> boxes(mesh.triangles.size());
    for (std::size_t i = 0; i < boxes.size(); ++i)
        for (int k = 0; k < 3; ++k) boxes[i].grow(mesh.positions[mesh.triangles[i][k]]);
    bvh_ = build_bvh(boxes);
    corners_.resize(bvh_.order.size());
    for (std::size_t slot = 0; slot < corners_.size(); ++slot) {
        const glm::uvec3& tri = mesh.triangles[bvh_.order[slot]];
        for (int k = 0; k < 3; ++k)
            for (int a = 0; a < 3; ++a) corners_[slot].p[k][a] = mesh.positions[tri[k]][a];
    }
}

Aabb MeshBvh::bounds() const {
    if (bvh_.nodes.empty()) return {};
    return Aabb{bvh_.nodes[0].lo, bvh_.nodes[0].hi};
}

template <bool kInfiniteInverse>
bool MeshBvh::nearest(const PreparedRay& ray, float t_min, float t_max, TriangleHit& hit) const {
    if (bvh_.nodes.empty() || !ray.valid) return false;
    bool found = false;
    float best = t_max;
    traverse_nearest<kInfiniteInverse>(
        bvh_.nodes.data(), ray, t_min, best, [&](const BvhNode& leaf) {
            for (std::uint32_t slot = leaf.index; slot < leaf.index + leaf.count; ++slot) {
                const Corners& c = corners_[slot];
                glm::vec3 barycentric;
                float t;
                if (!watertight(ray, c.p[0], c.p[1], c.p[2], t_min, best, barycentric, t)) continue;
                const std::uint32_t triangle = bvh_.order[slot];
                if (found && !(t < best) && triangle > hit.triangle) continue;
                found = true;
                best = t;
                hit = TriangleHit{triangle, barycentric, t};
            }
        });
    return found;
}

template bool MeshBvh::nearest<false>(const PreparedRay&, float, float, TriangleHit&) const;
template bool MeshBvh::nearest<true>(const PreparedRay&, float, float, TriangleHit&) const;

void MeshBvh::intersect_all(const PreparedRay& ray, float t_min, float t_max,
                            std::vector<TriangleHit>& hits) const {
    if (bvh_.nodes.empty() || !ray.valid) return;
    const BvhNode* nodes = bvh_.nodes.data();
    std::uint32_t stack[kBvhStackSize];
    int size = 0;
    stack[size++] = 0;
    while (size > 0) {
        const BvhNode& current = nodes[stack[--size]];
        float t_entry;
        if (!ray_box(ray, current.lo, current.hi, t_min, t_max, t_entry)) continue;
        if (current.is_leaf()) {
            for (std::uint32_t slot = current.index; slot < current.index + current.count; ++slot) {
                const Corners& c = corners_[slot];
                glm::vec3 barycentric;
                float t;
                if (intersect_triangle(ray, c.p[0], c.p[1], c.p[2], t_min, t_max, barycentric, t))
                    hits.push_back(TriangleHit{bvh_.order[slot], barycentric, t});
            }
        } else {
            // Popping one node and pushing two keeps at most one entry per level, plus one.
            assert(size + 2 <= kBvhStackSize);
            stack[size++] = current.index + 1;
            stack[size++] = current.index;
        }
    }
}

}  // namespace baryon::scene
