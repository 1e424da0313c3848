// glTF 2.0 through tinygltf 2.7. tinygltf parses; this file distrusts what it gets back.
//
// tinygltf 2.7 silently ignores an optional property of the wrong type, drops a primitive that
// fails to parse, casts every index to int (so 4294967296 becomes 0), never checks that an
// accessor lies inside its buffer view, that a node, mesh or camera index is in range or that
// the hierarchy is acyclic, and looks for external files in the current folder when they are
// not beside the glTF file. So the file is read and checked first (gltf_check.h), tinygltf
// parses those very bytes from memory, and every index, count, offset, stride and number it
// returns is checked again here before it is used.
#include "scenegraph/io/gltf.h"

#include <tiny_gltf.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/gtc/constants.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <glm/trigonometric.hpp>
#include <initializer_list>
#include <limits>
#include <numeric>
#include <span>
#include <string_view>
#include <utility>

#include "core/error.h"
#include "scenegraph/animation.h"
#include "scenegraph/io/checked_json.h"
#include "scenegraph/io/gltf_check.h"
#include "scenegraph/io/input_file.h"
#include "scenegraph/pose.h"
#include "scenegraph/walk.h"

namespace baryon::scene {
namespace {

namespace fs = std::filesystem;

// Accessor data is read with memcpy into host floats and integers; glTF is little-endian.
static_assert(std::endian::native == std::endian::little, "the glTF reader assumes little-endian");

// tinygltf would decode images with its own copy of stb_image; this callback only keeps the
// encoded bytes of images inside the model (data URIs and buffer views), so that decoding goes
// through raster::TextureCache (one decoder, Baryon's limits and messages) and only for images a
// material uses. An image in a file of its own (`uri` set) is read again by the cache, by its
// path, so a file shared by several models is decoded once.
bool keep_image_bytes(tinygltf::Image* image, const int, std::string*, std::string*, int, int,
                      const unsigned char* bytes, int size, void*) {
    if (image->uri.empty() && bytes && size > 0) image->image.assign(bytes, bytes + size);
    return true;
}

std::vector<std::string> message_lines(const std::string& text) {
    std::vector<std::string> lines;
    std::size_t start = 0;
    while (start < text.size()) {
        std::size_t end = text.find('\n', start);
        if (end == std::string::npos) end = text.size();
        std::string line = text.substr(start, end - start);
        while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
        if (!line.empty()) lines.push_back(std::move(line));
        start = end + 1;
    }
    return lines;
}

// Removes `count` of tinygltf's two error lines for each animation channel without a target node:
// gltf_check has counted those channels and warned that they are skipped.
void drop_expected_channel_errors(std::vector<std::string>& errors, std::size_t count) {
    for (const char* expected :
         {"'node' property is missing.", "`node` field is missing in animation.channels.target"}) {
        std::size_t left = count;
        std::erase_if(errors, [&](const std::string& line) {
            if (left == 0 || line != expected) return false;
            --left;
            return true;
        });
    }
}

std::string joined(const std::vector<std::string>& lines) {
    std::string out;
    for (const std::string& line : lines) out += (out.empty() ? "" : "; ") + line;
    return out;
}

// tinygltf's file access for the external buffers and images a glTF file names: through the
// checked read, so a pipe or a device is refused instead of read for ever; paths are used as
// they are (no expansion of "~" or "$VAR"), and nothing is ever written.
bool file_exists(const std::string& path, void*) {
    std::error_code ec;
    return fs::exists(path, ec);
}
std::string path_as_is(const std::string& path, void*) {
    return path;
}
bool read_checked(std::vector<unsigned char>* out, std::string* err, const std::string& path,
                  void*) {
    try {
        InputFile file(path, path);
        out->resize(static_cast<std::size_t>(file.size()));
        file.read_into({reinterpret_cast<char*>(out->data()), out->size()});
        return true;
    } catch (const Error& e) {
        if (err) *err += e.problem();
        return false;
    }
}
bool never_write(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
    if (err) *err += "writing is not allowed";
    return false;
}

// tinygltf parses the checked bytes; external files are looked up beside the glTF file.
tinygltf::Model run_tinygltf(const CheckedGltf& file, const fs::path& folder,
                             const std::string& where, std::vector<std::string>& found) {
    tinygltf::TinyGLTF loader;
    loader.SetImageLoader(&keep_image_bytes, nullptr);
    loader.SetFsCallbacks({&file_exists, &path_as_is, &read_checked, &never_write, nullptr});
    tinygltf::Model model;
    std::string err;
    std::string warn;
    bool ok = false;
    const auto* bytes = reinterpret_cast<const unsigned char*>(file.bytes.data());
    // gltf_check keeps files under 4 GiB, so the size fits tinygltf's unsigned int.
    const auto size = static_cast<unsigned int>(file.bytes.size());
    const std::string base_dir = folder.string();
    try {
        ok = file.binary ? loader.LoadBinaryFromMemory(&model, &err, &warn, bytes, size, base_dir)
                         : loader.LoadASCIIFromString(&model, &err, &warn, file.bytes.data(), size,
                                                      base_dir);
    } catch (const std::exception& e) {
        throw Error(Place{where}, std::string("tinygltf failed: ") + e.what());
    }
    // tinygltf may also report an error and carry on (a primitive it could not parse is dropped);
    // the checks before should leave it nothing to complain about, so any complaint is fatal.
    std::vector<std::string> errors = message_lines(err);
    drop_expected_channel_errors(errors, file.channels_without_node);
    if (!ok || !errors.empty())
        throw Error(Place{where}, errors.empty() ? "tinygltf failed" : joined(errors));
    for (std::string& line : message_lines(warn)) found.push_back(std::move(line));
    return model;
}

// ---------------------------------------------------------------------------------------------
// From tinygltf's model to a Scene.

const char* component_name(int component_type) {
    switch (component_type) {
        case TINYGLTF_COMPONENT_TYPE_BYTE:
            return "BYTE";
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
            return "UNSIGNED_BYTE";
        case TINYGLTF_COMPONENT_TYPE_SHORT:
            return "SHORT";
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
            return "UNSIGNED_SHORT";
        case TINYGLTF_COMPONENT_TYPE_INT:
            return "INT";
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
            return "UNSIGNED_INT";
        case TINYGLTF_COMPONENT_TYPE_FLOAT:
            return "FLOAT";
        default:
            return "an unknown component type";
    }
}

std::size_t component_size(int component_type) {
    switch (component_type) {
        case TINYGLTF_COMPONENT_TYPE_BYTE:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
            return 1;
        case TINYGLTF_COMPONENT_TYPE_SHORT:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
            return 2;
        case TINYGLTF_COMPONENT_TYPE_INT:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
        case TINYGLTF_COMPONENT_TYPE_FLOAT:
            return 4;
        default:
            return 0;
    }
}

const char* type_name(int type) {
    switch (type) {
        case TINYGLTF_TYPE_SCALAR:
            return "SCALAR";
        case TINYGLTF_TYPE_VEC2:
            return "VEC2";
        case TINYGLTF_TYPE_VEC3:
            return "VEC3";
        case TINYGLTF_TYPE_VEC4:
            return "VEC4";
        case TINYGLTF_TYPE_MAT2:
            return "MAT2";
        case TINYGLTF_TYPE_MAT3:
            return "MAT3";
        case TINYGLTF_TYPE_MAT4:
            return "MAT4";
        default:
            return "an unknown type";
    }
}

int type_components(int type) {
    switch (type) {
        case TINYGLTF_TYPE_SCALAR:
            return 1;
        case TINYGLTF_TYPE_VEC2:
            return 2;
        case TINYGLTF_TYPE_VEC3:
            return 3;
        case TINYGLTF_TYPE_VEC4:
            return 4;
        default:
            return 0;  // never allowed for what Baryon reads
    }
}

std::string quoted(const std::string& name) {
    return name.empty() ? std::string() : " '" + name + "'";
}

std::string list_or(std::initializer_list<int> values, const char* (*name)(int)) {
    std::string out;
    std::size_t i = 0;
    for (const int v : values) {
        if (i > 0) out += i + 1 == values.size() ? " or " : ", ";
        out += name(v);
        ++i;
    }
    return out;
}

// `count` elements of `components` components each, checked to lie inside their buffer.
struct AccessorView {
    const unsigned char* first = nullptr;
    std::size_t stride = 0;
    std::size_t count = 0;
    int component_type = 0;
    int components = 0;
    bool normalized = false;
};

class Reader {
  public:
    Reader(const tinygltf::Model& model, const std::string& where) : model_(model), where_(where) {}

