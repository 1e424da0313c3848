#include "raster/rasterizer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/mat4x4.hpp>

#include "raster/barycentric.h"
#include "raster/clip.h"
#include "raster/error.h"
#include "raster/parallel.h"
#include "raster/setup.h"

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
    std::vector<ScreenTriangle> triangles;
    std::vector<std::uint32_t> source;  // soup index of each raster triangle
    std::vector<std::vector<std::uint32_t>> bins;
};

// Everything the per-triangle and per-pixel code reads, gathered once per frame.
struct FrameInputs {
    const TriangleSoup* soup;
    const glm::vec4* clip;
    const Material* materials;
    bool single_material;
    Lighting lighting;  // normalised
    glm::vec3 eye;
    bool orthographic;
    glm::vec3 to_eye_ortho;  // orthographic: the constant direction towards the viewer
    int width, height;

    const Material& material(std::uint32_t t) const {
        return single_material ? materials[0] : materials[soup->material_ids[t]];
    }
    glm::vec3 to_eye(const glm::vec3& p) const {
        return orthographic ? to_eye_ortho : glm::normalize(eye - p);
    }
    glm::vec3 vertex_color(std::uint32_t v) const {
        return soup->colors.empty() ? glm::vec3(1.0f) : soup->colors[v];
    }
    glm::vec3 geometric_normal(const glm::uvec3& idx) const {
        const glm::vec3& p1 = soup->positions[idx.x];
        const glm::vec3 n = glm::cross(soup->positions[idx.y] - p1, soup->positions[idx.z] - p1);
        const float length = glm::length(n);
        return length > 0.0f ? n / length : glm::vec3(0.0f, 0.0f, 1.0f);
    }
};

void write_color(std::uint8_t* out, const glm::vec3& c) {
    out[0] = to_byte(c.x);
    out[1] = to_byte(c.y);
    out[2] = to_byte(c.z);
}

}  // namespace

struct Renderer::Impl {
    explicit Impl(int threads) : pool(threads) {}

    ThreadPool pool;
    VisibilityBuffer visibility;
    FrameStats stats;
    std::vector<glm::vec4> clip;
    std::vector<Chunk> chunks;
    std::vector<glm::vec3> lit;             // flat and gouraud: three lit corners per triangle
    std::vector<std::uint8_t> back_facing;  // per soup triangle, from its screen orientation

    void vertex_stage(const TriangleSoup& soup, const glm::mat4& clip_from_world);
    void setup_chunk(Chunk& chunk, std::size_t first, std::size_t last, const FrameInputs& in,
                     const RenderOptions& options, int tiles_x);
    void light_triangle(std::uint32_t t, const FrameInputs& in, ShadingMode mode);
    template <ShadingMode mode>
    void shade_tile(const FrameInputs& in, int x0, int y0, int x1, int y1, const glm::vec3& bg,
                    Image& out) const;
};

void Renderer::Impl::vertex_stage(const TriangleSoup& soup, const glm::mat4& clip_from_world) {
    const std::size_t n = soup.positions.size();
    clip.resize(n);
    const std::size_t blocks = (n + kVertexBlock - 1) / kVertexBlock;
    pool.parallel_for(blocks, [&](std::size_t b) {
        const std::size_t end = std::min(n, (b + 1) * kVertexBlock);
        for (std::size_t i = b * kVertexBlock; i < end; ++i)
            clip[i] = clip_from_world * glm::vec4(soup.positions[i], 1.0f);
    });
}

