// baryon_osmesa_bench: the scene `baryon bench` renders, seen through the same camera and lit by
// the same lights, drawn by Mesa's llvmpipe through OSMesa, and timed the same way, so that the
// two programs' JSON can be read side by side. Fixed-function OpenGL stands in for Baryon's
// shading: per-vertex lighting is Gouraud (lit at the vertices, colours interpolated).
//
//   baryon_osmesa_bench SCENE [--size WxH] [--shading gouraud|unlit|flat] [--frames N]
//                             [--samples N] [--color-space linear|srgb] [--output OUT.png] [--json]
//
// A textured scene (the first textured material's base-colour texture) is drawn with that texture
// in GL_SRGB8_ALPHA8, mip-mapped by glGenerateMipmap, with the material's sampler, modulating the
// vertex colour. The geometry goes into buffer objects once; a frame is glClear + glDrawElements + glFinish,
// Mesa's fast path, plus the resolve when multisampling. llvmpipe takes its thread count from
// LP_NUM_THREADS.
#include <sys/resource.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <glm/gtc/type_ptr.hpp>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "bench/gl_framebuffer.h"
#include "core/error.h"
#include "raster/camera.h"
#include "raster/image.h"
#include "raster/lighting.h"
#include "raster/render_options.h"
#include "raster/samples.h"
#include "raster/triangle_soup.h"
#include "scenegraph/builtin_scenes.h"
#include "scenegraph/flatten.h"
#include "scenegraph/io/load.h"

namespace {

using namespace baryon;
using Clock = std::chrono::steady_clock;

const char* const kUsage =
    R"(usage: baryon_osmesa_bench SCENE [--size WxH] [--shading gouraud|unlit|flat] [--frames N]
                           [--samples N] [--color-space linear|srgb] [--output OUT.png] [--json]

Loads and flattens SCENE as `baryon bench` does (a scene file, or builtin:default,
builtin:sphere:N, builtin:grid:N), chooses the same camera and lights, uploads the triangles
into OpenGL buffer objects once and times --frames frames (default 20) of glClear +
glDrawElements + glFinish at --size (default 1920x1080) with Mesa's llvmpipe through OSMesa.
llvmpipe's thread count comes from the environment: LP_NUM_THREADS=N (default: every core).

