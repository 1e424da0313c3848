#include "cli/progress.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "cli/args.h"

namespace baryon::cli {

ProgressStyle parse_progress_style(const std::string& flag, const std::string& text) {
    if (text == "auto") return ProgressStyle::automatic;
    if (text == "bar") return ProgressStyle::bar;
    if (text == "lines") return ProgressStyle::lines;
    if (text == "json") return ProgressStyle::json;
    if (text == "none") return ProgressStyle::none;
    throw UsageError(flag + ": unknown style '" + text + "' (auto, bar, lines, json, none)");
}

std::string format_duration(double seconds) {
    const long total = long(std::lround(std::max(0.0, std::min(seconds, 3.6e8))));
    const long h = total / 3600, m = total / 60 % 60, s = total % 60;
    char text[48];
    if (h > 0)
        std::snprintf(text, sizeof text, "%ld:%02ld:%02ld", h, m, s);
    else
        std::snprintf(text, sizeof text, "%ld:%02ld", m, s);
    return text;
}

Progress::Progress(ProgressStyle style, std::int64_t total, std::FILE* out)
    : style_(style), total_(total), out_(out) {
    if (style_ == ProgressStyle::automatic)
        style_ = ::isatty(::fileno(out_)) ? ProgressStyle::bar : ProgressStyle::lines;
}

double Progress::elapsed() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

double Progress::rate() const {
    const double t = elapsed();
    return rendered_ > 0 && t > 0.0 ? double(rendered_) / t : 0.0;
}

std::optional<double> Progress::seconds_left() const {
    const double r = rate();
    if (r <= 0.0) return std::nullopt;
    return double(total_ - done_) / r;
}

void Progress::frame_done(std::int64_t number, double seconds, const std::string& output,
                          bool skipped) {
    ++done_;
    ++(skipped ? skipped_ : rendered_);
    switch (style_) {
        case ProgressStyle::bar:
            draw_bar();
            break;
        case ProgressStyle::lines:
            write_line(number, seconds, output, skipped);
            break;
        case ProgressStyle::json:
            write_json(number, seconds, output, skipped);
            break;
        case ProgressStyle::automatic:
        case ProgressStyle::none:
            break;
    }
}

void Progress::draw_bar() {
    constexpr int kWidth = 30;
    const int filled = total_ > 0 ? int(kWidth * done_ / total_) : kWidth;
    const std::string bar =
        std::string(std::size_t(filled), '#') + std::string(std::size_t(kWidth - filled), '-');
    const std::optional<double> left = seconds_left();
    // \r returns to the start of the line and \033[K clears what a longer line left there.
    std::fprintf(out_, "\r[%s] %lld/%lld frames, %.1f fps, %s left\033[K", bar.c_str(),
                 static_cast<long long>(done_), static_cast<long long>(total_), rate(),
                 left ? format_duration(*left).c_str() : "?");
    std::fflush(out_);
}

void Progress::write_line(std::int64_t number, double seconds, const std::string& output,
                          bool skipped) {
    const std::optional<double> left = seconds_left();
    std::fprintf(out_, "baryon: frame %lld (%lld/%lld, t=%.4g s): %s%s",
                 static_cast<long long>(number), static_cast<long long>(done_),
                 static_cast<long long>(total_), seconds, output.c_str(),
                 skipped ? " (already whole: kept)" : "");
    if (left)
        std::fprintf(out_, "; %.2f fps, %s left\n", rate(), format_duration(*left).c_str());
    else
        std::fputc('\n', out_);
    std::fflush(out_);
}

void Progress::write_json(std::int64_t number, double seconds, const std::string& output,
                          bool skipped) {
    nlohmann::json line = {{"event", "frame"},
                           {"frame", number},
                           {"time", seconds},
                           {"output", output},
                           {"status", skipped ? "skipped" : "rendered"},
                           {"done", done_},
                           {"total", total_},
                           {"fps", rate()}};
    const std::optional<double> left = seconds_left();
    line["seconds_left"] = left ? nlohmann::json(*left) : nlohmann::json(nullptr);
    // Invalid UTF-8 in a file name is replaced, not thrown about.
    std::fprintf(out_, "%s\n",
                 line.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace).c_str());
    std::fflush(out_);
}

void Progress::finish() {
    const double t = elapsed();
    switch (style_) {
        case ProgressStyle::bar:
            std::fputc('\n', out_);
            break;
        case ProgressStyle::lines:
            std::fprintf(out_, "baryon: %lld frames rendered in %.2f s (%.2f fps)",
                         static_cast<long long>(rendered_), t, rate());
            if (skipped_ > 0)
                std::fprintf(out_, ", %lld already whole", static_cast<long long>(skipped_));
            std::fputc('\n', out_);
            break;
        case ProgressStyle::json: {
            const nlohmann::json line = {{"event", "finished"}, {"rendered", rendered_},
                                         {"skipped", skipped_}, {"total", total_},
                                         {"seconds", t},        {"fps", rate()}};
            std::fprintf(out_, "%s\n", line.dump().c_str());
            break;
        }
        case ProgressStyle::automatic:
        case ProgressStyle::none:
            break;
    }
    std::fflush(out_);
}

}  // namespace baryon::cli
