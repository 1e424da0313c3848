// Skinning and morph targets with glTF 2.0's semantics ("Skins", "Morph Targets"): after a scene
// is posed, the meshes of skinned or morphed nodes are replaced by deformed copies, so that
// flatten(), the ray caster and everything after them see the posed surface and need to know
// nothing about joints or targets.
#pragma once

#include <cstdint>
#include <glm/mat4x4.hpp>
#include <span>
#include <string>
#include <vector>

#include "scenegraph/mesh.h"
#include "scenegraph/scene.h"

namespace baryon::scene {

// For every node reachable from the roots whose meshes have morph targets (weighted by
// node.weights, else each mesh's default weights) or that has a skin (and meshes with joint
// sets): each such mesh instance is replaced by a deformed copy (a new mesh, without targets or
// joint sets, so a second call changes nothing). Morphing comes first, then linear-blend
// skinning by world_from_joint * inverse_bind for the joints' world matrices in the posed graph.
// The copies hold no more vertices than flatten() will, and are refused beforehand when they
// would not fit in `memory_limit` (0: the default limit, core/memory.h). Throws baryon::Error
// ("scene: ...") for a skin that does not exist or does not fit the mesh, an unreachable joint,
// a node cycle, a skinned node reached by several paths or with a singular world matrix, morph
// weights that do not match the targets, or a deformed vertex that is not finite.
void apply_skins_and_morphs(Scene& scene, std::uint64_t memory_limit = 0);

// Whether apply_skins_and_morphs() would change anything: a node instances a mesh with morph
// targets, or has a skin and instances a mesh with joint sets.
bool has_skins_or_morphs(const Scene& scene);

// The parts, for tests and for callers with their own matrices.

// The mesh with p + sum_i w_i dp_i and n + sum_i w_i dn_i (normals renormalised); weights past
// the last target are ignored, missing ones count as 0. Keeps the targets. Throws as
// check_mesh() does (naming `where`) for a mesh that is not valid.
Mesh morphed(const Mesh& mesh, std::span<const float> weights,
             const std::string& where = "morphed()");

// The mesh skinned: each vertex by sum_k w_k * joint_matrices[j_k] (weights normalised to sum
// 1; a vertex whose weights sum to 0 is kept as it is), its normal by that matrix's inverse
// transpose (sign(det) * cofactor, renormalised). joint_matrices[j] is the whole matrix a
// vertex bound to joint j only is moved by. Keeps the joint sets. Throws baryon::Error naming
// `where` for a mesh check_mesh() refuses or a joint index past joint_matrices.
Mesh skinned(const Mesh& mesh, std::span<const glm::mat4> joint_matrices,
             const std::string& where = "skinned()");

}  // namespace baryon::scene