    const std::string& where() const { return where_; }

    // `what`: the attribute or "indices", for messages; `place`: the mesh and primitive.
    AccessorView view(int index, const std::string& place, const char* what,
                      std::initializer_list<int> types,
                      std::initializer_list<int> component_types) const {
        const Place context(where_, place + ": " + what);
        if (index < 0 || static_cast<std::size_t>(index) >= model_.accessors.size())
            throw Error(context, "accessor " + std::to_string(index) + " does not exist (" +
                                     std::to_string(model_.accessors.size()) + " accessors)");
        const tinygltf::Accessor& a = model_.accessors[static_cast<std::size_t>(index)];
        const Place at(where_, context.path + ": accessors" + index_step(index) + quoted(a.name));
        if (a.sparse.isSparse) throw Error(at, "sparse accessors are not supported");
        if (std::find(types.begin(), types.end(), a.type) == types.end() ||
            std::find(component_types.begin(), component_types.end(), a.componentType) ==
                component_types.end())
            throw Error(at, std::string(what) + " must be " + list_or(types, type_name) + " of " +
                                list_or(component_types, component_name) + ", not " +
                                type_name(a.type) + " of " + component_name(a.componentType));
        if (a.bufferView < 0)
            throw Error(at, "has no bufferView (accessors without data are not supported)");
        if (static_cast<std::size_t>(a.bufferView) >= model_.bufferViews.size())
            throw Error(at, "bufferView " + std::to_string(a.bufferView) + " does not exist (" +
                                std::to_string(model_.bufferViews.size()) + " buffer views)");
        const tinygltf::BufferView& v = model_.bufferViews[static_cast<std::size_t>(a.bufferView)];
        const std::string view_at = "bufferViews[" + std::to_string(a.bufferView) + "]";
        if (v.buffer < 0 || static_cast<std::size_t>(v.buffer) >= model_.buffers.size())
            throw Error(at, view_at + ": buffer " + std::to_string(v.buffer) + " does not exist (" +
                                std::to_string(model_.buffers.size()) + " buffers)");
        const std::vector<unsigned char>& data =
            model_.buffers[static_cast<std::size_t>(v.buffer)].data;
        // Every comparison below is arranged so that nothing can overflow: sizes are subtracted
        // only from larger ones, and count * stride is never formed.
        if (v.byteLength > data.size() || v.byteOffset > data.size() - v.byteLength)
            throw Error(at, view_at + " (" + std::to_string(v.byteLength) + " bytes from byte " +
                                std::to_string(v.byteOffset) + ") does not fit in buffers[" +
                                std::to_string(v.buffer) + "] (" + std::to_string(data.size()) +
                                " bytes)");
        const int components = type_components(a.type);
        const std::size_t element =
            component_size(a.componentType) * static_cast<std::size_t>(components);
        const std::size_t stride = v.byteStride == 0 ? element : v.byteStride;
        if (stride < element)
            throw Error(at, view_at + ": byteStride " + std::to_string(stride) +
                                " is smaller than one element (" + std::to_string(element) +
                                " bytes)");
        AccessorView out;
        out.stride = stride;
        out.count = a.count;
        out.component_type = a.componentType;
        out.components = components;
        out.normalized = a.normalized;
        if (a.count == 0) return out;
        const bool fits = a.byteOffset <= v.byteLength && element <= v.byteLength - a.byteOffset &&
                          (a.count - 1) <= (v.byteLength - a.byteOffset - element) / stride;
        if (!fits)
            throw Error(at, std::to_string(a.count) + " elements of " + std::to_string(element) +
                                " bytes, " + std::to_string(stride) + " bytes apart from byte " +
                                std::to_string(a.byteOffset) + ", do not fit in " + view_at + " (" +
                                std::to_string(v.byteLength) + " bytes)");
        out.first = data.data() + v.byteOffset + a.byteOffset;
        return out;
    }