  --shading MODE      gouraud (default; fixed-function per-vertex lighting), unlit (vertex
                      colours), flat (GL_FLAT: the provoking vertex's colour, not the face's)
  --frames N          frames to render (1..10000)
  --samples N         samples per pixel, 1, 2, 4, 8 or 16 (default 1), as far as llvmpipe has
                      them (GL_MAX_SAMPLES): drawn into a multisampled framebuffer object and
                      resolved into a single-sample one by glBlitFramebuffer within the frame
  --color-space S     linear (default: the bytes GL computes) or srgb (an sRGB colour buffer
                      with GL_FRAMEBUFFER_SRGB, as Baryon's default for these modes)
  --output OUT.png    write the last frame
  --json              print one JSON object
)";

// Bad arguments: exit 2. Everything else that fails (the scene, OSMesa): exit 1.
class UsageError : public std::runtime_error {
  public:
    explicit UsageError(const std::string& message) : std::runtime_error(message) {}
};

struct Options {
    std::string scene;
    int width = 1920;
    int height = 1080;
    raster::ShadingMode shading = raster::ShadingMode::gouraud;
    int frames = 20;
    int samples = 1;
    raster::ColorSpace color_space = raster::ColorSpace::linear;
    std::optional<std::filesystem::path> output;
    bool json = false;
};

int parse_int(const std::string& flag, const std::string& text, int lo, int hi) {
    int v = 0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
    if (ec != std::errc() || end != text.data() + text.size() || v < lo || v > hi)
        throw UsageError(flag + ": expected a whole number from " + std::to_string(lo) + " to " +
                         std::to_string(hi) + ", got '" + text + "'");
    return v;
}

Options parse_args(const std::vector<std::string>& args) {
    Options o;
    bool have_scene = false;
    for (std::size_t i = 0; i < args.size(); ++i) {
        const std::string& flag = args[i];
        const auto value = [&]() -> const std::string& {
            if (i + 1 >= args.size()) throw UsageError(flag + " needs a value");
            return args[++i];
        };
        if (flag == "--size") {
            const std::string& text = value();
            const std::size_t x = text.find('x');
            if (x == std::string::npos)
                throw UsageError("--size: expected WxH, got '" + text + "'");
            o.width = parse_int(flag, text.substr(0, x), 1, raster::kMaxImageDimension);
            o.height = parse_int(flag, text.substr(x + 1), 1, raster::kMaxImageDimension);
        } else if (flag == "--shading") {
            const std::string& name = value();
            const auto mode = raster::parse_shading_mode(name);
            if (!mode ||
                (*mode != raster::ShadingMode::gouraud && *mode != raster::ShadingMode::unlit &&
                 *mode != raster::ShadingMode::flat))
                throw UsageError("--shading: '" + name +
                                 "' is not one of gouraud, unlit, flat (fixed-function GL has no "
                                 "per-pixel lighting)");
            o.shading = *mode;
        } else if (flag == "--frames") {
            o.frames = parse_int(flag, value(), 1, 10000);
        } else if (flag == "--samples") {
            o.samples = parse_int(flag, value(), 1, raster::kMaxSamples);
            if (!raster::is_sample_count(o.samples))
                throw UsageError("--samples must be 1, 2, 4, 8 or 16");
        } else if (flag == "--color-space") {
            const std::string& name = value();
            const auto space = raster::parse_color_space(name);
            if (!space)
                throw UsageError("--color-space: unknown colour space '" + name +
                                 "' (linear, srgb)");
            o.color_space = *space;
        } else if (flag == "--output" || flag == "-o") {
            o.output = value();
        } else if (flag == "--json") {
            o.json = true;
        } else if (flag == "--threads") {
            throw UsageError(
                "--threads: llvmpipe reads its thread count from the environment; "
                "run with LP_NUM_THREADS=N");
        } else if (!flag.empty() && flag[0] == '-') {
            throw UsageError("unknown option '" + flag + "'");
        } else {
            if (have_scene) throw UsageError("more than one scene given");
            o.scene = flag;
            have_scene = true;
        }
    }
    if (!have_scene) throw UsageError("give a SCENE (a file, or builtin:...)");
    return o;
}

double ms_since(Clock::time_point start) {
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// What llvmpipe uses: LP_NUM_THREADS when set, else one thread per core (none on one core,
// where the calling thread rasterizes).
int llvmpipe_threads() {
    if (const char* env = std::getenv("LP_NUM_THREADS")) return std::atoi(env);
    const unsigned cores = std::thread::hardware_concurrency();
    return cores > 1 ? int(cores) : 0;
}

// The soup as OpenGL draws it: per-vertex arrays and an index list grouped by the specular
// term, the one part of a material that cannot ride along as a vertex colour.
struct GlMesh {
    // Per GL vertex. The positions and normals are the soup's own unless it had to be unshared.
    std::span<const glm::vec3> positions, normals;
    std::vector<glm::vec3> own_positions, own_normals;
    std::vector<glm::vec3> colors;  // albedo: material base colour * vertex colour
    // Texture coordinates with the texture's KHR_texture_transform applied; empty untextured.
    std::vector<glm::vec2> uvs;
    std::vector<std::uint32_t> indices;
    struct Draw {
        float specular = 0.0f, shininess = 0.0f;
        std::size_t first = 0, count = 0;  // in indices
    };
    std::vector<Draw> draws;
};

// The one texture the bench draws with: the first textured material's, when the soup has texture
// coordinates. Fixed-function GL binds one texture for the draw; a scene whose materials use
// other textures or none gets a warning, and is drawn with this one throughout.
const raster::TextureBinding* bench_texture(const raster::TriangleSoup& soup,
                                            std::vector<std::string>& warnings) {
    if (soup.uvs.empty()) return nullptr;
    const raster::TextureBinding* found = nullptr;
    bool several = false, untextured = false;
    for (const raster::Material& m : soup.materials) {
        const raster::TextureBinding& b = m.base_color_texture;
        untextured = untextured || !b;
        if (b && !found) found = &b;
        several = several || (b && b.texture != found->texture);
    }
    if (found && (several || untextured))
        warnings.push_back("llvmpipe draws every triangle with one texture, '" +
                           found->texture->name() + "'; this scene's materials differ");
    return found;
}

GlMesh make_gl_mesh(const raster::TriangleSoup& soup, bool lit,
                    const raster::TextureBinding* texture) {
    const raster::Material default_material;
    const auto material = [&](std::size_t t) -> const raster::Material& {
        return soup.materials.empty() ? default_material : soup.materials[soup.material_ids[t]];
    };
    const auto vertex_color = [&](std::uint32_t v) {
        return soup.colors.empty() ? glm::vec3(1.0f) : soup.colors[v];
    };
    const std::size_t n = soup.triangle_count();

    // A vertex shared by triangles of different materials needs one colour per material; a soup
    // without normals is lit with each face's geometric normal, as Baryon does. Either way every
    // triangle gets vertices of its own.
    bool unshare = lit && soup.normals.empty();
    if (!soup.materials.empty() && !unshare) {
        std::vector<std::uint32_t> owner(soup.positions.size(), UINT32_MAX);
        for (std::size_t t = 0; t < n && !unshare; ++t)
            for (int k = 0; k < 3; ++k) {
                std::uint32_t& o = owner[soup.triangles[t][k]];
                if (o == UINT32_MAX) o = soup.material_ids[t];
                unshare = unshare || o != soup.material_ids[t];
            }
    }

    GlMesh m;
    if (unshare) {
        m.own_positions.reserve(3 * n);
        if (lit) m.own_normals.reserve(3 * n);
        m.colors.reserve(3 * n);
        for (std::size_t t = 0; t < n; ++t) {
            const glm::uvec3 idx = soup.triangles[t];
            const glm::vec3& p1 = soup.positions[idx.x];
            glm::vec3 ng = glm::cross(soup.positions[idx.y] - p1, soup.positions[idx.z] - p1);
            const float length = glm::length(ng);
            ng = length > 0.0f ? ng / length : glm::vec3(0.0f, 0.0f, 1.0f);
            for (int k = 0; k < 3; ++k) {
                if (texture) m.uvs.push_back(texture->transform.apply(soup.uvs[idx[k]]));
                m.own_positions.push_back(soup.positions[idx[k]]);
                if (lit) m.own_normals.push_back(soup.normals.empty() ? ng : soup.normals[idx[k]]);
                m.colors.push_back(material(t).base_color * vertex_color(idx[k]));
            }
        }
        m.positions = m.own_positions;
        m.normals = m.own_normals;
    } else {
        m.positions = soup.positions;
        if (lit) m.normals = soup.normals;
        if (texture)
            for (const glm::vec2& uv : soup.uvs) m.uvs.push_back(texture->transform.apply(uv));
        m.colors.assign(soup.positions.size(), default_material.base_color);
        for (std::size_t v = 0; v < soup.positions.size(); ++v)
            m.colors[v] *= vertex_color(std::uint32_t(v));
        if (!soup.materials.empty()) {
            std::vector<bool> done(soup.positions.size(), false);
            for (std::size_t t = 0; t < n; ++t)
                for (int k = 0; k < 3; ++k) {
                    const std::uint32_t v = soup.triangles[t][k];
                    if (done[v]) continue;
                    done[v] = true;
                    m.colors[v] = material(t).base_color * vertex_color(v);
                }
        }
    }

    // Lit: triangles grouped by (specular, shininess), in soup order within a group. Unlit: one
    // group.
    std::map<std::pair<float, float>, std::size_t> group_of;
    std::vector<std::size_t> group(n);
    for (std::size_t t = 0; t < n; ++t) {
        const raster::Material& mat = material(t);
        const std::pair<float, float> key =
            lit ? std::pair(mat.specular, mat.shininess) : std::pair(0.0f, 0.0f);
        const auto [it, added] = group_of.try_emplace(key, group_of.size());
        if (added) m.draws.push_back({key.first, key.second, 0, 0});
        group[t] = it->second;
        m.draws[group[t]].count += 3;
    }
    // An empty scene still makes one (empty) draw per frame.
    if (m.draws.empty()) m.draws.push_back({});
    for (std::size_t g = 1; g < m.draws.size(); ++g)
        m.draws[g].first = m.draws[g - 1].first + m.draws[g - 1].count;
    m.indices.resize(3 * n);
    std::vector<std::size_t> next(m.draws.size());
    for (std::size_t g = 0; g < m.draws.size(); ++g) next[g] = m.draws[g].first;
    for (std::size_t t = 0; t < n; ++t) {
        std::uint32_t* out = &m.indices[next[group[t]]];
        next[group[t]] += 3;
        for (int k = 0; k < 3; ++k)
            out[k] = unshare ? std::uint32_t(3 * t + k) : soup.triangles[t][k];
    }
    return m;
}

// OSMesa failures: exit 1, like any input that cannot be rendered.
[[noreturn]] void osmesa_failure(const std::string& what) {
    throw Error("OSMesa: " + what);
}

void check_gl(const char* where) {
    const GLenum e = glGetError();
    if (e != GL_NO_ERROR)
        osmesa_failure(std::string(where) + ": GL error " + std::to_string(unsigned(e)));
}

// The buffer-object entry points: GL/gl.h declares only OpenGL 1.x without GL_GLEXT_PROTOTYPES,
// so they are looked up as an extension loader would.
struct BufferFunctions {
    PFNGLGENBUFFERSPROC gen = nullptr;
    PFNGLBINDBUFFERPROC bind = nullptr;
    PFNGLBUFFERDATAPROC data = nullptr;
    PFNGLDELETEBUFFERSPROC remove = nullptr;

    static BufferFunctions load() {
        BufferFunctions f;
        f.gen = reinterpret_cast<PFNGLGENBUFFERSPROC>(OSMesaGetProcAddress("glGenBuffers"));
        f.bind = reinterpret_cast<PFNGLBINDBUFFERPROC>(OSMesaGetProcAddress("glBindBuffer"));
        f.data = reinterpret_cast<PFNGLBUFFERDATAPROC>(OSMesaGetProcAddress("glBufferData"));
        f.remove =
            reinterpret_cast<PFNGLDELETEBUFFERSPROC>(OSMesaGetProcAddress("glDeleteBuffers"));
        if (!f.gen || !f.bind || !f.data || !f.remove)
            osmesa_failure("no buffer-object functions (glGenBuffers etc.)");
        return f;
    }
};

// One OSMesa context rendering into `pixels` (RGBA bytes, row 0 at the bottom), current for
// its lifetime.
class OsMesaContext {
  public:
    OsMesaContext(int width, int height)
        : pixels_(std::size_t(width) * height * 4),
          context_(OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr)) {
        if (!context_) osmesa_failure("OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0) failed");
        if (!OSMesaMakeCurrent(context_, pixels_.data(), GL_UNSIGNED_BYTE, width, height)) {
            OSMesaDestroyContext(context_);
            osmesa_failure("OSMesaMakeCurrent failed for " + std::to_string(width) + "x" +
                           std::to_string(height));
        }
    }
    ~OsMesaContext() { OSMesaDestroyContext(context_); }
    OsMesaContext(const OsMesaContext&) = delete;
    OsMesaContext& operator=(const OsMesaContext&) = delete;

    const std::vector<std::uint8_t>& pixels() const { return pixels_; }

  private:
    std::vector<std::uint8_t> pixels_;
    OSMesaContext context_;
};

// Fixed-function lighting equal to raster::blinn_phong: with ambient and diffuse material both
// the albedo, light ambient 0 and scene ambient A, GL's vertex colour is
//   albedo * (A + sum c_i max(0, N.L_i)) + specular * sum c_i [N.L_i > 0] max(0, N.H_i)^shininess
// with H_i = |L_i + V|: V towards the eye (local viewer) for a perspective camera, the viewing
// axis for an orthographic one, as Baryon's to_eye(). Two-sided lighting turns a back face's
// normals towards the viewer, as Baryon does. The light directions are given while MODELVIEW
// holds view_from_world, so GL carries them into eye space. Returns warnings.
std::vector<std::string> set_up_lighting(const raster::Lighting& world_lighting,
                                         const raster::Camera& camera) {
    std::vector<std::string> warnings;
    const raster::Lighting lighting = raster::normalized(world_lighting);
    glEnable(GL_LIGHTING);
    const GLfloat ambient[4] = {lighting.ambient.x, lighting.ambient.y, lighting.ambient.z, 1.0f};
    glLightModelfv(GL_LIGHT_MODEL_AMBIENT, ambient);
    glLightModeli(GL_LIGHT_MODEL_LOCAL_VIEWER,
                  camera.projection == raster::Projection::perspective ? GL_TRUE : GL_FALSE);
    glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_TRUE);
    GLint max_lights = 8;
    glGetIntegerv(GL_MAX_LIGHTS, &max_lights);
    if (int(lighting.lights.size()) > max_lights)
        warnings.push_back("the scene has " + std::to_string(lighting.lights.size()) +
                           " lights; fixed-function GL uses the first " +
                           std::to_string(max_lights));
    const GLfloat black[4] = {0.0f, 0.0f, 0.0f, 1.0f};
    for (int i = 0; i < std::min(int(lighting.lights.size()), int(max_lights)); ++i) {
        const raster::DirectionalLight& l = lighting.lights[std::size_t(i)];
        const GLenum light = GLenum(GL_LIGHT0 + i);
        const GLfloat direction[4] = {l.direction.x, l.direction.y, l.direction.z, 0.0f};
        const GLfloat color[4] = {l.color.x, l.color.y, l.color.z, 1.0f};
        glLightfv(light, GL_POSITION, direction);
        glLightfv(light, GL_AMBIENT, black);
        glLightfv(light, GL_DIFFUSE, color);
        glLightfv(light, GL_SPECULAR, color);
        glEnable(light);
    }
    glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE);
    glEnable(GL_COLOR_MATERIAL);
    glMaterialfv(GL_FRONT_AND_BACK, GL_EMISSION, black);
    return warnings;
}