// Flat: one colour for the face, from the geometric normal at the centroid. Gouraud: each corner
// lit with its own rendering normal. Both turn the normal towards the viewer when the triangle
// is seen from behind: the geometric normal decides facing.
void Renderer::Impl::light_triangle(std::uint32_t t, const FrameInputs& in, ShadingMode mode) {
    const TriangleSoup& soup = *in.soup;
    const glm::uvec3 idx = soup.triangles[t];
    const Material& m = in.material(t);
    const float facing = back_facing[t] ? -1.0f : 1.0f;
    glm::vec3* corners = &lit[std::size_t(t) * 3];
    if (mode == ShadingMode::flat) {
        const glm::vec3 centroid =
            (soup.positions[idx.x] + soup.positions[idx.y] + soup.positions[idx.z]) / 3.0f;
        const glm::vec3 albedo =
            m.base_color *
            ((in.vertex_color(idx.x) + in.vertex_color(idx.y) + in.vertex_color(idx.z)) / 3.0f);
        const glm::vec3 n = facing * in.geometric_normal(idx);
        corners[0] = blinn_phong(m, albedo, n, in.to_eye(centroid), in.lighting);
        return;
    }
    const glm::vec3 ng = in.geometric_normal(idx);
    for (int k = 0; k < 3; ++k) {
        const std::uint32_t v = idx[k];
        const glm::vec3 n = facing * (soup.normals.empty() ? ng : soup.normals[v]);
        corners[k] = blinn_phong(m, m.base_color * in.vertex_color(v), n,
                                 in.to_eye(soup.positions[v]), in.lighting);
    }
}

void Renderer::Impl::setup_chunk(Chunk& chunk, std::size_t first, std::size_t last,
                                 const FrameInputs& in, const RenderOptions& options, int tiles_x) {
    chunk.triangles.clear();
    chunk.source.clear();
    for (auto& bin : chunk.bins) bin.clear();

    const ClipVolume volume{1.0f + 2.0f * kGuardBandPixels / float(in.width),
                            1.0f + 2.0f * kGuardBandPixels / float(in.height)};
    const float w = float(in.width), h = float(in.height);
    const bool needs_lighting =
        options.shading == ShadingMode::flat || options.shading == ShadingMode::gouraud;

    for (std::size_t t = first; t < last; ++t) {
        const glm::uvec3 idx = in.soup->triangles[t];
        const glm::vec4 corners[3] = {in.clip[idx.x], in.clip[idx.y], in.clip[idx.z]};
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
            ScreenTriangle s;
            if (!setup_triangle(fan, in.width, in.height, options.cull_backfaces, s)) continue;
            const auto local = static_cast<std::uint32_t>(chunk.triangles.size());
            for (int ty = s.min_y / kTileSize; ty <= s.max_y / kTileSize; ++ty)
                for (int tx = s.min_x / kTileSize; tx <= s.max_x / kTileSize; ++tx)
                    chunk.bins[std::size_t(ty) * tiles_x + tx].push_back(local);
            back_facing[t] = s.back_facing;
            chunk.triangles.push_back(s);
            chunk.source.push_back(static_cast<std::uint32_t>(t));
            any = true;
        }
        if (any && needs_lighting)
            light_triangle(static_cast<std::uint32_t>(t), in, options.shading);
    }
}

