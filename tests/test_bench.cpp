// `baryon bench --json`: the per-stage costs and memory per triangle follow from the times and
// counts it reports, by their README definitions; and bench/make-grid-obj writes the grid it says.
#include <doctest/doctest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "tests/cli_support.h"

namespace {

using baryon::test::read_text;
using baryon::test::run_baryon;
using baryon::test::run_program;
using baryon::test::scratch;
using nlohmann::json;

json bench_json(const std::string& args) {
    const auto run = run_baryon("bench " + args + " --json");
    REQUIRE(run.code == 0);
    return json::parse(run.out);
}

// a == b within a relative 1e-9 (the JSON numbers are doubles printed in full).
void check_close(double a, double b) {
    CHECK(std::abs(a - b) <= 1e-9 * std::max({1.0, std::abs(a), std::abs(b)}));
}

}  // namespace

TEST_CASE("bench's costs per triangle and per pixel are its stage times over the counts") {
    // One frame, so each median is that frame's value.
    const json j = bench_json(
        "builtin:grid:2000 --shading unlit --size 64x48 --frames 1 "
        "--threads 2");
    const double threads = j["threads"], triangles = j["triangles"];
    const double binned = j["raster_triangles"];
    REQUIRE(triangles == 2048);  // 2 * 32^2: the grid's 32 cells a side
    REQUIRE(binned > 0);
    REQUIRE(binned <= triangles);
    check_close(j["setup_ns_per_triangle"].get<double>(),
                j["setup_ms_median"].get<double>() * threads * 1e6 / triangles);
    check_close(j["raster_ns_per_triangle"].get<double>(),
                j["raster_cpu_ms_median"].get<double>() * 1e6 / binned);
    check_close(j["shade_ns_per_pixel"].get<double>(),
                j["shade_cpu_ms_median"].get<double>() * 1e6 / (64.0 * 48.0));
    // The tiles' thread times are disjoint intervals inside the stage, on each of its threads.
    const double tile_cpu =
        j["raster_cpu_ms_median"].get<double>() + j["shade_cpu_ms_median"].get<double>();
    CHECK(j["raster_cpu_ms_median"].get<double>() > 0);
    CHECK(j["shade_cpu_ms_median"].get<double>() > 0);
    CHECK(tile_cpu <= j["raster_shade_ms_median"].get<double>() * threads * (1 + 1e-9));
}

TEST_CASE("bench's memory per triangle is the peak less the soup's arrays, counted exactly") {
    const json j = bench_json("builtin:grid:2000 --shading unlit --size 64x48 --frames 1");
    // 33 x 33 vertices of position, normal, uv and material (36 bytes); 2048 triangles of indices,
    // object and material ids (20 bytes).
    const double soup = 36.0 * 33 * 33 + 20.0 * 2048;
    check_close(j["soup_mb"].get<double>() * (1 << 20), soup);
    check_close(j["peak_bytes_per_triangle"].get<double>(),
                (j["peak_rss_mb"].get<double>() * (1 << 20) - soup) / 2048.0);
}

TEST_CASE("bench/make-grid-obj writes the grid it names, which baryon loads and draws") {
    const auto obj = scratch("grid.obj");
    const std::string script = std::string(BARYON_SOURCE_DIR) + "/bench/make-grid-obj";
    const auto made = run_program(script, "200 " + obj.string());
    REQUIRE(made.code == 0);
    CHECK(made.out.find("200 triangles, 121 vertices") != std::string::npos);  // 10 cells a side
    std::istringstream lines(read_text(obj));
    std::string line, first;
    int vertices = 0, faces = 0;
    while (std::getline(lines, line)) {
        if (first.empty()) first = line;
        vertices += line.rfind("v ", 0) == 0;
        faces += line.rfind("f ", 0) == 0;
    }
    CHECK(first == "v -1.0000000 -1.0000000 0");
    CHECK(vertices == 121);
    CHECK(faces == 200);
    const json j = bench_json(obj.string() + " --shading unlit --size 32x24 --frames 1");
    CHECK(j["triangles"] == 200);
    CHECK(j["raster_triangles"].get<double>() > 0);

    // A bad count is a usage error and writes nothing.
    const auto bad = scratch("bad.obj");
    CHECK(run_program(script, "1 " + bad.string()).code == 2);
    CHECK(run_program(script, "lots " + bad.string()).code == 2);
    CHECK_FALSE(std::filesystem::exists(bad));
    CHECK_FALSE(std::filesystem::exists(bad.string() + ".tmp"));
}
