// `baryon batch JOBS.jsonl`: the jobs of one shard of the file, over a pool of worker processes,
// each job's outcome a line of the results file as it finishes.
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <deque>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli/args.h"
#include "cli/batch_jobs.h"
#include "cli/batch_shard.h"
#include "cli/batch_workers.h"
#include "cli/commands.h"
#include "cli/report.h"
#include "core/error.h"
#include "core/output_file.h"
#include "core/platform.h"
#include "raster/image.h"

namespace baryon::cli {

namespace {

const char* const kBatchHelp = R"(usage: baryon batch JOBS.jsonl [options]

Runs one render per line of JOBS.jsonl. A line is a JSON object whose keys are render's long
flag names without the dashes and whose values are what the flag takes: a string or a number,
true for a switch (false leaves it out), an array to repeat a flag (--set, --light, --overlay,
--label). "scene" is the scene file (omitted: the built-in scene), "output" is -o (default
render.png), "gltf-scene" is render's --scene N. Paths are taken from the current folder, as on
a command line. A job means what the same `baryon render` command line means, e.g.
  {"scene": "m.obj", "output": "m.png", "size": "640x480", "cull-backfaces": true}
A line that is no such job (bad JSON, an unknown key, a wrong type, a blank line, an output
another line writes too) fails alone, with its line number; the others still run.

