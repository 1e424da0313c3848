// Geometry edge cases as properties, against references written here from the definitions:
// coverage of random meshes of shared vertices at random sub-pixel offsets (never a crack, never
// a pixel twice, each pixel exactly where an exact integer test with the top-left rule puts
// it), degenerate, sliver and huge triangles (nothing outside the triangle), and singular,
// mirroring and projective transforms in the graph (normals defined, winding flipped, a clear
// message where something cannot be drawn). Fixed seeds: every run tests the same cases.
#include <doctest/doctest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <limits>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "core/error.h"
#include "raster/detail/setup.h"
#include "raster/rasterizer.h"
#include "scenegraph/flatten.h"
#include "scenegraph/primitives.h"
#include "scenegraph/raycast.h"

using namespace baryon;

namespace {

// ---- the exact reference ---------------------------------------------------------------------

// A point in 1/256 pixel units, y down: the renderer's grid, so that vertices given on it are
// used as they are.
struct Fixed {
    std::int64_t x, y;
};

// Whether the centre of pixel (px, py) is covered by the triangle a, b, c under the top-left rule,
// decided from the definition: strictly inside every edge, or exactly on an edge that is a top
// edge (horizontal, with the triangle below it) or a left edge (the triangle to its right).
// Independent of the vertex order; a triangle without area covers nothing.
bool reference_covers(const Fixed v[3], int px, int py) {
    const Fixed p{std::int64_t(px) * 256 + 128, std::int64_t(py) * 256 + 128};
    for (int i = 0; i < 3; ++i) {
        const Fixed a = v[i], b = v[(i + 1) % 3], c = v[(i + 2) % 3];
        const auto side =
            [&](const Fixed& q) {  // > 0 on one side of the line a-b, < 0 on the other
                return (q.x - a.x) * (b.y - a.y) - (q.y - a.y) * (b.x - a.x);
            };
        const std::int64_t inside = side(c);
        if (inside == 0) return false;
        const std::int64_t s = side(p);
        if (s != 0) {
            if ((s > 0) != (inside > 0)) return false;
            continue;
        }
        // On the edge's line: c.x - x_edge(c.y) = inside / (b.y - a.y).
        const bool top = a.y == b.y && c.y > a.y;
        const bool left = a.y != b.y && (inside > 0) == (b.y - a.y > 0);
        if (!top && !left) return false;
    }
    return true;
}

// The renderer's coverage of the same triangle, through setup_triangle and
// for_each_covered_pixel, over the whole width x height viewport: calls visit(x, y).
template <class Visit>
bool renderer_coverage(const Fixed v[3], int width, int height, Visit&& visit) {
    glm::vec3 screen[3];
    for (int i = 0; i < 3; ++i)
        screen[i] = glm::vec3(float(v[i].x) / 256.0f, float(v[i].y) / 256.0f, 0.5f);
    raster::ScreenTriangle t;
    if (!raster::setup_triangle(screen, width, height, false, t)) return false;
    raster::for_each_covered_pixel(t, 0, 0, width, height,
                                   [&](int x, int y, float) { visit(x, y); });
    return true;
}

// Per pixel: how many times the renderer covered it, and how many times the reference did.
struct Counts {
    int width, height;
    std::vector<int> renderer, reference;
    Counts(int w, int h) : width(w), height(h), renderer(w * h, 0), reference(w * h, 0) {}
};

// Adds one triangle to both counts and checks the renderer against the reference pixel by pixel
// and never outside the viewport.
void add_triangle(Counts& c, const Fixed v[3]) {
    std::vector<std::uint8_t> mine(std::size_t(c.width) * c.height, 0);
    renderer_coverage(v, c.width, c.height, [&](int x, int y) {
        REQUIRE(x >= 0);
        REQUIRE(y >= 0);
        REQUIRE(x < c.width);
        REQUIRE(y < c.height);
        ++mine[std::size_t(y) * c.width + x];
    });
    for (int y = 0; y < c.height; ++y)
        for (int x = 0; x < c.width; ++x) {
            const std::size_t i = std::size_t(y) * c.width + x;
            const bool expected = reference_covers(v, x, y);
            if (mine[i] != (expected ? 1 : 0)) {
                CAPTURE(x);
                CAPTURE(y);
                CAPTURE(v[0].x);
                CAPTURE(v[0].y);
                CAPTURE(v[1].x);
                CAPTURE(v[1].y);
                CAPTURE(v[2].x);
                CAPTURE(v[2].y);
                CHECK(int(mine[i]) == (expected ? 1 : 0));
                return;  // one report per triangle is enough
            }
            c.renderer[i] += mine[i];
            c.reference[i] += expected;
        }
}

// A grid of cells x cells quads over the rectangle [x0, x1) x [y0, y1) (fixed point), its
// inner vertices moved by up to a third of a cell in random sub-pixel steps, its boundary
// vertices only along the boundary, so that the union stays exactly the rectangle. Each quad is
// split along a random diagonal; each triangle gets a random winding.
struct Grid {
    std::vector<Fixed> vertices;
    std::vector<std::array<std::uint32_t, 3>> triangles;
};

// The centre (k * 256 + 128) of the pixel that v lies in: at most half a pixel away.
std::int64_t centre_near(std::int64_t v) {
    const std::int64_t k = v >= 0 ? v / 256 : -((-v + 255) / 256);  // floor(v / 256)
    return k * 256 + 128;
}

Grid jittered_grid(std::mt19937& rng, std::int64_t x0, std::int64_t y0, std::int64_t x1,
                   std::int64_t y1, int cells) {
    Grid g;
    const std::int64_t cw = (x1 - x0) / cells, ch = (y1 - y0) / cells;
    std::uniform_int_distribution<std::int64_t> jx(-cw / 3, cw / 3), jy(-ch / 3, ch / 3);
    for (int j = 0; j <= cells; ++j)
        for (int i = 0; i <= cells; ++i) {
            Fixed p{i == cells ? x1 : x0 + i * cw, j == cells ? y1 : y0 + j * ch};
            if (i > 0 && i < cells) p.x += jx(rng);
            if (j > 0 && j < cells) p.y += jy(rng);
            // Often on a pixel centre exactly, so that edges through centres, horizontal and
            // vertical ones included, and vertices on centres are common: the fill rule's cases.
            // (Only in cells of over four pixels: a jitter of a third plus half a pixel then stays
            // below half a cell, and no triangle folds over.)
            if (cw > 1024 && i > 0 && i < cells && rng() % 2) p.x = centre_near(p.x);
            if (ch > 1024 && j > 0 && j < cells && rng() % 2) p.y = centre_near(p.y);
            g.vertices.push_back(p);
        }
    const auto at = [&](int i, int j) { return std::uint32_t(j * (cells + 1) + i); };
    for (int j = 0; j < cells; ++j)
        for (int i = 0; i < cells; ++i) {
            const std::uint32_t a = at(i, j), b = at(i + 1, j), c = at(i + 1, j + 1),
                                d = at(i, j + 1);
            std::array<std::uint32_t, 3> t1{a, b, c}, t2{a, c, d};
            if (rng() % 2) t1 = {a, b, d}, t2 = {b, c, d};
            if (rng() % 2) std::swap(t1[1], t1[2]);
            if (rng() % 2) std::swap(t2[1], t2[2]);
            g.triangles.push_back(t1);
            g.triangles.push_back(t2);
        }
    return g;
}

// Whether the centre of pixel (x, y) lies in [x0, x1) x [y0, y1): the rectangle's own top-left
// rule (its left and top sides belong to it, its right and bottom sides do not).
bool in_rectangle(int x, int y, std::int64_t x0, std::int64_t y0, std::int64_t x1,
                  std::int64_t y1) {
    const std::int64_t cx = std::int64_t(x) * 256 + 128, cy = std::int64_t(y) * 256 + 128;
    return cx >= x0 && cx < x1 && cy >= y0 && cy < y1;
}

}  // namespace

