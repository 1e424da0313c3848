// The fuzz targets as plain functions: each tests/fuzz/fuzz_*.cpp defines one and, unless
// BARYON_FUZZ_NO_MAIN is defined, libFuzzer's entry point calling it. The regression tests
// (tests/test_fuzz_regressions.cpp) call the same functions on every input that ever failed.
// Each returns 0; a finding is a crash, a hang, or a sanitizer report, never a return value.
#pragma once

#include <cstddef>
#include <cstdint>

namespace baryon::fuzz {

// The input as a scene file with this extension (".obj", ".gltf", ".glb", ".json"), loaded
// by load_scene() and flattened.
int scene_file_input(const char* extension, const std::uint8_t* data, std::size_t size);
// The first byte a threshold, the rest an image file, read and compared as `baryon compare`.
int png_input(const std::uint8_t* data, std::size_t size);
// A triangle soup, camera, lights and options, rendered by the rasterizer.
int rasterizer_input(const std::uint8_t* data, std::size_t size);
// A small scene graph, flattened, ray cast, rendered by both renderers and cross-checked.
int raycast_input(const std::uint8_t* data, std::size_t size);
// Two bytes choosing a sampler, then an image file, loaded by TextureCache::load_bytes() and
// sampled by sample() and sample8().
int texture_input(const std::uint8_t* data, std::size_t size);

}  // namespace baryon::fuzz
