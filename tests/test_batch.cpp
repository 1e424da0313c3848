// `baryon batch` as a render farm meets it: every job of a JSONL file done once, over worker
// processes and over shards (flags, Slurm job arrays, Kubernetes Indexed Jobs), whole outputs,
// a results line per job, bad lines and crashed workers failing alone, and a batch killed
// halfway resumed without redoing what it finished.
#include <doctest/doctest.h>

#include <sched.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include <cstdlib>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "cli_support.h"
#include "core/output_file.h"
#include "raster/image.h"

namespace fs = std::filesystem;
using namespace baryon::test;
using nlohmann::json;
using namespace std::string_literals;

#ifdef BARYON_TEST_EMULATED
// Under the cross build's emulator, baryon's /proc/self/exe is the emulator, not baryon, so every
// batch these tests run starts its workers through the script that runs baryon under it
// (BARYON_BATCH_WORKER, inherited by each baryon the tests start; a test may still set its own).
[[maybe_unused]] const bool kWorkersThroughEmulator =
    ::setenv("BARYON_BATCH_WORKER", BARYON_EXE, 0) == 0;
#endif

namespace {

// A folder of its own for one test's jobs, outputs and results.
fs::path folder(const std::string& name) {
    const fs::path dir = scratch(name);
    fs::create_directories(dir);
    return dir;
}

// dir / STEM N EXT ("out3.png"), built in steps (GCC 12 warns falsely on "a" + std::string).
fs::path numbered(const fs::path& dir, const char* stem, int n, const char* ext) {
    std::string name = stem;
    name += std::to_string(n);
    name += ext;
    return dir / name;
}

// `count` jobs of the built-in scene, each an image of its own (outI.png), one per line.
fs::path write_jobs(const fs::path& dir, int count, const std::string& size = "24x16",
                    const std::string& extra = "") {
    std::string lines;
    for (int i = 0; i < count; ++i)
        lines += R"({"output": ")" + numbered(dir, "out", i, ".png").string() + R"(", "size": ")" +
                 size + "\"" + extra + "}\n";
    const fs::path jobs = dir / "jobs.jsonl";
    std::ofstream(jobs) << lines;
    return jobs;
}

std::vector<json> read_results(const fs::path& path) {
    std::vector<json> records;
    std::ifstream in(path);
    for (std::string line; std::getline(in, line);) records.push_back(json::parse(line));
    return records;
}

// Job index -> status, checking that no job is reported twice.
std::map<int, std::string> statuses(const std::vector<json>& records) {
    std::map<int, std::string> by_job;
    for (const json& r : records) {
        const bool first = by_job.emplace(r["job"].get<int>(), r["status"]).second;
        CHECK_MESSAGE(first, "job ", r["job"], " reported twice");
    }
    return by_job;
}

// True when `png` decodes as a whole image of the given size.
bool whole_png(const fs::path& png, int width, int height) {
    try {
        const baryon::raster::Image image = baryon::raster::read_png(png);
        return image.width == width && image.height == height;
    } catch (const std::exception&) {
        return false;
    }
}

std::string batch(const fs::path& jobs, const std::string& flags) {
    return "batch " + jobs.string() + " " + flags;
}

}  // namespace

TEST_CASE("a batch job renders what the same render command line renders, byte for byte") {
    const fs::path dir = folder("batch_same");
    const fs::path jobs = dir / "jobs.jsonl";
    std::ofstream(jobs) << R"({"output": ")" << (dir / "job.png").string()
                        << R"(", "size": "40x30", "shading": "flat", "samples": 4, "fov": 37.5,)"
                        << R"( "cull-backfaces": true, "light": ["1,1,1", "-1,0.5,0"]})" << '\n';
    const Run b = run_baryon(batch(jobs, "--jobs 1"));
    REQUIRE(b.code == 0);
    const fs::path direct = dir / "direct.png";
    REQUIRE(run_baryon("render --size 40x30 --shading flat --samples 4 --fov 37.5 "
                       "--cull-backfaces --light 1,1,1 --light -1,0.5,0 -o " +
                       direct.string())
                .code == 0);
    CHECK(read_text(dir / "job.png") == read_text(direct));
}

