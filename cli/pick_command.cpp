// baryon pick: what is under a pixel, or along a ray — node path, mesh, triangle, barycentric
// coordinates, t and distance, position and both normals, all in world space.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli/args.h"
#include "cli/commands.h"
#include "cli/report.h"
#include "cli/scene_flags.h"
#include "scenegraph/raycast.h"
#include "scenegraph/raycast_renderer.h"
#include "scenegraph/triangle_intersect.h"

namespace baryon::cli {

namespace {

const char* const kPickHelp =
    R"help(usage: baryon pick [SCENE] --pixel X,Y [camera flags] [--size WxH] [--trace] [--json]
       baryon pick [SCENE] --ray OX,OY,OZ,DX,DY,DZ [--trace] [--json]
       baryon pick [SCENE] (--pixel X,Y | --ray ...) --triangle PATH:INDEX [--json]

Casts one ray into SCENE (or the built-in scene) through the scene graph and reports the
nearest hit: the node path (names from the root), the mesh and triangle, the barycentric
coordinates (alpha, beta, gamma) of the hit in that triangle, the ray parameter t and the
distance in world units, the world position, the geometric normal and the interpolated
shading normal (both unit, world space; the shading normal moved as --normal-transform says,
the geometric normal always the triangle's own), the texture coordinates (u, v) there when the
mesh has them (the corners' uvs blended by the barycentric coordinates, of the set the
material's texture uses; glTF's convention, v down), or that nothing was hit.

  --pixel X,Y             the ray through the centre of pixel (X, Y) of the image `render` would
                          make with the same flags (row 0 at the top), and only hits between the
                          near and far planes count, as in the image. Perspective camera: the ray
                          starts at the eye with a unit direction, so t is the distance from the
                          eye. Orthographic camera: the ray starts on the near plane and its
                          direction reaches the far plane, so t runs from 0 at the near plane to
                          1 at the far plane and the distance is measured from the near plane
                          (view depth = near + distance)
  --ray OX,OY,OZ,DX,DY,DZ a world-space ray from (OX, OY, OZ) along (DX, DY, DZ); the direction
                          is not normalised, so t and distance differ unless |D| = 1
  --trace                 the lecture's steps for the hit, one per line: the ray taken into the
                          instance's model space (M^-1 o, M_L^-1 d and its length), t (the same
                          in both spaces), the distance in model and in world units, the hit
                          triangle's corners in model and world space, its vertex normals in world
                          space (by M_L^-T unless --normal-transform says otherwise,
                          renormalised), their blend alpha n1 + beta n2 +
                          gamma n3 and the blend normalised (the shading normal)
  --triangle PATH:INDEX   the lecture's TriangleIntersect for triangle INDEX of the mesh at node
                          path PATH (as pick prints it; PATH:MESH:INDEX, MESH a name or number,
                          when the node holds several meshes), in world space: the plane's normal,
                          the t where the ray meets the plane, that point, its signed barycentric
                          coordinates and whether all three are >= 0 (inside), or that the ray is
                          parallel to the plane. Exit 0 either way; an unknown PATH or INDEX is
                          exit 2 naming what exists
  --json                  print one JSON object: hit, node, mesh, triangle, barycentric, t,
                          distance, distance_from, position, normal, shading_normal, uv (when
                          the mesh has texture coordinates); with --trace
                          also model_origin, model_direction, model_direction_length,
                          model_distance, world_distance, model_point, corners_model,
                          corners_world, vertex_normals_world, blended_normal for the hit, and
                          "instances": every instance whose world box the ray entered (node,
                          object, box_t, the model-space ray, hit, nearest, and the hit's keys);
                          with --triangle instead: node, mesh, triangle, corners_world,
                          plane_normal, plane_t, plane_point, signed_barycentric, inside,
                          parallel, degenerate, in_range, hit (plane keys null when parallel)
)help"
    "%SCENE_FLAGS%"
    R"help(
Exit status: 0 whether or not something was hit, 1 on bad input, 2 on bad usage.
)help";

std::vector<float> parse_floats(const std::string& flag, const std::string& text, std::size_t n) {
    std::vector<float> values;
    std::stringstream in(text);
    std::string part;
    while (std::getline(in, part, ',')) values.push_back(parse_float(flag, part));
    if (values.size() != n || (!text.empty() && text.back() == ','))
        throw UsageError(flag + ": expected " + std::to_string(n) +
                         " comma-separated numbers, got '" + text + "'");
    return values;
}

std::string vec(const glm::vec3& v) {
    return vec_text(v, true);
}

std::string dvec(const glm::dvec3& v) {
    return num_text(v.x, true) + ", " + num_text(v.y, true) + ", " + num_text(v.z, true);
}

nlohmann::json json_dvec(const glm::dvec3& v) {
    return {unsigned_zero(v.x), unsigned_zero(v.y), unsigned_zero(v.z)};
}

nlohmann::json json_corners(const glm::vec3 (&c)[3]) {
    return {json_vec(c[0]), json_vec(c[1]), json_vec(c[2])};
}

// --triangle PATH:INDEX or PATH:MESH:INDEX, as given.
struct TriangleRef {
    std::string text;
    std::string path;
    std::optional<std::string> mesh;
    std::uint32_t index = 0;
};

TriangleRef parse_triangle_ref(const std::string& text) {
    const std::size_t colon = text.rfind(':');
    const std::string index = colon == std::string::npos ? "" : text.substr(colon + 1);
    if (colon == std::string::npos || colon == 0 || index.empty() ||
        index.find_first_not_of("0123456789") != std::string::npos || index.size() > 9)
        throw UsageError(
            "--triangle: expected PATH:INDEX (a node path as pick prints it, and a "
            "triangle index of its mesh), got '" +
            text + "'");
    return TriangleRef{text, text.substr(0, colon), std::nullopt, std::uint32_t(std::stoul(index))};
}

// How many leading characters two strings share: for naming the closest paths.
std::size_t common_prefix(const std::string& a, const std::string& b) {
    std::size_t n = 0;
    while (n < a.size() && n < b.size() && a[n] == b[n]) ++n;
    return n;
}

std::string mesh_list(const scene::Scene& s, const std::vector<scene::MeshId>& meshes) {
    std::string out;
    for (const scene::MeshId m : meshes)
        out += (out.empty() ? "" : ", ") + std::to_string(m) + " '" + s.meshes[m].name + "'";
    return out;
}

// The instance --triangle names: its node path (the whole text before INDEX, or, when no
// instance has that path, the text before a last ':' naming the mesh), and the mesh on it.
const scene::Instance& find_instance(const PreparedScene& p, TriangleRef& ref) {
    const scene::Scene& s = p.scene;
    std::vector<std::string> paths;
    paths.reserve(p.flat.instances.size());
    for (const scene::Instance& i : p.flat.instances) paths.push_back(path_string(s, i.path));
    const auto with_path = [&](const std::string& path) {
        std::vector<std::size_t> found;
        for (std::size_t i = 0; i < paths.size(); ++i)
            if (paths[i] == path) found.push_back(i);
        return found;
    };
    std::vector<std::size_t> found = with_path(ref.path);
    if (found.empty() && ref.path.rfind(':') != std::string::npos) {
        const std::size_t colon = ref.path.rfind(':');
        std::vector<std::size_t> on_node = with_path(ref.path.substr(0, colon));
        if (!on_node.empty()) {
            ref.mesh = ref.path.substr(colon + 1);
            ref.path.resize(colon);
            found = std::move(on_node);
        }
    }
    if (found.empty()) {
        // The paths that share the longest beginning with what was given, in instance order.
        std::vector<std::size_t> order(paths.size());
        for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
        std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
            return common_prefix(paths[a], ref.path) > common_prefix(paths[b], ref.path);
        });
        std::string names;
        for (std::size_t k = 0; k < order.size() && k < 8; ++k)
            names += (k ? ", " : "") + paths[order[k]];
        if (order.size() > 8) names += ", ... (" + std::to_string(order.size()) + " in all)";
        throw UsageError(
            "--triangle " + ref.text + ": no instance at node path '" + ref.path + "'; " +
            (paths.empty() ? std::string("the scene has no instances") : "the closest: " + names));
    }
    std::vector<scene::MeshId> meshes;
    for (const std::size_t i : found) meshes.push_back(p.flat.instances[i].mesh);
    if (!ref.mesh) {
        if (found.size() > 1)
            throw UsageError("--triangle " + ref.text + ": node '" + ref.path + "' holds " +
                             std::to_string(found.size()) + " meshes (" + mesh_list(s, meshes) +
                             "): give PATH:MESH:INDEX");
        return p.flat.instances[found[0]];
    }
    for (const std::size_t i : found) {
        const scene::MeshId m = p.flat.instances[i].mesh;
        if (s.meshes[m].name == *ref.mesh || std::to_string(m) == *ref.mesh)
            return p.flat.instances[i];
    }
    throw UsageError("--triangle " + ref.text + ": node '" + ref.path + "' holds no mesh '" +
                     *ref.mesh + "'; it holds " + mesh_list(s, meshes));
}

