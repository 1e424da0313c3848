// Posing a node from outside its file: scene::find_nodes / find_node (names, '/' paths, #ID,
// ambiguity, the closest names), scene::apply_pose (each property, glTF semantics, matrices and
// their decomposition), and `--set` / `--arm` on the command line for every scene format.
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <string>

#include "cli_support.h"
#include "core/error.h"
#include "raster/image.h"
#include "scenegraph/default_scene.h"
#include "scenegraph/flatten.h"
#include "scenegraph/io/load.h"
#include "scenegraph/outline.h"
#include "scenegraph/pose.h"
#include "temp_dir.h"

namespace fs = std::filesystem;
using namespace baryon::scene;
using baryon::test::run_baryon;
using baryon::test::scratch;
using baryon::test::TempDir;

namespace {

const fs::path kSource = BARYON_SOURCE_DIR;

// root -> arm -> hand (with a mesh), and a node called "a/b.c" beside them; "twin" twice.
Scene little_arm() {
    Scene s;
    Mesh m;
    m.name = "tri";
    m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    m.triangles = {{0, 1, 2}};
    const MeshId mesh = s.add_mesh(m);
    const NodeId root = s.add_node("root");
    const NodeId arm = s.add_node("arm", LocalTransform::from_trs({1, 0, 0}), root);
    const NodeId hand = s.add_node("hand", LocalTransform::from_trs({0, 2, 0}), arm);
    s.add_instance(hand, mesh);
    s.add_node("a/b.c", {}, root);
    s.add_node("twin", {}, root);
    s.add_node("twin", {}, arm);
    s.add_node("", {}, root);  // unnamed: #6
    return s;
}

glm::vec3 world_origin(const Scene& s, const std::string& name) {
    const auto path = find_path(s, *s.find(name));
    REQUIRE(path);
    return glm::vec3(path->world_from_node[3]);
}

bool near(const glm::vec3& a, const glm::vec3& b, float eps = 1e-5f) {
    return glm::all(glm::lessThanEqual(glm::abs(a - b), glm::vec3(eps)));
}

PoseOverride pose(const std::string& path, PoseProperty p) {
    PoseOverride o;
    o.path = path;
    o.property = p;
    return o;
}

std::string pose_error(Scene& s, const PoseOverride& o) {
    try {
        apply_pose(s, o);
    } catch (const PoseError& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST_CASE("a node is found by its name, by a '/' path from anywhere or from a root, and by #ID") {
    const Scene s = little_arm();
    CHECK(find_nodes(s, "hand") == std::vector<NodeId>{2});
    CHECK(find_nodes(s, "arm/hand") == std::vector<NodeId>{2});
    CHECK(find_nodes(s, "root/arm/hand") == std::vector<NodeId>{2});
    CHECK(find_nodes(s, "/root/arm/hand") == std::vector<NodeId>{2});
    CHECK(find_nodes(s, "/arm/hand").empty());                // arm is not a root
    CHECK(find_nodes(s, "root/hand").empty());                // hand is not root's child
    CHECK(find_nodes(s, "a/b.c") == std::vector<NodeId>{3});  // the whole name first
    CHECK(find_nodes(s, "#6") == std::vector<NodeId>{6});
    CHECK(find_nodes(s, "twin").size() == 2);
    CHECK(find_nodes(s, "arm/twin") == std::vector<NodeId>{5});
    CHECK(find_nodes(s, "").empty());
    CHECK(find_nodes(s, "arm//hand").empty());
}

TEST_CASE("an unknown node path names the closest nodes, an ambiguous one names every match") {
    const Scene s = little_arm();
    try {
        find_node(s, "hnad");
        FAIL("no error");
    } catch (const PoseError& e) {
        const std::string m = e.what();
        CHECK(m.find("'hnad'") != std::string::npos);
        CHECK(m.find("closest: 'root/arm/hand'") != std::string::npos);
    }
    try {
        find_node(s, "twin");
        FAIL("no error");
    } catch (const PoseError& e) {
        const std::string m = e.what();
        CHECK(m.find("ambiguous") != std::string::npos);
        CHECK(m.find("'root/twin'") != std::string::npos);
        CHECK(m.find("'root/arm/twin'") != std::string::npos);
    }
}

TEST_CASE("setting a parent's translation moves its child's world position with it") {
    Scene s = little_arm();
    CHECK(near(world_origin(s, "hand"), {1, 2, 0}));
    PoseOverride t = pose("arm", PoseProperty::translate);
    t.vector = {5, 0, -1};
    apply_pose(s, t);
    CHECK(near(world_origin(s, "hand"), {5, 2, -1}));
    // The flattened triangle follows too.
    const Flattened flat = flatten(s);
    CHECK(near(flat.soup.positions[0], {5, 2, -1}));
    CHECK(near(flat.soup.positions[1], {6, 2, -1}));
}

TEST_CASE("rotate, scale and translate are separate properties: each keeps the other two") {
    Scene s = little_arm();
    PoseOverride r = pose("root/arm", PoseProperty::rotate);
    r.axis_angle = {0, 0, 2, 90};  // any axis length
    apply_pose(s, r);
    PoseOverride sc = pose("arm", PoseProperty::scale);
    sc.vector = {3, 3, 3};
    apply_pose(s, sc);
    const LocalTransform& local = s.nodes[1].local;
    CHECK(near(local.translation, {1, 0, 0}));
    CHECK(near(local.scale, {3, 3, 3}));
    REQUIRE(local.authored_axis_angle);
    CHECK(*local.authored_axis_angle == glm::vec4(0, 0, 2, 90));
    // hand at (0, 2, 0) in arm's frame: scaled to (0, 6, 0), turned 90 deg about +z to (-6, 0, 0),
    // moved by (1, 0, 0).
    CHECK(near(world_origin(s, "hand"), {-5, 0, 0}, 1e-4f));
    // info prints the rotation as it was given.
    CHECK(describe(local).find("R(90 deg about 0, 0, 2)") != std::string::npos);
    // A later rotation wins.
    r.axis_angle = {0, 1, 0, 270};
    apply_pose(s, r);
    CHECK(describe(s.nodes[1].local).find("R(270 deg about 0, 1, 0)") != std::string::npos);
}

TEST_CASE("matrix replaces the whole local transform, T, R or S on a matrix node decompose it") {
    Scene s = little_arm();
    PoseOverride m = pose("arm", PoseProperty::matrix);
    // T(0, 0, 4) * Rz(90) * S(2): columns are the images of the axes.
    m.matrix = glm::translate(glm::mat4(1.0f), {0, 0, 4}) *
               glm::rotate(glm::mat4(1.0f), glm::radians(90.0f), {0, 0, 1}) *
               glm::scale(glm::mat4(1.0f), glm::vec3(2.0f));
    apply_pose(s, m);
    REQUIRE(s.nodes[1].local.matrix);
    CHECK(near(world_origin(s, "hand"), {-4, 0, 4}, 1e-4f));
    // Now set only the translation: the rotation and scale of the matrix stay.
    PoseOverride t = pose("arm", PoseProperty::translate);
    t.vector = {10, 0, 0};
    apply_pose(s, t);
    CHECK_FALSE(s.nodes[1].local.matrix);
    CHECK(near(s.nodes[1].local.scale, glm::vec3(2.0f), 1e-5f));
    CHECK(near(world_origin(s, "hand"), {6, 0, 0}, 1e-4f));
    // A mirror decomposes as a negative scale.
    glm::vec3 tr, sc;
    glm::quat q;
    CHECK(decompose_trs(glm::scale(glm::mat4(1.0f), {1, -2, 3}), tr, q, sc));
    CHECK(near(glm::mat3_cast(q) * glm::vec3(sc.x, 0, 0), {1, 0, 0}, 1e-5f));
    CHECK(std::abs(sc.x * sc.y * sc.z - -6.0f) < 1e-4f);

    // A shear is not T * R * S: T, R and S cannot be set alone, and the matrix stays.
    glm::mat4 shear(1.0f);
    shear[1][0] = 0.5f;
    m.matrix = shear;
    apply_pose(s, m);
    const std::string e = pose_error(s, t);
    CHECK(e.find("not translation * rotation * scale") != std::string::npos);
    CHECK(e.find("arm.matrix=") != std::string::npos);
    REQUIRE(s.nodes[1].local.matrix);
    CHECK(*s.nodes[1].local.matrix == shear);
}

TEST_CASE("apply_pose refuses a zero axis, a non-finite value and a projective matrix") {
    Scene s = little_arm();
    PoseOverride r = pose("arm", PoseProperty::rotate);
    r.axis_angle = {0, 0, 0, 10};
    CHECK(pose_error(s, r).find("axis") != std::string::npos);
    PoseOverride t = pose("arm", PoseProperty::translate);
    t.vector = {NAN, 0, 0};
    CHECK(pose_error(s, t).find("not finite") != std::string::npos);
    PoseOverride m = pose("arm", PoseProperty::matrix);
    m.matrix[0][3] = 1.0f;
    CHECK(pose_error(s, m).find("last row") != std::string::npos);
    CHECK(s.nodes[1].local.translation == glm::vec3(1, 0, 0));  // nothing changed
}

TEST_CASE("an OBJ file's root node and the built-in scene's joints can be posed") {
    Scene obj = load_scene(kSource / "examples/scenes/models/tetrahedron.obj");
    PoseOverride t = pose("tetrahedron", PoseProperty::translate);
    t.vector = {0, 3, 0};
    const Flattened before = flatten(obj);
    apply_pose(obj, t);
    const Flattened after = flatten(obj);
    REQUIRE(after.soup.positions.size() == before.soup.positions.size());
    CHECK(near(after.soup.positions[0], before.soup.positions[0] + glm::vec3(0, 3, 0)));

    Scene arm = make_default_scene();
    const glm::vec3 hand = world_origin(arm, "hand");
    PoseOverride bend = pose("robot/base/lower_arm/upper_arm", PoseProperty::rotate);
    bend.axis_angle = {0, 0, 1, 0};  // straighten the elbow
    apply_pose(arm, bend);
    CHECK_FALSE(near(world_origin(arm, "hand"), hand, 1e-3f));
}

TEST_CASE("--set poses a glTF node and its children follow, in render, pick and info") {
    // Node 0 "arm" holds child 1 "hand", which draws a triangle (0,0,0) (1,0,0) (0,1,0); node 2
    // "skewed" has a shearing matrix; nodes 3 and 4 are both called "twin".
    const std::string gltf = R"({
  "asset": {"version": "2.0"},
  "buffers": [{"byteLength": 36,
               "uri": "data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA"}],
  "bufferViews": [{"buffer": 0, "byteLength": 36}],
  "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                 "min": [0, 0, 0], "max": [1, 1, 0]}],
  "meshes": [{"name": "tri", "primitives": [{"attributes": {"POSITION": 0}}]}],
  "nodes": [{"name": "arm", "children": [1]},
            {"name": "hand", "mesh": 0},
            {"name": "skewed", "matrix": [1,0,0,0, 0.5,1,0,0, 0,0,1,0, 0,10,0,1], "mesh": 0},
            {"name": "twin", "translation": [20, 0, 0], "mesh": 0},
            {"name": "twin", "translation": [30, 0, 0], "mesh": 0}],
  "scenes": [{"nodes": [0, 2, 3, 4]}],
  "scene": 0
})";
    const TempDir dir;
    const fs::path file = dir.write("posed.gltf", gltf);
    const std::string f = file.string();
    // Down the z axis through (-4.75, 0.25): nothing there until arm moves by (-5, 0, 0).
    const std::string ray = " --ray -4.75,0.25,5,0,0,-1 --json";
    const auto miss = run_baryon("pick " + f + ray);
    REQUIRE(miss.code == 0);
    CHECK(miss.out.find("\"hit\": false") != std::string::npos);
    const auto hit = run_baryon("pick " + f + ray + " --set arm.translate=-5,0,0");
    REQUIRE(hit.code == 0);
    CHECK(hit.out.find("\"hit\": true") != std::string::npos);
    CHECK(hit.out.find("arm/hand") != std::string::npos);
    // A rotation about z by 180 deg takes the triangle to (-1, 0) .. (0, -1): hit at (-0.25,
    // -0.25).
    const auto turned =
        run_baryon("pick " + f + " --ray -0.25,-0.25,5,0,0,-1 --json --set arm.rotate=0,0,1,180");
    REQUIRE(turned.code == 0);
    CHECK(turned.out.find("arm/hand") != std::string::npos);
    // info echoes the rotation as given.
    const auto info = run_baryon("info " + f + " --set arm.rotate=0,0,1,180");
    REQUIRE(info.code == 0);
    CHECK(info.out.find("R(180 deg about 0, 0, 1)") != std::string::npos);
    // Row-major matrix: translation in the last column.
    const auto moved =
        run_baryon("pick " + f + ray + " --set arm.matrix=1,0,0,-5,0,1,0,0,0,0,1,0,0,0,0,1");
    CHECK(moved.out.find("arm/hand") != std::string::npos);
    // render honours it: an image with the triangle moved differs from one without.
    const fs::path a = scratch("pose_a.png"), b = scratch("pose_b.png");
    REQUIRE(run_baryon("render " + f + " --size 48x32 -o " + a.string()).code == 0);
    REQUIRE(run_baryon("render " + f + " --size 48x32 --eye 0,0,40 --target 0,0,0 -o " + a.string())
                .code == 0);
    REQUIRE(run_baryon("render " + f + " --size 48x32 --eye 0,0,40 --target 0,0,0 " +
                       "--set hand.scale=4,4,1 -o " + b.string())
                .code == 0);
    CHECK(baryon::raster::read_png(a).pixels != baryon::raster::read_png(b).pixels);

    // The shearing matrix: T/R/S refused (exit 2), a whole matrix accepted.
    const fs::path out = scratch("pose_refused.png");
    const auto sheared = run_baryon("render " + f + " --set skewed.scale=1,1,1 -o " + out.string());
    CHECK(sheared.code == 2);
    CHECK(sheared.err.find("skewed.matrix=") != std::string::npos);
    CHECK_FALSE(fs::exists(out));
    CHECK(run_baryon("info " + f + " --set skewed.matrix=1,0,0,0,0,1,0,0,0,0,1,0,0,0,0,1").code ==
          0);
    // Ambiguous and unknown: exit 2 naming the candidates.
    const auto twins = run_baryon("info " + f + " --set twin.translate=0,0,0");
    CHECK(twins.code == 2);
    CHECK(twins.err.find("ambiguous") != std::string::npos);
    const auto typo = run_baryon("info " + f + " --set hnad.translate=0,0,0");
    CHECK(typo.code == 2);
    CHECK(typo.err.find("'arm/hand'") != std::string::npos);
}

TEST_CASE(
    "--set takes every property on JSON, OBJ and the built-in scene, and refuses bad values") {
    const fs::path out = scratch("set.png");
    const std::string o = " --size 40x30 -o " + out.string();
    const std::string arm = (kSource / "examples/scenes/robot_arm.json").string();
    const std::string obj = (kSource / "examples/scenes/models/tetrahedron.obj").string();
    for (const std::string& good :
         {arm + " --set lower_arm.rotate=0,0,1,-60", arm + " --set robot/base.translate=1,0,0",
          arm + " --set /robot.scale=2,1,1 --set /robot.scale=1,1,1",
          obj + " --set tetrahedron.matrix=1,0,0,0,0,1,0,0,0,0,1,0,0,0,0,1",
          std::string("--set hand.scale=2,2,2"),
          std::string("--arm 0,0,0 --set base.rotate=0,1,0,90"),
          std::string("--set=upper_arm.rotate=1,0,0,10")}) {
        CAPTURE(good);
        fs::remove(out);
        CHECK(run_baryon("render " + good + o).code == 0);
        CHECK(fs::exists(out));
    }
    for (const char* bad :
         {"--set hand", "--set hand.translate", "--set .translate=1,2,3", "--set hand.move=1,2,3",
          "--set hand.translate=1,2", "--set hand.translate=1,2,3,4", "--set hand.translate=1,x,3",
          "--set hand.translate=1,nan,3", "--set hand.scale=", "--set hand.rotate=0,0,0,90",
          "--set hand.rotate=0,1,0", "--set hand.matrix=1,0,0,0,0,1,0,0,0,0,1,0,0,0,0",
          "--set hand.matrix=1,0,0,0,0,1,0,0,0,0,1,0,0,0,1,1", "--set nowhere.translate=0,0,0",
          "--arm 1,2", "--arm 1,2,3,4", "--arm a,b,c"}) {
        CAPTURE(bad);
        fs::remove(out);
        const auto r = run_baryon("render " + std::string(bad) + o);
        CHECK(r.code == 2);
        CHECK_FALSE(fs::exists(out));
    }
    // --arm's message names its three values; --arm is for the built-in scene only.
    CHECK(run_baryon("render --arm 1,2" + o).err.find("YAW,SHOULDER,ELBOW") != std::string::npos);
    CHECK(run_baryon("render " + arm + " --arm 1,2,3" + o).code == 2);
    // A broken file is exit 1 even with --set.
    CHECK(run_baryon("render " + scratch("missing.json").string() + " --set a.translate=0,0,0" + o)
              .code == 1);
}

TEST_CASE("--set applies after --arm, and --help says how --set and --arm read") {
    const auto posed = run_baryon("info --arm 10,20,30 --set lower_arm.rotate=1,0,0,5");
    REQUIRE(posed.code == 0);
    CHECK(posed.out.find("lower_arm  T(0, 0.5, 0) R(5 deg about 1, 0, 0)") != std::string::npos);
    // The base keeps the yaw --arm gave it.
    const auto arm_only = run_baryon("info --arm 10,20,30");
    const auto base_line = [](const std::string& text) {
        const std::size_t at = text.find("    base  ");
        return at == std::string::npos ? std::string() : text.substr(at, text.find('\n', at) - at);
    };
    CHECK_FALSE(base_line(arm_only.out).empty());
    CHECK(base_line(posed.out) == base_line(arm_only.out));
    CHECK(base_line(posed.out) != base_line(run_baryon("info").out));
    const auto help = run_baryon("render --help");
    REQUIRE(help.code == 0);
    for (const char* words : {"row-major", "PATH.rotate=AX,AY,AZ,DEG", "counter-clockwise",
                              "YAW,SHOULDER,ELBOW", "after --arm"})
        CHECK_MESSAGE(help.out.find(words) != std::string::npos, words);
}