TEST_CASE("without --jobs, a batch has a worker per CPU it may run on") {
    const fs::path dir = folder("batch_affinity");
    const fs::path jobs = write_jobs(dir, 3);
    // taskset pins the batch to one CPU, as Slurm's --cpus-per-task=1 does: one this test
    // may run on itself.
    cpu_set_t mask;
    CPU_ZERO(&mask);
    REQUIRE(::sched_getaffinity(0, sizeof mask, &mask) == 0);
    int cpu = 0;
    while (!CPU_ISSET(cpu, &mask)) ++cpu;
    const Run one =
        run_program("taskset -c " + std::to_string(cpu) + " " + BARYON_EXE, batch(jobs, ""));
    REQUIRE(one.code == 0);
    CHECK(one.err.find("3 jobs, 1 worker\n") != std::string::npos);
    const Run two = run_baryon(batch(jobs, "--jobs 2"));
    REQUIRE(two.code == 0);
    CHECK(two.err.find("3 jobs, 2 workers\n") != std::string::npos);
}

TEST_CASE("bad lines fail alone with their line numbers, and the batch exits 1") {
    const fs::path dir = folder("batch_bad_lines");
    const std::string good = (dir / "good.png").string();
    const fs::path jobs = dir / "jobs.jsonl";
    std::ofstream(jobs) << R"({"output": ")" << good << R"(", "size": "24x16"})" << '\n'
                        << "\n"                                                  // line 2
                        << "not json\n"                                          // line 3
                        << R"({"output": "x.png", "sise": "24x16"})" << '\n'     // line 4
                        << R"({"output": "y.png", "size": true})" << '\n'        // line 5
                        << R"({"output": "z.png", "wireframe": "yes"})" << '\n'  // line 6
                        << R"({"output": ")" << good << R"("})" << '\n'          // line 7
                        << R"([1, 2])" << '\n'                                   // line 8
                        << R"({"output": "w.png", "size": [1, {}]})" << '\n'     // line 9
                        << R"({"output": "v.png", "samples": 3})" << '\n';       // line 10
    const fs::path results = dir / "results.jsonl";
    const Run r = run_baryon(batch(jobs, "--jobs 2 --results " + results.string()));
    CHECK(r.code == 1);
    const std::vector<json> records = read_results(results);
    REQUIRE(records.size() == 10);
    const std::map<int, std::string> status = statuses(records);
    CHECK(status.at(0) == "ok");
    CHECK(whole_png(good, 24, 16));
    std::map<int, std::string> message;
    for (const json& rec : records) message[rec["line"].get<int>()] = rec["message"];
    CHECK(message[2].find("line 2: blank line") != std::string::npos);
    CHECK(message[3].find("line 3: not JSON") != std::string::npos);
    CHECK(message[4].find("line 4: unknown key 'sise'") != std::string::npos);
    CHECK(message[5].find("--size takes a value") != std::string::npos);
    CHECK(message[6].find("--wireframe is a switch") != std::string::npos);
    CHECK(message[7].find("is also line 1's") != std::string::npos);
    CHECK(message[8].find("a job is a JSON object") != std::string::npos);
    CHECK(message[9].find("'size'[1]") != std::string::npos);
    // Found by render itself, in the worker: its own message and exit code.
    CHECK(message[10].find("--samples must be 1, 2, 4, 8 or 16") != std::string::npos);
    for (const json& rec : records)
        if (rec["line"] != 1) {
            CHECK(rec["status"] == "failed");
            CHECK(rec["exit"] == 2);
        }
    CHECK_FALSE(fs::exists("x.png"));
}

TEST_CASE("shards run as separate processes do every job exactly once, with whole outputs") {
    const fs::path dir = folder("batch_shards");
    const int count = 11, shards = 3;
    const fs::path jobs = write_jobs(dir, count);
    std::string script;
    for (int k = 0; k < shards; ++k)
        script += std::string(BARYON_EXE) + " " +
                  // Worker processes kept (0), or replaced after every job or every two.
                  batch(jobs, "--jobs 2 --quiet --jobs-per-worker " + std::to_string(k) +
                                  " --shard " + std::to_string(k) + "/" + std::to_string(shards) +
                                  " --results " + numbered(dir, "r", k, ".jsonl").string()) +
                  " & p" + std::to_string(k) + "=$!; ";
    // Each shard's own exit status (a bare `wait` would always be 0).
    for (int k = 0; k < shards; ++k) script += (k ? " && wait $p" : "wait $p") + std::to_string(k);
    const Run r = run_program("sh", "-c '" + script + "'");
    REQUIRE(r.code == 0);
    std::vector<json> all;
    for (int k = 0; k < shards; ++k)
        for (const json& rec : read_results(numbered(dir, "r", k, ".jsonl"))) {
            CHECK(rec["job"].get<int>() % shards == k);
            all.push_back(rec);
        }
    const std::map<int, std::string> status = statuses(all);
    CHECK(status.size() == std::size_t(count));
    for (int i = 0; i < count; ++i) {
        CHECK(status.at(i) == "ok");
        CHECK(whole_png(numbered(dir, "out", i, ".png"), 24, 16));
    }
}