// --triangle: the lecture's TriangleIntersect on one triangle, step by step.
int print_triangle_test(const PreparedScene& p, const scene::Ray& ray, TriangleRef ref, bool json) {
    const scene::Scene& s = p.scene;
    const scene::Instance& instance = find_instance(p, ref);
    const scene::Mesh& mesh = s.meshes[instance.mesh];
    if (ref.index >= mesh.triangles.size())
        throw UsageError("--triangle " + ref.text + ": mesh '" + mesh.name + "' has " +
                         std::to_string(mesh.triangles.size()) + " triangles" +
                         (mesh.triangles.empty()
                              ? std::string()
                              : " (0.." + std::to_string(mesh.triangles.size() - 1) + ")"));
    const glm::uvec3& tri = mesh.triangles[ref.index];
    glm::vec3 model[3], world[3];
    for (int k = 0; k < 3; ++k) {
        model[k] = mesh.positions[tri[k]];
        world[k] = instance.world_from_model.point(model[k]);
    }
    const scene::TriangleTest test = scene::triangle_test(ray, world[0], world[1], world[2]);
    const std::string node = path_string(s, instance.path);
    if (json) {
        nlohmann::json out;
        out["ray"] = {{"origin", json_vec(ray.origin)}, {"direction", json_vec(ray.direction)}};
        out["node"] = node;
        out["mesh"] = mesh.name;
        out["mesh_index"] = instance.mesh;
        out["triangle"] = ref.index;
        out["corners_model"] = json_corners(model);
        out["corners_world"] = json_corners(world);
        out["degenerate"] = test.degenerate;
        out["parallel"] = test.parallel;
        const bool plane = !test.degenerate && !test.parallel;
        out["plane_normal"] = test.degenerate ? nlohmann::json() : json_dvec(test.normal);
        out["plane_t"] = plane ? nlohmann::json(test.t) : nlohmann::json();
        out["plane_point"] = plane ? json_dvec(test.point) : nlohmann::json();
        out["signed_barycentric"] = plane ? json_dvec(test.barycentric) : nlohmann::json();
        out["inside"] = test.inside;
        out["in_range"] = test.in_range;
        out["hit"] = test.hit();
        std::cout << json_text(std::move(out)) << '\n';
        return 0;
    }
    std::cout << "ray: from " << vec(ray.origin) << " along " << vec(ray.direction) << '\n'
              << "triangle: " << ref.index << " of mesh '" << mesh.name << "' (mesh "
              << instance.mesh << ") at " << node << '\n'
              << "corners (world, M p): p1 = " << vec(world[0]) << "; p2 = " << vec(world[1])
              << "; p3 = " << vec(world[2]) << '\n';
    if (test.degenerate) {
        std::cout << "plane: none: the corners are collinear, (p2 - p1) x (p3 - p1) = 0\n";
        return 0;
    }
    std::cout << "plane normal n = (p2 - p1) x (p3 - p1) = " << dvec(test.normal) << '\n';
    if (test.parallel) {
        std::cout << "parallel: n . d = 0, the ray runs parallel to the plane and never meets "
                     "it\ninside: no\n";
        return 0;
    }
    const glm::dvec3& b = test.barycentric;
    std::string negative;
    for (int k = 0; k < 3; ++k)
        if (b[k] < 0.0)
            negative += (negative.empty() ? "" : ", ") + std::string(k == 0   ? "alpha"
                                                                     : k == 1 ? "beta"
                                                                              : "gamma");
    std::cout << "t = n . (p1 - o) / n . d = " << num_text(test.t, true) << '\n'
              << "plane point r(t) = o + t d = " << dvec(test.point) << '\n'
              << "signed barycentric (alpha, beta, gamma) = " << dvec(b) << '\n'
              << "inside (alpha, beta, gamma >= 0): "
              << (test.inside ? "yes" : "no (" + negative + " < 0)") << '\n'
              << "hit: "
              << (test.hit()     ? "yes, at t = " + num_text(test.t, true)
                  : !test.inside ? std::string("no: outside the triangle")
                  : test.t < ray.t_min
                      ? std::string("no: the plane point is before the ray's start")
                      : std::string("no: the plane point is beyond the ray's end"))
              << '\n';
    return 0;
}

