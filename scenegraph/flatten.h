// Flattening: the scene graph becomes the rasterizer's world-space triangle soup. Each mesh
// instance reached along a path from a root is written once per path with M, the product of the
// local transforms along it: positions by M, rendering normals by M_L^-T (renormalised), and
// winding flipped where M mirrors, so faces keep pointing outward.
#pragma once

#include <string>
#include <vector>

#include "raster/triangle_soup.h"
#include "scenegraph/scene.h"
#include "scenegraph/transform.h"

namespace baryon::scene {

// One drawn instance: the soup's object id indexes this list.
struct Instance {
    std::vector<NodeId> path;  // from the root to the node holding the mesh
    MeshId mesh = 0;
    Transform world_from_model;
    std::uint32_t first_triangle = 0;  // the instance's triangles in the soup
    std::uint32_t triangle_count = 0;
};

struct Flattened {
    raster::TriangleSoup soup;
    std::vector<Instance> instances;
};

// Iterative (an explicit stack, no recursion on input structure). Throws baryon::Error when a
// node is its own ancestor (naming the path), or when an index in the scene is out of range.
Flattened flatten(const Scene& scene);

// "root/arm/hand": node names joined by '/', unnamed nodes as #id.
std::string path_string(const Scene& scene, const std::vector<NodeId>& path);

}  // namespace baryon::scene
