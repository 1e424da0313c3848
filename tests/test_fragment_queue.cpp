// The mixed pixels of a multisampled row shaded eight fragments at a time (FragmentQueue) against
// resolve_samples() with each fragment shaded alone: the same bytes.
#include <doctest/doctest.h>

#include <cstring>
#include <random>
#include <vector>

#include "core/simd.h"
#include "raster/detail/fragment_queue.h"
#include "raster/detail/resolve.h"
#include "raster/detail/shaders.h"
#include "raster/detail/shading.h"
#include "raster/lighting.h"

using namespace baryon;
using namespace baryon::raster;

#if BARYON_SIMD
namespace {

// Random triangles with their clip-space corners, lit corners for Gouraud and a facing each,
// and rows of pixels whose samples show random ones of them (or the background).
struct MixedRows {
    TriangleSoup soup;
    std::vector<glm::vec4> clip;
    std::vector<glm::vec3> lit;  // three per triangle
    std::vector<bool> back_facing;
    Camera camera;
    Lighting lighting;

    MixedRows(std::mt19937& rng, int triangles, bool normals, bool colors, int materials) {
        std::uniform_real_distribution<float> u(-1.0f, 1.0f), w(0.5f, 3.0f);
        for (int t = 0; t < triangles; ++t) {
            for (int k = 0; k < 3; ++k) {
                soup.positions.push_back(2.0f * glm::vec3(u(rng), u(rng), u(rng)));
                if (normals)
                    soup.normals.push_back(glm::normalize(glm::vec3(u(rng), u(rng), u(rng))));
                if (colors) soup.colors.push_back(glm::vec3(0.5f + 0.5f * u(rng), 0.8f, 0.6f));
                clip.push_back({u(rng), u(rng), u(rng), w(rng)});
                lit.push_back({0.5f + 0.5f * u(rng), 0.5f + 0.5f * u(rng), 0.3f});
            }
            const auto i = std::uint32_t(3 * t);
            soup.triangles.push_back({i, i + 1, i + 2});
            soup.object_ids.push_back(0);
            soup.material_ids.push_back(std::uint32_t(t % materials));
            back_facing.push_back(t % 3 == 1);
        }
        for (int k = 0; k < materials; ++k) {
            Material m;
            m.base_color = {0.9f, 0.5f - 0.1f * float(k), 0.3f};
            m.specular = k == 1 ? 0.0f : 0.6f;
            m.shininess = 20.0f + 10.0f * float(k);
            soup.materials.push_back(m);
        }
        camera.eye = {0.3f, -0.2f, 5.0f};
        lighting.lights = {{{0.4f, 0.8f, 0.45f}, {1.0f, 0.9f, 0.8f}},
                           {{-0.6f, 0.2f, 0.7f}, {0.4f, 0.4f, 0.7f}}};
        lighting = normalized(lighting);
    }
    HomogeneousEdges edges(std::uint32_t t) const {
        return homogeneous_edges(clip[3 * t], clip[3 * t + 1], clip[3 * t + 2]);
    }
};

// Every pixel of `pixels` rows of 64 at `samples` samples through the queue and alone.
template <class Shader>
void check_rows(const MixedRows& rows, int samples, int triangles, std::mt19937& rng) {
    const ShadingInputs in(rows.soup, rows.camera, rows.lighting);
    const glm::vec3 background(0.1f, 0.2f, 0.3f);
    FragmentQueue<Shader> queue(in, samples, background);
    std::uniform_int_distribution<int> pick(-1, triangles - 1);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    const auto ndc = [](int x, glm::vec2 p) {
        return glm::vec3(0.01f * (float(x) + p.x), 0.02f * p.y, 1.0f);
    };
    const auto shade_alone = [&](std::uint32_t t, const glm::vec3& q) {
        const glm::vec3 b = perspective_barycentric(rows.edges(t), q);
        return shade_point<Shader>(in, t, b, {q.x, q.y}, rows.back_facing[t], &rows.lit[3 * t]);
    };
    int mixed = 0;
    for (int row = 0; row < 6; ++row) {
        std::vector<std::uint8_t> together(kTileSize * 3), alone(kTileSize * 3);
        for (int x = 0; x < kTileSize; ++x) {
            std::uint32_t ids[kMaxSamples];
            // A few triangles per pixel, as at a mesh's silhouette and its small triangles.
            const int a = pick(rng), b = pick(rng);
            for (int s = 0; s < samples; ++s) {
                const int id = (rng() % 3 == 0) ? b : a;
                ids[s] = id < 0 ? kNoTriangle : std::uint32_t(id);
            }
            // Triangle 0 stands for an unlit material's: shaded at once, not in the lanes.
            queue.add(
                ids, &together[std::size_t(x) * 3], [&](glm::vec2 p) { return ndc(x, p); },
                [](std::uint32_t t) { return t == 0; }, shade_alone);
            const glm::vec3 c = resolve_samples(ids, 1, samples, background,
                                                [&](std::uint32_t t, glm::vec2 p, std::uint32_t) {
                                                    return shade_alone(t, ndc(x, p));
                                                });
            write_color(&alone[std::size_t(x) * 3], c, ColorSpace::srgb);
            mixed += ids[0] != ids[samples - 1];
        }
        queue.flush(ColorSpace::srgb, [&](std::uint32_t t, auto& slot) {
            slot.edges = rows.edges(t);
            for (int k = 0; k < 3; ++k) slot.gathered[k] = rows.lit[3 * t + std::uint32_t(k)];
            Shader::gather(in, t, rows.back_facing[t], slot.gathered, slot.triangle);
        });
        CAPTURE(row);
        REQUIRE(std::memcmp(together.data(), alone.data(), together.size()) == 0);
    }
    CHECK(mixed > 100);
}

}  // namespace

TEST_CASE("mixed pixels shaded eight fragments at a time give the bytes of each shaded alone") {
    std::mt19937 rng(29);
    for (const int samples : {2, 4, 8, 16}) {
        CAPTURE(samples);
        for (const bool normals : {true, false}) {
            const MixedRows rows(rng, 40, normals, !normals, 2);
            check_rows<PhongShader>(rows, samples, 40, rng);
            check_rows<GouraudShader>(rows, samples, 40, rng);
        }
        // One material: the batches fill all eight lanes.
        const MixedRows one(rng, 12, true, true, 1);
        check_rows<PhongShader>(one, samples, 12, rng);
    }
}
#endif
