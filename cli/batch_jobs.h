// The jobs of `baryon batch`: one JSON object per line of a JSONL file, turned into `render`'s
// own argument list, so that a job means exactly what the same command line means. A key is a
// long flag name of render without its dashes ("size": "640x480", "cull-backfaces": true), an
// array repeats a flag ("set": [...]), "scene" is the positional scene file and "gltf-scene" is
// render's --scene N. A line that is no such object is that job's failure, not the file's.
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace baryon::cli {

struct BatchJob {
    std::size_t index = 0;             // 0-based, in line order: what shards are taken by
    std::size_t line = 0;              // 1-based line of the file
    std::vector<std::string> argv;     // render's arguments (empty when `error` is set)
    std::filesystem::path output;      // what render writes (its default when the job gives none)
    std::optional<std::string> error;  // why the line is no job (key, type, JSON syntax)
};

// Every line of `path` as a job (a last line without its newline counts; a file that ends in a
// newline has no empty job after it). `render_help` is render's --help text: its options are
// the keys a job may have, and whether each takes a value or is a switch. Throws baryon::Error
// naming the file (and the line) when the file cannot be read or is no text: unreadable, a NUL
// byte, a line longer than a megabyte, or more lines than `max_jobs`.
std::vector<BatchJob> read_batch_jobs(const std::filesystem::path& path,
                                      const std::string& render_help,
                                      std::size_t max_jobs = 10'000'000);

}  // namespace baryon::cli
