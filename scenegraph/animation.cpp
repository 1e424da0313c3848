#include "scenegraph/animation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "core/error.h"

namespace baryon::scene {

namespace {

std::string quoted_name(const Animation& a) {
    return a.name.empty() ? "(unnamed)" : "'" + a.name + "'";
}

// "the scene's animations: 0 'walk', 1 (unnamed)", the first ten.
std::string choices(const Scene& scene) {
    if (scene.animations.empty()) return "the scene has no animations";
    std::string out = "the scene's animations: ";
    constexpr std::size_t kShown = 10;
    for (std::size_t i = 0; i < scene.animations.size() && i < kShown; ++i)
        out += (i ? ", " : "") + std::to_string(i) + " " + quoted_name(scene.animations[i]);
    if (scene.animations.size() > kShown)
        out += " and " + std::to_string(scene.animations.size() - kShown) + " more";
    return out;
}

std::size_t fixed_components(AnimationPath path) {
    switch (path) {
        case AnimationPath::translation:
        case AnimationPath::scale:
            return 3;
        case AnimationPath::rotation:
            return 4;
        case AnimationPath::weights:
            break;
    }
    return 0;
}

// A quaternion (x, y, z, w) scaled to length 1; the identity when it has no direction (a cubic
// spline may pass through 0 for keys that turn around). One already of unit length to float
// precision is left as it is, so that at a key's time a node gets the key's bits: a pose that
// an animation holds is exactly the pose the file wrote.
void normalize_quaternion(double* q) {
    const double length = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    if (!(length > 0.0) || !std::isfinite(length)) {
        q[0] = q[1] = q[2] = 0.0;
        q[3] = 1.0;
        return;
    }
    if (std::abs(length - 1.0) <= 1e-6) return;
    for (int i = 0; i < 4; ++i) q[i] /= length;
}

// glTF 2.0 Appendix C's slerp: along the shorter of the two arcs (b or -b, whichever is nearer
// to a), falling back to a normalised lerp where the arc is too short for sin() to divide by.
void slerp(const float* a_in, const float* b_in, double u, double* out) {
    double a[4], b[4];
    std::copy(a_in, a_in + 4, a);
    std::copy(b_in, b_in + 4, b);
    normalize_quaternion(a);
    normalize_quaternion(b);
    double d = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
    const double sign = d < 0.0 ? -1.0 : 1.0;
    d = std::min(std::abs(d), 1.0);
    double a_scale = 1.0 - u, b_scale = u;
    if (d < 1.0 - 1e-9) {
        const double theta = std::acos(d);
        a_scale = std::sin((1.0 - u) * theta) / std::sin(theta);
        b_scale = std::sin(u * theta) / std::sin(theta);
    }
    for (int i = 0; i < 4; ++i) out[i] = a_scale * a[i] + sign * b_scale * b[i];
    normalize_quaternion(out);
}

// glTF 2.0 Appendix C's cubic Hermite spline between key k (value v0, out-tangent b0) and key
// k + 1 (in-tangent a1, value v1); the tangents are per second, so they scale by the interval.
double hermite(double v0, double b0, double a1, double v1, double interval, double u) {
    const double u2 = u * u, u3 = u2 * u;
    return (2 * u3 - 3 * u2 + 1) * v0 + interval * (u3 - 2 * u2 + u) * b0 +
           (-2 * u3 + 3 * u2) * v1 + interval * (u3 - u2) * a1;
}

void check_times(const std::vector<float>& times) {
    for (std::size_t k = 0; k < times.size(); ++k) {
        if (!std::isfinite(times[k]))
            throw Error("key " + std::to_string(k) + ": the time is not finite");
        if (k > 0 && !(times[k] > times[k - 1]))
            throw Error("key " + std::to_string(k) + ": the times are not strictly increasing");
    }
}

// The node's local transform as translation, rotation and scale, decomposing a matrix.
void ensure_trs(LocalTransform& local) {
    if (!local.matrix) return;
    LocalTransform trs;
    if (!decompose_trs(*local.matrix, trs.translation, trs.rotation, trs.scale))
        throw Error(
            "the node's transform is a matrix that is not translation * rotation * scale (it "
            "shears, or collapses an axis), so an animation cannot set one of them");
    local = trs;
}

// The value as floats. A spline between finite keys can still leave a float's range (huge
// tangents times a long interval), and converting such a double to float is undefined.
std::vector<float> to_floats(const std::vector<double>& v) {
    std::vector<float> out(v.size());
    for (std::size_t i = 0; i < v.size(); ++i) {
        if (!(std::abs(v[i]) <= double(std::numeric_limits<float>::max())))
            throw Error("the value there (" + std::to_string(v[i]) +
                        ") is beyond a 32-bit float's range");
        out[i] = static_cast<float>(v[i]);
    }
    return out;
}

void write(Node& node, AnimationPath path, const std::vector<double>& value) {
    const std::vector<float> v = to_floats(value);
    if (path == AnimationPath::weights) {
        node.weights = v;
        return;
    }
    ensure_trs(node.local);
    const glm::vec3 xyz(v[0], v[1], v[2]);
    if (path == AnimationPath::translation) {
        node.local.translation = xyz;
    } else if (path == AnimationPath::scale) {
        node.local.scale = xyz;
    } else {
        glm::quat q;
        q.x = xyz.x;
        q.y = xyz.y;
        q.z = xyz.z;
        q.w = v[3];
        // The axis and angle the file wrote stay only while they are still the rotation.
        if (q != node.local.rotation) node.local.authored_axis_angle.reset();
        node.local.rotation = q;
    }
}

// sample() for a sampler whose times check_times() has passed.
std::vector<double> evaluate(const AnimationSampler& sampler, AnimationPath path, double seconds) {
    const std::size_t n = key_components(sampler, path);
    if (n == 0)
        throw Error(std::to_string(sampler.values.size()) + " values do not fit " +
                    std::to_string(sampler.times.size()) + " keys" +
                    (fixed_components(path)
                         ? " of " + std::to_string(fixed_components(path)) + " components"
                         : ""));
    const bool cubic = sampler.interpolation == Interpolation::cubic_spline;
    const std::size_t stride = cubic ? 3 * n : n;
    // Key k's value (after its in-tangent, in a cubic spline), in-tangent and out-tangent.
    const auto value = [&](std::size_t k) { return &sampler.values[k * stride + (cubic ? n : 0)]; };
    const auto in_tangent = [&](std::size_t k) { return &sampler.values[k * stride]; };
    const auto out_tangent = [&](std::size_t k) { return &sampler.values[k * stride + 2 * n]; };
    const std::vector<float>& t = sampler.times;
    std::vector<double> out(n);
    const bool rotation = path == AnimationPath::rotation;

    const auto hold = [&](std::size_t k) {
        std::copy(value(k), value(k) + n, out.begin());
        if (rotation) normalize_quaternion(out.data());
        return out;
    };
    if (seconds <= t.front()) return hold(0);
    if (seconds >= t.back()) return hold(t.size() - 1);
    // t[k] <= seconds < t[k + 1]; the times are strictly increasing, so k + 1 exists.
    const std::size_t k =
        static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), seconds) - t.begin()) - 1;
    const double interval = static_cast<double>(t[k + 1]) - t[k];
    const double u = (seconds - t[k]) / interval;
    switch (sampler.interpolation) {
        case Interpolation::step:
            return hold(k);
        case Interpolation::linear:
            if (rotation) {
                slerp(value(k), value(k + 1), u, out.data());
                return out;
            }
            for (std::size_t i = 0; i < n; ++i)
                out[i] = (1.0 - u) * value(k)[i] + u * static_cast<double>(value(k + 1)[i]);
            return out;
        case Interpolation::cubic_spline:
            for (std::size_t i = 0; i < n; ++i)
                out[i] = hermite(value(k)[i], out_tangent(k)[i], in_tangent(k + 1)[i],
                                 value(k + 1)[i], interval, u);
            if (rotation) normalize_quaternion(out.data());
            return out;
    }
    return out;
}

}  // namespace

