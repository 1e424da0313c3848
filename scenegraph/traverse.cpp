#include "scenegraph/traverse.h"

#include "raster/error.h"
#include "scenegraph/flatten.h"

namespace baryon::scene {

namespace {
struct Frame {
    NodeId node;
    std::size_t next_child;
    glm::mat4 world;  // a plain matrix: the inverse and normal matrix are only needed for meshes
};
}  // namespace

void check_scene_meshes(const Scene& scene) {
    for (const Mesh& mesh : scene.meshes) {
        check_mesh(mesh, "scene");
        if (!scene.materials.empty() && mesh.material >= scene.materials.size())
            throw Error("scene: mesh '" + mesh.name + "' uses material " +
                        std::to_string(mesh.material) + " of " +
                        std::to_string(scene.materials.size()));
    }
}

void for_each_instance(
    const Scene& scene,
    const std::function<void(const std::vector<NodeId>&, MeshId, const Transform&)>& visit) {
    std::vector<std::uint8_t> on_path(scene.nodes.size(), 0);
    std::vector<Frame> stack;
    std::vector<NodeId> path;

    const auto enter = [&](NodeId id, const glm::mat4& parent_world) {
        if (id >= scene.nodes.size())
            throw Error("scene: node " + std::to_string(id) + " does not exist (" +
                        std::to_string(scene.nodes.size()) + " nodes)");
        if (on_path[id]) {
            std::vector<NodeId> cycle = path;
            cycle.push_back(id);
            throw Error("scene: node cycle: " + path_string(scene, cycle) +
                        " (a node is its own ancestor)");
        }
        const Node& node = scene.nodes[id];
        const glm::mat4 world_matrix = parent_world * node.local.parent_from_local();
        on_path[id] = 1;
        path.push_back(id);
        if (!node.meshes.empty()) {
            const Transform world(world_matrix);
            for (const MeshId mesh : node.meshes) {
                if (mesh >= scene.meshes.size())
                    throw Error("scene: node '" + path_string(scene, path) + "' uses mesh " +
                                std::to_string(mesh) + " of " +
                                std::to_string(scene.meshes.size()));
                visit(path, mesh, world);
            }
        }
        stack.push_back(Frame{id, 0, world_matrix});
    };

    for (const NodeId root : scene.roots) {
        enter(root, glm::mat4(1.0f));
        while (!stack.empty()) {
            Frame& top = stack.back();
            const Node& node = scene.nodes[top.node];
            if (top.next_child < node.children.size()) {
                const NodeId child = node.children[top.next_child++];
                const glm::mat4 world = top.world;  // `top` may move when the stack grows
                enter(child, world);
            } else {
                on_path[top.node] = 0;
                path.pop_back();
                stack.pop_back();
            }
        }
    }
}

}  // namespace baryon::scene
