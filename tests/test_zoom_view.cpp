// The coverage test magnified (raster/zoom_view.h, render --zoom X,Y,W,H): the crop's pixels as
// blocks, every sample a dot of its triangle's colour exactly where the visibility buffer has one,
// the triangle edges where the rasterizer snapped them, the panel beside the full image, the
// command's checks, and the shared-edge goldens at one and four samples.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>

#include "baryon/testing/doctest.h"
#include "cli_support.h"
#include "core/error.h"
#include "raster/color_space.h"
#include "raster/rasterizer.h"
#include "raster/samples.h"
#include "raster/text.h"
#include "raster/viewport.h"
#include "raster/zoom_view.h"
#include "visibility_support.h"

using namespace baryon;
using namespace baryon::test;

namespace {

const raster::Font& font() {
    static const raster::Font f = raster::Font::load(raster::find_font(std::nullopt));
    return f;
}

// An 8 x 8 image seen one world unit per pixel: world (x, y) is screen (x, 8 - y).
constexpr int kSize = 8;
raster::Camera unit_camera() {
    raster::Camera c;
    c.eye = {4, 4, 10};
    c.target = {4, 4, 0};
    c.projection = raster::Projection::orthographic;
    c.ortho_height = 8.0f;
    c.near = 1.0f;
    c.far = 20.0f;
    return c;
}
glm::vec3 world_of_screen(float x, float y) {
    return {x, float(kSize) - y, 0.0f};
}

raster::TriangleSoup soup_of(const std::vector<glm::vec3>& corners) {
    raster::TriangleSoup soup;
    soup.positions = corners;
    for (std::uint32_t i = 0; i + 2 < corners.size(); i += 3) {
        soup.triangles.push_back({i, i + 1, i + 2});
        soup.object_ids.push_back(0);
        soup.material_ids.push_back(0);
    }
    return soup;
}

// One triangle far larger than the image: its edges stay outside every crop.
raster::TriangleSoup covering_soup() {
    return soup_of({{-20, -20, 0}, {40, -20, 0}, {-20, 40, 0}});
}

// `samples` per pixel, sample s of pixel (x, y) covered by triangle 0 where `covered` says.
template <class F>
raster::VisibilityBuffer visibility(int samples, F covered) {
    raster::VisibilityBuffer vis = background_visibility(kSize, kSize, samples, 0.5f);
    for (int s = 0; s < samples; ++s)
        for (int y = 0; y < kSize; ++y)
            for (int x = 0; x < kSize; ++x)
                if (covered(x, y, s)) vis.triangle[vis.index(x, y, s)] = 0;
    return vis;
}

// An image whose every pixel has its own colour.
raster::Image pattern() {
    raster::Image image(kSize, kSize);
    for (int y = 0; y < kSize; ++y)
        for (int x = 0; x < kSize; ++x) {
            std::uint8_t* p = image.at(x, y);
            p[0] = std::uint8_t(40 + 25 * x);
            p[1] = std::uint8_t(200 - 20 * y);
            p[2] = std::uint8_t(90 + 10 * (x ^ y));
        }
    return image;
}

// The view's pixel at the point `p` of the image (image pixels, y down).
const std::uint8_t* view_at(const raster::Image& view, const raster::ZoomLayout& l,
                            const raster::ZoomRect& r, glm::vec2 p) {
    const glm::vec2 v =
        glm::vec2(l.grid_origin) + (p - glm::vec2(float(r.x), float(r.y))) * float(l.scale);
    return view.at(int(std::floor(v.x)), int(std::floor(v.y)));
}

}  // namespace

TEST_CASE("the zoom view shows each pixel of the crop as a block of its colour") {
    const raster::Image image = pattern();
    const raster::VisibilityBuffer vis = visibility(4, [](int, int, int) { return true; });
    raster::ZoomRequest request;
    request.rect = {2, 1, 5, 4};
    request.scale = 40;
    const raster::Image view =
        raster::zoom_view(image, vis, covering_soup(), unit_camera(), request, font());
    const raster::ZoomLayout l = raster::zoom_layout(request, font());
    REQUIRE(view.width == l.size.x);
    REQUIRE(view.height == l.size.y);
    CHECK(l.scale == 40);
    CHECK(view.width >= 5 * 40);
    CHECK(view.height >= 4 * 40);
    for (int y = 1; y < 5; ++y)
        for (int x = 2; x < 7; ++x) {
            CAPTURE(x);
            CAPTURE(y);
            // A corner of the block clear of the grid, the centre's cross and the four samples.
            const std::uint8_t* p = view_at(view, l, request.rect, {x + 0.1f, y + 0.1f});
            CHECK(std::equal(p, p + 3, image.at(x, y)));
        }
}

