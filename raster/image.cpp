#include "raster/image.h"

#include <stb_image.h>
#include <stb_image_write.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>
#include <string>
#include <system_error>

#include "raster/error.h"
#include "raster/render_options.h"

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

Image decode_png(std::span<const std::uint8_t> bytes, const std::string& where) {
    // stb_image takes the length as an int.
    if (bytes.size() > std::size_t(std::numeric_limits<int>::max()))
        throw Error(where + ": cannot read image: the file is larger than 2 GiB");
    const int length = static_cast<int>(bytes.size());
    // The size from the header first, so that a file claiming a huge image is refused before
    // stb_image allocates for it.
    int w = 0, h = 0, channels = 0;
    if (!stbi_info_from_memory(bytes.data(), length, &w, &h, &channels))
        throw Error(where + ": cannot read image: " + stbi_failure_reason());
    if (w <= 0 || h <= 0 || w > kMaxImageDimension || h > kMaxImageDimension)
        throw Error(where + ": cannot read image: its size " + std::to_string(w) + "x" +
                    std::to_string(h) + " is outside 1.." + std::to_string(kMaxImageDimension) +
                    " in width or height");
    unsigned char* data = stbi_load_from_memory(bytes.data(), length, &w, &h, &channels, 3);
    if (!data) throw Error(where + ": cannot read image: " + stbi_failure_reason());
    // The decoder's own size, checked again: the header pass and the decoder are separate code.
    if (w <= 0 || h <= 0 || w > kMaxImageDimension || h > kMaxImageDimension) {
        stbi_image_free(data);
        throw Error(where + ": cannot read image: the decoder reports a size of " +
                    std::to_string(w) + "x" + std::to_string(h));
    }
    Image image(w, h);
    std::memcpy(image.pixels.data(), data, image.pixels.size());
    stbi_image_free(data);
    return image;
}

Image read_png(const std::filesystem::path& path) {
    const std::string where = path.string();
    std::error_code ec;
    const std::filesystem::file_status status = std::filesystem::status(path, ec);
    if (status.type() == std::filesystem::file_type::not_found)
        throw Error(where + ": cannot read image: no such file");
    if (std::filesystem::is_directory(status))
        throw Error(where + ": cannot read image: it is a directory");
    // A pipe or a device could block or never end; images are files.
    if (!std::filesystem::is_regular_file(status))
        throw Error(where + ": cannot read image: not a regular file");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(where + ": cannot read image: " + std::strerror(errno));
    const std::vector<std::uint8_t> bytes{std::istreambuf_iterator<char>(in),
                                          std::istreambuf_iterator<char>()};
    if (in.bad()) throw Error(where + ": cannot read image: read error");
    return decode_png(bytes, where);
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
