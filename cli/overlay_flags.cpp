#include "cli/overlay_flags.h"

#include <algorithm>
#include <cstdlib>

#include "core/error.h"
#include "scenegraph/pose.h"

namespace baryon::cli {

const char* const kOverlayFlagsHelp =
    R"(Overlays (drawn after shading, never lit, depth-tested against the scene):
  --overlay KIND[=ARGS]   repeatable; KIND is one of
                            normals[=N]     rendering normals (cyan) from every vertex, or every
                                            N-th, as the flattened scene carries them
                            face-normals    geometric normals (magenta) at triangle centroids
                            axes[=NODE,..]  each node's frame at its world transform (x red,
                                            y green, z blue), all nodes or the named ones (a
                                            name or a path as `pick` prints it); lengths
                                            follow the node's world scale
                            ray=OX,OY,OZ,DX,DY,DZ  a world ray (yellow) to its hit as `pick`
                                            finds it: the hit as a white dot, its geometric
                                            (magenta) and shading (cyan) normals; a miss runs to
                                            the far end of the scene
                            bounds          each instance's world-space box (orange)
                            labels[=NODE,..]  each node's name at its world origin, all
                                            nodes or the named ones
  --normal-length L       length of normals in world units (default: 5% of the scene's
                          bounding-box diagonal)
  --axis-length L         length of a frame's axes in world units at unit scale (default: the
                          same 5%)
  --overlay-on-top        draw overlays and labels over everything instead of depth-testing
  --label X,Y,Z=TEXT      TEXT at the world point (X, Y, Z), marked by a dot; hidden when the
                          point is occluded (unless --overlay-on-top); repeatable
Text (DejaVu Sans, anti-aliased with a dark halo):
  --caption TEXT          a caption in a strip under the image; with a comparison, once for
                          the whole image or repeated once per panel
  --compare-captions A,B,..  a caption under each panel of a comparison
  --font FILE             the TrueType font for text (default: $BARYON_FONT, else DejaVuSans.ttf
                          from fonts-dejavu-core, found in the standard font folders)
  --font-size PX          text height in pixels (default: 1/36 of the image height, at least 12)
  Overlays and captions apply to every panel of a comparison. Without a font, a render that
  asks for text exits 1 and writes nothing. Example:
    baryon render --overlay axes=base,lower_arm,upper_arm --overlay-on-top \
                  --overlay ray=0,5,0,0,-1,0 --caption "frames and a ray" -o frames.png
)";

namespace {

constexpr std::size_t kMaxText = 4096;  // bytes of one caption or label

std::string checked_text(const std::string& flag, std::string text) {
    if (text.size() > kMaxText)
        throw UsageError(flag + ": at most " + std::to_string(kMaxText) + " bytes of text");
    return text;
}

float positive(const std::string& flag, float v) {
    if (!(v > 0.0f)) throw UsageError(flag + " must be above 0");
    return v;
}

const char* const kKinds =
    "normals[=N], face-normals, axes[=NODE,...], ray=OX,OY,OZ,DX,DY,DZ, "
    "bounds, labels[=NODE,...]";

// The node list of `--overlay axes[=NODE,...]` or `labels[=...]`: the kind alone asks for every
// node (an empty list) and wins over lists given with it; lists given several times add up.
void add_nodes(const std::string& flag, const std::optional<std::string>& arg,
               std::optional<std::vector<std::string>>& nodes) {
    if (!arg) {
        nodes = std::vector<std::string>{};
        return;
    }
    if (arg->empty()) throw UsageError(flag + "=: name at least one node, or give no '='");
    if (nodes && nodes->empty()) return;
    if (!nodes) nodes.emplace();
    for (const std::string& name : split(*arg, ',')) {
        if (name.empty()) throw UsageError(flag + ": an empty node name in '" + *arg + "'");
        nodes->push_back(name);
    }
}

void parse_overlay(const std::string& value, OverlayFlags& f) {
    const std::size_t eq = value.find('=');
    const std::string kind = value.substr(0, eq);
    const std::optional<std::string> arg =
        eq == std::string::npos ? std::nullopt : std::optional(value.substr(eq + 1));
    const std::string flag = "--overlay " + kind;
    const auto no_arg = [&] {
        if (arg) throw UsageError(flag + " takes no value (got '" + *arg + "')");
    };
    if (kind == "normals") {
        std::size_t every = 1;
        if (arg) {
            const int n = parse_int(flag, *arg);
            if (n < 1) throw UsageError(flag + "=N: N must be at least 1");
            every = std::size_t(n);
        }
        f.request.vertex_normals_every = every;
    } else if (kind == "face-normals") {
        no_arg();
        f.request.face_normals = true;
    } else if (kind == "axes") {
        add_nodes(flag, arg, f.axes);
    } else if (kind == "ray") {
        const std::vector<std::string> parts = split(arg.value_or(""), ',');
        if (parts.size() != 6)
            throw UsageError(flag + ": expected ray=OX,OY,OZ,DX,DY,DZ, got '" + value + "'");
        float v[6];
        for (int i = 0; i < 6; ++i) v[i] = parse_float(flag, parts[std::size_t(i)]);
        scene::Ray ray;
        ray.origin = {v[0], v[1], v[2]};
        ray.direction = {v[3], v[4], v[5]};
        if (ray.direction == glm::vec3(0.0f))
            throw UsageError(flag + ": the direction must not be 0,0,0");
        f.request.rays.push_back(ray);
    } else if (kind == "bounds") {
        no_arg();
        f.request.bounds = true;
    } else if (kind == "labels") {
        add_nodes(flag, arg, f.labels);
    } else {
        throw UsageError("--overlay: unknown kind '" + kind + "' (" + kKinds + ")");
    }
}

}  // namespace

