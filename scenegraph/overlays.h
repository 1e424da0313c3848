// The geometry of the lecture's objects, as overlays the rasterizer draws unlit over any mode
// (raster/overlay.h): rendering normals at the vertices, geometric normals at the triangle
// centroids, each node's frame at its world transform, a ray from the ray caster with its hit
// and both normals there, each instance's world box, and each node's name at its origin.
//
// The colours are fixed, and the same idea keeps its colour everywhere: rendering (shading)
// normals cyan, geometric normals magenta, rays yellow, frames x red / y green / z blue.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "raster/overlay.h"
#include "raster/triangle_soup.h"
#include "scenegraph/flatten.h"
#include "scenegraph/raycast.h"
#include "scenegraph/scene.h"

namespace baryon::scene {

namespace overlay_color {
inline constexpr glm::vec3 rendering_normal{0.2f, 0.9f, 1.0f};
inline constexpr glm::vec3 geometric_normal{1.0f, 0.35f, 0.9f};
inline constexpr glm::vec3 ray{1.0f, 0.85f, 0.1f};
inline constexpr glm::vec3 hit{1.0f, 1.0f, 1.0f};
inline constexpr glm::vec3 axis_x{1.0f, 0.25f, 0.2f};
inline constexpr glm::vec3 axis_y{0.3f, 0.95f, 0.3f};
inline constexpr glm::vec3 axis_z{0.35f, 0.55f, 1.0f};
inline constexpr glm::vec3 bounds{1.0f, 0.6f, 0.15f};
inline constexpr glm::vec3 label{1.0f, 1.0f, 1.0f};
}  // namespace overlay_color

// The most node paths the frame and name overlays draw (one frame or name per path).
constexpr std::uint64_t kMaxOverlayNodePaths = 1u << 20;

// The length normals and frames get unless asked otherwise: 5 % of the diagonal of the soup's
// bounding box.
float default_overlay_length(const raster::TriangleSoup& soup);

// The soup's rendering normals as segments of `length` from every `every`-th vertex (vertex
// index divisible by it), as flatten() wrote them: with NormalTransform::direction they show the
// wrong normals. Nothing for a soup without normals. Texture-seam copies of a vertex (same
// instance, position and normal, other uv) are neither drawn nor counted: the surface has one
// normal there.
raster::Overlay vertex_normals(const raster::TriangleSoup& soup, float length,
                               std::size_t every = 1);

// The geometric normal (p2-p1)x(p3-p1), normalised, of every triangle from its centroid.
// Degenerate triangles have none.
raster::Overlay face_normals(const raster::TriangleSoup& soup, float length);

// Each node's local frame at its world transform M, once per path that reaches it: from the
// origin M(0) to M(length * e_i), x red, y green, z blue, with arrow heads. So an axis is
// `length` times the node's world scale along it, and a non-uniform scale shows. `nodes`
// empty: every node. Nodes whose world transform is not finite are left out. Throws
// baryon::Error as for_each_node() does.
raster::Overlay node_axes(const Scene& scene, const std::vector<NodeId>& nodes, float length);

// Each node's name (unnamed: "#id") at its world origin, once per path. `nodes` empty: every
// node.
raster::Overlay node_labels(const Scene& scene, const std::vector<NodeId>& nodes = {});

// Each instance's world-space axis-aligned box (of its flattened triangles), as 12 edges.
raster::Overlay instance_bounds(const Flattened& flat);

// The ray overlay: the ray from its origin to its nearest hit by exactly the ray caster `pick`
// uses (RaycastScene::raycast), the hit as a dot and its geometric and shading normals from it
// (`normal_length` long); when it misses, the ray runs to the far end of `scene_box` along it
// (or as far as the box's diagonal when the box is behind the origin) with an arrow head.
struct RayOverlay {
    raster::Overlay overlay;
    std::optional<Hit> hit;
    glm::vec3 end{0.0f};  // where the drawn ray ends: the hit position, or the far end
};
RayOverlay ray_overlay(const RaycastScene& caster, const Ray& ray, const raster::Bounds& scene_box,
                       float normal_length);

// Everything an overlay may show, as the CLI's --overlay flags ask for it.
struct OverlayRequest {
    std::optional<std::size_t> vertex_normals_every;  // vertex normals, every N-th vertex
    bool face_normals = false;
    std::optional<std::vector<NodeId>> axes;  // frames of these nodes (empty: every node)
    std::vector<Ray> rays;
    bool bounds = false;
    std::optional<std::vector<NodeId>> node_labels;  // names of these nodes (empty: every node)
    std::vector<raster::OverlayLabel> labels;        // text at world points
    std::optional<float> normal_length;              // world units; default_overlay_length()
    std::optional<float> axis_length;                // world units per unit of node scale; the same
    // How the ray caster make_overlay() builds moves the hits' shading normals (as the
    // flattening did); a caster passed in brings its own.
    NormalTransform normals = NormalTransform::inverse_transpose;
};

// The overlay of `request` for the scene and its flattening (normals come from `flat`, so they
// show the normal transform it was made with). Rays are cast with `caster` when given, else with
// a RaycastScene built here.
raster::Overlay make_overlay(const Scene& scene, const Flattened& flat,
                             const OverlayRequest& request, const RaycastScene* caster = nullptr);

}  // namespace baryon::scene
