// glTF 2.0 through tinygltf 2.7. tinygltf parses; this file distrusts what it gets back.
//
// tinygltf 2.7 silently ignores an optional property of the wrong type (a string "scene" leaves
// no default scene, an object "primitives" leaves a mesh with none), drops a primitive that fails
// to parse, casts every index to int (so 4294967296 becomes 0), never checks that an accessor
// lies inside its buffer view, that a node, mesh or camera index is in range or that the
// hierarchy is acyclic, reads glTF 1.0 files as if they were 2.0 ones, recurses over `extras`
// and `extensions` (100 000 nested arrays crash it with a stack overflow), looks for external
// files in the current folder when they are not beside the glTF file, and says only "Invalid
// glTF binary." of a truncated .glb. So before tinygltf sees a file, it is read here: its size,
// the GLB header, the JSON's nesting depth, the glTF version, the type of every core property,
// the required extensions, the buffer views and the external buffer files are checked. After
// tinygltf, every index, count, offset, stride and number is checked again before it is used.
#include "scenegraph/io/gltf.h"

#include <tiny_gltf.h>

#include <algorithm>
#include <bit>
#include <cctype>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/gtc/constants.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <glm/trigonometric.hpp>
#include <initializer_list>
#include <limits>
#include <nlohmann/json.hpp>
#include <span>
#include <string_view>
#include <system_error>
#include <utility>

#include "core/error.h"
#include "scenegraph/io/input_file.h"