namespace {

// Two triangles over the whole image, of materials 0 and 1, with vertex colours that vary in x
// and y: the colour at a point tells where it was evaluated.
raster::TriangleSoup two_owners_soup() {
    raster::TriangleSoup soup = soup_of(
        {{-20, -20, 0}, {40, -20, 0}, {-20, 40, 0}, {-20, -20, 0}, {40, -20, 0}, {-20, 40, 0}});
    soup.material_ids[1] = 1;
    soup.materials.resize(2);
    soup.materials[0].base_color = {1.0f, 0.5f, 0.25f};
    soup.materials[1].base_color = {0.2f, 0.9f, 1.0f};
    for (const glm::vec3& p : soup.positions)
        soup.colors.push_back({(p.x + 20.0f) / 60.0f, (p.y + 20.0f) / 60.0f, 0.75f});
    return soup;
}

// Triangle t's unlit colour at the image point (px, py) of two_owners_soup(), linear.
glm::vec3 owner_color(const raster::TriangleSoup& soup, std::uint32_t t, float px, float py) {
    const glm::vec3 world = world_of_screen(px, py);
    return soup.materials[t].base_color *
           glm::vec3((world.x + 20.0f) / 60.0f, (world.y + 20.0f) / 60.0f, 0.75f);
}

bool near_bytes(const std::uint8_t* p, const glm::vec3& linear, raster::ColorSpace encoding) {
    for (int c = 0; c < 3; ++c)
        if (std::abs(int(p[c]) - int(raster::encode_byte(linear[c], encoding))) > 1) return false;
    return true;
}

}  // namespace

TEST_CASE("a covered sample's dot takes its triangle's colour there, an uncovered one is hollow") {
    const raster::TriangleSoup soup = two_owners_soup();
    for (const raster::ColorSpace encoding : {raster::ColorSpace::linear, raster::ColorSpace::srgb})
        for (const int n : {1, 4, 8}) {
            CAPTURE(n);
            CAPTURE(raster::to_string(encoding));
            raster::Image image(kSize, kSize);
            image.encoding = encoding;
            std::fill(image.pixels.begin(), image.pixels.end(), std::uint8_t(150));
            // Background, triangle 0 or triangle 1, sample by sample.
            const auto owner = [](int x, int y, int s) { return (x + 2 * y + s) % 3; };
            raster::VisibilityBuffer vis = visibility(n, [](int, int, int) { return false; });
            for (int s = 0; s < n; ++s)
                for (int y = 0; y < kSize; ++y)
                    for (int x = 0; x < kSize; ++x)
                        if (owner(x, y, s) != 2) vis.triangle[vis.index(x, y, s)] = owner(x, y, s);
            raster::ZoomRequest request;
            request.rect = {1, 2, 4, 3};
            request.scale = 64;
            const raster::Image view =
                raster::zoom_view(image, vis, soup, unit_camera(), request, font());
            REQUIRE(view.encoding == encoding);
            const raster::ZoomLayout l = raster::zoom_layout(request, font());
            int owned[3] = {0, 0, 0};
            for (int y = 2; y < 5; ++y)
                for (int x = 1; x < 5; ++x)
                    for (int s = 0; s < n; ++s) {
                        CAPTURE(x);
                        CAPTURE(y);
                        CAPTURE(s);
                        // The sample's own position: its owner's colour at that very point inside
                        // a filled dot, the pixel's colour untouched inside a hollow one.
                        const glm::vec2 at =
                            glm::vec2(float(x), float(y)) + raster::sample_point(n, s);
                        const std::uint8_t* p = view_at(view, l, request.rect, at);
                        const int t = owner(x, y, s);
                        ++owned[t];
                        if (t == 2)
                            CHECK(std::equal(p, p + 3, image.at(x, y)));
                        else
                            CHECK(near_bytes(p, owner_color(soup, t, at.x, at.y), encoding));
                    }
            CHECK(owned[0] > 0);
            CHECK(owned[1] > 0);
            CHECK(owned[2] > 0);
        }
}