TEST_CASE("Slurm array and Kubernetes index variables choose the shard, flags beat them") {
    const fs::path dir = folder("batch_env");
    const fs::path jobs = write_jobs(dir, 7);
    int runs = 0;
    const auto jobs_run = [&](const std::string& env, const std::string& flags) {
        const fs::path results = numbered(dir, "r", runs++, ".jsonl");
        const Run r = run_baryon_env(env, batch(jobs, flags + " --results " + results.string()));
        REQUIRE_MESSAGE(r.code == 0, r.err);
        std::vector<int> ids;
        for (const json& rec : read_results(results)) ids.push_back(rec["job"]);
        std::sort(ids.begin(), ids.end());
        return std::make_pair(ids, r.err);
    };
    // An array that starts at 10 (--array=10-12): task 11 is shard 1 of 3.
    auto [slurm, slurm_err] =
        jobs_run("SLURM_ARRAY_TASK_ID=11 SLURM_ARRAY_TASK_MIN=10 SLURM_ARRAY_TASK_COUNT=3 ", "");
    CHECK(slurm == std::vector<int>{1, 4});
    CHECK(slurm_err.find("SLURM_ARRAY_TASK_ID=11") != std::string::npos);
    // --array=0-6:3 is tasks 0, 3, 6: task 6 is shard 2 of 3.
    auto [step, step_err] = jobs_run(
        "SLURM_ARRAY_TASK_ID=6 SLURM_ARRAY_TASK_MIN=0 SLURM_ARRAY_TASK_STEP=3 "
        "SLURM_ARRAY_TASK_COUNT=3 ",
        "--resume");
    CHECK(step == std::vector<int>{2, 5});
    auto [k8s, k8s_err] = jobs_run("JOB_COMPLETION_INDEX=0 ", "--shard-count 2 --resume");
    CHECK(k8s == std::vector<int>{0, 2, 4, 6});
    CHECK(k8s_err.find("JOB_COMPLETION_INDEX=0 of --shard-count 2") != std::string::npos);
    auto [flag, flag_err] =
        jobs_run("SLURM_ARRAY_TASK_ID=1 SLURM_ARRAY_TASK_COUNT=2 ", "--shard 3/4 --resume");
    CHECK(flag == std::vector<int>{3});
    CHECK(flag_err.find("shard 3/4 (--shard 3/4)") != std::string::npos);
}

TEST_CASE("bad shard flags and environment values are usage errors naming the flag or variable") {
    const fs::path dir = folder("batch_env_bad");
    const fs::path jobs = write_jobs(dir, 2);
    const std::vector<std::pair<std::string, std::string>> cases = {
        {"", "--shard 2/2"},
        {"", "--shard 0/0"},
        {"", "--shard 1"},
        {"", "--shard -1/2"},
        {"", "--shard 0/1 --shard-count 2"},
        {"", "--jobs 0"},
        {"", "--frobnicate"},
        {"SLURM_ARRAY_TASK_ID=x SLURM_ARRAY_TASK_COUNT=2 ", ""},
        {"SLURM_ARRAY_TASK_ID=1 ", ""},
        {"SLURM_ARRAY_TASK_ID=4 SLURM_ARRAY_TASK_MIN=0 SLURM_ARRAY_TASK_COUNT=4 ", ""},
        {"SLURM_ARRAY_TASK_ID=3 SLURM_ARRAY_TASK_MIN=5 SLURM_ARRAY_TASK_COUNT=4 ", ""},
        {"JOB_COMPLETION_INDEX=1 ", ""},
        {"JOB_COMPLETION_INDEX=2 ", "--shard-count 2"},
        {"JOB_COMPLETION_INDEX=+1 ", "--shard-count 2"},
        {"", "--shard-count 2"},
    };
    for (const auto& c : cases) {
        const std::string& env = c.first;
        const std::string& flags = c.second;
        CAPTURE(env);
        CAPTURE(flags);
        const Run r = run_baryon_env(env, batch(jobs, flags));
        CHECK(r.code == 2);
        const std::string named =
            env.empty() ? flags.substr(0, flags.find(' ')) : env.substr(0, env.find('='));
        CHECK_MESSAGE(r.err.find(named) != std::string::npos, r.err);
    }
    // Truncating the results file must never empty the jobs file.
    const Run same = run_baryon(batch(jobs, "--results " + jobs.string()));
    CHECK(same.code == 2);
    CHECK(same.err.find("is the jobs file itself") != std::string::npos);
    CHECK(read_text(jobs).find("out1.png") != std::string::npos);
    CHECK_FALSE(fs::exists(dir / "out0.png"));
}

