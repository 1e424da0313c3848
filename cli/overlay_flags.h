// The flags that draw over a render: --overlay KIND[=ARGS] (normals, frames, rays, boxes, node
// names), --label, --caption and --compare-captions, and the font they are written in. Parsing
// maps them onto scene::OverlayRequest; PanelDecorations applies them to each rendered panel
// with the library's calls (scenegraph/overlays.h, raster/overlay.h, raster/caption.h).
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "cli/args.h"
#include "raster/caption.h"
#include "raster/image.h"
#include "raster/overlay.h"
#include "raster/rasterizer.h"
#include "raster/text.h"
#include "scenegraph/flatten.h"
#include "scenegraph/overlays.h"
#include "scenegraph/raycast.h"

namespace baryon::cli {

struct OverlayFlags {
    scene::OverlayRequest request;  // node ids of `axes`, `labels` are filled in by resolve()
    std::optional<std::vector<std::string>> axes;    // --overlay axes[=NODE,...]: names
    std::optional<std::vector<std::string>> labels;  // --overlay labels[=NODE,...]: names
    bool on_top = false;                             // --overlay-on-top
    std::vector<std::string> captions;               // --caption, in order
    std::vector<std::string> compare_captions;       // --compare-captions A,B,...
    std::optional<std::filesystem::path> font;       // --font, else BARYON_FONT
    std::optional<float> font_size;                  // --font-size

    bool draws_overlay() const;
    bool needs_font() const;
};

extern const char* const kOverlayFlagsHelp;

// If `flag` is one of these flags, consumes its value and returns true.
bool parse_overlay_flag(const std::string& flag, Args& args, OverlayFlags& flags);
// The caption counts against the number of panels (1 without a comparison): one --caption, or
// with N panels one --caption under the whole image, N of them one per panel, and
// --compare-captions with N entries.
void check_overlay_flags(const OverlayFlags& flags, std::size_t panels, bool comparing);

// The request of `flags` for `scene`: the node names of --overlay axes=... looked up in it (a
// UsageError naming the closest names for one that is not there).
scene::OverlayRequest resolve_overlay(const OverlayFlags& flags, const scene::Scene& scene);

// Whether a render with these flags must keep its visibility buffer (depth-tested overlays).
bool needs_visibility(const OverlayFlags& flags);

// What the whole command draws beside its renders: the font, and the captions under the panels
// and under the image. Each panel's overlay comes from that panel's own flags (a comparison may
// vary them), drawn with the one font.
class PanelDecorations {
  public:
    // `panels`: how many panels the render composes (1 without a comparison). Loads the font
    // when `needs_font` (baryon::Error when there is none: exit 1, before anything is written).
    PanelDecorations(OverlayFlags flags, std::size_t panels, bool needs_font);

    // Draws `request` (resolve_overlay() of `panel_flags`) over one rendered panel of `scene` /
    // `flat` seen through `camera`; `visibility` is that render's (not read when drawing on
    // top). Nothing without overlays.
    void draw(raster::Image& panel, const OverlayFlags& panel_flags,
              const scene::OverlayRequest& request, const raster::VisibilityBuffer& visibility,
              const scene::Scene& scene, const scene::Flattened& flat, const raster::Camera& camera,
              const scene::RaycastScene* caster) const;

    // The panels with their captions (--caption per panel or --compare-captions), before they
    // are composed; unchanged without any.
    std::vector<raster::Image> caption_panels(std::vector<raster::Image> panels) const;
    // The final image with the caption under the whole of it (one --caption), or unchanged.
    raster::Image caption_image(raster::Image image) const;
    // The font, when the command needs one (null otherwise).
    const raster::Font* font() const { return font_ ? &*font_ : nullptr; }

  private:
    raster::TextStyle text_style(int panel_height) const;
    // The captions under each panel (empty: none).
    std::vector<std::string> panel_captions() const;

    OverlayFlags flags_;
    std::size_t panels_;
    std::optional<raster::Font> font_;
};

}  // namespace baryon::cli