TEST_CASE("a dot on a pixel of its own colour reads by its dark outline and light rim") {
    const raster::TriangleSoup soup = two_owners_soup();
    for (const int n : {1, 4}) {
        CAPTURE(n);
        const raster::VisibilityBuffer vis = visibility(n, [](int, int, int) { return true; });
        raster::ZoomRequest request;
        request.rect = {3, 3, 2, 2};
        request.scale = 64;
        const raster::ZoomLayout l = raster::zoom_layout(request, font());
        for (int s = 0; s < n; ++s) {
            CAPTURE(s);
            // Every pixel the colour of the dot of sample s of pixel (3, 3).
            const glm::vec2 at = glm::vec2(3.0f) + raster::sample_point(n, s);
            const glm::vec3 linear = owner_color(soup, 0, at.x, at.y);
            raster::Image image(kSize, kSize);
            for (std::size_t i = 0; i < image.pixels.size(); ++i)
                image.pixels[i] = raster::to_byte(linear[int(i % 3)]);
            const raster::Image view =
                raster::zoom_view(image, vis, soup, unit_camera(), request, font());
            // Upwards from the sample, within a fifth of a pixel: the dot, then an outline far
            // darker than it, then a rim far lighter.
            const std::uint8_t* centre = view_at(view, l, request.rect, at);
            CHECK(std::equal(centre, centre + 3, image.at(3, 3)));
            const auto sum = [](const std::uint8_t* p) {
                return int(p[0]) + int(p[1]) + int(p[2]);
            };
            const int dot = sum(centre);
            int darkest = dot, lightest_after = 0;
            for (float d = 0.0f; d < 0.2f; d += 1.0f / 64.0f) {
                const int v = sum(view_at(view, l, request.rect, at - glm::vec2(0.0f, d)));
                if (v < darkest) darkest = v, lightest_after = 0;
                lightest_after = std::max(lightest_after, v);
            }
            CHECK(darkest < dot / 2);
            CHECK(lightest_after > dot + 200);
        }
    }
}

TEST_CASE("the edges are the triangles' corners as the rasterizer snaps them, shared ones once") {
    const raster::Camera camera = unit_camera();
    // Two triangles sharing the edge (1.3, 1.7) - (6.1, 2.2), corners off the sub-pixel grid.
    const glm::vec2 a(1.3f, 1.7f), b(6.1f, 2.2f), c(3.05f, 6.6f), d(5.4f, 0.35f);
    const raster::TriangleSoup soup =
        soup_of({world_of_screen(a.x, a.y), world_of_screen(b.x, b.y), world_of_screen(c.x, c.y),
                 world_of_screen(b.x, b.y), world_of_screen(a.x, a.y), world_of_screen(d.x, d.y)});
    raster::VisibilityBuffer vis = visibility(1, [](int, int, int) { return true; });
    vis.triangle[vis.index(6, 0)] = 1;  // the second triangle shows at one sample of the crop
    raster::ZoomRequest request;
    request.rect = {0, 0, kSize, kSize};
    const std::vector<raster::ZoomEdge> snapped = raster::zoom_edges(vis, soup, camera, request);
    CHECK(snapped.size() == 5);
    const raster::Viewport viewport(kSize, kSize);
    const glm::mat4 clip_from_world = camera.clip_from_world(viewport.aspect());
    const auto projected = [&](const glm::vec3& p) {
        const glm::vec3 w = viewport.to_window(clip_from_world * glm::vec4(p, 1.0f));
        return glm::vec2(w.x, w.y);
    };
    for (const raster::ZoomEdge& e : snapped)
        for (const glm::vec2 end : {e.a, e.b}) {
            // On the 1/256 grid, and the corner it rounds is one of the four.
            CHECK(end.x * 256.0f == std::round(end.x * 256.0f));
            CHECK(end.y * 256.0f == std::round(end.y * 256.0f));
            float nearest = INFINITY;
            for (const glm::vec3& p : soup.positions)
                nearest = std::min(nearest, glm::length(projected(p) - end));
            CHECK(nearest <= 0.5f / 256.0f * std::sqrt(2.0f) + 1e-6f);
        }
    request.snapped_edges = false;
    for (const raster::ZoomEdge& e : raster::zoom_edges(vis, soup, camera, request))
        for (const glm::vec2 end : {e.a, e.b}) {
            float nearest = INFINITY;
            for (const glm::vec3& p : soup.positions)
                nearest = std::min(nearest, glm::length(projected(p) - end));
            CHECK(nearest == 0.0f);
        }
}

