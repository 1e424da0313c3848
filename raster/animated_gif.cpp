// The animated GIF writer. One palette serves the whole animation: libimagequant builds it from
// a histogram of every frame, so a colour that stays on screen keeps its palette entry from
// frame to frame and the picture does not flicker as per-frame palettes make it do. The price is
// that the frames are kept (as RGB) until commit(), within the memory limit.
#include <gif_lib.h>
#include <libimagequant.h>

#include <algorithm>
#include <cstring>
#include <vector>

#include "core/error.h"
#include "core/memory.h"
#include "core/output_file.h"
#include "raster/detail/animated_writers.h"

namespace baryon::raster::detail {

namespace {

// Owners of the C libraries' objects, so that every exit frees them.
template <class T, void (*Free)(T*)>
struct Owned {
    T* p = nullptr;
    Owned(T* owned = nullptr) : p(owned) {}  // NOLINT: made from what a C function returns
    Owned(const Owned&) = delete;
    Owned& operator=(const Owned&) = delete;
    ~Owned() {
        if (p) Free(p);
    }
};
using LiqHistogram = Owned<liq_histogram, liq_histogram_destroy>;
using LiqImage = Owned<liq_image, liq_image_destroy>;
using LiqResult = Owned<liq_result, liq_result_destroy>;
using GifColorMap = Owned<ColorMapObject, GifFreeMapObject>;
struct LiqAttr : Owned<liq_attr, liq_attr_destroy> {
    LiqAttr() : Owned(liq_attr_create()) {}
};

int append_to_vector(GifFileType* gif, const GifByteType* bytes, int n) {
    auto* out = static_cast<std::vector<std::uint8_t>*>(gif->UserData);
    out->insert(out->end(), bytes, bytes + n);
    return n;
}

// A GIF colour table holds a power of two of entries, at least 2: the palette padded with black,
// with at least one entry to spare, index palette.count, for the transparent pixels.
ColorMapObject* color_map(const liq_palette& palette) {
    int size = 2;
    while (size < int(palette.count) + 1) size *= 2;
    std::vector<GifColorType> colors(std::size_t(size), GifColorType{0, 0, 0});
    for (unsigned i = 0; i < palette.count; ++i)
        colors[i] = {palette.entries[i].r, palette.entries[i].g, palette.entries[i].b};
    return GifMakeMapObject(size, colors.data());
}

// The part of a frame that is written.
struct Rect {
    int x = 0, y = 0, width = 0, height = 0;
};

// The smallest rectangle holding every pixel whose index differs from the picture shown; one
// pixel (left transparent) when none does, so that the frame still takes its time.
Rect changed_rect(const std::vector<std::uint8_t>& now, const std::vector<std::uint8_t>& shown,
                  int width, int height) {
    int x0 = width, y0 = height, x1 = -1, y1 = -1;
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const std::size_t i = std::size_t(y) * std::size_t(width) + std::size_t(x);
            if (now[i] == shown[i]) continue;
            x0 = std::min(x0, x);
            x1 = std::max(x1, x);
            y0 = std::min(y0, y);
            y1 = std::max(y1, y);
        }
    if (x1 < 0) return Rect{0, 0, 1, 1};
    return Rect{x0, y0, x1 - x0 + 1, y1 - y0 + 1};
}

bool same_palette(const liq_palette& a, const liq_palette& b) {
    return a.count == b.count &&
           std::memcmp(a.entries, b.entries, sizeof(liq_color) * a.count) == 0;
}

class GifWriter final : public AnimatedImageWriter {
  public:
    GifWriter(const std::filesystem::path& path, const AnimationTiming& timing,
              std::uint64_t memory_limit)
        : file_(path), delay_(gif_delay_centiseconds(timing.fps)), memory_limit_(memory_limit) {}

    void add(const Image& frame) override {
        check_frame_size(file_.path(), frame, width_, height_);
        // GIF sizes are 16-bit.
        if (width_ > 65535 || height_ > 65535)
            throw Error(file_.path().string() + ": GIF images are at most 65535 pixels a side");
        const std::uint64_t kept = std::uint64_t(frames_.size() + 1) * frame.pixels.size();
        if (kept > memory_limit_)
            throw Error(file_.path().string() + ": " + std::to_string(frames_.size() + 1) +
                        " frames of " + std::to_string(width_) + "x" + std::to_string(height_) +
                        " need " + format_bytes(kept) +
                        " until the GIF's one palette is chosen, more than the memory limit of " +
                        format_bytes(memory_limit_) +
                        " (--memory-limit; or write .webp or a PNG sequence, which keep none)");
        frames_.emplace_back(frame.pixels.begin(), frame.pixels.end());
    }

    void commit() override {
        if (frames_.empty()) throw Error(file_.path().string() + ": an animation without frames");
        const std::vector<std::uint8_t> bytes = encode();
        file_.append(bytes);
        file_.commit();
    }

  private:
    void fail(const std::string& what) const {
        throw Error(file_.path().string() + ": GIF encoding failed: " + what);
    }

    std::vector<std::uint8_t> rgba(const std::vector<std::uint8_t>& rgb) const {
        std::vector<std::uint8_t> out(rgb.size() / 3 * 4, 255);
        for (std::size_t i = 0, j = 0; i < rgb.size(); i += 3, j += 4)
            std::copy_n(&rgb[i], 3, &out[j]);
        return out;
    }

