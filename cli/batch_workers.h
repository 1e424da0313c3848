// The worker processes of `baryon batch`. Each is the baryon executable itself (fork + exec of
// /proc/self/exe, as `baryon batch --worker`) and renders job after job: a job is one line on its
// standard input (render's arguments as a JSON array), its answer one line on descriptor 3
// (render's exit code). A process, not a thread, so that a job that crashes takes only its own
// worker down: the pool reports that job as crashed (by which signal) and starts a new worker
// for the next one. Whatever a job prints (warnings, "baryon: error: ...") goes to a memory file
// the pool reads after the job, so every job's message is its own, and survives a crash.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace baryon::cli {

struct JobRun {
    enum class Status { ok, failed, crashed };
    Status status = Status::ok;
    std::optional<int> exit_code;  // render's, unless it crashed
    std::optional<int> signal;     // what ended the worker, if it crashed
    std::string printed;           // what the job wrote to stdout and stderr
    double seconds = 0;            // wall time, from handing the job over to its answer
    bool timed_out = false;        // killed (SIGKILL) for running longer than the timeout
};

class WorkerPool {
  public:
    // `workers` processes at most, each started when first needed; a worker is ended and
    // replaced after `jobs_per_worker` jobs (0: never), as the leaky-job limit of other pools
    // (Apache's MaxRequestsPerChild, Celery's max-tasks-per-child) does. `executable` is run as
    // `executable batch --worker`. A job running longer than `timeout` is killed with its worker.
    WorkerPool(std::string executable, int workers, std::size_t jobs_per_worker,
               std::optional<std::chrono::duration<double>> timeout = std::nullopt);
    ~WorkerPool();
    WorkerPool(const WorkerPool&) = delete;
    WorkerPool& operator=(const WorkerPool&) = delete;

    bool has_free_worker() const;
    std::size_t running() const;
    // Hands job `id` (render's arguments) to a free worker. Throws baryon::Error when no worker
    // process can be started.
    void submit(std::size_t id, const std::vector<std::string>& argv);
    // Waits for one running job to finish and returns its id and how it went.
    std::pair<std::size_t, JobRun> wait();

  private:
    struct Worker {
        pid_t pid = -1;
        int to_worker = -1;    // its standard input
        int from_worker = -1;  // its descriptor 3
        int printed = -1;      // the memory file that is its stdout and stderr
        std::size_t jobs_done = 0;
        std::optional<std::size_t> job;  // the job it is running
        std::chrono::steady_clock::time_point started;
        std::string answer;  // bytes of the answer line read so far
        bool timed_out = false;
    };

    void start(Worker& w);
    // Closes the worker's pipes and waits for it; its exit status.
    int stop(Worker& w);
    bool send(Worker& w, const std::string& line);
    // Reads what the worker has sent; the finished job when its answer (or its end) arrived.
    std::optional<std::pair<std::size_t, JobRun>> collect(Worker& w);
    JobRun finish(Worker& w, JobRun run);
    int poll_timeout_ms() const;
    void kill_overdue();

    std::string executable_;
    std::size_t jobs_per_worker_;
    std::optional<std::chrono::duration<double>> timeout_;
    std::vector<Worker> workers_;
};

// The baryon executable of this process (/proc/self/exe), or BARYON_BATCH_WORKER when set: a
// program the tests put in its place to stand for a worker that crashes.
std::string worker_executable();

// The worker's side: reads job lines on stdin until it ends, runs each through render and
// answers on descriptor 3. Returns the exit code of the worker process.
int run_batch_worker();

}  // namespace baryon::cli