TEST_CASE("the reference itself: a pixel centre on an edge shared by two triangles is in one") {
    // A square split along its diagonal, corners on pixel centres: the diagonal's centres go to
    // exactly one side, the square's own left and top sides are in, its right and bottom out.
    const Fixed a{128, 128}, b{128 + 4 * 256, 128}, c{128 + 4 * 256, 128 + 4 * 256},
        d{128, 128 + 4 * 256};
    const Fixed t1[3] = {a, b, c}, t2[3] = {a, c, d};
    for (int y = 0; y < 6; ++y)
        for (int x = 0; x < 6; ++x) {
            CAPTURE(x);
            CAPTURE(y);
            CHECK(reference_covers(t1, x, y) + reference_covers(t2, x, y) ==
                  (x < 4 && y < 4 ? 1 : 0));
        }
}

TEST_CASE(
    "random meshes of shared vertices cover their rectangle exactly once, no crack, no overlap") {
    std::mt19937 rng(7);
    for (int trial = 0; trial < 40; ++trial) {
        CAPTURE(trial);
        const int width = 48, height = 40;
        // Corners anywhere on the sub-pixel grid, pixel centres included (k * 256 + 128).
        std::uniform_int_distribution<std::int64_t> corner(-3 * 256, 20 * 256);
        std::int64_t x0 = corner(rng), y0 = corner(rng);
        std::int64_t x1 = x0 + 8 * 256 + std::int64_t(rng() % (40 * 256));
        std::int64_t y1 = y0 + 8 * 256 + std::int64_t(rng() % (30 * 256));
        if (rng() % 2) {
            x0 = centre_near(x0), y0 = centre_near(y0);
            x1 = centre_near(x1), y1 = centre_near(y1);
        }
        const int cells = 1 + int(rng() % 12);
        const Grid g = jittered_grid(rng, x0, y0, x1, y1, cells);
        Counts counts(width, height);
        for (const auto& t : g.triangles) {
            const Fixed v[3] = {g.vertices[t[0]], g.vertices[t[1]], g.vertices[t[2]]};
            add_triangle(counts, v);
        }
        for (int y = 0; y < height; ++y)
            for (int x = 0; x < width; ++x) {
                const int expected = in_rectangle(x, y, x0, y0, x1, y1) ? 1 : 0;
                if (counts.renderer[std::size_t(y) * width + x] != expected ||
                    counts.reference[std::size_t(y) * width + x] != expected) {
                    CAPTURE(x);
                    CAPTURE(y);
                    CHECK(counts.renderer[std::size_t(y) * width + x] == expected);
                    CHECK(counts.reference[std::size_t(y) * width + x] == expected);
                }
            }
    }
}