// The framebuffer object to draw into, or none for the default OSMesa buffer (one sample,
// linear bytes, as before multisampling was measured). Refuses a sample count above
// GL_MAX_SAMPLES; GlFramebuffer refuses one that Mesa would round up.
std::unique_ptr<bench::GlFramebuffer> make_framebuffer(const Options& o) {
    if (o.samples == 1 && o.color_space == raster::ColorSpace::linear) return nullptr;
    const int most = bench::max_samples();
    if (o.samples > most)
        throw UsageError("--samples " + std::to_string(o.samples) + ": this llvmpipe has at most " +
                         std::to_string(most) + " samples per pixel (GL_MAX_SAMPLES)");
    if (o.samples > 1) {
        const std::vector<int> counts = bench::sample_counts(o.color_space);
        if (std::find(counts.begin(), counts.end(), o.samples) == counts.end()) {
            std::string list;
            for (const int n : counts) list += (list.empty() ? "" : ", ") + std::to_string(n);
            throw UsageError("--samples " + std::to_string(o.samples) +
                             ": this llvmpipe multisamples with " + list +
                             " samples per pixel only (it would round " +
                             std::to_string(o.samples) + " up)");
        }
    }
    return std::make_unique<bench::GlFramebuffer>(o.width, o.height, o.samples, o.color_space);
}

