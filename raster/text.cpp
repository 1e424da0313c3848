#include "raster/text.h"

// The implementation is Debian's libstb (linked through pkg-config's stb), as for stb_image.
#include <stb_truetype.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>

#include "core/error.h"

namespace baryon::raster {

namespace {

constexpr std::uintmax_t kMaxFontBytes = 64u << 20;
// Sizes stb_truetype is asked for stay in a range where its fixed-size work stays small.
constexpr float kMinPixelHeight = 1.0f, kMaxPixelHeight = 1024.0f;

float clamp_height(float px) {
    return std::isfinite(px) ? std::clamp(px, kMinPixelHeight, kMaxPixelHeight) : 16.0f;
}

// UTF-8 to code points; a byte that does not start or continue a valid sequence (overlong
// forms, surrogates and values past U+10FFFF included) reads as U+FFFD.
std::vector<int> decode_utf8(std::string_view s) {
    std::vector<int> out;
    out.reserve(s.size());
    for (std::size_t i = 0; i < s.size();) {
        const unsigned char b = static_cast<unsigned char>(s[i]);
        int length = b < 0x80 ? 1 : (b >> 5) == 6 ? 2 : (b >> 4) == 14 ? 3 : (b >> 3) == 30 ? 4 : 0;
        int cp = length == 1 ? b : length == 2 ? b & 0x1f : length == 3 ? b & 0x0f : b & 0x07;
        bool ok = length > 0 && i + std::size_t(length) <= s.size();
        for (int k = 1; ok && k < length; ++k) {
            const unsigned char c = static_cast<unsigned char>(s[i + std::size_t(k)]);
            ok = (c >> 6) == 2;
            cp = (cp << 6) | (c & 0x3f);
        }
        static constexpr int kMinimum[5] = {0, 0, 0x80, 0x800, 0x10000};
        ok = ok && cp >= kMinimum[length] && cp <= 0x10ffff && !(cp >= 0xd800 && cp <= 0xdfff);
        out.push_back(ok ? cp : 0xfffd);
        i += ok ? std::size_t(length) : 1;
    }
    return out;
}

}  // namespace

const std::vector<std::filesystem::path>& standard_font_paths() {
    static const std::vector<std::filesystem::path> paths = {
        "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",    // Debian, Ubuntu (fonts-dejavu-core)
        "/usr/share/fonts/dejavu-sans-fonts/DejaVuSans.ttf",  // Fedora
        "/usr/share/fonts/dejavu/DejaVuSans.ttf",             // older Fedora, openSUSE
        "/usr/share/fonts/TTF/DejaVuSans.ttf",                // Arch
        "/usr/local/share/fonts/DejaVuSans.ttf",
        "/usr/local/share/fonts/dejavu/DejaVuSans.ttf",
        "/opt/homebrew/share/fonts/DejaVuSans.ttf",
    };
    return paths;
}

std::filesystem::path find_font(const std::optional<std::filesystem::path>& override) {
    std::error_code ec;
    if (override) {
        if (!std::filesystem::is_regular_file(*override, ec))
            throw Error(override->string() + ": no such font file");
        return *override;
    }
    for (const std::filesystem::path& p : standard_font_paths())
        if (std::filesystem::is_regular_file(p, ec)) return p;
    std::string searched;
    for (const std::filesystem::path& p : standard_font_paths())
        searched += (searched.empty() ? "" : ", ") + p.string();
    throw Error("no font for text found (searched " + searched +
                "); install the Debian package fonts-dejavu-core, or name a .ttf file with "
                "--font FILE or BARYON_FONT");
}

struct Font::Impl {
    std::vector<unsigned char> data;
    stbtt_fontinfo info{};
    int ascent = 0, descent = 0, line_gap = 0;  // font units

    float scale(float px) const { return stbtt_ScaleForPixelHeight(&info, clamp_height(px)); }