namespace baryon::scene {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

// Accessor data is read with memcpy into host floats and integers; glTF is little-endian.
static_assert(std::endian::native == std::endian::little, "the glTF reader assumes little-endian");

// ---------------------------------------------------------------------------------------------
// The file, before tinygltf.

std::vector<unsigned char> read_file(const fs::path& path, const std::string& where) {
    std::error_code ec;
    const std::uintmax_t size = fs::file_size(path, ec);
    if (ec) throw Error(where + ": cannot open (" + ec.message() + ")");
    if (size == 0) throw Error(where + ": the file is empty");
    // tinygltf keeps sizes in 32-bit unsigned ints.
    if (size >= std::numeric_limits<std::uint32_t>::max())
        throw Error(where + ": the file is larger than 4 GiB, which tinygltf cannot read");
    std::vector<unsigned char> bytes(static_cast<std::size_t>(size));
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(where + ": cannot open");
    in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    if (in.gcount() != static_cast<std::streamsize>(bytes.size()))
        throw Error(where + ": cannot read the whole file");
    return bytes;
}

std::uint32_t read_u32(const std::vector<unsigned char>& bytes, std::size_t offset) {
    std::uint32_t v;
    std::memcpy(&v, bytes.data() + offset, 4);
    return v;
}

bool has_glb_magic(const std::vector<unsigned char>& bytes) {
    return bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
}

// The JSON chunk of a .glb, after checking the header against the file's real size: tinygltf
// checks these too, but says only "Invalid glTF binary." for all of them.
std::string_view glb_json(const std::vector<unsigned char>& bytes, const std::string& where) {
    if (!has_glb_magic(bytes))
        throw Error(where + ": not a binary glTF file (it does not start with 'glTF')");
    if (bytes.size() < 12)
        throw Error(where + ": truncated: " + std::to_string(bytes.size()) +
                    " bytes, shorter than the 12-byte binary glTF header");
    const std::uint32_t version = read_u32(bytes, 4);
    if (version == 1)
        throw Error(where + ": glTF 1.0 is not supported, only glTF 2.0 (binary glTF version 1)");
    if (version != 2)
        throw Error(where + ": binary glTF version " + std::to_string(version) +
                    " is not supported, only 2");
    const std::uint32_t length = read_u32(bytes, 8);
    if (length > bytes.size())
        throw Error(where + ": truncated: the header says " + std::to_string(length) +
                    " bytes, the file has " + std::to_string(bytes.size()));
    if (length < 20)
        throw Error(where + ": truncated: " + std::to_string(length) +
                    " bytes leave no room for the JSON chunk");
    const std::uint32_t json_length = read_u32(bytes, 12);
    if (read_u32(bytes, 16) != 0x4E4F534Au)  // "JSON"
        throw Error(where + ": the first chunk of a binary glTF must be its JSON");
    if (json_length > length - 20)
        throw Error(where + ": truncated: the JSON chunk of " + std::to_string(json_length) +
                    " bytes runs past the end of the " + std::to_string(length) + "-byte file");
    return {reinterpret_cast<const char*>(bytes.data()) + 20, json_length};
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
                throw Error(where + ": the JSON is nested more than " +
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
        throw Error(where + ": not valid JSON: " + std::string(message));
    }
}

// glTF 1.0 files say so in asset.version (some as the number 1), or keep their scenes, meshes
// and nodes in objects keyed by id instead of arrays.
void check_version(const json& doc, const std::string& where) {
    if (!doc.is_object()) throw Error(where + ": the JSON root is not an object");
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
        throw Error(where + ": glTF 1.0 is not supported, only glTF 2.0 (asset.version is " +
                    (version->is_string() ? "\"" + v + "\"" : v) + ")");
    for (const char* key : {"scenes", "nodes", "meshes", "accessors"}) {
        const auto it = doc.find(key);
        if (it != doc.end() && it->is_object())
            throw Error(where + ": glTF 1.0 is not supported, only glTF 2.0 ('" + key +
                        "' is an object, as in glTF 1.0)");
    }
    if (asset == doc.end() || !asset->is_object())
        throw Error(where + ": asset: missing, or not an object (every glTF 2.0 file has one)");
    if (!version || !version->is_string())
        throw Error(where + ": asset.version: missing, or not a string");
    if (!v.starts_with("2."))
        throw Error(where + ": glTF version \"" + v + "\" is not supported, only 2.0");
    const auto min_version = asset->find("minVersion");
    if (min_version != asset->end() && min_version->is_string() &&
        min_version->get_ref<const std::string&>() != "2.0")
        throw Error(where + ": the file needs glTF " + min_version->get<std::string>() +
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

std::string describe(const json& value) {
    switch (value.type()) {
        case json::value_t::object:
            return "an object";
        case json::value_t::array:
            return "an array";
        case json::value_t::string: {
            const std::string& s = value.get_ref<const std::string&>();
            return "the string \"" + (s.size() > 40 ? s.substr(0, 40) + "..." : s) + "\"";
        }
        case json::value_t::boolean:
            return value.get<bool>() ? "true" : "false";
        case json::value_t::null:
            return "null";
        default:
            return value.dump();  // a number, as written
    }
}

bool fits_index(const json& v) {
    if (!v.is_number_integer()) return false;
    if (v.is_number_unsigned()) return v.get<std::uint64_t>() <= INT_MAX;
    const auto i = v.get<std::int64_t>();
    return i >= 0 && i <= INT_MAX;
}

bool fits_int(const json& v) {
    if (!v.is_number_integer()) return false;
    if (v.is_number_unsigned()) return v.get<std::uint64_t>() <= INT_MAX;
    const auto i = v.get<std::int64_t>();
    return i >= INT_MIN && i <= INT_MAX;
}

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
                        throw Error(where_ + ": " + place() + ": the required '" +
                                    std::string(field.name) + "' is missing");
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
                    path_ += "[" + std::to_string(i) + "]";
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
                if (!fits_int(value)) fail(value, "an integer");
                return;
            case Kind::index:
                if (!fits_index(value)) fail(value, "an index (an integer from 0 to 2147483647)");
                return;
            case Kind::size:
                if (!value.is_number_integer() ||
                    (!value.is_number_unsigned() && value.get<std::int64_t>() < 0))
                    fail(value, "a non-negative integer");
                return;
        }
    }

  private:
    void descend(std::string_view key, const json& value, const Type& type) {
        const std::size_t mark = path_.size();
        if (!path_.empty()) path_ += '.';
        path_ += key;
        check(value, type);
        path_.resize(mark);
    }

    std::string place() const { return path_.empty() ? "the JSON root" : path_; }

    [[noreturn]] void fail(const json& value, const char* expected) const {
        throw Error(where_ + ": " + place() + ": expected " + expected + ", got " +
                    describe(value));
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
            throw Error(where +
                        ": Draco-compressed meshes (KHR_draco_mesh_compression) are not "
                        "supported");
        if (name == "EXT_meshopt_compression" || name == "KHR_meshopt_compression")
            throw Error(where + ": meshopt-compressed buffers (" + name + ") are not supported");
        if (name == "KHR_mesh_quantization")
            throw Error(where + ": quantized meshes (KHR_mesh_quantization) are not supported");
        found.push_back("required extension " + name + " is not supported; it is ignored");
    }
}

