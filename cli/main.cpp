// baryon: the command-line front end. It only parses flags into the library's option structs
// and reports errors: "baryon: error: ..." with exit 1 for bad input, 2 for bad usage.
#include <iostream>
#include <new>
#include <string>
#include <vector>

#include "cli/args.h"
#include "cli/commands.h"
#include "core/error.h"
#include "raster/image.h"

namespace {

const char* const kHelp = R"(usage: baryon <command> [options]

Baryon renders scene graphs with a CPU rasterizer that decides coverage and interpolation by
barycentric coordinates.

commands:
  render [SCENE]    render SCENE (.obj, .gltf, .glb, .json) or the built-in robot arm scene
  info [SCENE]      print SCENE's node tree, meshes, instances, bounds, cameras and lights
  pick [SCENE] --pixel X,Y | --ray O,D   what the ray through a pixel (or a given ray) hits
  flatten [SCENE] -o WORLD.obj   write the flattened scene as a world-space OBJ + MTL
  bench SCENE       render frames of SCENE (or builtin:sphere:N, builtin:grid:N) and time them
  compare A.png B.png   compare two images: metrics, a diff image, exit 1 when they differ
  batch JOBS.jsonl  one render per line, over worker processes; shards for Slurm and Kubernetes
  help              show this text

options:
  --help            show this text; 'baryon COMMAND --help' for a command's options
  --version         print the version

Exit status: 0 on success, 1 on bad input, 2 on bad usage.
)";

int run(const std::vector<std::string>& args) {
    if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
        std::cout << kHelp;
        return args.empty() ? 2 : 0;
    }
    if (args[0] == "--version") {
        std::cout << "baryon " << BARYON_VERSION << '\n';
        return 0;
    }
    const std::vector<std::string> rest(args.begin() + 1, args.end());
    if (args[0] == "render") return baryon::cli::render_command(rest);
    if (args[0] == "compare") return baryon::cli::compare_command(rest);
    if (args[0] == "info") return baryon::cli::info_command(rest);
    if (args[0] == "pick") return baryon::cli::pick_command(rest);
    if (args[0] == "bench") return baryon::cli::bench_command(rest);
    if (args[0] == "flatten") return baryon::cli::flatten_command(rest);
    if (args[0] == "batch") return baryon::cli::batch_command(rest);
    throw baryon::cli::UsageError("unknown command '" + args[0] + "' (see baryon --help)");
}

}  // namespace

namespace baryon::cli {

int run_reporting_errors(const std::function<int()>& command) {
    try {
        return command();
    } catch (const UsageError& e) {
        std::cerr << "baryon: " << e.what() << '\n';
        return 2;
    } catch (const Error& e) {
        std::cerr << "baryon: error: " << compose(e.place(), e.problem()) << '\n';
        return 1;
    } catch (const std::bad_alloc&) {
        std::cerr << "baryon: error: out of memory\n";
        return 1;
    } catch (const std::exception& e) {
        std::cerr << "baryon: error: " << e.what() << '\n';
        return 1;
    }
}

}  // namespace baryon::cli

int main(int argc, char** argv) {
    // Ctrl-C or a kill during a long render removes the output's temporary file, so no partial
    // PNG is ever left behind, and earlier outputs stay as they were.
    baryon::remove_partial_outputs_on_signals();
    return baryon::cli::run_reporting_errors(
        [&] { return run(std::vector<std::string>(argv + 1, argv + argc)); });
}