// GL_SAMPLE_POSITION of every sample (the pixel centre for one sample, where GL has no sample
// positions), and whether they are raster::standard_sample_positions(): what Baryon's samples
// are placed at. A mismatch is printed sample by sample as a warning.
nlohmann::json check_sample_positions(const bench::GlFramebuffer* framebuffer, int samples,
                                      std::vector<std::string>& warnings) {
    const std::vector<glm::vec2> gl = framebuffer && samples > 1
                                          ? framebuffer->sample_positions()
                                          : std::vector<glm::vec2>{glm::vec2(0.5f)};
    const std::span<const glm::vec2> ours = raster::standard_sample_positions(samples);
    nlohmann::json positions = nlohmann::json::array();
    bool match = gl.size() == ours.size();
    for (std::size_t s = 0; s < gl.size(); ++s) {
        positions.push_back({gl[s].x, gl[s].y});
        if (s < ours.size() && gl[s] == ours[s]) continue;
        match = false;
        const glm::vec2 o = s < ours.size() ? ours[s] : glm::vec2(NAN);
        warnings.push_back("sample " + std::to_string(s) + " of " + std::to_string(samples) +
                           ": GL_SAMPLE_POSITION is (" + std::to_string(gl[s].x) + ", " +
                           std::to_string(gl[s].y) + "), raster::standard_sample_positions has (" +
                           std::to_string(o.x) + ", " + std::to_string(o.y) + ")");
    }
    return {{"positions", positions}, {"match", match}};
}

