// The checks of gltf_check.h. The schema tables follow the JSON schema of glTF 2.0; tinygltf
// ignores a wrongly typed optional property without a word, so every one is reported here with
// its JSON path.
#include "scenegraph/io/gltf_check.h"

#include <algorithm>
#include <bit>
#include <cctype>
#include <cstdint>
#include <cstring>
#include <initializer_list>
#include <limits>
#include <span>
#include <system_error>

#include "core/error.h"
#include "scenegraph/io/checked_json.h"
#include "scenegraph/io/input_file.h"

namespace baryon::scene {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

// The GLB header is read with memcpy into host integers; glTF is little-endian.
static_assert(std::endian::native == std::endian::little, "the glTF reader assumes little-endian");

// ---------------------------------------------------------------------------------------------
// The file, before tinygltf.

// The whole file, read once, after the checks tinygltf's size fields need.
std::string read_file(const fs::path& path, const std::string& where) {
    InputFile file(path, where);
    if (file.size() == 0) throw Error(Place{where}, "the file is empty");
    // tinygltf keeps sizes in 32-bit unsigned ints.
    if (file.size() >= std::numeric_limits<std::uint32_t>::max())
        throw Error(Place{where}, "the file is larger than 4 GiB, which tinygltf cannot read");
    return file.read();
}

std::uint32_t read_u32(std::string_view bytes, std::size_t offset) {
    std::uint32_t v;
    std::memcpy(&v, bytes.data() + offset, 4);
    return v;
}

bool has_glb_magic(std::string_view bytes) {
    return bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
}

// The JSON chunk of a .glb, after checking the header against the file's real size: tinygltf
// checks these too, but says only "Invalid glTF binary." for all of them.
std::string_view glb_json(std::string_view bytes, const std::string& where) {
    if (!has_glb_magic(bytes))
        throw Error(Place{where}, "not a binary glTF file (it does not start with 'glTF')");
    if (bytes.size() < 12)
        throw Error(Place{where}, "truncated: " + std::to_string(bytes.size()) +
                                      " bytes, shorter than the 12-byte binary glTF header");
    const std::uint32_t version = read_u32(bytes, 4);
    if (version == 1)
        throw Error(Place{where},
                    "glTF 1.0 is not supported, only glTF 2.0 (binary glTF version 1)");
    if (version != 2)
        throw Error(Place{where},
                    "binary glTF version " + std::to_string(version) + " is not supported, only 2");
    const std::uint32_t length = read_u32(bytes, 8);
    if (length > bytes.size())
        throw Error(Place{where}, "truncated: the header says " + std::to_string(length) +
                                      " bytes, the file has " + std::to_string(bytes.size()));
    if (length < 20)
        throw Error(Place{where}, "truncated: " + std::to_string(length) +
                                      " bytes leave no room for the JSON chunk");
    const std::uint32_t json_length = read_u32(bytes, 12);
    if (read_u32(bytes, 16) != 0x4E4F534Au)  // "JSON"
        throw Error(Place{where}, "the first chunk of a binary glTF must be its JSON");
    if (json_length > length - 20)
        throw Error(Place{where}, "truncated: the JSON chunk of " + std::to_string(json_length) +
                                      " bytes runs past the end of the " + std::to_string(length) +
                                      "-byte file");
    return bytes.substr(20, json_length);
}

// tinygltf turns `extras` and `extensions` into its own values by recursion, and a few
// thousand nested arrays overflow the stack; real glTF nests a handful of levels.
constexpr int kMaxJsonNesting = 256;

void check_nesting(std::string_view text, const std::string& where) {
    int depth = 0;
    bool in_string = false;
    for (std::size_t i = 0; i < text.size(); ++i) {
        const char c = text[i];
        if (in_string) {
            if (c == '\\')
                ++i;
            else if (c == '"')
                in_string = false;
        } else if (c == '"') {
            in_string = true;
        } else if (c == '[' || c == '{') {
            if (++depth > kMaxJsonNesting)
                throw Error(Place{where}, "the JSON is nested more than " +
                                              std::to_string(kMaxJsonNesting) + " levels deep");
        } else if (c == ']' || c == '}') {
            --depth;
        }
    }
}

json parse_json(std::string_view text, const std::string& where) {
    try {
        return json::parse(text.begin(), text.end());
    } catch (const json::exception& e) {
        // "[json.exception.parse_error.101] parse error at line 1, column 2: ..." without the tag.
        std::string_view message = e.what();
        if (message.starts_with("[json.exception.")) {
            const std::size_t close = message.find("] ");
            if (close != std::string_view::npos) message.remove_prefix(close + 2);
        }
        throw Error(Place{where}, "not valid JSON: " + std::string(message));
    }
}

// glTF 1.0 files say so in asset.version (some as the number 1), or keep their scenes, meshes
// and nodes in objects keyed by id instead of arrays.
void check_version(const json& doc, const std::string& where) {
    if (!doc.is_object()) throw Error(Place{where}, "the JSON root is not an object");
    const auto asset = doc.find("asset");
    const json* version = nullptr;
    if (asset != doc.end() && asset->is_object()) {
        const auto it = asset->find("version");
        if (it != asset->end()) version = &*it;
    }
    const std::string v = !version               ? std::string()
                          : version->is_string() ? version->get<std::string>()
                                                 : version->dump();
    if (v == "1" || v.starts_with("1."))
        throw Error(Place{where}, "glTF 1.0 is not supported, only glTF 2.0 (asset.version is " +
                                      (version->is_string() ? "\"" + v + "\"" : v) + ")");
    for (const char* key : {"scenes", "nodes", "meshes", "accessors"}) {
        const auto it = doc.find(key);
        if (it != doc.end() && it->is_object())
            throw Error(Place{where}, std::string("glTF 1.0 is not supported, only glTF 2.0 ('") +
                                          key + "' is an object, as in glTF 1.0)");
    }
    if (asset == doc.end() || !asset->is_object())
        throw Error(Place{where}, "asset: missing, or not an object (every glTF 2.0 file has one)");
    if (!version || !version->is_string())
        throw Error(Place{where}, "asset.version: missing, or not a string");
    if (!v.starts_with("2."))
        throw Error(Place{where}, "glTF version \"" + v + "\" is not supported, only 2.0");
    const auto min_version = asset->find("minVersion");
    if (min_version != asset->end() && min_version->is_string() &&
        min_version->get_ref<const std::string&>() != "2.0")
        throw Error(Place{where}, "the file needs glTF " + min_version->get<std::string>() +
                                      ", only glTF 2.0 is supported");
}

// ---------------------------------------------------------------------------------------------
// The types of the core glTF 2.0 properties, after the JSON schema of the specification.
// tinygltf ignores a wrongly typed optional property without a word; these tables let every
// one of them be reported with its JSON path. Unknown properties are allowed, as the schema
// allows them.

enum class Kind {
    object,  // the listed fields; every object may also carry `extensions` and `extras`
    map,     // an object whose every value has `element`'s type
    array,   // every element has `element`'s type
    string,
    number,
    boolean,
    integer,  // an enum value such as componentType: an integer that fits an int
    index,    // a glTF id: an integer in [0, INT_MAX] (tinygltf keeps ids in ints)
    size,     // a byte offset, length or count: a non-negative integer
};

struct Type;
struct Field {
    std::string_view name;
    const Type* type;
    bool required = false;
};
struct Type {
    Kind kind;
    std::span<const Field> fields = {};
    const Type* element = nullptr;
};

constexpr Type kString{Kind::string};
constexpr Type kNumber{Kind::number};
constexpr Type kBoolean{Kind::boolean};
constexpr Type kInteger{Kind::integer};
constexpr Type kIndex{Kind::index};
constexpr Type kSize{Kind::size};
constexpr Type kStrings{Kind::array, {}, &kString};
constexpr Type kNumbers{Kind::array, {}, &kNumber};
constexpr Type kIndices{Kind::array, {}, &kIndex};
constexpr Type kIndexMap{Kind::map, {}, &kIndex};
constexpr Type kIndexMaps{Kind::array, {}, &kIndexMap};
constexpr Type kPlainObject{Kind::object};
// extension.schema.json: every value of an `extensions` object is itself an object.
constexpr Type kExtensions{Kind::map, {}, &kPlainObject};

constexpr Field kAssetFields[] = {{"copyright", &kString},
                                  {"generator", &kString},
                                  {"version", &kString, true},
                                  {"minVersion", &kString}};
constexpr Type kAsset{Kind::object, kAssetFields};

constexpr Field kBufferFields[] = {
    {"uri", &kString}, {"byteLength", &kSize, true}, {"name", &kString}};
constexpr Type kBuffer{Kind::object, kBufferFields};

constexpr Field kBufferViewFields[] = {{"buffer", &kIndex, true},    {"byteOffset", &kSize},
                                       {"byteLength", &kSize, true}, {"byteStride", &kSize},
                                       {"target", &kInteger},        {"name", &kString}};
constexpr Type kBufferView{Kind::object, kBufferViewFields};

constexpr Field kSparseIndicesFields[] = {
    {"bufferView", &kIndex, true}, {"byteOffset", &kSize}, {"componentType", &kInteger, true}};
constexpr Type kSparseIndices{Kind::object, kSparseIndicesFields};
constexpr Field kSparseValuesFields[] = {{"bufferView", &kIndex, true}, {"byteOffset", &kSize}};
constexpr Type kSparseValues{Kind::object, kSparseValuesFields};
constexpr Field kSparseFields[] = {
    {"count", &kSize, true}, {"indices", &kSparseIndices, true}, {"values", &kSparseValues, true}};
constexpr Type kSparse{Kind::object, kSparseFields};

constexpr Field kAccessorFields[] = {
    {"bufferView", &kIndex},   {"byteOffset", &kSize},  {"componentType", &kInteger, true},
    {"normalized", &kBoolean}, {"count", &kSize, true}, {"type", &kString, true},
    {"max", &kNumbers},        {"min", &kNumbers},      {"sparse", &kSparse},
    {"name", &kString}};
constexpr Type kAccessor{Kind::object, kAccessorFields};

constexpr Field kTextureInfoFields[] = {{"index", &kIndex, true}, {"texCoord", &kIndex}};
constexpr Type kTextureInfo{Kind::object, kTextureInfoFields};
constexpr Field kNormalTextureInfoFields[] = {
    {"index", &kIndex, true}, {"texCoord", &kIndex}, {"scale", &kNumber}};
constexpr Type kNormalTextureInfo{Kind::object, kNormalTextureInfoFields};
constexpr Field kOcclusionTextureInfoFields[] = {
    {"index", &kIndex, true}, {"texCoord", &kIndex}, {"strength", &kNumber}};
constexpr Type kOcclusionTextureInfo{Kind::object, kOcclusionTextureInfoFields};

constexpr Field kPbrFields[] = {{"baseColorFactor", &kNumbers},
                                {"baseColorTexture", &kTextureInfo},
                                {"metallicFactor", &kNumber},
                                {"roughnessFactor", &kNumber},
                                {"metallicRoughnessTexture", &kTextureInfo}};
constexpr Type kPbr{Kind::object, kPbrFields};

constexpr Field kMaterialFields[] = {{"name", &kString},
                                     {"pbrMetallicRoughness", &kPbr},
                                     {"normalTexture", &kNormalTextureInfo},
                                     {"occlusionTexture", &kOcclusionTextureInfo},
                                     {"emissiveTexture", &kTextureInfo},
                                     {"emissiveFactor", &kNumbers},
                                     {"alphaMode", &kString},
                                     {"alphaCutoff", &kNumber},
                                     {"doubleSided", &kBoolean}};
constexpr Type kMaterial{Kind::object, kMaterialFields};

constexpr Field kPrimitiveFields[] = {{"attributes", &kIndexMap, true},
                                      {"indices", &kIndex},
                                      {"material", &kIndex},
                                      {"mode", &kInteger},
                                      {"targets", &kIndexMaps}};
constexpr Type kPrimitive{Kind::object, kPrimitiveFields};
constexpr Type kPrimitives{Kind::array, {}, &kPrimitive};

constexpr Field kMeshFields[] = {
    {"primitives", &kPrimitives, true}, {"weights", &kNumbers}, {"name", &kString}};
constexpr Type kMesh{Kind::object, kMeshFields};

constexpr Field kNodeFields[] = {{"camera", &kIndex},    {"children", &kIndices},
                                 {"skin", &kIndex},      {"matrix", &kNumbers},
                                 {"mesh", &kIndex},      {"rotation", &kNumbers},
                                 {"scale", &kNumbers},   {"translation", &kNumbers},
                                 {"weights", &kNumbers}, {"name", &kString}};
constexpr Type kNode{Kind::object, kNodeFields};

constexpr Field kSceneFields[] = {{"nodes", &kIndices}, {"name", &kString}};
constexpr Type kScene{Kind::object, kSceneFields};

constexpr Field kOrthographicFields[] = {{"xmag", &kNumber, true},
                                         {"ymag", &kNumber, true},
                                         {"zfar", &kNumber, true},
                                         {"znear", &kNumber, true}};
constexpr Type kOrthographic{Kind::object, kOrthographicFields};
constexpr Field kPerspectiveFields[] = {{"aspectRatio", &kNumber},
                                        {"yfov", &kNumber, true},
                                        {"zfar", &kNumber},
                                        {"znear", &kNumber, true}};
constexpr Type kPerspective{Kind::object, kPerspectiveFields};
constexpr Field kCameraFields[] = {{"orthographic", &kOrthographic},
                                   {"perspective", &kPerspective},
                                   {"type", &kString, true},
                                   {"name", &kString}};
constexpr Type kCamera{Kind::object, kCameraFields};

constexpr Field kImageFields[] = {
    {"uri", &kString}, {"mimeType", &kString}, {"bufferView", &kIndex}, {"name", &kString}};
constexpr Type kImage{Kind::object, kImageFields};

constexpr Field kSamplerFields[] = {{"magFilter", &kInteger},
                                    {"minFilter", &kInteger},
                                    {"wrapS", &kInteger},
                                    {"wrapT", &kInteger},
                                    {"name", &kString}};
constexpr Type kSampler{Kind::object, kSamplerFields};

constexpr Field kTextureFields[] = {{"sampler", &kIndex}, {"source", &kIndex}, {"name", &kString}};
constexpr Type kTexture{Kind::object, kTextureFields};

constexpr Field kSkinFields[] = {{"inverseBindMatrices", &kIndex},
                                 {"skeleton", &kIndex},
                                 {"joints", &kIndices, true},
                                 {"name", &kString}};
constexpr Type kSkin{Kind::object, kSkinFields};

constexpr Field kChannelTargetFields[] = {{"node", &kIndex}, {"path", &kString, true}};
constexpr Type kChannelTarget{Kind::object, kChannelTargetFields};
constexpr Field kChannelFields[] = {{"sampler", &kIndex, true}, {"target", &kChannelTarget, true}};
constexpr Type kChannel{Kind::object, kChannelFields};
constexpr Field kAnimationSamplerFields[] = {
    {"input", &kIndex, true}, {"interpolation", &kString}, {"output", &kIndex, true}};
constexpr Type kAnimationSampler{Kind::object, kAnimationSamplerFields};
constexpr Type kChannels{Kind::array, {}, &kChannel};
constexpr Type kAnimationSamplers{Kind::array, {}, &kAnimationSampler};
constexpr Field kAnimationFields[] = {
    {"channels", &kChannels, true}, {"samplers", &kAnimationSamplers, true}, {"name", &kString}};
constexpr Type kAnimation{Kind::object, kAnimationFields};

constexpr Type kAccessors{Kind::array, {}, &kAccessor};
constexpr Type kAnimations{Kind::array, {}, &kAnimation};
constexpr Type kBuffers{Kind::array, {}, &kBuffer};
constexpr Type kBufferViews{Kind::array, {}, &kBufferView};
constexpr Type kCameras{Kind::array, {}, &kCamera};
constexpr Type kImages{Kind::array, {}, &kImage};
constexpr Type kMaterials{Kind::array, {}, &kMaterial};
constexpr Type kMeshes{Kind::array, {}, &kMesh};
constexpr Type kNodes{Kind::array, {}, &kNode};
constexpr Type kSamplers{Kind::array, {}, &kSampler};
constexpr Type kScenes{Kind::array, {}, &kScene};
constexpr Type kSkins{Kind::array, {}, &kSkin};
constexpr Type kTextures{Kind::array, {}, &kTexture};

constexpr Field kRootFields[] = {{"extensionsUsed", &kStrings},  {"extensionsRequired", &kStrings},
                                 {"accessors", &kAccessors},     {"animations", &kAnimations},
                                 {"asset", &kAsset, true},       {"buffers", &kBuffers},
                                 {"bufferViews", &kBufferViews}, {"cameras", &kCameras},
                                 {"images", &kImages},           {"materials", &kMaterials},
                                 {"meshes", &kMeshes},           {"nodes", &kNodes},
                                 {"samplers", &kSamplers},       {"scene", &kIndex},
                                 {"scenes", &kScenes},           {"skins", &kSkins},
                                 {"textures", &kTextures}};
constexpr Type kRoot{Kind::object, kRootFields};

// Walks a document along the tables above. The recursion follows the tables, which are at most
// six levels deep, never the document: arrays are looped over, and the contents of extension
// objects and extras are not descended into.
class SchemaCheck {
  public:
    explicit SchemaCheck(const std::string& where) : where_(where) {}

