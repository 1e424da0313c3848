// baryon info: what a scene file holds — the node tree with local transforms and mesh
// instances, stored meshes versus drawn instances, world bounds, cameras and lights.
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "cli/args.h"
#include "cli/commands.h"
#include "cli/report.h"
#include "cli/scene_flags.h"
#include "scenegraph/outline.h"
#include "scenegraph/world_matrices.h"

namespace baryon::cli {

namespace {

const char* const kInfoHelp =
    R"help(usage: baryon info [SCENE] [--scene N] [--animation N|NAME] [--time SECONDS]
                  [--set PATH.PROPERTY=VALUES]... [--world] [--json]

Prints SCENE's node tree (names, local transforms, material overrides, mesh instances with
triangle counts), the meshes stored versus the instances drawn, the world bounds, the cameras,
the lights and the animations. Without SCENE, describes the built-in robot arm scene. A node that appears under
several parents is listed in full once and marked "(shared)" where it appears again. A rotation
the scene file (or --set) wrote as axis and angle is shown as written.

  --scene N     glTF: describe the file's scene N
  --memory-limit SIZE   memory the flattened scene may need (default: half the physical memory)
  --set PATH.PROPERTY=VALUES  pose a node first, as for render (see baryon render --help);
                repeatable
  --arm YAW,SHOULDER,ELBOW  pose the built-in robot arm first, as for render
  --animation N|NAME, --time SECONDS  pose the scene as its animations have it at that time
                (default: all of them, at 0), as for render; the tree shows that pose
  --world       also print, for every node, the lecture's matrices: its local matrix, its world
                matrix M (the product of the local matrices from the root), M^-1, the normal
                matrix M_L^-T (the inverse transpose of M's linear part itself; M^-1 and M_L^-T
                are "singular" when M cannot be inverted), det(M_L) and whether M mirrors
                (det < 0). Rows are printed as rows: translation in the last column. A node
                under several parents gets the matrices of the first path that reaches it, as
                the tree lists it. Text rounds to 6 digits and shows float noise below 1e-6 of a
                matrix's largest entry as 0; --json has every float as computed.
  --json        print one JSON object instead (nodes as a flat list with child ids); with
                --world each node has local_matrix, world_matrix, world_inverse, normal_matrix
                (3x3; both null when M is singular), determinant, mirrors, parent (the node the
                matrices were taken through, null for a root) and shared, every matrix a list of
                rows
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

std::string node_label(const scene::Scene& s, scene::NodeId id) {
    const std::string& name = s.nodes[id].name;
    if (!name.empty()) return name;
    std::string label = "#";
    label += std::to_string(id);
    return label;
}

using Block = std::pair<std::string, std::vector<std::string>>;  // a title and its lines

std::size_t block_width(const Block& block) {
    std::size_t w = block.first.size();
    for (const std::string& l : block.second) w = std::max(w, l.size());
    return w;
}

// Blocks of lines side by side under their titles, the columns `width` wide (at least).
void print_side_by_side(const std::vector<Block>& blocks, std::vector<std::size_t> width,
                        const std::string& indent) {
    std::size_t rows = 0;
    for (std::size_t b = 0; b < blocks.size(); ++b) {
        width[b] = std::max(width[b], block_width(blocks[b]));
        rows = std::max(rows, blocks[b].second.size());
    }
    for (std::size_t r = 0; r <= rows; ++r) {
        std::string line = indent;
        for (std::size_t b = 0; b < blocks.size(); ++b) {
            const std::string cell = r == 0                            ? blocks[b].first
                                     : r - 1 < blocks[b].second.size() ? blocks[b].second[r - 1]
                                                                       : std::string();
            line += cell;
            if (b + 1 < blocks.size()) line += std::string(width[b] + 4 - cell.size(), ' ');
        }
        while (!line.empty() && line.back() == ' ') line.pop_back();
        std::cout << line << '\n';
    }
}

std::vector<std::string> singular_lines() {
    return {"(singular: M has no inverse)"};
}

// One node's --world entry: its four matrices as aligned blocks, two side by side.
void print_node_matrices(const scene::Scene& s, const scene::NodeMatrices& m) {
    std::string head = "  " + node_label(s, m.node) + " (node " + std::to_string(m.node);
    if (m.parent) head += ", under '" + node_label(s, *m.parent) + "'";
    if (m.shared) head += ", shared: matrices along the first path";
    head += "): det(M_L) = " + num_text(m.determinant) +
            (m.mirrors ? ", mirrors (det < 0)" : ", does not mirror");
    std::cout << head << '\n';
    const std::vector<Block> top = {{"local (parent from node)", matrix_lines(m.local)},
                                    {"M (world from node)", matrix_lines(m.world)}};
    const std::vector<Block> bottom = {
        {"M^-1 (node from world)",
         m.world_inverse ? matrix_lines(*m.world_inverse) : singular_lines()},
        {"M_L^-T (normals)", m.normal_matrix ? matrix_lines(*m.normal_matrix) : singular_lines()}};
    // One left column for both rows of blocks, so that M and M_L^-T line up.
    const std::size_t left = std::max(block_width(top[0]), block_width(bottom[0]));
    print_side_by_side(top, {left, 0}, "    ");
    print_side_by_side(bottom, {left, 0}, "    ");
}

nlohmann::json json_world(const scene::NodeMatrices& m) {
    return {{"parent", m.parent ? nlohmann::json(*m.parent) : nlohmann::json()},
            {"shared", m.shared},
            {"local_matrix", json_matrix(m.local)},
            {"world_matrix", json_matrix(m.world)},
            {"world_inverse", m.world_inverse ? json_matrix(*m.world_inverse) : nlohmann::json()},
            {"normal_matrix", m.normal_matrix ? json_matrix(*m.normal_matrix) : nlohmann::json()},
            {"determinant", m.determinant},
            {"mirrors", m.mirrors}};
}

// One entry of the node tree: a node listed in full, or one reached again (shared, or a cycle).
struct TreeEntry {
    scene::OutlineEntry at;
    std::string label;  // the node's name, or #id
    // For a node listed in full:
    std::string local{};                             // describe(local)
    std::optional<std::string> material{};           // the subtree material's name, if any
    std::optional<glm::vec4> rotation_as_written{};  // axis and degrees (authored_rotation)
    std::optional<scene::NodeMatrices> matrices{};   // with --world
};

// What info says about a scene, found once: the text and the JSON both print these facts.
struct Summary {
    const PreparedScene& prepared;
    std::string file;
    bool world = false;     // the lecture's matrices asked for (--world)
    std::size_t depth = 0;  // nodes on the longest path the tree lists
    std::size_t stored_triangles = 0;
    std::size_t camera_count = 0;  // the scene's own camera and its camera nodes
    raster::Bounds bounds{};
    std::vector<TreeEntry> tree{};
};

Summary summarize(const PreparedScene& p, const SceneFlags& flags, bool world) {
    const scene::Scene& s = p.scene;
    Summary sum{p, flags.scene_path ? flags.scene_path->string() : "(built-in scene)", world};
    const std::vector<scene::OutlineEntry> outline = scene::outline(s);
    for (const scene::Mesh& m : s.meshes) sum.stored_triangles += m.triangle_count();
    for (const scene::OutlineEntry& e : outline) sum.depth = std::max(sum.depth, e.depth + 1);
    sum.camera_count = s.cameras.size() + (s.camera ? 1 : 0);
    sum.bounds = raster::bounds(p.flat.soup);
    const std::vector<scene::NodeMatrices> matrices =
        world ? scene::world_matrices(s, outline) : std::vector<scene::NodeMatrices>{};
    std::size_t listed = 0;  // world_matrices() has one entry per full outline entry
    for (const scene::OutlineEntry& e : outline) {
        TreeEntry entry{e, node_label(s, e.node)};
        if (!e.repeated) {
            const scene::Node& n = s.nodes[e.node];
            entry.local = scene::describe(n.local);
            if (n.material && *n.material < s.materials.size())
                entry.material = s.materials[*n.material].name;
            entry.rotation_as_written = scene::authored_rotation(n.local);
            if (world) entry.matrices = matrices[listed];
            ++listed;
        }
        sum.tree.push_back(std::move(entry));
    }
    return sum;
}

nlohmann::json json_node(const scene::Scene& s, const TreeEntry& e) {
    const scene::Node& n = s.nodes[e.at.node];
    nlohmann::json meshes = nlohmann::json::array();
    for (const scene::MeshId m : n.meshes)
        meshes.push_back(
            {{"mesh", m}, {"name", s.meshes[m].name}, {"triangles", s.meshes[m].triangle_count()}});
    nlohmann::json node = {{"id", e.at.node},  {"name", n.name},         {"depth", e.at.depth},
                           {"local", e.local}, {"children", n.children}, {"meshes", meshes}};
    node["material"] = e.material ? nlohmann::json(*e.material) : nlohmann::json();
    if (const auto& written = e.rotation_as_written)
        node["rotation_as_written"] = {{"axis", json_vec(glm::vec3(*written))},
                                       {"degrees", written->w}};
    if (e.matrices) node.update(json_world(*e.matrices));
    return node;
}

void add_cameras_and_lights(const PreparedScene& p, nlohmann::json& out) {
    const scene::Scene& s = p.scene;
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
}

// The last key time of animation i (seconds).
double animation_end(const scene::Scene& s, std::size_t i) {
    return scene::animation_duration(s, scene::AnimationSelection{i, std::nullopt});
}

void print_json(const Summary& sum) {
    const PreparedScene& p = sum.prepared;
    const scene::Scene& s = p.scene;
    nlohmann::json out;
    out["file"] = sum.file;
    out["node_count"] = s.nodes.size();
    out["depth"] = sum.depth;
    out["roots"] = s.roots;
    out["meshes_stored"] = s.meshes.size();
    out["triangles_stored"] = sum.stored_triangles;
    out["instances_drawn"] = p.flat.instances.size();
    out["triangles_drawn"] = p.flat.soup.triangle_count();
    out["bounds"] = {{"min", json_vec(sum.bounds.lo)}, {"max", json_vec(sum.bounds.hi)}};
    nlohmann::json nodes = nlohmann::json::array();
    for (const TreeEntry& e : sum.tree)
        if (!e.at.repeated) nodes.push_back(json_node(s, e));
    out["nodes"] = std::move(nodes);
    nlohmann::json meshes = nlohmann::json::array();
    for (std::size_t i = 0; i < s.meshes.size(); ++i)
        meshes.push_back({{"id", i},
                          {"name", s.meshes[i].name},
                          {"vertices", s.meshes[i].vertex_count()},
                          {"triangles", s.meshes[i].triangle_count()},
                          {"material", s.meshes[i].material}});
    out["meshes"] = std::move(meshes);
    add_cameras_and_lights(p, out);
    nlohmann::json animations = nlohmann::json::array();
    for (std::size_t i = 0; i < s.animations.size(); ++i)
        animations.push_back({{"name", s.animations[i].name},
                              {"channels", s.animations[i].channels.size()},
                              {"duration", animation_end(s, i)}});
    out["animations"] = std::move(animations);
    std::cout << json_text(std::move(out)) << '\n';
}

void print_counts_cameras_and_lights(const Summary& sum) {
    const PreparedScene& p = sum.prepared;
    const scene::Scene& s = p.scene;
    std::cout << "scene: " << sum.file << '\n'
              << "nodes: " << s.nodes.size() << " (" << s.roots.size() << " roots, depth "
              << sum.depth << ")\n"
              << "meshes stored: " << s.meshes.size() << " (" << sum.stored_triangles
              << " triangles); instances drawn: " << p.flat.instances.size() << " ("
              << p.flat.soup.triangle_count() << " triangles)\n"
              << "materials: " << s.materials.size() << '\n'
              << "world bounds: " << vec(sum.bounds.lo) << " .. " << vec(sum.bounds.hi) << '\n';
    std::cout << "cameras: " << sum.camera_count << '\n';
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
    std::cout << "animations: " << s.animations.size() << '\n';
    for (std::size_t i = 0; i < s.animations.size(); ++i) {
        const scene::Animation& a = s.animations[i];
        std::cout << "  [" << i << "] " << (a.name.empty() ? "(unnamed)" : "'" + a.name + "'")
                  << ": " << a.channels.size()
                  << (a.channels.size() == 1 ? " channel, " : " channels, ") << animation_end(s, i)
                  << " s\n";
    }
}

std::string tree_line(const scene::Scene& s, const TreeEntry& e) {
    std::string line = "  ";
    if (e.at.depth <= kMaxIndent)
        line += std::string(2 * e.at.depth, ' ');
    else
        line += std::string(2 * kMaxIndent, ' ') + "[depth " + std::to_string(e.at.depth) + "] ";
    line += e.label;
    if (e.at.repeated)
        return line + (e.at.cycle ? "  (cycle: its own ancestor)" : "  (shared, listed above)");
    if (e.local != "identity") line += "  " + e.local;
    // An override recolours the subtree; the meshes below stay the ones counted.
    if (e.material) line += "  (subtree material '" + *e.material + "')";
    for (const scene::MeshId m : s.nodes[e.at.node].meshes)
        line += "  [mesh '" + s.meshes[m].name + "', " +
                std::to_string(s.meshes[m].triangle_count()) + " triangles]";
    return line;
}

void print_text(const Summary& sum) {
    const scene::Scene& s = sum.prepared.scene;
    print_counts_cameras_and_lights(sum);
    std::cout << "tree:\n";
    for (const TreeEntry& e : sum.tree) std::cout << tree_line(s, e) << '\n';
    if (!sum.world) return;
    std::cout << "world matrices (rows as rows, translation in the last column; M = M_parent * "
                 "local):\n";
    for (const TreeEntry& e : sum.tree)
        if (e.matrices) print_node_matrices(s, *e.matrices);
}

}  // namespace

int info_command(const std::vector<std::string>& argv) {
    SceneFlags flags;
    bool json = false, world = false;
    Args args(argv);
    while (!args.done()) {
        const std::string flag = args.next();
        if (flag == "-h" || flag == "--help") {
            std::cout << kInfoHelp;
            return 0;
        } else if (flag == "--json") {
            args.no_value(flag);
            json = true;
        } else if (flag == "--world") {
            args.no_value(flag);
            world = true;
        } else if (flag == "--scene" || flag == "--memory-limit" || flag == "--set" ||
                   flag == "--arm" || flag == "--animation" || flag == "--time") {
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
    const Summary summary = summarize(p, flags, world);
    if (json)
        print_json(summary);
    else
        print_text(summary);
    return 0;
}

}  // namespace baryon::cli
