// A flattened scene written back as a Wavefront OBJ and its MTL (what `baryon flatten` writes):
// every instance's world-space triangles as they are in the soup, in the soup's order, one
// `o` group per node path, positions, `v x y z r g b` vertex colours when the soup has any,
// rendering normals as `vn` (moved by whichever NormalTransform the flatten used), the soup's
// texture coordinates as `vt` (flipped back to OBJ's v up: 1 - v) when it has any, faces as
// `f v/vt/vn`, and the materials, with `map_Kd` for a base colour texture read from a file. Numbers
// are printed shortest-round-trip, so they read back to the same floats.
//
// Made to be read back by scenegraph/io/obj.cpp into the same picture: that reader keeps one
// vertex per (position, normal, vt) of a face corner and draws the faces of one material name
// together, in the order the names are first used. So every soup vertex is written once with
// its own normal, and a material that is used again after another one is written under a new
// name ("steel.2", the same values): the triangles then come back in the soup's order, which
// decides the winner wherever two of them have the same depth.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <string_view>

#include "scenegraph/flatten.h"
#include "scenegraph/scene.h"

namespace baryon::scene {

struct ObjWriteOptions {
    std::string mtl_file_name = "world.mtl";  // as `mtllib` names it: beside the OBJ
    std::string comment;                      // lines written first, each as "# ..."
};

struct ObjWriteSummary {
    std::size_t instances = 0;  // `o` groups written (instances without triangles are left out)
    std::size_t triangles = 0;
    std::size_t vertices = 0;
    std::size_t materials = 0;  // `newmtl` entries, repeated names included
};

// Receives the text in pieces of about a megabyte, so that a large scene is never held whole.
using TextSink = std::function<void(std::string_view)>;

// `flat` must be flatten(scene, ...) (its instances name scene's nodes). An empty material list
// is written as one "default" material with raster::Material's values, which is what the
// renderer draws such a soup with.
ObjWriteSummary write_obj(const Scene& scene, const Flattened& flat, const ObjWriteOptions& options,
                          const TextSink& obj, const TextSink& mtl);

// `x` as the shortest text that reads back to the same float ("0.1", "1e-07"); 0 for -0.
std::string float_text(float x);

}  // namespace baryon::scene
