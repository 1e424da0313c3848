// Output that survives failure: a missing or unwritable folder, a full disk (a file size limit)
// and SIGINT/SIGTERM in the middle of a long render each end without a partial file, with the
// earlier file at the target untouched; the output never replaces an input.
#include <doctest/doctest.h>
#include <fcntl.h>
#include <grp.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "cli_support.h"
#include "core/error.h"
#include "core/output_file.h"
#include "raster/image.h"
#include "spawn.h"
#include "temp_dir.h"

namespace fs = std::filesystem;
using namespace baryon::test;

namespace {

Finished run(const std::vector<std::string>& args, const How& how = {}) {
    return wait_for(spawn(BARYON_EXE, args, how));
}

// Every entry of `dir`, by name.
std::vector<std::string> entries(const fs::path& dir) {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}

bool is_temporary(const std::string& name) {
    return name.size() > 5 && name[0] == '.' && name.rfind(".tmp") == name.size() - 4;
}

std::string bytes_of(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// A finished earlier output at `path`: a small valid PNG.
std::string put_earlier_output(const fs::path& path) {
    baryon::raster::Image image(4, 3);
    image.at(1, 1)[0] = 200;
    baryon::raster::write_png(image, path);
    return bytes_of(path);
}

bool contains(const std::string& text, const std::string& part) {
    return text.find(part) != std::string::npos;
}

}  // namespace

TEST_CASE("a missing output folder exits 1 naming it, before rendering, and creates nothing") {
    const fs::path dir = scratch("no-such-folder");
    const Finished f = run({"render", "--size", "16x16", "-o", (dir / "x.png").string()});
    CHECK(f.exit_code == 1);
    CHECK(contains(f.err, "baryon: error: "));
    CHECK(contains(f.err, "folder " + dir.string() + " does not exist"));
    CHECK_FALSE(fs::exists(dir));
}

TEST_CASE("an unwritable output folder exits 1 with the reason and leaves nothing in it") {
    const fs::path dir = scratch("read-only-folder");
    fs::create_directories(dir);
    const std::string earlier = put_earlier_output(dir / "x.png");
    fs::permissions(dir, fs::perms::owner_read | fs::perms::owner_exec | fs::perms::group_read |
                             fs::perms::group_exec | fs::perms::others_read |
                             fs::perms::others_exec);
    How how;
    how.unprivileged = true;  // root ignores folder permissions
    const Finished f = run({"render", "--size", "16x16", "-o", (dir / "x.png").string()}, how);
    fs::permissions(dir, fs::perms::owner_all);
    CHECK(f.exit_code == 1);
    CHECK(contains(f.err, "baryon: error: " + (dir / "x.png").string()));
    CHECK(contains(f.err, "Permission denied"));
    CHECK(entries(dir) == std::vector<std::string>{"x.png"});
    CHECK(bytes_of(dir / "x.png") == earlier);
}

TEST_CASE(
    "a full disk (a file size limit) exits 1, leaves no partial file, keeps the earlier one") {
    const fs::path dir = scratch("full-disk");
    fs::create_directories(dir);
    const std::string earlier = put_earlier_output(dir / "out.png");
    How how;
    how.file_size_limit = 2048;  // far below the PNG of a 320x240 render
    const Finished f = run({"render", "--size", "320x240", "-o", (dir / "out.png").string()}, how);
    CHECK(f.exit_code == 1);
    CHECK(contains(f.err, "baryon: error: " + (dir / "out.png").string() + ": cannot write: "));
    CHECK(contains(f.err, "File too large"));
    CHECK(entries(dir) == std::vector<std::string>{"out.png"});
    CHECK(bytes_of(dir / "out.png") == earlier);

    // The same through the library: the error names the path, the temporary file is gone.
    const pid_t child = ::fork();
    REQUIRE(child >= 0);
    if (child == 0) {
        ::signal(SIGXFSZ, SIG_IGN);
        const rlimit limit{1024, 1024};
        ::setrlimit(RLIMIT_FSIZE, &limit);
        baryon::raster::Image big(256, 256);
        for (std::size_t i = 0; i < big.pixels.size(); ++i)
            big.pixels[i] = std::uint8_t((i * 2654435761u) >> 13);  // incompressible
        try {
            baryon::raster::write_png(big, dir / "lib.png");
        } catch (const baryon::Error& e) {
            ::_exit(contains(e.what(), "lib.png: cannot write: File too large") ? 0 : 2);
        }
        ::_exit(1);
    }
    int status = 0;
    ::waitpid(child, &status, 0);
    CHECK(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) == 0);
    CHECK(entries(dir) == std::vector<std::string>{"out.png"});
}

TEST_CASE("a target that is a folder or has no file name exits 1 before rendering") {
    const fs::path dir = scratch("target-folder");
    fs::create_directories(dir / "x.png");
    Finished f = run({"render", "--size", "16x16", "-o", (dir / "x.png").string()});
    CHECK(f.exit_code == 1);
    CHECK(contains(f.err, "it is a folder"));
    CHECK(entries(dir) == std::vector<std::string>{"x.png"});
    f = run({"render", "--size", "16x16", "-o", dir.string() + "/"});
    CHECK(f.exit_code == 1);
    CHECK(entries(dir) == std::vector<std::string>{"x.png"});
}

