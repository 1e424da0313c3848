// baryon pick: what is under a pixel, or along a ray — node path, mesh, triangle, barycentric
// coordinates, t and distance, position and both normals, all in world space.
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

namespace baryon::cli {

namespace {

const char* const kPickHelp =
    R"help(usage: baryon pick [SCENE] --pixel X,Y [camera flags] [--size WxH] [--json]
       baryon pick [SCENE] --ray OX,OY,OZ,DX,DY,DZ [--json]

Casts one ray into SCENE (or the built-in scene) through the scene graph and reports the
nearest hit: the node path (names from the root), the mesh and triangle, the barycentric
coordinates (alpha, beta, gamma) of the hit in that triangle, the ray parameter t and the
distance in world units, the world position, the geometric normal and the interpolated
shading normal (both unit, world space; the shading normal moved as --normal-transform says,
the geometric normal always the triangle's own), or that nothing was hit.

  --pixel X,Y             the ray through the centre of pixel (X, Y) of the image `render` would
                          make with the same flags (row 0 at the top); t is then the distance
                          from the eye, and hits nearer than the near plane or beyond the far
                          plane do not count, as in the image
  --ray OX,OY,OZ,DX,DY,DZ a world-space ray from (OX, OY, OZ) along (DX, DY, DZ); the direction
                          is not normalised, so t and distance differ unless |D| = 1
  --json                  print one JSON object: hit, node, mesh, triangle, barycentric, t,
                          distance, position, normal, shading_normal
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

}  // namespace

int pick_command(const std::vector<std::string>& argv) {
    SceneFlags flags;
    std::optional<glm::vec2> pixel;
    std::optional<scene::Ray> ray;
    bool json = false;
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

    const PreparedScene p = prepare(flags, raster::RenderOptions{}, 0);  // one ray, no image
    for (const std::string& w : p.warnings) std::cerr << "baryon: warning: " << w << '\n';
    if (pixel) {
        const raster::RenderOptions& o = p.options;
        if (!(pixel->x >= 0.0f && pixel->y >= 0.0f && pixel->x < float(o.width) &&
              pixel->y < float(o.height)))
            throw UsageError("--pixel " + std::to_string(int(pixel->x)) + "," +
                             std::to_string(int(pixel->y)) + " is outside the " +
                             std::to_string(o.width) + "x" + std::to_string(o.height) + " image");
        ray = scene::pixel_ray(p.camera, o.width, o.height, std::floor(pixel->x) + 0.5f,
                               std::floor(pixel->y) + 0.5f);
    }
    const scene::RaycastScene rays(p.scene, p.normal_transform);
    const std::optional<scene::Hit> hit = rays.raycast(*ray);
    const scene::Scene& s = p.scene;

    if (json) {
        nlohmann::json out;
        out["hit"] = hit.has_value();
        out["ray"] = {{"origin", json_vec(ray->origin)}, {"direction", json_vec(ray->direction)}};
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
            if (!s.materials.empty() && hit->material < s.materials.size())
                out["material"] = s.materials[hit->material].name;
        }
        std::cout << out.dump(2) << '\n';
        return 0;
    }
    std::cout << "ray: from " << vec(ray->origin) << " along " << vec(ray->direction) << '\n';
    if (!hit) {
        std::cout << "hit: nothing\n";
        return 0;
    }
    std::cout << "hit: " << hit->path_names << '\n'
              << "mesh: '" << s.meshes[hit->mesh].name << "' (mesh " << hit->mesh << "), triangle "
              << hit->triangle << ", object " << hit->object << '\n'
              << "barycentric: " << vec(hit->barycentric) << '\n'
              << "t: " << hit->t << ", distance: " << hit->distance << '\n'
              << "position: " << vec(hit->position) << '\n'
              << "geometric normal: " << vec(hit->geometric_normal) << '\n'
              << "shading normal: " << vec(hit->shading_normal) << '\n';
    return 0;
}

}  // namespace baryon::cli
