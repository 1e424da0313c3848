// The subcommands. Each takes the arguments after its name and returns the exit code; bad usage
// throws UsageError (exit 2), bad input throws baryon::Error (exit 1).
#pragma once

#include <string>
#include <vector>

namespace baryon::cli {

int render_command(const std::vector<std::string>& args);
extern const char* const kRenderHelp;

}  // namespace baryon::cli