    void check(const json& value, const Type& type) {
        switch (type.kind) {
            case Kind::object:
                if (!value.is_object()) fail(value, "an object");
                // What is there is checked before what is missing: a wrongly typed field says
                // more about what went wrong than an absent one.
                for (const Field& field : type.fields)
                    if (const auto it = value.find(field.name); it != value.end())
                        descend(field.name, *it, *field.type);
                for (const Field& field : type.fields)
                    if (field.required && !value.contains(field.name))
                        throw Error(Place{where_, place()},
                                    "the required '" + std::string(field.name) + "' is missing");
                if (const auto it = value.find("extensions"); it != value.end())
                    descend("extensions", *it, kExtensions);
                return;
            case Kind::map:
                if (!value.is_object()) fail(value, "an object");
                for (const auto& [key, element] : value.items())
                    descend(key, element, *type.element);
                return;
            case Kind::array:
                if (!value.is_array()) fail(value, "an array");
                for (std::size_t i = 0; i < value.size(); ++i) {
                    const std::size_t mark = path_.size();
                    path_ += index_step(i);
                    check(value[i], *type.element);
                    path_.resize(mark);
                }
                return;
            case Kind::string:
                if (!value.is_string()) fail(value, "a string");
                return;
            case Kind::number:
                if (!value.is_number()) fail(value, "a number");
                return;
            case Kind::boolean:
                if (!value.is_boolean()) fail(value, "true or false");
                return;
            case Kind::integer:
                if (!is_int(value)) fail(value, "an integer");
                return;
            case Kind::index:
                if (!is_index(value)) fail(value, "an index (an integer from 0 to 2147483647)");
                return;
            case Kind::size:
                if (!is_size(value)) fail(value, "a non-negative integer");
                return;
        }
    }

