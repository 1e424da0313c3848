#include "scenegraph/builtin_scenes.h"

#include <charconv>
#include <cmath>

#include "core/error.h"
#include "scenegraph/default_scene.h"
#include "scenegraph/primitives.h"

namespace baryon::scene {

namespace {

constexpr const char* kPrefix = "builtin:";
// As many as the primitives allow (primitives.cpp): 100 M-triangle grids are benchmarks.
constexpr long long kMaxTriangles = 1 << 28;

long long parse_count(const std::string& name, const std::string& text) {
    long long n = 0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), n);
    if (ec != std::errc() || end != text.data() + text.size() || n < 2 || n > kMaxTriangles)
        throw Error(name + ": the triangle count must be a whole number from 2 to " +
                    std::to_string(kMaxTriangles));
    return n;
}

raster::Material plastic(glm::vec3 color) {
    raster::Material m;
    m.name = "plastic";
    m.base_color = color;
    m.specular = 0.5f;
    m.shininess = 40.0f;
    return m;
}

// A UV sphere has 2 * segments * (rings - 1) triangles; segments = 2 * rings keeps its quads
// square at the equator.
Scene sphere(long long triangles) {
    const int rings = std::max(2, int(std::lround(std::sqrt(double(triangles) / 4.0))));
    Scene s;
    Mesh mesh = make_uv_sphere(1.0f, 2 * rings, rings);
    mesh.material = s.add_material(plastic({0.8f, 0.35f, 0.25f}));
    s.add_instance(s.add_node("sphere"), s.add_mesh(std::move(mesh)));
    raster::Camera camera;
    camera.eye = {0.0f, 0.0f, 4.2f};
    camera.near = 2.0f;
    camera.far = 6.5f;
    s.camera = camera;
    return s;
}

// A square grid seen straight on, larger than the view so that its tiny triangles cover every
// pixel of a 16:9 image.
Scene grid(long long triangles) {
    const int cells = std::max(1, int(std::lround(std::sqrt(double(triangles) / 2.0))));
    Scene s;
    Mesh mesh = make_plane(2.0f, cells);
    mesh.material = s.add_material(plastic({0.3f, 0.55f, 0.8f}));
    s.add_instance(
        s.add_node("grid", LocalTransform::from_trs(
                               {}, glm::angleAxis(glm::radians(90.0f), glm::vec3(1, 0, 0)))),
        s.add_mesh(std::move(mesh)));
    raster::Camera camera;
    camera.eye = {0.0f, 0.0f, 1.3f};
    camera.fov_y_degrees = 45.0f;
    camera.near = 0.5f;
    camera.far = 2.0f;
    s.camera = camera;
    return s;
}

}  // namespace

bool is_builtin_scene(const std::string& name) {
    return name.rfind(kPrefix, 0) == 0;
}

Scene make_builtin_scene(const std::string& name) {
    const std::string rest = name.substr(std::string(kPrefix).size());
    if (rest == "default") return make_default_scene();
    if (rest.rfind("sphere:", 0) == 0) return sphere(parse_count(name, rest.substr(7)));
    if (rest.rfind("grid:", 0) == 0) return grid(parse_count(name, rest.substr(5)));
    throw Error(name +
                ": unknown built-in scene (builtin:default, builtin:sphere:N, builtin:grid:N)");
}

}  // namespace baryon::scene
