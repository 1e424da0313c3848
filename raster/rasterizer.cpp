#include "raster/rasterizer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec4.hpp>

#include "raster/barycentric.h"
#include "raster/clip.h"
#include "raster/error.h"
#include "raster/parallel.h"
#include "raster/setup.h"
#include "raster/shading.h"

namespace baryon::raster {

namespace {

constexpr int kTileSize = 64;
constexpr std::size_t kVertexBlock = 16384;
constexpr std::size_t kMinChunkTriangles = 4096;
// How far outside the viewport, in pixels, vertices may lie before the clipper cuts them.
constexpr float kGuardBandPixels = 8192.0f;

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point start) {
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// The triangles one setup task produced, and for each tile the indices of those touching it.
struct Chunk {
    std::vector<SnappedTriangle> triangles;
    std::vector<std::vector<std::uint32_t>> bins;
};

}  // namespace

void visible_depth_range(const VisibilityBuffer& vis, const Camera& camera, float& near_out,
                         float& far_out) {
    float lo = INFINITY, hi = -INFINITY;
    for (std::size_t i = 0; i < vis.depth.size(); ++i) {
        if (vis.triangle[i] == kNoTriangle) continue;
        lo = std::min(lo, vis.depth[i]);
        hi = std::max(hi, vis.depth[i]);
    }
    if (!(lo <= hi)) return;
    near_out = view_depth(camera, lo);
    far_out = view_depth(camera, hi);
}

struct Renderer::Impl {
    explicit Impl(int threads) : pool(threads) {}

    ThreadPool pool;
    VisibilityBuffer visibility;
    FrameStats stats;
    std::vector<glm::vec4> clip;
    std::vector<Chunk> chunks;
    std::vector<glm::vec3> lit;             // flat and gouraud: three lit corners per triangle
    std::vector<glm::vec3> vertex_lit;      // gouraud, when the soup allows: front, back per vertex
    std::vector<std::uint8_t> back_facing;  // per soup triangle, from its screen orientation