template <ShadingMode mode>
void Renderer::Impl::shade_tile(const FrameInputs& in, int x0, int y0, int x1, int y1,
                                const glm::vec3& bg, Image& out) const {
    const TriangleSoup& soup = *in.soup;
    const float sx = 2.0f / float(in.width), sy = 2.0f / float(in.height);
    for (int y = y0; y < y1; ++y) {
        const float ndc_y = 1.0f - (float(y) + 0.5f) * sy;
        for (int x = x0; x < x1; ++x) {
            std::uint8_t* px = out.at(x, y);
            const std::uint32_t t = visibility.triangle_at(x, y);
            if (t == kNoTriangle) {
                write_color(px, bg);
                continue;
            }
            if constexpr (mode == ShadingMode::flat) {
                write_color(px, lit[std::size_t(t) * 3]);
                continue;
            }
            const glm::uvec3 idx = soup.triangles[t];
            const float ndc_x = (float(x) + 0.5f) * sx - 1.0f;
            const glm::vec3 b = perspective_barycentric(in.clip[idx.x], in.clip[idx.y],
                                                        in.clip[idx.z], ndc_x, ndc_y);
            if constexpr (mode == ShadingMode::gouraud) {
                const glm::vec3* c = &lit[std::size_t(t) * 3];
                write_color(px, b.x * c[0] + b.y * c[1] + b.z * c[2]);
                continue;
            }
            const Material& m = in.material(t);
            glm::vec3 albedo = m.base_color;
            if (!soup.colors.empty())
                albedo *=
                    b.x * soup.colors[idx.x] + b.y * soup.colors[idx.y] + b.z * soup.colors[idx.z];
            if constexpr (mode == ShadingMode::unlit) {
                write_color(px, albedo);
                continue;
            }
            // phong: interpolate the rendering normal, renormalise, light here.
            const glm::vec3 p = b.x * soup.positions[idx.x] + b.y * soup.positions[idx.y] +
                                b.z * soup.positions[idx.z];
            glm::vec3 n(0.0f);
            if (!soup.normals.empty())
                n = b.x * soup.normals[idx.x] + b.y * soup.normals[idx.y] +
                    b.z * soup.normals[idx.z];
            const float length = glm::length(n);
            n = length > 1e-12f ? n / length : in.geometric_normal(idx);
            if (back_facing[t]) n = -n;
            write_color(px, blinn_phong(m, albedo, n, in.to_eye(p), in.lighting));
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

    static const Material kDefaultMaterial;
    FrameInputs in{&soup,
                   nullptr,
                   soup.materials.empty() ? &kDefaultMaterial : soup.materials.data(),
                   soup.materials.empty(),
                   normalized(lighting),
                   camera.eye,
                   camera.projection == Projection::orthographic,
                   glm::normalize(camera.eye - camera.target),
                   width,
                   height};

    r.vertex_stage(soup, camera.clip_from_world(float(width) / float(height)));
    in.clip = r.clip.data();
    r.stats.vertex_ms = ms_since(start);

    const auto setup_start = Clock::now();
    const std::size_t triangles = soup.triangles.size();
    r.back_facing.assign(triangles, 0);
    if (options.shading == ShadingMode::flat || options.shading == ShadingMode::gouraud)
        r.lit.resize(triangles * 3);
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
    r.pool.parallel_for(tiles, [&](std::size_t tile) {
        const int x0 = int(tile % tiles_x) * kTileSize, y0 = int(tile / tiles_x) * kTileSize;
        const int x1 = std::min(width, x0 + kTileSize), y1 = std::min(height, y0 + kTileSize);
        VisibilityBuffer& vis = r.visibility;
        for (int y = y0; y < y1; ++y) {
            const std::size_t row = std::size_t(y) * width;
            std::fill(vis.depth.begin() + row + x0, vis.depth.begin() + row + x1, INFINITY);
            std::fill(vis.triangle.begin() + row + x0, vis.triangle.begin() + row + x1,
                      kNoTriangle);
        }
        // Chunks in order, triangles in order within each: the submission order, whichever
        // thread set them up. With a strict less-than, equal depths keep the earlier triangle.
        for (std::size_t c = 0; c < chunk_count; ++c) {
            const Chunk& chunk = r.chunks[c];
            for (const std::uint32_t i : chunk.bins[tile]) {
                const std::uint32_t source = chunk.source[i];
                for_each_covered_pixel(chunk.triangles[i], x0, y0, x1, y1,
                                       [&](int x, int y, float z) {
                                           const std::size_t p = std::size_t(y) * width + x;
                                           if (z < vis.depth[p]) {
                                               vis.depth[p] = z;
                                               vis.triangle[p] = source;
                                           }
                                       });
            }
        }
        switch (options.shading) {
            case ShadingMode::flat:
                r.shade_tile<ShadingMode::flat>(in, x0, y0, x1, y1, options.background, out);
                break;
            case ShadingMode::gouraud:
                r.shade_tile<ShadingMode::gouraud>(in, x0, y0, x1, y1, options.background, out);
                break;
            case ShadingMode::phong:
                r.shade_tile<ShadingMode::phong>(in, x0, y0, x1, y1, options.background, out);
                break;
            case ShadingMode::unlit:
                r.shade_tile<ShadingMode::unlit>(in, x0, y0, x1, y1, options.background, out);
                break;
        }
    });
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
