// Keyframed animation (scene::animate, sample, select_animations, animation_duration) against
// poses computed by hand from glTF 2.0's interpolation formulas (Appendix C): slerp on the
// shortest arc, Hermite splines whose tangents scale with the key interval, STEP's hold, the
// clamping before the first and after the last key; and --animation / --time on the command
// line, where render, info and pick all see the posed scene.
#include <doctest/doctest.h>

#include <cmath>
#include <functional>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <string>
#include <vector>

#include "cli_support.h"
#include "core/error.h"
#include "scenegraph/animation.h"
#include "scenegraph/default_scene.h"
#include "scenegraph/io/load.h"

using namespace baryon::scene;

namespace {

constexpr double kPi = 3.14159265358979323846;

double rad(double degrees) {
    return degrees * kPi / 180.0;
}

// x, y, z, w of a rotation by `degrees` about z.
std::vector<float> about_z(double degrees) {
    return {0.0f, 0.0f, static_cast<float>(std::sin(rad(degrees) / 2)),
            static_cast<float>(std::cos(rad(degrees) / 2))};
}

AnimationSampler sampler(std::vector<float> times, std::vector<float> values,
                         Interpolation interpolation = Interpolation::linear) {
    AnimationSampler s;
    s.times = std::move(times);
    s.values = std::move(values);
    s.interpolation = interpolation;
    return s;
}

// One node "joint" (and "other"), one animation per sampler given, each with one channel.
Scene animated(const std::vector<std::pair<AnimationPath, AnimationSampler>>& channels) {
    Scene s;
    s.add_node("joint");
    s.add_node("other");
    for (std::size_t i = 0; i < channels.size(); ++i) {
        Animation a;
        a.name = "anim" + std::to_string(i);
        a.samplers.push_back(channels[i].second);
        a.channels.push_back(AnimationChannel{0, channels[i].first, 0});
        s.animations.push_back(a);
    }
    return s;
}

void check_values(const std::vector<double>& got, const std::vector<double>& want,
                  double eps = 1e-6) {
    REQUIRE(got.size() == want.size());
    for (std::size_t i = 0; i < got.size(); ++i)
        CHECK(got[i] == doctest::Approx(want[i]).epsilon(eps));
}

// Equal as rotations: q and -q are the same rotation.
void check_rotation(const std::vector<double>& got, const std::vector<float>& want) {
    REQUIRE(got.size() == 4);
    const double d = got[0] * want[0] + got[1] * want[1] + got[2] * want[2] + got[3] * want[3];
    CHECK(std::abs(d) == doctest::Approx(1.0).epsilon(1e-7));
    CHECK(std::sqrt(got[0] * got[0] + got[1] * got[1] + got[2] * got[2] + got[3] * got[3]) ==
          doctest::Approx(1.0).epsilon(1e-6));
}

std::string pose_error(Scene& s, const AnimationSelection& sel, double t = 0) {
    try {
        animate(s, sel, t);
    } catch (const PoseError& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST_CASE("LINEAR rotation is a slerp: halfway between 0 and 90 degrees about z is 45 degrees") {
    const auto s = sampler({0, 1}, [] {
        std::vector<float> v = about_z(0);
        for (float f : about_z(90)) v.push_back(f);
        return v;
    }());
    check_rotation(sample(s, AnimationPath::rotation, 0.5), about_z(45));
    // Constant angular speed (a lerp would give 0.25 of the chord, not of the arc).
    check_rotation(sample(s, AnimationPath::rotation, 0.25), about_z(22.5));
    check_rotation(sample(s, AnimationPath::rotation, 0.75), about_z(67.5));
}

TEST_CASE("LINEAR rotation takes the shortest arc: 170 to -170 degrees passes 180, not 0") {
    std::vector<float> v = about_z(170);
    for (float f : about_z(-170)) v.push_back(f);
    const auto s = sampler({0, 1}, v);
    const std::vector<double> half = sample(s, AnimationPath::rotation, 0.5);
    check_rotation(half, {0, 0, 1, 0});
    check_rotation(sample(s, AnimationPath::rotation, 0.25), about_z(175));
    // The same with the second key written as its negation (the same rotation).
    std::vector<float> negated = about_z(90);
    for (float f : about_z(90)) negated.push_back(-f);
    check_rotation(sample(sampler({0, 1}, negated), AnimationPath::rotation, 0.5), about_z(90));
}

TEST_CASE("LINEAR translation and scale interpolate each component linearly") {
    const auto s = sampler({1, 3}, {0, 10, -2, 4, 20, 2});
    check_values(sample(s, AnimationPath::translation, 1.5), {1, 12.5, -1});
    check_values(sample(s, AnimationPath::scale, 2.0), {2, 15, 0});
}

TEST_CASE("CUBICSPLINE is glTF's Hermite spline, its tangents scaled by the key interval") {
    // x: key 0 value 1, out-tangent 3 per second; key 1 in-tangent -1, value 5; keys 2 s apart.
    // Layout per key: in-tangent (3), value (3), out-tangent (3). y and z are flat at 7 and 0.
    const auto s = sampler({0, 2},
                           {/*a0*/ 99, 0, 0, /*v0*/ 1, 7, 0, /*b0*/ 3, 0, 0,
                            /*a1*/ -1, 0, 0, /*v1*/ 5, 7, 0, /*b1*/ 99, 0, 0},
                           Interpolation::cubic_spline);
    // u = 1/2: h00 = h01 = 1/2, h10 = 1/8, h11 = -1/8:
    // 0.5*1 + 2*0.125*3 + 0.5*5 + 2*(-0.125)*(-1) = 4.
    check_values(sample(s, AnimationPath::translation, 1.0), {4.0, 7, 0});
    // u = 1/4: h00 = 27/32, h10 = 9/64, h01 = 5/32, h11 = -3/64: 2.5625.
    check_values(sample(s, AnimationPath::translation, 0.5), {2.5625, 7, 0});
    // The slope leaving key 0 is the out-tangent per second (3), not per unit of u (1.5).
    const double e = 1e-4;
    const double slope = (sample(s, AnimationPath::translation, e)[0] - 1.0) / e;
    CHECK(slope == doctest::Approx(3.0).epsilon(1e-3));
    // Past the ends the values hold, never the tangents.
    check_values(sample(s, AnimationPath::translation, -1), {1, 7, 0});
    check_values(sample(s, AnimationPath::translation, 9), {5, 7, 0});
}

TEST_CASE("CUBICSPLINE rotations are normalised: flat tangents halfway give 45 degrees") {
    std::vector<float> v;
    for (const double degrees : {0.0, 90.0}) {
        v.insert(v.end(), {0, 0, 0, 0});
        for (float f : about_z(degrees)) v.push_back(f);
        v.insert(v.end(), {0, 0, 0, 0});
    }
    const auto s = sampler({0, 1}, v, Interpolation::cubic_spline);
    // h00 = h01 = 1/2: the normalised mean of the two keys, which is the 45-degree rotation.
    check_rotation(sample(s, AnimationPath::rotation, 0.5), about_z(45));
}

TEST_CASE("STEP holds a key's value from its time until the next key's time") {
    const auto s = sampler({0, 1, 2}, {10, 0, 0, 20, 0, 0, 30, 0, 0}, Interpolation::step);
    CHECK(sample(s, AnimationPath::translation, 1.0)[0] == 20);
    CHECK(sample(s, AnimationPath::translation, std::nextafter(1.0, 0.0))[0] == 10);
    CHECK(sample(s, AnimationPath::translation, std::nextafter(1.0f, 0.0f))[0] == 10);
    CHECK(sample(s, AnimationPath::translation, 1.999)[0] == 20);
    CHECK(sample(s, AnimationPath::translation, 2.0)[0] == 30);
    CHECK(sample(s, AnimationPath::translation, 0.0)[0] == 10);
}

TEST_CASE("before the first key the first value holds, after the last the last") {
    const auto s = sampler({1, 2}, {1, 2, 3, 4, 5, 6});
    check_values(sample(s, AnimationPath::translation, 0.0), {1, 2, 3});
    check_values(sample(s, AnimationPath::translation, -1e30), {1, 2, 3});
    check_values(sample(s, AnimationPath::translation, 2.0), {4, 5, 6});
    check_values(sample(s, AnimationPath::translation, 1e30), {4, 5, 6});
}

TEST_CASE("a sampler with one key gives that key's value at every time") {
    for (const auto mode : {Interpolation::linear, Interpolation::step}) {
        const auto s = sampler({3}, {1, 2, 3}, mode);
        for (const double t : {0.0, 3.0, 7.0})
            check_values(sample(s, AnimationPath::scale, t), {1, 2, 3});
    }
    const auto cubic = sampler({3}, {9, 9, 9, 1, 2, 3, 8, 8, 8}, Interpolation::cubic_spline);
    check_values(sample(cubic, AnimationPath::scale, 5.0), {1, 2, 3});
}

TEST_CASE("a weights channel writes Node::weights, as many as the sampler's values per key") {
    Scene s = animated({{AnimationPath::weights, sampler({0, 1}, {0, 1, 1, 0})}});
    animate(s, {}, 0.25);
    REQUIRE(s.nodes[0].weights.size() == 2);
    CHECK(s.nodes[0].weights[0] == doctest::Approx(0.25));
    CHECK(s.nodes[0].weights[1] == doctest::Approx(0.75));
    // Cubic weights: three values (in-tangent, value, out-tangent) per target per key.
    Scene c =
        animated({{AnimationPath::weights, sampler({0, 1}, {0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0},
                                                   Interpolation::cubic_spline)}});
    animate(c, {}, 0.5);
    REQUIRE(c.nodes[0].weights.size() == 2);
    CHECK(c.nodes[0].weights[0] == doctest::Approx(0.5));
    CHECK(c.nodes[0].weights[1] == doctest::Approx(0.0));
}

TEST_CASE("animate writes one property and keeps the others, decomposing a matrix node") {
    Scene s = animated({{AnimationPath::translation, sampler({0, 2}, {0, 0, 0, 2, 4, 6})}});
    s.nodes[0].local =
        LocalTransform::from_trs({9, 9, 9}, glm::angleAxis(1.0f, glm::vec3(0, 1, 0)), glm::vec3(2));
    s.nodes[0].local.authored_axis_angle = glm::vec4(0, 1, 0, 57.3f);
    animate(s, {}, 1.0);
    const LocalTransform& l = s.nodes[0].local;
    CHECK(l.translation == glm::vec3(1, 2, 3));
    CHECK(l.scale == glm::vec3(2));
    CHECK(std::abs(glm::dot(l.rotation, glm::angleAxis(1.0f, glm::vec3(0, 1, 0)))) ==
          doctest::Approx(1.0f));

    const glm::mat4 trs =
        glm::translate(glm::mat4(1), glm::vec3(5, 0, 0)) * glm::scale(glm::mat4(1), glm::vec3(3));
    s.nodes[0].local = LocalTransform::from_matrix(trs);
    animate(s, {}, 2.0);
    CHECK_FALSE(s.nodes[0].local.matrix);
    CHECK(s.nodes[0].local.translation == glm::vec3(2, 4, 6));
    CHECK(glm::all(glm::epsilonEqual(s.nodes[0].local.scale, glm::vec3(3), 1e-6f)));

    glm::mat4 shear(1.0f);
    shear[1][0] = 0.5f;
    s.nodes[0].local = LocalTransform::from_matrix(shear);
    CHECK_THROWS_WITH_AS(animate(s, {}, 0.0),
                         doctest::Contains("not translation * rotation * scale"), baryon::Error);
}

TEST_CASE(
    "a rotation channel writes the quaternion, and the authored axis and angle stay while they "
    "describe it") {
    std::vector<float> v = about_z(0);
    for (float f : about_z(90)) v.push_back(f);
    Scene s = animated({{AnimationPath::rotation, sampler({0, 1}, v)}});
    // At a key's time the node gets the key's bits: the authored rotation still describes it.
    const std::vector<float> start = about_z(0);
    s.nodes[0].local.rotation = glm::quat(start[3], start[0], start[1], start[2]);
    s.nodes[0].local.authored_axis_angle = glm::vec4(0, 0, 1, 0);
    animate(s, {}, 0.0);
    CHECK(s.nodes[0].local.authored_axis_angle);
    animate(s, {}, 1.0);
    CHECK_FALSE(s.nodes[0].local.authored_axis_angle);
    const glm::vec3 x = s.nodes[0].local.rotation * glm::vec3(1, 0, 0);
    CHECK(glm::all(glm::epsilonEqual(x, glm::vec3(0, 1, 0), 1e-6f)));
}

TEST_CASE("animations are selected by index or name, all by default, and a bad choice names them") {
    Scene s = animated({{AnimationPath::translation, sampler({0, 1}, {0, 0, 0, 1, 0, 0})},
                        {AnimationPath::scale, sampler({0, 4}, {1, 1, 1, 3, 3, 3})}});
    CHECK(select_animations(s, {}) == std::vector<std::size_t>{0, 1});
    CHECK(select_animations(s, {1, std::nullopt}) == std::vector<std::size_t>{1});
    CHECK(select_animations(s, {std::nullopt, "anim0"}) == std::vector<std::size_t>{0});
    CHECK(animation_duration(s, {}) == 4.0);
    CHECK(animation_duration(s, {0, std::nullopt}) == 1.0);

    animate(s, {std::nullopt, "anim1"}, 2.0);
    CHECK(s.nodes[0].local.translation == glm::vec3(0));  // anim0 not played
    CHECK(s.nodes[0].local.scale == glm::vec3(2));

    const std::string by_index = pose_error(s, {2, std::nullopt});
    CHECK(by_index.find("animation 2: no such animation") != std::string::npos);
    CHECK(by_index.find("0 'anim0', 1 'anim1'") != std::string::npos);
    CHECK(pose_error(s, {std::nullopt, "walk"}).find("animation 'walk'") != std::string::npos);
    CHECK(pose_error(s, {0, "anim1"}).find("is 'anim0', not 'anim1'") != std::string::npos);
    CHECK(pose_error(s, {}, std::nan("")).find("finite") != std::string::npos);

    Scene none;
    CHECK(select_animations(none, {}).empty());
    CHECK(animation_duration(none, {}) == 0.0);
    CHECK(pose_error(none, {0, std::nullopt}).find("the scene has no animations") !=
          std::string::npos);
}

TEST_CASE("channels apply in order: a later channel on the same property wins") {
    Scene s = animated({{AnimationPath::translation, sampler({0}, {1, 1, 1})},
                        {AnimationPath::translation, sampler({0}, {2, 2, 2})}});
    animate(s, {}, 0.0);
    CHECK(s.nodes[0].local.translation == glm::vec3(2));
}

TEST_CASE("animate refuses data that does not fit: node, sampler, sizes, times") {
    const auto refuse = [](Scene s, const std::string& text) {
        CHECK_THROWS_WITH_AS(animate(s, {}, 0.5), doctest::Contains(text.c_str()), baryon::Error);
    };
    Scene s = animated({{AnimationPath::translation, sampler({0, 1}, {0, 0, 0, 1, 0, 0})}});
    Scene bad_node = s;
    bad_node.animations[0].channels[0].node = 7;
    refuse(bad_node, "channel 0: node 7 does not exist");
    Scene bad_sampler = s;
    bad_sampler.animations[0].channels[0].sampler = 1;
    refuse(bad_sampler, "sampler 1 does not exist");
    Scene bad_size = s;
    bad_size.animations[0].samplers[0].values.pop_back();
    refuse(bad_size, "5 values do not fit 2 keys of 3 components");
    Scene rotation4 = s;
    rotation4.animations[0].channels[0].path = AnimationPath::rotation;
    refuse(rotation4, "6 values do not fit 2 keys of 4 components");
    Scene backwards = s;
    backwards.animations[0].samplers[0].times = {1, 0};
    refuse(backwards, "key 1: the times are not strictly increasing");
    Scene no_keys = s;
    no_keys.animations[0].samplers[0].times.clear();
    refuse(no_keys, "do not fit 0 keys");
}

// ---------------------------------------------------------------------------------------------
// The command line: --animation and --time.

namespace {

const std::string kArm = std::string(BARYON_SOURCE_DIR) + "/examples/scenes/robot_arm.json";

}  // namespace

TEST_CASE("--time poses render, info and pick alike, and 0 and the loop's end are the rest pose") {
    using baryon::test::read_text;
    using baryon::test::run_baryon;
    using baryon::test::scratch;
    const auto png_at = [&](const std::string& flags) {
        const auto out =
            scratch("anim_" + std::to_string(std::hash<std::string>{}(flags)) + ".png");
        REQUIRE(
            run_baryon("render " + kArm + " --size 64x48 " + flags + " -o " + out.string()).code ==
            0);
        return read_text(out);
    };
    const std::string rest = png_at("");
    CHECK(png_at("--time 0") == rest);
    CHECK(png_at("--time 4") == rest);
    CHECK(png_at("--time 100") == rest);
    const std::string swung = png_at("--time 2");
    CHECK(swung != rest);
    CHECK(png_at("--animation swing --time 2") == swung);
    CHECK(png_at("--animation 0 --time 2") == swung);
    // --set applies after the animation: the base held at its rest angle at 2 s.
    CHECK(png_at("--time 2 --set base.rotate=0,1,0,35") != swung);

    const auto at0 = run_baryon("info " + kArm);
    const auto at2 = run_baryon("info " + kArm + " --time 2");
    REQUIRE(at2.code == 0);
    CHECK(at0.out.find("base  R(35 deg about 0, 1, 0)") != std::string::npos);
    CHECK(at2.out.find("base  R(75 deg about 0, 1, 0)") != std::string::npos);
    CHECK(at2.out.find("[0] 'swing': 3 channels, 4 s") != std::string::npos);
    const auto json = run_baryon("info " + kArm + " --json");
    CHECK(json.out.find("\"animations\"") != std::string::npos);
    CHECK(json.out.find("\"swing\"") != std::string::npos);

    // A ray straight down onto the hand as it is at 2 s hits it then, and not at rest.
    Scene posed = baryon::scene::load_scene(kArm);
    animate(posed, {}, 2.0);
    const auto path = find_path(posed, *posed.find("hand_shape"));
    REQUIRE(path);
    const glm::vec3 tip = glm::vec3(path->world_from_node[3]);
    const std::string ray =
        " --ray " + std::to_string(tip.x) + ",20," + std::to_string(tip.z) + ",0,-1,0";
    const auto hit2 = run_baryon("pick " + kArm + " --time 2" + ray);
    const auto hit0 = run_baryon("pick " + kArm + ray);
    REQUIRE(hit2.code == 0);
    CHECK(hit2.out.find("hit: robot/base/lower_arm/upper_arm/hand/hand_shape") !=
          std::string::npos);
    CHECK(hit0.out.find("hand_shape") == std::string::npos);
}

TEST_CASE("--animation and --time refuse bad values with exit 2 and say what is there") {
    using baryon::test::run_baryon;
    for (const char* bad : {"--time -1", "--time x", "--time nan", "--time inf", "--time 1e39",
                            "--animation ''", "--animation 1", "--animation walk"}) {
        CAPTURE(bad);
        CHECK(run_baryon("info " + kArm + " " + bad).code == 2);
    }
    const auto index = run_baryon("info " + kArm + " --animation 1");
    CHECK(index.err.find("--animation 1: " + kArm +
                         ": animation 1: no such animation; the scene's animations: 0 'swing'") !=
          std::string::npos);
    CHECK(run_baryon("info " + kArm + " --animation walk").err.find("animation 'walk'") !=
          std::string::npos);
    CHECK(run_baryon("info " + kArm + " --time -1").err.find("--time must not be negative") !=
          std::string::npos);
    // The built-in scene has no animations to choose from; any time is its one pose.
    CHECK(run_baryon("info --animation 0").err.find("the scene has no animations") !=
          std::string::npos);
    CHECK(run_baryon("info --time 3").code == 0);
    for (const char* command : {"render", "info", "pick"}) {
        const auto help = run_baryon(std::string(command) + " --help");
        CHECK(help.out.find("--animation N|NAME") != std::string::npos);
        CHECK(help.out.find("--time SECONDS") != std::string::npos);
    }
}

TEST_CASE("pose_robot_arm turns the built-in arm's joints exactly as make_default_scene does") {
    const baryon::scene::RobotArmPose pose{10, 20, 30};
    Scene posed = baryon::scene::make_default_scene();
    baryon::scene::pose_robot_arm(posed, pose);
    const Scene built = baryon::scene::make_default_scene(pose);
    REQUIRE(posed.nodes.size() == built.nodes.size());
    for (std::size_t i = 0; i < built.nodes.size(); ++i) {
        CAPTURE(built.nodes[i].name);
        CHECK(posed.nodes[i].local.rotation == built.nodes[i].local.rotation);
        CHECK(posed.nodes[i].local.translation == built.nodes[i].local.translation);
    }
    Scene empty;
    CHECK_THROWS_AS(baryon::scene::pose_robot_arm(empty, pose), baryon::Error);
}

TEST_CASE("a spline that leaves a float's range between finite keys is refused, not cast") {
    // Out-tangent 3e38 per second over 3e38 seconds: the Hermite term is about 1e76.
    Scene s =
        animated({{AnimationPath::translation,
                   sampler({0, 3e38f}, {0, 0, 0, 0, 0, 0, 3e38f, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0},
                           Interpolation::cubic_spline)}});
    CHECK_THROWS_WITH_AS(animate(s, {}, 1e38), doctest::Contains("beyond a 32-bit float's range"),
                         baryon::Error);
}
