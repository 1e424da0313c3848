// A file that appears at its path whole or not at all (PNGs, OBJ and MTL files). The constructor
// creates a temporary file beside the target at once (so a missing or unwritable folder is
// reported before any long work); append() writes into it, commit() flushes it to disk and
// renames it over the target. Until then the target is untouched: an exception, a destructor
// that runs before commit(), or SIGINT/SIGTERM/SIGHUP with remove_partial_outputs_on_signals()
// installed, removes the temporary file and leaves whatever was at the target before.
// A target that is a symbolic link stays one (the file it leads to is replaced); a target that
// is not a regular file (a device such as /dev/null, a pipe) is written straight into instead.
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <string_view>

namespace baryon {

class OutputFile {
  public:
    // Throws baryon::Error naming the path when the folder is missing, the target is a folder,
    // or the temporary file cannot be created.
    explicit OutputFile(std::filesystem::path path);
    ~OutputFile();
    OutputFile(const OutputFile&) = delete;
    OutputFile& operator=(const OutputFile&) = delete;

    // Each throws baryon::Error naming the path when writing fails (a full disk, a file size
    // limit), the temporary file removed first.
    void append(std::span<const std::uint8_t> bytes);
    void append(std::string_view text);
    // Flushes the temporary file to disk and closes it, so that what is left for commit() is
    // the rename: outputs that belong together (an OBJ and its MTL) finish all, then commit all.
    void finish();
    // finish() if not yet done, then the rename over the target. At most once.
    void commit();
    // Removes the temporary file; the target stays as it was. Safe to call more than once.
    void discard() noexcept;

    const std::filesystem::path& path() const { return path_; }
    const std::filesystem::path& temporary_path() const { return temp_; }

  private:
    [[noreturn]] void fail(int error);

    std::filesystem::path path_;    // as given, for messages
    std::filesystem::path target_;  // what is replaced: path_, or the file a link leads to
    std::filesystem::path temp_;
    bool stream_ = false;  // target_ is not a regular file: written straight into
    int fd_ = -1;
    int slot_ = -1;  // the entry that lets a signal handler find temp_, or -1
    bool done_ = false;
};

// Installs handlers for SIGINT, SIGTERM and SIGHUP (unless the signal is ignored, as under
// nohup) that remove the temporary file of every OutputFile not yet committed and then end the
// process by the same signal, so the caller sees the usual status (130 for SIGINT, 143 for
// SIGTERM). For programs; the library never installs handlers by itself.
void remove_partial_outputs_on_signals();

// A note those handlers write to stderr before the process ends, such as how to resume the
// interrupted work; an empty note (the default) writes nothing. Kept in a fixed buffer, cut at
// 4095 bytes. Process-wide, as the handlers are.
void set_interrupt_note(std::string_view note);

// Removes the temporary files an OutputFile for `path` left behind when its process was killed
// by a signal no handler can catch (SIGKILL, SIGSEGV): the hidden ".NAME.NUMBER.tmp" files beside
// it. Only for a caller that knows no other process is writing `path` now (a batch whose
// worker crashed). Returns how many it removed.
std::size_t remove_leftover_temporaries(const std::filesystem::path& path) noexcept;

}  // namespace baryon
