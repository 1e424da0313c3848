// The animated WebP writer: each frame goes to libwebp's WebPAnimEncoder as it comes (which
// keeps only what differs from the frame before), lossless, so the file holds the rendered
// pixels exactly, as the PNG frames do; rendered pictures (flat backgrounds, smooth shading)
// compress well that way.
#include <webp/encode.h>
#include <webp/mux.h>

#include <cmath>
#include <string>

#include "core/error.h"
#include "core/output_file.h"
#include "raster/detail/animated_writers.h"

namespace baryon::raster::detail {

namespace {

// WebP's own limit on a side.
constexpr int kMaxWebpDimension = 16383;
// The effort of the lossless encoder, 0 (fastest) to 9 (smallest).
constexpr int kLosslessLevel = 3;

class WebpWriter final : public AnimatedImageWriter {
  public:
    WebpWriter(const std::filesystem::path& path, const AnimationTiming& timing)
        : file_(path), fps_(timing.fps) {}
    ~WebpWriter() override {
        if (encoder_) WebPAnimEncoderDelete(encoder_);
    }

    void add(const Image& frame) override {
        check_frame_size(file_.path(), frame, width_, height_);
        if (!encoder_) open();
        WebPConfig config;
        if (!WebPConfigInit(&config) || !WebPConfigLosslessPreset(&config, kLosslessLevel))
            fail("the encoder's settings");
        WebPPicture picture;
        if (!WebPPictureInit(&picture)) fail("the encoder's picture");
        picture.width = width_;
        picture.height = height_;
        picture.use_argb = 1;
        struct Free {
            WebPPicture* p;
            ~Free() { WebPPictureFree(p); }
        } free_picture{&picture};
        if (!WebPPictureImportRGB(&picture, frame.pixels.data(), width_ * 3)) fail("out of memory");
        if (!WebPAnimEncoderAdd(encoder_, &picture, timestamp(frames_), &config))
            fail(WebPAnimEncoderGetError(encoder_));
        ++frames_;
    }

    void commit() override {
        if (frames_ == 0) throw Error(file_.path().string() + ": an animation without frames");
        // The last frame lasts until the end time given with the empty frame.
        if (!WebPAnimEncoderAdd(encoder_, nullptr, timestamp(frames_), nullptr))
            fail(WebPAnimEncoderGetError(encoder_));
        WebPData data;
        WebPDataInit(&data);
        struct Clear {
            WebPData* d;
            ~Clear() { WebPDataClear(d); }
        } clear{&data};
        if (!WebPAnimEncoderAssemble(encoder_, &data)) fail(WebPAnimEncoderGetError(encoder_));
        file_.append(std::span<const std::uint8_t>(data.bytes, data.size));
        file_.commit();
    }

  private:
    [[noreturn]] void fail(const std::string& what) const {
        throw Error(file_.path().string() + ": WebP encoding failed: " + what);
    }

    void open() {
        if (width_ > kMaxWebpDimension || height_ > kMaxWebpDimension)
            throw Error(file_.path().string() + ": WebP images are at most " +
                        std::to_string(kMaxWebpDimension) + " pixels a side");
        WebPAnimEncoderOptions options;
        if (!WebPAnimEncoderOptionsInit(&options)) fail("the encoder's version");
        options.anim_params.loop_count = 0;  // forever
        encoder_ = WebPAnimEncoderNew(width_, height_, &options);
        if (!encoder_) fail("out of memory");
    }

    // Frame n starts at n / fps seconds, in the milliseconds WebP counts in.
    int timestamp(long frame) const {
        const double ms = std::round(double(frame) * 1000.0 / fps_);
        if (!(ms < 2147483647.0))
            throw Error(file_.path().string() + ": the animation is longer than WebP can time");
        return int(ms);
    }

    OutputFile file_;
    double fps_;
    WebPAnimEncoder* encoder_ = nullptr;
    int width_ = 0, height_ = 0;
    long frames_ = 0;
};

}  // namespace

std::unique_ptr<AnimatedImageWriter> make_webp_writer(const std::filesystem::path& path,
                                                      const AnimationTiming& timing) {
    return std::make_unique<WebpWriter>(path, timing);
}

}  // namespace baryon::raster::detail
