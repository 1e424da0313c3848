// The one walk over a scene graph that flatten() and the ray caster share: every mesh instance
// reached along a path from a root, in depth-first order, with its world transform (the product
// of the local transforms along the path). Iterative, so depth is bounded only by memory; a
// node that is its own ancestor is an error naming the path.
#pragma once

#include <functional>
#include <vector>

#include "scenegraph/scene.h"
#include "scenegraph/transform.h"

namespace baryon::scene {

// Every mesh valid (check_mesh) and its material index in range: the checks flatten() and the
// ray caster both make before they walk, so that both refuse the same scenes with one message.
void check_scene_meshes(const Scene& scene);

// visit(path, mesh, world_from_model) once per (path, mesh instance), in the order flatten()
// numbers its object ids. Throws baryon::Error on a cycle or an index out of range.
void for_each_instance(const Scene& scene,
                       const std::function<void(const std::vector<NodeId>& path, MeshId mesh,
                                                const Transform& world)>& visit);

}  // namespace baryon::scene
