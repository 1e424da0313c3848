// The subcommands. Each takes the arguments after its name and returns the exit code; bad usage
// throws UsageError (exit 2), bad input throws baryon::Error (exit 1).
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace baryon::cli {

int render_command(const std::vector<std::string>& args);
extern const char* const kRenderHelp;
// render's whole --help text, the scene and overlay flags included: what `batch` reads render's
// flags from.
std::string render_help();

// Runs a render per line of a JSONL file over a pool of worker processes, optionally one shard
// of the file (--shard K/N, Slurm job arrays, Kubernetes Indexed Jobs).
int batch_command(const std::vector<std::string>& args);

// Runs `command` as main() does: its exit code, or the message of what it threw on stderr and
// 2 (bad usage) or 1 (anything else). The batch workers run each job through it.
int run_reporting_errors(const std::function<int()>& command);

// Exit 0 when the images agree within tolerance, 1 when they do not, 2 on bad usage or an
// unreadable image (as cmp and diff do, so that "differ" and "trouble" stay apart).
int compare_command(const std::vector<std::string>& args);

// Describes a scene: node tree, meshes stored vs instances drawn, bounds, cameras, lights.
int info_command(const std::vector<std::string>& args);

// Casts one ray (through a pixel, or given) and reports the nearest hit.
int pick_command(const std::vector<std::string>& args);

// Writes the flattened scene as a world-space OBJ and its MTL.
int flatten_command(const std::vector<std::string>& args);

// Renders frames of a scene and reports how long they take.
int bench_command(const std::vector<std::string>& args);

}  // namespace baryon::cli
