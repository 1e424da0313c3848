#include "scenegraph/io/obj_writer.h"

#include <algorithm>
#include <charconv>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <vector>

#include "core/error.h"

namespace baryon::scene {

namespace {

constexpr std::size_t kChunk = std::size_t(1) << 20;

// Text collected up to kChunk, then handed to the sink.
class Buffered {
  public:
    explicit Buffered(const TextSink& sink) : sink_(sink) { text_.reserve(kChunk + 4096); }
    ~Buffered() = default;

    Buffered& operator<<(std::string_view s) {
        text_ += s;
        if (text_.size() >= kChunk) flush();
        return *this;
    }
    Buffered& operator<<(char c) {
        text_ += c;
        return *this;
    }
    Buffered& operator<<(std::size_t n) {
        char buffer[24];
        const auto end = std::to_chars(buffer, buffer + sizeof buffer, n).ptr;
        return *this << std::string_view(buffer, std::size_t(end - buffer));
    }
    Buffered& operator<<(float x) {
        char buffer[32];
        return *this << std::string_view(buffer, float_chars(x, buffer));
    }
    Buffered& operator<<(const glm::vec3& v) { return *this << v.x << ' ' << v.y << ' ' << v.z; }

    void flush() {
        if (!text_.empty()) sink_(text_);
        text_.clear();
    }

    static std::size_t float_chars(float x, char* buffer) {
        if (x == 0.0f) x = 0.0f;  // -0 reads as 0: "no printed number reads -0"
        return std::size_t(std::to_chars(buffer, buffer + 32, x).ptr - buffer);
    }

  private:
    const TextSink& sink_;
    std::string text_;
};

// A name `usemtl` and `newmtl` read as one word: blanks and control characters become '_'.
std::string word(std::string_view name, std::string_view fallback) {
    std::string out(name.empty() ? fallback : name);
    for (char& c : out)
        if (static_cast<unsigned char>(c) <= ' ' || c == '\x7f') c = '_';
    return out;
}

// A node path on an `o` line: anything but a line break is fine there.
std::string line_text(std::string text) {
    for (char& c : text)
        if (c == '\n' || c == '\r' || c == '\0') c = '_';
    return text;
}

// The MTL names of the soup's material runs: a material's own name for its first run, then
// "name.2", "name.3", ..., always different from every other name written.
class RunNames {
  public:
    explicit RunNames(const std::vector<raster::Material>& materials) {
        for (std::size_t i = 0; i < materials.size(); ++i)
            base_.push_back(word(materials[i].name, "material_" + std::to_string(i)));
    }

    std::string next(std::uint32_t material) {
        const std::string& base = base_[material];
        std::string name = base;
        for (int k = 2; taken_.count(name); ++k) name = base + "." + std::to_string(k);
        taken_.insert(name);
        return name;
    }

