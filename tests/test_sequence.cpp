// render over time: --frames START:END[:STEP] (END included) and --time-range, frame n at time
// n / fps, printf-style names, progress on stderr (lines when it is not a terminal, JSON, none),
// --resume, Ctrl-C, the moving outputs and the filmstrip, all through the command line.
#include <doctest/doctest.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "cli_support.h"
#include "decoded_animation.h"
#include "raster/compare.h"
#include "raster/image.h"
#include "spawn.h"

namespace fs = std::filesystem;
using baryon::raster::Image;
using baryon::raster::read_png;
using baryon::test::Run;
using baryon::test::run_baryon;
using baryon::test::scratch;

namespace {

// A tiny render: the built-in scene at 24x18, on one thread.
const std::string kTiny = "--size 24x18 --threads 1 ";

// A fresh scratch folder.
fs::path folder(const std::string& name) {
    const fs::path dir = scratch(name);
    fs::create_directories(dir);
    return dir;
}

std::vector<std::string> names_in(const fs::path& dir) {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}

std::vector<nlohmann::json> json_lines(const std::string& text) {
    std::vector<nlohmann::json> lines;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) lines.push_back(nlohmann::json::parse(line));
    return lines;
}

std::vector<nlohmann::json> frame_events(const std::string& text) {
    std::vector<nlohmann::json> frames;
    for (const nlohmann::json& j : json_lines(text))
        if (j["event"] == "frame") frames.push_back(j);
    return frames;
}

bool same_image(const Image& a, const Image& b) {
    return a.width == b.width && a.height == b.height && a.pixels == b.pixels;
}

bool contains(const std::string& text, const std::string& part) {
    return text.find(part) != std::string::npos;
}

}  // namespace

TEST_CASE("--frames 0:4 writes five frames, frame_0000 to frame_0004, and nothing else") {
    const fs::path dir = folder("five");
    const Run r = run_baryon("render " + kTiny + "--frames 0:4 --quiet -o " +
                             (dir / "frame_%04d.png").string());
    REQUIRE(r.code == 0);
    CHECK(names_in(dir) == std::vector<std::string>{"frame_0000.png", "frame_0001.png",
                                                    "frame_0002.png", "frame_0003.png",
                                                    "frame_0004.png"});
    CHECK(read_png(dir / "frame_0004.png").width == 24);
}

TEST_CASE("STEP takes every STEP-th frame from START, END included when it falls on one") {
    const fs::path dir = folder("step");
    REQUIRE(
        run_baryon("render " + kTiny + "--frames 2:10:4 --quiet -o " + (dir / "f%d.png").string())
            .code == 0);
    CHECK(names_in(dir) == std::vector<std::string>{"f10.png", "f2.png", "f6.png"});
    const fs::path odd = folder("step-odd");
    REQUIRE(
        run_baryon("render " + kTiny + "--frames 1:6:2 --quiet -o " + (odd / "f%d.png").string())
            .code == 0);
    CHECK(names_in(odd) == std::vector<std::string>{"f1.png", "f3.png", "f5.png"});
}

TEST_CASE("names follow printf: width, zero or space padding, %% for a percent sign") {
    // A pattern alone asks for the whole animation; the built-in scene has none (exit 2).
    CHECK(run_baryon("render " + kTiny + "-o f_%03d.png").code == 2);
    const fs::path dir = folder("names");
    REQUIRE(run_baryon("render " + kTiny + "--frames 7:7 --quiet -o '" +
                       (dir / "p%%_%03d.png").string() + "'")
                .code == 0);
    REQUIRE(run_baryon("render " + kTiny + "--frames 12:12 --quiet -o '" +
                       (dir / "s%4d.png").string() + "'")
                .code == 0);
    REQUIRE(run_baryon("render " + kTiny + "--frames 12345:12345 --quiet -o '" +
                       (dir / "w%03d.png").string() + "'")
                .code == 0);
    CHECK(names_in(dir) == std::vector<std::string>{"p%_007.png", "s  12.png", "w12345.png"});
}