  private:
    const tinygltf::Model& model_;
    const std::string& where_;
};

template <typename T>
T load(const unsigned char* p) {
    T v;
    std::memcpy(&v, p, sizeof v);
    return v;
}

// Component `c` of element `i` as a float; integers are mapped to [0, 1] (unsigned) or [-1, 1]
// (signed, as glTF's "Animations" section says) when normalised.
float component(const AccessorView& view, std::size_t i, int c) {
    const unsigned char* p = view.first + i * view.stride;
    switch (view.component_type) {
        case TINYGLTF_COMPONENT_TYPE_FLOAT:
            return load<float>(p + 4 * c);
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: {
            const float v = static_cast<float>(p[c]);
            return view.normalized ? v / 255.0f : v;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
            const float v = static_cast<float>(load<std::uint16_t>(p + 2 * c));
            return view.normalized ? v / 65535.0f : v;
        }
        case TINYGLTF_COMPONENT_TYPE_BYTE: {
            const float v = static_cast<float>(load<std::int8_t>(p + c));
            return view.normalized ? std::max(v / 127.0f, -1.0f) : v;
        }
        case TINYGLTF_COMPONENT_TYPE_SHORT: {
            const float v = static_cast<float>(load<std::int16_t>(p + 2 * c));
            return view.normalized ? std::max(v / 32767.0f, -1.0f) : v;
        }
        default:
            return 0.0f;  // excluded by the accessor's checks
    }
}

std::uint32_t index_at(const AccessorView& view, std::size_t i) {
    const unsigned char* p = view.first + i * view.stride;
    switch (view.component_type) {
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
            return p[0];
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
            return load<std::uint16_t>(p);
        default:
            return load<std::uint32_t>(p);
    }
}

bool finite(const glm::vec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

glm::vec3 clamp_unit(const glm::vec3& c) {
    return glm::clamp(c, glm::vec3(0.0f), glm::vec3(1.0f));
}

std::vector<glm::vec3> read_vec3s(const AccessorView& view, const Place& at) {
    std::vector<glm::vec3> out(view.count);
    for (std::size_t i = 0; i < view.count; ++i) {
        out[i] = glm::vec3(component(view, i, 0), component(view, i, 1), component(view, i, 2));
        if (!finite(out[i])) throw Error(at, "element " + std::to_string(i) + " is not finite");
    }
    return out;
}

// Counts as in "3 primitives".
std::string counted(std::size_t n, const char* one, const char* many) {
    return std::to_string(n) + " " + (n == 1 ? one : many);
}

struct PrimitiveNotes {
    std::size_t skipped = 0;            // points and lines
    std::size_t replaced_normals = 0;   // zero-length normals, computed instead
    std::vector<std::string> messages;  // other warnings
};

// The vertex order of a primitive becomes triangles, counter-clockwise as in the file.
std::vector<glm::uvec3> assemble(int mode, const std::vector<std::uint32_t>& v,
                                 const std::string& place, PrimitiveNotes& notes) {
    std::vector<glm::uvec3> triangles;
    const std::size_t n = v.size();
    if (mode == TINYGLTF_MODE_TRIANGLES) {
        if (n % 3 != 0)
            notes.messages.push_back(place + ": " + counted(n, "vertex", "vertices") +
                                     ", not a multiple of 3; the last " + std::to_string(n % 3) +
                                     " are ignored");
        triangles.reserve(n / 3);
        for (std::size_t i = 0; i + 2 < n; i += 3) triangles.emplace_back(v[i], v[i + 1], v[i + 2]);
    } else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
        // The specification's order, {v[i], v[i+(1+i%2)], v[i+(2-i%2)]}: every other triangle
        // swaps two corners, so all of them keep the strip's orientation.
        if (n >= 3) triangles.reserve(n - 2);
        for (std::size_t i = 0; i + 2 < n; ++i)
            triangles.emplace_back(v[i], v[i + 1 + i % 2], v[i + 2 - i % 2]);
    } else {  // TINYGLTF_MODE_TRIANGLE_FAN: {v[i+1], v[i+2], v[0]}, again the specification's
        if (n >= 3) triangles.reserve(n - 2);
        for (std::size_t i = 0; i + 2 < n; ++i) triangles.emplace_back(v[i + 1], v[i + 2], v[0]);
    }
    return triangles;
}

// Whether a primitive is drawn: triangles, strips and fans are; points and lines are counted and
// skipped; anything else is an error.
bool draws_triangles(const tinygltf::Primitive& primitive, const Place& at, PrimitiveNotes& notes) {
    if (primitive.extensions.count("KHR_draco_mesh_compression"))
        throw Error(at, "Draco-compressed meshes (KHR_draco_mesh_compression) are not supported");
    switch (primitive.mode) {
        case TINYGLTF_MODE_POINTS:
        case TINYGLTF_MODE_LINE:
        case TINYGLTF_MODE_LINE_LOOP:
        case TINYGLTF_MODE_LINE_STRIP:
            ++notes.skipped;
            return false;
        case TINYGLTF_MODE_TRIANGLES:
        case TINYGLTF_MODE_TRIANGLE_STRIP:
        case TINYGLTF_MODE_TRIANGLE_FAN:
            return true;
        default:
            throw Error(at, "mode " + std::to_string(primitive.mode) +
                                " is not a glTF primitive mode (0 to 6)");
    }
}

// One glTF primitive as one Mesh: its positions, the vertex order made triangles, and the normals
// and colours it has, each accessor checked against the positions.
class PrimitiveConverter {
  public:
    PrimitiveConverter(const Reader& reader, const tinygltf::Primitive& primitive,
                       const std::string& place, PrimitiveNotes& notes)
        : reader_(reader), primitive_(primitive), place_(place), notes_(notes) {}

    Mesh convert(const std::string& mesh_name) {
        Mesh mesh;
        mesh.name = mesh_name;
        read_positions(mesh);
        mesh.triangles =
            assemble(primitive_.mode, vertex_order(mesh.positions.size()), place_, notes_);
        const bool has_normals = read_normals(mesh);
        read_colors(mesh);
        mesh.uvs = read_texcoords("TEXCOORD_0", mesh.positions.size());
        mesh.uvs1 = read_texcoords("TEXCOORD_1", mesh.positions.size());
        // The specification: "When normals are not specified, client implementations MUST
        // calculate flat normals."
        if (!has_normals) mesh = faceted(mesh);
        return mesh;
    }

  private:
    std::optional<int> attribute(const char* name) const {
        const auto it = primitive_.attributes.find(name);
        if (it == primitive_.attributes.end()) return std::nullopt;
        return it->second;
    }

    Place accessor_place(const char* what, int index) const {
        return Place(reader_.where(), place_ + ": " + what + ": accessors" + index_step(index));
    }

    void same_count(const AccessorView& view, const char* what, int index, std::size_t n) const {
        if (view.count != n)
            throw Error(
                accessor_place(what, index),
                std::to_string(view.count) + " elements, but POSITION has " + std::to_string(n));
    }

    void read_positions(Mesh& mesh) const {
        const std::optional<int> position = attribute("POSITION");
        if (!position) throw Error(Place(reader_.where(), place_), "has no POSITION attribute");
        const AccessorView positions = reader_.view(
            *position, place_, "POSITION", {TINYGLTF_TYPE_VEC3}, {TINYGLTF_COMPONENT_TYPE_FLOAT});
        if (positions.count > std::numeric_limits<std::uint32_t>::max())
            throw Error(accessor_place("POSITION", *position), "more than 4 billion vertices");
        mesh.positions = read_vec3s(positions, accessor_place("POSITION", *position));
    }

    // The indices, checked against the `n` positions, or 0 to n-1 without them.
    std::vector<std::uint32_t> vertex_order(std::size_t n) const {
        std::vector<std::uint32_t> order;
        if (primitive_.indices < 0) {
            order.resize(n);
            for (std::size_t i = 0; i < n; ++i) order[i] = static_cast<std::uint32_t>(i);
            return order;
        }
        const AccessorView indices = reader_.view(
            primitive_.indices, place_, "indices", {TINYGLTF_TYPE_SCALAR},
            {TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
             TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT});
        order.resize(indices.count);
        for (std::size_t i = 0; i < indices.count; ++i) {
            order[i] = index_at(indices, i);
            if (order[i] >= n)
                throw Error(accessor_place("indices", primitive_.indices),
                            "index " + std::to_string(order[i]) + " (element " + std::to_string(i) +
                                ") is out of range: POSITION has " +
                                counted(n, "vertex", "vertices"));
        }
        return order;
    }

    bool read_normals(Mesh& mesh) const {
        const std::optional<int> normal = attribute("NORMAL");
        if (!normal) return false;
        const std::size_t n = mesh.positions.size();
        const AccessorView normals = reader_.view(*normal, place_, "NORMAL", {TINYGLTF_TYPE_VEC3},
                                                  {TINYGLTF_COMPONENT_TYPE_FLOAT});
        same_count(normals, "NORMAL", *normal, n);
        mesh.normals = read_vec3s(normals, accessor_place("NORMAL", *normal));
        std::vector<std::size_t> unusable;
        for (std::size_t i = 0; i < n; ++i) {
            const float length = glm::length(mesh.normals[i]);
            if (length > 0.0f && finite(mesh.normals[i] / length))
                mesh.normals[i] /= length;
            else
                unusable.push_back(i);
        }
        // A zero-length normal gets the area-weighted one of its triangles; the file's other
        // normals are kept.
        if (!unusable.empty()) {
            const std::vector<glm::vec3> computed = area_weighted_normals(mesh);
            for (const std::size_t i : unusable) mesh.normals[i] = computed[i];
            notes_.replaced_normals += unusable.size();
        }
        return true;
    }

    void read_colors(Mesh& mesh) const {
        const std::optional<int> color = attribute("COLOR_0");
        if (!color) return;
        const AccessorView colors =
            reader_.view(*color, place_, "COLOR_0", {TINYGLTF_TYPE_VEC3, TINYGLTF_TYPE_VEC4},
                         {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
                          TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT});
        same_count(colors, "COLOR_0", *color, mesh.positions.size());
        if (colors.component_type != TINYGLTF_COMPONENT_TYPE_FLOAT && !colors.normalized)
            throw Error(accessor_place("COLOR_0", *color),
                        component_name(colors.component_type) +
                            std::string(" colours must be normalized (0 to 1)"));
        // Alpha, the fourth component of a VEC4, is ignored: Baryon draws opaque surfaces.
        mesh.colors = read_vec3s(colors, accessor_place("COLOR_0", *color));
        for (glm::vec3& c : mesh.colors) c = clamp_unit(c);
    }