// tinygltf's reading of a URI: '+' is a space, %XY a byte.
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
        const std::string place = where + ": buffers[" + std::to_string(i) + "]: '" + text + "'";
        if (name.empty() || name.find('\0') != std::string::npos)
            throw Error(place + " is not a usable file name");
        std::error_code ec;
        // Joined as tinygltf joins them (folder + "/" + name), even when name starts with '/'.
        const fs::path file =
            folder.empty() ? fs::path(name) : fs::path(folder.string() + "/" + name);
        if (!fs::is_regular_file(file, ec))
            throw Error(place + ": cannot open " + file.string() +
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
        const std::string at = where + ": bufferViews[" + std::to_string(i) + "]";
        const auto buffer = view.at("buffer").get<std::size_t>();
        if (buffer >= buffer_count)
            throw Error(at + ": buffer " + std::to_string(buffer) + " does not exist (" +
                        std::to_string(buffer_count) + " buffers)");
        const auto size = (*buffers)[buffer].at("byteLength").get<std::uint64_t>();
        const auto length = view.at("byteLength").get<std::uint64_t>();
        const auto offset = view.value("byteOffset", std::uint64_t{0});
        if (length > size || offset > size - length)
            throw Error(at + ": " + std::to_string(length) + " bytes from byte " +
                        std::to_string(offset) + " do not fit in buffers[" +
                        std::to_string(buffer) + "] (" + std::to_string(size) + " bytes)");
    }
}