bool OverlayFlags::draws_overlay() const {
    const scene::OverlayRequest& r = request;
    return r.vertex_normals_every || r.face_normals || axes || !r.rays.empty() || r.bounds ||
           labels.has_value() || !r.labels.empty();
}

bool OverlayFlags::needs_font() const {
    return labels.has_value() || !request.labels.empty() || !captions.empty() ||
           !compare_captions.empty();
}

bool parse_overlay_flag(const std::string& flag, Args& args, OverlayFlags& f) {
    if (flag == "--overlay") {
        parse_overlay(args.value(flag), f);
    } else if (flag == "--overlay-on-top") {
        args.no_value(flag);
        f.on_top = true;
    } else if (flag == "--normal-length") {
        f.request.normal_length = positive(flag, parse_float(flag, args.value(flag)));
    } else if (flag == "--axis-length") {
        f.request.axis_length = positive(flag, parse_float(flag, args.value(flag)));
    } else if (flag == "--label") {
        const std::string value = args.value(flag);
        const std::size_t eq = value.find('=');
        if (eq == std::string::npos)
            throw UsageError(flag + ": expected X,Y,Z=TEXT, got '" + value + "'");
        raster::OverlayLabel label;
        label.position = parse_vec3(flag, value.substr(0, eq));
        label.text = checked_text(flag, value.substr(eq + 1));
        label.color = scene::overlay_color::label;
        f.request.labels.push_back(std::move(label));
    } else if (flag == "--caption") {
        f.captions.push_back(checked_text(flag, args.value(flag)));
    } else if (flag == "--compare-captions") {
        f.compare_captions = split(checked_text(flag, args.value(flag)), ',');
    } else if (flag == "--font") {
        f.font = args.value(flag);
        if (f.font->empty()) throw UsageError(flag + " needs a file name");
    } else if (flag == "--font-size") {
        const float px = parse_float(flag, args.value(flag));
        if (!(px >= 4.0f && px <= 512.0f))
            throw UsageError(flag + " must be between 4 and 512 pixels");
        f.font_size = px;
    } else {
        return false;
    }
    return true;
}

void check_overlay_flags(const OverlayFlags& f, std::size_t panels, bool comparing) {
    const std::string n = std::to_string(panels);
    if (!comparing) {
        if (f.captions.size() > 1)
            throw UsageError(
                "--caption: one caption for one image (repeat it only with a "
                "comparison, once per panel)");
        if (!f.compare_captions.empty())
            throw UsageError("--compare-captions needs a comparison (--compare-shading)");
        return;
    }
    if (f.captions.size() > 1 && f.captions.size() != panels)
        throw UsageError("--caption: " + std::to_string(f.captions.size()) + " captions for " + n +
                         " panels (give one for the whole image, or one per panel)");
    if (!f.compare_captions.empty() && f.compare_captions.size() != panels)
        throw UsageError("--compare-captions: " + std::to_string(f.compare_captions.size()) +
                         " captions for " + n + " panels");
    if (!f.compare_captions.empty() && f.captions.size() > 1)
        throw UsageError("--caption per panel and --compare-captions: give one of them");
}

