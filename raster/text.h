// Text in a real font: a TrueType file (DejaVu Sans from Debian's fonts-dejavu-core by default)
// read with stb_truetype, and lines of UTF-8 drawn anti-aliased into an image with a dark halo,
// so that they read over any colour. Used by captions (raster/caption.h) and by the labels of
// overlays (raster/overlay.h).
#pragma once

#include <filesystem>
#include <glm/vec3.hpp>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "raster/image.h"

namespace baryon::raster {

// Where find_font() looks, in order: the paths Debian, Fedora, Arch and others install DejaVu
// Sans to.
const std::vector<std::filesystem::path>& standard_font_paths();

// `override` when given (it must exist), else the first of standard_font_paths() that exists.
// Throws baryon::Error saying what was searched and which package provides the font.
std::filesystem::path find_font(const std::optional<std::filesystem::path>& override);

struct TextStyle {
    float pixel_height = 16.0f;  // from the top of the ascender to the bottom of descenders
    glm::vec3 color{1.0f};
    glm::vec3 halo_color{0.0f};
    float halo_radius = 1.5f;  // pixels around every glyph, fading out over one more pixel
    float halo_opacity = 0.85f;
};

class Font {
  public:
    // Reads a TrueType (.ttf) file. Throws baryon::Error naming the path when it cannot be read,
    // is larger than 64 MiB, or is not a font stb_truetype can use. stb_truetype does not
    // defend against hostile font files: use fonts from the system or a trusted source.
    static Font load(const std::filesystem::path& path);
    ~Font();
    Font(Font&&) noexcept;
    Font& operator=(Font&&) noexcept;

    // The width of one line of `text` (UTF-8; invalid bytes read as U+FFFD) in pixels.
    float line_width(std::string_view text, float pixel_height) const;
    // Distance from the top of a line to its baseline, and from one baseline to the next.
    float ascent(float pixel_height) const;
    float line_spacing(float pixel_height) const;

    // Draws one line with its left end at x and its baseline at y (image pixels, fractional x
    // allowed): the halo first, then the glyphs, both coverage-weighted. Clipped to the image.
    void draw(Image& image, float x, float baseline_y, std::string_view text,
              const TextStyle& style) const;

    // `text` broken at spaces into lines no wider than `max_width` pixels (a word longer than
    // that is broken between characters). Never empty: "" gives one empty line.
    std::vector<std::string> wrap(std::string_view text, float pixel_height, float max_width) const;

  private:
    struct Impl;
    explicit Font(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> impl_;
};

}  // namespace baryon::raster