std::vector<std::size_t> select_animations(const Scene& scene,
                                           const AnimationSelection& selection) {
    std::vector<std::size_t> out;
    if (!selection.index && !selection.name) {
        out.resize(scene.animations.size());
        std::iota(out.begin(), out.end(), std::size_t{0});
        return out;
    }
    if (selection.index) {
        const std::size_t i = *selection.index;
        if (i >= scene.animations.size())
            throw PoseError("animation " + std::to_string(i) + ": no such animation; " +
                            choices(scene));
        if (selection.name && scene.animations[i].name != *selection.name)
            throw PoseError("animation " + std::to_string(i) + " is " +
                            quoted_name(scene.animations[i]) + ", not '" + *selection.name + "'; " +
                            choices(scene));
        return {i};
    }
    for (std::size_t i = 0; i < scene.animations.size(); ++i)
        if (scene.animations[i].name == *selection.name) out.push_back(i);
    if (out.empty())
        throw PoseError("animation '" + *selection.name + "': no such animation; " +
                        choices(scene));
    return out;
}

double animation_duration(const Scene& scene, const AnimationSelection& selection) {
    double last = 0.0;
    for (const std::size_t i : select_animations(scene, selection))
        for (const AnimationSampler& s : scene.animations[i].samplers)
            if (!s.times.empty() && std::isfinite(s.times.back()))
                last = std::max(last, static_cast<double>(s.times.back()));
    return last;
}