TEST_CASE("random closed fans cover every pixel at most once, as the exact test says") {
    std::mt19937 rng(11);
    for (int trial = 0; trial < 60; ++trial) {
        CAPTURE(trial);
        const int width = 40, height = 40;
        // A star-shaped polygon around a centre: spokes at increasing angles, random lengths.
        Fixed centre{std::int64_t(rng() % (40 * 256)), std::int64_t(rng() % (40 * 256))};
        if (rng() % 2) centre = {centre_near(centre.x), centre_near(centre.y)};
        // At least four spokes, so that no triangle spans half a turn or more and folds over.
        const int spokes = 4 + int(rng() % 13);
        std::vector<Fixed> ring;
        for (int k = 0; k < spokes; ++k) {
            const double angle = (k + 0.1 + 0.8 * (rng() % 1000) / 1000.0) * 2.0 * M_PI / spokes;
            const double radius = 256.0 * (1.0 + double(rng() % 3000) / 100.0);
            Fixed p{centre.x + std::llround(radius * std::cos(angle)),
                    centre.y + std::llround(radius * std::sin(angle))};
            if (rng() % 2) p = {centre_near(p.x), centre_near(p.y)};
            ring.push_back(p);
        }
        Counts counts(width, height);
        for (int k = 0; k < spokes; ++k) {
            Fixed v[3] = {centre, ring[k], ring[(k + 1) % spokes]};
            if (rng() % 2) std::swap(v[1], v[2]);
            add_triangle(counts, v);
        }
        for (std::size_t i = 0; i < counts.renderer.size(); ++i) {
            CHECK(counts.renderer[i] <= 1);
            CHECK(counts.renderer[i] == counts.reference[i]);
        }
    }
}