TEST_CASE("a triangle crossing the near plane is drawn with the edges of its clipped polygon") {
    raster::Camera camera;
    camera.eye = {0, 0, 0};
    camera.target = {0, 0, -1};
    camera.near = 0.5f;
    camera.far = 50.0f;
    // One corner behind the eye: clipped at the near plane, the triangle becomes a quad.
    const raster::TriangleSoup soup = soup_of({{-1, -1, -3}, {1, -1, -3}, {0, 0.5f, 2}});
    const raster::VisibilityBuffer vis = visibility(1, [](int, int, int) { return true; });
    raster::ZoomRequest request;
    request.rect = {0, 0, kSize, kSize};
    const std::vector<raster::ZoomEdge> edges = raster::zoom_edges(vis, soup, camera, request);
    CHECK(edges.size() == 4);
    for (const raster::ZoomEdge& e : edges)
        CHECK((std::isfinite(e.a.x) && std::isfinite(e.a.y) && std::isfinite(e.b.x) &&
               std::isfinite(e.b.y)));
}

TEST_CASE("the zoom panel is the outlined image, magnified to the view's height, beside the view") {
    const raster::Image image = pattern();
    const raster::VisibilityBuffer vis = visibility(1, [](int, int, int) { return true; });
    raster::ZoomRequest request;
    request.rect = {3, 3, 2, 2};
    const raster::Image view =
        raster::zoom_view(image, vis, covering_soup(), unit_camera(), request, font());
    const raster::Image panel = raster::zoom_panel(image, request.rect, view);
    const glm::ivec2 size = raster::zoom_panel_size(kSize, kSize, {view.width, view.height});
    CHECK(panel.width == size.x);
    CHECK(panel.height == size.y);
    const int f = std::min(64, view.height / kSize);
    REQUIRE(f > 1);
    // The image's pixels away from the outline, and the view at the right edge.
    CHECK(std::equal(panel.at(f / 2, f / 2), panel.at(f / 2, f / 2) + 3, image.at(0, 0)));
    CHECK(std::equal(panel.at(7 * f + f / 2, 7 * f), panel.at(7 * f + f / 2, 7 * f) + 3,
                     image.at(7, 7)));
    CHECK(std::equal(panel.at(panel.width - 1, 0), panel.at(panel.width - 1, 0) + 3,
                     view.at(view.width - 1, 0)));
    // The outline runs along the rectangle's border.
    CHECK_FALSE(std::equal(panel.at(4 * f, 3 * f), panel.at(4 * f, 3 * f) + 3, image.at(4, 3)));
}

TEST_CASE("zoom requests outside the image, empty, or at a bad scale are refused") {
    const raster::Image image = pattern();
    const raster::VisibilityBuffer vis = visibility(1, [](int, int, int) { return true; });
    for (const raster::ZoomRect r :
         {raster::ZoomRect{0, 0, 0, 4}, raster::ZoomRect{0, 0, 4, 0}, raster::ZoomRect{-1, 0, 4, 4},
          raster::ZoomRect{5, 0, 4, 4}, raster::ZoomRect{0, 7, 4, 2}}) {
        raster::ZoomRequest request;
        request.rect = r;
        CHECK_THROWS_AS(raster::check_zoom_request(request, kSize, kSize), Error);
        CHECK_THROWS_AS(
            raster::zoom_view(image, vis, covering_soup(), unit_camera(), request, font()), Error);
    }
    raster::ZoomRequest request;
    request.rect = {0, 0, 4, 4};
    for (const int scale : {1, raster::kMinZoomScale - 1, raster::kMaxZoomScale + 1}) {
        request.scale = scale;
        CHECK_THROWS_AS(raster::check_zoom_request(request, kSize, kSize), Error);
    }
    request.scale = 0;
    CHECK(raster::default_zoom_scale(request.rect) == raster::kMaxZoomScale);
    CHECK(raster::default_zoom_scale({0, 0, 16, 8}) == 64);
    CHECK_NOTHROW(raster::check_zoom_request(request, kSize, kSize));
    // A visibility buffer of another size.
    raster::VisibilityBuffer small = vis;
    small.width = 4;
    CHECK_THROWS_AS(
        raster::zoom_view(image, small, covering_soup(), unit_camera(), request, font()), Error);
}

