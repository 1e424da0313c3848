#include "raster/caption.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "raster/render_options.h"

namespace baryon::raster {

namespace {

// Room above the first and below the last line, as a fraction of the text size.
constexpr float kPadding = 0.45f;

std::vector<std::string> lines_for(const Image& image, const std::string& text, const Font& font,
                                   const CaptionStyle& style) {
    const float px = style.text.pixel_height;
    return font.wrap(text, px, std::max(1.0f, float(image.width) - 2.0f * kPadding * px));
}

}  // namespace

float default_text_height(int image_height) {
    return std::max(12.0f, std::round(float(image_height) / 36.0f));
}

int caption_strip_height(const Font& font, float pixel_height, int lines) {
    return int(std::ceil(2.0f * kPadding * pixel_height +
                         float(std::max(lines, 1)) * font.line_spacing(pixel_height)));
}

Image add_caption(const Image& image, const std::string& text, const Font& font,
                  const CaptionStyle& style, int min_lines) {
    const std::vector<std::string> lines = lines_for(image, text, font, style);
    const float px = style.text.pixel_height;
    const int strip =
        caption_strip_height(font, px, std::max(int(lines.size()), std::max(min_lines, 1)));
    if (std::int64_t(image.height) + strip > kMaxImageDimension)
        throw Error("caption: the image with its caption would be " +
                    std::to_string(std::int64_t(image.height) + strip) +
                    " pixels tall, more than the limit of " + std::to_string(kMaxImageDimension));
    Image out(image.width, image.height + strip);
    out.encoding = image.encoding;
    std::copy(image.pixels.begin(), image.pixels.end(), out.pixels.begin());
    // The strip and its text are set for people to read: display values, the same bytes on an
    // sRGB and on a linear image (see display_byte()).
    std::uint8_t background[3];
    for (int c = 0; c < 3; ++c) background[c] = display_byte(style.background[c]);
    for (int y = image.height; y < out.height; ++y)
        for (int x = 0; x < out.width; ++x) std::copy_n(background, 3, out.at(x, y));
    float baseline = float(image.height) + kPadding * px + font.ascent(px);
    for (const std::string& line : lines) {
        const float x = std::round(0.5f * (float(image.width) - font.line_width(line, px)));
        font.draw(out, std::max(x, 0.0f), std::round(baseline), line, style.text);
        baseline += font.line_spacing(px);
    }
    return out;
}

std::vector<Image> add_captions(const std::vector<Image>& images,
                                const std::vector<std::string>& captions, const Font& font,
                                const CaptionStyle& style) {
    int lines = 1;
    for (std::size_t i = 0; i < images.size() && i < captions.size(); ++i)
        lines = std::max(lines, int(lines_for(images[i], captions[i], font, style).size()));
    std::vector<Image> out;
    out.reserve(images.size());
    for (std::size_t i = 0; i < images.size(); ++i)
        out.push_back(add_caption(images[i], i < captions.size() ? captions[i] : std::string(),
                                  font, style, lines));
    return out;
}

}  // namespace baryon::raster
