#include "scenegraph/io/json_scene.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <functional>
#include <glm/gtc/quaternion.hpp>
#include <glm/trigonometric.hpp>
#include <initializer_list>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <numeric>
#include <optional>
#include <span>
#include <unordered_map>
#include <unordered_set>

#include "core/error.h"
#include "raster/color_space.h"
#include "scenegraph/io/checked_json.h"
#include "scenegraph/io/input_file.h"
#include "scenegraph/io/load.h"
#include "scenegraph/pose.h"
#include "scenegraph/primitives.h"
#include "scenegraph/walk.h"

namespace baryon::scene {

namespace {

namespace fs = std::filesystem;

constexpr std::uint64_t kFormatVersion = 1;
// How many JSON scene files may include one another ("file" meshes), outermost included.
constexpr std::size_t kMaxIncludeDepth = 32;
constexpr std::uint32_t kTopLevel = std::numeric_limits<std::uint32_t>::max();

// A JSON file being loaded, as the chain of includes sees it.
struct OpenFile {
    fs::path identity;  // canonical where possible, to recognise a file named two ways
    std::string label;  // as given, for messages
};

// What one load has read from included JSON scene files so far, shared by every level of
// includes. Each inclusion is a copy, so files that include the same file by several ways
// (a includes b and c, both include d, and so on down) would grow exponentially with the depth;
// the total is bounded instead.
constexpr std::uint64_t kMaxIncludedElements = std::uint64_t{1} << 28;
constexpr std::uint64_t kMaxIncludedFiles = 4096;
struct Includes {
    // Decodes every texture of the load once, for this file and every file it pulls in.
    raster::TextureCache* textures = nullptr;
    std::vector<OpenFile> chain;
    std::uint64_t files = 0;     // JSON scene files read for includes
    std::uint64_t elements = 0;  // nodes, vertices and triangles of every included scene
};

// ---- JSON paths --------------------------------------------------------------------------

// Keys that carry notes for people: skipped everywhere, never an error.
bool is_note(const std::string& key) {
    return key.starts_with("_") || key.starts_with("comment");
}

// A node of the "nodes" list or an inline child, as it was found in the file.
struct Child {
    std::uint32_t json_index;  // position in the "children" array
    const std::string* name;   // a reference by name, or
    std::uint32_t record = 0;  // an inline node
};
// A named mesh: a primitive until a node uses it, or a loaded file until a node uses it.
struct MeshEntry {
    std::string name;
    std::optional<Mesh> mesh;   // a primitive or inline data, with its material
    std::optional<Scene> file;  // a loaded file, until it is appended
    std::optional<MeshId> id;   // once stored
    std::optional<NodeId> group;
};
struct Record {
    const Json* json;
    std::uint32_t parent;  // kTopLevel for the entries of "nodes"
    std::uint32_t index;   // in "nodes", or in the parent's "children"
    std::vector<MeshEntry*> meshes;
    std::vector<Child> children;
    std::vector<std::uint32_t> inline_children;  // the records of the inline ones, in order
    std::optional<std::uint32_t> material;       // the node's "material": its subtree's override
};

// The JSON path of a node: built only when a message needs it, since an inline hierarchy may be
// 100 000 levels deep. Long paths keep their first and last steps.
std::string node_path(const std::vector<Record>& records, std::uint32_t r) {
    std::vector<std::uint32_t> chain;  // r, its parent, ..., a top-level node
    for (std::uint32_t i = r;; i = records[i].parent) {
        chain.push_back(i);
        if (records[i].parent == kTopLevel) break;
    }
    const auto step = [&](std::size_t k) {
        const Record& rec = records[chain[k]];
        std::string out = rec.parent == kTopLevel ? "nodes[" : ".children[";
        out += std::to_string(rec.index);
        out += ']';
        return out;
    };
    constexpr std::size_t kShown = 4;
    const std::size_t n = chain.size();
    std::string out;
    if (n <= 3 * kShown) {
        for (std::size_t k = n; k-- > 0;) out += step(k);
        return out;
    }
    for (std::size_t k = n; k-- > n - kShown;) out += step(k);
    out += ".<" + std::to_string(n - 2 * kShown) + " more levels>";
    for (std::size_t k = kShown; k-- > 0;) out += step(k);
    return out;
}

// Where a value sits in the file: a path, optionally below a node whose own path is only
// computed when an error is reported.
class Where {
  public:
    Where() = default;
    Where(const std::vector<Record>* records, std::uint32_t record)
        : records_(records), record_(record) {}

    Where key(const std::string& k) const {
        Where w = *this;
        const bool first = tail_.empty() && !records_;
        w.tail_ += key_step(k, first);
        return w;
    }
    Where at(std::size_t i) const {
        Where w = *this;
        w.tail_ += index_step(i);
        return w;
    }
    std::string str() const { return records_ ? node_path(*records_, record_) + tail_ : tail_; }
    static Where raw(std::string path) {
        Where w;
        w.tail_ = std::move(path);
        return w;
    }

