// Which jobs of a batch this process runs: shard K of N takes job i when i mod N is K, so the
// shards of one file never overlap and together run every job. The shard comes from --shard K/N,
// else from the scheduler that started the process: a Slurm job array (SLURM_ARRAY_TASK_ID and
// SLURM_ARRAY_TASK_COUNT) or a Kubernetes Indexed Job (JOB_COMPLETION_INDEX, with --shard-count
// N as the Job's completions, which Kubernetes does not put in the environment).
#pragma once

#include <cstddef>
#include <functional>
#include <optional>
#include <string>

namespace baryon::cli {

struct Shard {
    std::size_t index = 0;
    std::size_t count = 1;
    std::string source;  // where it came from, for the progress output

    bool owns(std::size_t job) const { return job % count == index; }
};

// The value of an environment variable, or nothing when it is not set.
using Environment = std::function<std::optional<std::string>(const std::string&)>;
std::optional<std::string> process_environment(const std::string& name);

// The shard from the flags (given as their text), which beat the environment, else from the
// environment, else shard 0 of 1. Throws UsageError naming the flag or the variable for
// anything malformed or out of range (K >= N, N = 0, a Slurm task outside its array,
// JOB_COMPLETION_INDEX without --shard-count).
Shard resolve_shard(const std::optional<std::string>& shard_flag,
                    const std::optional<std::string>& shard_count_flag, const Environment& env);

}  // namespace baryon::cli