namespace {

// Orthographic onto a size x size image, one world unit per pixel: world (x, y, 0) lands on
// screen (x + size / 2, size / 2 - y).
raster::Camera pixel_camera(int size) {
    raster::Camera camera;
    camera.projection = raster::Projection::orthographic;
    camera.eye = {0, 0, 1};
    camera.target = {0, 0, 0};
    camera.ortho_height = float(size);
    camera.near = 0.5f;
    camera.far = 2.0f;
    return camera;
}

// The visibility buffer of `soup` rendered by pixel_camera(size) at size x size, two threads.
raster::VisibilityBuffer pixel_visibility(const raster::TriangleSoup& soup, int size) {
    raster::Renderer renderer(2);
    raster::Image image;
    raster::RenderOptions options;
    options.width = options.height = size;
    renderer.render(soup, pixel_camera(size), raster::Lighting::default_lighting(), options, image);
    return renderer.visibility();
}

}  // namespace

TEST_CASE("the renderer's visibility buffer covers a random mesh's rectangle exactly") {
    // Orthographic, with power-of-two sizes, so world coordinates on the 1/256 grid land on the
    // screen exactly: the rasterizer sees the very vertices the reference does.
    const int size = 64;
    std::mt19937 rng(3);
    for (int trial = 0; trial < 12; ++trial) {
        CAPTURE(trial);
        std::uniform_int_distribution<std::int64_t> corner(-4 * 256, 30 * 256);
        const std::int64_t x0 = corner(rng), y0 = corner(rng);
        const std::int64_t x1 = x0 + 8 * 256 + std::int64_t(rng() % (40 * 256));
        const std::int64_t y1 = y0 + 8 * 256 + std::int64_t(rng() % (40 * 256));
        const Grid g = jittered_grid(rng, x0, y0, x1, y1, 1 + int(rng() % 9));
        raster::TriangleSoup soup;
        for (const Fixed& p : g.vertices)  // screen x = world x + size/2, screen y = size/2 - y
            soup.positions.push_back(glm::vec3(float(p.x) / 256.0f - float(size / 2),
                                               float(size / 2) - float(p.y) / 256.0f, 0.0f));
        for (const auto& t : g.triangles) {
            soup.triangles.push_back(glm::uvec3(t[0], t[1], t[2]));
            soup.object_ids.push_back(0);
            soup.material_ids.push_back(0);
        }
        const raster::VisibilityBuffer vis = pixel_visibility(soup, size);
        for (int y = 0; y < size; ++y)
            for (int x = 0; x < size; ++x) {
                const std::uint32_t seen = vis.triangle_at(x, y);
                std::uint32_t expected = raster::kNoTriangle;
                for (std::uint32_t i = 0; i < g.triangles.size(); ++i) {
                    const auto& t = g.triangles[i];
                    const Fixed v[3] = {g.vertices[t[0]], g.vertices[t[1]], g.vertices[t[2]]};
                    if (reference_covers(v, x, y)) expected = i;
                }
                if (seen != expected) {
                    CAPTURE(x);
                    CAPTURE(y);
                    CHECK(seen == expected);
                }
                CHECK((seen != raster::kNoTriangle) == in_rectangle(x, y, x0, y0, x1, y1));
            }
    }
}

TEST_CASE("at equal depth the earlier triangle keeps the pixel, one-pixel triangles included") {
    // One-pixel triangles are drawn after the tile's other triangles, with ties going to the
    // lower index: the outcome must be that of drawing in submission order, where the earlier
    // of two equal depths stays.
    const int size = 64;
    using Corners = std::array<glm::vec2, 3>;  // screen pixels, x right and y down
    const Corners large = {glm::vec2(5, 5), glm::vec2(20, 6), glm::vec2(6, 20)};
    const Corners tiny = {glm::vec2(10.3f, 10.3f), glm::vec2(10.8f, 10.4f),
                          glm::vec2(10.4f, 10.8f)};  // its box is pixel (10, 10)
    const Corners other_tiny = {glm::vec2(10.2f, 10.6f), glm::vec2(10.7f, 10.2f),
                                glm::vec2(10.6f, 10.7f)};
    // What pixel (10, 10) shows of `triangles`, drawn in that order: (triangle, depth).
    const auto seen = [&](const std::vector<Corners>& triangles) {
        raster::TriangleSoup soup;
        for (const Corners& t : triangles) {
            const auto first = std::uint32_t(soup.positions.size());
            for (const glm::vec2& c : t)
                soup.positions.push_back(
                    glm::vec3(c.x - float(size / 2), float(size / 2) - c.y, 0.0f));
            soup.triangles.push_back(glm::uvec3(first, first + 1, first + 2));
            soup.object_ids.push_back(0);
            soup.material_ids.push_back(0);
        }
        const raster::VisibilityBuffer vis = pixel_visibility(soup, size);
        return std::pair(vis.triangle_at(10, 10), vis.depth_at(10, 10));
    };
    // The premise: each covers the pixel alone, all at one depth.
    const auto [large_id, large_depth] = seen({large});
    const auto [tiny_id, tiny_depth] = seen({tiny});
    const auto [other_id, other_depth] = seen({other_tiny});
    REQUIRE(large_id == 0);
    REQUIRE(tiny_id == 0);
    REQUIRE(other_id == 0);
    REQUIRE(tiny_depth == large_depth);
    REQUIRE(other_depth == large_depth);
    CHECK(seen({large, tiny}).first == 0);
    CHECK(seen({tiny, large}).first == 0);
    CHECK(seen({tiny, other_tiny}).first == 0);
    CHECK(seen({other_tiny, tiny}).first == 0);
    CHECK(seen({large, tiny, other_tiny}).first == 0);
    CHECK(seen({tiny, large, other_tiny}).first == 0);
}