// The keys one traced instance has in --trace --json.
nlohmann::json json_trace(const scene::Scene& s, const scene::InstanceTrace& e) {
    nlohmann::json out = {{"node", e.path_names},
                          {"object", e.object},
                          {"mesh", s.meshes[e.mesh].name},
                          {"box_t", e.box_t},
                          {"model_origin", json_vec(e.model_origin)},
                          {"model_direction", json_vec(e.model_direction)},
                          {"model_direction_length", e.model_direction_length},
                          {"hit", e.hit.has_value()},
                          {"nearest", e.nearest}};
    if (e.hit) {
        const scene::HitSteps& st = *e.steps;
        out["triangle"] = e.hit->triangle;
        out["barycentric"] = json_vec(e.hit->barycentric);
        out["t"] = e.hit->t;
        out["model_point"] = json_vec(e.model_point);
        out["model_distance"] = e.model_distance;
        out["world_distance"] = e.hit->distance;
        out["position"] = json_vec(e.hit->position);
        out["corners_model"] = json_corners(st.corners_model);
        out["corners_world"] = json_corners(st.corners_world);
        out["vertex_normals_world"] = json_corners(st.vertex_normals_world);
        out["blended_normal"] = json_vec(st.blended_normal);
        out["shading_normal"] = json_vec(e.hit->shading_normal);
        out["normal"] = json_vec(e.hit->geometric_normal);
    }
    return out;
}