namespace {

// The nodes `names` name in `scene` (each name or path may name several); a name that names none
// is bad usage of `flag`, with the closest names.
std::vector<scene::NodeId> resolve_nodes(const std::vector<std::string>& names,
                                         const scene::Scene& scene, const std::string& flag) {
    std::vector<scene::NodeId> ids;
    for (const std::string& name : names) {
        std::vector<scene::NodeId> found = scene::find_nodes(scene, name);
        if (found.empty()) {
            try {
                scene::find_node(scene, name);
            } catch (const scene::PoseError& e) {
                throw UsageError(flag + ": " + e.what());
            }
        }
        ids.insert(ids.end(), found.begin(), found.end());
    }
    return ids;
}

}  // namespace

scene::OverlayRequest resolve_overlay(const OverlayFlags& f, const scene::Scene& scene) {
    scene::OverlayRequest request = f.request;
    if (f.axes) request.axes = resolve_nodes(*f.axes, scene, "--overlay axes");
    if (f.labels) request.node_labels = resolve_nodes(*f.labels, scene, "--overlay labels");
    return request;
}

bool needs_visibility(const OverlayFlags& f) {
    return f.draws_overlay() && !f.on_top;
}

PanelDecorations::PanelDecorations(OverlayFlags flags, std::size_t panels, bool needs_font)
    : flags_(std::move(flags)), panels_(panels) {
    if (!needs_font) return;
    std::optional<std::filesystem::path> override = flags_.font;
    if (!override) {
        const char* env = std::getenv("BARYON_FONT");
        if (env && *env) override = std::filesystem::path(env);
    }
    font_ = raster::Font::load(raster::find_font(override));
}

raster::TextStyle PanelDecorations::text_style(int panel_height) const {
    raster::TextStyle style;
    style.pixel_height = flags_.font_size.value_or(raster::default_text_height(panel_height));
    // The halo grows with the text, so large text keeps a rim that reads.
    style.halo_radius = std::max(1.5f, style.pixel_height / 14.0f);
    return style;
}

void PanelDecorations::draw(raster::Image& panel, const OverlayFlags& panel_flags,
                            const scene::OverlayRequest& request,
                            const raster::VisibilityBuffer& visibility, const scene::Scene& scene,
                            const scene::Flattened& flat, const raster::Camera& camera,
                            const scene::RaycastScene* caster) const {
    if (!panel_flags.draws_overlay()) return;
    const raster::Overlay overlay = scene::make_overlay(scene, flat, request, caster);
    raster::OverlayStyle style;
    style.on_top = panel_flags.on_top;
    style.text = text_style(panel.height);
    raster::draw_overlay(panel, visibility, camera, overlay, style, font_ ? &*font_ : nullptr);
}

std::vector<std::string> PanelDecorations::panel_captions() const {
    if (!flags_.compare_captions.empty()) return flags_.compare_captions;
    if (panels_ > 1 && flags_.captions.size() == panels_) return flags_.captions;
    return {};
}

std::vector<raster::Image> PanelDecorations::caption_panels(
    std::vector<raster::Image> panels) const {
    const std::vector<std::string> captions = panel_captions();
    if (captions.empty() || panels.empty()) return panels;
    raster::CaptionStyle style;
    style.text = text_style(panels[0].height);
    return raster::add_captions(panels, captions, *font_, style);
}

raster::Image PanelDecorations::caption_image(raster::Image image) const {
    // One --caption is the whole image's; repeated, they were the panels'.
    if (flags_.captions.size() != 1) return image;
    raster::CaptionStyle style;
    style.text = text_style(image.height);
    return raster::add_caption(image, flags_.captions[0], *font_, style);
}

}  // namespace baryon::cli
