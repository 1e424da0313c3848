#include "raster/panels.h"

#include <stb_easy_font.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/error.h"

namespace baryon::raster {

namespace {

// Labels, their backing and the border are display values blended with the bytes as they stand,
// in either encoding, so that a label looks the same on every panel (see display_byte()).
void fill_rect(Image& image, int x0, int y0, int x1, int y1, const glm::vec3& color,
               float opacity) {
    x0 = std::max(x0, 0);
    y0 = std::max(y0, 0);
    x1 = std::min(x1, image.width);
    y1 = std::min(y1, image.height);
    for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x) {
            std::uint8_t* p = image.at(x, y);
            for (int c = 0; c < 3; ++c)
                p[c] = display_byte(float(p[c]) / 255.0f * (1.0f - opacity) + color[c] * opacity);
        }
}

// stb_easy_font's vertex: position, an unused z, and a colour we ignore.
struct FontVertex {
    float x, y, z;
    unsigned char color[4];
};

// Twice the font's size, or its own size when some label would not fit on its panel that way (a
// long "normal-transform=inverse-transpose" on a narrow panel): one size for all, so that the
// panels read alike.
int label_scale(const std::vector<std::string>& labels, int panel_width) {
    for (const std::string& text : labels) {
        std::vector<char> chars(text.begin(), text.end());
        chars.push_back('\0');
        if (4 + 2 * stb_easy_font_width(chars.data()) + 8 > panel_width) return 1;
    }
    return 2;
}

}  // namespace

void draw_label(Image& image, int x, int y, const std::string& text, int scale,
                const glm::vec3& color) {
    if (text.empty() || scale < 1) return;
    std::vector<char> chars(text.begin(), text.end());
    chars.push_back('\0');
    // About 270 bytes per character, by stb_easy_font's own estimate; give it room.
    std::vector<FontVertex> quads(chars.size() * 64);
    const int count = stb_easy_font_print(0, 0, chars.data(), nullptr, quads.data(),
                                          int(quads.size() * sizeof(FontVertex)));
    const int width = stb_easy_font_width(chars.data()),
              height = stb_easy_font_height(chars.data());
    const int pad = 2 * scale;
    fill_rect(image, x, y, x + width * scale + 2 * pad, y + height * scale + pad, glm::vec3(0.0f),
              0.6f);
    for (int q = 0; q < count; ++q) {
        const FontVertex* v = &quads[std::size_t(q) * 4];
        // Each quad is axis-aligned: corners 0 and 2 are opposite.
        const int qx0 = x + pad + int(std::lround(std::min(v[0].x, v[2].x) * scale));
        const int qy0 = y + pad + int(std::lround(std::min(v[0].y, v[2].y) * scale));
        const int qx1 = x + pad + int(std::lround(std::max(v[0].x, v[2].x) * scale));
        const int qy1 = y + pad + int(std::lround(std::max(v[0].y, v[2].y) * scale));
        fill_rect(image, qx0, qy0, qx1, qy1, color, 1.0f);
    }
}

Image compose_panels(const std::vector<Image>& panels, const std::vector<std::string>& labels,
                     int columns, int gap, const glm::vec3& border) {
    if (panels.empty()) throw Error("compose_panels: no panels");
    const int w = panels[0].width, h = panels[0].height;
    for (const Image& p : panels)
        if (p.width != w || p.height != h) throw Error("compose_panels: panels differ in size");
    columns = std::clamp(columns, 1, int(panels.size()));
    const int rows = (int(panels.size()) + columns - 1) / columns;
    Image out(columns * w + (columns + 1) * gap, rows * h + (rows + 1) * gap);
    // Panels of one encoding make an image of that encoding. Panels that differ (a comparison of
    // colour spaces) keep their own bytes; the whole then says what the first panel is.
    out.encoding = panels[0].encoding;
    fill_rect(out, 0, 0, out.width, out.height, border, 1.0f);
    const int scale = label_scale(labels, w);
    for (std::size_t i = 0; i < panels.size(); ++i) {
        const int ox = gap + int(i % columns) * (w + gap);
        const int oy = gap + int(i / columns) * (h + gap);
        for (int y = 0; y < h; ++y)
            std::copy_n(panels[i].at(0, y), std::size_t(w) * 3, out.at(ox, oy + y));
        if (i < labels.size()) draw_label(out, ox + 4, oy + 4, labels[i], scale);
    }
    return out;
}

}  // namespace baryon::raster