// --trace as text: the hit as a worked example, in the lecture's order.
void print_trace(const scene::Scene& s, const scene::Ray& ray,
                 const std::vector<scene::InstanceTrace>& traced) {
    const scene::InstanceTrace* hit = nullptr;
    for (const scene::InstanceTrace& e : traced)
        if (e.nearest) hit = &e;
    std::cout << "trace: the ray enters the world boxes of " << traced.size() << " instance"
              << (traced.size() == 1 ? "" : "s") << (traced.empty() ? "" : ", in this order:")
              << '\n';
    for (const scene::InstanceTrace& e : traced)
        std::cout << "   " << e.path_names << ": box entered at t = " << num_text(e.box_t)
                  << (e.hit ? ", its mesh hit at t = " + num_text(e.hit->t) : ", its mesh missed")
                  << (e.nearest ? " (the nearest hit)" : "") << '\n';
    if (!hit) return;
    const scene::HitSteps& st = *hit->steps;
    const scene::Hit& h = *hit->hit;
    const glm::vec3& b = h.barycentric;
    std::cout << "1. world -> model, by M^-1 of " << hit->path_names << ":\n"
              << "   model origin M^-1 o = " << vec(hit->model_origin) << '\n'
              << "   model direction M_L^-1 d = " << vec(hit->model_direction)
              << " (not renormalised)\n"
              << "   |M_L^-1 d| = " << num_text(hit->model_direction_length, true)
              << ", |d| = " << num_text(glm::length(ray.direction), true) << '\n'
              << "2. intersect in model space: triangle " << h.triangle << " of mesh '"
              << s.meshes[hit->mesh].name << "'\n"
              << "   corners (model): p1 = " << vec(st.corners_model[0])
              << "; p2 = " << vec(st.corners_model[1]) << "; p3 = " << vec(st.corners_model[2])
              << '\n'
              << "   t = " << num_text(h.t, true) << " (the same t in model and world space)\n"
              << "   barycentric (alpha, beta, gamma) = " << vec(b) << ", all >= 0: inside\n"
              << "   model point M^-1 o + t M_L^-1 d = " << vec(hit->model_point) << '\n'
              << "   model distance t |M_L^-1 d| = " << num_text(hit->model_distance, true) << '\n'
              << "3. model -> world, by M:\n"
              << "   corners (world, M p): p1 = " << vec(st.corners_world[0])
              << "; p2 = " << vec(st.corners_world[1]) << "; p3 = " << vec(st.corners_world[2])
              << '\n'
              << "   world point o + t d = " << vec(h.position) << '\n'
              << "   world distance t |d| = " << num_text(h.distance, true) << '\n'
              << "4. normals to world, by M_L^-T:\n"
              << "   vertex normals (world, renormalised): n1 = " << vec(st.vertex_normals_world[0])
              << "; n2 = " << vec(st.vertex_normals_world[1])
              << "; n3 = " << vec(st.vertex_normals_world[2]) << '\n'
              << "   blended alpha n1 + beta n2 + gamma n3 = " << vec(st.blended_normal) << '\n'
              << "   shading normal (the blend made unit: blend / |blend|) = "
              << vec(h.shading_normal) << '\n'
              << "   geometric normal (unit, M_L^-T ((p2 - p1) x (p3 - p1))) = "
              << vec(h.geometric_normal) << '\n';
}