TEST_CASE("SIGINT or SIGTERM during a long render leaves no file and ends by that signal") {
    for (const int signal_number : {SIGINT, SIGTERM}) {
        CAPTURE(signal_number);
        const fs::path dir = scratch("interrupted-" + std::to_string(signal_number));
        fs::create_directories(dir);
        const std::string earlier = put_earlier_output(dir / "out.png");
        // Long enough that it is still loading or rendering when the signal comes: the output's
        // temporary file exists from the start, so the handler has something to remove.
        const Spawned s =
            spawn(BARYON_EXE, {"render", "builtin:grid:4000000", "--size", "4096x4096", "--threads",
                               "1", "-o", (dir / "out.png").string()});
        bool seen = false;
        const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(60);
        while (!seen && std::chrono::steady_clock::now() < give_up) {
            for (const std::string& name : entries(dir)) seen |= is_temporary(name);
            if (!seen) std::this_thread::sleep_for(std::chrono::milliseconds(2));
        }
        CHECK(seen);
        ::kill(s.pid, signal_number);
        const Finished f = wait_for(s);
        CHECK(f.exit_code == -1);
        CHECK(f.signal == signal_number);
        CHECK(entries(dir) == std::vector<std::string>{"out.png"});
        CHECK(bytes_of(dir / "out.png") == earlier);
    }
}

TEST_CASE("an interrupted sequence keeps every finished frame whole and leaves no partial one") {
    const fs::path example = fs::path(BARYON_EXE).parent_path() / "example_robot_arm";
    if (!fs::exists(example)) return;  // examples not built
    const fs::path dir = scratch("sequence");
    fs::create_directories(dir);
    const Spawned s =
        spawn(example.string(), {"--sequence", "10000", "-o", (dir / "arm_").string()});
    // Wait for two finished frames, then interrupt wherever it is.
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (!fs::exists(dir / "arm_0001.png") && std::chrono::steady_clock::now() < give_up)
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
    ::kill(s.pid, SIGINT);
    const Finished f = wait_for(s);
    CHECK(f.signal == SIGINT);
    const std::vector<std::string> names = entries(dir);
    CHECK(names.size() >= 2);
    for (std::size_t i = 0; i < names.size(); ++i) {
        CAPTURE(names[i]);
        char expected[32];
        std::snprintf(expected, sizeof expected, "arm_%04zu.png", i);
        CHECK(names[i] == expected);  // consecutive frames, no temporary file
        const baryon::raster::Image frame = baryon::raster::read_png(dir / names[i]);
        CHECK(frame.width == 640);
        CHECK(frame.height == 480);
    }
}

TEST_CASE("render refuses to write its output or difference image over the golden") {
    const fs::path dir = scratch("golden-guard");
    fs::create_directories(dir);
    const fs::path golden = dir / "golden.png";
    const std::string earlier = put_earlier_output(golden);
    Finished f =
        run({"render", "--size", "16x16", "--reference", golden.string(), "-o", golden.string()});
    CHECK(f.exit_code == 1);
    CHECK(contains(f.err, "refusing to write the output over the input"));
    // OUT.diff.png for -o golden.diff... would be golden.diff.png: the golden named that way.
    const fs::path tricky = dir / "g.diff.png";
    const std::string tricky_bytes = put_earlier_output(tricky);
    f = run({"render", "--size", "16x16", "--reference", tricky.string(), "-o",
             (dir / "g.png").string()});
    CHECK(f.exit_code == 1);
    CHECK(contains(f.err, "refusing to write the difference image over the input"));
    CHECK(bytes_of(golden) == earlier);
    CHECK(bytes_of(tricky) == tricky_bytes);
    CHECK(entries(dir) == std::vector<std::string>{"g.diff.png", "golden.png"});
}

TEST_CASE("compare never writes its diff image over an input, by any name") {
    const fs::path dir = scratch("compare-guard");
    fs::create_directories(dir);
    const fs::path a = dir / "a.png", b = dir / "b.png";
    const std::string a_bytes = put_earlier_output(a);
    put_earlier_output(b);
    fs::create_symlink(a, dir / "link.png");
    for (const fs::path& diff : {a, dir / "." / "b.png", dir / "link.png"}) {
        CAPTURE(diff);
        for (const bool side_by_side : {false, true}) {
            std::vector<std::string> args{"compare", a.string(), b.string(), "--diff",
                                          diff.string()};
            if (side_by_side) args.push_back("--side-by-side");
            const Finished f = run(args);
            CHECK(f.exit_code == 2);
            CHECK(contains(f.err, "refusing to write the diff image over the input"));
        }
    }
    CHECK(bytes_of(a) == a_bytes);
}

TEST_CASE("a pipe or a device as the target is written into, not replaced by a file") {
    const TempDir dir;
    const fs::path fifo = dir.path() / "stream";
    REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
    std::string received;
    std::thread reader([&] {
        std::ifstream in(fifo, std::ios::binary);
        received.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    });
    {
        baryon::OutputFile out(fifo);
        out.append(std::string_view("through the pipe"));
        out.commit();
    }
    reader.join();
    CHECK(received == "through the pipe");
    CHECK(fs::is_fifo(fifo));
    // The usual way of throwing output away.
    baryon::OutputFile null("/dev/null");
    null.append(std::string_view("nothing"));
    null.commit();
    CHECK(fs::is_character_file("/dev/null"));
}

TEST_CASE("a symbolic link as the target stays a link to the file it replaces") {
    const TempDir dir;
    const fs::path file = dir.path() / "picture.png", link = dir.path() / "latest.png";
    std::ofstream(file) << "old";
    fs::create_symlink(file, link);
    baryon::OutputFile out(link);
    out.append(std::string_view("new"));
    out.commit();
    CHECK(fs::is_symlink(link));
    std::ifstream in(file);
    std::string text;
    in >> text;
    CHECK(text == "new");
}
