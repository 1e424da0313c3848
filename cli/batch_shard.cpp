#include "cli/batch_shard.h"

#include <charconv>
#include <cstdlib>

#include "cli/args.h"

namespace baryon::cli {

namespace {

// Shard numbers beyond this are a typo, not a cluster.
constexpr std::size_t kMaxShards = 1'000'000'000;

// A whole number 0..kMaxShards, digits only (no sign, no spaces); `what` names the flag or
// the variable and its text.
std::size_t parse_count(const std::string& what, const std::string& text) {
    std::size_t value = 0;
    const char* end = text.data() + text.size();
    const auto [ptr, ec] = std::from_chars(text.data(), end, value);
    if (text.empty() || text[0] == '+' || ec != std::errc() || ptr != end || value > kMaxShards)
        throw UsageError(what + "='" + text + "' is not a whole number from 0 to " +
                         std::to_string(kMaxShards));
    return value;
}

std::string assignment(const std::string& name, std::size_t value) {
    return name + "=" + std::to_string(value);
}

Shard checked(std::size_t index, std::size_t count, std::string source) {
    if (count < 1) throw UsageError(source + ": the shard count must be at least 1");
    if (index >= count)
        throw UsageError(source + ": shard " + std::to_string(index) + " is not below the count " +
                         std::to_string(count) + " (shards are 0 .. N-1)");
    return Shard{index, count, std::move(source)};
}

Shard from_flag(const std::string& text) {
    const std::size_t slash = text.find('/');
    if (slash == std::string::npos) throw UsageError("--shard: expected K/N, got '" + text + "'");
    return checked(parse_count("--shard K", text.substr(0, slash)),
                   parse_count("--shard N", text.substr(slash + 1)), "--shard " + text);
}

// A variable that must be set, as a number.
std::size_t required(const Environment& env, const std::string& name, const std::string& why) {
    const std::optional<std::string> value = env(name);
    if (!value) throw UsageError(name + " is not set, but " + why);
    return parse_count(name, *value);
}

std::size_t optional_number(const Environment& env, const std::string& name, std::size_t fallback) {
    const std::optional<std::string> value = env(name);
    return value ? parse_count(name, *value) : fallback;
}

// A Slurm array task: its place among the array's evenly spaced task IDs (--array=A-B[:S]),
// which need not start at 0.
Shard from_slurm(const Environment& env) {
    const std::size_t id = parse_count("SLURM_ARRAY_TASK_ID", *env("SLURM_ARRAY_TASK_ID"));
    const std::size_t count = required(env, "SLURM_ARRAY_TASK_COUNT",
                                       "SLURM_ARRAY_TASK_ID is (a Slurm job array sets both)");
    const std::size_t min = optional_number(env, "SLURM_ARRAY_TASK_MIN", 0);
    const std::size_t step = optional_number(env, "SLURM_ARRAY_TASK_STEP", 1);
    const std::string source = assignment("SLURM_ARRAY_TASK_ID", id) + ", " +
                               assignment("SLURM_ARRAY_TASK_MIN", min) + ", " +
                               assignment("SLURM_ARRAY_TASK_STEP", step) + ", " +
                               assignment("SLURM_ARRAY_TASK_COUNT", count);
    if (step < 1 || id < min || (id - min) % step != 0 || (id - min) / step >= count)
        throw UsageError(source + ": the task is not one of MIN, MIN+STEP, ... below COUNT " +
                         "tasks; shard an array of evenly spaced IDs (--array=A-B[:S]), or "
                         "give --shard K/N");
    return checked((id - min) / step, count, source);
}

}  // namespace

std::optional<std::string> process_environment(const std::string& name) {
    const char* value = std::getenv(name.c_str());
    if (!value) return std::nullopt;
    return std::string(value);
}

Shard resolve_shard(const std::optional<std::string>& shard_flag,
                    const std::optional<std::string>& shard_count_flag, const Environment& env) {
    if (shard_flag && shard_count_flag)
        throw UsageError(
            "give --shard K/N or --shard-count N (with JOB_COMPLETION_INDEX), not "
            "both");
    if (shard_flag) return from_flag(*shard_flag);
    if (shard_count_flag) {
        const std::size_t count = parse_count("--shard-count", *shard_count_flag);
        const std::size_t index = required(env, "JOB_COMPLETION_INDEX",
                                           "--shard-count takes the shard from it (a Kubernetes "
                                           "Indexed Job sets it); give --shard K/N elsewhere");
        return checked(index, count,
                       assignment("JOB_COMPLETION_INDEX", index) + " of --shard-count " +
                           std::to_string(count));
    }
    if (env("JOB_COMPLETION_INDEX"))
        throw UsageError(
            "JOB_COMPLETION_INDEX is set (a Kubernetes Indexed Job): give "
            "--shard-count N, the Job's completions, or --shard 0/1 to run every "
            "job here");
    if (env("SLURM_ARRAY_TASK_ID")) return from_slurm(env);
    return Shard{0, 1, "no --shard, --shard-count or scheduler variables: every job"};
}

}  // namespace baryon::cli