// The nearest hit (and with --trace the traced instances) as one JSON object.
void print_hit_json(const scene::Scene& s, const scene::Ray& ray,
                    const std::optional<scene::Hit>& hit, const std::string& distance_from,
                    bool trace, const std::vector<scene::InstanceTrace>& traced) {
    nlohmann::json out;
    out["hit"] = hit.has_value();
    out["ray"] = {{"origin", json_vec(ray.origin)}, {"direction", json_vec(ray.direction)}};
    out["distance_from"] = distance_from;
    if (hit) {
        out["node"] = hit->path_names;
        out["mesh"] = s.meshes[hit->mesh].name;
        out["mesh_index"] = hit->mesh;
        out["object"] = hit->object;
        out["triangle"] = hit->triangle;
        out["barycentric"] = json_vec(hit->barycentric);
        out["t"] = hit->t;
        out["distance"] = hit->distance;
        out["position"] = json_vec(hit->position);
        out["normal"] = json_vec(hit->geometric_normal);
        out["shading_normal"] = json_vec(hit->shading_normal);
        if (hit->uv) out["uv"] = {unsigned_zero(hit->uv->x), unsigned_zero(hit->uv->y)};
        if (!s.materials.empty() && hit->material < s.materials.size())
            out["material"] = s.materials[hit->material].name;
    }
    if (trace) {
        nlohmann::json instances = nlohmann::json::array();
        for (const scene::InstanceTrace& e : traced) {
            nlohmann::json entry = json_trace(s, e);
            if (e.nearest)
                for (const char* key :
                     {"model_origin", "model_direction", "model_direction_length", "model_point",
                      "model_distance", "world_distance", "corners_model", "corners_world",
                      "vertex_normals_world", "blended_normal"})
                    out[key] = entry[key];
            instances.push_back(std::move(entry));
        }
        out["instances"] = std::move(instances);
    }
    std::cout << json_text(std::move(out)) << '\n';
}

// The nearest hit as text, then with --trace the worked example.
void print_hit_text(const scene::Scene& s, const scene::Ray& ray,
                    const std::optional<scene::Hit>& hit, const std::string& distance_from,
                    bool pixel, bool trace, const std::vector<scene::InstanceTrace>& traced) {
    std::cout << "ray: from " << vec(ray.origin) << " along " << vec(ray.direction) << '\n';
    if (pixel)
        std::cout << (distance_from == "eye"
                          ? "camera: perspective: the ray starts at the eye with a unit "
                            "direction, so t is the distance from the eye\n"
                          : "camera: orthographic: the ray starts on the near plane and its "
                            "direction reaches the far plane, so t is 0 at the near plane and 1 "
                            "at the far plane, and distance is measured from the near plane "
                            "(view depth = near + distance)\n");
    if (!hit) {
        std::cout << "hit: nothing\n";
        if (trace) print_trace(s, ray, traced);
        return;
    }
    std::cout << "hit: " << hit->path_names << '\n'
              << "mesh: '" << s.meshes[hit->mesh].name << "' (mesh " << hit->mesh << "), triangle "
              << hit->triangle << ", object " << hit->object << '\n'
              << "barycentric: " << vec(hit->barycentric) << '\n'
              << "t: " << num_text(hit->t) << ", distance: " << num_text(hit->distance)
              << (distance_from == "ray origin" ? "" : " (from the " + distance_from + ")") << '\n'
              << "position: " << vec(hit->position) << '\n'
              << "geometric normal: " << vec(hit->geometric_normal) << '\n'
              << "shading normal: " << vec(hit->shading_normal) << '\n';
    if (hit->uv)
        std::cout << "uv: " << num_text(hit->uv->x, true) << ", " << num_text(hit->uv->y, true)
                  << '\n';
    if (!s.materials.empty() && hit->material < s.materials.size())
        std::cout << "material: '" << s.materials[hit->material].name << "'\n";
    if (trace) print_trace(s, ray, traced);
}

}  // namespace