TEST_CASE(
    "bad ranges, rates and names are usage errors (exit 2) naming the flag, and write nothing") {
    const fs::path dir = folder("bad");
    const std::string out = " -o " + (dir / "f_%04d.png").string();
    const char* const ranges[] = {"4:0", "0:4:0", "a:4",   "0",      "0:4:1:2",  "-1:3",
                                  ":4",  "0:",    "1.5:3", "0:4:-1", "0:2000000"};
    for (const char* range : ranges) {
        CAPTURE(range);
        const Run r = run_baryon("render " + kTiny + "--frames '" + std::string(range) + "'" + out);
        CHECK(r.code == 2);
        CHECK(contains(r.err, "--frames"));
    }
    for (const char* range : {"2:1", "-1:2", "x:1", "1"}) {
        CAPTURE(range);
        const Run r =
            run_baryon("render " + kTiny + "--time-range '" + std::string(range) + "'" + out);
        CHECK(r.code == 2);
        CHECK(contains(r.err, "--time-range"));
    }
    for (const char* fps : {"0", "-24", "nan", "5000"}) {
        CAPTURE(fps);
        CHECK(run_baryon("render " + kTiny + "--frames 0:1 --fps " + fps + out).code == 2);
    }
    // A PNG sequence's name needs exactly one %d.
    for (const char* name : {"f.png", "f_%04d_%d.png", "f_%s.png", "f_%x.png", "f_%5.2f.png",
                             "f_%04d.jpg", "f_%.png", "f_%123d.png"}) {
        CAPTURE(name);
        const Run r =
            run_baryon("render " + kTiny + "--frames 0:1 -o '" + (dir / name).string() + "'");
        CHECK(r.code == 2);
    }
    CHECK(run_baryon("render " + kTiny + "--frames 0:1 --time-range 0:1" + out).code == 2);
    CHECK(run_baryon("render " + kTiny + "--frames 0:1 --resume -o " + (dir / "a.gif").string())
              .code == 2);
    CHECK(run_baryon("render " + kTiny + "--frames 0:1 --compare fov=30,60" + out).code == 2);
    CHECK(run_baryon("render " + kTiny + "--filmstrip 3 --time-range 0:1" + out).code == 2);
    CHECK(run_baryon("render " + kTiny + "--filmstrip 0 --time-range 0:1 -o x.png").code == 2);
    CHECK(names_in(dir).empty());
    // Without a sequence flag, a name that is no pattern is one file, as it always was.
    REQUIRE(run_baryon("render " + kTiny + "-o '" + (dir / "100%.png").string() + "'").code == 0);
    CHECK(names_in(dir) == std::vector<std::string>{"100%.png"});
}

TEST_CASE("frame n shows time n / fps, and --time-range takes the frames inside it") {
    const fs::path dir = folder("times");
    const Run r = run_baryon("render " + kTiny + "--frames 3:5 --fps 2 --progress json -o " +
                             (dir / "f%d.png").string());
    REQUIRE(r.code == 0);
    const std::vector<nlohmann::json> frames = frame_events(r.err);
    REQUIRE(frames.size() == 3);
    for (std::size_t i = 0; i < 3; ++i) {
        CHECK(frames[i]["frame"] == 3 + int(i));
        CHECK(frames[i]["time"].get<double>() == doctest::Approx((3.0 + double(i)) / 2.0));
    }
    // [0.3, 1] s at 4 fps: frames 2 (0.5 s), 3 and 4 (1 s, on the end).
    const fs::path range = folder("time-range");
    const Run t = run_baryon("render " + kTiny + "--time-range 0.3:1 --fps 4 --quiet -o " +
                             (range / "f%d.png").string());
    REQUIRE(t.code == 0);
    CHECK(names_in(range) == std::vector<std::string>{"f2.png", "f3.png", "f4.png"});
    CHECK(run_baryon("render " + kTiny + "--time-range 0.3:0.4 --fps 2 --quiet -o " +
                     (range / "g%d.png").string())
              .code == 2);  // no frame of 2 fps between 0.3 and 0.4 s
}

