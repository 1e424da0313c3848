// One libFuzzer target per scene format, from this one file: BARYON_FUZZ_EXTENSION (".obj",
// ".gltf", ".glb" or ".json") names the file the input is written to, and so the loader that
// load_scene() picks, exactly as `baryon render FILE` does. A scene that loads is posed halfway
// through its animations (all of them, as the CLI plays them) and flattened, as every render
// does next; any step may refuse the input with a baryon::Error, nothing else may happen.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.h"
#include "fuzz_support.h"
#include "fuzz_targets.h"
#include "scenegraph/animation.h"
#include "scenegraph/flatten.h"
#include "scenegraph/io/load.h"

int baryon::fuzz::scene_file_input(const char* extension, const std::uint8_t* data,
                                   std::size_t size) {
    const auto& dir = baryon::fuzz::scratch();
    const auto file = dir.write(std::string("input") + extension,
                                std::string_view(reinterpret_cast<const char*>(data), size));
    std::vector<std::string> warnings;
    try {
        baryon::scene::Scene scene = baryon::scene::load_scene(file, {}, &warnings);
        baryon::scene::animate(scene, {}, baryon::scene::animation_duration(scene, {}) / 2);
        const baryon::scene::Flattened flat = baryon::scene::flatten(scene);
        baryon::raster::validate(flat.soup);
    } catch (const baryon::Error&) {
        // A clear refusal is a correct answer to a broken file.
    }
    return 0;
}

#ifndef BARYON_FUZZ_NO_MAIN
#ifndef BARYON_FUZZ_EXTENSION
#error "BARYON_FUZZ_EXTENSION must name the scene file's extension"
#endif
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    return baryon::fuzz::scene_file_input(BARYON_FUZZ_EXTENSION, data, size);
}
#endif