    // The specification allows FLOAT, and normalized UNSIGNED_BYTE or UNSIGNED_SHORT.
    std::vector<glm::vec2> read_texcoords(const char* name, std::size_t n) const {
        const std::optional<int> index = attribute(name);
        if (!index) return {};
        const AccessorView view =
            reader_.view(*index, place_, name, {TINYGLTF_TYPE_VEC2},
                         {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
                          TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT});
        same_count(view, name, *index, n);
        if (view.component_type != TINYGLTF_COMPONENT_TYPE_FLOAT && !view.normalized)
            throw Error(accessor_place(name, *index),
                        component_name(view.component_type) +
                            std::string(" texture coordinates must be normalized (0 to 1)"));
        std::vector<glm::vec2> out(view.count);
        for (std::size_t i = 0; i < view.count; ++i) {
            out[i] = glm::vec2(component(view, i, 0), component(view, i, 1));
            if (!std::isfinite(out[i].x) || !std::isfinite(out[i].y))
                throw Error(accessor_place(name, *index),
                            "element " + std::to_string(i) + " is not finite");
        }
        return out;
    }

    const Reader& reader_;
    const tinygltf::Primitive& primitive_;
    const std::string& place_;  // the mesh and primitive: "meshes[0] 'arm' primitives[1]"
    PrimitiveNotes& notes_;
};

// One glTF primitive as one Mesh, or nothing for points and lines.
std::optional<Mesh> convert_primitive(const Reader& reader, const tinygltf::Primitive& primitive,
                                      const std::string& mesh_name, const std::string& place,
                                      PrimitiveNotes& notes) {
    if (!draws_triangles(primitive, Place(reader.where(), place), notes)) return std::nullopt;
    return PrimitiveConverter(reader, primitive, place, notes).convert(mesh_name);
}

// `value` as a float; `what` (a property of `at`) for the message.
float to_float(double value, const Place& at, const std::string& what) {
    return checked_float(value, [&](const std::string& problem) {
        throw Error(Place(at.file, at.path + ": " + what), problem);
    });
}

// What binding a material's base colour texture needs: the model, where its files are, the
// checked KHR_texture_transform facts, and the cache that decodes images.
struct TextureContext {
    const tinygltf::Model& model;
    const fs::path& folder;
    const std::string& where;
    const std::vector<std::optional<TextureTransformFacts>>& transforms;
    raster::TextureCache& cache;
    std::vector<std::string>& found;  // warnings, without the file name
};

raster::Wrap convert_wrap(int value, const Place& at, const char* what) {
    switch (value) {
        case TINYGLTF_TEXTURE_WRAP_REPEAT:
            return raster::Wrap::repeat;
        case TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE:
            return raster::Wrap::clamp_to_edge;
        case TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT:
            return raster::Wrap::mirrored_repeat;
        default:
            throw Error(Place(at.file, at.path + "." + what),
                        std::to_string(value) +
                            " is not a glTF wrap mode (10497 REPEAT, 33071 CLAMP_TO_EDGE, 33648 "
                            "MIRRORED_REPEAT)");
    }
}

// glTF's sampler: absent (or -1 in tinygltf) fields are the defaults, REPEAT, and for the
// filters the implementation's choice, LINEAR and LINEAR_MIPMAP_LINEAR (raster::Sampler's).
raster::Sampler convert_sampler(const tinygltf::Sampler& s, const Place& at) {
    raster::Sampler out;
    out.wrap_s = convert_wrap(s.wrapS, at, "wrapS");
    out.wrap_t = convert_wrap(s.wrapT, at, "wrapT");
    switch (s.magFilter) {
        case -1:
            break;
        case TINYGLTF_TEXTURE_FILTER_NEAREST:
            out.mag = raster::MagFilter::nearest;
            break;
        case TINYGLTF_TEXTURE_FILTER_LINEAR:
            out.mag = raster::MagFilter::linear;
            break;
        default:
            throw Error(Place(at.file, at.path + ".magFilter"),
                        std::to_string(s.magFilter) +
                            " is not a glTF magnification filter (9728 NEAREST, 9729 LINEAR)");
    }
    switch (s.minFilter) {
        case -1:
            break;
        case TINYGLTF_TEXTURE_FILTER_NEAREST:
            out.min = raster::MinFilter::nearest;
            break;
        case TINYGLTF_TEXTURE_FILTER_LINEAR:
            out.min = raster::MinFilter::linear;
            break;
        case TINYGLTF_TEXTURE_FILTER_NEAREST_MIPMAP_NEAREST:
            out.min = raster::MinFilter::nearest_mipmap_nearest;
            break;
        case TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_NEAREST:
            out.min = raster::MinFilter::linear_mipmap_nearest;
            break;
        case TINYGLTF_TEXTURE_FILTER_NEAREST_MIPMAP_LINEAR:
            out.min = raster::MinFilter::nearest_mipmap_linear;
            break;
        case TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_LINEAR:
            out.min = raster::MinFilter::linear_mipmap_linear;
            break;
        default:
            throw Error(Place(at.file, at.path + ".minFilter"),
                        std::to_string(s.minFilter) +
                            " is not a glTF minification filter (9728 NEAREST, 9729 LINEAR, "
                            "9984-9987 the mipmap modes)");
    }
    return out;
}

// The decoded image of `image_index`: from its own file (a URI beside the model, URI-decoded),
// or from the bytes tinygltf kept for a data URI or a buffer view.
std::shared_ptr<const raster::Texture> load_image(const TextureContext& c, std::size_t image_index,
                                                  const std::string& origin) {
    const tinygltf::Image& image = c.model.images[image_index];
    const std::string name = c.where + ": images" + index_step(image_index) + quoted(image.name);
    if (!image.uri.empty()) {
        const std::string file = url_decode(image.uri);
        if (file.find("://") != std::string::npos || file.find('\0') != std::string::npos)
            throw Error(
                Place(c.where, "images" + index_step(image_index)),
                "'" + image.uri + "' is not a file beside the model (used by " + origin + ")");
        // Joined as tinygltf joins buffers (folder + "/" + name).
        return c.cache.load_file(
            c.folder.empty() ? fs::path(file) : fs::path(c.folder.string() + "/" + file), origin);
    }
    if (image.image.empty())
        throw Error(Place(c.where, "images" + index_step(image_index)),
                    "has no image data (used by " + origin + ")");
    raster::TextureSource source;
    source.name =
        name + (image.bufferView >= 0 ? " (buffer view " + std::to_string(image.bufferView) + ")"
                                      : std::string(" (data URI)"));
    source.origin = origin;
    source.bytes = image.image;
    return c.cache.load_bytes(source, c.where + ": images" + index_step(image_index));
}

// pbrMetallicRoughness.baseColorTexture: textures[index] -> its sampler and its source image,
// the texCoord set, and KHR_texture_transform (whose texCoord, when given, wins).
raster::TextureBinding base_color_texture(const TextureContext& c, const tinygltf::Material& m,
                                          std::size_t i, const Place& at,
                                          const std::string& material_name) {
    raster::TextureBinding binding;
    const tinygltf::TextureInfo& info = m.pbrMetallicRoughness.baseColorTexture;
    if (info.index < 0) return binding;
    const Place here(at.file,
                     "materials" + index_step(i) + ".pbrMetallicRoughness.baseColorTexture");
    const std::string origin = "material '" + material_name + "'";
    if (static_cast<std::size_t>(info.index) >= c.model.textures.size())
        throw Error(here, "texture " + std::to_string(info.index) + " does not exist (" +
                              counted(c.model.textures.size(), "texture", "textures") +
                              "; used by " + origin + ")");
    const tinygltf::Texture& texture = c.model.textures[static_cast<std::size_t>(info.index)];
    const Place texture_at(c.where, "textures" + index_step(static_cast<std::size_t>(info.index)));
    // The specification lets an extension supply the image instead (KHR_texture_basisu,
    // EXT_texture_webp without a fallback): a format not read here, so the material is drawn as
    // if untextured rather than the whole file refused.
    if (texture.source < 0) {
        c.found.push_back(texture_at.path +
                          " has no source image Baryon reads (its image comes "
                          "from an extension): " +
                          origin + " is drawn untextured");
        return binding;
    }
    if (static_cast<std::size_t>(texture.source) >= c.model.images.size())
        throw Error(texture_at, "source image " + std::to_string(texture.source) +
                                    " does not exist (" +
                                    counted(c.model.images.size(), "image", "images") +
                                    "; used by " + origin + ")");
    if (texture.sampler >= 0) {
        if (static_cast<std::size_t>(texture.sampler) >= c.model.samplers.size())
            throw Error(texture_at,
                        "sampler " + std::to_string(texture.sampler) + " does not exist (" +
                            counted(c.model.samplers.size(), "sampler", "samplers") + ")");
        binding.sampler = convert_sampler(
            c.model.samplers[static_cast<std::size_t>(texture.sampler)],
            Place(c.where, "samplers" + index_step(static_cast<std::size_t>(texture.sampler))));
    }
    binding.tex_coord = info.texCoord;
    if (i < c.transforms.size() && c.transforms[i]) {
        binding.transform = c.transforms[i]->transform;
        if (c.transforms[i]->tex_coord) binding.tex_coord = *c.transforms[i]->tex_coord;
    }
    if (binding.tex_coord > 1)
        throw Error(here, "texCoord " + std::to_string(binding.tex_coord) + " of " + origin +
                              " is not supported (TEXCOORD_0 and TEXCOORD_1 are read)");
    binding.texture = load_image(c, static_cast<std::size_t>(texture.source), origin);
    return binding;
}

raster::Material convert_material(const tinygltf::Material& m, std::size_t i,
                                  const TextureContext& textures) {
    const std::string& where = textures.where;
    const Place at(where, "materials" + index_step(i) + quoted(m.name));
    raster::Material material;
    material.name = m.name.empty() ? "material_" + std::to_string(i) : m.name;
    const tinygltf::PbrMetallicRoughness& pbr = m.pbrMetallicRoughness;
    if (pbr.baseColorFactor.size() != 4)
        throw Error(at, "baseColorFactor needs 4 numbers, not " +
                            std::to_string(pbr.baseColorFactor.size()));
    glm::vec3 base;
    for (int c = 0; c < 3; ++c) base[c] = to_float(pbr.baseColorFactor[c], at, "baseColorFactor");
    material.base_color = clamp_unit(base);
    // KHR_materials_unlit: base colour x vertex colour, no lighting, which is what unlit means.
    material.unlit = m.extensions.count("KHR_materials_unlit") != 0;
    const float roughness =
        std::clamp(to_float(pbr.roughnessFactor, at, "roughnessFactor"), 0.0f, 1.0f);
    to_float(pbr.metallicFactor, at, "metallicFactor");  // checked, not used
    // Blinn-Phong from roughness: a smooth surface gets a strong, tight highlight, a rough one
    // none. Strength 0.5 * (1 - roughness) (0.25, the default material's, at roughness 0.5); the
    // exponent from the usual mapping alpha = roughness^2, n = 2 / alpha^2 - 2 (30 at roughness
    // 0.5, close to the default 32), kept within [1, 1024]. Metallic is not modelled: the white
    // highlight of a dielectric is drawn either way.
    material.specular = 0.5f * (1.0f - roughness);
    const float alpha = roughness * roughness;
    material.shininess =
        alpha > 0.0f ? std::clamp(2.0f / (alpha * alpha) - 2.0f, 1.0f, 1024.0f) : 1024.0f;
    material.base_color_texture = base_color_texture(textures, m, i, at, material.name);
    return material;
}

CameraNode convert_camera(const tinygltf::Camera& c, std::size_t i, const CameraFacts& facts,
                          const std::string& where) {
    const Place at(where, "cameras" + index_step(i) + quoted(c.name));
    CameraNode camera;
    camera.name = c.name;
    if (c.type == "perspective") {
        const tinygltf::PerspectiveCamera& p = c.perspective;
        camera.projection = raster::Projection::perspective;
        const float yfov = to_float(p.yfov, at, "yfov");
        if (!(yfov > 0.0f && yfov < glm::pi<float>()))
            throw Error(at, "yfov " + std::to_string(p.yfov) + " is not between 0 and pi radians");
        camera.yfov_degrees = glm::degrees(yfov);
        camera.znear = to_float(p.znear, at, "znear");
        if (!(camera.znear > 0.0f))
            throw Error(at, "znear " + std::to_string(p.znear) + " must be greater than 0");
        if (facts.has_zfar) {
            camera.zfar = to_float(p.zfar, at, "zfar");
            if (!(*camera.zfar > camera.znear))
                throw Error(at, "zfar " + std::to_string(p.zfar) + " must be greater than znear " +
                                    std::to_string(p.znear));
        }
        if (facts.has_aspect) {
            camera.aspect = to_float(p.aspectRatio, at, "aspectRatio");
            if (!(*camera.aspect > 0.0f))
                throw Error(
                    at, "aspectRatio " + std::to_string(p.aspectRatio) + " must be greater than 0");
        }
    } else if (c.type == "orthographic") {
        const tinygltf::OrthographicCamera& o = c.orthographic;
        camera.projection = raster::Projection::orthographic;
        camera.xmag = to_float(o.xmag, at, "xmag");
        camera.ymag = to_float(o.ymag, at, "ymag");
        if (camera.xmag == 0.0f || camera.ymag == 0.0f)
            throw Error(at, "xmag and ymag must not be 0");
        // The specification allows an orthographic near plane at 0, and requires a far plane.
        camera.znear = to_float(o.znear, at, "znear");
        if (!(camera.znear >= 0.0f))
            throw Error(at, "znear " + std::to_string(o.znear) + " must not be negative");
        camera.zfar = to_float(o.zfar, at, "zfar");
        if (!(*camera.zfar > camera.znear))
            throw Error(at, "zfar " + std::to_string(o.zfar) + " must be greater than znear " +
                                std::to_string(o.znear));
    } else {
        throw Error(at, "type \"" + c.type + "\" is neither perspective nor orthographic");
    }
    return camera;
}

LocalTransform convert_transform(const tinygltf::Node& node, const Place& at) {
    const auto numbers = [&](const std::vector<double>& values, std::size_t expected,
                             const char* what) {
        if (values.size() != expected)
            throw Error(at, std::string(what) + " needs " + std::to_string(expected) +
                                " numbers, not " + std::to_string(values.size()));
        std::vector<float> out(expected);
        for (std::size_t k = 0; k < expected; ++k)
            out[k] = to_float(values[k], at, what + index_step(k));
        return out;
    };
    if (!node.matrix.empty()) {
        // Column-major in the file, as in glm.
        const std::vector<float> m = numbers(node.matrix, 16, "matrix");
        return LocalTransform::from_matrix(glm::make_mat4(m.data()));
    }
    LocalTransform local;
    if (!node.translation.empty()) {
        const std::vector<float> t = numbers(node.translation, 3, "translation");
        local.translation = glm::vec3(t[0], t[1], t[2]);
    }
    if (!node.rotation.empty()) {
        const std::vector<float> r = numbers(node.rotation, 4, "rotation");
        const glm::quat q(r[3], r[0], r[1], r[2]);  // the file says x, y, z, w
        const float length = glm::length(q);
        // Exporters write unit quaternions to a few digits; a rotation is what they mean.
        if (!(length > 0.0f) || !std::isfinite(length))
            throw Error(at, "rotation is not a unit quaternion (its length is " +
                                std::to_string(length) + ")");
        local.rotation = q / length;
    }
    if (!node.scale.empty()) {
        const std::vector<float> s = numbers(node.scale, 3, "scale");
        local.scale = glm::vec3(s[0], s[1], s[2]);
    }
    return local;
}

// "nodes[0] 'a' -> nodes[1] 'b' -> nodes[0] 'a'", long cycles shortened in the middle.
std::string cycle_string(const Scene& scene, const std::vector<NodeId>& cycle) {
    const auto label = [&](NodeId id) {
        return "nodes[" + std::to_string(id) + "] '" + scene.nodes[id].name + "'";
    };
    constexpr std::size_t kShown = 8;
    std::string out;
    for (std::size_t i = 0; i < cycle.size(); ++i) {
        if (cycle.size() > 2 * kShown && i == kShown) {
            out += " -> ... (" + std::to_string(cycle.size() - 2 * kShown) + " more)";
            i = cycle.size() - kShown;
        }
        out += (out.empty() ? "" : " -> ") + label(cycle[i]);
    }
    return out;
}

// Every node is walked (not only from the roots: nodes in a cycle may all be children), with
// the one scene walk, so a chain of any depth is fine; a child that is on the current path closes
// a cycle. A child reached a second time from another parent (a shared subtree) is not a cycle.
void check_acyclic(const Scene& scene, const std::string& where) {
    struct Visitor {
        const Scene& scene;
        const std::string& where;

        const std::vector<NodeId>& children(NodeId id) const { return scene.nodes[id].children; }
        void cycle(const WalkCycle<NodeId>& c) const {
            const std::span<const NodeId> loop = c.loop();
            throw Error(Place(where),
                        "node cycle: " + cycle_string(scene, {loop.begin(), loop.end()}) +
                            " (a node is its own ancestor)");
        }
    };
    std::vector<NodeId> every_node(scene.nodes.size());
    std::iota(every_node.begin(), every_node.end(), NodeId{0});
    walk(Shared::once, every_node, Visitor{scene, where});
}

// Materials, in file order; the default one is added at the end, if some primitive has none.
void convert_materials(const tinygltf::Model& model, const TextureContext& textures, Scene& scene) {
    for (std::size_t i = 0; i < model.materials.size(); ++i)
        scene.add_material(convert_material(model.materials[i], i, textures));
}

// Meshes: one Mesh per triangle primitive, so a glTF mesh is a list of them (indexed by glTF
// mesh).
std::vector<std::vector<MeshId>> convert_meshes(const tinygltf::Model& model,
                                                const std::string& where, Scene& scene,
                                                PrimitiveNotes& notes) {
    const Reader reader(model, where);
    std::optional<std::uint32_t> default_material;
    std::vector<std::vector<MeshId>> meshes_of(model.meshes.size());
    for (std::size_t m = 0; m < model.meshes.size(); ++m) {
        const tinygltf::Mesh& gm = model.meshes[m];
        const std::string base = gm.name.empty() ? "mesh_" + std::to_string(m) : gm.name;
        for (std::size_t k = 0; k < gm.primitives.size(); ++k) {
            const tinygltf::Primitive& primitive = gm.primitives[k];
            const std::string place =
                "meshes" + index_step(m) + quoted(gm.name) + " primitives" + index_step(k);
            std::optional<Mesh> mesh =
                convert_primitive(reader, primitive, base + "/" + std::to_string(k), place, notes);
            if (!mesh) continue;
            if (primitive.material >= 0) {
                if (static_cast<std::size_t>(primitive.material) >= model.materials.size())
                    throw Error(Place(where, place),
                                "material " + std::to_string(primitive.material) +
                                    " does not exist (" +
                                    counted(model.materials.size(), "material", "materials") + ")");
                mesh->material = static_cast<std::uint32_t>(primitive.material);
            } else {
                if (!default_material) default_material = scene.add_material({});
                mesh->material = *default_material;
            }
            meshes_of[m].push_back(scene.add_mesh(std::move(*mesh)));
        }
    }
    return meshes_of;
}

// Nodes, with the glTF indices as ids; the cameras they carry become the scene's cameras.
void convert_nodes(const tinygltf::Model& model, const std::vector<std::vector<MeshId>>& meshes_of,
                   const std::vector<CameraNode>& cameras, const std::string& where, Scene& scene) {
    const std::size_t node_count = model.nodes.size();
    if (node_count > std::numeric_limits<NodeId>::max())
        throw Error(Place(where), "too many nodes");
    scene.nodes.resize(node_count);
    for (std::size_t i = 0; i < node_count; ++i) {
        const tinygltf::Node& gn = model.nodes[i];
        const Place at(where, "nodes" + index_step(i) + quoted(gn.name));
        Node& node = scene.nodes[i];
        node.name = gn.name.empty() ? "node_" + std::to_string(i) : gn.name;
        node.local = convert_transform(gn, at);
        node.children.reserve(gn.children.size());
        for (const int child : gn.children) {
            if (child < 0 || static_cast<std::size_t>(child) >= node_count)
                throw Error(at, "child " + std::to_string(child) + " does not exist (" +
                                    counted(node_count, "node", "nodes") + ")");
            node.children.push_back(static_cast<NodeId>(child));
        }
        if (gn.mesh >= 0) {
            if (static_cast<std::size_t>(gn.mesh) >= model.meshes.size())
                throw Error(at, "mesh " + std::to_string(gn.mesh) + " does not exist (" +
                                    counted(model.meshes.size(), "mesh", "meshes") + ")");
            node.meshes = meshes_of[static_cast<std::size_t>(gn.mesh)];
        }
        if (gn.camera >= 0) {
            if (static_cast<std::size_t>(gn.camera) >= cameras.size())
                throw Error(at, "camera " + std::to_string(gn.camera) + " does not exist (" +
                                    counted(cameras.size(), "camera", "cameras") + ")");
            CameraNode camera = cameras[static_cast<std::size_t>(gn.camera)];
            if (camera.name.empty()) camera.name = node.name;
            camera.node = static_cast<NodeId>(i);
            scene.cameras.push_back(std::move(camera));
        }
    }
}

// The roots of the scene asked for, else of the file's own, else of the first.
void choose_scene(const tinygltf::Model& model, std::optional<int> scene_index,
                  const std::string& where, Scene& scene) {
    if (model.scenes.empty()) throw Error(Place(where), "the file has no scene (no 'scenes')");
    const auto scene_count = static_cast<long long>(model.scenes.size());
    const std::string scenes = counted(model.scenes.size(), "scene", "scenes");
    long long chosen = 0;
    if (scene_index) {
        chosen = *scene_index;
        if (chosen < 0 || chosen >= scene_count)
            throw Error(Place(where),
                        "scene " + std::to_string(chosen) + " does not exist (" + scenes + ")");
    } else if (model.defaultScene >= 0) {
        chosen = model.defaultScene;
        if (chosen >= scene_count)
            throw Error(Place(where, "scene"), "the default scene " + std::to_string(chosen) +
                                                   " does not exist (" + scenes + ")");
    }
    const tinygltf::Scene& gs = model.scenes[static_cast<std::size_t>(chosen)];
    const std::size_t node_count = model.nodes.size();
    for (std::size_t k = 0; k < gs.nodes.size(); ++k) {
        const int root = gs.nodes[k];
        if (root < 0 || static_cast<std::size_t>(root) >= node_count)
            throw Error(Place(where, "scenes" + index_step(static_cast<std::size_t>(chosen)) +
                                         ".nodes" + index_step(k)),
                        "node " + std::to_string(root) + " does not exist (" +
                            counted(node_count, "node", "nodes") + ")");
        scene.roots.push_back(static_cast<NodeId>(root));
    }
}

// ---------------------------------------------------------------------------------------------
// Animations (glTF 2.0, "Animations"): samplers of key times and values, and channels that let
// them drive a node's translation, rotation, scale or morph weights.

std::optional<AnimationPath> animation_path(const std::string& name) {
    if (name == "translation") return AnimationPath::translation;
    if (name == "rotation") return AnimationPath::rotation;
    if (name == "scale") return AnimationPath::scale;
    if (name == "weights") return AnimationPath::weights;
    return std::nullopt;  // "pointer" (KHR_animation_pointer) or another extension's
}

const char* path_name(AnimationPath path) {
    switch (path) {
        case AnimationPath::translation:
            return "translation";
        case AnimationPath::rotation:
            return "rotation";
        case AnimationPath::scale:
            return "scale";
        case AnimationPath::weights:
            break;
    }
    return "weights";
}

// The morph targets of a node's mesh (the specification: every primitive of a mesh has as many).
std::size_t morph_target_count(const tinygltf::Model& model, std::size_t node) {
    const int mesh = model.nodes[node].mesh;
    if (mesh < 0 || static_cast<std::size_t>(mesh) >= model.meshes.size()) return 0;
    const std::vector<tinygltf::Primitive>& primitives =
        model.meshes[static_cast<std::size_t>(mesh)].primitives;
    return primitives.empty() ? 0 : primitives[0].targets.size();
}

Interpolation convert_interpolation(const std::string& name, const Place& at) {
    if (name.empty() || name == "LINEAR") return Interpolation::linear;
    if (name == "STEP") return Interpolation::step;
    if (name == "CUBICSPLINE") return Interpolation::cubic_spline;
    throw Error(at, "'" + name + "' is not LINEAR, STEP or CUBICSPLINE");
}

// The key times: at least one, finite, non-negative and strictly increasing.
std::vector<float> read_key_times(const Reader& reader, int accessor, const std::string& place) {
    const AccessorView view = reader.view(accessor, place, "key times", {TINYGLTF_TYPE_SCALAR},
                                          {TINYGLTF_COMPONENT_TYPE_FLOAT});
    const Place at(reader.where(), place + ": accessors" + index_step(accessor));
    if (view.count == 0) throw Error(at, "has no keys");
    std::vector<float> times(view.count);
    for (std::size_t k = 0; k < view.count; ++k) {
        times[k] = component(view, k, 0);
        const std::string key = "key " + std::to_string(k) + " (" + std::to_string(times[k]) + ")";
        if (!std::isfinite(times[k])) throw Error(at, key + " is not finite");
        if (times[k] < 0.0f) throw Error(at, key + " is negative");
        if (k > 0 && !(times[k] > times[k - 1]))
            throw Error(at, key + " is not after the key before it: times must increase");
    }
    return times;
}

// The key values for what the sampler drives (nothing: any of glTF's output types, read only to
// check them): translation and scale VEC3 of floats, rotation VEC4 and weights SCALAR of floats
// or normalised integers. Weights hold a whole number of values per key.
std::vector<float> read_key_values(const Reader& reader, int accessor, const std::string& place,
                                   std::optional<AnimationPath> path, std::size_t values_per_key) {
    constexpr int kFloat = TINYGLTF_COMPONENT_TYPE_FLOAT;
    const auto quantized = {kFloat, TINYGLTF_COMPONENT_TYPE_BYTE,
                            TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_SHORT,
                            TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT};
    const std::string what = std::string(path ? path_name(*path) : "key") + " values";
    const AccessorView view = [&] {
        if (!path)
            return reader.view(accessor, place, what.c_str(),
                               {TINYGLTF_TYPE_SCALAR, TINYGLTF_TYPE_VEC3, TINYGLTF_TYPE_VEC4},
                               quantized);
        if (*path == AnimationPath::rotation)
            return reader.view(accessor, place, what.c_str(), {TINYGLTF_TYPE_VEC4}, quantized);
        if (*path == AnimationPath::weights)
            return reader.view(accessor, place, what.c_str(), {TINYGLTF_TYPE_SCALAR}, quantized);
        return reader.view(accessor, place, what.c_str(), {TINYGLTF_TYPE_VEC3}, {kFloat});
    }();
    const Place at(reader.where(), place + ": accessors" + index_step(accessor));
    if (view.component_type != kFloat && !view.normalized)
        throw Error(at, what + " of integers must be normalized");
    const bool per_target = !path || *path == AnimationPath::weights;
    const bool whole = per_target ? (view.count > 0 && view.count % values_per_key == 0)
                                  : view.count == values_per_key;
    if (!whole)
        throw Error(at, std::to_string(view.count) + " elements, but the input's keys need " +
                            (per_target ? "a multiple of " : "") + std::to_string(values_per_key));
    std::vector<float> values(view.count * static_cast<std::size_t>(view.components));
    for (std::size_t i = 0; i < view.count; ++i)
        for (int c = 0; c < view.components; ++c) {
            float& v =
                values[i * static_cast<std::size_t>(view.components) + static_cast<std::size_t>(c)];
            v = component(view, i, c);
            if (!std::isfinite(v))
                throw Error(at, "element " + std::to_string(i) + " is not finite");
        }
    return values;
}

AnimationSampler convert_animation_sampler(const Reader& reader,
                                           const tinygltf::AnimationSampler& s,
                                           const std::string& place,
                                           std::optional<AnimationPath> path) {
    AnimationSampler out;
    out.interpolation =
        convert_interpolation(s.interpolation, Place(reader.where(), place + ".interpolation"));
    out.times = read_key_times(reader, s.input, place + ".input");
    // A cubic spline's key is an in-tangent, a value and an out-tangent.
    const std::size_t per_key = out.interpolation == Interpolation::cubic_spline ? 3 : 1;
    out.values =
        read_key_values(reader, s.output, place + ".output", path, out.times.size() * per_key);
    if (path == AnimationPath::rotation) {
        const std::size_t offset = per_key == 3 ? 4 : 0;
        for (std::size_t k = 0; k < out.times.size(); ++k) {
            const float* q = &out.values[k * per_key * 4 + offset];
            if (!(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3] > 0.0f))
                throw Error(Place(reader.where(), place + ".output"),
                            "key " + std::to_string(k) + " is not a rotation (0, 0, 0, 0)");
        }
    }
    return out;
}

// Channels whose target path Baryon does not know, counted for one warning.
struct SkippedChannels {
    std::size_t count = 0;
    std::string first;
};

// Reads one channel's sampler, node and path into `out`, noting which path each sampler drives.
void convert_channel(const tinygltf::Model& model, const tinygltf::AnimationChannel& c,
                     const Place& at, std::vector<std::optional<AnimationPath>>& drives,
                     const Scene& scene, Animation& out, SkippedChannels& skipped) {
    const std::optional<AnimationPath> path = animation_path(c.target_path);
    if (!path) {
        if (skipped.count++ == 0) skipped.first = at.path + " ('" + c.target_path + "')";
        return;
    }
    if (c.sampler < 0 || static_cast<std::size_t>(c.sampler) >= drives.size())
        throw Error(Place(at.file, at.path + ".sampler"),
                    "sampler " + std::to_string(c.sampler) + " does not exist (" +
                        counted(drives.size(), "sampler", "samplers") + ")");
    const Place node_at(at.file, at.path + ".target.node");
    if (c.target_node < 0 || static_cast<std::size_t>(c.target_node) >= model.nodes.size())
        throw Error(node_at, "node " + std::to_string(c.target_node) + " does not exist (" +
                                 counted(model.nodes.size(), "node", "nodes") + ")");
    const auto node = static_cast<std::size_t>(c.target_node);
    std::optional<AnimationPath>& driven = drives[static_cast<std::size_t>(c.sampler)];
    if (driven && *driven != *path)
        throw Error(at, "sampler " + std::to_string(c.sampler) + " drives both " +
                            path_name(*driven) + " and " + path_name(*path));
    driven = path;
    const LocalTransform& local = scene.nodes[node].local;
    glm::vec3 t, s;
    glm::quat r;
    if (*path != AnimationPath::weights && local.matrix && !decompose_trs(*local.matrix, t, r, s))
        throw Error(node_at, "nodes[" + std::to_string(node) +
                                 "] has a matrix that is not translation * rotation * scale, so "
                                 "its " +
                                 path_name(*path) + " cannot be animated");
    if (*path == AnimationPath::weights && morph_target_count(model, node) == 0)
        throw Error(node_at, "nodes[" + std::to_string(node) +
                                 "] has no mesh with morph targets, so it has no weights");
    out.channels.push_back(
        AnimationChannel{static_cast<NodeId>(node), *path, static_cast<std::uint32_t>(c.sampler)});
}

// A weights channel's sampler must hold one value per morph target of the node's mesh per key.
void check_weight_counts(const tinygltf::Model& model, const Animation& a,
                         std::span<const std::string> channel_places, const std::string& where) {
    for (std::size_t k = 0; k < a.channels.size(); ++k) {
        const AnimationChannel& c = a.channels[k];
        if (c.path != AnimationPath::weights) continue;
        const std::size_t targets = morph_target_count(model, c.node);
        const std::size_t per_key = key_components(a.samplers[c.sampler], c.path);
        if (per_key != targets)
            throw Error(Place(where, channel_places[k]),
                        "sampler " + std::to_string(c.sampler) + " holds " +
                            std::to_string(per_key) + " weight(s) per key, but nodes[" +
                            std::to_string(c.node) + "]'s mesh has " + std::to_string(targets) +
                            " morph target(s)");
    }
}

// Every animation, its channels first (so each sampler is read for what it drives), the channel
// places as the file numbers them (`json_channels`: see CheckedGltf::animation_channels).
void convert_animations(const tinygltf::Model& model,
                        const std::vector<std::vector<std::size_t>>& json_channels,
                        const std::string& where, Scene& scene, std::vector<std::string>& found) {
    const Reader reader(model, where);
    SkippedChannels skipped;
    for (std::size_t a = 0; a < model.animations.size(); ++a) {
        const tinygltf::Animation& ga = model.animations[a];
        const std::string base = "animations" + index_step(a);
        Animation out;
        out.name = ga.name;
        std::vector<std::optional<AnimationPath>> drives(ga.samplers.size());
        std::vector<std::string> places;
        for (std::size_t k = 0; k < ga.channels.size(); ++k) {
            const bool mapped = a < json_channels.size() && k < json_channels[a].size();
            const Place at(where,
                           base + ".channels" + index_step(mapped ? json_channels[a][k] : k));
            const std::size_t before = out.channels.size();
            convert_channel(model, ga.channels[k], at, drives, scene, out, skipped);
            if (out.channels.size() > before) places.push_back(at.path);
        }
        for (std::size_t s = 0; s < ga.samplers.size(); ++s)
            out.samplers.push_back(convert_animation_sampler(
                reader, ga.samplers[s], base + ".samplers" + index_step(s), drives[s]));
        check_weight_counts(model, out, places, where);
        scene.animations.push_back(std::move(out));
    }
    if (skipped.count > 0)
        found.push_back(std::to_string(skipped.count) +
                        " animation channel(s) skipped: their target path is not translation, "
                        "rotation, scale or weights (first " +
                        skipped.first + ")");
}

// What was skipped or approximated, once each.
void note_ignored(const tinygltf::Model& model, PrimitiveNotes& notes,
                  std::vector<std::string>& found) {
    if (notes.skipped > 0)
        found.push_back("skipped " + counted(notes.skipped, "primitive", "primitives") +
                        " drawn as points or lines: only triangles are drawn");
    if (notes.replaced_normals > 0)
        found.push_back(
            counted(notes.replaced_normals, "zero-length normal", "zero-length normals") +
            " replaced by computed ones");
    for (std::string& message : notes.messages) found.push_back(std::move(message));
    // Only base colour is textured; normal, occlusion, emissive and metallic-roughness maps
    // are not drawn.
    std::size_t other_textures = 0;
    for (const tinygltf::Material& m : model.materials)
        for (const int index :
             {m.normalTexture.index, m.occlusionTexture.index, m.emissiveTexture.index,
              m.pbrMetallicRoughness.metallicRoughnessTexture.index})
            if (index >= 0) ++other_textures;
    if (other_textures > 0)
        found.push_back(counted(other_textures,
                                "normal, occlusion, emissive or metallic-roughness "
                                "texture",
                                "normal, occlusion, emissive or metallic-roughness textures") +
                        " ignored (only base colour is textured)");
    if (!model.skins.empty())
        found.push_back("skin(s) ignored: " + std::to_string(model.skins.size()) +
                        " (meshes are drawn in their bind pose)");
}

}  // namespace