TEST_CASE("degenerate, sliver and huge triangles cover exactly what the exact test says") {
    std::mt19937 rng(5);
    const int width = 64, height = 48;
    const std::int64_t limit = std::int64_t(raster::kMaxScreenCoordinate) * 256;
    std::vector<std::array<Fixed, 3>> cases;
    const auto any = [&](std::int64_t lo, std::int64_t hi) {
        return std::uniform_int_distribution<std::int64_t>(lo, hi)(rng);
    };
    for (int i = 0; i < 400; ++i) {
        const Fixed a{any(-8 * 256, 72 * 256), any(-8 * 256, 56 * 256)};
        switch (i % 8) {
            case 0:  // all three coincident
                cases.push_back({a, a, a});
                break;
            case 1:  // two coincident
                cases.push_back({a, a, Fixed{a.x + any(-4000, 4000), a.y + any(-4000, 4000)}});
                break;
            case 2: {  // collinear, on a random line through a
                const std::int64_t dx = any(-300, 300), dy = any(-300, 300);
                cases.push_back({a, Fixed{a.x + dx, a.y + dy},
                                 Fixed{a.x + dx * any(-20, 20), a.y + dy * any(-20, 20)}});
                break;
            }
            case 3: {  // a sliver: one sub-pixel step thick, many pixels long
                const std::int64_t dx = any(-60 * 256, 60 * 256), dy = any(-60 * 256, 60 * 256);
                cases.push_back({a, Fixed{a.x + dx, a.y + dy}, Fixed{a.x + dx + 1, a.y + dy}});
                break;
            }
            case 4:  // extreme aspect: a needle from far off the screen across it
                cases.push_back({Fixed{-limit + any(0, 1000), a.y},
                                 Fixed{limit - any(0, 1000), a.y + any(1, 600)},
                                 Fixed{limit - any(0, 1000), a.y + any(-600, 0)}});
                break;
            case 5:  // huge: corners near the fixed-point limit, the screen inside
                cases.push_back({Fixed{-limit + any(0, 256), -limit + any(0, 256)},
                                 Fixed{limit - any(0, 256), -limit + any(0, 256)},
                                 Fixed{any(-limit, limit), limit - any(0, 256)}});
                break;
            case 6:  // tiny: within one pixel, often covering no centre
                cases.push_back({a, Fixed{a.x + any(-256, 256), a.y + any(-256, 256)},
                                 Fixed{a.x + any(-256, 256), a.y + any(-256, 256)}});
                break;
            default:  // anything on the screen and around it
                cases.push_back({a, Fixed{any(-8 * 256, 72 * 256), any(-8 * 256, 56 * 256)},
                                 Fixed{any(-8 * 256, 72 * 256), any(-8 * 256, 56 * 256)}});
        }
    }
    for (std::size_t i = 0; i < cases.size(); ++i) {
        CAPTURE(i);
        Counts counts(width, height);
        add_triangle(counts, cases[i].data());
    }
}