// RGBA rows from GL (row 0 at the bottom) as an image (row 0 at the top).
raster::Image image_from_gl_rows(const std::vector<std::uint8_t>& rgba, int width, int height,
                                 raster::ColorSpace encoding) {
    raster::Image image(width, height);
    image.encoding = encoding;
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const std::uint8_t* in = &rgba[(std::size_t(height - 1 - y) * width + x) * 4];
            std::copy_n(in, 3, image.at(x, y));
        }
    return image;
}

void set_material(const GlMesh::Draw& d) {
    const GLfloat specular[4] = {d.specular, d.specular, d.specular, 1.0f};
    glMaterialfv(GL_FRONT_AND_BACK, GL_SPECULAR, specular);
    // GL's exponent range is [0, 128] (checked before the frames, in run()).
    glMaterialf(GL_FRONT_AND_BACK, GL_SHININESS, std::clamp(d.shininess, 0.0f, 128.0f));
}

int run(const Options& o) {
    scene::Scene scene;
    std::vector<std::string> warnings;
    const auto load_start = Clock::now();
    if (scene::is_builtin_scene(o.scene))
        scene = scene::make_builtin_scene(o.scene);
    else
        scene = scene::load_scene(o.scene, {}, &warnings);
    const double load_ms = ms_since(load_start);
    const auto flatten_start = Clock::now();
    const scene::Flattened flat = scene::flatten(scene);
    const double flatten_ms = ms_since(flatten_start);
    const raster::TriangleSoup& soup = flat.soup;
    raster::validate(soup);

    // As `baryon bench` chooses them without camera or light flags.
    const float aspect = float(o.width) / float(o.height);
    const raster::Bounds box = raster::bounds(soup);
    const raster::Camera camera = raster::choose_camera(scene.camera, box.lo, box.hi, aspect, {});
    raster::check_camera(camera);
    const raster::Lighting lighting = scene.lighting.value_or(raster::Lighting::default_lighting());
    const glm::vec3 background =
        scene.defaults.background.value_or(raster::RenderOptions{}.background);

    OsMesaContext context(o.width, o.height);
    const BufferFunctions gl = BufferFunctions::load();
    const std::string gl_renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    const std::string gl_version = reinterpret_cast<const char*>(glGetString(GL_VERSION));

    glViewport(0, 0, o.width, o.height);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glClearDepth(1.0);
    glDisable(GL_CULL_FACE);
    glDisable(GL_MULTISAMPLE);
    glDisable(GL_DITHER);
    const std::unique_ptr<bench::GlFramebuffer> framebuffer = make_framebuffer(o);
    if (framebuffer) framebuffer->bind_for_drawing();
    const nlohmann::json sample_positions =
        check_sample_positions(framebuffer.get(), o.samples, warnings);
    glClearColor(background.x, background.y, background.z, 1.0f);
    // view_from_world as MODELVIEW so that lighting happens in eye space, where GL's viewer sits
    // at the origin; PROJECTION * MODELVIEW is camera.clip_from_world(aspect).
    glMatrixMode(GL_PROJECTION);
    glLoadMatrixf(glm::value_ptr(camera.clip_from_view(aspect)));
    glMatrixMode(GL_MODELVIEW);
    glLoadMatrixf(glm::value_ptr(camera.view_from_world()));

    const bool lit = o.shading != raster::ShadingMode::unlit;
    glShadeModel(o.shading == raster::ShadingMode::flat ? GL_FLAT : GL_SMOOTH);
    if (lit) {
        const std::vector<std::string> w = set_up_lighting(lighting, camera);
        warnings.insert(warnings.end(), w.begin(), w.end());
    } else {
        glDisable(GL_LIGHTING);
    }
    check_gl("state set-up");

    // Upload: the GL arrays are made from the soup and copied into buffer objects, once.
    const auto upload_start = Clock::now();
    const raster::TextureBinding* texture = bench_texture(soup, warnings);
    const GlMesh mesh = make_gl_mesh(soup, lit, texture);
    std::optional<bench::GlTexture> gl_texture;
    if (texture) gl_texture.emplace(*texture);
    for (const GlMesh::Draw& d : mesh.draws)
        if (lit && (d.shininess < 0.0f || d.shininess > 128.0f)) {
            warnings.push_back("shininess " + std::to_string(d.shininess) +
                               " clamped to GL's range 0..128");
            break;
        }
    GLuint buffers[5] = {};
    gl.gen(5, buffers);
    const auto upload = [&](GLenum target, GLuint buffer, const void* data, std::size_t bytes) {
        gl.bind(target, buffer);
        gl.data(target, GLsizeiptr(bytes), data, GL_STATIC_DRAW);
    };
    upload(GL_ARRAY_BUFFER, buffers[0], mesh.positions.data(), mesh.positions.size_bytes());
    glVertexPointer(3, GL_FLOAT, 0, nullptr);
    glEnableClientState(GL_VERTEX_ARRAY);
    upload(GL_ARRAY_BUFFER, buffers[1], mesh.colors.data(), mesh.colors.size() * 12);
    glColorPointer(3, GL_FLOAT, 0, nullptr);
    glEnableClientState(GL_COLOR_ARRAY);
    if (lit) {
        upload(GL_ARRAY_BUFFER, buffers[2], mesh.normals.data(), mesh.normals.size_bytes());
        glNormalPointer(GL_FLOAT, 0, nullptr);
        glEnableClientState(GL_NORMAL_ARRAY);
    }
    if (texture) {
        upload(GL_ARRAY_BUFFER, buffers[4], mesh.uvs.data(), mesh.uvs.size() * 8);
        glTexCoordPointer(2, GL_FLOAT, 0, nullptr);
        glEnableClientState(GL_TEXTURE_COORD_ARRAY);
    }
    upload(GL_ELEMENT_ARRAY_BUFFER, buffers[3], mesh.indices.data(), mesh.indices.size() * 4);
    glFinish();
    const double upload_ms = ms_since(upload_start);
    check_gl("upload");

    // A single draw's material is set once, so that a frame is exactly clear + draw + finish.
    if (lit && mesh.draws.size() == 1) set_material(mesh.draws[0]);
    std::vector<double> total;
    for (int i = 0; i < o.frames; ++i) {
        const auto start = Clock::now();
        // The resolve below leaves the single-sample buffer bound for drawing.
        if (framebuffer) framebuffer->bind_for_drawing();
        glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
        for (const GlMesh::Draw& d : mesh.draws) {
            // One draw per specular term; Baryon's built-in scenes have one.
            if (lit && mesh.draws.size() > 1) set_material(d);
            glDrawElements(GL_TRIANGLES, GLsizei(d.count), GL_UNSIGNED_INT,
                           reinterpret_cast<const void*>(d.first * sizeof(std::uint32_t)));
        }
        // The resolve is part of the frame, as Baryon's resolve is part of its render.
        if (framebuffer) framebuffer->resolve();
        glFinish();
        total.push_back(ms_since(start));
        if (i == 0) check_gl("first frame");
    }
    check_gl("frames");

    if (o.output) {
        // Read back after the timing, from the resolved buffer.
        const raster::Image image = image_from_gl_rows(
            framebuffer ? framebuffer->read() : context.pixels(), o.width, o.height, o.color_space);
        raster::write_png(image, *o.output);
    }
    gl.remove(5, buffers);

    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    const double ms = median(total);
    const std::size_t triangles = soup.triangle_count();
    nlohmann::json out;
    out["scene"] = o.scene;
    out["triangles"] = triangles;
    out["width"] = o.width;
    out["height"] = o.height;
    out["shading"] = raster::to_string(o.shading);
    out["samples"] = o.samples;
    out["color_space"] = raster::to_string(o.color_space);
    out["sample_positions"] = sample_positions["positions"];
    out["sample_positions_match"] = sample_positions["match"];
    out["resolve_in_frame"] = o.samples > 1;
    out["renderer"] = gl_renderer.find("llvmpipe") != std::string::npos   ? "llvmpipe"
                      : gl_renderer.find("softpipe") != std::string::npos ? "softpipe"
                                                                          : gl_renderer;
    out["gl_renderer"] = gl_renderer;
    out["gl_version"] = gl_version;
    out["threads"] = llvmpipe_threads();
    out["frames"] = o.frames;
    out["draw_calls"] = mesh.draws.size();
    out["textured"] = texture != nullptr;
    if (texture) {
        out["texture"] = texture->texture->name();
        out["texture_size"] = {texture->texture->width(), texture->texture->height()};
    }
    out["ms_median"] = ms;
    out["ms_min"] = *std::min_element(total.begin(), total.end());
    out["ms_max"] = *std::max_element(total.begin(), total.end());
    out["mtris_per_s"] = ms > 0 ? double(triangles) / (ms * 1000.0) : 0.0;
    out["load_ms"] = load_ms;
    out["flatten_ms"] = flatten_ms;
    out["upload_ms"] = upload_ms;
    out["peak_rss_mb"] = double(usage.ru_maxrss) / 1024.0;
    for (const std::string& w : warnings)
        std::cerr << "baryon_osmesa_bench: warning: " << w << '\n';
    if (o.json) {
        std::cout << out.dump() << '\n';
    } else {
        for (const auto& [key, value] : out.items()) std::cout << key << ": " << value << '\n';
    }
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    const std::vector<std::string> args(argv + 1, argv + argc);
    if (std::find(args.begin(), args.end(), "--help") != args.end() ||
        std::find(args.begin(), args.end(), "-h") != args.end()) {
        std::cout << kUsage;
        return 0;
    }
    try {
        return run(parse_args(args));
    } catch (const UsageError& e) {
        std::cerr << "baryon_osmesa_bench: " << e.what() << " (see --help)\n";
        return 2;
    } catch (const std::exception& e) {
        std::cerr << "baryon_osmesa_bench: error: " << e.what() << '\n';
        return 1;
    }
}
