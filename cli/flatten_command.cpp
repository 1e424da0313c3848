// baryon flatten: the flattened scene written out as a world-space OBJ with its MTL, the soup the
// renderer draws, so that a student can read (and diff) every world position and normal.
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli/args.h"
#include "cli/commands.h"
#include "cli/scene_flags.h"
#include "core/error.h"
#include "core/output_file.h"
#include "scenegraph/builtin_scenes.h"
#include "scenegraph/io/obj_writer.h"

namespace baryon::cli {

namespace {

const char* const kFlattenHelp =
    R"help(usage: baryon flatten [SCENE] -o WORLD.obj [--json] [scene flags]

Flattens SCENE (or the built-in scene) as `render` does and writes what the renderer draws as
a Wavefront OBJ in world space: every instance's triangles (positions by its world matrix M,
normals by --normal-transform), one `o` group per node path, `v x y z r g b` where the scene
has vertex colours, `vn` normals, and its materials in WORLD.mtl beside it (Kd, Ks, Ns; an
unlit material as illum 0). Numbers are printed so that they read back to the same floats;
`baryon render WORLD.obj` with the same camera and lights draws the same image. A material
that comes back after another is written again as NAME.2, NAME.3, ... so that the faces are
read back in the scene's own order.

  -o, --output FILE       the OBJ to write (required); FILE.mtl (its extension replaced) is
                          written beside it. Both are written whole or not at all, and never
                          over the scene file
  --json                  print one JSON object: scene, obj, mtl, normal_transform, instances,
                          triangles, vertices, materials
)help"
    "%SCENE_FLAGS%"
    R"help(
Exit status: 0 on success, 1 on bad input (unreadable scene, unwritable output), 2 on bad usage.
)help";

void refuse_input(const std::filesystem::path& output, const std::filesystem::path& input) {
    std::error_code ec;
    if (output.lexically_normal() == input.lexically_normal() ||
        (std::filesystem::exists(output, ec) && std::filesystem::equivalent(input, output, ec)))
        throw Error(output.string() + ": refusing to write over the input " + input.string());
}

}  // namespace

int flatten_command(const std::vector<std::string>& argv) {
    SceneFlags flags;
    std::optional<std::filesystem::path> output;
    bool json = false;
    Args args(argv);
    while (!args.done()) {
        const std::string flag = args.next();
        if (parse_scene_flag(flag, args, flags)) continue;
        if (flag == "-h" || flag == "--help") {
            std::string help = kFlattenHelp;
            help.replace(help.find("%SCENE_FLAGS%"), 13, kSceneFlagsHelp);
            std::cout << help;
            return 0;
        } else if (flag == "-o" || flag == "--output") {
            output = args.value(flag);
            if (output->empty()) throw UsageError(flag + " needs a file name");
        } else if (flag == "--json") {
            args.no_value(flag);
            json = true;
        } else if (!flag.empty() && flag[0] == '-') {
            throw UsageError("flatten: unknown option '" + flag + "' (see baryon flatten --help)");
        } else {
            set_scene_path(flag, flags);
        }
    }
    check_scene_flags(flags);
    if (!output) throw UsageError("flatten: give the OBJ to write with -o WORLD.obj");
    std::filesystem::path mtl_path = *output;
    mtl_path.replace_extension(".mtl");
    const std::string mtl_name = mtl_path.filename().string();
    if (mtl_path == *output)
        throw UsageError("-o " + output->string() + ": the OBJ may not be its own .mtl");
    if (mtl_name.find_first_of(" \t\r\n") != std::string::npos)
        throw UsageError("-o " + output->string() + ": its material library " + mtl_name +
                         " could not be named by mtllib (no blanks in the file name)");
    if (flags.scene_path && !scene::is_builtin_scene(flags.scene_path->string())) {
        refuse_input(*output, *flags.scene_path);
        refuse_input(mtl_path, *flags.scene_path);
    }
    // Both temporary files first: an unwritable folder is reported before the scene is loaded.
    baryon::OutputFile obj_file(*output), mtl_file(mtl_path);

    const PreparedScene p = prepare(flags, raster::RenderOptions{}, 0);  // no image
    for (const std::string& w : p.warnings) std::cerr << "baryon: warning: " << w << '\n';
    scene::ObjWriteOptions options;
    options.mtl_file_name = mtl_name;
    const std::string source = flags.scene_path ? flags.scene_path->string() : "the built-in scene";
    options.comment = "baryon flatten: " + source + " in world space (positions by M, normals by " +
                      scene::to_string(p.normal_transform) + ")";
    const scene::ObjWriteSummary summary = scene::write_obj(
        p.scene, p.flat, options, [&](std::string_view text) { obj_file.append(text); },
        [&](std::string_view text) { mtl_file.append(text); });
    // Both on disk before either is renamed, so that the pair is replaced together.
    obj_file.finish();
    mtl_file.finish();
    mtl_file.commit();
    obj_file.commit();

    if (json) {
        nlohmann::json out;
        out["scene"] = flags.scene_path ? flags.scene_path->string() : "built-in";
        out["obj"] = output->string();
        out["mtl"] = mtl_path.string();
        out["normal_transform"] = scene::to_string(p.normal_transform);
        out["instances"] = summary.instances;
        out["triangles"] = summary.triangles;
        out["vertices"] = summary.vertices;
        out["materials"] = summary.materials;
        std::cout << out.dump(2) << '\n';
    } else {
        std::cout << "wrote " << output->string() << " (" << summary.instances << " instances, "
                  << summary.triangles << " triangles, " << summary.vertices
                  << " vertices, normals by " << scene::to_string(p.normal_transform) << ") and "
                  << mtl_path.string() << " (" << summary.materials << " materials)\n";
    }
    return 0;
}

}  // namespace baryon::cli