  private:
    void descend(std::string_view key, const json& value, const Type& type) {
        const std::size_t mark = path_.size();
        path_ += key_step(std::string(key), path_.empty());
        check(value, type);
        path_.resize(mark);
    }

    std::string place() const { return path_.empty() ? "the JSON root" : path_; }

    [[noreturn]] void fail(const json& value, const char* expected) const {
        throw Error(Place{where_, place()}, scene::expected(expected, value));
    }

    const std::string& where_;
    std::string path_;
};

// Extensions a file may require. Those that change geometry make the file unreadable without
// them; the rest change materials or metadata, which Baryon approximates anyway.
void check_required_extensions(const json& doc, const std::string& where,
                               std::vector<std::string>& found) {
    const auto required = doc.find("extensionsRequired");
    if (required == doc.end()) return;
    for (const json& e : *required) {
        const std::string& name = e.get_ref<const std::string&>();
        if (name == "KHR_draco_mesh_compression")
            throw Error(Place{where},
                        "Draco-compressed meshes (KHR_draco_mesh_compression) are not supported");
        if (name == "EXT_meshopt_compression" || name == "KHR_meshopt_compression")
            throw Error(Place{where},
                        "meshopt-compressed buffers (" + name + ") are not supported");
        if (name == "KHR_mesh_quantization")
            throw Error(Place{where}, "quantized meshes (KHR_mesh_quantization) are not supported");
        // Read for the base colour texture (gltf.cpp); elsewhere it changes textures Baryon
        // does not draw.
        if (name == "KHR_texture_transform") continue;
        found.push_back("required extension " + name + " is not supported; it is ignored");
    }
}

}  // namespace