TEST_CASE(
    "progress is a line per frame when stderr is not a terminal, JSON for programs, or none") {
    const fs::path dir = folder("progress");
    const std::string out = " -o " + (dir / "f%d.png").string();
    const Run lines = run_baryon("render " + kTiny + "--frames 0:2" + out);
    REQUIRE(lines.code == 0);
    CHECK(contains(lines.err, "baryon: frame 0 (1/3, t=0 s): "));
    CHECK(contains(lines.err, "baryon: frame 2 (3/3, t=0.08333 s): "));
    CHECK_FALSE(contains(lines.err, "\r"));  // no bar redrawn into a log
    CHECK(contains(lines.err, "baryon: 3 frames rendered in "));

    const Run json = run_baryon("render " + kTiny + "--frames 0:2 --progress json" + out);
    REQUIRE(json.code == 0);
    const std::vector<nlohmann::json> events = json_lines(json.err);
    REQUIRE(events.size() == 4);
    for (int i = 0; i < 3; ++i) {
        CHECK(events[std::size_t(i)]["done"] == i + 1);
        CHECK(events[std::size_t(i)]["total"] == 3);
        CHECK(events[std::size_t(i)]["status"] == "rendered");
        std::string name = "f";  // appended: GCC 12 warns falsely (-Wrestrict) about "f" + s
        name += std::to_string(i) + ".png";
        CHECK(events[std::size_t(i)]["output"] == (dir / name).string());
    }
    CHECK(events[3]["event"] == "finished");
    CHECK(events[3]["rendered"] == 3);

    const Run quiet = run_baryon("render " + kTiny + "--frames 0:2 --quiet" + out);
    REQUIRE(quiet.code == 0);
    CHECK(quiet.err.empty());
}

TEST_CASE("a frame of a sequence is the single render of its pose, byte for byte") {
    const fs::path dir = folder("same");
    REQUIRE(run_baryon("render " + kTiny + "--frames 0:1 --quiet -o " + (dir / "f%d.png").string())
                .code == 0);
    REQUIRE(run_baryon("render " + kTiny + "-o " + (dir / "single.png").string()).code == 0);
    CHECK(same_image(read_png(dir / "f1.png"), read_png(dir / "single.png")));
}

TEST_CASE("--resume keeps the frames that decode and renders the missing and truncated ones") {
    const fs::path dir = folder("resume");
    const std::string out = " -o " + (dir / "f%d.png").string();
    REQUIRE(run_baryon("render " + kTiny + "--frames 0:3 --quiet" + out).code == 0);
    const Image whole = read_png(dir / "f2.png");
    fs::resize_file(dir / "f2.png", fs::file_size(dir / "f2.png") / 2);
    fs::remove(dir / "f3.png");
    const auto kept_time = fs::last_write_time(dir / "f0.png");

    const Run r = run_baryon("render " + kTiny + "--frames 0:3 --resume --progress json" + out);
    REQUIRE(r.code == 0);
    const std::vector<nlohmann::json> frames = frame_events(r.err);
    REQUIRE(frames.size() == 4);
    CHECK(frames[0]["status"] == "skipped");
    CHECK(frames[1]["status"] == "skipped");
    CHECK(frames[2]["status"] == "rendered");
    CHECK(frames[3]["status"] == "rendered");
    CHECK(fs::last_write_time(dir / "f0.png") == kept_time);
    CHECK(same_image(read_png(dir / "f2.png"), whole));
    CHECK(read_png(dir / "f3.png").width == 24);
}

