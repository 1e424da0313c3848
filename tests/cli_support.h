// What the command-line tests share: a scratch folder per test process (CTest runs test cases in
// parallel processes), removed at exit, and running the built `baryon` binary.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace baryon::test {

namespace fs = std::filesystem;

struct ScratchFolder {
    fs::path dir = fs::path(BARYON_TEST_TMP) / ("scratch-" + std::to_string(::getpid()));
    ScratchFolder() { fs::create_directories(dir); }
    ~ScratchFolder() {
        std::error_code ec;
        fs::remove_all(dir, ec);
    }
};

// A fresh path `name` in this process's scratch folder (anything already there is removed).
inline fs::path scratch(const std::string& name) {
    static const ScratchFolder folder;
    const fs::path p = folder.dir / name;
    fs::remove_all(p);
    return p;
}

// Writes `content` to the fresh scratch path `name` and returns the path.
inline fs::path write_file(const std::string& name, const std::string& content) {
    const fs::path p = scratch(name);
    std::ofstream(p) << content;
    return p;
}

inline std::string read_text(const fs::path& p) {
    std::ifstream in(p);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

struct Run {
    int code;  // the exit status; 128 when the process did not exit normally (a crash)
    std::string out;
    std::string err;
};

// Runs `PROGRAM ARGS` through the shell.
inline Run run_program(const std::string& program, const std::string& args) {
    const fs::path out = scratch("stdout.txt");
    const fs::path err = scratch("stderr.txt");
    const std::string command = program + " " + args + " >" + out.string() + " 2>" + err.string();
    const int status = std::system(command.c_str());
    return {WIFEXITED(status) ? WEXITSTATUS(status) : 128, read_text(out), read_text(err)};
}

// Runs `baryon ARGS` through the shell.
inline Run run_baryon(const std::string& args) {
    return run_program(BARYON_EXE, args);
}

// Runs `ENV baryon ARGS` through the shell; `env` is assignments such as "A=1 B=2 ".
inline Run run_baryon_env(const std::string& env, const std::string& args) {
    return run_program(env + BARYON_EXE, args);
}

}  // namespace baryon::test
