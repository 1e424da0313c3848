// Scenes made by name, for benchmarks and quick looks: "builtin:default" (the robot arm),
// "builtin:sphere:N" (a UV sphere of about N triangles, filling the middle of the view) and
// "builtin:grid:N" (a flat grid of about N tiny triangles, filling the whole view).
#pragma once

#include <string>

#include "scenegraph/scene.h"

namespace baryon::scene {

bool is_builtin_scene(const std::string& name);

// Throws baryon::Error for an unknown name or a count outside 2 .. 16 777 216.
Scene make_builtin_scene(const std::string& name);

}  // namespace baryon::scene