TEST_CASE("an interrupted sequence leaves whole frames only and prints how to resume") {
    const fs::path dir = folder("interrupt");
    const std::string pattern = (dir / "f%d.png").string();
    const baryon::test::Spawned s = baryon::test::spawn(
        BARYON_EXE,
        {"render", "--size", "24x18", "--threads", "1", "--frames", "0:100000", "-o", pattern});
    // Interrupted once a few frames are there (or after ten seconds, whatever has come).
    for (int i = 0; i < 1000 && !fs::exists(dir / "f3.png"); ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    ::kill(s.pid, SIGINT);
    const baryon::test::Finished f = baryon::test::wait_for(s);
    CHECK(f.signal == SIGINT);
    CHECK(contains(f.err, "interrupted; every frame written so far is whole"));
    CHECK(contains(f.err, "baryon render --size 24x18 --threads 1 --frames 0:100000 -o " + pattern +
                              " --resume"));
    const std::vector<std::string> names = names_in(dir);
    CHECK(names.size() >= 4);
    for (const std::string& name : names) {
        CAPTURE(name);
        CHECK(name.front() != '.');  // no temporary file left
        CHECK(read_png(dir / name).width == 24);
    }
}

TEST_CASE("-o NAME.gif writes one looping GIF of every frame at the --fps delay") {
    const fs::path path = scratch("seq.gif");
    REQUIRE(
        run_baryon("render " + kTiny + "--frames 0:5 --fps 10 --quiet -o " + path.string()).code ==
        0);
    const baryon::test::GifFile g(path);
    CHECK(g.gif->ImageCount == 6);
    CHECK(g.gif->SWidth == 24);
    CHECK(g.gif->SHeight == 18);
    CHECK(g.delay(5) == 10);
    CHECK(g.loop_count() == 0);
}

TEST_CASE("without ffmpeg a video output exits 1 naming the package, before anything is written") {
    const fs::path dir = folder("video");
    const Run r = baryon::test::run_baryon_env(
        "PATH= ", "render " + kTiny + "--frames 0:2 -o " + (dir / "arm.mp4").string());
    CHECK(r.code == 1);
    CHECK(contains(r.err, "ffmpeg"));
    CHECK(contains(r.err, "apt-get install ffmpeg"));
    CHECK(names_in(dir).empty());
}

TEST_CASE("--filmstrip N puts N poses side by side, each captioned with its time") {
    const fs::path path = scratch("strip.png");
    const Run r = run_baryon(
        "render --size 40x30 --threads 1 --time-range 0:2 --filmstrip 3 "
        "--progress json -o " +
        path.string());
    REQUIRE(r.code == 0);
    const std::vector<nlohmann::json> frames = frame_events(r.err);
    REQUIRE(frames.size() == 3);
    CHECK(frames[1]["time"].get<double>() == doctest::Approx(1.0));
    const Image strip = read_png(path);
    CHECK(strip.width == 3 * 40 + 2 * 4);  // three panels and four 2-pixel borders
    CHECK(strip.height > 30 + 2 * 2);      // a caption strip under the panels
    // Seven panels wrap into two rows of four.
    const fs::path seven = scratch("strip7.png");
    REQUIRE(run_baryon("render --size 40x30 --threads 1 --time-range 0:2 --filmstrip 7 --quiet "
                       "-o " +
                       seven.string())
                .code == 0);
    CHECK(read_png(seven).width == 4 * 40 + 2 * 5);
}

namespace {

// dir/fN.png, appended piece by piece: GCC 12 warns falsely (-Wrestrict) about "f" + s.
fs::path frame_file(const fs::path& dir, int n) {
    std::string name = "f";
    name += std::to_string(n);
    name += ".png";
    return dir / name;
}

// A white box sliding along x from -1 to 1 over one second, seen from the front by a fixed
// orthographic camera over a black background: its column is a clock.
const char* const kSlidingBox = R"({
  "baryon": 1,
  "image": {"width": 40, "height": 20, "background": [0, 0, 0], "shading": "unlit"},
  "camera": {"eye": [0, 0, 5], "target": [0, 0, 0], "projection": "orthographic",
             "height": 2, "near": 1, "far": 10},
  "materials": {"white": {"color": [1, 1, 1], "unlit": true}},
  "meshes": {"box": {"cube": {"size": 0.45}, "material": "white"}},
  "nodes": [{"name": "box", "mesh": "box"}],
  "animations": [{"name": "slide", "channels": [
    {"node": "box", "property": "translate", "keys": [[0, -1, 0, 0], [1, 1, 0, 0]]}]}]
})";

// The mean column of the lit pixels of `image`.
double lit_column(const Image& image) {
    double sum = 0.0;
    int count = 0;
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x)
            if (image.at(x, y)[0] > 128) {
                sum += x;
                ++count;
            }
    REQUIRE(count > 0);
    return sum / count;
}

}  // namespace

