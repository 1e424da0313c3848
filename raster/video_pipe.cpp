// The video writer: the `ffmpeg` command encodes, Baryon pipes it raw RGB frames. ffmpeg writes
// into the OutputFile's temporary file (the container named with -f, since the temporary name
// ends in .tmp), which commit() renames into place once ffmpeg has exited with success.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/output_file.h"
#include "raster/detail/animated_writers.h"

extern char** environ;

namespace baryon::raster::detail {

namespace {

// ffmpeg's name of the container for the file's extension.
std::string container(const std::filesystem::path& path) {
    std::string ext = path.extension().string();
    for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
    if (ext == ".webm") return "webm";
    if (ext == ".mkv") return "matroska";
    return "mp4";
}

std::string format_fps(double fps) {
    char text[64];
    std::snprintf(text, sizeof text, "%.17g", fps);
    return text;
}

class VideoWriter final : public AnimatedImageWriter {
  public:
    VideoWriter(const std::filesystem::path& path, const AnimationTiming& timing,
                std::filesystem::path ffmpeg)
        : file_(path), fps_(timing.fps), ffmpeg_(std::move(ffmpeg)) {
        // A write into the pipe of an ffmpeg that has gone would end the process by SIGPIPE
        // before the error could be reported: the write fails with EPIPE instead.
        struct sigaction ignore {};
        ignore.sa_handler = SIG_IGN;
        sigemptyset(&ignore.sa_mask);
        ::sigaction(SIGPIPE, &ignore, &old_sigpipe_);
    }
    ~VideoWriter() override {
        stop();
        ::sigaction(SIGPIPE, &old_sigpipe_, nullptr);
    }

    void add(const Image& frame) override {
        check_frame_size(file_.path(), frame, width_, height_);
        if (child_ < 0) start();
        const std::uint8_t* data = frame.pixels.data();
        std::size_t left = frame.pixels.size();
        while (left > 0) {
            const ssize_t n = ::write(pipe_, data, left);
            if (n < 0 && errno == EINTR) continue;
            if (n <= 0) {
                const int status = stop();
                fail("ffmpeg stopped reading frames (" + describe(status) + ")");
            }
            data += n;
            left -= std::size_t(n);
        }
        ++frames_;
    }

    void commit() override {
        if (frames_ == 0) throw Error(file_.path().string() + ": an animation without frames");
        const int status = stop();
        if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) fail(describe(status));
        file_.commit();
    }

  private:
    [[noreturn]] void fail(const std::string& what) {
        file_.discard();
        throw Error(file_.path().string() + ": ffmpeg could not write the video: " + what);
    }

    static std::string describe(int status) {
        if (status == -1) return "it did not start";
        if (WIFEXITED(status)) return "exit status " + std::to_string(WEXITSTATUS(status));
        if (WIFSIGNALED(status)) return "ended by signal " + std::to_string(WTERMSIG(status));
        return "wait status " + std::to_string(status);
    }

    std::vector<std::string> arguments() const {
        const std::string size = std::to_string(width_) + "x" + std::to_string(height_);
        return {ffmpeg_.string(), "-hide_banner", "-loglevel", "error", "-nostdin", "-y", "-f",
                "rawvideo", "-pix_fmt", "rgb24", "-video_size", size, "-framerate",
                format_fps(fps_), "-i", "pipe:0",
                // The common players take 4:2:0 only, which needs even sides: an odd side gets
                // one black row or column.
                "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-pix_fmt", "yuv420p", "-f",
                container(file_.path()), file_.temporary_path().string()};
    }

    void start() {
        int fds[2];
        if (::pipe2(fds, O_CLOEXEC) != 0) fail(std::strerror(errno));
        posix_spawn_file_actions_t actions;
        posix_spawn_file_actions_init(&actions);
        posix_spawn_file_actions_adddup2(&actions, fds[0], 0);
        std::vector<std::string> args = arguments();
        std::vector<char*> argv;
        for (std::string& a : args) argv.push_back(a.data());
        argv.push_back(nullptr);
        pid_t pid = -1;
        const int error =
            ::posix_spawn(&pid, ffmpeg_.c_str(), &actions, nullptr, argv.data(), environ);
        posix_spawn_file_actions_destroy(&actions);
        ::close(fds[0]);
        if (error != 0) {
            ::close(fds[1]);
            fail("cannot start " + ffmpeg_.string() + ": " + std::strerror(error));
        }
        child_ = pid;
        pipe_ = fds[1];
    }

    // Closes the pipe (ffmpeg then finishes the file) and waits for ffmpeg; its wait status,
    // or -1 when it never started.
    int stop() {
        if (pipe_ >= 0) ::close(pipe_);
        pipe_ = -1;
        if (child_ < 0) return -1;
        int status = 0;
        while (::waitpid(child_, &status, 0) < 0 && errno == EINTR) {
        }
        child_ = -1;
        return status;
    }

    OutputFile file_;
    double fps_;
    std::filesystem::path ffmpeg_;
    struct sigaction old_sigpipe_ {};
    int width_ = 0, height_ = 0;
    pid_t child_ = -1;
    int pipe_ = -1;
    long frames_ = 0;
};

}  // namespace

std::unique_ptr<AnimatedImageWriter> make_video_writer(const std::filesystem::path& path,
                                                       const AnimationTiming& timing,
                                                       const std::filesystem::path& ffmpeg) {
    return std::make_unique<VideoWriter>(path, timing, ffmpeg);
}

}  // namespace baryon::raster::detail
