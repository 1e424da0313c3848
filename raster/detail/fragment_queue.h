// The mixed pixels of one row of a tile at several samples per pixel, shaded eight fragments at a
// time. A pixel whose samples show more than one triangle is resolved by resolve_samples()'s
// rule: each triangle is shaded once at shading_point() of its samples and the colours are
// averaged in linear light. On a mesh of triangles near a pixel in size nearly every pixel is
// mixed, and shading its fragments one at a time was most of the frame. Here each fragment is
// queued with its point; at the end of the row the queued fragments of the shader's triangles
// are shaded in lanes, one triangle per lane (Shader::TriangleLanes, shade_fragments()), and
// each pixel's colours are then summed in resolve_samples()'s order, so the bytes are those of
// the one-fragment-at-a-time path.
#pragma once

#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <utility>

#include "raster/barycentric.h"
#include "raster/color_space.h"
#include "raster/detail/lanes.h"
#include "raster/detail/shading.h"
#include "raster/limits.h"
#include "raster/rasterizer.h"
#include "raster/samples.h"

namespace baryon::raster {

#if BARYON_SIMD

// Shader can shade a triangle per lane.
template <class Shader>
concept ShadesFragmentLanes = requires {
    typename Shader::TriangleLanes;
};

template <ShadesFragmentLanes Shader>
class FragmentQueue {
  public:
    // What the queue keeps of a triangle it has met: a few are kept, since the fragments of one
    // row keep returning to the same handful of triangles.
    struct Slot {
        std::uint32_t id = kNoTriangle;
        HomogeneousEdges edges{};
        typename Shader::Triangle triangle;
        glm::vec3 gathered[3]{};  // corners lit per vertex, where the shader reads them
        explicit Slot(const ShadingInputs& in) : triangle(in) {}
    };

    FragmentQueue(const ShadingInputs& in, int samples, const glm::vec3& background)
        : in_(in),
          samples_(samples),
          background_(background),
          lanes_(in),
          slots_([&]<std::size_t... i>(std::index_sequence<i...>) {
              return std::array<Slot, kSlots>{((void)i, Slot(in))...};
          }(std::make_index_sequence<kSlots>{})) {}

    // Queues the pixel written at `out` whose sample s shows ids[s]: each triangle among them
    // at ndc(shading_point()) of its samples, or, where now(t) says so, shaded at once as
    // shade_now(t, q) gives it (a triangle the lanes do not shade: an unlit material's).
    template <class Ndc, class Now, class ShadeNow>
    void add(const std::uint32_t* ids, std::uint8_t* out, Ndc&& ndc, Now&& now,
             ShadeNow&& shade_now) {
        Pixel& pixel = pixels_[std::size_t(pixel_count_++)];
        pixel.out = out;
        pixel.first = fragment_count_;
        std::uint32_t done = 0;
        for (int s = 0; s < samples_; ++s) {
            if (done & (1u << s)) continue;
            const std::uint32_t t = ids[s];
            std::uint32_t mask = 0;
            for (int k = s; k < samples_; ++k)
                if (ids[k] == t) mask |= 1u << k;
            done |= mask;
            Fragment& f = fragments_[std::size_t(fragment_count_)];
            f.weight = float(std::popcount(mask));
            if (t == kNoTriangle) {
                f.color = background_;
            } else {
                const glm::vec3 q = ndc(shading_point(samples_, mask));
                if (now(t)) {
                    f.color = shade_now(t, q);
                } else {
                    f.triangle = t;
                    f.x = q.x;
                    f.y = q.y;
                    pending_[std::size_t(pending_count_++)] = fragment_count_;
                }
            }
            ++fragment_count_;
        }
        pixel.count = fragment_count_ - pixel.first;
    }