  private:
    std::vector<std::string> base_;
    std::set<std::string> taken_;
};

// A base colour texture as "map_Kd [options] file" when it was read from a file (its name is
// then the path of an existing file, written absolute so the MTL reads it from anywhere); a
// texture from inside a model or a built-in one has no file to name, which a comment says.
// OBJ's -o / -s are its UvTransform back in OBJ's v-up space (obj.cpp's mapping inverted), and
// -clamp on is CLAMP_TO_EDGE on both axes; a rotation, mixed wrap modes, the filters and the
// texture coordinate set have no MTL form.
void write_texture(Buffered& mtl, const raster::TextureBinding& binding) {
    if (!binding) return;
    const std::string& name = binding.texture->name();
    std::error_code ec;
    const std::filesystem::path file(name);
    if (name.empty() || name.find_first_of("\r\n") != std::string::npos ||
        !std::filesystem::is_regular_file(file, ec)) {
        mtl << "# base colour texture " << line_text(name)
            << " did not come from a file: no map_Kd\n";
        return;
    }
    const raster::UvTransform& t = binding.transform;
    const raster::Sampler& s = binding.sampler;
    if (t.rotation != 0.0f) mtl << "# its uv rotation has no MTL form: left out\n";
    const bool clamped =
        s.wrap_s == raster::Wrap::clamp_to_edge && s.wrap_t == raster::Wrap::clamp_to_edge;
    const raster::Sampler plain;
    if (!clamped && (s.wrap_s != plain.wrap_s || s.wrap_t != plain.wrap_t))
        mtl << "# its wrap modes have no MTL form (only -clamp on for both): left out\n";
    if (s.mag != plain.mag || s.min != plain.min)
        mtl << "# its filters have no MTL form: left out\n";
    if (binding.tex_coord != 0) mtl << "# it samples TEXCOORD_1, written here as vt\n";
    mtl << "map_Kd";
    if (clamped) mtl << " -clamp on";
    if (t.offset != glm::vec2(0.0f) || t.scale != glm::vec2(1.0f)) {
        mtl << " -o " << t.offset.x << ' ' << (1.0f - t.scale.y - t.offset.y) << " 0";
        mtl << " -s " << t.scale.x << ' ' << t.scale.y << " 1";
    }
    mtl << ' ' << line_text(std::filesystem::absolute(file, ec).string()) << '\n';
}

void write_material(Buffered& mtl, const std::string& name, const raster::Material& m,
                    const std::string& first_name) {
    if (name != first_name)
        mtl << "# " << name << " is " << first_name
            << " again: a new name keeps the draw order (faces are read grouped by name)\n";
    mtl << "newmtl " << name << '\n';
    mtl << "Kd " << m.base_color << '\n';
    mtl << "Ks " << glm::vec3(m.specular) << '\n';
    mtl << "Ns " << m.shininess << '\n';
    // illum 0: colour only, no lighting; 2: diffuse and highlight.
    mtl << "illum " << (m.unlit ? "0" : "2") << '\n';
    write_texture(mtl, m.base_color_texture);
    mtl << '\n';
}

}  // namespace

std::string float_text(float x) {
    char buffer[32];
    return std::string(buffer, Buffered::float_chars(x, buffer));
}

ObjWriteSummary write_obj(const Scene& scene, const Flattened& flat, const ObjWriteOptions& options,
                          const TextSink& obj_sink, const TextSink& mtl_sink) {
    const raster::TriangleSoup& soup = flat.soup;
    raster::validate_sizes(soup);
    const std::vector<raster::Material> materials =
        soup.materials.empty() ? std::vector<raster::Material>{raster::Material{}} : soup.materials;
    const bool with_normals = !soup.normals.empty();
    const bool with_colors = !soup.colors.empty();
    const bool with_uvs = !soup.uvs.empty();

    Buffered obj(obj_sink), mtl(mtl_sink);
    if (!options.comment.empty())
        for (Buffered* out : {&obj, &mtl})
            for (std::size_t start = 0; start <= options.comment.size();) {
                const std::size_t end =
                    std::min(options.comment.find('\n', start), options.comment.size());
                *out << "# " << line_text(options.comment.substr(start, end - start)) << '\n';
                start = end + 1;
            }
    if (options.mtl_file_name.empty() || word(options.mtl_file_name, "") != options.mtl_file_name)
        throw Error(options.mtl_file_name +
                    ": an OBJ's mtllib cannot name a file with blanks or control characters");
    obj << "mtllib " << options.mtl_file_name << '\n';

    ObjWriteSummary summary;
    RunNames names(materials);
    std::map<std::uint32_t, std::string> first_name;  // material -> the name of its first run
    std::optional<std::uint32_t> current;             // the material of the run being written
    std::string run;
    for (const Instance& instance : flat.instances) {
        if (instance.triangle_count == 0) continue;
        const std::size_t first = instance.first_triangle, last = first + instance.triangle_count;
        if (last > soup.triangles.size())
            throw Error("flattened scene: instance triangles out of range");
        // The instance's vertices: flatten() writes them as one block, [lo, hi].
        std::uint32_t lo = ~0u, hi = 0;
        for (std::size_t t = first; t < last; ++t)
            for (int k = 0; k < 3; ++k) {
                lo = std::min(lo, soup.triangles[t][k]);
                hi = std::max(hi, soup.triangles[t][k]);
            }
        if (hi >= soup.positions.size()) throw Error("flattened scene: vertex index out of range");
        obj << "o " << line_text(path_string(scene, instance.path)) << '\n';
        bool name_written = false;
        const std::size_t written = summary.vertices;  // before this instance's
        for (std::uint32_t i = lo; i <= hi; ++i) {
            obj << "v " << soup.positions[i];
            if (with_colors) obj << ' ' << soup.colors[i];
            obj << '\n';
        }
        // OBJ's v grows upward, glTF's (the soup's) downward: v_obj = 1 - v.
        if (with_uvs)
            for (std::uint32_t i = lo; i <= hi; ++i)
                obj << "vt " << soup.uvs[i].x << ' ' << 1.0f - soup.uvs[i].y << '\n';
        if (with_normals)
            for (std::uint32_t i = lo; i <= hi; ++i) obj << "vn " << soup.normals[i] << '\n';
        summary.vertices += hi - lo + 1;
        for (std::size_t t = first; t < last; ++t) {
            const std::uint32_t material = soup.materials.empty() ? 0 : soup.material_ids[t];
            if (material >= materials.size())
                throw Error("flattened scene: material id out of range");
            if (!current || *current != material) {
                current = material;
                run = names.next(material);
                const auto it = first_name.try_emplace(material, run).first;
                write_material(mtl, run, materials[material], it->second);
                ++summary.materials;
                name_written = false;
            }
            // Every group names its material, so that each reads on its own.
            if (!name_written) obj << "usemtl " << run << '\n';
            name_written = true;
            obj << 'f';
            for (int k = 0; k < 3; ++k) {
                // OBJ indices count every vertex written so far, from 1.
                const std::size_t index = written + 1 + (soup.triangles[t][k] - lo);
                obj << ' ' << index;
                if (with_uvs) obj << '/' << index;
                if (with_normals) obj << (with_uvs ? "/" : "//") << index;
            }
            obj << '\n';
        }
        summary.triangles += instance.triangle_count;
        ++summary.instances;
    }
    obj.flush();
    mtl.flush();
    return summary;
}

}  // namespace baryon::scene