TEST_CASE("coordinates beyond the fixed-point range, NaN or infinite, are dropped, never wrapped") {
    const float big = raster::kMaxScreenCoordinate;
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const float inf = std::numeric_limits<float>::infinity();
    const glm::vec3 cases[][3] = {
        {{-2 * big, 0, 0.5f}, {2 * big, 0, 0.5f}, {0, 2 * big, 0.5f}},
        {{std::nextafter(big, inf), 0, 0.5f}, {0, 10, 0.5f}, {10, 10, 0.5f}},
        {{nan, 0, 0.5f}, {10, 0, 0.5f}, {0, 10, 0.5f}},
        {{0, 0, 0.5f}, {inf, 0, 0.5f}, {0, 10, 0.5f}},
        {{0, 0, 0.5f}, {1e30f, 0, 0.5f}, {0, -1e30f, 0.5f}},
        {{0, 0, nan}, {10, 0, 0.5f}, {0, 10, 0.5f}},
    };
    for (const auto& screen : cases) {
        raster::ScreenTriangle t;
        CHECK_FALSE(raster::setup_triangle(screen, 64, 64, false, t));
    }
}

// ---- transforms in the graph --------------------------------------------------------------------

namespace {

scene::Scene one_instance(const scene::Mesh& mesh, const std::vector<glm::mat4>& chain) {
    scene::Scene s;
    std::optional<scene::NodeId> parent;
    for (std::size_t i = 0; i < chain.size(); ++i) {
        std::string name = "n";
        name += std::to_string(i);
        parent = s.add_node(name, scene::LocalTransform::from_matrix(chain[i]), parent);
    }
    s.add_instance(*parent, s.add_mesh(mesh));
    return s;
}

glm::mat4 random_trs(std::mt19937& rng, glm::vec3 sign) {
    std::uniform_real_distribution<float> u(-1.0f, 1.0f), s(0.3f, 3.0f);
    const glm::quat q = glm::normalize(glm::quat(u(rng), u(rng), u(rng), u(rng)));
    return scene::Transform::from_trs({u(rng), u(rng), u(rng)}, q,
                                      sign * glm::vec3(s(rng), s(rng), s(rng)))
        .matrix();
}

std::string error_of(const std::function<void()>& f) {
    try {
        f();
    } catch (const Error& e) {
        return e.what();
    }
    return "(no error)";
}

}  // namespace

TEST_CASE("under random mirrors and rotations, faces point outward and agree with their normals") {
    // A closed convex mesh around the origin, faceted so that each vertex carries its face's
    // normal: after any affine transform, a face's geometric normal (p2-p1)x(p3-p1) must point
    // away from the transformed centre, and the face's rendering normals, moved by M_L^-T, must
    // be that same direction, whether the path mirrors once (winding flipped), twice (not) or
    // three times.
    const scene::Mesh sphere = scene::faceted(scene::make_uv_sphere(1.0f, 12, 6));
    std::mt19937 rng(13);
    for (int trial = 0; trial < 40; ++trial) {
        CAPTURE(trial);
        std::vector<glm::mat4> chain;
        int mirrors = 0;
        for (int k = 0; k < 1 + trial % 3; ++k) {
            glm::vec3 sign(1.0f);
            for (int axis = 0; axis < 3; ++axis)
                if (rng() % 3 == 0) sign[axis] = -1.0f;
            mirrors += sign.x < 0 ? 1 : 0;
            mirrors += sign.y < 0 ? 1 : 0;
            mirrors += sign.z < 0 ? 1 : 0;
            chain.push_back(random_trs(rng, sign));
        }
        const scene::Scene s = one_instance(sphere, chain);
        const scene::Flattened f = scene::flatten(s);
        const scene::Transform& world = f.instances[0].world_from_model;
        CHECK(world.flips_handedness() == (mirrors % 2 == 1));
        const glm::vec3 centre = world.point(glm::vec3(0.0f));
        for (const glm::uvec3& t : f.soup.triangles) {
            const glm::vec3 p0 = f.soup.positions[t.x], p1 = f.soup.positions[t.y],
                            p2 = f.soup.positions[t.z];
            const glm::vec3 n = glm::cross(p1 - p0, p2 - p0);
            if (glm::length(n) < 1e-6f) continue;  // the sphere's poles have degenerate slivers
            CHECK(glm::dot(n, (p0 + p1 + p2) / 3.0f - centre) > 0.0f);
            for (const std::uint32_t v : {t.x, t.y, t.z}) {
                CHECK(glm::length(f.soup.normals[v]) == doctest::Approx(1.0f).epsilon(1e-4));
                CHECK(glm::dot(f.soup.normals[v], glm::normalize(n)) ==
                      doctest::Approx(1.0f).epsilon(1e-3));
            }
        }
    }
}