Scene load_gltf(const std::filesystem::path& path, std::optional<int> scene_index,
                std::vector<std::string>* warnings, raster::TextureCache* textures) {
    raster::TextureCache own_textures;
    if (!textures) textures = &own_textures;
    const std::string where = path.string();
    CheckedGltf file = read_checked_gltf(path, where);
    std::vector<std::string> found = std::move(file.warnings);  // without the file name yet
    const tinygltf::Model model = run_tinygltf(file, path.parent_path(), where, found);
    file.bytes = {};  // tinygltf has copied what it keeps

    Scene scene;
    const fs::path folder = path.parent_path();
    convert_materials(
        model, TextureContext{model, folder, where, file.base_color_transforms, *textures, found},
        scene);
    PrimitiveNotes notes;
    const std::vector<std::vector<MeshId>> meshes_of = convert_meshes(model, where, scene, notes);
    std::vector<CameraNode> cameras;
    for (std::size_t i = 0; i < model.cameras.size(); ++i)
        cameras.push_back(convert_camera(
            model.cameras[i], i, i < file.cameras.size() ? file.cameras[i] : CameraFacts{}, where));
    convert_nodes(model, meshes_of, cameras, where, scene);
    check_acyclic(scene, where);
    choose_scene(model, scene_index, where, scene);
    convert_animations(model, file.animation_channels, where, scene, found);
    note_ignored(model, notes, found);

    // A safety net: the checks above should leave nothing for check_mesh to find.
    for (const Mesh& mesh : scene.meshes) check_mesh(mesh, where);
    if (warnings)
        for (const std::string& message : found) warnings->push_back(where + ": " + message);
    return scene;
}

}  // namespace baryon::scene