    // f(v) for every vertex index in [0, n), in blocks spread over the pool.
    template <class F>
    void for_each_vertex(std::size_t n, F&& f) {
        pool.parallel_for((n + kVertexBlock - 1) / kVertexBlock, [&](std::size_t b) {
            const std::size_t end = std::min(n, (b + 1) * kVertexBlock);
            for (std::size_t v = b * kVertexBlock; v < end; ++v) f(v);
        });
    }
    void vertex_stage(const TriangleSoup& soup, const glm::mat4& clip_from_world);
    void setup_chunk(Chunk& chunk, std::size_t first, std::size_t last, const ShadingInputs& in,
                     const RenderOptions& options, int tiles_x);
    void rasterize_tile(std::size_t tile, std::size_t chunk_count, int x0, int y0, int x1, int y1);
    template <ShadingMode mode, bool wireframe>
    void shade_tile(const ShadingInputs& in, const RenderOptions& options, int x0, int y0, int x1,
                    int y1, Image& out) const;
};

void Renderer::Impl::vertex_stage(const TriangleSoup& soup, const glm::mat4& clip_from_world) {
    const std::size_t n = soup.positions.size();
    clip.resize(n);
    for_each_vertex(
        n, [&](std::size_t i) { clip[i] = clip_from_world * glm::vec4(soup.positions[i], 1.0f); });
}

void Renderer::Impl::setup_chunk(Chunk& chunk, std::size_t first, std::size_t last,
                                 const ShadingInputs& in, const RenderOptions& options,
                                 int tiles_x) {
    chunk.triangles.clear();
    for (auto& bin : chunk.bins) bin.clear();

    const int width = options.width, height = options.height;
    const float w = float(width), h = float(height);
    const ClipVolume volume{1.0f + 2.0f * kGuardBandPixels / w, 1.0f + 2.0f * kGuardBandPixels / h};
    const bool needs_lighting = needs_triangle_lighting(options.shading);
    const bool vertex_lighting = !vertex_lit.empty();
    const glm::vec4* clip_positions = clip.data();

    for (std::size_t t = first; t < last; ++t) {
        const glm::uvec3 idx = in.soup->triangles[t];
        const glm::vec4 corners[3] = {clip_positions[idx.x], clip_positions[idx.y],
                                      clip_positions[idx.z]};
        const unsigned c0 = outcode(corners[0], volume), c1 = outcode(corners[1], volume),
                       c2 = outcode(corners[2], volume);
        if (c0 & c1 & c2) continue;  // wholly outside one plane

        glm::vec4 polygon[kMaxClippedVertices];
        int count = 3;
        if ((c0 | c1 | c2) == 0) {
            for (int k = 0; k < 3; ++k) polygon[k] = corners[k];
        } else {
            count = clip_triangle(corners, c0 | c1 | c2, volume, polygon);
        }

        glm::vec3 screen[kMaxClippedVertices];
        for (int k = 0; k < count; ++k) {
            const glm::vec4& c = polygon[k];
            const float inv_w = 1.0f / c.w;
            screen[k] = glm::vec3((c.x * inv_w * 0.5f + 0.5f) * w, (0.5f - c.y * inv_w * 0.5f) * h,
                                  c.z * inv_w * 0.5f + 0.5f);
        }
        bool any = false;
        for (int k = 1; k + 1 < count; ++k) {
            const glm::vec3 fan[3] = {screen[0], screen[k], screen[k + 1]};
            SnappedTriangle s;
            if (!snap_triangle(fan, width, height, options.cull_backfaces, s)) continue;
            s.source = static_cast<std::uint32_t>(t);
            const auto local = static_cast<std::uint32_t>(chunk.triangles.size());
            for (int ty = s.min_y / kTileSize; ty <= s.max_y / kTileSize; ++ty)
                for (int tx = s.min_x / kTileSize; tx <= s.max_x / kTileSize; ++tx)
                    chunk.bins[std::size_t(ty) * tiles_x + tx].push_back(local);
            back_facing[t] = s.back_facing;
            chunk.triangles.push_back(s);
            any = true;
        }
        if (any && needs_lighting) {
            if (vertex_lighting) {
                for (int k = 0; k < 3; ++k)
                    lit[t * 3 + k] = vertex_lit[std::size_t(idx[k]) * 2 + back_facing[t]];
            } else {
                light_triangle(in, static_cast<std::uint32_t>(t), options.shading, back_facing[t],
                               &lit[t * 3]);
            }
        }
    }
}

template <ShadingMode mode, bool wireframe>
void Renderer::Impl::shade_tile(const ShadingInputs& in, const RenderOptions& options, int x0,
                                int y0, int x1, int y1, Image& out) const {
    const TriangleSoup& soup = *in.soup;
    const float half_w = 0.5f * float(options.width), half_h = 0.5f * float(options.height);
    for (int y = y0; y < y1; ++y) {
        const float ndc_y = 1.0f - (float(y) + 0.5f) / half_h;
        for (int x = x0; x < x1; ++x) {
            std::uint8_t* px = out.at(x, y);
            const std::uint32_t t = visibility.triangle_at(x, y);
            if (t == kNoTriangle) {
                write_color(px, options.background);
                continue;
            }
            const glm::vec3* corners = nullptr;
            if constexpr (mode == ShadingMode::flat || mode == ShadingMode::gouraud)
                corners = &lit[std::size_t(t) * 3];
            if constexpr (mode == ShadingMode::flat && !wireframe) {
                write_color(px, corners[0]);
                continue;
            }
            const glm::uvec3 idx = soup.triangles[t];
            const glm::vec3 q((float(x) + 0.5f) / half_w - 1.0f, ndc_y, 1.0f);
            const HomogeneousEdges edges = homogeneous_edges(clip[idx.x], clip[idx.y], clip[idx.z]);
            const glm::vec3 b = perspective_barycentric(edges, q);
            glm::vec3 color = shade<mode>(in, t, b, back_facing[t], corners);
            if constexpr (wireframe)
                color = overlay_wireframe(color, edges, q, half_w, half_h, options.wireframe_color);
            write_color(px, color);
        }
    }
}

void Renderer::Impl::rasterize_tile(std::size_t tile, std::size_t chunk_count, int x0, int y0,
                                    int x1, int y1) {
    VisibilityBuffer& vis = visibility;
    const int width = vis.width;
    for (int y = y0; y < y1; ++y) {
        const std::size_t row = std::size_t(y) * width;
        std::fill(vis.depth.begin() + row + x0, vis.depth.begin() + row + x1, INFINITY);
        std::fill(vis.triangle.begin() + row + x0, vis.triangle.begin() + row + x1, kNoTriangle);
    }
    // Chunks in order, triangles in order within each: the submission order, whichever thread
    // set them up. With a strict less-than, equal depths keep the earlier triangle.
    for (std::size_t c = 0; c < chunk_count; ++c) {
        const Chunk& chunk = chunks[c];
        for (const std::uint32_t i : chunk.bins[tile]) {
            const SnappedTriangle& snapped = chunk.triangles[i];
            const std::uint32_t source = snapped.source;
            ScreenTriangle s;
            expand_triangle(snapped, s);
            for_each_covered_pixel(s, x0, y0, x1, y1, [&](int x, int y, float z) {
                const std::size_t p = std::size_t(y) * width + x;
                if (z < vis.depth[p]) {
                    vis.depth[p] = z;
                    vis.triangle[p] = source;
                }
            });
        }
    }
}

Renderer::Renderer(int threads) : impl_(std::make_unique<Impl>(threads)) {}
Renderer::~Renderer() = default;

const VisibilityBuffer& Renderer::visibility() const {
    return impl_->visibility;
}
const FrameStats& Renderer::stats() const {
    return impl_->stats;
}
int Renderer::threads() const {
    return impl_->pool.size();
}

void Renderer::render(const TriangleSoup& soup, const Camera& camera, const Lighting& lighting,
                      const RenderOptions& options, Image& out) {
    check_options(options);
    check_camera(camera);
    validate(soup);
    Impl& r = *impl_;
    const auto start = Clock::now();
    const int width = options.width, height = options.height;
    const std::size_t pixels = std::size_t(width) * height;
    if (out.width != width || out.height != height) out = Image(width, height);
    r.visibility.width = width;
    r.visibility.height = height;
    r.visibility.depth.resize(pixels);
    r.visibility.triangle.resize(pixels);

    ShadingInputs in(soup, camera, lighting);
    r.vertex_stage(soup, camera.clip_from_world(float(width) / float(height)));
    r.stats.vertex_ms = ms_since(start);

    const auto setup_start = Clock::now();
    const std::size_t triangles = soup.triangles.size();
    r.back_facing.assign(triangles, 0);
    if (needs_triangle_lighting(options.shading)) r.lit.resize(triangles * 3);
    // Gouraud lights each vertex once, from the front and from behind, when every vertex has
    // one material (and a normal of its own); otherwise each corner is lit in setup.
    r.vertex_lit.clear();
    if (options.shading == ShadingMode::gouraud && !soup.vertex_materials.empty() &&
        !soup.normals.empty()) {
        const std::size_t n = soup.positions.size();
        r.vertex_lit.resize(n * 2);
        r.for_each_vertex(n, [&](std::size_t v) {
            const Material& m = in.material_by_id(soup.vertex_materials[v]);
            const auto vi = static_cast<std::uint32_t>(v);
            r.vertex_lit[2 * v] = light_vertex(in, vi, m, 1.0f, glm::vec3(0.0f));
            r.vertex_lit[2 * v + 1] = light_vertex(in, vi, m, -1.0f, glm::vec3(0.0f));
        });
    }
    const int tiles_x = (width + kTileSize - 1) / kTileSize;
    const int tiles_y = (height + kTileSize - 1) / kTileSize;
    const std::size_t tiles = std::size_t(tiles_x) * tiles_y;
    const std::size_t per_chunk =
        std::max(kMinChunkTriangles, (triangles + 4 * r.pool.size() - 1) / (4 * r.pool.size()));
    const std::size_t chunk_count = (triangles + per_chunk - 1) / per_chunk;
    if (r.chunks.size() < chunk_count) r.chunks.resize(chunk_count);
    for (std::size_t c = 0; c < chunk_count; ++c) r.chunks[c].bins.resize(tiles);
    r.pool.parallel_for(chunk_count, [&](std::size_t c) {
        r.setup_chunk(r.chunks[c], c * per_chunk, std::min(triangles, (c + 1) * per_chunk), in,
                      options, tiles_x);
    });
    r.stats.setup_ms = ms_since(setup_start);
    r.stats.input_triangles = triangles;
    r.stats.raster_triangles = 0;
    for (std::size_t c = 0; c < chunk_count; ++c)
        r.stats.raster_triangles += r.chunks[c].triangles.size();

    const auto raster_start = Clock::now();
    const auto tile_rect = [&](std::size_t tile) {
        const int x0 = int(tile % tiles_x) * kTileSize, y0 = int(tile / tiles_x) * kTileSize;
        return glm::ivec4(x0, y0, std::min(width, x0 + kTileSize),
                          std::min(height, y0 + kTileSize));
    };
    // A tile no triangle touches is only background: one row of it is made once, then copied.
    std::uint8_t background_row[kTileSize * 3];
    write_color(background_row, options.background);
    for (int i = 1; i < kTileSize; ++i) std::copy_n(background_row, 3, background_row + i * 3);
    const auto tile_is_empty = [&](std::size_t tile) {
        for (std::size_t c = 0; c < chunk_count; ++c)
            if (!r.chunks[c].bins[tile].empty()) return false;
        return true;
    };
    const auto shade = [&](std::size_t tile) {
        const glm::ivec4 rect = tile_rect(tile);
        if (tile_is_empty(tile)) {
            for (int y = rect.y; y < rect.w; ++y)
                std::copy_n(background_row, std::size_t(rect.z - rect.x) * 3, out.at(rect.x, y));
            return;
        }
        dispatch(options.shading, [&](auto mode) {
            if (options.wireframe)
                r.shade_tile<mode.value, true>(in, options, rect.x, rect.y, rect.z, rect.w, out);
            else
                r.shade_tile<mode.value, false>(in, options, rect.x, rect.y, rect.z, rect.w, out);
        });
    };
    if (options.shading == ShadingMode::depth) {
        // The depth view needs the visible depth range before it shades anything.
        r.pool.parallel_for(tiles, [&](std::size_t tile) {
            const glm::ivec4 rect = tile_rect(tile);
            r.rasterize_tile(tile, chunk_count, rect.x, rect.y, rect.z, rect.w);
        });
        visible_depth_range(r.visibility, camera, in.depth_near, in.depth_far);
        r.pool.parallel_for(tiles, shade);
    } else {
        r.pool.parallel_for(tiles, [&](std::size_t tile) {
            const glm::ivec4 rect = tile_rect(tile);
            r.rasterize_tile(tile, chunk_count, rect.x, rect.y, rect.z, rect.w);
            shade(tile);
        });
    }
    r.stats.raster_shade_ms = ms_since(raster_start);
    r.stats.total_ms = ms_since(start);
}

Image render(const TriangleSoup& soup, const Camera& camera, const Lighting& lighting,
             const RenderOptions& options) {
    Renderer renderer(options.threads);
    Image image;
    renderer.render(soup, camera, lighting, options, image);
    return image;
}

}  // namespace baryon::raster