    // Shades what was queued and writes each queued pixel, encoded in `encoding`; gather(t, slot)
    // fills slot.edges, slot.triangle and slot.gathered for triangle t.
    template <class Gather>
    void flush(ColorSpace encoding, Gather&& gather) {
        // The lanes are reused: what a short batch leaves in its unused lanes from an earlier
        // one is shaded and dropped.
        typename Shader::TriangleLanes& lanes = lanes_;
        FragmentLanes& points = points_;
        for (int i = 0; i < pending_count_;) {
            lanes.restart();
            int queued[kShadeRun];
            int count = 0;
            for (; i < pending_count_ && count < kShadeRun; ++i, ++count) {
                const Fragment& f = fragments_[std::size_t(pending_[std::size_t(i)])];
                const Slot& slot = find(f.triangle, gather);
                if (!lanes.accepts(slot.triangle)) break;
                lanes.load(count, slot.triangle);
                for (int k = 0; k < 3; ++k) set_lane(points.edge[k], count, slot.edges.e[k]);
                points.x.v[count] = f.x;
                points.y.v[count] = f.y;
                queued[count] = pending_[std::size_t(i)];
            }
            Vec3<Floats> colors;
            Shader::shade_fragments(in_, lanes, points, colors);
            for (int lane = 0; lane < count; ++lane)
                fragments_[std::size_t(queued[lane])].color =
                    glm::vec3(colors.x.v[lane], colors.y.v[lane], colors.z.v[lane]);
        }
        // resolve_samples()'s sum, fragment by fragment in the order of their first samples.
        for (int p = 0; p < pixel_count_; ++p) {
            const Pixel& pixel = pixels_[std::size_t(p)];
            glm::vec3 sum(0.0f);
            for (int k = pixel.first; k < pixel.first + pixel.count; ++k) {
                const Fragment& f = fragments_[std::size_t(k)];
                sum += f.color * f.weight;
            }
            write_color(pixel.out, sum / float(samples_), encoding);
        }
        pixel_count_ = fragment_count_ = pending_count_ = 0;
    }

  private:
    // A power of two. Triangle t is kept in slot t % kSlots: neighbouring triangles of a mesh
    // mostly have neighbouring indices, so a row's triangles rarely share a slot.
    static constexpr int kSlots = 256;
    static constexpr std::size_t kMaxFragments = std::size_t(kTileSize) * kMaxSamples;

    // Left uninitialised (a tile's queue is made for every tile): add() writes what flush()
    // reads.
    struct Fragment {
        std::uint32_t triangle;
        float x, y;    // the shading point in NDC
        float weight;  // how many of the pixel's samples show it
        glm::vec3 color;
    };
    struct Pixel {
        std::uint8_t* out;
        int first, count;  // its fragments
    };

    template <class Gather>
    const Slot& find(std::uint32_t t, Gather& gather) {
        Slot& slot = slots_[t % kSlots];
        if (slot.id != t) {
            slot.id = t;
            gather(t, slot);
        }
        return slot;
    }

    const ShadingInputs& in_;
    const int samples_;
    const glm::vec3 background_;
    typename Shader::TriangleLanes lanes_;
    FragmentLanes points_;
    std::array<Slot, kSlots> slots_;
    int pixel_count_ = 0, fragment_count_ = 0, pending_count_ = 0;
    std::array<Pixel, kTileSize> pixels_;
    std::array<Fragment, kMaxFragments> fragments_;
    std::array<int, kMaxFragments> pending_;
};

#endif  // BARYON_SIMD

// FragmentQueue<Shader> where it is used (`enabled`, and Shader has lanes), else nothing.
struct NoFragmentQueue {
    NoFragmentQueue(const ShadingInputs&, int, const glm::vec3&) {}
};
template <class Shader, bool enabled>
struct FragmentQueueFor {
    using type = NoFragmentQueue;
};
#if BARYON_SIMD
template <ShadesFragmentLanes Shader>
struct FragmentQueueFor<Shader, true> {
    using type = FragmentQueue<Shader>;
};
#endif

}  // namespace baryon::raster
