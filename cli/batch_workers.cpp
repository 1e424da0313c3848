#include "cli/batch_workers.h"

#include <fcntl.h>
#include <poll.h>
#include <sys/mman.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "core/error.h"

namespace baryon::cli {

namespace {

// A job's printed text beyond this is cut: a message, not a log.
constexpr std::size_t kMaxPrinted = 16 * 1024;
// Where a worker answers: the first descriptor after stdin, stdout and stderr.
constexpr int kAnswerFd = 3;

[[noreturn]] void fail(const std::string& what) {
    throw Error("batch: " + what + ": " + std::strerror(errno));
}

// `fd` moved above the standard descriptors and the answer descriptor, close-on-exec, so that
// the child's dup2() onto 0..3 never finds its source there already.
int high_fd(int fd) {
    const int moved = ::fcntl(fd, F_DUPFD_CLOEXEC, 10);
    if (moved < 0) fail("fcntl");
    ::close(fd);
    return moved;
}

void close_fd(int& fd) {
    if (fd >= 0) ::close(fd);
    fd = -1;
}

// The text in the memory file (from its start), cut at kMaxPrinted bytes.
std::string read_printed(int fd) {
    struct stat s {};
    if (::fstat(fd, &s) != 0) return {};
    std::string text(std::min<std::size_t>(std::size_t(s.st_size), kMaxPrinted), '\0');
    const ssize_t n = ::pread(fd, text.data(), text.size(), 0);
    text.resize(n > 0 ? std::size_t(n) : 0);
    if (std::size_t(s.st_size) > kMaxPrinted)
        text += "\n... (" + std::to_string(std::size_t(s.st_size) - kMaxPrinted) + " more bytes)";
    return text;
}

void write_all(int fd, const std::string& text) {
    for (std::size_t done = 0; done < text.size();) {
        const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) return;  // the parent is gone: nothing left to tell
        done += std::size_t(n);
    }
}

}  // namespace

WorkerPool::WorkerPool(std::string executable, int workers, std::size_t jobs_per_worker,
                       std::optional<std::chrono::duration<double>> timeout)
    : executable_(std::move(executable)),
      jobs_per_worker_(jobs_per_worker),
      timeout_(timeout),
      workers_(std::size_t(std::max(1, workers))) {
    // A worker that dies while being sent a job must not end the whole batch.
    std::signal(SIGPIPE, SIG_IGN);
}

WorkerPool::~WorkerPool() {
    for (Worker& w : workers_) {
        if (w.pid > 0 && w.job) ::kill(w.pid, SIGTERM);  // only after an exception
        if (w.pid > 0) stop(w);
        close_fd(w.printed);
    }
}

bool WorkerPool::has_free_worker() const {
    for (const Worker& w : workers_)
        if (!w.job) return true;
    return false;
}

std::size_t WorkerPool::running() const {
    std::size_t n = 0;
    for (const Worker& w : workers_) n += w.job.has_value();
    return n;
}

void WorkerPool::start(Worker& w) {
    if (w.printed < 0) {
        w.printed = ::memfd_create("baryon-batch-job", MFD_CLOEXEC);
        if (w.printed < 0) fail("memfd_create");
        w.printed = high_fd(w.printed);
    }
    int in[2], answer[2];
    if (::pipe2(in, O_CLOEXEC) != 0) fail("pipe");
    if (::pipe2(answer, O_CLOEXEC) != 0) fail("pipe");
    for (int* fd : {&in[0], &in[1], &answer[0], &answer[1]}) *fd = high_fd(*fd);
    // Everything the child needs is made before fork(): after it, only async-signal-safe calls.
    std::string exe = executable_;
    std::string batch = "batch", worker = "--worker";
    char* const argv[] = {exe.data(), batch.data(), worker.data(), nullptr};
    const pid_t parent = ::getpid();
    const pid_t pid = ::fork();
    if (pid < 0) fail("fork");
    if (pid == 0) {
        ::dup2(in[0], 0);
        ::dup2(w.printed, 1);
        ::dup2(w.printed, 2);
        ::dup2(answer[1], kAnswerFd);
        // A worker outlives no batch: when the batch is killed, its workers get SIGTERM, which
        // removes the temporary file of the output they were writing.
        ::prctl(PR_SET_PDEATHSIG, SIGTERM);
        if (::getppid() != parent) ::_exit(127);
        std::signal(SIGPIPE, SIG_DFL);
        ::execv(exe.c_str(), argv);
        const char message[] = "baryon: error: batch: cannot start the worker program\n";
        [[maybe_unused]] const ssize_t ignored = ::write(2, message, sizeof message - 1);
        ::_exit(127);
    }
    ::close(in[0]);
    ::close(answer[1]);
    w.pid = pid;
    w.to_worker = in[1];
    w.from_worker = answer[0];
    w.jobs_done = 0;
    w.answer.clear();
}

int WorkerPool::stop(Worker& w) {
    close_fd(w.to_worker);  // end of its input: a worker between jobs exits
    close_fd(w.from_worker);
    int status = 0;
    while (::waitpid(w.pid, &status, 0) < 0 && errno == EINTR) {
    }
    w.pid = -1;
    return status;
}

bool WorkerPool::send(Worker& w, const std::string& line) {
    for (std::size_t done = 0; done < line.size();) {
        const ssize_t n = ::write(w.to_worker, line.data() + done, line.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) return false;
        done += std::size_t(n);
    }
    return true;
}