  --jobs N                worker processes (default: the CPUs this process may run on, e.g.
                          Slurm's --cpus-per-task); each render gets CPUs / N threads unless
                          its job gives "threads" (the image is the same for any count)
  --results FILE          append one JSON line per job as it finishes: job (0-based), line,
                          output, status (ok, failed, skipped, crashed), exit (render's exit
                          code), signal (what killed a crashed job), message (what the job
                          printed), seconds, started (UTC); emptied first unless --resume
  --resume                skip the jobs whose outputs exist and decode as PNG (status
                          skipped); with --results, append to the file
  --shard K/N             run only the jobs i with i mod N = K (0 <= K < N)
  --shard-count N         the shard is JOB_COMPLETION_INDEX of N (a Kubernetes Indexed Job with
                          completions: N)
  --jobs-per-worker N     replace a worker process after N jobs (default: 0, never)
  --timeout SECONDS       kill a job (and its worker) that runs longer: status failed, with
                          the signal (9) and "timed out" in the message (default: no limit)
  --quiet                 print only the first line, failed jobs and the summary
  --worker                (internal) be a worker: render's arguments as a JSON array per line
                          on stdin, each job's exit code as a line on descriptor 3

Without --shard or --shard-count, a Slurm job array shards itself: shard (SLURM_ARRAY_TASK_ID -
SLURM_ARRAY_TASK_MIN) / SLURM_ARRAY_TASK_STEP of SLURM_ARRAY_TASK_COUNT. Flags beat the
environment; the progress output says which was used. A worker is a process: a job that crashes
is reported as crashed, and the others go on (BARYON_BATCH_WORKER, for tests only, names a
program to run in the worker's place). See docs/scale.md for Slurm and Kubernetes.

Exit status: 0 when every job of the shard succeeded (or was skipped), 1 when any failed or
crashed or JOBS.jsonl cannot be read, 2 on bad usage (of batch's flags or the environment).
)";

struct BatchRequest {
    std::filesystem::path jobs_file;
    int workers = int(available_cpus());
    std::optional<std::filesystem::path> results;
    bool resume = false;
    std::optional<std::string> shard, shard_count;
    std::size_t jobs_per_worker = 0;
    std::optional<double> timeout;  // seconds
    bool quiet = false;
    bool help = false;
    bool worker = false;
};

int parse_in_range(const std::string& flag, const std::string& text, int low, int high) {
    const int value = parse_int(flag, text);
    if (value < low || value > high)
        throw UsageError(flag + " must be between " + std::to_string(low) + " and " +
                         std::to_string(high));
    return value;
}

BatchRequest parse_batch_args(const std::vector<std::string>& argv) {
    BatchRequest r;
    Args args(argv);
    bool have_file = false;
    while (!args.done()) {
        const std::string flag = args.next();
        if (flag == "-h" || flag == "--help") {
            r.help = true;
        } else if (flag == "--worker") {
            r.worker = true;
        } else if (flag == "--jobs" || flag == "-j") {
            r.workers = parse_in_range(flag, args.value(flag), 1, 1024);
        } else if (flag == "--results") {
            r.results = args.value(flag);
            if (r.results->empty()) throw UsageError("--results needs a file name");
        } else if (flag == "--resume") {
            args.no_value(flag);
            r.resume = true;
        } else if (flag == "--shard") {
            r.shard = args.value(flag);
        } else if (flag == "--shard-count") {
            r.shard_count = args.value(flag);
        } else if (flag == "--jobs-per-worker") {
            r.jobs_per_worker = std::size_t(parse_in_range(flag, args.value(flag), 0, 1 << 30));
        } else if (flag == "--timeout") {
            r.timeout = parse_float(flag, args.value(flag));
            if (!(*r.timeout > 0.0f) || *r.timeout > 1e6f)
                throw UsageError("--timeout must be above 0 and at most 1000000 seconds");
        } else if (flag == "--quiet") {
            args.no_value(flag);
            r.quiet = true;
        } else if (!flag.empty() && flag[0] == '-') {
            throw UsageError("batch: unknown option '" + flag + "' (see baryon batch --help)");
        } else if (have_file) {
            throw UsageError("batch: one JOBS.jsonl file, got '" + r.jobs_file.string() +
                             "' and '" + flag + "'");
        } else {
            r.jobs_file = flag;
            have_file = true;
        }
    }
    if (!have_file && !r.help && !r.worker) throw UsageError("batch: give a JOBS.jsonl file");
    std::error_code ec;
    if (r.results && (r.results->lexically_normal() == r.jobs_file.lexically_normal() ||
                      std::filesystem::equivalent(*r.results, r.jobs_file, ec)))
        throw UsageError("--results " + r.results->string() + " is the jobs file itself");
    return r;
}

// The results file: one write() per line, appended, so that a batch killed at any moment
// leaves whole lines, and shards may be merged by concatenation.
class ResultsFile {
  public:
    ResultsFile(const std::optional<std::filesystem::path>& path, bool append) {
        if (!path) return;
        fd_ = ::open(path->c_str(),
                     O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC | (append ? 0 : O_TRUNC), 0644);
        if (fd_ < 0)
            throw Error(Place{path->string()},
                        std::string("cannot write: ") + std::strerror(errno));
        path_ = *path;
    }
    ~ResultsFile() {
        if (fd_ >= 0) ::close(fd_);
    }
    ResultsFile(const ResultsFile&) = delete;
    ResultsFile& operator=(const ResultsFile&) = delete;

    void write(const nlohmann::ordered_json& record) {
        if (fd_ < 0) return;
        // Messages hold whatever the job printed (file names included): invalid UTF-8 is
        // replaced rather than ending the batch.
        const std::string line =
            record.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n";
        if (::write(fd_, line.data(), line.size()) != ssize_t(line.size()))
            throw Error(Place{path_.string()},
                        std::string("cannot write: ") + std::strerror(errno));
    }

  private:
    int fd_ = -1;
    std::filesystem::path path_;
};

std::string utc_now() {
    const auto now = std::chrono::system_clock::now();
    const std::time_t t = std::chrono::system_clock::to_time_t(now);
    const auto ms =
        std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()) % 1000;
    std::tm tm{};
    ::gmtime_r(&t, &tm);
    char text[64];
    std::snprintf(text, sizeof text, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", tm.tm_year + 1900,
                  tm.tm_mon + 1, tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec, int(ms.count()));
    return text;
}

const char* status_name(JobRun::Status s) {
    switch (s) {
        case JobRun::Status::ok:
            return "ok";
        case JobRun::Status::failed:
            return "failed";
        case JobRun::Status::crashed:
            return "crashed";
    }
    return "failed";
}

// How one shard's jobs went, for the summary and the exit status.
struct Tally {
    std::size_t total = 0, done = 0, ok = 0, skipped = 0, failed = 0, crashed = 0;
};

// Reports one finished (or skipped, or refused) job: the results line, the progress line, the
// tally.
class Reporter {
  public:
    Reporter(ResultsFile& results, bool quiet, std::size_t total)
        : results_(results), quiet_(quiet) {
        tally_.total = total;
    }

    void report(const BatchJob& job, const std::string& status, const JobRun& run,
                const std::string& started) {
        std::string message = run.printed;
        while (!message.empty() && (message.back() == '\n' || message.back() == ' '))
            message.pop_back();
        results_.write(
            {{"job", job.index},
             {"line", job.line},
             {"output", job.error ? nlohmann::json(nullptr) : nlohmann::json(job.output.string())},
             {"status", status},
             {"exit", run.exit_code ? nlohmann::json(*run.exit_code) : nullptr},
             {"signal", run.signal ? nlohmann::json(*run.signal) : nullptr},
             {"message", message},
             {"seconds", run.seconds},
             {"started", started}});
        ++tally_.done;
        const bool bad = status == "failed" || status == "crashed";
        tally_.ok += status == "ok";
        tally_.skipped += status == "skipped";
        tally_.failed += status == "failed";
        tally_.crashed += status == "crashed";
        if (quiet_ && !bad) return;
        std::string detail = job.error ? std::string() : job.output.string();
        if (run.signal)
            detail += ": killed by signal " + std::to_string(*run.signal) + " (" +
                      strsignal(*run.signal) + ")";
        if (bad && !message.empty()) detail += (detail.empty() ? "" : ": ") + message;
        std::fprintf(stderr, "baryon batch: [%zu/%zu] line %zu %s %s (%.2f s)\n", tally_.done,
                     tally_.total, job.line, status.c_str(), detail.c_str(), run.seconds);
    }

    const Tally& tally() const { return tally_; }

  private:
    ResultsFile& results_;
    bool quiet_;
    Tally tally_;
};

// Runs the queued jobs over the pool, each render with `threads` threads unless it says.
void run_jobs(const std::vector<const BatchJob*>& queue, const BatchRequest& r, int workers,
              Reporter& reporter) {
    const int cores = int(available_cpus());
    const std::string threads = "--threads=" + std::to_string(std::max(1, cores / workers));
    std::optional<std::chrono::duration<double>> timeout;
    if (r.timeout) timeout = std::chrono::duration<double>(*r.timeout);
    WorkerPool pool(worker_executable(), workers, r.jobs_per_worker, timeout);
    std::vector<std::string> started(queue.size());
    const auto take = [&] {
        auto [i, run] = pool.wait();
        // A crashed or killed worker had no chance to remove its output's temporary file.
        if (run.signal) remove_leftover_temporaries(queue[i]->output);
        if (run.timed_out) {
            run.status = JobRun::Status::failed;
            run.printed += (run.printed.empty() ? "" : "\n") + std::string("timed out after ") +
                           num_text(*r.timeout) + " s";
        }
        reporter.report(*queue[i], status_name(run.status), run, started[i]);
    };
    for (std::size_t i = 0; i < queue.size(); ++i) {
        while (!pool.has_free_worker()) take();
        // A job's own "threads" comes later in its arguments, and a later flag wins.
        std::vector<std::string> argv{threads};
        argv.insert(argv.end(), queue[i]->argv.begin(), queue[i]->argv.end());
        started[i] = utc_now();
        pool.submit(i, argv);
    }
    while (pool.running() > 0) take();
}

int run_batch(const BatchRequest& r) {
    const Shard shard = resolve_shard(r.shard, r.shard_count, process_environment);
    const std::vector<BatchJob> jobs = read_batch_jobs(r.jobs_file, render_help());
    std::vector<const BatchJob*> mine;
    for (const BatchJob& job : jobs)
        if (shard.owns(job.index)) mine.push_back(&job);
    ResultsFile results(r.results, r.resume);
    const int workers =
        int(std::min<std::size_t>(std::size_t(r.workers), std::max<std::size_t>(1, mine.size())));
    std::fprintf(stderr, "baryon batch: %s: %zu jobs; shard %zu/%zu (%s): %zu jobs, %d worker%s\n",
                 r.jobs_file.c_str(), jobs.size(), shard.index, shard.count, shard.source.c_str(),
                 mine.size(), workers, workers == 1 ? "" : "s");
    Reporter reporter(results, r.quiet, mine.size());
    std::vector<const BatchJob*> queue;
    for (const BatchJob* job : mine) {
        if (job->error) {
            JobRun run;
            run.exit_code = 2;  // what render says to bad usage
            run.printed =
                r.jobs_file.string() + ": line " + std::to_string(job->line) + ": " + *job->error;
            reporter.report(*job, "failed", run, utc_now());
        } else if (r.resume && raster::is_whole_png(job->output)) {
            JobRun run;
            run.printed = "the output exists and decodes";
            reporter.report(*job, "skipped", run, utc_now());
        } else {
            queue.push_back(job);
        }
    }
    const auto start = std::chrono::steady_clock::now();
    if (!queue.empty())
        run_jobs(queue, r, int(std::min<std::size_t>(std::size_t(workers), queue.size())),
                 reporter);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const Tally& t = reporter.tally();
    std::fprintf(stderr,
                 "baryon batch: %zu jobs: %zu ok, %zu skipped, %zu failed, %zu crashed; %zu run "
                 "in %.2f s (%.1f jobs/s)\n",
                 t.total, t.ok, t.skipped, t.failed, t.crashed, queue.size(), seconds,
                 seconds > 0 ? double(queue.size()) / seconds : 0.0);
    return t.failed + t.crashed > 0 ? 1 : 0;
}

}  // namespace

int batch_command(const std::vector<std::string>& argv) {
    const BatchRequest r = parse_batch_args(argv);
    if (r.help) {
        std::cout << kBatchHelp;
        return 0;
    }
    if (r.worker) return run_batch_worker();
    return run_batch(r);
}

}  // namespace baryon::cli
