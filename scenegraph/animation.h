// Keyframed animation played onto a scene: each selected channel's sampler is evaluated at a time
// and written into its node's local transform or morph weights, with glTF 2.0's semantics
// ("Animations" and Appendix C: LINEAR with shortest-path slerp for rotations, STEP, CUBICSPLINE
// Hermite splines; before the first key the first value holds, after the last the last).
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "scenegraph/pose.h"
#include "scenegraph/scene.h"

namespace baryon::scene {

// Which of a scene's animations to play: by index, by name, or (neither) all of them. Given both,
// the animation at the index must also carry the name.
struct AnimationSelection {
    std::optional<std::size_t> index;
    std::optional<std::string> name;
};

// The indices of the animations the selection names, in order (a name several animations carry
// selects them all). Throws PoseError (a usage error) naming the scene's animations when an
// index or name matches none; selecting nothing in a scene without animations is no error.
std::vector<std::size_t> select_animations(const Scene& scene, const AnimationSelection& selection);

// The last key time of the selected animations' samplers (seconds), 0 if there is none.
double animation_duration(const Scene& scene, const AnimationSelection& selection);

// The number of components one key of `path` holds: 3, 4 (rotation, x y z w), or for weights
// the sampler's values per key; 0 when the sampler's sizes do not fit together (no keys, or
// values not a whole number of keys).
std::size_t key_components(const AnimationSampler& sampler, AnimationPath path);

// The sampler's value at `seconds` (key_components() floats), evaluated in double. A rotation is
// slerped on the shortest path (LINEAR) and normalised. Throws baryon::Error when the sampler's
// sizes do not fit together.
std::vector<double> sample(const AnimationSampler& sampler, AnimationPath path, double seconds);

// Writes each selected channel's value at `seconds` into its node: translation, rotation or
// scale of the local transform (a node given by a matrix is first decomposed into T * R * S as
// apply_pose() does; baryon::Error when it is not one), or Node::weights. Channels apply in
// order, so a later one on the same property wins. Throws PoseError for a bad selection or a
// non-finite time, baryon::Error naming the animation and channel for data that does not fit
// the scene (a node or sampler index out of range, a sampler whose sizes do not fit).
void animate(Scene& scene, const AnimationSelection& selection, double seconds);

}  // namespace baryon::scene