std::size_t key_components(const AnimationSampler& sampler, AnimationPath path) {
    const std::size_t keys = sampler.times.size();
    const std::size_t per_value = sampler.interpolation == Interpolation::cubic_spline ? 3 : 1;
    if (keys == 0 || sampler.values.size() % (keys * per_value) != 0) return 0;
    const std::size_t n = sampler.values.size() / (keys * per_value);
    const std::size_t fixed = fixed_components(path);
    if (fixed != 0 && n != fixed) return 0;
    return n;
}

std::vector<double> sample(const AnimationSampler& sampler, AnimationPath path, double seconds) {
    if (!std::isfinite(seconds)) throw Error("the time is not finite");
    check_times(sampler.times);
    return evaluate(sampler, path, seconds);
}

void animate(Scene& scene, const AnimationSelection& selection, double seconds) {
    if (!std::isfinite(seconds))
        throw PoseError("the animation time must be a finite number of seconds");
    for (const std::size_t a : select_animations(scene, selection)) {
        const Animation& animation = scene.animations[a];
        const auto fail = [&](const std::string& part, std::size_t i, const std::string& what) {
            throw Error("animation " + std::to_string(a) + " " + quoted_name(animation) + " " +
                        part + " " + std::to_string(i) + ": " + what);
        };
        // Each sampler's times once, however many channels share it: the work stays linear in
        // the file.
        for (std::size_t s = 0; s < animation.samplers.size(); ++s) {
            try {
                check_times(animation.samplers[s].times);
            } catch (const Error& e) {
                fail("sampler", s, e.what());
            }
        }
        for (std::size_t c = 0; c < animation.channels.size(); ++c) {
            const AnimationChannel& channel = animation.channels[c];
            if (channel.node >= scene.nodes.size())
                fail("channel", c, "node " + std::to_string(channel.node) + " does not exist");
            if (channel.sampler >= animation.samplers.size())
                fail("channel", c,
                     "sampler " + std::to_string(channel.sampler) + " does not exist");
            try {
                write(scene.nodes[channel.node], channel.path,
                      evaluate(animation.samplers[channel.sampler], channel.path, seconds));
            } catch (const Error& e) {
                fail("channel", c, e.what());
            }
        }
    }
}

}  // namespace baryon::scene
