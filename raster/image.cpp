#include "raster/image.h"

#include <stb_image.h>
#include <stb_image_write.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <system_error>

#include "raster/error.h"

namespace baryon::raster {

std::vector<std::uint8_t> encode_png(const Image& image) {
    std::vector<std::uint8_t> bytes;
    if (image.width <= 0 || image.height <= 0) throw Error("cannot encode an empty image as PNG");
    const auto append = [](void* context, void* data, int size) {
        auto* out = static_cast<std::vector<std::uint8_t>*>(context);
        const auto* p = static_cast<const std::uint8_t*>(data);
        out->insert(out->end(), p, p + size);
    };
    if (!stbi_write_png_to_func(append, &bytes, image.width, image.height, 3, image.pixels.data(),
                                image.width * 3))
        throw Error("PNG encoding failed");
    return bytes;
}

Image read_png(const std::filesystem::path& path) {
    int w = 0, h = 0, channels = 0;
    unsigned char* data = stbi_load(path.c_str(), &w, &h, &channels, 3);
    if (!data) throw Error(path.string() + ": cannot read image: " + stbi_failure_reason());
    Image image(w, h);
    std::memcpy(image.pixels.data(), data, image.pixels.size());
    stbi_image_free(data);
    return image;
}

void write_png(const Image& image, const std::filesystem::path& path) {
    const std::vector<std::uint8_t> bytes = encode_png(image);
    std::filesystem::path dir = path.parent_path();
    if (dir.empty()) dir = ".";
    std::error_code ec;
    if (!std::filesystem::is_directory(dir, ec))
        throw Error(path.string() + ": folder " + dir.string() + " does not exist");

    std::random_device entropy;
    // A hidden name beside the target, so the rename stays within one file system.
    std::string name = path.filename().string();
    name.insert(name.begin(), '.');
    name += '.' + std::to_string(entropy()) + ".tmp";
    const std::filesystem::path temp = dir / name;
    std::FILE* f = std::fopen(temp.c_str(), "wbx");
    if (!f) throw Error(path.string() + ": cannot write: " + std::strerror(errno));
    const bool written = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
    const bool closed = std::fclose(f) == 0;
    if (!written || !closed) {
        const int saved = errno;
        std::filesystem::remove(temp, ec);
        throw Error(path.string() + ": cannot write: " + std::strerror(saved));
    }
    std::filesystem::rename(temp, path, ec);
    if (ec) {
        std::error_code ignored;
        std::filesystem::remove(temp, ignored);
        throw Error(path.string() + ": cannot write: " + ec.message());
    }
}

}  // namespace baryon::raster
