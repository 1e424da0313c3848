#include "core/output_file.h"

#include <fcntl.h>
#include <limits.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <system_error>

#include "core/error.h"

namespace baryon {

namespace {

// The temporary files of the OutputFiles not yet committed, where a signal handler can find
// them. A handler may only read lock-free atomics and plain memory, so each path is copied into
// a fixed slot: state 0 is free, 1 claimed (its path being written or cleared), 2 ready.
// Process-wide by necessity (a signal belongs to the process); nothing else is kept here.
constexpr int kPendingSlots = 64;
// Constant-initialised (zeros in .bss, written by no constructor at start-up): initialising the
// slots at run time touched 64 pages before main(), in every run of every command.
struct PendingFile {
    std::atomic<int> state{0};
    char path[PATH_MAX]{};
};
static_assert(std::atomic<int>::is_always_lock_free);
constinit PendingFile g_pending[kPendingSlots];

// -1 when every slot is taken (more than kPendingSlots outputs open at once) or the path is too
// long: that output is then still whole-or-nothing, only not removed on a signal.
int claim_slot(const std::string& path) {
    if (path.size() >= PATH_MAX) return -1;
    for (int i = 0; i < kPendingSlots; ++i) {
        int expected = 0;
        if (g_pending[i].state.compare_exchange_strong(expected, 1)) {
            std::memcpy(g_pending[i].path, path.c_str(), path.size() + 1);
            g_pending[i].state.store(2);
            return i;
        }
    }
    return -1;
}

void release_slot(int slot) {
    if (slot >= 0) g_pending[slot].state.store(0);
}

// The note of set_interrupt_note(), in the same claimed/ready protocol as a slot.
struct InterruptNote {
    std::atomic<int> state{0};
    std::size_t size = 0;
    char text[4096]{};
};
constinit InterruptNote g_note;

// Only async-signal-safe calls: unlink, write, sigprocmask, raise, _exit.
extern "C" void remove_partial_outputs_and_reraise(int signal_number) {
    for (PendingFile& f : g_pending)
        if (f.state.load() == 2) ::unlink(f.path);
    if (g_note.state.load() == 2) {
        const ssize_t ignored = ::write(STDERR_FILENO, g_note.text, g_note.size);
        (void)ignored;
    }
    // SA_RESETHAND restored the default action; the signal is blocked while its handler runs, so
    // unblock it after raising it: the process then ends by it, as if no handler had been there.
    ::raise(signal_number);
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, signal_number);
    ::sigprocmask(SIG_UNBLOCK, &set, nullptr);
    ::_exit(128 + signal_number);
}

std::string system_error(int error) {
    return std::strerror(error);
}

}  // namespace

OutputFile::OutputFile(std::filesystem::path path) : path_(std::move(path)) {
    const std::string where = path_.string();
    if (path_.filename().empty() || path_.filename() == "." || path_.filename() == "..")
        throw Error(where + ": cannot write: not a file name");
    std::filesystem::path dir = path_.parent_path();
    if (dir.empty()) dir = ".";
    std::error_code ec;
    const std::filesystem::file_status folder = std::filesystem::status(dir, ec);
    if (!std::filesystem::exists(folder))
        throw Error(where + ": cannot write: folder " + dir.string() + " does not exist");
    if (!std::filesystem::is_directory(folder))
        throw Error(where + ": cannot write: " + dir.string() + " is not a folder");
    if (std::filesystem::is_directory(path_, ec))
        throw Error(where + ": cannot write: it is a folder");
    // A symbolic link stays a link: the file it leads to is the one replaced.
    target_ = path_;
    if (std::filesystem::is_symlink(path_, ec)) {
        const std::filesystem::path resolved = std::filesystem::weakly_canonical(path_, ec);
        if (!ec) target_ = resolved;
        dir = target_.parent_path();
        if (dir.empty()) dir = ".";
    }
    // A device, a pipe or a socket (-o /dev/null, -o /dev/stdout) is written straight into:
    // renaming over it would replace it with a plain file, and a stream cannot be whole or not
    // at all anyway.
    const std::filesystem::file_status existing = std::filesystem::status(target_, ec);
    if (std::filesystem::exists(existing) && !std::filesystem::is_regular_file(existing)) {
        fd_ = ::open(target_.c_str(), O_WRONLY | O_CLOEXEC);
        if (fd_ < 0) throw Error(where + ": cannot write: " + system_error(errno));
        stream_ = true;
        return;
    }

    // A hidden name beside the target, so that the rename stays within one file system; made
    // absolute so that a signal handler finds it whatever the working folder is by then.
    std::random_device entropy;
    for (int attempt = 0; attempt < 16 && fd_ < 0; ++attempt) {
        std::string name = ".";
        name += path_.filename().string();
        name += '.';
        name += std::to_string(entropy());
        name += ".tmp";
        temp_ = std::filesystem::absolute(dir / name, ec);
        if (ec) temp_ = dir / name;
        slot_ = claim_slot(temp_.string());
        fd_ = ::open(temp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
        if (fd_ >= 0) break;
        const int error = errno;
        release_slot(slot_);
        slot_ = -1;
        if (error != EEXIST)
            throw Error(where + ": cannot write into folder " + dir.string() + ": " +
                        system_error(error));
    }
    if (fd_ < 0) throw Error(where + ": cannot write: no free temporary file name");
}

OutputFile::~OutputFile() {
    discard();
}

void OutputFile::discard() noexcept {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
    if (!done_ && !stream_ && !temp_.empty()) ::unlink(temp_.c_str());
    release_slot(slot_);
    slot_ = -1;
    done_ = true;
}

void OutputFile::fail(int error) {
    discard();
    throw Error(path_.string() + ": cannot write: " + system_error(error));
}

void OutputFile::append(std::span<const std::uint8_t> bytes) {
    if (done_ || fd_ < 0)
        throw Error(path_.string() + ": the output was already written or abandoned");
    // write(2) rather than stdio, so that the error (ENOSPC for a full disk, EFBIG past a file
    // size limit) is the one of the failing call.
    const std::uint8_t* data = bytes.data();
    std::size_t left = bytes.size();
    while (left > 0) {
        const ssize_t n = ::write(fd_, data, left);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) fail(n < 0 ? errno : EIO);
        data += n;
        left -= std::size_t(n);
    }
}