TEST_CASE("an animated scene moves from frame to frame: frame n is the render at --time n / fps") {
    const fs::path scene = baryon::test::write_file("sliding_box.json", kSlidingBox);
    const fs::path dir = folder("sliding");
    REQUIRE(run_baryon("render " + scene.string() + " --threads 1 --fps 4 --quiet -o " +
                       (dir / "f%d.png").string())
                .code == 0);
    // The whole animation by default: frames 0 to 4 at 4 fps.
    REQUIRE(names_in(dir).size() == 5);
    // 40 pixels across 2 * aspect 2 = 4 units: 10 pixels a unit, and the box (0.45: no pixel
    // centre on its edges) centred at column 20 + 10 x with x = -1 + 2 t, so frame n (t = n / 4)
    // at c = 10 + 5 n covers the pixels c - 2 .. c + 1: their mean column is c - 0.5.
    for (int n = 0; n <= 4; ++n) {
        CAPTURE(n);
        const Image frame = read_png(frame_file(dir, int(n)));
        CHECK(lit_column(frame) == doctest::Approx(10.0 + 5.0 * n - 0.5).epsilon(0.01));
    }
    const fs::path single = scratch("sliding_t075.png");
    REQUIRE(
        run_baryon("render " + scene.string() + " --threads 1 --time 0.75 -o " + single.string())
            .code == 0);
    CHECK(same_image(read_png(dir / "f3.png"), read_png(single)));
    CHECK_FALSE(same_image(read_png(dir / "f2.png"), read_png(single)));
}

TEST_CASE("an animated WebP holds the PNG sequence's frames exactly, and --time is refused") {
    const fs::path scene = baryon::test::write_file("sliding_box_webp.json", kSlidingBox);
    const fs::path dir = folder("sliding-webp");
    REQUIRE(run_baryon("render " + scene.string() +
                       " --threads 1 --frames 0:4 --fps 4 --quiet "
                       "-o " +
                       (dir / "f%d.png").string())
                .code == 0);
    const fs::path webp = scratch("sliding.webp");
    REQUIRE(run_baryon("render " + scene.string() +
                       " --threads 1 --frames 0:4 --fps 4 --quiet "
                       "-o " +
                       webp.string())
                .code == 0);
    const baryon::test::WebpFrames w = baryon::test::decode_webp(webp);
    REQUIRE(w.rgba.size() == 5);
    for (std::size_t n = 0; n < 5; ++n) {
        CAPTURE(n);
        const Image png = read_png(frame_file(dir, int(n)));
        REQUIRE(w.width == png.width);
        bool same = true;
        for (std::size_t p = 0; p < png.pixels.size() / 3; ++p)
            for (std::size_t c = 0; c < 3; ++c)
                same &= w.rgba[n][p * 4 + c] == png.pixels[p * 3 + c];
        CHECK(same);
        CHECK(w.timestamps[n] == int(250 * (n + 1)));
    }
    CHECK(run_baryon("render " + scene.string() + " --time 1 --frames 0:4 -o " + webp.string())
              .code == 2);
}

namespace {

TEST_CASE(
    "a skinned animation is posed afresh each frame: frame n is the render at --time n / fps") {
    // Skinning replaces the meshes it moves, so each frame must start from the scene as loaded,
    // not from the last frame's deformed copy.
    const fs::path model = "/usr/share/assimp/models/glTF2/simple_skin/simple_skin.gltf";
    if (!fs::exists(model)) return;
    const fs::path dir = folder("skinned");
    // One camera for all: a sequence's own framing covers every pose, a single render's one.
    const std::string view = " --eye 0,1,6 --target 0,1,0 --near 1 --far 20 ";
    REQUIRE(run_baryon("render " + model.string() + view + kTiny +
                       "--fps 1 --frames 0:2 --quiet -o " + (dir / "f%d.png").string())
                .code == 0);
    for (int n = 0; n <= 2; ++n) {
        CAPTURE(n);
        const fs::path single = scratch("skinned_t" + std::to_string(n) + ".png");
        REQUIRE(run_baryon("render " + model.string() + view + kTiny + "--time " +
                           std::to_string(n) + " -o " + single.string())
                    .code == 0);
        CHECK(same_image(read_png(frame_file(dir, n)), read_png(single)));
    }
    CHECK_FALSE(same_image(read_png(frame_file(dir, 0)), read_png(frame_file(dir, 1))));
}

}  // namespace