TEST_CASE("a jobs file that is no text is exit 1 naming the file and the line") {
    const fs::path dir = folder("batch_file_bad");
    const fs::path jobs = dir / "jobs.jsonl";
    std::ofstream(jobs, std::ios::binary) << "{\"size\": \"8x8\"}\n{\"size\":\0 \"8x8\"}\n"s;
    const Run r = run_baryon(batch(jobs, ""));
    CHECK(r.code == 1);
    CHECK(r.err.find(jobs.string() + ": line 2: a NUL byte") != std::string::npos);
    const Run missing = run_baryon(batch(dir / "none.jsonl", ""));
    CHECK(missing.code == 1);
    CHECK(missing.err.find("none.jsonl: cannot open") != std::string::npos);
    CHECK(run_baryon("batch").code == 2);
    CHECK_FALSE(fs::exists("render.png"));
}

TEST_CASE("a worker killed by a signal fails only its job, reported as crashed") {
    const fs::path dir = folder("batch_crash");
    // A stand-in worker (BARYON_BATCH_WORKER, there for this test): it dies by SIGSEGV on the job
    // that writes crash.png and hands every other job to baryon's own worker.
    const fs::path worker = dir / "worker.sh";
    std::ofstream(worker) << "#!/bin/sh\n"
                          << "while IFS= read -r job; do\n"
                          << "  case \"$job\" in *crash.png*) kill -SEGV $$ ;; esac\n"
                          << "  printf '%s\\n' \"$job\" | " << BARYON_EXE << " batch --worker\n"
                          << "done\n";
    fs::permissions(worker, fs::perms::owner_all);
    const fs::path jobs = dir / "jobs.jsonl";
    std::ofstream(jobs) << R"({"size": "24x16", "output": ")" << (dir / "a.png").string() << "\"}\n"
                        << R"({"size": "24x16", "output": ")" << (dir / "crash.png").string()
                        << "\"}\n"
                        << R"({"size": "24x16", "output": ")" << (dir / "b.png").string() << "\"}\n"
                        << R"({"size": "24x16", "output": ")" << (dir / "c.png").string()
                        << "\"}\n";
    const fs::path results = dir / "r.jsonl";
    const Run r = run_baryon_env("BARYON_BATCH_WORKER=" + worker.string() + " ",
                                 batch(jobs, "--jobs 2 --results " + results.string()));
    CHECK(r.code == 1);
    const std::vector<json> records = read_results(results);
    const std::map<int, std::string> status = statuses(records);
    REQUIRE(status.size() == 4);
    CHECK(status.at(1) == "crashed");
    for (const json& rec : records)
        if (rec["job"] == 1) {
            CHECK(rec["signal"] == SIGSEGV);
            CHECK(rec["exit"].is_null());
        }
    for (int i : {0, 2, 3}) CHECK(status.at(i) == "ok");
    for (const char* name : {"a.png", "b.png", "c.png"}) CHECK(whole_png(dir / name, 24, 16));
    CHECK_FALSE(fs::exists(dir / "crash.png"));
    CHECK(r.err.find("crashed") != std::string::npos);
}

TEST_CASE("--resume skips outputs that decode and renders the missing and the broken ones") {
    const fs::path dir = folder("batch_resume");
    const fs::path jobs = write_jobs(dir, 4);
    REQUIRE(run_baryon(batch(jobs, "--jobs 2")).code == 0);
    fs::remove(dir / "out1.png");
    std::ofstream(dir / "out2.png") << "not a png";
    const fs::path results = dir / "r.jsonl";
    REQUIRE(run_baryon(batch(jobs, "--resume --results " + results.string())).code == 0);
    const std::map<int, std::string> status = statuses(read_results(results));
    CHECK(status ==
          std::map<int, std::string>{{0, "skipped"}, {1, "ok"}, {2, "ok"}, {3, "skipped"}});
    for (int i = 0; i < 4; ++i) CHECK(whole_png(numbered(dir, "out", i, ".png"), 24, 16));
}

