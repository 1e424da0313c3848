// What every libFuzzer target of Baryon shares: a scratch folder of its own, in which the
// loaders' input is written as a file (they read by path and look for .mtl, .bin and mesh files
// beside it), and the few neighbouring files that the seed corpus refers to, so that fuzzing
// reaches the code that follows a reference. Inputs may still name files elsewhere; the loaders
// only ever read regular files, and never write.
#pragma once

#include <unistd.h>

#include <atomic>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

namespace baryon::fuzz {

class ScratchDir {
  public:
    ScratchDir() {
        static std::atomic<unsigned> counter{0};
        path_ = std::filesystem::temp_directory_path() /
                ("baryon_fuzz_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
        std::filesystem::remove_all(path_);
        std::filesystem::create_directories(path_);
        write_neighbours();
    }
    ~ScratchDir() {
        std::error_code ignored;
        std::filesystem::remove_all(path_, ignored);
    }
    ScratchDir(const ScratchDir&) = delete;
    ScratchDir& operator=(const ScratchDir&) = delete;

    const std::filesystem::path& path() const { return path_; }

    // Writes the bytes to `name` in the folder, replacing what was there.
    std::filesystem::path write(const std::string& name, std::string_view bytes) const {
        const std::filesystem::path file = path_ / name;
        std::ofstream out(file, std::ios::binary | std::ios::trunc);
        out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
        out.close();
        if (!out) std::abort();  // the harness itself is broken, not the input
        return file;
    }

  private:
    // The files the seeds name: a material library, a buffer of one triangle (three float
    // positions, then three 16-bit indices and two bytes of padding), and one mesh of each
    // format a JSON scene may include.
    void write_neighbours() const {
        write("m.mtl", "newmtl red\nKd 1 0 0\nKs 0.5 0.5 0.5\nNs 10\nnewmtl blue\nKd 0 0 1\n");
        const float positions[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
        const std::uint16_t indices[4] = {0, 1, 2, 0};
        std::string buffer(reinterpret_cast<const char*>(positions), sizeof positions);
        buffer.append(reinterpret_cast<const char*>(indices), sizeof indices);
        write("tri.bin", buffer);
        write("mesh.obj", "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl red\nf 1 2 3\n");
        write("mesh.gltf",
              R"({"asset":{"version":"2.0"},"buffers":[{"uri":"tri.bin","byteLength":44}],)"
              R"("bufferViews":[{"buffer":0,"byteLength":36},)"
              R"({"buffer":0,"byteOffset":36,"byteLength":6}],)"
              R"("accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3"},)"
              R"({"bufferView":1,"componentType":5123,"count":3,"type":"SCALAR"}],)"
              R"("meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1}]}],)"
              R"("nodes":[{"mesh":0}],"scenes":[{"nodes":[0]}]})");
        write("inner.json", R"({"baryon":1,"meshes":{"box":{"cube":{"size":1}}},)"
                            R"("nodes":[{"name":"b","mesh":"box"}]})");
    }

    std::filesystem::path path_;
};

// One folder per process, made on first use and removed at exit.
inline const ScratchDir& scratch() {
    static const ScratchDir dir;
    return dir;
}

}  // namespace baryon::fuzz
