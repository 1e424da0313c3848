// baryon info: what a scene file holds — the node tree with local transforms and mesh
// instances, stored meshes versus drawn instances, world bounds, cameras and lights.
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

#include "cli/args.h"
#include "cli/commands.h"
#include "cli/report.h"
#include "cli/scene_flags.h"
#include "scenegraph/outline.h"

namespace baryon::cli {

namespace {

const char* const kInfoHelp =
    R"help(usage: baryon info [SCENE] [--scene N] [--set PATH.PROPERTY=VALUES]... [--json]

Prints SCENE's node tree (names, local transforms, material overrides, mesh instances with
triangle counts), the meshes stored versus the instances drawn, the world bounds, the cameras
and the lights. Without SCENE, describes the built-in robot arm scene. A node that appears under several parents is
listed in full once and marked "(shared)" where it appears again.

  --scene N     glTF: describe the file's scene N
  --memory-limit SIZE   memory the flattened scene may need (default: half the physical memory)
  --set PATH.PROPERTY=VALUES  pose a node first, as for render (see baryon render --help);
                repeatable; a rotation set so is printed as given
  --arm YAW,SHOULDER,ELBOW  pose the built-in robot arm first, as for render
  --json        print one JSON object instead (nodes as a flat list with child ids)
  -h, --help    show this text

Exit status: 0 on success, 1 on bad input, 2 on bad usage.
)help";

// Tree lines are indented two spaces a level up to this depth; deeper lines say their depth.
constexpr std::size_t kMaxIndent = 40;

std::string vec(const glm::vec3& v) {
    std::string out = "(";
    out.append(vec_text(v)).append(")");
    return out;
}

std::string camera_line(const scene::Scene& s, const scene::CameraNode& c) {
    char buffer[256];
    if (c.projection == raster::Projection::perspective)
        std::snprintf(buffer, sizeof buffer, "perspective, yfov %g deg, znear %g, zfar %.6g%s",
                      c.yfov_degrees, c.znear, c.zfar.value_or(0.0f), c.zfar ? "" : " (infinite)");
    else
        std::snprintf(buffer, sizeof buffer, "orthographic, xmag %g, ymag %g, znear %g, zfar %g",
                      c.xmag, c.ymag, c.znear, c.zfar.value_or(0.0f));
    return "'" + c.name + "' on node '" + s.nodes[c.node].name + "': " + buffer;
}

}  // namespace

