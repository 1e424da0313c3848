// Captions: a strip below an image holding a line or more of text, centred and wrapped to the
// image's width, so a picture for a slide says what it shows without covering any of it. Several
// images captioned together get strips of one height, so they still compose into panels.
#pragma once

#include <string>
#include <vector>

#include "raster/image.h"
#include "raster/text.h"

namespace baryon::raster {

struct CaptionStyle {
    TextStyle text;                             // pixel_height sets the size
    glm::vec3 background{0.06f, 0.06f, 0.07f};  // the strip's colour
};

// The text size that reads on an image of this height: about 1/36 of it, at least 12 pixels.
float default_text_height(int image_height);

// The height of a strip holding `lines` lines.
int caption_strip_height(const Font& font, float pixel_height, int lines);

// `image` with a strip below it holding `text`, wrapped to the image's width; the strip is at
// least `min_lines` lines tall. Throws baryon::Error when the result would be taller than
// kMaxImageDimension.
Image add_caption(const Image& image, const std::string& text, const Font& font,
                  const CaptionStyle& style, int min_lines = 1);

// Each image with its caption (images without one get an empty strip), all strips as tall as
// the longest caption needs. `captions` may be shorter than `images`.
std::vector<Image> add_captions(const std::vector<Image>& images,
                                const std::vector<std::string>& captions, const Font& font,
                                const CaptionStyle& style);

}  // namespace baryon::raster