    // The one palette, from the histogram of every frame.
    void quantize(LiqAttr& attr, LiqResult& result) const {
        LiqHistogram histogram{liq_histogram_create(attr.p)};
        for (const std::vector<std::uint8_t>& frame : frames_) {
            std::vector<std::uint8_t> pixels = rgba(frame);
            LiqImage image{liq_image_create_rgba(attr.p, pixels.data(), width_, height_, 0)};
            if (!image.p || liq_histogram_add_image(histogram.p, attr.p, image.p) != LIQ_OK)
                fail("the colour histogram");
        }
        if (liq_histogram_quantize(histogram.p, attr.p, &result.p) != LIQ_OK) fail("no palette");
        liq_set_dithering_level(result.p, 1.0f);
    }

    void put_loop_forever(GifFileType* gif) const {
        // The NETSCAPE2.0 application extension: loop count 0 plays forever.
        static const GifByteType kNetscape[] = "NETSCAPE2.0";
        static const GifByteType kLoop[] = {1, 0, 0};
        if (EGifPutExtensionLeader(gif, APPLICATION_EXT_FUNC_CODE) == GIF_ERROR ||
            EGifPutExtensionBlock(gif, 11, kNetscape) == GIF_ERROR ||
            EGifPutExtensionBlock(gif, 3, kLoop) == GIF_ERROR ||
            EGifPutExtensionTrailer(gif) == GIF_ERROR)
            fail(GifErrorString(gif->Error));
    }

    // One frame. With `shown` (the indices on screen, in the same palette), only the rectangle
    // that changed is written and its unchanged pixels are transparent (index `transparent`),
    // the frame drawn over the one before: a still background costs nothing after the first
    // frame. Without, the whole frame.
    void put_frame(GifFileType* gif, const std::vector<std::uint8_t>& indices,
                   const std::vector<std::uint8_t>* shown, int transparent,
                   ColorMapObject* local) const {
        const Rect r =
            shown ? changed_rect(indices, *shown, width_, height_) : Rect{0, 0, width_, height_};
        GraphicsControlBlock control{};
        control.DisposalMode = DISPOSE_DO_NOT;
        control.DelayTime = delay_;
        control.TransparentColor = shown ? transparent : NO_TRANSPARENT_COLOR;
        GifByteType extension[4];
        EGifGCBToExtension(&control, extension);
        if (EGifPutExtension(gif, GRAPHICS_EXT_FUNC_CODE, 4, extension) == GIF_ERROR ||
            EGifPutImageDesc(gif, r.x, r.y, r.width, r.height, false, local) == GIF_ERROR)
            fail(GifErrorString(gif->Error));
        std::vector<GifPixelType> row(std::size_t(r.width));
        for (int y = r.y; y < r.y + r.height; ++y) {
            const std::size_t start = std::size_t(y) * std::size_t(width_) + std::size_t(r.x);
            for (std::size_t x = 0; x < row.size(); ++x)
                row[x] = shown && indices[start + x] == (*shown)[start + x]
                             ? GifPixelType(transparent)
                             : indices[start + x];
            if (EGifPutLine(gif, row.data(), r.width) == GIF_ERROR)
                fail(GifErrorString(gif->Error));
        }
    }

    std::vector<std::uint8_t> encode() const {
        LiqAttr attr;
        if (!attr.p) fail("out of memory");
        liq_set_max_colors(attr.p, 255);  // one index left for the transparent pixels
        LiqResult result;
        quantize(attr, result);
        std::vector<std::uint8_t> bytes;
        int error = 0;
        GifFileType* gif = EGifOpen(&bytes, append_to_vector, &error);
        if (!gif) fail(GifErrorString(error));
        struct Closer {
            GifFileType* gif;
            ~Closer() {
                if (gif) EGifCloseFile(gif, nullptr);
            }
        } closer{gif};
        EGifSetGifVersion(gif, true);
        std::vector<std::uint8_t> indices(std::size_t(width_) * std::size_t(height_));
        std::vector<std::uint8_t> shown;  // on screen after the last frame, in `global`'s indices
        liq_palette global{};
        GifColorMap global_map{nullptr};
        for (std::size_t i = 0; i < frames_.size(); ++i) {
            std::vector<std::uint8_t> pixels = rgba(frames_[i]);
            LiqImage image{liq_image_create_rgba(attr.p, pixels.data(), width_, height_, 0)};
            if (!image.p || liq_write_remapped_image(result.p, image.p, indices.data(),
                                                     indices.size()) != LIQ_OK)
                fail("remapping frame " + std::to_string(i));
            // Remapping may refine the palette; a frame whose palette came out other than the
            // first one's carries its own (the GIF's global one is the first frame's).
            const liq_palette& palette = *liq_get_palette(result.p);
            if (i == 0) {
                global = palette;
                global_map.p = color_map(global);
                if (EGifPutScreenDesc(gif, width_, height_, 8, 0, global_map.p) == GIF_ERROR)
                    fail(GifErrorString(gif->Error));
                put_loop_forever(gif);
            }
            const bool in_global = same_palette(palette, global);
            GifColorMap local{in_global ? nullptr : color_map(palette)};
            put_frame(gif, indices, in_global && !shown.empty() ? &shown : nullptr,
                      int(global.count), local.p);
            // A frame in a palette of its own leaves nothing to compare the next one with.
            if (in_global)
                shown = indices;
            else
                shown.clear();
        }
        closer.gif = nullptr;
        if (EGifCloseFile(gif, &error) == GIF_ERROR) fail(GifErrorString(error));
        return bytes;
    }

    OutputFile file_;
    int delay_;
    std::uint64_t memory_limit_;
    int width_ = 0, height_ = 0;
    std::vector<std::vector<std::uint8_t>> frames_;
};

}  // namespace

std::unique_ptr<AnimatedImageWriter> make_gif_writer(const std::filesystem::path& path,
                                                     const AnimationTiming& timing,
                                                     std::uint64_t memory_limit) {
    return std::make_unique<GifWriter>(path, timing, memory_limit);
}

}  // namespace baryon::raster::detail