void OutputFile::append(std::string_view text) {
    append(std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(text.data()),
                                         text.size()));
}

void OutputFile::finish() {
    if (done_) throw Error(path_.string() + ": the output was already written or abandoned");
    if (fd_ < 0) return;  // finished already
    // On disk before the rename, so that a crash of the machine cannot leave an empty file under
    // the target's name. File systems that cannot sync (EINVAL) are taken as they are.
    if (!stream_ && ::fsync(fd_) != 0 && errno != EINVAL && errno != EROFS) fail(errno);
    const int closed = ::close(fd_);
    fd_ = -1;
    if (closed != 0) fail(errno);
}

void OutputFile::commit() {
    finish();
    if (!stream_ && std::rename(temp_.c_str(), target_.c_str()) != 0) fail(errno);
    done_ = true;
    release_slot(slot_);
    slot_ = -1;
}

void set_interrupt_note(std::string_view note) {
    g_note.state.store(1);
    g_note.size = std::min(note.size(), sizeof g_note.text - 1);
    std::memcpy(g_note.text, note.data(), g_note.size);
    g_note.state.store(note.empty() ? 0 : 2);
}

void remove_partial_outputs_on_signals() {
    for (const int signal_number : {SIGINT, SIGTERM, SIGHUP}) {
        struct sigaction old {};
        if (::sigaction(signal_number, nullptr, &old) != 0) continue;
        if (!(old.sa_flags & SA_SIGINFO) && old.sa_handler == SIG_IGN) continue;
        struct sigaction action {};
        action.sa_handler = remove_partial_outputs_and_reraise;
        sigemptyset(&action.sa_mask);
        // The other two wait while one is handled, so the handler never runs twice at once.
        sigaddset(&action.sa_mask, SIGINT);
        sigaddset(&action.sa_mask, SIGTERM);
        sigaddset(&action.sa_mask, SIGHUP);
        action.sa_flags = SA_RESETHAND;
        ::sigaction(signal_number, &action, nullptr);
    }
}

std::size_t remove_leftover_temporaries(const std::filesystem::path& path) noexcept {
    std::error_code ec;
    const std::filesystem::path dir = path.parent_path().empty() ? "." : path.parent_path();
    std::string prefix = ".";  // built in steps, as the constructor names it
    prefix += path.filename().string();
    prefix += '.';
    std::size_t removed = 0;
    for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
        const std::string name = entry.path().filename().string();
        if (name.size() <= prefix.size() + 4 || name.rfind(prefix, 0) != 0 ||
            !name.ends_with(".tmp"))
            continue;
        const std::string number = name.substr(prefix.size(), name.size() - prefix.size() - 4);
        if (number.find_first_not_of("0123456789") != std::string::npos) continue;
        removed += std::filesystem::remove(entry.path(), ec) ? 1 : 0;
    }
    return removed;
}

}  // namespace baryon