TEST_CASE("singular transforms flatten to finite unit normals, what collapses draws nothing") {
    const scene::Mesh cube = scene::make_cube(1.0f);
    raster::Camera camera;
    camera.eye = {0, 0, 4};
    camera.near = 1.0f;
    camera.far = 10.0f;
    raster::RenderOptions options;
    options.width = options.height = 32;
    for (const glm::vec3 scale :
         {glm::vec3(1, 1, 0), glm::vec3(0, 1, 1), glm::vec3(0, 0, 1), glm::vec3(0, 0, 0)}) {
        CAPTURE(scale);
        const scene::Scene s =
            one_instance(cube, {scene::Transform::scale(scale).matrix(),
                                scene::Transform::rotate(0.3f, {1, 1, 0}).matrix()});
        const scene::Flattened f = scene::flatten(s);
        CHECK(f.instances[0].world_from_model.is_singular());
        for (const glm::vec3& n : f.soup.normals) {
            CHECK(std::isfinite(n.x));
            CHECK(glm::length(n) == doctest::Approx(1.0f).epsilon(1e-4));
        }
        raster::Renderer renderer(1);
        raster::Image image;
        renderer.render(f.soup, camera, raster::Lighting::default_lighting(), options, image);
        std::size_t covered = 0;
        for (int y = 0; y < 32; ++y)
            for (int x = 0; x < 32; ++x)
                covered += renderer.visibility().triangle_at(x, y) != raster::kNoTriangle;
        // Scale (1, 1, 0) applied before the rotation keeps a square (seen at an angle); the
        // others collapse the cube to a segment or a point: no area, no pixel.
        if (scale == glm::vec3(1, 1, 0))
            CHECK(covered > 50);
        else
            CHECK(covered == 0);
        // The ray caster skips what it cannot invert, and says so.
        const scene::RaycastScene rays(s);
        CHECK(rays.skipped().size() == 1);
    }
}

TEST_CASE("a projective transform on the path is refused with the node path, not drawn wrong") {
    glm::mat4 projective(1.0f);
    projective[2][3] = -0.5f;  // a perspective row: w depends on z
    const scene::Scene s =
        one_instance(scene::make_cube(1.0f), {glm::mat4(1.0f), projective, glm::mat4(1.0f)});
    const std::string message = error_of([&] { scene::flatten(s); });
    CHECK(message.find("scene: node 'n0/n1/n2': its world transform is projective (last row 0, "
                       "0, -0.5, 1, not 0, 0, 0, 1); only affine transforms can be drawn") == 0);
    CHECK(error_of([&] { scene::RaycastScene rays(s); }) == message);

    // A last row off by rounding only is affine.
    glm::mat4 rounded(1.0f);
    rounded[0][3] = 1e-8f;
    CHECK(scene::flatten(one_instance(scene::make_cube(1.0f), {rounded})).instances.size() == 1);

    // A camera on a projective node cannot be used either.
    scene::Scene with_camera = s;
    with_camera.cameras.push_back(scene::CameraNode{"cam", 1, {}, 45.0f, {}, 0.1f, 10.0f});
    CHECK(error_of([&] {
              scene::camera_from_node(with_camera, with_camera.cameras[0], {}, {});
          }).find("projective") != std::string::npos);
}

TEST_CASE("a chain of scales that overflows is refused with a shortened node path") {
    std::vector<glm::mat4> chain(200, scene::Transform::scale(glm::vec3(10.0f)).matrix());
    const std::string message =
        error_of([&] { scene::flatten(one_instance(scene::make_cube(1.0f), chain)); });
    CHECK(message.find("scene: node 'n0/n1/n2/n3/... 192 more .../n196/n197/n198/n199': its world "
                       "transform is not finite") == 0);
}