int pick_command(const std::vector<std::string>& argv) {
    SceneFlags flags;
    std::optional<glm::vec2> pixel;
    std::optional<scene::Ray> ray;
    std::optional<TriangleRef> triangle;
    bool json = false, trace = false;
    Args args(argv);
    while (!args.done()) {
        const std::string flag = args.next();
        if (parse_scene_flag(flag, args, flags)) continue;
        if (flag == "-h" || flag == "--help") {
            std::string help = kPickHelp;
            help.replace(help.find("%SCENE_FLAGS%"), 13, kSceneFlagsHelp);
            std::cout << help;
            return 0;
        } else if (flag == "--pixel") {
            const std::vector<float> v = parse_floats(flag, args.value(flag), 2);
            pixel = glm::vec2(v[0], v[1]);
        } else if (flag == "--ray") {
            const std::vector<float> v = parse_floats(flag, args.value(flag), 6);
            scene::Ray r;
            r.origin = {v[0], v[1], v[2]};
            r.direction = {v[3], v[4], v[5]};
            if (r.direction == glm::vec3(0.0f))
                throw UsageError("--ray: the direction must not be 0,0,0");
            ray = r;
        } else if (flag == "--trace") {
            args.no_value(flag);
            trace = true;
        } else if (flag == "--triangle") {
            triangle = parse_triangle_ref(args.value(flag));
        } else if (flag == "--json") {
            args.no_value(flag);
            json = true;
        } else if (!flag.empty() && flag[0] == '-') {
            throw UsageError("pick: unknown option '" + flag + "' (see baryon pick --help)");
        } else {
            set_scene_path(flag, flags);
        }
    }
    check_scene_flags(flags);
    if (pixel.has_value() == ray.has_value())
        throw UsageError("pick: give exactly one of --pixel X,Y and --ray OX,OY,OZ,DX,DY,DZ");
    if (trace && triangle)
        throw UsageError(
            "pick: --trace follows the nearest hit and --triangle one given "
            "triangle: give one of them");

    const PreparedScene p = prepare(flags, raster::RenderOptions{}, 0);  // one ray, no image
    for (const std::string& w : p.warnings) std::cerr << "baryon: warning: " << w << '\n';
    // What t and distance measure: see PixelRays.
    std::string distance_from = "ray origin";
    if (pixel) {
        const raster::RenderOptions& o = p.options;
        if (!(pixel->x >= 0.0f && pixel->y >= 0.0f && pixel->x < float(o.width) &&
              pixel->y < float(o.height)))
            throw UsageError("--pixel " + std::to_string(int(pixel->x)) + "," +
                             std::to_string(int(pixel->y)) + " is outside the " +
                             std::to_string(o.width) + "x" + std::to_string(o.height) + " image");
        ray = scene::pixel_ray(p.camera, o.width, o.height, std::floor(pixel->x) + 0.5f,
                               std::floor(pixel->y) + 0.5f);
        distance_from =
            p.camera.projection == raster::Projection::orthographic ? "near plane" : "eye";
    }
    if (triangle) return print_triangle_test(p, *ray, *triangle, json);
    const scene::RaycastScene rays(p.scene, p.normal_transform);
    const std::optional<scene::Hit> hit = rays.raycast(*ray);
    const std::vector<scene::InstanceTrace> traced =
        trace ? rays.trace(*ray) : std::vector<scene::InstanceTrace>{};
    const scene::Scene& s = p.scene;

    if (json)
        print_hit_json(s, *ray, hit, distance_from, trace, traced);
    else
        print_hit_text(s, *ray, hit, distance_from, pixel.has_value(), trace, traced);
    return 0;
}

}  // namespace baryon::cli