namespace {

const fs::path kSharedEdge =
    fs::path(BARYON_SOURCE_DIR) / "examples/scenes/lecture/shared_edge.obj";
// The shared-edge square seen one world unit per pixel (docs/lecture.md).
const std::string kEdgeView =
    " --size 16x16 --orthographic --eye 8,8,5 --target 8,8,0 --shading unlit ";

}  // namespace

TEST_CASE("render --zoom X,Y,W,H writes the zoom view, beside the image with --zoom-panel") {
    const fs::path view = scratch("zoom.png"), ray = scratch("zoom_ray.png"),
                   panel = scratch("panel.png");
    const std::string base = "render " + kSharedEdge.string() + kEdgeView + "--zoom 4,4,8,8@32 ";
    REQUIRE(run_baryon(base + "-o " + view.string()).code == 0);
    REQUIRE(run_baryon(base + "--renderer raycast -o " + ray.string()).code == 0);
    REQUIRE(run_baryon(base + "--zoom-panel -o " + panel.string()).code == 0);
    const raster::Image v = raster::read_png(view), r = raster::read_png(ray),
                        p = raster::read_png(panel);
    CHECK(v.width >= 8 * 32);
    CHECK(v.height >= 8 * 32);
    // The two renderers give the diagonal's centres to different triangles: their views differ.
    REQUIRE(r.width == v.width);
    CHECK(r.pixels != v.pixels);
    CHECK(p.width > v.width + 16);
    CHECK(p.height == std::max(v.height, 16 * (v.height / 16)));
}

TEST_CASE("render --zoom: a bad rectangle or scale is exit 2 naming the flag, with no output") {
    const fs::path out = scratch("bad_zoom.png");
    for (const char* args :
         {"--zoom 10,10,8,8", "--zoom 0,0,0,4", "--zoom 0,0,4,4@2", "--zoom 0,0,4,4@300",
          "--zoom 1,2,3", "--zoom 0,0,4,4@x", "--zoom -1,0,4,4", "--zoom 0,0,4,4,4", "--zoom-panel",
          "--zoom 3 --zoom-panel", "--size 64x64 --zoom 0,0,64,64@256",
          "--size 64x64 --memory-limit 1M --zoom 0,0,64,64@16",
          "--zoom 0,0,4,4 --compare shading=flat,unlit", "--zoom 0,0,4,4 --crosscheck"}) {
        CAPTURE(std::string(args));
        const Run r = run_baryon("render " + kSharedEdge.string() +
                                 " --size 16x16 --orthographic " + args + " -o " + out.string());
        CHECK(r.code == 2);
        CHECK(r.err.find("--zoom") != std::string::npos);
        CHECK_FALSE(fs::exists(out));
    }
}

namespace {

void check_zoom_golden(const std::string& name, const std::string& args) {
    const fs::path out = scratch(name + ".png");
    REQUIRE(run_baryon("render " + kSharedEdge.string() + kEdgeView + args + " -o " + out.string())
                .code == 0);
    baryon::testing::GoldenOptions options{2.0f / 255.0f, 0, 0.0005};
    options.output_dir = fs::path(BARYON_TEST_TMP) / "golden";
    BARYON_CHECK_GOLDEN(raster::read_png(out),
                        fs::path(BARYON_SOURCE_DIR) / "golden" / (name + ".png"), options);
}

}  // namespace

TEST_CASE("golden: the shared edge magnified, one sample at each pixel centre") {
    check_zoom_golden("zoom_shared_edge_1x", "--color-space linear --zoom 4,4,8,8");
}

TEST_CASE("golden: the shared edge magnified at 4 samples per pixel") {
    check_zoom_golden("zoom_shared_edge_4x", "--samples 4 --color-space linear --zoom 4,4,8,8");
}