// Textures are not used yet: the images are neither decoded nor kept.
bool skip_image(tinygltf::Image*, const int, std::string*, std::string*, int, int,
                const unsigned char*, int, void*) {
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

std::string joined(const std::vector<std::string>& lines) {
    std::string out;
    for (const std::string& line : lines) out += (out.empty() ? "" : "; ") + line;
    return out;
}

tinygltf::Model run_tinygltf(const fs::path& path, bool binary, const std::string& where,
                             std::vector<std::string>& found) {
    tinygltf::TinyGLTF loader;
    loader.SetImageLoader(&skip_image, nullptr);
    tinygltf::Model model;
    std::string err;
    std::string warn;
    bool ok = false;
    try {
        ok = binary ? loader.LoadBinaryFromFile(&model, &err, &warn, path.string())
                    : loader.LoadASCIIFromFile(&model, &err, &warn, path.string());
    } catch (const std::exception& e) {
        throw Error(where + ": tinygltf failed: " + e.what());
    }
    // tinygltf may also report an error and carry on (a primitive it could not parse is dropped);
    // the checks above should leave it nothing to complain about, so any complaint is fatal.
    const std::vector<std::string> errors = message_lines(err);
    if (!ok || !errors.empty())
        throw Error(where + ": " + (errors.empty() ? "tinygltf failed" : joined(errors)));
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
        const std::string context = where_ + ": " + place + ": " + what;
        if (index < 0 || static_cast<std::size_t>(index) >= model_.accessors.size())
            throw Error(context + ": accessor " + std::to_string(index) + " does not exist (" +
                        std::to_string(model_.accessors.size()) + " accessors)");
        const tinygltf::Accessor& a = model_.accessors[static_cast<std::size_t>(index)];
        const std::string at =
            context + ": accessors[" + std::to_string(index) + "]" + quoted(a.name);
        if (a.sparse.isSparse) throw Error(at + ": sparse accessors are not supported");
        if (std::find(types.begin(), types.end(), a.type) == types.end() ||
            std::find(component_types.begin(), component_types.end(), a.componentType) ==
                component_types.end())
            throw Error(at + ": " + what + " must be " + list_or(types, type_name) + " of " +
                        list_or(component_types, component_name) + ", not " + type_name(a.type) +
                        " of " + component_name(a.componentType));
        if (a.bufferView < 0)
            throw Error(at + ": has no bufferView (accessors without data are not supported)");
        if (static_cast<std::size_t>(a.bufferView) >= model_.bufferViews.size())
            throw Error(at + ": bufferView " + std::to_string(a.bufferView) + " does not exist (" +
                        std::to_string(model_.bufferViews.size()) + " buffer views)");
        const tinygltf::BufferView& v = model_.bufferViews[static_cast<std::size_t>(a.bufferView)];
        const std::string view_at = "bufferViews[" + std::to_string(a.bufferView) + "]";
        if (v.buffer < 0 || static_cast<std::size_t>(v.buffer) >= model_.buffers.size())
            throw Error(at + ": " + view_at + ": buffer " + std::to_string(v.buffer) +
                        " does not exist (" + std::to_string(model_.buffers.size()) + " buffers)");
        const std::vector<unsigned char>& data =
            model_.buffers[static_cast<std::size_t>(v.buffer)].data;
        // Every comparison below is arranged so that nothing can overflow: sizes are subtracted
        // only from larger ones, and count * stride is never formed.
        if (v.byteLength > data.size() || v.byteOffset > data.size() - v.byteLength)
            throw Error(at + ": " + view_at + " (" + std::to_string(v.byteLength) +
                        " bytes from byte " + std::to_string(v.byteOffset) +
                        ") does not fit in buffers[" + std::to_string(v.buffer) + "] (" +
                        std::to_string(data.size()) + " bytes)");
        const int components = type_components(a.type);
        const std::size_t element =
            component_size(a.componentType) * static_cast<std::size_t>(components);
        const std::size_t stride = v.byteStride == 0 ? element : v.byteStride;
        if (stride < element)
            throw Error(at + ": " + view_at + ": byteStride " + std::to_string(stride) +
                        " is smaller than one element (" + std::to_string(element) + " bytes)");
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
            throw Error(at + ": " + std::to_string(a.count) + " elements of " +
                        std::to_string(element) + " bytes, " + std::to_string(stride) +
                        " bytes apart from byte " + std::to_string(a.byteOffset) +
                        ", do not fit in " + view_at + " (" + std::to_string(v.byteLength) +
                        " bytes)");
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

// Component `c` of element `i` as a float; integers are mapped to [0, 1] when normalised.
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

std::vector<glm::vec3> read_vec3s(const AccessorView& view, const std::string& at) {
    std::vector<glm::vec3> out(view.count);
    for (std::size_t i = 0; i < view.count; ++i) {
        out[i] = glm::vec3(component(view, i, 0), component(view, i, 1), component(view, i, 2));
        if (!finite(out[i])) throw Error(at + ": element " + std::to_string(i) + " is not finite");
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

// One glTF primitive as one Mesh, or nothing for points and lines.
std::optional<Mesh> convert_primitive(const Reader& reader, const tinygltf::Primitive& primitive,
                                      const std::string& mesh_name, const std::string& place,
                                      PrimitiveNotes& notes) {
    const std::string& where = reader.where();
    if (primitive.extensions.count("KHR_draco_mesh_compression"))
        throw Error(where + ": " + place +
                    ": Draco-compressed meshes (KHR_draco_mesh_compression) are not supported");
    switch (primitive.mode) {
        case TINYGLTF_MODE_POINTS:
        case TINYGLTF_MODE_LINE:
        case TINYGLTF_MODE_LINE_LOOP:
        case TINYGLTF_MODE_LINE_STRIP:
            ++notes.skipped;
            return std::nullopt;
        case TINYGLTF_MODE_TRIANGLES:
        case TINYGLTF_MODE_TRIANGLE_STRIP:
        case TINYGLTF_MODE_TRIANGLE_FAN:
            break;
        default:
            throw Error(where + ": " + place + ": mode " + std::to_string(primitive.mode) +
                        " is not a glTF primitive mode (0 to 6)");
    }
    const auto attribute = [&](const char* name) -> std::optional<int> {
        const auto it = primitive.attributes.find(name);
        if (it == primitive.attributes.end()) return std::nullopt;
        return it->second;
    };
    const auto accessor_place = [&](const char* what, int index) {
        return where + ": " + place + ": " + what + ": accessors[" + std::to_string(index) + "]";
    };

    Mesh mesh;
    mesh.name = mesh_name;
    const std::optional<int> position = attribute("POSITION");
    if (!position) throw Error(where + ": " + place + ": has no POSITION attribute");
    const AccessorView positions = reader.view(*position, place, "POSITION", {TINYGLTF_TYPE_VEC3},
                                               {TINYGLTF_COMPONENT_TYPE_FLOAT});
    if (positions.count > std::numeric_limits<std::uint32_t>::max())
        throw Error(accessor_place("POSITION", *position) + ": more than 4 billion vertices");
    mesh.positions = read_vec3s(positions, accessor_place("POSITION", *position));
    const std::size_t n = mesh.positions.size();

    std::vector<std::uint32_t> order;
    if (primitive.indices >= 0) {
        const AccessorView indices = reader.view(
            primitive.indices, place, "indices", {TINYGLTF_TYPE_SCALAR},
            {TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
             TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT});
        order.resize(indices.count);
        for (std::size_t i = 0; i < indices.count; ++i) {
            order[i] = index_at(indices, i);
            if (order[i] >= n)
                throw Error(accessor_place("indices", primitive.indices) + ": index " +
                            std::to_string(order[i]) + " (element " + std::to_string(i) +
                            ") is out of range: POSITION has " + counted(n, "vertex", "vertices"));
        }
    } else {
        order.resize(n);
        for (std::size_t i = 0; i < n; ++i) order[i] = static_cast<std::uint32_t>(i);
    }
    mesh.triangles = assemble(primitive.mode, order, place, notes);

    const auto same_count = [&](const AccessorView& view, const char* what, int index) {
        if (view.count != n)
            throw Error(accessor_place(what, index) + ": " + std::to_string(view.count) +
                        " elements, but POSITION has " + std::to_string(n));
    };
    const std::optional<int> normal = attribute("NORMAL");
    if (normal) {
        const AccessorView normals = reader.view(*normal, place, "NORMAL", {TINYGLTF_TYPE_VEC3},
                                                 {TINYGLTF_COMPONENT_TYPE_FLOAT});
        same_count(normals, "NORMAL", *normal);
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
            notes.replaced_normals += unusable.size();
        }
    }
    if (const std::optional<int> color = attribute("COLOR_0")) {
        const AccessorView colors =
            reader.view(*color, place, "COLOR_0", {TINYGLTF_TYPE_VEC3, TINYGLTF_TYPE_VEC4},
                        {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
                         TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT});
        same_count(colors, "COLOR_0", *color);
        if (colors.component_type != TINYGLTF_COMPONENT_TYPE_FLOAT && !colors.normalized)
            throw Error(accessor_place("COLOR_0", *color) + ": " +
                        component_name(colors.component_type) +
                        " colours must be normalized (0 to 1)");
        // Alpha, the fourth component of a VEC4, is ignored: Baryon draws opaque surfaces.
        mesh.colors = read_vec3s(colors, accessor_place("COLOR_0", *color));
        for (glm::vec3& c : mesh.colors) c = clamp_unit(c);
    }
    // The specification: "When normals are not specified, client implementations MUST calculate
    // flat normals."
    if (!normal) mesh = faceted(mesh);
    return mesh;
}

float to_float(double value, const std::string& what) {
    if (!std::isfinite(value) || std::fabs(value) > std::numeric_limits<float>::max())
        throw Error(what + ": " + std::to_string(value) + " is not a finite float");
    return static_cast<float>(value);
}

raster::Material convert_material(const tinygltf::Material& m, std::size_t i,
                                  const std::string& where) {
    const std::string at = where + ": materials[" + std::to_string(i) + "]" + quoted(m.name);
    raster::Material material;
    material.name = m.name.empty() ? "material_" + std::to_string(i) : m.name;
    const tinygltf::PbrMetallicRoughness& pbr = m.pbrMetallicRoughness;
    if (pbr.baseColorFactor.size() != 4)
        throw Error(at + ": baseColorFactor needs 4 numbers, not " +
                    std::to_string(pbr.baseColorFactor.size()));
    glm::vec3 base;
    for (int c = 0; c < 3; ++c)
        base[c] = to_float(pbr.baseColorFactor[c], at + ": baseColorFactor");
    material.base_color = clamp_unit(base);
    // KHR_materials_unlit: base colour x vertex colour, no lighting, which is what unlit means.
    material.unlit = m.extensions.count("KHR_materials_unlit") != 0;
    const float roughness =
        std::clamp(to_float(pbr.roughnessFactor, at + ": roughnessFactor"), 0.0f, 1.0f);
    to_float(pbr.metallicFactor, at + ": metallicFactor");  // checked, not used
    // Blinn-Phong from roughness: a smooth surface gets a strong, tight highlight, a rough one
    // none. Strength 0.5 * (1 - roughness) (0.25, the default material's, at roughness 0.5); the
    // exponent from the usual mapping alpha = roughness^2, n = 2 / alpha^2 - 2 (30 at roughness
    // 0.5, close to the default 32), kept within [1, 1024]. Metallic is not modelled: the white
    // highlight of a dielectric is drawn either way.
    material.specular = 0.5f * (1.0f - roughness);
    const float alpha = roughness * roughness;
    material.shininess =
        alpha > 0.0f ? std::clamp(2.0f / (alpha * alpha) - 2.0f, 1.0f, 1024.0f) : 1024.0f;
    return material;
}

// Which optional camera numbers the file gave: tinygltf writes 0 for an absent zfar or
// aspectRatio, which cannot be told from a 0 in the file.
struct CameraFacts {
    bool has_zfar = false;
    bool has_aspect = false;
};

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

CameraNode convert_camera(const tinygltf::Camera& c, std::size_t i, const CameraFacts& facts,
                          const std::string& where) {
    const std::string at = where + ": cameras[" + std::to_string(i) + "]" + quoted(c.name);
    CameraNode camera;
    camera.name = c.name;
    if (c.type == "perspective") {
        const tinygltf::PerspectiveCamera& p = c.perspective;
        camera.projection = raster::Projection::perspective;
        const float yfov = to_float(p.yfov, at + ": yfov");
        if (!(yfov > 0.0f && yfov < glm::pi<float>()))
            throw Error(at + ": yfov " + std::to_string(p.yfov) +
                        " is not between 0 and pi radians");
        camera.yfov_degrees = glm::degrees(yfov);
        camera.znear = to_float(p.znear, at + ": znear");
        if (!(camera.znear > 0.0f))
            throw Error(at + ": znear " + std::to_string(p.znear) + " must be greater than 0");
        if (facts.has_zfar) {
            camera.zfar = to_float(p.zfar, at + ": zfar");
            if (!(*camera.zfar > camera.znear))
                throw Error(at + ": zfar " + std::to_string(p.zfar) +
                            " must be greater than znear " + std::to_string(p.znear));
        }
        if (facts.has_aspect) {
            camera.aspect = to_float(p.aspectRatio, at + ": aspectRatio");
            if (!(*camera.aspect > 0.0f))
                throw Error(at + ": aspectRatio " + std::to_string(p.aspectRatio) +
                            " must be greater than 0");
        }
    } else if (c.type == "orthographic") {
        const tinygltf::OrthographicCamera& o = c.orthographic;
        camera.projection = raster::Projection::orthographic;
        camera.xmag = to_float(o.xmag, at + ": xmag");
        camera.ymag = to_float(o.ymag, at + ": ymag");
        if (camera.xmag == 0.0f || camera.ymag == 0.0f)
            throw Error(at + ": xmag and ymag must not be 0");
        // The specification allows an orthographic near plane at 0, and requires a far plane.
        camera.znear = to_float(o.znear, at + ": znear");
        if (!(camera.znear >= 0.0f))
            throw Error(at + ": znear " + std::to_string(o.znear) + " must not be negative");
        camera.zfar = to_float(o.zfar, at + ": zfar");
        if (!(*camera.zfar > camera.znear))
            throw Error(at + ": zfar " + std::to_string(o.zfar) + " must be greater than znear " +
                        std::to_string(o.znear));
    } else {
        throw Error(at + ": type \"" + c.type + "\" is neither perspective nor orthographic");
    }
    return camera;
}

LocalTransform convert_transform(const tinygltf::Node& node, const std::string& at) {
    const auto numbers = [&](const std::vector<double>& values, std::size_t expected,
                             const char* what) {
        if (values.size() != expected)
            throw Error(at + ": " + what + " needs " + std::to_string(expected) + " numbers, not " +
                        std::to_string(values.size()));
        std::vector<float> out(expected);
        for (std::size_t k = 0; k < expected; ++k)
            out[k] = to_float(values[k], at + ": " + what + "[" + std::to_string(k) + "]");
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
            throw Error(at + ": rotation is not a unit quaternion (its length is " +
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

// Iterative depth-first search over every node, so a chain of any depth is fine; a child that
// is on the current path closes a cycle. A child reached a second time from another parent (a
// shared subtree) is not a cycle.
void check_acyclic(const Scene& scene, const std::string& where) {
    enum : std::uint8_t { unseen, on_path, finished };
    std::vector<std::uint8_t> state(scene.nodes.size(), unseen);
    struct Frame {
        NodeId node;
        std::size_t next_child;
    };
    std::vector<Frame> stack;
    for (NodeId start = 0; start < scene.nodes.size(); ++start) {
        if (state[start] != unseen) continue;
        state[start] = on_path;
        stack.push_back({start, 0});
        while (!stack.empty()) {
            Frame& top = stack.back();
            const std::vector<NodeId>& children = scene.nodes[top.node].children;
            if (top.next_child == children.size()) {
                state[top.node] = finished;
                stack.pop_back();
                continue;
            }
            const NodeId child = children[top.next_child++];
            if (state[child] == on_path) {
                std::vector<NodeId> cycle;
                bool inside = false;
                for (const Frame& f : stack) {
                    inside = inside || f.node == child;
                    if (inside) cycle.push_back(f.node);
                }
                cycle.push_back(child);
                throw Error(where + ": node cycle: " + cycle_string(scene, cycle) +
                            " (a node is its own ancestor)");
            }
            if (state[child] == unseen) {
                state[child] = on_path;
                stack.push_back({child, 0});
            }
        }
    }
}

}  // namespace

Scene load_gltf(const std::filesystem::path& path, std::optional<int> scene_index,
                std::vector<std::string>* warnings) {
    const std::string where = path.string();
    check_openable(path, where);
    const std::vector<unsigned char> bytes = read_file(path, where);
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    // A binary file named .gltf is read as what it is; a .glb must be binary.
    const bool binary = ext == ".glb" || has_glb_magic(bytes);
    const std::string_view text =
        binary ? glb_json(bytes, where)
               : std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size());

    std::vector<std::string> found;  // warnings, without the file name yet
    check_nesting(text, where);
    std::vector<CameraFacts> facts;
    {
        const json doc = parse_json(text, where);
        check_version(doc, where);
        SchemaCheck(where).check(doc, kRoot);
        check_required_extensions(doc, where, found);
        check_external_buffers(doc, path.parent_path(), where);
        check_buffer_views(doc, where);
        facts = camera_facts(doc);
    }
    const tinygltf::Model model = run_tinygltf(path, binary, where, found);

    Scene scene;

    // Materials; the default one is added once, at the end, if some primitive has none.
    for (std::size_t i = 0; i < model.materials.size(); ++i)
        scene.add_material(convert_material(model.materials[i], i, where));
    std::optional<std::uint32_t> default_material;

    // Meshes: one Mesh per triangle primitive, so a glTF mesh is a list of them.
    const Reader reader(model, where);
    PrimitiveNotes notes;
    std::vector<std::vector<MeshId>> meshes_of(model.meshes.size());
    for (std::size_t m = 0; m < model.meshes.size(); ++m) {
        const tinygltf::Mesh& gm = model.meshes[m];
        const std::string base = gm.name.empty() ? "mesh_" + std::to_string(m) : gm.name;
        for (std::size_t k = 0; k < gm.primitives.size(); ++k) {
            const tinygltf::Primitive& primitive = gm.primitives[k];
            const std::string place = "meshes[" + std::to_string(m) + "]" + quoted(gm.name) +
                                      " primitives[" + std::to_string(k) + "]";
            std::optional<Mesh> mesh =
                convert_primitive(reader, primitive, base + "/" + std::to_string(k), place, notes);
            if (!mesh) continue;
            if (primitive.material >= 0) {
                if (static_cast<std::size_t>(primitive.material) >= model.materials.size())
                    throw Error(where + ": " + place + ": material " +
                                std::to_string(primitive.material) + " does not exist (" +
                                counted(model.materials.size(), "material", "materials") + ")");
                mesh->material = static_cast<std::uint32_t>(primitive.material);
            } else {
                if (!default_material) default_material = scene.add_material({});
                mesh->material = *default_material;
            }
            meshes_of[m].push_back(scene.add_mesh(std::move(*mesh)));
        }
    }

    std::vector<CameraNode> cameras;
    for (std::size_t i = 0; i < model.cameras.size(); ++i)
        cameras.push_back(convert_camera(model.cameras[i], i,
                                         i < facts.size() ? facts[i] : CameraFacts{}, where));

    // Nodes, with the glTF indices as ids.
    const std::size_t node_count = model.nodes.size();
    if (node_count > std::numeric_limits<NodeId>::max()) throw Error(where + ": too many nodes");
    scene.nodes.resize(node_count);
    for (std::size_t i = 0; i < node_count; ++i) {
        const tinygltf::Node& gn = model.nodes[i];
        const std::string at = where + ": nodes[" + std::to_string(i) + "]" + quoted(gn.name);
        Node& node = scene.nodes[i];
        node.name = gn.name.empty() ? "node_" + std::to_string(i) : gn.name;
        node.local = convert_transform(gn, at);
        node.children.reserve(gn.children.size());
        for (const int child : gn.children) {
            if (child < 0 || static_cast<std::size_t>(child) >= node_count)
                throw Error(at + ": child " + std::to_string(child) + " does not exist (" +
                            counted(node_count, "node", "nodes") + ")");
            node.children.push_back(static_cast<NodeId>(child));
        }
        if (gn.mesh >= 0) {
            if (static_cast<std::size_t>(gn.mesh) >= model.meshes.size())
                throw Error(at + ": mesh " + std::to_string(gn.mesh) + " does not exist (" +
                            counted(model.meshes.size(), "mesh", "meshes") + ")");
            node.meshes = meshes_of[static_cast<std::size_t>(gn.mesh)];
        }
        if (gn.camera >= 0) {
            if (static_cast<std::size_t>(gn.camera) >= cameras.size())
                throw Error(at + ": camera " + std::to_string(gn.camera) + " does not exist (" +
                            counted(cameras.size(), "camera", "cameras") + ")");
            CameraNode camera = cameras[static_cast<std::size_t>(gn.camera)];
            if (camera.name.empty()) camera.name = node.name;
            camera.node = static_cast<NodeId>(i);
            scene.cameras.push_back(std::move(camera));
        }
    }
    check_acyclic(scene, where);

    // The scene: the one asked for, else the file's own, else the first.
    if (model.scenes.empty()) throw Error(where + ": the file has no scene (no 'scenes')");
    const auto scene_count = static_cast<long long>(model.scenes.size());
    long long chosen = 0;
    if (scene_index) {
        chosen = *scene_index;
        if (chosen < 0 || chosen >= scene_count)
            throw Error(where + ": scene " + std::to_string(chosen) + " does not exist (" +
                        counted(model.scenes.size(), "scene", "scenes") + ")");
    } else if (model.defaultScene >= 0) {
        chosen = model.defaultScene;
        if (chosen >= scene_count)
            throw Error(where + ": scene: the default scene " + std::to_string(chosen) +
                        " does not exist (" + counted(model.scenes.size(), "scene", "scenes") +
                        ")");
    }
    const tinygltf::Scene& gs = model.scenes[static_cast<std::size_t>(chosen)];
    for (std::size_t k = 0; k < gs.nodes.size(); ++k) {
        const int root = gs.nodes[k];
        if (root < 0 || static_cast<std::size_t>(root) >= node_count)
            throw Error(where + ": scenes[" + std::to_string(chosen) + "].nodes[" +
                        std::to_string(k) + "]: node " + std::to_string(root) +
                        " does not exist (" + counted(node_count, "node", "nodes") + ")");
        scene.roots.push_back(static_cast<NodeId>(root));
    }

    if (notes.skipped > 0)
        found.push_back("skipped " + counted(notes.skipped, "primitive", "primitives") +
                        " drawn as points or lines: only triangles are drawn");
    if (notes.replaced_normals > 0)
        found.push_back(
            counted(notes.replaced_normals, "zero-length normal", "zero-length normals") +
            " replaced by computed ones");
    for (std::string& message : notes.messages) found.push_back(std::move(message));
    if (!model.textures.empty())
        found.push_back("texture(s) ignored: " + std::to_string(model.textures.size()));
    if (!model.skins.empty())
        found.push_back("skin(s) ignored: " + std::to_string(model.skins.size()) +
                        " (meshes are drawn in their bind pose)");
    if (!model.animations.empty())
        found.push_back("animation(s) ignored: " + std::to_string(model.animations.size()));

    // A safety net: the checks above should leave nothing for check_mesh to find.
    for (const Mesh& mesh : scene.meshes) check_mesh(mesh, where);
    if (warnings)
        for (const std::string& message : found) warnings->push_back(where + ": " + message);
    return scene;
}

}  // namespace baryon::scene