std::string url_decode(const std::string& uri) {
    const auto hex = [](char c) -> int {
        if (c >= '0' && c <= '9') return c - '0';
        if (c >= 'a' && c <= 'f') return c - 'a' + 10;
        if (c >= 'A' && c <= 'F') return c - 'A' + 10;
        return 0;
    };
    std::string out;
    for (std::size_t i = 0; i < uri.size(); ++i) {
        if (uri[i] == '+') {
            out += ' ';
        } else if (uri[i] == '%' && uri.size() > i + 2) {
            out += static_cast<char>(hex(uri[i + 1]) * 16 + hex(uri[i + 2]));
            i += 2;
        } else {
            out += uri[i];
        }
    }
    return out;
}

namespace {

// An external buffer must be a file beside the glTF file. tinygltf would also look in the
// current folder, and say only "File not found".
void check_external_buffers(const json& doc, const fs::path& folder, const std::string& where) {
    const auto buffers = doc.find("buffers");
    if (buffers == doc.end()) return;
    for (std::size_t i = 0; i < buffers->size(); ++i) {
        const json& buffer = (*buffers)[i];
        const auto uri = buffer.find("uri");
        if (uri == buffer.end()) continue;
        const std::string& text = uri->get_ref<const std::string&>();
        if (text.starts_with("data:")) continue;
        const std::string name = url_decode(text);
        const Place place(where, "buffers" + index_step(i));
        const std::string quoted = "'" + text + "'";
        if (name.empty() || name.find('\0') != std::string::npos)
            throw Error(place, quoted + " is not a usable file name");
        std::error_code ec;
        // Joined as tinygltf joins them (folder + "/" + name), even when name starts with '/'.
        const fs::path file =
            folder.empty() ? fs::path(name) : fs::path(folder.string() + "/" + name);
        if (!fs::is_regular_file(file, ec))
            throw Error(place,
                        quoted + ": cannot open " + file.string() +
                            (fs::exists(file, ec) ? " (not a regular file)" : " (no such file)"));
    }
}

// Every buffer view must lie inside its buffer. tinygltf takes the address of an image's bytes in
// its view without checking; a loaded buffer always holds exactly byteLength bytes, so the
// declared lengths decide.
void check_buffer_views(const json& doc, const std::string& where) {
    const auto views = doc.find("bufferViews");
    if (views == doc.end()) return;
    const auto buffers = doc.find("buffers");
    const std::size_t buffer_count = buffers == doc.end() ? 0 : buffers->size();
    for (std::size_t i = 0; i < views->size(); ++i) {
        const json& view = (*views)[i];
        const Place at(where, "bufferViews" + index_step(i));
        const auto buffer = view.at("buffer").get<std::size_t>();
        if (buffer >= buffer_count)
            throw Error(at, "buffer " + std::to_string(buffer) + " does not exist (" +
                                std::to_string(buffer_count) + " buffers)");
        const auto size = (*buffers)[buffer].at("byteLength").get<std::uint64_t>();
        const auto length = view.at("byteLength").get<std::uint64_t>();
        const auto offset = view.value("byteOffset", std::uint64_t{0});
        if (length > size || offset > size - length)
            throw Error(at, std::to_string(length) + " bytes from byte " + std::to_string(offset) +
                                " do not fit in buffers[" + std::to_string(buffer) + "] (" +
                                std::to_string(size) + " bytes)");
    }
}

// KHR_texture_transform on each material's baseColorTexture: "offset" and "scale" two numbers,
// "rotation" a number (radians), "texCoord" an index, each a 32-bit float where it is one.
std::vector<std::optional<TextureTransformFacts>> base_color_transforms(const json& doc,
                                                                        const std::string& where) {
    std::vector<std::optional<TextureTransformFacts>> out;
    const auto materials = doc.find("materials");
    if (materials == doc.end()) return out;
    out.resize(materials->size());
    for (std::size_t i = 0; i < materials->size(); ++i) {
        const json& m = (*materials)[i];
        const std::string path = "materials" + index_step(i) +
                                 ".pbrMetallicRoughness.baseColorTexture.extensions."
                                 "KHR_texture_transform";
        const json* t = &m;
        for (const char* key :
             {"pbrMetallicRoughness", "baseColorTexture", "extensions", "KHR_texture_transform"}) {
            const auto it = t->find(key);
            if (it == t->end()) {
                t = nullptr;
                break;
            }
            t = &*it;
        }
        if (!t) continue;
        TextureTransformFacts facts;
        const auto fail_at = [&](const std::string& key) {
            return [&, key](const std::string& problem) {
                throw Error(Place{where, path + "." + key}, problem);
            };
        };
        const auto pair = [&](const char* key, glm::vec2& v) {
            const auto it = t->find(key);
            if (it == t->end()) return;
            if (!it->is_array() || it->size() != 2)
                fail_at(key)(expected("an array of 2 numbers", *it));
            v = glm::vec2(read_float((*it)[0], fail_at(key + std::string("[0]"))),
                          read_float((*it)[1], fail_at(key + std::string("[1]"))));
        };
        pair("offset", facts.transform.offset);
        pair("scale", facts.transform.scale);
        if (const auto it = t->find("rotation"); it != t->end())
            facts.transform.rotation = read_float(*it, fail_at("rotation"));
        if (const auto it = t->find("texCoord"); it != t->end()) {
            if (!is_index(*it))
                fail_at("texCoord")(expected("an index (an integer from 0 to 2147483647)", *it));
            facts.tex_coord = it->get<int>();
        }
        out[i] = facts;
    }
    return out;
}

std::vector<CameraFacts> camera_facts(const json& doc) {
    std::vector<CameraFacts> facts;
    const auto cameras = doc.find("cameras");
    if (cameras == doc.end()) return facts;
    for (const json& camera : *cameras) {
        CameraFacts f;
        if (const auto p = camera.find("perspective"); p != camera.end()) {
            f.has_zfar = p->contains("zfar");
            f.has_aspect = p->contains("aspectRatio");
        }
        facts.push_back(f);
    }
    return facts;
}

// Which animation channels tinygltf keeps (those with a target node); the others are skipped
// with one warning, as the specification asks ("When node isn't defined, channel SHOULD be
// ignored"): they target something an extension names, such as KHR_animation_pointer's pointer.
void animation_channels(const json& doc, CheckedGltf& checked) {
    const auto animations = doc.find("animations");
    if (animations == doc.end()) return;
    std::string first;
    for (std::size_t a = 0; a < animations->size(); ++a) {
        const json& channels = (*animations)[a].at("channels");
        std::vector<std::size_t>& kept = checked.animation_channels.emplace_back();
        for (std::size_t c = 0; c < channels.size(); ++c) {
            if (channels[c].at("target").contains("node")) {
                kept.push_back(c);
                continue;
            }
            if (checked.channels_without_node++ == 0)
                first = "animations" + index_step(a) + ".channels" + index_step(c);
        }
    }
    if (checked.channels_without_node > 0)
        checked.warnings.push_back(
            std::to_string(checked.channels_without_node) +
            " animation channel(s) without a target node skipped (first " + first +
            "; targets named by extensions, such as KHR_animation_pointer, are not supported)");
}

}  // namespace

CheckedGltf read_checked_gltf(const fs::path& path, const std::string& where) {
    CheckedGltf checked;
    checked.bytes = read_file(path, where);
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    // A binary file named .gltf is read as what it is; a .glb must be binary.
    checked.binary = ext == ".glb" || has_glb_magic(checked.bytes);
    const std::string_view text =
        checked.binary ? glb_json(checked.bytes, where) : std::string_view(checked.bytes);
    check_nesting(text, where);
    const json doc = parse_json(text, where);
    check_version(doc, where);
    SchemaCheck(where).check(doc, kRoot);
    check_required_extensions(doc, where, checked.warnings);
    check_external_buffers(doc, path.parent_path(), where);
    check_buffer_views(doc, where);
    checked.cameras = camera_facts(doc);
    checked.base_color_transforms = base_color_transforms(doc, where);
    animation_channels(doc, checked);
    return checked;
}

}  // namespace baryon::scene