  private:
    const std::vector<Record>* records_ = nullptr;
    std::uint32_t record_ = 0;
    std::string tail_;
};

// ---- values ------------------------------------------------------------------------------

std::string lower(std::string text) {
    std::transform(text.begin(), text.end(), text.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return text;
}

const Json* member(const Json& object, const char* key) {
    const auto it = object.find(key);
    return it == object.end() ? nullptr : &*it;
}

// ---- reading one file ----------------------------------------------------------------------

class Loader {
  public:
    Loader(const fs::path& path, Includes& includes, std::vector<std::string>* warnings)
        : path_(path),
          file_(path.string()),
          includes_(includes),
          chain_(includes.chain),
          warnings_(warnings) {}

    Scene load();

  private:
    [[noreturn]] void fail(const Where& where, const std::string& what) const {
        throw Error(Place(file_, where.str()), what);
    }
    [[noreturn]] void fail_file(const std::string& what) const { throw Error(Place(file_), what); }

    Json parse(const std::string& text) const;

    void expect_object(const Json& j, const Where& w, const char* what = "an object") const {
        if (!j.is_object()) fail(w, expected(what, j));
    }
    void check_keys(const Json& j, const Where& w, std::initializer_list<const char*> keys) const;
    // expect_object, then check_keys.
    void check_object(const Json& j, const Where& w, std::initializer_list<const char*> keys,
                      const char* what = "an object") const {
        expect_object(j, w, what);
        check_keys(j, w, keys);
    }
    const Json& array(const Json& j, const Where& w, const char* what = "an array") const {
        if (!j.is_array()) fail(w, expected(what, j));
        return j;
    }
    const std::string& string(const Json& j, const Where& w) const {
        if (!j.is_string()) fail(w, expected("a string", j));
        return j.get_ref<const std::string&>();
    }
    bool boolean(const Json& j, const Where& w) const {
        if (!j.is_boolean()) fail(w, expected("true or false", j));
        return j.get<bool>();
    }
    float number(const Json& j, const Where& w) const;
    float positive(const Json& j, const Where& w) const;
    float non_negative(const Json& j, const Where& w) const;
    int integer(const Json& j, const Where& w, std::int64_t lo, std::int64_t hi) const;
    glm::vec3 vec3(const Json& j, const Where& w) const;
    glm::vec2 vec2(const Json& j, const Where& w) const;
    glm::vec3 color(const Json& j, const Where& w) const;

    void read_image(const Json& j, const Where& w);
    void read_camera(const Json& j, const Where& w);
    void read_lights(const Json& j, const Where& w);
    void read_materials(const Json& j, const Where& w);
    void read_texture(const Json& j, const Where& w, raster::Material& m) const;
    void read_meshes(const Json& j, const Where& w);
    void read_mesh(const std::string& name, const Json& j, const Where& w);
    Mesh read_primitive(const std::string& shape, const Json& j, const Where& w) const;
    Mesh read_inline_mesh(const Json& j, const Where& w) const;
    using Reader = glm::vec3 (Loader::*)(const Json&, const Where&) const;
    std::vector<glm::vec3> per_vertex(const Json& j, const Where& w, std::size_t vertices,
                                      const char* what, const char* list_form, Reader read) const;
    std::uint32_t material_named(const Json& j, const Where& w) const;
    Scene read_file_mesh(const Json& j, const Where& w);
    void read_nodes(const Json& j, const Where& w);
    void read_node(std::uint32_t r);
    LocalTransform read_transform(const Json& j, const Where& w) const;
    glm::quat axis_angle(const glm::vec3& axis, float degrees, const Where& axis_at) const;
    void read_animations(const Json& j, const Where& w);
    void read_channel(const Json& j, const Where& w, Animation& animation) const;
    AnimationSampler read_keys(const Json& j, const Where& w, AnimationPath path,
                               Interpolation interpolation) const;
    void reject_cycles() const;
    [[noreturn]] void fail_cycle(const WalkCycle<std::uint32_t>& cycle) const;
    void attach_meshes();

    std::uint32_t default_material();

    fs::path path_;
    std::string file_;
    Includes& includes_;
    std::vector<OpenFile>& chain_;
    std::vector<std::string>* warnings_;

    Scene scene_;
    std::map<std::string, std::uint32_t> materials_;
    std::optional<std::uint32_t> default_material_;
    std::map<std::string, MeshEntry> meshes_;
    std::vector<Record> records_;
    std::unordered_map<std::string, std::uint32_t> names_;
};

void Loader::check_keys(const Json& j, const Where& w,
                        std::initializer_list<const char*> keys) const {
    for (const auto& item : j.items()) {
        // A named reference, not a structured binding: clang 14 cannot capture those.
        const std::string& key = item.key();
        if (is_note(key)) continue;
        if (std::find_if(keys.begin(), keys.end(), [&](const char* k) { return key == k; }) !=
            keys.end())
            continue;
        std::string expected;
        for (const char* k : keys) expected += (expected.empty() ? "" : ", ") + std::string(k);
        fail(w, "unknown key " + quote(key) + " (expected " +
                    (keys.size() == 0 ? std::string("none") : expected) +
                    "; keys starting with \"_\" or \"comment\" are notes)");
    }
}

float Loader::number(const Json& j, const Where& w) const {
    return read_float(j, [&](const std::string& problem) { fail(w, problem); });
}

float Loader::positive(const Json& j, const Where& w) const {
    const float v = number(j, w);
    if (!(v > 0.0f)) fail(w, "must be > 0, got " + number_text(v));
    return v;
}

float Loader::non_negative(const Json& j, const Where& w) const {
    const float v = number(j, w);
    if (!(v >= 0.0f)) fail(w, "must be >= 0, got " + number_text(v));
    return v;
}

int Loader::integer(const Json& j, const Where& w, std::int64_t lo, std::int64_t hi) const {
    // Counts take any int and leave their minimum to the primitives: only the upper bound of
    // such a range is worth a word.
    return read_int(j, lo, hi, [&](const std::string& problem) { fail(w, problem); });
}

glm::vec3 Loader::vec3(const Json& j, const Where& w) const {
    if (!j.is_array() || j.size() != 3)
        fail(w, "expected an array of 3 numbers, got " +
                    (j.is_array() ? "an array of " + std::to_string(j.size()) : describe(j)));
    return {number(j[0], w.at(0)), number(j[1], w.at(1)), number(j[2], w.at(2))};
}

glm::vec2 Loader::vec2(const Json& j, const Where& w) const {
    if (!j.is_array() || j.size() != 2)
        fail(w, "expected an array of 2 numbers, got " +
                    (j.is_array() ? "an array of " + std::to_string(j.size()) : describe(j)));
    return {number(j[0], w.at(0)), number(j[1], w.at(1))};
}

// A colour: [r, g, b], linear components as glTF has them, or "#rrggbb" / "#rgb", sRGB bytes as
// a colour picker gives them, converted to linear.
glm::vec3 Loader::color(const Json& j, const Where& w) const {
    if (j.is_string()) {
        const std::optional<glm::vec3> c = raster::linear_from_hex(j.get_ref<const std::string&>());
        if (!c)
            fail(w, std::string("expected a colour ") + raster::kHexColorForms + ", got " +
                        describe(j));
        return *c;
    }
    if (!j.is_array())
        fail(w, std::string("expected a colour: [r, g, b] (linear) or ") + raster::kHexColorForms +
                    ", got " + describe(j));
    const glm::vec3 c = vec3(j, w);
    for (int i = 0; i < 3; ++i)
        if (c[i] < 0.0f) fail(w.at(i), "a colour component must be >= 0, got " + number_text(c[i]));
    return c;
}

// ---- the file as a whole ---------------------------------------------------------------------

// Line and column (1-based, the column in bytes) of the byte at `offset` (0-based).
std::pair<std::size_t, std::size_t> line_and_column(const std::string& text, std::size_t offset) {
    offset = std::min(offset, text.size());
    const auto begin = text.begin();
    const std::size_t line = 1 + std::count(begin, begin + std::ptrdiff_t(offset), '\n');
    const std::size_t newline = offset == 0 ? std::string::npos : text.rfind('\n', offset - 1);
    const std::size_t line_start = newline == std::string::npos ? 0 : newline + 1;
    return {line, offset - line_start + 1};
}

// nlohmann-json's "syntax error while parsing value - invalid literal; last read: 'tru'" as
// "invalid literal; last read: 'tru' (while parsing value)".
std::string syntax_detail(const std::string& what) {
    std::string detail = what;
    const std::size_t colon = detail.find(": ", detail.find("parse error"));
    if (colon != std::string::npos) detail = detail.substr(colon + 2);
    const std::string lead = "syntax error while parsing ";
    const std::size_t dash = detail.find(" - ");
    if (detail.starts_with(lead) && dash != std::string::npos)
        return detail.substr(dash + 3) + " (while parsing " +
               detail.substr(lead.size(), dash - lead.size()) + ")";
    return detail;
}

// A first pass over the text, through nlohmann-json's SAX interface, before the document is
// built: it finds syntax errors with their byte offset, and keys given twice in one object,
// which nlohmann-json's parser would silently resolve by keeping the last (a repeated "camera"
// or "material" is as much a typo as an unknown key). Only the open objects and arrays are
// kept, with the path to them for messages.
//
// Why not parse(text, parser_callback_t)? In nlohmann-json 3.11.2 the callback parser scans the
// enclosing array for a discarded value at the end of every object, which makes an array of
// 100 000 nodes take seconds; the plain parser used for the second pass has no such scan.
class KeyChecker {
  public:
    explicit KeyChecker(std::function<void(const Where&, const std::string&)> fail)
        : fail_(std::move(fail)) {}

    bool null() { return value(); }
    bool boolean(bool) { return value(); }
    bool number_integer(Json::number_integer_t) { return value(); }
    bool number_unsigned(Json::number_unsigned_t) { return value(); }
    bool number_float(Json::number_float_t, const Json::string_t&) { return value(); }
    bool string(Json::string_t&) { return value(); }
    bool binary(Json::binary_t&) { return value(); }
    bool start_object(std::size_t) { return open(false); }
    bool key(Json::string_t& key) {
        Open& top = open_[depth_ - 1];
        if (!is_note(key) && !top.add(key))
            fail_(path_to(key), "the key " + quote(key) + " appears twice in this object");
        top.key = key;
        return true;
    }
    bool end_object() { return close(); }
    bool start_array(std::size_t) { return open(true); }
    bool end_array() { return close(); }
    bool parse_error(std::size_t position, const std::string& token, const Json::exception& e) {
        // A number too large for a double is reported after it was read: point at its start.
        error_position =
            e.id == 406 && token.size() <= position ? position - token.size() + 1 : position;
        error_message = e.what();
        error_id = e.id;
        return false;
    }

    std::size_t error_position = 0;  // 1-based byte offset of the error (nlohmann-json's count)
    std::string error_message;
    int error_id = 0;

  private:
    // The frames are reused as the parser goes in and out (objects in an array of 100 000
    // nodes would otherwise each allocate their own); small objects search their keys linearly.
    struct Open {
        bool is_array = false;
        std::size_t next_index = 0;
        std::string key;
        std::vector<std::string> keys;
        std::unordered_set<std::string> many;

        bool add(const std::string& k) {
            constexpr std::size_t kLinear = 16;
            if (keys.size() < kLinear) {
                if (std::find(keys.begin(), keys.end(), k) != keys.end()) return false;
                keys.push_back(k);
                if (keys.size() == kLinear) many.insert(keys.begin(), keys.end());
                return true;
            }
            return many.insert(k).second;
        }
    };
    bool value() {
        if (depth_ > 0 && open_[depth_ - 1].is_array) ++open_[depth_ - 1].next_index;
        return true;
    }
    bool open(bool is_array) {
        value();
        if (depth_ == open_.size()) open_.emplace_back();
        Open& top = open_[depth_++];
        top.is_array = is_array;
        top.next_index = 0;
        top.keys.clear();
        top.many.clear();
        return true;
    }
    bool close() {
        --depth_;
        return true;
    }
    // The path of `key` in the innermost object. Built step by step into one string (copying a
    // growing Where per level would be quadratic at 100 000 levels), with long paths shortened
    // as node paths are.
    Where path_to(const std::string& key) const {
        constexpr std::size_t kShown = 4;
        const std::size_t steps = depth_;  // one per enclosing level, then the key
        const auto step = [&](std::size_t i) {
            const bool last = i + 1 == steps;
            const std::string& k = last ? key : open_[i].key;
            if (!last && open_[i].is_array) return index_step(open_[i].next_index - 1);
            return key_step(k, i == 0);
        };
        std::string path;
        for (std::size_t i = 0; i < steps; ++i) {
            if (steps > 3 * kShown && i == kShown) {
                path += ".<" + std::to_string(steps - 2 * kShown) + " more steps>";
                i = steps - kShown - 1;
                continue;
            }
            path += step(i);
        }
        return Where::raw(std::move(path));
    }

    std::vector<Open> open_;
    std::size_t depth_ = 0;
    std::function<void(const Where&, const std::string&)> fail_;
};

Json Loader::parse(const std::string& text) const {
    KeyChecker checker([this](const Where& w, const std::string& what) { fail(w, what); });
    if (!Json::sax_parse(text, &checker)) {
        const auto [line, column] =
            line_and_column(text, checker.error_position == 0 ? 0 : checker.error_position - 1);
        const std::string place =
            " at line " + std::to_string(line) + ", column " + std::to_string(column);
        if (checker.error_id == 101)
            fail_file("not valid JSON: syntax error" + place + ": " +
                      syntax_detail(checker.error_message));
        // out_of_range.406: a number beyond a double, such as 1e999.
        std::string what = checker.error_message;
        const std::size_t bracket = what.find("] ");
        if (bracket != std::string::npos) what = what.substr(bracket + 2);
        fail_file("not valid JSON" + place + ": " + what);
    }
    try {
        return Json::parse(text);
    } catch (const Json::exception& e) {
        // Not expected after the first pass; kept so that no nlohmann-json exception escapes.
        fail_file(std::string("not valid JSON: ") + e.what());
    }
}

Scene Loader::load() {
    const std::string text = InputFile(path_, file_).read("cannot read");
    if (text.find_first_not_of(" \t\r\n") == std::string::npos)
        fail_file("the file is empty (a Baryon scene is a JSON object with \"baryon\": 1)");

    const Json root = parse(text);
    const Where top;
    if (!root.is_object()) fail_file(expected("a JSON object at the top level", root));
    const Json* version = member(root, "baryon");
    if (!version)
        fail_file("not a Baryon scene: the key \"baryon\" (the format version, 1) is missing");
    if (!version->is_number_integer())
        fail(top.key("baryon"), expected("the format version 1", *version));
    if (!version->is_number_unsigned() || version->get<std::uint64_t>() != kFormatVersion)
        fail(top.key("baryon"), "unsupported format version " + version->dump() +
                                    " (this Baryon reads version " +
                                    std::to_string(kFormatVersion) + ")");
    check_keys(
        root, top,
        {"baryon", "image", "camera", "lights", "materials", "meshes", "nodes", "animations"});

    if (const Json* j = member(root, "image")) read_image(*j, top.key("image"));
    if (const Json* j = member(root, "camera")) read_camera(*j, top.key("camera"));
    if (const Json* j = member(root, "lights")) read_lights(*j, top.key("lights"));
    if (const Json* j = member(root, "materials")) read_materials(*j, top.key("materials"));
    if (const Json* j = member(root, "meshes")) read_meshes(*j, top.key("meshes"));
    if (const Json* j = member(root, "nodes")) read_nodes(*j, top.key("nodes"));
    if (const Json* j = member(root, "animations")) read_animations(*j, top.key("animations"));
    return std::move(scene_);
}

// ---- image, camera, lights, materials ---------------------------------------------------------

void Loader::read_image(const Json& j, const Where& w) {
    check_object(j, w, {"width", "height", "shading", "background"});
    RenderDefaults& d = scene_.defaults;
    if (const Json* v = member(j, "width"))
        d.width = integer(*v, w.key("width"), 1, raster::kMaxImageDimension);
    if (const Json* v = member(j, "height"))
        d.height = integer(*v, w.key("height"), 1, raster::kMaxImageDimension);
    if (const Json* v = member(j, "shading")) {
        const std::string& name = string(*v, w.key("shading"));
        d.shading = raster::parse_shading_mode(name);
        if (!d.shading) {
            std::string modes;
            for (raster::ShadingMode m : raster::kShadingModes)
                modes += (modes.empty() ? "" : ", ") + std::string(raster::to_string(m));
            fail(w.key("shading"),
                 "unknown shading mode " + quote(name) + " (expected one of " + modes + ")");
        }
    }
    if (const Json* v = member(j, "background")) d.background = color(*v, w.key("background"));
}

void Loader::read_camera(const Json& j, const Where& w) {
    check_object(j, w, {"eye", "target", "up", "fov", "near", "far", "projection", "height"});
    raster::Camera c;
    if (const Json* v = member(j, "eye")) c.eye = vec3(*v, w.key("eye"));
    if (const Json* v = member(j, "target")) c.target = vec3(*v, w.key("target"));
    if (const Json* v = member(j, "up")) c.up = vec3(*v, w.key("up"));
    if (const Json* v = member(j, "fov")) c.fov_y_degrees = number(*v, w.key("fov"));
    if (const Json* v = member(j, "near")) c.near = number(*v, w.key("near"));
    if (const Json* v = member(j, "far")) c.far = number(*v, w.key("far"));
    if (const Json* v = member(j, "height")) c.ortho_height = positive(*v, w.key("height"));
    if (const Json* v = member(j, "projection")) {
        const std::string& p = string(*v, w.key("projection"));
        if (p == "perspective") {
            c.projection = raster::Projection::perspective;
        } else if (p == "orthographic") {
            c.projection = raster::Projection::orthographic;
        } else {
            fail(w.key("projection"), "unknown projection " + quote(p) +
                                          " (expected \"perspective\" or \"orthographic\")");
        }
    }
    try {
        raster::check_camera(c);
    } catch (const Error& e) {
        std::string what = e.what();
        if (what.starts_with("camera: ")) what = what.substr(8);
        fail(w, what);
    }
    scene_.camera = c;
}

void Loader::read_lights(const Json& j, const Where& w) {
    check_object(j, w, {"ambient", "directional"});
    raster::Lighting lighting;
    if (const Json* v = member(j, "ambient")) {
        if (!v->is_number() && !v->is_array() && !v->is_string())
            fail(w.key("ambient"),
                 expected(std::string("a number, [r, g, b] (linear) or ") + raster::kHexColorForms,
                          *v));
        lighting.ambient = v->is_number() ? glm::vec3(non_negative(*v, w.key("ambient")))
                                          : color(*v, w.key("ambient"));
    }
    if (const Json* v = member(j, "directional")) {
        const Where list = w.key("directional");
        const Json& lights = array(*v, list);
        for (std::size_t i = 0; i < lights.size(); ++i) {
            const Where lw = list.at(i);
            check_object(lights[i], lw, {"direction", "color"});
            raster::DirectionalLight light;
            const Json* direction = member(lights[i], "direction");
            if (!direction)
                fail(lw, "a directional light needs a \"direction\" (towards the light)");
            light.direction = vec3(*direction, lw.key("direction"));
            if (light.direction == glm::vec3(0.0f))
                fail(lw.key("direction"), "the direction must not be [0, 0, 0]");
            if (const Json* c = member(lights[i], "color"))
                light.color = color(*c, lw.key("color"));
            lighting.lights.push_back(light);
        }
    }
    scene_.lighting = lighting;
}

void Loader::read_materials(const Json& j, const Where& w) {
    expect_object(j, w, "an object of named materials");
    for (const auto& [name, value] : j.items()) {
        if (is_note(name)) continue;
        const Where mw = w.key(name);
        check_object(
            value, mw,
            {"color", "specular", "shininess", "unlit", "texture", "sampler", "uv_transform"});
        raster::Material m;
        m.name = name;
        if (const Json* v = member(value, "color")) m.base_color = color(*v, mw.key("color"));
        if (const Json* v = member(value, "specular"))
            m.specular = non_negative(*v, mw.key("specular"));
        if (const Json* v = member(value, "shininess"))
            m.shininess = non_negative(*v, mw.key("shininess"));
        if (const Json* v = member(value, "unlit")) m.unlit = boolean(*v, mw.key("unlit"));
        read_texture(value, mw, m);
        materials_[name] = scene_.add_material(std::move(m));
    }
}

// A material's "texture" ("file.png" relative to this file, or "builtin:checker:N"), with its
// "sampler" ({"wrap_s", "wrap_t", "mag", "min"}: glTF's names in lower case) and "uv_transform"
// ({"offset": [u, v], "rotation": degrees, "scale": [u, v]}: KHR_texture_transform's).
void Loader::read_texture(const Json& j, const Where& w, raster::Material& m) const {
    const Json* texture = member(j, "texture");
    for (const char* key : {"sampler", "uv_transform"})
        if (!texture && member(j, key))
            fail(w.key(key), std::string("\"") + key + "\" needs a \"texture\" beside it");
    if (!texture) return;
    const Where tw = w.key("texture");
    const std::string& spec = string(*texture, tw);
    if (spec.empty()) fail(tw, "the texture's file name is empty");
    raster::TextureBinding& binding = m.base_color_texture;
    const std::string origin = "material " + quote(m.name) + " of " + file_;
    try {
        if (spec.starts_with("builtin:")) {
            binding.texture = includes_.textures->builtin(spec, origin);
        } else {
            const fs::path given(spec);
            binding.texture = includes_.textures->load_file(
                given.is_absolute() ? given : path_.parent_path() / given, origin);
        }
    } catch (const Error& e) {
        fail(tw, e.what());
    }
    if (const Json* v = member(j, "sampler")) {
        const Where sw = w.key("sampler");
        check_object(*v, sw, {"wrap_s", "wrap_t", "mag", "min"});
        const auto choose = [&](const char* key, const auto& names, auto& out) {
            const Json* value = member(*v, key);
            if (!value) return;
            const std::string& text = string(*value, sw.key(key));
            std::string known;
            for (const auto& [name, choice] : names) {
                if (text == name) {
                    out = choice;
                    return;
                }
                known += (known.empty() ? "" : ", ") + quote(name);
            }
            fail(sw.key(key),
                 "unknown " + std::string(key) + " " + quote(text) + " (expected " + known + ")");
        };
        using raster::MagFilter, raster::MinFilter, raster::Wrap;
        const std::pair<const char*, Wrap> wraps[] = {{"repeat", Wrap::repeat},
                                                      {"clamp_to_edge", Wrap::clamp_to_edge},
                                                      {"mirrored_repeat", Wrap::mirrored_repeat}};
        const std::pair<const char*, MagFilter> mags[] = {{"nearest", MagFilter::nearest},
                                                          {"linear", MagFilter::linear}};
        const std::pair<const char*, MinFilter> mins[] = {
            {"nearest", MinFilter::nearest},
            {"linear", MinFilter::linear},
            {"nearest_mipmap_nearest", MinFilter::nearest_mipmap_nearest},
            {"linear_mipmap_nearest", MinFilter::linear_mipmap_nearest},
            {"nearest_mipmap_linear", MinFilter::nearest_mipmap_linear},
            {"linear_mipmap_linear", MinFilter::linear_mipmap_linear}};
        choose("wrap_s", wraps, binding.sampler.wrap_s);
        choose("wrap_t", wraps, binding.sampler.wrap_t);
        choose("mag", mags, binding.sampler.mag);
        choose("min", mins, binding.sampler.min);
    }
    if (const Json* v = member(j, "uv_transform")) {
        const Where uw = w.key("uv_transform");
        check_object(*v, uw, {"offset", "rotation", "scale"});
        if (const Json* o = member(*v, "offset"))
            binding.transform.offset = vec2(*o, uw.key("offset"));
        if (const Json* r = member(*v, "rotation"))
            binding.transform.rotation = glm::radians(number(*r, uw.key("rotation")));
        if (const Json* sc = member(*v, "scale"))
            binding.transform.scale = vec2(*sc, uw.key("scale"));
    }
}

std::uint32_t Loader::material_named(const Json& j, const Where& w) const {
    const std::string& m = string(j, w);
    const auto it = materials_.find(m);
    if (it == materials_.end()) fail(w, "no material named " + quote(m));
    return it->second;
}

std::uint32_t Loader::default_material() {
    if (!default_material_) default_material_ = scene_.add_material(raster::Material{});
    return *default_material_;
}

// ---- meshes ---------------------------------------------------------------------------------

// "vertices" stands for a mesh given inline, with its "triangles" (and "normals", "colors").
constexpr const char* kShapes[] = {"cube",  "sphere", "cylinder", "cone",
                                   "plane", "torus",  "file",     "vertices"};

void Loader::read_meshes(const Json& j, const Where& w) {
    expect_object(j, w, "an object of named meshes");
    for (const auto& [name, value] : j.items())
        if (!is_note(name)) read_mesh(name, value, w.key(name));
}

void Loader::read_mesh(const std::string& name, const Json& j, const Where& w) {
    check_object(j, w,
                 {"name", "cube", "sphere", "cylinder", "cone", "plane", "torus", "file",
                  "vertices", "triangles", "normals", "colors", "uvs", "material", "faceted"},
                 "a mesh (an object)");
    // A mesh is named by its key; a "name" inside may repeat it (as a self-contained mesh
    // entry copied from elsewhere would), never contradict it.
    if (const Json* given = member(j, "name"))
        if (const std::string& text = string(*given, w.key("name")); text != name)
            fail(w.key("name"),
                 "the mesh's \"name\" " + quote(text) + " differs from its key " + quote(name));
    const char* shape = nullptr;
    for (const char* s : kShapes) {
        if (!member(j, s)) continue;
        if (shape)
            fail(w, std::string("a mesh has one shape, this one has both \"") + shape +
                        "\" and \"" + s + "\"");
        shape = s;
    }
    if (!shape)
        fail(w,
             "a mesh needs one of \"cube\", \"sphere\", \"cylinder\", \"cone\", \"plane\", "
             "\"torus\", \"file\" or \"vertices\" (with \"triangles\")");
    const bool inline_data = std::string(shape) == "vertices";
    for (const char* key : {"triangles", "normals", "colors", "uvs"})
        if (!inline_data && member(j, key))
            fail(w.key(key),
                 std::string("\"") + key +
                     "\" belongs to a mesh given inline, with \"vertices\", not to a \"" + shape +
                     "\" mesh");

    std::optional<std::uint32_t> material;
    if (const Json* v = member(j, "material")) material = material_named(*v, w.key("material"));
    const bool facets = member(j, "faceted") && boolean(*member(j, "faceted"), w.key("faceted"));

    MeshEntry entry;
    entry.name = name;
    if (std::string(shape) == "file") {
        Scene loaded = read_file_mesh(*member(j, "file"), w.key("file"));
        if (material) {
            // The file's own materials give way to the one named here.
            loaded.materials = {scene_.materials[*material]};
            for (Mesh& m : loaded.meshes) m.material = 0;
            for (Node& n : loaded.nodes) n.material.reset();
        }
        if (facets)
            for (Mesh& m : loaded.meshes) m = faceted(m);
        entry.file = std::move(loaded);
    } else {
        Mesh mesh = inline_data ? read_inline_mesh(j, w)
                                : read_primitive(shape, *member(j, shape), w.key(shape));
        if (facets) mesh = faceted(mesh);
        mesh.name = name;
        mesh.material = material ? *material : default_material();
        entry.mesh = std::move(mesh);
    }
    meshes_.emplace(name, std::move(entry));
}

Mesh Loader::read_primitive(const std::string& shape, const Json& j, const Where& w) const {
    // Every parameter is optional, with the defaults of the make_* functions. Types, ranges of
    // sizes and finiteness are checked here; counts only against int, since the primitives
    // know their own minimum and triangle budget and say so (their message gets our path).
    const auto size = [&](const char* key, float fallback) {
        const Json* v = member(j, key);
        return v ? positive(*v, w.key(key)) : fallback;
    };
    const auto count = [&](const char* key, int fallback) {
        const Json* v = member(j, key);
        return v ? integer(*v, w.key(key), std::numeric_limits<int>::min(),
                           std::numeric_limits<int>::max())
                 : fallback;
    };
    const auto make = [&](auto&& build) -> Mesh {
        try {
            return build();
        } catch (const Error& e) {
            fail(w, e.what());
        }
    };
    if (shape == "cube") {
        check_object(j, w, {"size"});
        const float s = size("size", 1.0f);
        return make([&] { return make_cube(s); });
    }
    if (shape == "sphere") {
        check_object(j, w, {"radius", "segments", "rings"});
        const float r = size("radius", 1.0f);
        const int segments = count("segments", 32), rings = count("rings", 16);
        return make([&] { return make_uv_sphere(r, segments, rings); });
    }
    if (shape == "cylinder" || shape == "cone") {
        check_object(j, w, {"radius", "height", "segments"});
        const float r = size("radius", 1.0f), h = size("height", 2.0f);
        const int segments = count("segments", 32);
        if (shape == "cone") return make([&] { return make_cone(r, h, segments); });
        return make([&] { return make_cylinder(r, h, segments); });
    }
    if (shape == "plane") {
        check_object(j, w, {"size", "subdivisions"});
        const float s = size("size", 1.0f);
        const int subdivisions = count("subdivisions", 1);
        return make([&] { return make_plane(s, subdivisions); });
    }
    check_object(j, w, {"major_radius", "minor_radius", "segments", "rings"});
    const float major = size("major_radius", 1.0f), minor = size("minor_radius", 0.25f);
    const int segments = count("segments", 48), rings = count("rings", 24);
    return make([&] { return make_torus(major, minor, segments, rings); });
}

// One value per vertex ("normals", "colors"): as many as there are vertices, each checked.
std::vector<glm::vec3> Loader::per_vertex(const Json& j, const Where& w, std::size_t vertices,
                                          const char* what, const char* list_form,
                                          Reader read) const {
    const Json& list = array(j, w, list_form);
    if (list.size() != vertices)
        fail(w, "expected " + std::to_string(vertices) + " " + what + " (one per vertex), got " +
                    std::to_string(list.size()));
    std::vector<glm::vec3> out;
    out.reserve(list.size());
    for (std::size_t i = 0; i < list.size(); ++i) out.push_back((this->*read)(list[i], w.at(i)));
    return out;
}

// A mesh written out in the file: every number and index is checked where it stands, so a
// message names the very element. Its arrays are no larger than the parsed document that
// holds them; the flattened scene is checked against the memory limit as every scene is.
Mesh Loader::read_inline_mesh(const Json& j, const Where& w) const {
    const Json* triangles = member(j, "triangles");
    if (!triangles)
        fail(w, "a mesh given by \"vertices\" needs \"triangles\" (triples of vertex indices)");
    const Where vw = w.key("vertices"), tw = w.key("triangles");
    const Json& vertices = array(*member(j, "vertices"), vw, "an array of [x, y, z] positions");
    // Indices are 32-bit; int is what integer() reads them as.
    if (vertices.size() > std::size_t(std::numeric_limits<int>::max()))
        fail(vw, "more than " + std::to_string(std::numeric_limits<int>::max()) + " vertices");
    Mesh mesh;
    mesh.positions.reserve(vertices.size());
    for (std::size_t i = 0; i < vertices.size(); ++i)
        mesh.positions.push_back(vec3(vertices[i], vw.at(i)));

    const Json& list = array(*triangles, tw, "an array of [i, j, k] vertex index triples");
    mesh.triangles.reserve(list.size());
    const std::size_t n = mesh.positions.size();
    for (std::size_t t = 0; t < list.size(); ++t) {
        const Json& tri = list[t];
        const Where at = tw.at(t);
        if (!tri.is_array() || tri.size() != 3)
            fail(at, "expected an array of 3 vertex indices, got " +
                         (tri.is_array() ? "an array of " + std::to_string(tri.size())
                                         : describe(tri)));
        glm::uvec3 corners;
        for (int k = 0; k < 3; ++k) {
            if (n == 0) fail(at.at(k), "a vertex index, but the mesh has no vertices");
            corners[k] =
                static_cast<std::uint32_t>(integer(tri[k], at.at(k), 0, std::int64_t(n) - 1));
        }
        mesh.triangles.push_back(corners);
    }
    if (const Json* v = member(j, "normals")) {
        mesh.normals = per_vertex(*v, w.key("normals"), n, "normals",
                                  "an array of [x, y, z] triples, one per vertex", &Loader::vec3);
        for (std::size_t i = 0; i < n; ++i) {
            // In double, as an axis is: a tiny normal normalises instead of underflowing.
            const glm::dvec3 d(mesh.normals[i]);
            const double length = std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z);
            if (!(length > 0.0)) fail(w.key("normals").at(i), "a normal must not be [0, 0, 0]");
            mesh.normals[i] = glm::vec3(d / length);
        }
    }
    if (const Json* v = member(j, "colors"))
        mesh.colors = per_vertex(*v, w.key("colors"), n, "colours",
                                 "an array of colours ([r, g, b] or \"#rrggbb\"), one per vertex",
                                 &Loader::color);
    if (const Json* v = member(j, "uvs")) {
        const Where uw = w.key("uvs");
        const Json& list = array(*v, uw, "an array of [u, v] texture coordinates, one per vertex");
        if (list.size() != n)
            fail(uw, "expected " + std::to_string(n) +
                         " texture coordinates (one per vertex), got " +
                         std::to_string(list.size()));
        mesh.uvs.reserve(n);
        for (std::size_t i = 0; i < n; ++i) mesh.uvs.push_back(vec2(list[i], uw.at(i)));
    }
    return mesh;
}

Scene Loader::read_file_mesh(const Json& j, const Where& w) {
    const std::string& name = string(j, w);
    if (name.empty()) fail(w, "the file name is empty");
    const fs::path given(name);
    const fs::path resolved = given.is_absolute() ? given : path_.parent_path() / given;
    if (lower(resolved.extension().string()) != ".json") {
        try {
            return load_scene(resolved, {}, warnings_, includes_.textures);
        } catch (const Error& e) {
            fail(w, e.what());
        }
    }
    // A JSON scene is loaded here rather than through load_scene, to pass down the chain of
    // files being loaded: a file that includes itself, directly or through others, is an
    // error instead of endless recursion.
    std::error_code ec;
    fs::path identity = fs::weakly_canonical(resolved, ec);
    if (ec) identity = resolved.lexically_normal();
    for (const OpenFile& open : chain_) {
        if (open.identity != identity) continue;
        std::string cycle;
        for (const OpenFile& f : chain_) cycle += f.label + " -> ";
        fail(w, "JSON scene files include each other in a cycle: " + cycle + resolved.string());
    }
    if (chain_.size() >= kMaxIncludeDepth)
        fail(w,
             "JSON scene files are nested more than " + std::to_string(kMaxIncludeDepth) + " deep");
    struct Opened {
        std::vector<OpenFile>& chain;
        ~Opened() { chain.pop_back(); }
    };
    if (++includes_.files > kMaxIncludedFiles)
        fail(w, "more than " + std::to_string(kMaxIncludedFiles) +
                    " inclusions of JSON scene files in one load (each inclusion is read anew: "
                    "files that include one another by many ways multiply)");
    chain_.push_back({identity, resolved.string()});
    const Opened opened{chain_};
    Scene included;
    try {
        included = Loader(resolved, includes_, warnings_).load();
    } catch (const Error& e) {
        fail(w, e.what());
    }
    includes_.elements += included.nodes.size();
    for (const Mesh& mesh : included.meshes)
        includes_.elements += mesh.positions.size() + mesh.triangles.size();
    if (includes_.elements > kMaxIncludedElements)
        fail(w, "the JSON scene files included by this load hold more than " +
                    std::to_string(kMaxIncludedElements) +
                    " nodes, vertices and triangles in all (each inclusion is a copy: files "
                    "that include one another by many ways multiply)");
    return included;
}

// ---- nodes ----------------------------------------------------------------------------------

LocalTransform Loader::read_transform(const Json& j, const Where& w) const {
    const Json* matrix = member(j, "matrix");
    const Json* translate = member(j, "translate");
    const Json* rotate = member(j, "rotate");
    const Json* euler = member(j, "euler");
    const Json* scale = member(j, "scale");
    if (matrix && (translate || rotate || euler || scale))
        fail(w,
             "\"matrix\" cannot be combined with \"translate\", \"rotate\", \"euler\" or "
             "\"scale\"");
    if (rotate && euler) fail(w, "\"rotate\" and \"euler\" are exclusive: give one rotation");

    if (matrix) {
        const Where mw = w.key("matrix");
        if (!matrix->is_array() || matrix->size() != 16)
            fail(mw, "expected an array of 16 numbers (column-major), got " +
                         (matrix->is_array() ? "an array of " + std::to_string(matrix->size())
                                             : describe(*matrix)));
        glm::mat4 m;
        for (int column = 0; column < 4; ++column)
            for (int row = 0; row < 4; ++row)
                m[column][row] = number((*matrix)[4 * column + row], mw.at(4 * column + row));
        if (m[0][3] != 0.0f || m[1][3] != 0.0f || m[2][3] != 0.0f || m[3][3] != 1.0f)
            fail(mw,
                 "the bottom row (elements 3, 7, 11 and 15) must be 0, 0, 0, 1: a node's "
                 "transform is affine");
        return LocalTransform::from_matrix(m);
    }

    LocalTransform local;
    if (translate) local.translation = vec3(*translate, w.key("translate"));
    if (rotate) {
        const Where rw = w.key("rotate");
        check_object(*rotate, rw, {"axis", "degrees"});
        const Json* axis = member(*rotate, "axis");
        const Json* degrees = member(*rotate, "degrees");
        if (!axis || !degrees) fail(rw, "a rotation needs both \"axis\" and \"degrees\"");
        const glm::vec3 a = vec3(*axis, rw.key("axis"));
        const float angle = number(*degrees, rw.key("degrees"));
        local.rotation = axis_angle(a, angle, rw.key("axis"));
        // Kept as written, so that `info` echoes "270 deg about 0, 1, 0" and not its equivalent.
        local.authored_axis_angle = glm::vec4(a, angle);
    }
    if (euler) {
        const glm::vec3 e = glm::radians(vec3(*euler, w.key("euler")));
        // X first, then Y, then Z: R = Rz * Ry * Rx.
        local.rotation = glm::angleAxis(e.z, glm::vec3(0, 0, 1)) *
                         glm::angleAxis(e.y, glm::vec3(0, 1, 0)) *
                         glm::angleAxis(e.x, glm::vec3(1, 0, 0));
    }
    if (scale) {
        if (!scale->is_number() && !scale->is_array())
            fail(w.key("scale"), expected("a number or an array of 3 numbers", *scale));
        local.scale = scale->is_number() ? glm::vec3(number(*scale, w.key("scale")))
                                         : vec3(*scale, w.key("scale"));
    }
    return local;
}

// A rotation by `degrees` about `axis` (three numbers, not all 0).
glm::quat Loader::axis_angle(const glm::vec3& a, float degrees, const Where& axis_at) const {
    // In double, so that a tiny axis normalises instead of underflowing; a unit axis stays
    // exactly what it was.
    const double length = std::sqrt(double(a.x) * a.x + double(a.y) * a.y + double(a.z) * a.z);
    if (!(length > 0.0)) fail(axis_at, "the axis must not be [0, 0, 0]");
    const glm::vec3 unit(float(a.x / length), float(a.y / length), float(a.z / length));
    return glm::angleAxis(glm::radians(degrees), unit);
}

void Loader::read_nodes(const Json& j, const Where& w) {
    const Json& list = array(j, w, "an array of nodes");
    if (list.size() >= kTopLevel) fail(w, "too many nodes");
    for (std::size_t i = 0; i < list.size(); ++i)
        records_.push_back(
            Record{&list[i], kTopLevel, static_cast<std::uint32_t>(i), {}, {}, {}, {}});

    // Every node, inline ones included, in document order, with the one scene walk: a file may
    // nest inline children 100 000 levels deep. The inline children of a node are known once it
    // is read, which is when the walk asks for them.
    struct Reading {
        Loader& loader;
        const std::vector<std::uint32_t>& children(std::uint32_t r) const {
            return loader.records_[r].inline_children;
        }
        void enter(std::span<const std::uint32_t> path) const { loader.read_node(path.back()); }
        // Inline children form a tree, never a loop.
        void cycle(const WalkCycle<std::uint32_t>&) const {}
    };
    std::vector<std::uint32_t> top_level(list.size());
    std::iota(top_level.begin(), top_level.end(), std::uint32_t{0});
    walk(Shared::once, top_level, Reading{*this});

    // Names resolve once every node is known: a reference may point forwards or into another
    // node's inline children.
    scene_.nodes.resize(records_.size());
    std::vector<std::uint8_t> is_child(records_.size(), 0);
    for (std::uint32_t r = 0; r < records_.size(); ++r) {
        for (const Child& c : records_[r].children) {
            std::uint32_t target = c.record;
            if (c.name) {
                const auto it = names_.find(*c.name);
                if (it == names_.end())
                    fail(Where(&records_, r).key("children").at(c.json_index),
                         "no node named " + quote(*c.name));
                target = it->second;
            }
            scene_.nodes[r].children.push_back(target);
            is_child[target] = 1;
        }
    }
    for (std::uint32_t r = 0; r < records_.size(); ++r) {
        const Json& node = *records_[r].json;
        if (const Json* name = member(node, "name"))
            scene_.nodes[r].name = name->get<std::string>();
        scene_.nodes[r].local = read_transform(node, Where(&records_, r));
        scene_.nodes[r].material = records_[r].material;
    }
    reject_cycles();
    attach_meshes();
    for (std::uint32_t r = 0; r < list.size(); ++r)
        if (!is_child[r]) scene_.roots.push_back(r);
}

void Loader::read_node(std::uint32_t r) {
    const Where w(&records_, r);
    const Json& j = *records_[r].json;
    check_object(j, w,
                 {"name", "translate", "rotate", "euler", "scale", "matrix", "mesh", "meshes",
                  "children", "material"},
                 "a node (an object)");
    if (const Json* v = member(j, "material"))
        records_[r].material = material_named(*v, w.key("material"));
    if (const Json* v = member(j, "name")) {
        const std::string& name = string(*v, w.key("name"));
        if (name.empty()) fail(w.key("name"), "a node name must not be empty");
        const auto [it, inserted] = names_.emplace(name, r);
        if (!inserted)
            fail(w.key("name"), "a second node named " + quote(name) + " (the first is " +
                                    node_path(records_, it->second) + ")");
    }
    const auto use_mesh = [&](const Json& v, const Where& mw) {
        const std::string& name = string(v, mw);
        const auto it = meshes_.find(name);
        if (it == meshes_.end()) fail(mw, "no mesh named " + quote(name));
        records_[r].meshes.push_back(&it->second);
    };
    if (const Json* v = member(j, "mesh")) use_mesh(*v, w.key("mesh"));
    if (const Json* v = member(j, "meshes")) {
        const Where mw = w.key("meshes");
        const Json& names = array(*v, mw, "an array of mesh names");
        for (std::size_t i = 0; i < names.size(); ++i) use_mesh(names[i], mw.at(i));
    }
    if (const Json* v = member(j, "children")) {
        const Where cw = w.key("children");
        const Json& children = array(*v, cw, "an array of node names and nodes");
        for (std::size_t i = 0; i < children.size(); ++i) {
            const Json& c = children[i];
            const auto index = static_cast<std::uint32_t>(i);
            if (c.is_string()) {
                records_[r].children.push_back(Child{index, &c.get_ref<const std::string&>()});
            } else if (c.is_object()) {
                if (records_.size() >= kTopLevel - 1) fail(cw.at(i), "too many nodes");
                const auto id = static_cast<std::uint32_t>(records_.size());
                records_.push_back(Record{&c, r, index, {}, {}, {}, {}});
                records_[r].children.push_back(Child{index, nullptr, id});
                records_[r].inline_children.push_back(id);
            } else {
                fail(cw.at(i), expected("a node name (a string) or a node (an object)", c));
            }
        }
    }
}

void Loader::reject_cycles() const {
    // Every node is walked (not only from the roots: nodes in a cycle may all be children).
    struct Checking {
        const Loader& loader;
        const std::vector<NodeId>& children(std::uint32_t r) const {
            return loader.scene_.nodes[r].children;
        }
        void cycle(const WalkCycle<std::uint32_t>& c) const { loader.fail_cycle(c); }
    };
    std::vector<std::uint32_t> every_node(records_.size());
    std::iota(every_node.begin(), every_node.end(), std::uint32_t{0});
    walk(Shared::once, every_node, Checking{*this});
}

// A child that is its own ancestor: every node around the loop is named, and the place is the
// child's entry in its parent's "children".
void Loader::fail_cycle(const WalkCycle<std::uint32_t>& cycle) const {
    const auto label = [&](std::uint32_t r) {
        const std::string& name = scene_.nodes[r].name;
        if (!name.empty()) return quote(name);
        return node_path(records_, r);
    };
    const std::span<const std::uint32_t> loop = cycle.loop();
    std::string text;
    constexpr std::size_t kShown = 6;
    for (std::size_t i = 0; i < loop.size(); ++i) {
        if (loop.size() > 3 * kShown && i == kShown) {
            text += " -> <" + std::to_string(loop.size() - 2 * kShown) + " more>";
            i = loop.size() - kShown - 1;
            continue;
        }
        text += (i == 0 ? "" : " -> ") + label(loop[i]);
    }
    const std::uint32_t parent = cycle.path[cycle.path.size() - 2];
    fail(Where(&records_, parent)
             .key("children")
             .at(records_[parent].children[cycle.slot].json_index),
         "node cycle: " + text + " (a node cannot be its own ancestor)");
}

void Loader::attach_meshes() {
    for (std::uint32_t r = 0; r < records_.size(); ++r) {
        for (MeshEntry* entry : records_[r].meshes) {
            if (entry->mesh) {
                if (!entry->id) entry->id = scene_.add_mesh(std::move(*entry->mesh));
                scene_.nodes[r].meshes.push_back(*entry->id);
            } else {
                // A file mesh is appended once, as a group node, and that group becomes a child
                // of every node that uses it.
                if (!entry->group) {
                    entry->group = scene_.append(*entry->file, entry->name);
                    entry->file.reset();
                }
                scene_.nodes[r].children.push_back(*entry->group);
            }
        }
    }
}

// ---- animations -------------------------------------------------------------------------------

void Loader::read_animations(const Json& j, const Where& w) {
    const Json& list = array(j, w, "an array of animations");
    for (std::size_t i = 0; i < list.size(); ++i) {
        const Where aw = w.at(i);
        check_object(list[i], aw, {"name", "channels"}, "an animation (an object)");
        Animation animation;
        if (const Json* v = member(list[i], "name")) animation.name = string(*v, aw.key("name"));
        const Json* channels = member(list[i], "channels");
        if (!channels) fail(aw, "an animation needs \"channels\"");
        const Where cw = aw.key("channels");
        const Json& cl = array(*channels, cw, "an array of channels");
        for (std::size_t c = 0; c < cl.size(); ++c) read_channel(cl[c], cw.at(c), animation);
        scene_.animations.push_back(std::move(animation));
    }
}

void Loader::read_channel(const Json& j, const Where& w, Animation& animation) const {
    check_object(j, w, {"node", "property", "interpolation", "keys"}, "a channel (an object)");
    const Json* node = member(j, "node");
    const Json* property = member(j, "property");
    const Json* keys = member(j, "keys");
    if (!node || !property || !keys) fail(w, "a channel needs \"node\", \"property\" and \"keys\"");

    const std::string& name = string(*node, w.key("node"));
    const auto found = names_.find(name);
    if (found == names_.end()) fail(w.key("node"), "no node named " + quote(name));
    const std::uint32_t target = found->second;

    const std::string& p = string(*property, w.key("property"));
    AnimationPath path = AnimationPath::translation;
    if (p == "rotate")
        path = AnimationPath::rotation;
    else if (p == "scale")
        path = AnimationPath::scale;
    else if (p != "translate")
        fail(w.key("property"), "expected \"translate\", \"rotate\" or \"scale\", got " + quote(p));

    Interpolation interpolation = Interpolation::linear;
    if (const Json* v = member(j, "interpolation")) {
        const std::string& mode = string(*v, w.key("interpolation"));
        if (mode == "step")
            interpolation = Interpolation::step;
        else if (mode == "cubic")
            interpolation = Interpolation::cubic_spline;
        else if (mode != "linear")
            fail(w.key("interpolation"),
                 "expected \"linear\", \"step\" or \"cubic\", got " + quote(mode));
    }

    if (const auto& m = scene_.nodes[target].local.matrix) {
        glm::vec3 t, s;
        glm::quat r;
        if (!decompose_trs(*m, t, r, s))
            fail(w.key("node"), "node " + quote(name) +
                                    " has a matrix that is not translate * rotate * scale, so "
                                    "its " +
                                    p + " cannot be animated");
    }
    animation.channels.push_back(
        AnimationChannel{target, path, static_cast<std::uint32_t>(animation.samplers.size())});
    animation.samplers.push_back(read_keys(*keys, w.key("keys"), path, interpolation));
}

// Keys [time, value...] (cubic: [time, value..., in-tangent..., out-tangent...], tangents 0 when
// left out) into glTF's layout: times, and per key the value (cubic: in-tangent, value,
// out-tangent). A rotation's value is an axis and degrees, stored as a quaternion on the same
// side as the key before it (q and -q are one rotation), so that a spline through the keys turns
// the short way, as a slerp does; its tangents are quaternion x, y, z, w per second.
AnimationSampler Loader::read_keys(const Json& j, const Where& w, AnimationPath path,
                                   Interpolation interpolation) const {
    const bool rotation = path == AnimationPath::rotation;
    const bool cubic = interpolation == Interpolation::cubic_spline;
    const std::size_t n = rotation ? 4 : 3;  // numbers of a value, and of a tangent
    const std::string form = rotation ? "[time, axis x, y, z, degrees]" : "[time, x, y, z]";
    const Json& keys = array(j, w, ("an array of keys " + form).c_str());
    if (keys.empty()) fail(w, "an animation channel needs at least one key");
    AnimationSampler out;
    out.interpolation = interpolation;
    for (std::size_t k = 0; k < keys.size(); ++k) {
        const Where kw = w.at(k);
        const Json& key = keys[k];
        const bool uniform = path == AnimationPath::scale && key.is_array() && key.size() == 2;
        const bool tangents = cubic && key.is_array() && key.size() == 1 + 3 * n;
        if (!key.is_array() || !(key.size() == 1 + n || uniform || tangents))
            fail(kw, "expected a key " + form +
                         (path == AnimationPath::scale ? " or [time, uniform scale]" : "") +
                         (cubic ? " or with in- and out-tangents after the value (" +
                                      std::to_string(1 + 3 * n) + " numbers)"
                                : "") +
                         ", got " +
                         (key.is_array() ? "an array of " + std::to_string(key.size())
                                         : describe(key)));
        const float time = non_negative(key[0], kw.at(0));
        if (k > 0 && !(time > out.times.back()))
            fail(kw.at(0), "key times must increase: " + number_text(time) + " is not after " +
                               number_text(out.times.back()));
        out.times.push_back(time);

        std::vector<float> numbers(key.size() - 1);
        for (std::size_t i = 1; i < key.size(); ++i) numbers[i - 1] = number(key[i], kw.at(i));
        std::vector<float> value(n);
        if (uniform) {
            value.assign(3, numbers[0]);
        } else if (rotation) {
            const glm::quat q =
                axis_angle({numbers[0], numbers[1], numbers[2]}, numbers[3], kw.at(1));
            value = {q.x, q.y, q.z, q.w};
        } else {
            value.assign(numbers.begin(), numbers.begin() + 3);
        }
        std::vector<float> in(n, 0.0f), out_tangent(n, 0.0f);
        if (tangents) {
            in.assign(numbers.begin() + n, numbers.begin() + 2 * n);
            out_tangent.assign(numbers.begin() + 2 * n, numbers.end());
        }
        if (rotation && k > 0) {
            const float* before = &out.values[out.values.size() - (cubic ? 2 * n : n)];
            float d = 0.0f;
            for (std::size_t i = 0; i < n; ++i) d += before[i] * value[i];
            if (d < 0.0f)
                for (std::vector<float>* v : {&value, &in, &out_tangent})
                    for (float& f : *v) f = -f;
        }
        if (cubic) out.values.insert(out.values.end(), in.begin(), in.end());
        out.values.insert(out.values.end(), value.begin(), value.end());
        if (cubic) out.values.insert(out.values.end(), out_tangent.begin(), out_tangent.end());
    }
    return out;
}

}  // namespace

Scene load_json_scene(const std::filesystem::path& path, std::vector<std::string>* warnings,
                      raster::TextureCache* textures) {
    raster::TextureCache own_textures;
    std::error_code ec;
    fs::path identity = fs::weakly_canonical(path, ec);
    if (ec) identity = path.lexically_normal();
    Includes includes;
    includes.textures = textures ? textures : &own_textures;
    includes.chain = {{identity, path.string()}};
    return Loader(path, includes, warnings).load();
}

}  // namespace baryon::scene