TEST_CASE("a shard killed halfway and resumed does the rest, redoing none of what it finished") {
    const fs::path dir = folder("batch_kill");
    const int count = 10;
    // Slower jobs than the others (16 samples), so that the kill lands while jobs remain.
    const fs::path jobs = write_jobs(dir, count, "160x120", R"(, "samples": 16)");
    const fs::path first = dir / "r1.jsonl";
    const pid_t pid = ::fork();
    REQUIRE(pid >= 0);
    if (pid == 0) {
        const std::string j = jobs.string(), r = first.string();
        ::execl(BARYON_EXE, BARYON_EXE, "batch", j.c_str(), "--jobs", "1", "--quiet", "--results",
                r.c_str(), static_cast<char*>(nullptr));
        ::_exit(127);
    }
    // SIGKILL (no handler runs) once two jobs are reported; the workers follow by their
    // parent-death signal.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (read_results(first).size() < 2 && std::chrono::steady_clock::now() < deadline)
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    ::kill(pid, SIGKILL);
    int wstatus = 0;
    ::waitpid(pid, &wstatus, 0);
    const std::map<int, std::string> before = statuses(read_results(first));
    CHECK(before.size() >= 2);
    WARN_MESSAGE(before.size() < std::size_t(count),
                 "the kill came after every job had finished: nothing was left to resume");
    const fs::path second = dir / "r2.jsonl";
    const Run r = run_baryon(batch(jobs, "--jobs 2 --resume --results " + second.string()));
    REQUIRE(r.code == 0);
    const std::map<int, std::string> after = statuses(read_results(second));
    CHECK(after.size() == std::size_t(count));
    for (int i = 0; i < count; ++i) {
        CAPTURE(i);
        // Finished before the kill: skipped now, never rendered twice.
        if (before.count(i)) CHECK(after.at(i) == "skipped");
        CHECK((after.at(i) == "ok" || after.at(i) == "skipped"));
        CHECK(whole_png(numbered(dir, "out", i, ".png"), 160, 120));
    }
    for (const auto& entry : fs::directory_iterator(dir))
        CHECK_MESSAGE(entry.path().extension() != ".tmp", entry.path());
}

TEST_CASE("--timeout kills a job that hangs, and only that job") {
    const fs::path dir = folder("batch_timeout");
    // render blocks opening a FIFO output until something reads it: a hang with no reader.
    const fs::path fifo = dir / "hang.png";
    REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
    const fs::path jobs = dir / "jobs.jsonl";
    std::ofstream(jobs) << R"({"size": "24x16", "output": ")" << (dir / "a.png").string() << "\"}\n"
                        << R"({"size": "24x16", "output": ")" << fifo.string() << "\"}\n"
                        << R"({"size": "24x16", "output": ")" << (dir / "b.png").string()
                        << "\"}\n";
    const fs::path results = dir / "r.jsonl";
    // Long enough for a tiny render under the sanitizers or an emulator, whose start-up alone
    // can take a few tenths of a second: only the hang may time out.
    const Run r = run_baryon(batch(jobs, "--jobs 2 --timeout 3 --results " + results.string()));
    CHECK(r.code == 1);
    const std::vector<json> records = read_results(results);
    const std::map<int, std::string> status = statuses(records);
    REQUIRE(status.size() == 3);
    CHECK(status.at(0) == "ok");
    CHECK(status.at(2) == "ok");
    CHECK(status.at(1) == "failed");
    for (const json& rec : records)
        if (rec["job"] == 1) {
            CHECK(rec["signal"] == SIGKILL);
            CHECK(rec["message"].get<std::string>().find("timed out after 3 s") !=
                  std::string::npos);
            CHECK(rec["seconds"].get<double>() >= 3.0);
        }
    CHECK(whole_png(dir / "a.png", 24, 16));
    CHECK(whole_png(dir / "b.png", 24, 16));
    CHECK(run_baryon(batch(jobs, "--timeout 0")).code == 2);
}

TEST_CASE("a crashed job's leftover temporary files are removed, and nothing else") {
    const fs::path dir = folder("batch_leftovers");
    for (const char* name : {".x.png.123.tmp", ".x.png.4567.tmp", ".x.png.abc.tmp", ".y.png.1.tmp",
                             "x.png", ".x.png.tmp"})
        std::ofstream(dir / name) << "bytes";
    CHECK(baryon::remove_leftover_temporaries(dir / "x.png") == 2);
    std::vector<std::string> left;
    for (const auto& entry : fs::directory_iterator(dir))
        left.push_back(entry.path().filename().string());
    std::sort(left.begin(), left.end());
    CHECK(left ==
          std::vector<std::string>{".x.png.abc.tmp", ".x.png.tmp", ".y.png.1.tmp", "x.png"});
}