int info_command(const std::vector<std::string>& argv) {
    SceneFlags flags;
    bool json = false;
    Args args(argv);
    while (!args.done()) {
        const std::string flag = args.next();
        if (flag == "-h" || flag == "--help") {
            std::cout << kInfoHelp;
            return 0;
        } else if (flag == "--json") {
            args.no_value(flag);
            json = true;
        } else if (flag == "--scene" || flag == "--memory-limit" || flag == "--set" ||
                   flag == "--arm") {
            parse_scene_flag(flag, args, flags);
        } else if (!flag.empty() && flag[0] == '-') {
            throw UsageError("info: unknown option '" + flag + "' (see baryon info --help)");
        } else {
            set_scene_path(flag, flags);
        }
    }
    check_scene_flags(flags);
    const PreparedScene p = prepare(flags, raster::RenderOptions{}, 0);  // no image
    for (const std::string& w : p.warnings) std::cerr << "baryon: warning: " << w << '\n';
    const scene::Scene& s = p.scene;
    const std::vector<scene::OutlineEntry> tree = scene::outline(s);
    std::size_t stored_triangles = 0;
    for (const scene::Mesh& m : s.meshes) stored_triangles += m.triangle_count();
    std::size_t depth = 0;
    for (const scene::OutlineEntry& e : tree) depth = std::max(depth, e.depth + 1);
    const raster::Bounds box = raster::bounds(p.flat.soup);
    const std::string file = flags.scene_path ? flags.scene_path->string() : "(built-in scene)";

    if (json) {
        nlohmann::json out;
        out["file"] = file;
        out["node_count"] = s.nodes.size();
        out["depth"] = depth;
        out["roots"] = s.roots;
        out["meshes_stored"] = s.meshes.size();
        out["triangles_stored"] = stored_triangles;
        out["instances_drawn"] = p.flat.instances.size();
        out["triangles_drawn"] = p.flat.soup.triangle_count();
        out["bounds"] = {{"min", json_vec(box.lo)}, {"max", json_vec(box.hi)}};
        nlohmann::json nodes = nlohmann::json::array();
        for (const scene::OutlineEntry& e : tree) {
            if (e.repeated) continue;
            const scene::Node& n = s.nodes[e.node];
            nlohmann::json meshes = nlohmann::json::array();
            for (const scene::MeshId m : n.meshes)
                meshes.push_back({{"mesh", m},
                                  {"name", s.meshes[m].name},
                                  {"triangles", s.meshes[m].triangle_count()}});
            nodes.push_back({{"id", e.node},
                             {"name", n.name},
                             {"depth", e.depth},
                             {"local", scene::describe(n.local)},
                             {"children", n.children},
                             {"meshes", meshes},
                             {"material", n.material && *n.material < s.materials.size()
                                              ? nlohmann::json(s.materials[*n.material].name)
                                              : nlohmann::json()}});
        }
        out["nodes"] = std::move(nodes);
        nlohmann::json meshes = nlohmann::json::array();
        for (std::size_t i = 0; i < s.meshes.size(); ++i)
            meshes.push_back({{"id", i},
                              {"name", s.meshes[i].name},
                              {"vertices", s.meshes[i].vertex_count()},
                              {"triangles", s.meshes[i].triangle_count()},
                              {"material", s.meshes[i].material}});
        out["meshes"] = std::move(meshes);
        nlohmann::json cameras = nlohmann::json::array();
        for (const scene::CameraNode& c : s.cameras)
            cameras.push_back(
                {{"name", c.name},
                 {"node", c.node},
                 {"projection",
                  c.projection == raster::Projection::perspective ? "perspective" : "orthographic"},
                 {"yfov_degrees", c.yfov_degrees},
                 {"znear", c.znear},
                 {"zfar", c.zfar ? nlohmann::json(*c.zfar) : nlohmann::json()}});
        out["cameras"] = std::move(cameras);
        nlohmann::json lights = nlohmann::json::array();
        for (const raster::DirectionalLight& l : p.lighting.lights)
            lights.push_back({{"direction", json_vec(l.direction)}, {"color", json_vec(l.color)}});
        out["lights"] = {{"ambient", json_vec(p.lighting.ambient)},
                         {"directional", std::move(lights)},
                         {"from_scene", s.lighting.has_value()}};
        out["render_camera"] = {
            {"eye", json_vec(p.camera.eye)}, {"target", json_vec(p.camera.target)},
            {"up", json_vec(p.camera.up)},   {"fov_degrees", p.camera.fov_y_degrees},
            {"near", p.camera.near},         {"far", p.camera.far}};
        std::cout << out.dump(2) << '\n';
        return 0;
    }

    std::cout << "scene: " << file << '\n'
              << "nodes: " << s.nodes.size() << " (" << s.roots.size() << " roots, depth " << depth
              << ")\n"
              << "meshes stored: " << s.meshes.size() << " (" << stored_triangles
              << " triangles); instances drawn: " << p.flat.instances.size() << " ("
              << p.flat.soup.triangle_count() << " triangles)\n"
              << "materials: " << s.materials.size() << '\n'
              << "world bounds: " << vec(box.lo) << " .. " << vec(box.hi) << '\n';
    std::cout << "cameras: " << s.cameras.size() + (s.camera ? 1 : 0) << '\n';
    if (s.camera)
        std::cout << "  scene camera: eye " << vec(s.camera->eye) << ", target "
                  << vec(s.camera->target) << ", fov " << s.camera->fov_y_degrees << " deg\n";
    for (std::size_t i = 0; i < s.cameras.size(); ++i)
        std::cout << "  [" << i << "] " << camera_line(s, s.cameras[i]) << '\n';
    std::cout << "lights: ambient " << vec(p.lighting.ambient)
              << (s.lighting ? "" : " (default lighting; the scene has none)") << '\n';
    for (const raster::DirectionalLight& l : p.lighting.lights)
        std::cout << "  directional towards " << vec(l.direction) << ", colour " << vec(l.color)
                  << '\n';
    std::cout << "tree:\n";
    for (const scene::OutlineEntry& e : tree) {
        const scene::Node& n = s.nodes[e.node];
        std::string line = "  ";
        if (e.depth <= kMaxIndent)
            line += std::string(2 * e.depth, ' ');
        else
            line += std::string(2 * kMaxIndent, ' ') + "[depth " + std::to_string(e.depth) + "] ";
        if (n.name.empty()) {
            line += '#';
            line += std::to_string(e.node);
        } else {
            line += n.name;
        }
        if (e.repeated) {
            line += e.cycle ? "  (cycle: its own ancestor)" : "  (shared, listed above)";
        } else {
            const std::string local = scene::describe(n.local);
            if (local != "identity") line += "  " + local;
            // An override recolours the subtree; the meshes below stay the ones counted.
            if (n.material && *n.material < s.materials.size())
                line += "  (subtree material '" + s.materials[*n.material].name + "')";
            for (const scene::MeshId m : n.meshes)
                line += "  [mesh '" + s.meshes[m].name + "', " +
                        std::to_string(s.meshes[m].triangle_count()) + " triangles]";
        }
        std::cout << line << '\n';
    }
    return 0;
}

}  // namespace baryon::cli
