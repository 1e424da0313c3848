// The rasterizer: world-space triangles in, an image out.
//
//   vertex stage   world -> clip space, once per vertex
//   clip + setup   per triangle: homogeneous clipping, fixed-point edges, binning into tiles
//   per tile       coverage by integer edge tests + depth test into a visibility buffer
//                  (depth, triangle id), then each visible pixel is shaded once
//
// Setup runs over chunks of triangles in parallel and tiles are rasterized in parallel, each tile
// owned by one thread and fed its triangles in submission order, so the image is identical for
// every thread count. Equal depths keep the lower triangle index.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "raster/camera.h"
#include "raster/image.h"
#include "raster/lighting.h"
#include "raster/render_options.h"
#include "raster/triangle_soup.h"

namespace baryon::raster {

constexpr std::uint32_t kNoTriangle = 0xffffffffu;

// Per sample of each pixel: the window depth and the soup index of the visible triangle
// (kNoTriangle where only background shows). With one sample, the sample is the pixel centre.
// Stored as one plane per sample: sample s of pixel (x, y) is at (s * height + y) * width + x.
struct VisibilityBuffer {
    int width = 0;
    int height = 0;
    int samples = 1;
    std::vector<float> depth;
    std::vector<std::uint32_t> triangle;

    std::size_t index(int x, int y, int s = 0) const {
        return (std::size_t(s) * std::size_t(height) + std::size_t(y)) * std::size_t(width) +
               std::size_t(x);
    }
    std::uint32_t triangle_at(int x, int y, int s = 0) const { return triangle[index(x, y, s)]; }
    float depth_at(int x, int y, int s = 0) const { return depth[index(x, y, s)]; }
};

// What one frame took. The *_ms stages are wall times; raster_cpu_ms and shade_cpu_ms split the
// tile stage (raster_shade_ms) by the thread time of each tile's two halves, measured per tile
// with steady_clock and summed over the worker threads, so that their sum is about
// raster_shade_ms times the threads when every thread is busy (and the machine is not shared).
struct FrameStats {
    double vertex_ms = 0, setup_ms = 0, raster_shade_ms = 0, total_ms = 0;
    double vertex_lighting_ms = 0;  // within setup_ms: Gouraud's lighting of every vertex
    double raster_cpu_ms = 0;       // coverage and depth tests into the tiles' buffers
    double shade_cpu_ms = 0;        // shading the visible pixels, background of empty tiles
    std::size_t input_triangles = 0;
    std::size_t raster_triangles = 0;  // binned: after clipping, culling and dropping triangles
                                       // that miss every pixel centre
};

// Owns the worker threads and the per-frame buffers, so that rendering many frames allocates
// nothing after the first.
class Renderer {
  public:
    explicit Renderer(int threads = 0);
    ~Renderer();
    Renderer(const Renderer&) = delete;
    Renderer& operator=(const Renderer&) = delete;

    // Throws baryon::Error on invalid options, camera or soup; then renders into `out`
    // (resized to the options' size).
    void render(const TriangleSoup& soup, const Camera& camera, const Lighting& lighting,
                const RenderOptions& options, Image& out);

    // The visibility buffer of the last frame. Keeping it costs a write of 8 bytes per pixel;
    // with set_keep_visibility(false) the tiles are drawn in cache-sized buffers only and
    // visibility() is empty (0 x 0) after frames other than the depth view. Kept by default.
    void set_keep_visibility(bool keep);
    const VisibilityBuffer& visibility() const;
    const FrameStats& stats() const;
    int threads() const;

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

// The nearest and farthest view depth among the covered pixels of `vis` (whose depths are window
// depths of `camera`'s projection); unchanged when nothing is covered.
void visible_depth_range(const VisibilityBuffer& vis, const Camera& camera, float& near_out,
                         float& far_out);

// One frame with a Renderer of options.threads threads.
Image render(const TriangleSoup& soup, const Camera& camera, const Lighting& lighting,
             const RenderOptions& options);

}  // namespace baryon::raster
