// Starting `baryon` (or another program) as a child process of the test, for tests that signal
// it while it runs or limit what it may do: stdout and stderr go to scratch files.
#pragma once

#include <fcntl.h>
#include <grp.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <doctest/doctest.h>

#include <cerrno>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "cli_support.h"

namespace baryon::test {

struct Spawned {
    pid_t pid = -1;
    std::filesystem::path out, err;
};

struct Finished {
    int exit_code = -1;  // -1 when ended by a signal
    int signal = 0;      // the signal that ended it, or 0
    std::string out, err;
};

struct How {
    bool unprivileged = false;              // run as nobody when the tests run as root
    std::optional<rlim_t> file_size_limit;  // RLIMIT_FSIZE in bytes, with SIGXFSZ ignored
};

// Starts `program args...` with stdout and stderr in scratch files. Only async-signal-safe calls
// between fork and exec.
inline Spawned spawn(const std::string& program, const std::vector<std::string>& args,
                     const How& how = {}) {
    static int counter = 0;
    Spawned s;
    s.out = scratch("spawn-out-" + std::to_string(counter));
    s.err = scratch("spawn-err-" + std::to_string(counter++));
    std::vector<std::string> storage{program};
    storage.insert(storage.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& a : storage) argv.push_back(a.data());
    argv.push_back(nullptr);
    const std::string out = s.out.string(), err = s.err.string();
    const bool drop = how.unprivileged && ::geteuid() == 0;
    s.pid = ::fork();
    REQUIRE(s.pid >= 0);
    if (s.pid == 0) {
        const int o = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        const int e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (o < 0 || e < 0) ::_exit(126);
        ::dup2(o, 1);
        ::dup2(e, 2);
        if (how.file_size_limit) {
            ::signal(SIGXFSZ, SIG_IGN);  // so that write() fails with EFBIG instead
            const rlimit limit{*how.file_size_limit, *how.file_size_limit};
            if (::setrlimit(RLIMIT_FSIZE, &limit) != 0) ::_exit(126);
        }
        if (drop && (::setgroups(0, nullptr) != 0 || ::setgid(65534) != 0 || ::setuid(65534) != 0))
            ::_exit(126);
        ::execv(argv[0], argv.data());
        ::_exit(127);
    }
    return s;
}

inline Finished wait_for(const Spawned& s) {
    int status = 0;
    while (::waitpid(s.pid, &status, 0) < 0 && errno == EINTR) {
    }
    Finished f;
    if (WIFEXITED(status)) f.exit_code = WEXITSTATUS(status);
    if (WIFSIGNALED(status)) f.signal = WTERMSIG(status);
    f.out = read_text(s.out);
    f.err = read_text(s.err);
    return f;
}

}  // namespace baryon::test