    // Calls f(glyph, pen_x) for every code point of `text`, the pen advanced by the glyph
    // advances and kerning; returns the final pen position.
    template <class F>
    float layout(std::string_view text, float px, F&& f) const {
        const float s = scale(px);
        float pen = 0.0f;
        int previous = 0;
        for (const int cp : decode_utf8(text)) {
            const int glyph = stbtt_FindGlyphIndex(&info, cp);
            if (previous) pen += s * float(stbtt_GetGlyphKernAdvance(&info, previous, glyph));
            f(glyph, pen);
            int advance = 0, bearing = 0;
            stbtt_GetGlyphHMetrics(&info, glyph, &advance, &bearing);
            pen += s * float(advance);
            previous = glyph;
        }
        return pen;
    }
};

Font::Font(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Font::~Font() = default;
Font::Font(Font&&) noexcept = default;
Font& Font::operator=(Font&&) noexcept = default;

Font Font::load(const std::filesystem::path& path) {
    std::error_code ec;
    const std::uintmax_t size = std::filesystem::file_size(path, ec);
    if (ec) throw Error(path.string() + ": cannot read the font: " + ec.message());
    if (size > kMaxFontBytes) throw Error(path.string() + ": a font file over 64 MiB");
    std::ifstream in(path, std::ios::binary);
    auto impl = std::make_unique<Impl>();
    impl->data.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    if (!in && !in.eof()) throw Error(path.string() + ": cannot read the font");
    // stb_truetype reads the table directory without checking it against the size: refuse
    // anything too short to hold one first.
    if (impl->data.size() < 12) throw Error(path.string() + ": not a TrueType font");
    const int offset = stbtt_GetFontOffsetForIndex(impl->data.data(), 0);
    if (offset < 0 || !stbtt_InitFont(&impl->info, impl->data.data(), offset))
        throw Error(path.string() + ": not a TrueType font stb_truetype can read");
    stbtt_GetFontVMetrics(&impl->info, &impl->ascent, &impl->descent, &impl->line_gap);
    if (impl->ascent <= impl->descent) throw Error(path.string() + ": the font has no height");
    return Font(std::move(impl));
}

float Font::line_width(std::string_view text, float px) const {
    return impl_->layout(text, px, [](int, float) {});
}

float Font::ascent(float px) const {
    return impl_->scale(px) * float(impl_->ascent);
}

float Font::line_spacing(float px) const {
    return impl_->scale(px) * float(impl_->ascent - impl_->descent + impl_->line_gap);
}

void Font::draw(Image& image, float x, float baseline_y, std::string_view text,
                const TextStyle& style) const {
    const float px = clamp_height(style.pixel_height);
    const float s = impl_->scale(px);
    const float halo =
        std::isfinite(style.halo_radius) ? std::clamp(style.halo_radius, 0.0f, 16.0f) : 0.0f;
    const int margin = int(std::ceil(halo)) + 1;
    // Far outside any image (whose sides are at most kMaxImageDimension): nothing to draw, and
    // the box below must stay in int range.
    if (!(std::abs(x) < 1e6f) || !(std::abs(baseline_y) < 1e6f)) return;
    // The line's box in the image, with room for the halo, clipped to the image: the coverage
    // buffer never outgrows the image however long the text.
    const float width = line_width(text, px);
    const int bx0 = std::max(0, int(std::floor(x)) - margin - 2);
    const int bx1 = std::min(image.width, int(std::ceil(x + width)) + margin + 2);
    const int by0 = std::max(0, int(std::floor(baseline_y - ascent(px))) - margin - 2);
    const int by1 =
        std::min(image.height, int(std::ceil(baseline_y - s * float(impl_->descent))) + margin + 2);
    if (bx0 >= bx1 || by0 >= by1) return;
    const int bw = bx1 - bx0, bh = by1 - by0;
    std::vector<float> coverage(std::size_t(bw) * bh, 0.0f);
    std::vector<unsigned char> glyph_bitmap;
    impl_->layout(text, px, [&](int glyph, float pen) {
        const float gx = x + pen;
        const int ix = int(std::floor(gx));
        const int iy = int(std::floor(baseline_y));
        const float shift_x = gx - float(ix), shift_y = baseline_y - float(iy);
        int x0, y0, x1, y1;
        stbtt_GetGlyphBitmapBoxSubpixel(&impl_->info, glyph, s, s, shift_x, shift_y, &x0, &y0, &x1,
                                        &y1);
        const int gw = x1 - x0, gh = y1 - y0;
        if (gw <= 0 || gh <= 0) return;
        // Glyphs wholly outside the buffer are not rasterized at all.
        if (ix + x1 <= bx0 || ix + x0 >= bx1 || iy + y1 <= by0 || iy + y0 >= by1) return;
        glyph_bitmap.assign(std::size_t(gw) * gh, 0);
        stbtt_MakeGlyphBitmapSubpixel(&impl_->info, glyph_bitmap.data(), gw, gh, gw, s, s, shift_x,
                                      shift_y, glyph);
        for (int gy = 0; gy < gh; ++gy) {
            const int py = iy + y0 + gy - by0;
            if (py < 0 || py >= bh) continue;
            for (int gxi = 0; gxi < gw; ++gxi) {
                const int pxl = ix + x0 + gxi - bx0;
                if (pxl < 0 || pxl >= bw) continue;
                float& c = coverage[std::size_t(py) * bw + pxl];
                c = std::min(1.0f, c + float(glyph_bitmap[std::size_t(gy) * gw + gxi]) / 255.0f);
            }
        }
    });
    // The halo: at each pixel, the strongest glyph coverage within `halo` pixels (fading over the
    // next pixel), so that thin strokes get a dark rim of the same width everywhere.
    std::vector<float> rim(coverage.size(), 0.0f);
    if (halo > 0.0f)
        for (int py = 0; py < bh; ++py)
            for (int pxl = 0; pxl < bw; ++pxl) {
                float best = 0.0f;
                for (int dy = -margin; dy <= margin; ++dy)
                    for (int dx = -margin; dx <= margin; ++dx) {
                        const int qx = pxl + dx, qy = py + dy;
                        if (qx < 0 || qy < 0 || qx >= bw || qy >= bh) continue;
                        const float c = coverage[std::size_t(qy) * bw + qx];
                        if (c <= best) continue;
                        const float fall = std::clamp(
                            halo + 0.5f - std::sqrt(float(dx * dx + dy * dy)), 0.0f, 1.0f);
                        best = std::max(best, c * fall);
                    }
                rim[std::size_t(py) * bw + pxl] = best;
            }
    for (int py = 0; py < bh; ++py)
        for (int pxl = 0; pxl < bw; ++pxl) {
            const float c = coverage[std::size_t(py) * bw + pxl];
            const float h = rim[std::size_t(py) * bw + pxl] * style.halo_opacity;
            if (c <= 0.0f && h <= 0.0f) continue;
            // Text is for people to read, not light in the scene: its colours are display
            // values, blended with the bytes as they stand whatever the image's encoding, so a
            // label or caption looks the same on an sRGB and on a linear image (display_byte()).
            std::uint8_t* p = image.at(bx0 + pxl, by0 + py);
            for (int k = 0; k < 3; ++k) {
                float v = float(p[k]) / 255.0f;
                v += (style.halo_color[k] - v) * h;
                v += (style.color[k] - v) * c;
                p[k] = display_byte(v);
            }
        }
}

std::vector<std::string> Font::wrap(std::string_view text, float px, float max_width) const {
    std::vector<std::string> lines;
    std::string line;
    const auto fits = [&](const std::string& candidate) {
        return line_width(candidate, px) <= max_width;
    };
    const auto add_word = [&](std::string_view word) {
        std::string candidate = line.empty() ? std::string(word) : line + " " + std::string(word);
        if (fits(candidate)) {
            line = std::move(candidate);
            return;
        }
        if (!line.empty()) lines.push_back(std::move(line));
        line.clear();
        // Too wide on a line of its own: break between characters (UTF-8 sequences kept whole).
        for (std::size_t i = 0; i < word.size();) {
            std::size_t next = i + 1;
            while (next < word.size() && (static_cast<unsigned char>(word[next]) & 0xc0) == 0x80)
                ++next;
            const std::string piece(word.substr(i, next - i));
            if (!line.empty() && !fits(line + piece)) {
                lines.push_back(std::move(line));
                line.clear();
            }
            line += piece;
            i = next;
        }
    };
    std::size_t start = 0;
    while (start <= text.size()) {
        const std::size_t space = std::min(text.find(' ', start), text.size());
        if (space > start) add_word(text.substr(start, space - start));
        start = space + 1;
    }
    if (!line.empty() || lines.empty()) lines.push_back(std::move(line));
    return lines;
}

}  // namespace baryon::raster
