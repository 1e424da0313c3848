// Animated GIFs and WebPs read back for the tests: giflib's DGifSlurp for a GIF's frames, delays
// and loop count, libwebp's WebPAnimDecoder for a WebP's frames (RGBA) and their end times.
#pragma once

#include <doctest/doctest.h>
#include <gif_lib.h>
#include <webp/demux.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <string>
#include <vector>

namespace baryon::test {

inline std::string file_bytes(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

struct GifFile {
    GifFileType* gif = nullptr;
    explicit GifFile(const std::filesystem::path& path) {
        int error = 0;
        gif = DGifOpenFileName(path.c_str(), &error);
        REQUIRE(gif != nullptr);
        REQUIRE(DGifSlurp(gif) == GIF_OK);
    }
    ~GifFile() { DGifCloseFile(gif, nullptr); }

    int delay(int frame) const {
        GraphicsControlBlock control{};
        REQUIRE(DGifSavedExtensionToGCB(gif, frame, &control) == GIF_OK);
        return control.DelayTime;
    }
    // The picture on screen after `frame`: every frame up to it drawn over the ones before at
    // its place, its transparent pixels leaving what was there (all frames keep the last).
    std::vector<GifColorType> composite(int frame) const {
        std::vector<GifColorType> screen(std::size_t(gif->SWidth) * gif->SHeight);
        for (int f = 0; f <= frame; ++f) {
            const SavedImage& image = gif->SavedImages[f];
            const GifImageDesc& d = image.ImageDesc;
            const ColorMapObject* map = d.ColorMap ? d.ColorMap : gif->SColorMap;
            GraphicsControlBlock control{};
            REQUIRE(DGifSavedExtensionToGCB(gif, f, &control) == GIF_OK);
            for (int y = 0; y < d.Height; ++y)
                for (int x = 0; x < d.Width; ++x) {
                    const int index = image.RasterBits[y * d.Width + x];
                    if (index == control.TransparentColor) continue;
                    REQUIRE(index < map->ColorCount);
                    screen[std::size_t(d.Top + y) * gif->SWidth + std::size_t(d.Left + x)] =
                        map->Colors[index];
                }
        }
        return screen;
    }
    const GifImageDesc& desc(int frame) const { return gif->SavedImages[frame].ImageDesc; }
    // The NETSCAPE2.0 extension's loop count, when the first frame carries it.
    std::optional<int> loop_count() const {
        const SavedImage& first = gif->SavedImages[0];
        for (int i = 0; i + 1 < first.ExtensionBlockCount; ++i) {
            const ExtensionBlock& b = first.ExtensionBlocks[i];
            if (b.Function == APPLICATION_EXT_FUNC_CODE && b.ByteCount == 11 &&
                std::string(reinterpret_cast<char*>(b.Bytes), 11) == "NETSCAPE2.0") {
                const ExtensionBlock& data = first.ExtensionBlocks[i + 1];
                if (data.ByteCount == 3 && data.Bytes[0] == 1)
                    return data.Bytes[1] | (data.Bytes[2] << 8);
            }
        }
        return std::nullopt;
    }
};

struct WebpFrames {
    int width = 0, height = 0, loop_count = -1;
    std::vector<std::vector<std::uint8_t>> rgba;
    std::vector<int> timestamps;  // each frame's end, ms
};

inline WebpFrames decode_webp(const std::filesystem::path& path) {
    const std::string bytes = file_bytes(path);
    WebPData data{reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()};
    WebPAnimDecoderOptions options;
    REQUIRE(WebPAnimDecoderOptionsInit(&options));
    options.color_mode = MODE_RGBA;
    WebPAnimDecoder* decoder = WebPAnimDecoderNew(&data, &options);
    REQUIRE(decoder != nullptr);
    WebPAnimInfo info;
    REQUIRE(WebPAnimDecoderGetInfo(decoder, &info));
    WebpFrames out;
    out.width = int(info.canvas_width);
    out.height = int(info.canvas_height);
    out.loop_count = int(info.loop_count);
    while (WebPAnimDecoderHasMoreFrames(decoder)) {
        std::uint8_t* pixels = nullptr;
        int timestamp = 0;
        REQUIRE(WebPAnimDecoderGetNext(decoder, &pixels, &timestamp));
        out.rgba.emplace_back(pixels, pixels + std::size_t(out.width) * out.height * 4);
        out.timestamps.push_back(timestamp);
    }
    WebPAnimDecoderDelete(decoder);
    return out;
}

}  // namespace baryon::test
