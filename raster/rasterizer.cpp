#include "raster/rasterizer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <glm/geometric.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec4.hpp>
#include <type_traits>

#include "core/error.h"
#include "core/memory.h"
#include "core/thread_pool.h"
#include "raster/barycentric.h"
#include "raster/detail/clip.h"
#include "raster/detail/fragment_queue.h"
#include "raster/detail/resolve.h"
#include "raster/detail/setup.h"
#include "raster/detail/shade_run.h"
#include "raster/detail/shaders.h"
#include "raster/detail/shading.h"
#include "raster/detail/tile_raster.h"
#include "raster/limits.h"
#include "raster/samples.h"
#include "raster/viewport.h"

namespace baryon::raster {

namespace {

constexpr std::size_t kVertexBlock = 16384;
constexpr std::size_t kMinChunkTriangles = 4096;

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point start) {
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// What the vertex stage leaves for setup: the vertex's outcode and, when it is inside every
// plane, its snapped screen position, so that a triangle needing no clipping is set up from
// three loads. kUnsnapped marks a vertex inside every plane that still cannot be snapped (w = 0
// at the eye); its triangles take the general path, which drops them.
struct ScreenVertex {
    std::int32_t x, y;
    float z;
    std::uint32_t code;
};
constexpr unsigned kUnsnapped = 0x40;

// What one setup task produced: for each tile, the triangles touching it, in triangle order.
// A tile's bin is a chain of fixed-size blocks in one arena per chunk, so binning allocates
// nothing once the arena has grown to a frame's size, and the arena's pages are advised to be
// huge before the first frame writes them.
constexpr std::uint32_t kNoBlock = 0xffffffffu;
template <class Record, std::uint32_t capacity>
struct Bins {
    struct Block {
        Record records[capacity];
        std::uint32_t count = 0;
        std::uint32_t next = 0;  // the following block of the same tile, or kNoBlock
    };
    std::vector<Block> blocks;
    std::vector<std::uint32_t> first, last;  // per tile: its bin's first and last block

    void clear(std::size_t tiles, std::size_t expected_records) {
        first.assign(tiles, kNoBlock);
        last.assign(tiles, kNoBlock);
        blocks.clear();
        // Most triangles land in one tile, and each touched tile starts a block.
        reserve_for_writing(blocks, expected_records / capacity + tiles + 1);
    }
    bool empty(std::size_t tile) const { return first[tile] == kNoBlock; }
    void push(std::size_t tile, const Record& r) {
        std::uint32_t b = last[tile];
        if (b == kNoBlock || blocks[b].count == capacity) {
            const auto fresh = static_cast<std::uint32_t>(blocks.size());
            // Value-initialised, so zeroed: that writes the block's lines whole, and the records
            // then land in cache instead of each line being read in first (skipping it made the
            // 1 M sphere's setup 15 % slower).
            blocks.emplace_back();
            blocks.back().next = kNoBlock;
            (b == kNoBlock ? first[tile] : blocks[b].next) = fresh;
            last[tile] = b = fresh;
        }
        Block& block = blocks[b];
        block.records[block.count++] = r;
    }
    // f(record) for the tile's records in the order they were binned.
    template <class F>
    void for_each(std::size_t tile, F&& f) const {
        for (std::uint32_t b = first[tile]; b != kNoBlock; b = blocks[b].next)
            for (std::uint32_t i = 0; i < blocks[b].count; ++i) f(blocks[b].records[i]);
    }
};

// A triangle that covers one pixel centre and no other (resolve_single_pixel()), as the tiles
// need it: 12 bytes instead of a SnappedTriangle's 56, which on a mesh of pixel-sized triangles
// is most of what binning writes and the tiles read.
struct PixelRecord {
    std::uint32_t source;
    std::int16_t x, y;
    float z;
};

// A triangle whose box spans more tiles than this is kept once, in its chunk's list of large
// triangles, which every tile reads, instead of once per tile: binning memory then stays within
// kMaxBinnedTiles records per triangle however large the triangles and the image are.
constexpr int kMaxBinnedTiles = 16;

// Each chunk is written by its own thread, a triangle at a time: aligned so that no two share a
// cache line (falsely shared, they made two threads no faster than one).
struct alignas(128) Chunk {
    Bins<SnappedTriangle, 30> triangles;
    Bins<PixelRecord, 140> pixels;
    std::vector<SnappedTriangle> large;  // in triangle order
    std::size_t binned = 0;              // binned (a clipped triangle counts once per piece)

    void clear(std::size_t tiles, std::size_t expected_triangles) {
        triangles.clear(tiles, expected_triangles);
        pixels.clear(tiles, expected_triangles);
        large.clear();
        binned = 0;
    }
    bool empty(std::size_t tile) const {
        return triangles.empty(tile) && pixels.empty(tile) && large.empty();
    }
};

// One frame's fixed facts, decided before any stage runs: the image size with its viewport and
// clip volume (the guard band around it), the tiles, and how the triangles are cut into setup
// chunks.
struct Frame {
    int width, height;
    bool cull_backfaces;
    Viewport viewport;
    ClipVolume volume;
    int tiles_x, tiles_y;
    std::size_t tiles;
    std::size_t triangles, per_chunk, chunk_count;
    // The depth view reads the whole frame's visibility before it shades, unless its range is
    // given; so the visibility buffer is kept for it whatever the renderer was asked.
    bool depth_view, keep_visibility;
    // Samples per pixel, each one's offset from the pixel centre, and their spread (binning
    // takes the union of the samples' boxes).
    int samples;
    SamplePattern pattern;
    SampleSpread spread;
    ColorSpace encoding;

    Frame(const RenderOptions& options, std::size_t triangle_count, int threads, bool keep)
        : width(options.width),
          height(options.height),
          cull_backfaces(options.cull_backfaces),
          viewport(width, height),
          volume(guard_band_volume(viewport.width, viewport.height)),
          tiles_x((width + kTileSize - 1) / kTileSize),
          tiles_y((height + kTileSize - 1) / kTileSize),
          tiles(std::size_t(tiles_x) * tiles_y),
          triangles(triangle_count),
          // A few chunks per thread, so that uneven chunks still balance.
          per_chunk(std::max(kMinChunkTriangles, (triangles + 4 * threads - 1) / (4 * threads))),
          chunk_count((triangles + per_chunk - 1) / per_chunk),
          depth_view(options.shading == ShadingMode::depth && !options.depth_range),
          keep_visibility(keep || depth_view),
          samples(options.samples),
          pattern(samples),
          spread(sample_spread(samples)),
          encoding(output_color_space(options)) {}

    // Tile `tile`'s pixels [x0, x1) x [y0, y1) as (x0, y0, x1, y1).
    glm::ivec4 tile_rect(std::size_t tile) const {
        const int x0 = int(tile % tiles_x) * kTileSize, y0 = int(tile / tiles_x) * kTileSize;
        return glm::ivec4(x0, y0, std::min(width, x0 + kTileSize),
                          std::min(height, y0 + kTileSize));
    }
};

// False when the tile's rectangle [x0, x1) x [y0, y1) lies wholly outside one of the
// triangle's edges, judged at the pixel centre where each edge function is largest, moved as far
// as a sample may lie from it (`spread`) in the direction where the edge function grows.
bool tile_may_overlap(const ScreenTriangle& t, int x0, int y0, int x1, int y1,
                      const SampleSpread& spread = {}) {
    for (const EdgeFunction& e : t.edge) {
        const std::int64_t px =
            e.a > 0 ? pixel_centre(x1 - 1) + spread.max_dx : pixel_centre(x0) + spread.min_dx;
        const std::int64_t py =
            e.b > 0 ? pixel_centre(y1 - 1) + spread.max_dy : pixel_centre(y0) + spread.min_dy;
        if (e.at(px, py) < 0) return false;
    }
    return true;
}

// Bins `s`: to its one tile, to each tile it may cover when it spans a few, or to the chunk's
// list of large triangles; with one sample, a triangle with a one-pixel box that misses the
// pixel's centre is dropped instead.
void bin_triangle(Chunk& chunk, SnappedTriangle s, const Frame& frame) {
    const int tiles_x = frame.tiles_x, width = frame.width, height = frame.height;
    const int tx0 = s.min_x / kTileSize, tx1 = s.max_x / kTileSize;
    const int ty0 = s.min_y / kTileSize, ty1 = s.max_y / kTileSize;
    if (frame.samples == 1 && s.min_x == s.max_x && s.min_y == s.max_y) {
        if (!resolve_single_pixel(s)) return;
        ++chunk.binned;
        chunk.pixels.push(std::size_t(ty0) * tiles_x + tx0, {s.source, s.min_x, s.min_y, s.z[0]});
        return;
    }
    if (has_sample_mask(s, frame.samples) && !resolve_sample_mask(s, frame.pattern)) return;
    ++chunk.binned;
    if (tx0 == tx1 && ty0 == ty1) {
        chunk.triangles.push(std::size_t(ty0) * tiles_x + tx0, s);
        return;
    }
    const int box_tiles = (tx1 - tx0 + 1) * (ty1 - ty0 + 1);
    if (box_tiles > kMaxBinnedTiles) {
        chunk.large.push_back(s);
        return;
    }
    // A triangle spanning a few tiles goes to each of them; one spanning more skips the tiles
    // of its box that one of its edges rules out (a diagonal sliver touches few of them).
    const bool test_tiles = box_tiles > 4;
    ScreenTriangle edges;
    if (test_tiles) expand_edges(s, edges);
    for (int ty = ty0; ty <= ty1; ++ty)
        for (int tx = tx0; tx <= tx1; ++tx) {
            if (test_tiles &&
                !tile_may_overlap(edges, tx * kTileSize, ty * kTileSize,
                                  std::min(width, (tx + 1) * kTileSize),
                                  std::min(height, (ty + 1) * kTileSize), frame.spread))
                continue;
            chunk.triangles.push(std::size_t(ty) * tiles_x + tx, s);
        }
}

// Draws `t` into the tile's sample planes (rasterize_samples_in_tile(): plane s gets `t` moved to
// sample s). A large triangle, kept for every tile, is first tested against this one
// (`test_overlap`).
void draw_samples(const SnappedTriangle& t, const glm::ivec4& rect, TileBuffer* planes,
                  const Frame& frame, bool test_overlap) {
    // Only a triangle of a few pixels has a sample mask, so never one that needs test_overlap.
    if (t.sample_mask != 0)
        return rasterize_sample_mask(t, frame.pattern, rect.x, rect.y, rect.z, rect.w, planes);
    ScreenTriangle s;
    expand_edges(t, s);
    if (test_overlap && !tile_may_overlap(s, rect.x, rect.y, rect.z, rect.w, frame.spread)) return;
    expand_depth(t, s);
    if (frame.pattern.count == 1)
        rasterize_in_tile(s, t.source, rect.x, rect.y, rect.z, rect.w, planes[0]);
    else
        rasterize_samples_in_tile(s, frame.pattern, t.source, rect.x, rect.y, rect.z, rect.w,
                                  planes);
}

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
    bool keep_visibility = true;
    VisibilityBuffer visibility;
    // Per thread, one tile buffer per sample: grown when the sample count grows, never per frame.
    std::vector<std::vector<TileBuffer>> tile_buffers;
    std::vector<std::exception_ptr> failures;  // validate_soup(): per block
    FrameStats stats;
    std::vector<glm::vec4> clip;
    std::vector<ScreenVertex> screen;
    std::vector<Chunk> chunks;
    std::vector<glm::vec3> lit;             // flat and gouraud: three lit corners per triangle
    std::vector<glm::vec3> vertex_lit;      // gouraud, when the soup allows: front, back per vertex
    std::vector<std::uint8_t> back_facing;  // per soup triangle, from its screen orientation
    std::vector<float> column_ndc;          // per pixel column, its centre's x in NDC
    // Per worker, the time its tiles spent rasterizing and shading (FrameStats): a cache line
    // each, written by its own thread only, summed after the tile stage.
    struct alignas(64) TileClock {
        Clock::duration raster{}, shade{};
    };
    std::vector<TileClock> tile_clocks;

    // f(begin, end) for blocks of vertex indices covering [0, n), spread over the pool.
    template <class F>
    void for_each_vertex_block(std::size_t n, F&& f) {
        pool.parallel_for((n + kVertexBlock - 1) / kVertexBlock, [&](std::size_t b) {
            f(b * kVertexBlock, std::min(n, (b + 1) * kVertexBlock));
        });
    }
    // f(v) for every vertex index in [0, n).
    template <class F>
    void for_each_vertex(std::size_t n, F&& f) {
        for_each_vertex_block(n, [&](std::size_t begin, std::size_t end) {
            for (std::size_t v = begin; v < end; ++v) f(v);
        });
    }
    void validate_soup(const TriangleSoup& soup);
    // The stages of one frame, in order.
    void begin_frame(const Frame& frame, Image& out);
    void vertex_stage(const TriangleSoup& soup, const glm::mat4& clip_from_world,
                      const Frame& frame);
    template <class Shader>
    void setup_stage(const ShadingInputs& in, const Frame& frame);
    template <class Shader>
    void tile_stage(ShadingInputs& in, const RenderOptions& options, const Camera& camera,
                    const Frame& frame, Image& out);

    void light_vertices(const ShadingInputs& in);
    template <class Shader>
    void setup_chunk(Chunk& chunk, std::size_t first, std::size_t last, const ShadingInputs& in,
                     const Frame& frame);
    bool setup_clipped(Chunk& chunk, std::uint32_t t, const glm::uvec3& idx, unsigned codes,
                       const Frame& frame);
    bool tile_is_empty(std::size_t tile, const Frame& frame) const;
    // Rasterizes a tile into `planes` (one per sample), and keeps it in the frame's visibility
    // buffer when that is wanted; false for a tile no triangle touches.
    bool rasterize(std::size_t tile, const glm::ivec4& rect, TileBuffer* planes,
                   const Frame& frame);
    void rasterize_tile(std::size_t tile, const Frame& frame, const glm::ivec4& rect,
                        TileBuffer* planes) const;
    void store_visibility(const TileBuffer* planes, int samples, const glm::ivec4& rect);
    // The corners Shader's triangle t reads, lit at setup or per vertex (kCorners).
    template <class Shader>
    const glm::vec3* lit_corners(std::uint32_t t, const glm::uvec3& idx,
                                 glm::vec3 gathered[3]) const;
    // Shades [x0, x1) x [y0, y1) from planes[s], the visible triangle of sample s of pixel
    // (x0, y0) onwards, whose rows are `stride` apart.
    // Compiled apart for one sample (`multisample` false), where the sample code vanishes.
    template <class Shader, bool wireframe, bool multisample>
    void shade_tile(const ShadingInputs& in, const RenderOptions& options,
                    const std::uint32_t* const* planes, std::size_t stride, const glm::ivec4& rect,
                    Image& out) const;
};

// validate() spread over the pool. Each block records its first failure; the first failing
// block's is thrown, so the message is the one validate() would give.
void Renderer::Impl::validate_soup(const TriangleSoup& soup) {
    validate_sizes(soup);
    const auto check = [&](std::size_t n,
                           void (*part)(const TriangleSoup&, std::size_t, std::size_t)) {
        failures.assign((n + kVertexBlock - 1) / kVertexBlock, nullptr);
        pool.parallel_for(failures.size(), [&](std::size_t b) {
            try {
                part(soup, b * kVertexBlock, std::min(n, (b + 1) * kVertexBlock));
            } catch (...) {
                failures[b] = std::current_exception();
            }
        });
        for (const std::exception_ptr& failure : failures)
            if (failure) std::rethrow_exception(failure);
    };
    check(soup.positions.size(), validate_vertices);
    check(soup.triangles.size(), validate_triangles);
}

// Gouraud's light at every vertex, front and back, into vertex_lit: eight vertices of one
// material at a time, the rest one by one.
void Renderer::Impl::light_vertices(const ShadingInputs& in) {
    const TriangleSoup& soup = *in.soup;
    const std::size_t n = soup.positions.size();
    resize_for_writing(vertex_lit, n * 2);
    for_each_vertex_block(n, [&](std::size_t begin, std::size_t end) {
        std::size_t v = begin;
#if BARYON_SIMD
        const glm::vec3 orthographic_view = -in.forward;
        for (; v + kShadeRun <= end; v += kShadeRun) {
            const std::uint32_t* ids = &soup.vertex_materials[v];
            if (!std::all_of(ids + 1, ids + kShadeRun,
                             [&](std::uint32_t id) { return id == ids[0]; }))
                break;
            light_vertices_two_sided(
                in.material_by_id(ids[0]), in.lighting, &soup.positions[v], &soup.normals[v],
                soup.colors.empty() ? nullptr : &soup.colors[v], in.eye,
                in.orthographic ? &orthographic_view : nullptr, &vertex_lit[2 * v]);
        }
#endif
        for (; v < end; ++v) {
            const Material& m = in.material_by_id(soup.vertex_materials[v]);
            light_vertex_two_sided(in, static_cast<std::uint32_t>(v), m, vertex_lit[2 * v],
                                   vertex_lit[2 * v + 1]);
        }
    });
}

void Renderer::Impl::vertex_stage(const TriangleSoup& soup, const glm::mat4& clip_from_world,
                                  const Frame& frame) {
    const Viewport& viewport = frame.viewport;
    const ClipVolume& volume = frame.volume;
    const std::size_t n = soup.positions.size();
    resize_for_writing(clip, n);
    resize_for_writing(screen, n);
    for_each_vertex(n, [&](std::size_t i) {
        const glm::vec4 c = clip_from_world * glm::vec4(soup.positions[i], 1.0f);
        clip[i] = c;
        ScreenVertex& v = screen[i];
        v.code = outcode(c, volume);
        if (v.code != 0) return;
        const glm::vec3 p = viewport.to_window(c);
        v.z = p.z;
        if (!snap_vertex(p, v.x, v.y)) v.code = kUnsnapped;
    });
}

// A triangle crossing a plane: clipped in homogeneous space, then set up as a fan.
bool Renderer::Impl::setup_clipped(Chunk& chunk, std::uint32_t t, const glm::uvec3& idx,
                                   unsigned codes, const Frame& frame) {
    const glm::vec4 corners[3] = {clip[idx.x], clip[idx.y], clip[idx.z]};
    glm::vec4 polygon[kMaxClippedVertices];
    int count = 3;
    if ((codes & kAllPlanes) == 0) {
        for (int k = 0; k < 3; ++k) polygon[k] = corners[k];
    } else {
        count = clip_triangle(corners, codes & kAllPlanes, frame.volume, polygon);
    }
    glm::vec3 screen_polygon[kMaxClippedVertices];
    for (int k = 0; k < count; ++k) screen_polygon[k] = frame.viewport.to_window(polygon[k]);
    bool any = false;
    for (int k = 1; k + 1 < count; ++k) {
        const glm::vec3 fan[3] = {screen_polygon[0], screen_polygon[k], screen_polygon[k + 1]};
        SnappedTriangle s;
        if (!snap_triangle(fan, frame.width, frame.height, frame.cull_backfaces, s, frame.spread))
            continue;
        s.source = t;
        bin_triangle(chunk, s, frame);
        back_facing[t] = is_back_facing(s);
        any = true;
    }
    return any;
}

template <class Shader>
void Renderer::Impl::setup_chunk(Chunk& chunk, std::size_t first, std::size_t last,
                                 const ShadingInputs& in, const Frame& frame) {
    chunk.clear(frame.tiles, last - first);
    const bool triangle_lighting = Shader::kCorners && vertex_lit.empty();
    const ScreenVertex* vertices = screen.data();
    const glm::uvec3* soup_triangles = in.soup->triangles.data();

    for (std::size_t t = first; t < last; ++t) {
        const glm::uvec3 idx = soup_triangles[t];
        const ScreenVertex& v0 = vertices[idx.x];
        const ScreenVertex& v1 = vertices[idx.y];
        const ScreenVertex& v2 = vertices[idx.z];
        if (v0.code & v1.code & v2.code & kAllPlanes) continue;  // wholly outside one plane
        const auto source = static_cast<std::uint32_t>(t);
        bool any = false;
        if ((v0.code | v1.code | v2.code) == 0) {
            const std::int32_t x[3] = {v0.x, v1.x, v2.x}, y[3] = {v0.y, v1.y, v2.y};
            const float z[3] = {v0.z, v1.z, v2.z};
            SnappedTriangle s;
            if (accept_snapped(x, y, z, frame.width, frame.height, frame.cull_backfaces, s,
                               frame.spread)) {
                s.source = source;
                bin_triangle(chunk, s, frame);
                back_facing[t] = is_back_facing(s);
                any = true;
            }
        } else {
            any = setup_clipped(chunk, source, idx, v0.code | v1.code | v2.code, frame);
        }
        if constexpr (Shader::kCorners)
            if (any && triangle_lighting)
                Shader::light_corners(in, source, back_facing[t] != 0, &lit[t * 3]);
    }
}

template <class Shader>
const glm::vec3* Renderer::Impl::lit_corners(std::uint32_t t, const glm::uvec3& idx,
                                             glm::vec3 gathered[3]) const {
    if constexpr (!Shader::kCorners) {
        return nullptr;
    } else {
        if (lights_vertices<Shader>() && !vertex_lit.empty()) {
            for (int k = 0; k < 3; ++k)
                gathered[k] = vertex_lit[std::size_t(idx[k]) * 2 + back_facing[t]];
            return gathered;
        }
        return &lit[std::size_t(t) * 3];
    }
}

// The per-pixel lambda of shade_tile() is inlined into its loop like the code it replaced.
#define BARYON_INLINE_LAMBDA __attribute__((always_inline))

template <class Shader, bool wireframe, bool multisample>
void Renderer::Impl::shade_tile(const ShadingInputs& in, const RenderOptions& options,
                                const std::uint32_t* const* planes, std::size_t stride,
                                const glm::ivec4& rect, Image& out) const {
    const int x0 = rect.x, y0 = rect.y, x1 = rect.z, y1 = rect.w;
    const TriangleSoup& soup = *in.soup;
    const Viewport viewport(options.width, options.height);
    const float half_w = viewport.half_width(), half_h = viewport.half_height();
    // Copied: pixel writes could alias `in` as far as the compiler knows, and the loop below
    // then reloads a member each pixel where a local stays in a register.
    const ColorSpace encoding = in.encoding;
    const int samples = multisample ? options.samples : 1;
    std::uint8_t background[3 * kShadeRun];  // eight pixels of it
    write_colors(background, kShadeRun, options.background, encoding);
    // Neighbouring pixels mostly show the same triangle: what the shader reads of it is kept.
    std::uint32_t current = kNoTriangle;
    bool current_unlit = false;  // the current triangle's material is unlit (lit shaders only)
    const bool any_unlit = Shader::kLit && in.any_unlit;
    HomogeneousEdges edges{};
    glm::vec3 gathered[3];  // corners lit per vertex, for the current triangle
    // Made once and gathered into in place: one slot per shader, no copy per triangle.
    typename Shader::Triangle triangle(in);
    typename UnlitShader::Triangle unlit_triangle(in);
    const auto select = [&](std::uint32_t t) {
        if (t == current) return;
        current = t;
        const glm::uvec3 idx = soup.triangles[t];
        if (any_unlit) current_unlit = in.is_unlit(t);
        if (Shader::kBarycentric || wireframe || current_unlit)
            edges = homogeneous_edges(clip[idx.x], clip[idx.y], clip[idx.z]);
        if (current_unlit) {
            UnlitShader::gather(in, t, false, nullptr, unlit_triangle);
            return;
        }
        Shader::gather(in, t, back_facing[t] != 0, lit_corners<Shader>(t, idx, gathered), triangle);
    };
    // The current triangle's colour at q (NDC), by Shader or by UnlitShader for an unlit
    // material's triangle in a lit mode.
    const auto shade_at = [&](const glm::vec3& q) BARYON_INLINE_LAMBDA {
        const auto at = [&]<class S>(const typename S::Triangle& tri) BARYON_INLINE_LAMBDA {
            Vec3<float> b{};
            if constexpr (S::kBarycentric) b = from_glm<float>(perspective_barycentric(edges, q));
            return to_glm(S::template shade<float>(in, tri, b, {q.x, q.y}));
        };
        if (any_unlit && current_unlit) return at.template operator()<UnlitShader>(unlit_triangle);
        return at.template operator()<Shader>(triangle);
    };
    // Sample s of pixel (x, y) in NDC; the centre, for one sample, is column_ndc and ndc_y.
    glm::vec2 points[kMaxSamples];
    for (int s = 0; s < samples; ++s) points[s] = sample_point(samples, s);
    const auto sample_ndc = [&](int x, int y, glm::vec2 p) {
        return viewport.ndc_point(float(x) + p.x, float(y) + p.y);
    };
    // The wireframe over the current triangle's colour at its samples in `mask` (at the centre
    // with one sample, as overlay_wireframe() has always drawn it).
    const auto wire = [&](glm::vec3 color, int x, int y, const glm::vec3& centre,
                          std::uint32_t mask) {
        if (samples == 1)
            return overlay_wireframe(color, edges, centre, half_w, half_h, options.wireframe_color);
        glm::vec3 q[kMaxSamples];
        int count = 0;
        for (int s = 0; s < samples; ++s)
            if (mask & (1u << s)) q[count++] = sample_ndc(x, y, points[s]);
        return overlay_wireframe_samples(color, edges, q, count, half_w, half_h,
                                         options.wireframe_color);
    };
    const std::uint32_t all_samples = (1u << samples) - 1u;
    // A pixel whose samples show more than one triangle (or background): resolve_samples(),
    // each triangle shaded at the centroid of its samples.
    const auto resolve = [&](const std::uint32_t* const* rows, int x, int y, std::uint8_t* px) {
        std::uint32_t ids[kMaxSamples];
        for (int s = 0; s < samples; ++s) ids[s] = rows[s][x - x0];
        const glm::vec3 c = resolve_samples(ids, 1, samples, options.background,
                                            [&](std::uint32_t t, glm::vec2 p, std::uint32_t m) {
                                                select(t);
                                                const glm::vec3 q = sample_ndc(x, y, p);
                                                glm::vec3 color = shade_at(q);
                                                if constexpr (wireframe)
                                                    color = wire(color, x, y, q, m);
                                                return color;
                                            });
        write_color(px, c, encoding);
    };
    // Mixed pixels queued and shaded eight fragments at a time, for the shaders that can.
    constexpr bool batched =
        multisample && !wireframe &&
        !std::is_same_v<typename FragmentQueueFor<Shader, true>::type, NoFragmentQueue>;
    typename FragmentQueueFor<Shader, batched>::type queue(in, samples, options.background);
    const auto queue_pixel = [&](const std::uint32_t* const* rows, int x, int y, std::uint8_t* px) {
        if constexpr (batched) {
            std::uint32_t ids[kMaxSamples];
            for (int s = 0; s < samples; ++s) ids[s] = rows[s][x - x0];
            queue.add(
                ids, px, [&](glm::vec2 p) { return sample_ndc(x, y, p); },
                [&](std::uint32_t t) { return (any_unlit && in.is_unlit(t)) || in.is_textured(t); },
                [&](std::uint32_t t, const glm::vec3& q) {
                    select(t);
                    return shade_at(q);
                });
        }
    };
    const auto gather_slot = [&](std::uint32_t t, auto& slot) {
        const glm::uvec3 idx = soup.triangles[t];
        slot.edges = homogeneous_edges(clip[idx.x], clip[idx.y], clip[idx.z]);
        Shader::gather(in, t, back_facing[t] != 0, lit_corners<Shader>(t, idx, slot.gathered),
                       slot.triangle);
    };
    const std::uint32_t* rows[kMaxSamples];
    for (int y = y0; y < y1; ++y) {
        const float ndc_y = viewport.ndc_y(y);
        for (int s = 0; s < samples; ++s) rows[s] = planes[s] + std::size_t(y - y0) * stride;
        const std::uint32_t* row = rows[0];
        // Every sample of pixel i (from x0) shows t.
        const auto uniform = [&](int i, std::uint32_t t) {
            for (int s = 1; s < samples; ++s)
                if (rows[s][i] != t) return false;
            return true;
        };
        // Pixels [from, to) (from x0) all show t, every sample of each.
        const auto shows = [&](int from, int to, std::uint32_t t) {
            for (int k = from; k < to; ++k)
                if (row[k] != t || (multisample && !uniform(k, t))) return false;
            return true;
        };
        for (int x = x0; x < x1;) {
            std::uint8_t* px = out.at(x, y);
            const std::uint32_t t = row[x - x0];
            if (multisample && !uniform(x - x0, t)) {
                if constexpr (batched)
                    queue_pixel(rows, x, y, px);
                else
                    resolve(rows, x, y, px);
                ++x;
                continue;
            }
            if (t == kNoTriangle) {
                // Eight background pixels in a row are one copy.
                if (x + kShadeRun <= x1 && shows(x - x0 + 1, x - x0 + kShadeRun, t)) {
                    std::memcpy(px, background, sizeof background);
                    x += kShadeRun;
                    continue;
                }
                px[0] = background[0];
                px[1] = background[1];
                px[2] = background[2];
                ++x;
                continue;
            }
            select(t);
#if BARYON_SIMD
            if constexpr (Shader::kRuns && !wireframe) {
                // Eight pixels of one triangle in a row (every sample of each showing it) are
                // shaded together; so are the whole groups of eight that follow them, where the
                // shader shares work across a longer run.
                const int i = x - x0;
                if (x + kShadeRun <= x1 && !(any_unlit && current_unlit) &&
                    shows(i + 1, i + kShadeRun, t)) {
                    int run = kShadeRun;
                    if (Shader::long_runs(triangle))
                        while (x + run + kShadeRun <= x1 && shows(i + run, i + run + kShadeRun, t))
                            run += kShadeRun;
                    Shader::shade_run(in, triangle, edges, &column_ndc[std::size_t(x)], ndc_y, run,
                                      px);
                    x += run;
                    continue;
                }
            }
#endif
            const glm::vec3 q(column_ndc[std::size_t(x)], ndc_y, 1.0f);
            glm::vec3 color = shade_at(q);
            if constexpr (wireframe) color = wire(color, x, y, q, all_samples);
            write_color(px, color, encoding);
            ++x;
        }
        if constexpr (batched) queue.flush(encoding, gather_slot);
    }
}

void Renderer::Impl::rasterize_tile(std::size_t tile, const Frame& frame, const glm::ivec4& rect,
                                    TileBuffer* planes) const {
    for (int s = 0; s < frame.samples; ++s) planes[s].clear(kNoTriangle);
    // Chunks in order, triangles in order within each: the submission order, whichever thread
    // set them up. With a strict less-than, equal depths keep the earlier triangle.
    // Each chunk's binned and large triangles are merged by triangle index.
    for (std::size_t c = 0; c < frame.chunk_count; ++c) {
        const std::vector<SnappedTriangle>& large = chunks[c].large;
        std::size_t next_large = 0;
        const auto draw_large_before = [&](std::uint32_t source) {
            for (; next_large < large.size() && large[next_large].source < source; ++next_large)
                draw_samples(large[next_large], rect, planes, frame, true);
        };
        chunks[c].triangles.for_each(tile, [&](const SnappedTriangle& snapped) {
            draw_large_before(snapped.source);
            draw_samples(snapped, rect, planes, frame, false);
        });
        draw_large_before(kNoTriangle);
    }
    // Then the one-pixel triangles, out of submission order but with the order's outcome: the
    // nearest wins and, of equal depths, the earliest triangle, which is the one with the lower
    // index. So each pixel ends with what drawing everything in order gives it.
    TileBuffer& plane = planes[0];
    for (std::size_t c = 0; c < frame.chunk_count; ++c)
        chunks[c].pixels.for_each(tile, [&](const PixelRecord& r) {
            const int p = (r.y - rect.y) * kTileSize + (r.x - rect.x);
            if (r.z < plane.depth[p] || (r.z == plane.depth[p] && r.source < plane.triangle[p])) {
                plane.depth[p] = r.z;
                plane.triangle[p] = r.source;
            }
        });
}

void Renderer::Impl::store_visibility(const TileBuffer* planes, int samples,
                                      const glm::ivec4& rect) {
    for (int s = 0; s < samples; ++s)
        for (int y = rect.y; y < rect.w; ++y) {
            const std::size_t row = visibility.index(rect.x, y, s);
            const int from = (y - rect.y) * kTileSize;
            std::copy_n(planes[s].depth + from, rect.z - rect.x, visibility.depth.begin() + row);
            std::copy_n(planes[s].triangle + from, rect.z - rect.x,
                        visibility.triangle.begin() + row);
        }
}

// The frame's buffers at its size: the image, the visibility buffer (or none), a tile buffer
// per sample and thread.
void Renderer::Impl::begin_frame(const Frame& frame, Image& out) {
    if (out.width != frame.width || out.height != frame.height)
        out = Image(frame.width, frame.height);
    out.encoding = frame.encoding;
    const std::size_t samples = std::size_t(frame.width) * frame.height * frame.samples;
    visibility.width = frame.keep_visibility ? frame.width : 0;
    visibility.height = frame.keep_visibility ? frame.height : 0;
    visibility.samples = frame.samples;
    resize_for_writing(visibility.depth, frame.keep_visibility ? samples : 0);
    resize_for_writing(visibility.triangle, frame.keep_visibility ? samples : 0);
    tile_buffers.resize(std::size_t(pool.size()));
    for (std::vector<TileBuffer>& planes : tile_buffers)
        if (planes.size() < std::size_t(frame.samples)) planes.resize(std::size_t(frame.samples));
}

// Lighting that Shader needs before the tiles (per vertex or per triangle), clipping, setup and
// binning, over the chunks of triangles in parallel.
template <class Shader>
void Renderer::Impl::setup_stage(const ShadingInputs& in, const Frame& frame) {
    const auto setup_start = Clock::now();
    const TriangleSoup& soup = *in.soup;
    // Only triangles that were set up are shaded, and setup writes their entries: no clearing.
    resize_for_writing(back_facing, frame.triangles);
    // Gouraud lights each vertex once, from the front and from behind, when every vertex has
    // one material (and a normal of its own); otherwise each corner is lit in setup.
    vertex_lit.clear();
    stats.vertex_lighting_ms = 0;
    if constexpr (Shader::kCorners) {
        if (lights_vertices<Shader>() && !soup.vertex_materials.empty() && !soup.normals.empty()) {
            const auto lighting_start = Clock::now();
            light_vertices(in);
            stats.vertex_lighting_ms = ms_since(lighting_start);
        } else
            resize_for_writing(lit, frame.triangles * 3);
    }
    column_ndc.resize(std::size_t(frame.width));
    for (int x = 0; x < frame.width; ++x) column_ndc[std::size_t(x)] = frame.viewport.ndc_x(x);
    if (chunks.size() < frame.chunk_count) chunks.resize(frame.chunk_count);
    pool.parallel_for(frame.chunk_count, [&](std::size_t c) {
        setup_chunk<Shader>(chunks[c], c * frame.per_chunk,
                            std::min(frame.triangles, (c + 1) * frame.per_chunk), in, frame);
    });
    stats.setup_ms = ms_since(setup_start);
    stats.input_triangles = frame.triangles;
    stats.raster_triangles = 0;
    for (std::size_t c = 0; c < frame.chunk_count; ++c) stats.raster_triangles += chunks[c].binned;
}

bool Renderer::Impl::tile_is_empty(std::size_t tile, const Frame& frame) const {
    for (std::size_t c = 0; c < frame.chunk_count; ++c)
        if (!chunks[c].empty(tile)) return false;
    return true;
}

bool Renderer::Impl::rasterize(std::size_t tile, const glm::ivec4& rect, TileBuffer* planes,
                               const Frame& frame) {
    if (tile_is_empty(tile, frame)) {
        if (frame.keep_visibility) {
            for (int s = 0; s < frame.samples; ++s) planes[s].clear(kNoTriangle);
            store_visibility(planes, frame.samples, rect);
        }
        return false;
    }
    rasterize_tile(tile, frame, rect, planes);
    if (frame.keep_visibility) store_visibility(planes, frame.samples, rect);
    return true;
}

// Coverage and shading, tile by tile in parallel: each tile is rasterized into its thread's
// tile buffer and shaded from there while it is in cache, except in the depth view, which needs
// the whole frame's visible depth range before it shades anything.
template <class Shader>
void Renderer::Impl::tile_stage(ShadingInputs& in, const RenderOptions& options,
                                const Camera& camera, const Frame& frame, Image& out) {
    const auto raster_start = Clock::now();
    tile_clocks.assign(std::size_t(pool.size()), TileClock{});
    // A tile no triangle touches is only background: one row of it is made once, then copied.
    std::uint8_t background_row[kTileSize * 3];
    write_colors(background_row, kTileSize, options.background, frame.encoding);
    const auto fill_background = [&](const glm::ivec4& rect) {
        for (int y = rect.y; y < rect.w; ++y)
            std::copy_n(background_row, std::size_t(rect.z - rect.x) * 3, out.at(rect.x, y));
    };
    const auto shade = [&](const std::uint32_t* const* planes, std::size_t stride,
                           const glm::ivec4& rect) {
        const bool multisample = options.samples > 1;
        if (options.wireframe && multisample)
            shade_tile<Shader, true, true>(in, options, planes, stride, rect, out);
        else if (options.wireframe)
            shade_tile<Shader, true, false>(in, options, planes, stride, rect, out);
        else if (multisample)
            shade_tile<Shader, false, true>(in, options, planes, stride, rect, out);
        else
            shade_tile<Shader, false, false>(in, options, planes, stride, rect, out);
    };
    // The time since `start` added to `into`; returns now, the start of what follows.
    const auto lap = [](Clock::time_point start, Clock::duration& into) {
        const auto now = Clock::now();
        into += now - start;
        return now;
    };
    if (frame.depth_view) {
        pool.parallel_for_workers(frame.tiles, [&](std::size_t tile, int worker) {
            const auto start = Clock::now();
            rasterize(tile, frame.tile_rect(tile), tile_buffers[std::size_t(worker)].data(), frame);
            lap(start, tile_clocks[std::size_t(worker)].raster);
        });
        visible_depth_range(visibility, camera, in.depth_near, in.depth_far);
        pool.parallel_for_workers(frame.tiles, [&](std::size_t tile, int worker) {
            const auto start = Clock::now();
            const glm::ivec4 rect = frame.tile_rect(tile);
            if (tile_is_empty(tile, frame)) {
                fill_background(rect);
            } else {
                const std::uint32_t* planes[kMaxSamples];
                for (int s = 0; s < frame.samples; ++s)
                    planes[s] = &visibility.triangle[visibility.index(rect.x, rect.y, s)];
                shade(planes, std::size_t(frame.width), rect);
            }
            lap(start, tile_clocks[std::size_t(worker)].shade);
        });
    } else {
        pool.parallel_for_workers(frame.tiles, [&](std::size_t tile, int worker) {
            TileClock& clock = tile_clocks[std::size_t(worker)];
            const auto start = Clock::now();
            const glm::ivec4 rect = frame.tile_rect(tile);
            TileBuffer* buffers = tile_buffers[std::size_t(worker)].data();
            const bool drawn = rasterize(tile, rect, buffers, frame);
            const auto shade_start = lap(start, clock.raster);
            if (!drawn) {
                fill_background(rect);
            } else {
                const std::uint32_t* planes[kMaxSamples];
                for (int s = 0; s < frame.samples; ++s) planes[s] = buffers[s].triangle;
                shade(planes, kTileSize, rect);
            }
            lap(shade_start, clock.shade);
        });
    }
    stats.raster_shade_ms = ms_since(raster_start);
    Clock::duration raster{}, shading{};
    for (const TileClock& c : tile_clocks) {
        raster += c.raster;
        shading += c.shade;
    }
    stats.raster_cpu_ms = std::chrono::duration<double, std::milli>(raster).count();
    stats.shade_cpu_ms = std::chrono::duration<double, std::milli>(shading).count();
}

Renderer::Renderer(int threads) : impl_(std::make_unique<Impl>(threads)) {}
Renderer::~Renderer() = default;

void Renderer::set_keep_visibility(bool keep) {
    impl_->keep_visibility = keep;
}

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
    Impl& r = *impl_;
    r.validate_soup(soup);
    const auto start = Clock::now();
    const Frame frame(options, soup.triangles.size(), r.pool.size(), r.keep_visibility);
    r.begin_frame(frame, out);
    ShadingInputs in(soup, camera, lighting);
    in.set_options(options);
    r.vertex_stage(soup, camera.clip_from_world(frame.viewport.aspect()), frame);
    in.clip = r.clip.data();
    r.stats.vertex_ms = ms_since(start);
    // The shading mode is chosen here, once per frame: setup and the tile loop are compiled
    // for each shader.
    dispatch(options.shading, [&](auto shader) {
        using Shader = typename decltype(shader)::type;
        r.setup_stage<Shader>(in, frame);
        r.tile_stage<Shader>(in, options, camera, frame, out);
    });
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