void WorkerPool::submit(std::size_t id, const std::vector<std::string>& argv) {
    // A running process before a new one.
    Worker* free = nullptr;
    for (Worker& w : workers_)
        if (!w.job && (!free || (free->pid < 0 && w.pid > 0))) free = &w;
    if (!free) throw Error("batch: no free worker");
    Worker& w = *free;
    const std::string line = nlohmann::json(argv).dump() + "\n";
    // A worker that died while idle is replaced once, so the job runs rather than being blamed.
    for (int attempt = 0; attempt < 2; ++attempt) {
        if (w.pid < 0) start(w);
        if (::ftruncate(w.printed, 0) != 0 || ::lseek(w.printed, 0, SEEK_SET) != 0)
            fail("ftruncate");
        w.started = std::chrono::steady_clock::now();
        if (send(w, line)) {
            w.job = id;
            return;
        }
        stop(w);
    }
    throw Error("batch: the worker program " + executable_ + " does not take jobs");
}

JobRun WorkerPool::finish(Worker& w, JobRun run) {
    run.printed = read_printed(w.printed);
    run.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - w.started).count();
    w.job.reset();
    w.timed_out = false;
    ++w.jobs_done;
    if (jobs_per_worker_ > 0 && w.jobs_done >= jobs_per_worker_ && w.pid > 0) stop(w);
    return run;
}

std::optional<std::pair<std::size_t, JobRun>> WorkerPool::collect(Worker& w) {
    char buffer[256];
    const ssize_t n = ::read(w.from_worker, buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) return std::nullopt;
    const std::size_t id = *w.job;
    if (n > 0) {
        w.answer.append(buffer, std::size_t(n));
        const std::size_t newline = w.answer.find('\n');
        if (newline == std::string::npos) return std::nullopt;
        const int code = std::atoi(w.answer.substr(0, newline).c_str());
        w.answer.erase(0, newline + 1);
        JobRun run;
        run.status = code == 0 ? JobRun::Status::ok : JobRun::Status::failed;
        run.exit_code = code;
        return std::make_pair(id, finish(w, std::move(run)));
    }
    // The worker ended in the middle of the job: by a signal (a crash), or by exiting early.
    const int status = stop(w);
    JobRun run;
    run.timed_out = w.timed_out;
    if (WIFSIGNALED(status)) {
        run.status = JobRun::Status::crashed;
        run.signal = WTERMSIG(status);
    } else {
        run.status = JobRun::Status::failed;
        run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 1;
    }
    return std::make_pair(id, finish(w, std::move(run)));
}

// How long poll() may wait: until the first running job's time is up (-1: no limit).
int WorkerPool::poll_timeout_ms() const {
    if (!timeout_) return -1;
    const auto now = std::chrono::steady_clock::now();
    double soonest = 1e9;
    for (const Worker& w : workers_)
        if (w.job && !w.timed_out)
            soonest = std::min(soonest,
                               std::chrono::duration<double>(w.started + *timeout_ - now).count());
    return soonest >= 1e9 ? -1 : int(std::clamp(soonest * 1000.0 + 1.0, 0.0, 1e9));
}

// A job past its time is killed (SIGKILL: a hung job may not answer anything softer); its
// worker's end then arrives on the pipe as any crash does.
void WorkerPool::kill_overdue() {
    if (!timeout_) return;
    const auto now = std::chrono::steady_clock::now();
    for (Worker& w : workers_)
        if (w.job && !w.timed_out && now - w.started >= *timeout_) {
            ::kill(w.pid, SIGKILL);
            w.timed_out = true;
        }
}

std::pair<std::size_t, JobRun> WorkerPool::wait() {
    for (;;) {
        std::vector<pollfd> fds;
        std::vector<Worker*> busy;
        for (Worker& w : workers_)
            if (w.job) {
                fds.push_back(pollfd{w.from_worker, POLLIN, 0});
                busy.push_back(&w);
            }
        if (fds.empty()) throw Error("batch: no job is running");
        if (::poll(fds.data(), fds.size(), poll_timeout_ms()) < 0) {
            if (errno == EINTR) continue;
            fail("poll");
        }
        for (std::size_t i = 0; i < fds.size(); ++i)
            if (fds[i].revents != 0)
                if (auto done = collect(*busy[i])) return std::move(*done);
        kill_overdue();
    }
}

std::string worker_executable() {
    if (const char* worker = std::getenv("BARYON_BATCH_WORKER"); worker && *worker) return worker;
    std::error_code ec;
    const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
    if (ec)
        throw Error("batch: cannot find the baryon executable (/proc/self/exe): " + ec.message());
    return self.string();
}

int run_batch_worker() {
    std::string line;
    while (std::getline(std::cin, line)) {
        const int code = run_reporting_errors([&] {
            const nlohmann::json argv = nlohmann::json::parse(line);
            return render_command(argv.get<std::vector<std::string>>());
        });
        // Everything the job printed is in the memory file before the answer says it is done.
        std::cout.flush();
        std::cerr.flush();
        std::fflush(stdout);
        std::fflush(stderr);
        write_all(kAnswerFd, std::to_string(code) + "\n");
    }
    return 0;
}

}  // namespace baryon::cli
