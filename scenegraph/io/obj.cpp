// Wavefront OBJ through tinyobjloader. tinyobjloader parses; this file distrusts what it gets
// back. tinyobjloader resolves relative indices but never range-checks them, silently drops a
// quad whose position index is out of range, reads "nan" and "inf" as 0, and fills absent vertex
// colours with white. So every index and every number is checked here, and the few facts that
// tinyobjloader throws away (which vertices had colours, where a bad face is) are read from the
// text itself.
#include "scenegraph/io/obj.h"

#include <tiny_obj_loader.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <glm/geometric.hpp>
#include <map>
#include <optional>
#include <set>
#include <string_view>
#include <system_error>
#include <tuple>
#include <type_traits>
#include <unordered_map>
#include <utility>

#include "core/error.h"
#include "core/memory.h"
#include "core/platform.h"
#include "scenegraph/io/input_file.h"
#include "scenegraph/io/obj_parse.h"

namespace baryon::scene {
namespace {

namespace fs = std::filesystem;

// ---------------------------------------------------------------------------------------------
// The text, split the way tinyobjloader splits it.

bool is_blank(char c) {
    return c == ' ' || c == '\t';
}

std::string_view trim_leading_blanks(std::string_view s) {
    while (!s.empty() && is_blank(s.front())) s.remove_prefix(1);
    return s;
}

// True when `line` (leading blanks removed) starts with `keyword` followed by a blank, which is
// how tinyobjloader recognises "v", "vn" and "f" lines.
bool has_keyword(std::string_view line, std::string_view keyword) {
    return line.size() > keyword.size() && line.starts_with(keyword) &&
           is_blank(line[keyword.size()]);
}

// Calls `visit(line_number, line)` for each line of `text` until it returns false. Lines end at
// "\n", "\r\n" or a lone "\r", and a line is cut at its first NUL because tinyobjloader reads
// each line as a C string; so line numbers agree with tinyobjloader's own messages.
template <typename Visit>
void for_each_line(std::string_view text, Visit&& visit) {
    std::size_t line_number = 0;
    while (!text.empty()) {
        const std::size_t newline = text.find('\n');
        std::string_view rest = text.substr(0, newline);
        text.remove_prefix(newline == std::string_view::npos ? text.size() : newline + 1);
        for (;;) {
            const std::size_t cr = rest.find('\r');
            std::string_view line = rest.substr(0, cr);
            line = line.substr(0, line.find('\0'));
            if (!visit(++line_number, line)) return;
            // A "\r" that is the last character of the chunk is the first half of "\r\n".
            if (cr == std::string_view::npos || cr + 1 == rest.size()) break;
            rest.remove_prefix(cr + 1);
        }
    }
}

// Calls `visit(word)` for each blank-separated word of `text` until it returns false.
template <typename Visit>
void for_each_word(std::string_view text, Visit&& visit) {
    for (;;) {
        text = trim_leading_blanks(text);
        if (text.empty()) return;
        std::size_t end = 0;
        while (end < text.size() && !is_blank(text[end])) ++end;
        if (!visit(text.substr(0, end))) return;
        text.remove_prefix(end);
    }
}

bool starts_with_ignoring_case(std::string_view s, std::string_view prefix) {
    if (s.size() < prefix.size()) return false;
    for (std::size_t i = 0; i < prefix.size(); ++i) {
        const char c = s[i] >= 'A' && s[i] <= 'Z' ? static_cast<char>(s[i] - 'A' + 'a') : s[i];
        if (c != prefix[i]) return false;
    }
    return true;
}

// The spellings of NaN and infinity that printf-like writers produce: "nan", "-nan(0x1)", "inf",
// "Infinity", and MSVC's "1.#INF", "-1.#IND", "1.#QNAN". tinyobjloader reads every one of them
// as 0 (or as 1 for "1.#INF") without a word, so they can only be caught in the text.
bool spells_non_finite(std::string_view word) {
    if (!word.empty() && (word.front() == '+' || word.front() == '-')) word.remove_prefix(1);
    if (starts_with_ignoring_case(word, "nan") || starts_with_ignoring_case(word, "inf"))
        return word.size() == 3 || word[3] == '(' || starts_with_ignoring_case(word, "infinity");
    const std::size_t hash = word.find(".#");
    return hash != std::string_view::npos && hash > 0;
}

// Throws naming the line when a word of `line` is a number whose exponent tinyobjloader cannot
// read safely (has_overflowing_exponent). Lines without an 'e' are passed over at once.
void check_exponents(std::string_view line, std::size_t line_number, const std::string& where) {
    if (line.find_first_of("eE") == std::string_view::npos) return;
    for_each_word(line, [&](std::string_view word) {
        if (word.front() == '#') return false;  // a comment
        if (obj::has_overflowing_exponent(word))
            throw Error(Place{where, {}, line_number},
                        "'" + std::string(word) + "' has an exponent out of range");
        return true;
    });
}

// tinyobjloader reads "vw VERTEX JOINT WEIGHT JOINT WEIGHT ..." (skin weights, an extension of
// its own that Baryon does not use) and converts each joint, a float, to an int unchecked: a
// joint of 1e10, or the NaN its parser makes of "0e999", is undefined behaviour. Throws naming
// the line for a joint written with an exponent or with more than nine digits before its point,
// so that every joint it converts is below 2^31.
void check_skin_weights(std::string_view line, std::size_t line_number, const std::string& where) {
    if (!has_keyword(line, "vw")) return;
    std::size_t index = 0;  // 0: "vw", 1: the vertex, then joint, weight, joint, ...
    for_each_word(line, [&](std::string_view word) {
        const bool joint = index >= 2 && index % 2 == 0;
        ++index;
        if (!joint) return true;
        std::string_view digits = word;
        if (!digits.empty() && (digits.front() == '+' || digits.front() == '-'))
            digits.remove_prefix(1);
        while (digits.size() > 1 && digits.front() == '0') digits.remove_prefix(1);
        const std::size_t point = std::min(digits.find('.'), digits.size());
        if (word.find_first_of("eE") != std::string_view::npos || point > 9)
            throw Error(Place{where, {}, line_number},
                        "vertex weight joint '" + std::string(word) + "' is out of range");
        return true;
    });
}

struct TextFacts {
    // Some "v" line carries six numbers, x y z r g b. tinyobjloader (with vertex colours on)
    // reports a colour for every vertex, white where the file gave none, so only the text tells
    // whether the file had colours at all.
    bool has_vertex_colors = false;
};

// One cheap pass over the lines for what tinyobjloader hides or cannot take: non-finite
// spellings and whether vertices carry colours ("v" and "vn" lines), numbers whose exponent
// would overflow its parser (every line), and skin-weight joints it could not convert ("vw"
// lines). Throws on the first bad number.
TextFacts scan_text(std::string_view text, const std::string& where) {
    TextFacts facts;
    std::size_t vertices = 0;
    std::size_t normals = 0;
    std::size_t texcoords = 0;
    for_each_line(text, [&](std::size_t line_number, std::string_view line) {
        line = trim_leading_blanks(line);
        check_exponents(line, line_number, where);
        check_skin_weights(line, line_number, where);
        const bool vertex = has_keyword(line, "v");
        const bool texcoord = !vertex && has_keyword(line, "vt");
        if (!vertex && !texcoord && !has_keyword(line, "vn")) return true;
        const std::size_t number = vertex ? ++vertices : texcoord ? ++texcoords : ++normals;
        const char* what = vertex ? "vertex " : texcoord ? "texture coordinate " : "normal ";
        int values = 0;
        for_each_word(line.substr(vertex ? 1 : 2), [&](std::string_view word) {
            if (word.front() == '#') return false;  // a trailing comment
            if (spells_non_finite(word))
                throw Error(Place{where, what + std::to_string(number), line_number},
                            "'" + std::string(word) + "' is not a finite number");
            ++values;
            return true;
        });
        if (vertex && values >= 6) facts.has_vertex_colors = true;
        return true;
    });
    return facts;
}

// The line of the `number`-th (1-based) line starting with `keyword`. Only for error messages.
std::optional<std::size_t> line_of(std::string_view text, std::string_view keyword,
                                   std::size_t number) {
    std::optional<std::size_t> found;
    std::size_t seen = 0;
    for_each_line(text, [&](std::size_t line_number, std::string_view line) {
        if (has_keyword(trim_leading_blanks(line), keyword) && ++seen == number)
            found = line_number;
        return !found;
    });
    return found;
}

// An OBJ index as tinyobjloader reads it: atoi() (so a number too big for an int wraps), 1-based,
// negative meaning relative to the count so far.
int read_index(std::string_view digits) {
    return static_cast<int>(std::strtol(std::string(digits).c_str(), nullptr, 10));
}

// "1 vertex", "8 vertices".
std::string counted(std::size_t n, const char* one, const char* many) {
    return std::to_string(n) + " " + (n == 1 ? one : many);
}

// Why `index` (as written) is out of range, or nothing when it is in range. Positive indices are
// checked against the whole file, as tinyobjloader allows forward references; relative ones were
// resolved against the count so far.
std::optional<std::string> index_problem(int index, std::size_t so_far, std::size_t total,
                                         const char* what, const char* many) {
    const bool bad = index > 0 ? static_cast<std::size_t>(index) > total
                               : static_cast<long long>(so_far) + index < 0;
    if (!bad) return std::nullopt;
    std::string problem = std::string(what) + " index " + std::to_string(index) + " out of range";
    if (index > 0) return problem + " (file has " + counted(total, what, many) + ")";
    return problem + " (relative to the " + counted(so_far, what, many) + " above it)";
}

// A face whose vertex or normal index is out of range, and where it is.
struct BadFace {
    std::size_t face;  // 1-based
    std::size_t line;
    std::string problem;
};

// Only on the error path: reads the text again to find the first face whose vertex, texture
// coordinate or normal index is out of range ("face 3 (line 12): vertex index 9 out of range ...").
// The triangles tinyobjloader returns cannot be traced back to lines, and it drops some bad faces.
std::optional<BadFace> locate_bad_face(std::string_view text, std::size_t num_positions,
                                       std::size_t num_normals, std::size_t num_texcoords) {
    std::optional<BadFace> found;
    std::size_t vertices = 0;
    std::size_t normals = 0;
    std::size_t texcoords = 0;
    std::size_t faces = 0;
    for_each_line(text, [&](std::size_t line_number, std::string_view line) {
        line = trim_leading_blanks(line);
        if (has_keyword(line, "v")) ++vertices;
        if (has_keyword(line, "vn")) ++normals;
        if (has_keyword(line, "vt")) ++texcoords;
        if (!has_keyword(line, "f")) return true;
        ++faces;
        for_each_word(line.substr(1), [&](std::string_view corner) {
            // "v", "v/t", "v//n" or "v/t/n"
            std::optional<std::string> problem =
                index_problem(read_index(corner), vertices, num_positions, "vertex", "vertices");
            const std::size_t slash = corner.find('/');
            const std::size_t slash2 =
                slash == std::string_view::npos ? slash : corner.find('/', slash + 1);
            if (!problem && slash != std::string_view::npos && slash + 1 != slash2 &&
                slash + 1 < corner.size())
                problem = index_problem(read_index(corner.substr(slash + 1)), texcoords,
                                        num_texcoords, "texture coordinate", "texture coordinates");
            if (!problem && slash2 != std::string_view::npos)
                problem = index_problem(read_index(corner.substr(slash2 + 1)), normals, num_normals,
                                        "normal", "normals");
            if (problem) found = BadFace{faces, line_number, std::move(*problem)};
            return !found;
        });
        return !found;
    });
    return found;
}

// ---------------------------------------------------------------------------------------------
// What tinyobjloader says.

std::vector<std::string> message_lines(const std::string& text) {
    std::vector<std::string> lines;
    std::size_t start = 0;
    while (start <= text.size()) {
        std::size_t end = text.find('\n', start);
        if (end == std::string::npos) end = text.size();
        std::string_view line(text.data() + start, end - start);
        // "Degenerated face found\n." puts its full stop at the start of the next message.
        while (!line.empty() && (line.front() == '.' || is_blank(line.front())))
            line.remove_prefix(1);
        while (!line.empty() && (is_blank(line.back()) || line.back() == '\r'))
            line.remove_suffix(1);
        if (!line.empty()) lines.emplace_back(line);
        start = end + 1;
    }
    return lines;
}

struct TinyobjNotes {
    std::vector<std::pair<std::string, std::size_t>> warnings;  // message, times repeated
    std::size_t degenerate_faces = 0;  // faces with fewer than 3 vertices, which it skipped
    bool dropped_bad_face = false;     // it skipped a face whose position index is out of range
};

TinyobjNotes sort_notes(const std::string& text) {
    TinyobjNotes notes;
    for (std::string& line : message_lines(text)) {
        if (line.starts_with("Degenerated face found")) {
            ++notes.degenerate_faces;
        } else if (line.starts_with("Face with invalid vertex index found")) {
            notes.dropped_bad_face = true;
        } else if (line.starts_with("Vertex indices out of bounds") ||
                   line.starts_with("Vertex normal indices out of bounds")) {
            // Checked here, with a better message.
        } else {
            auto same = std::find_if(notes.warnings.begin(), notes.warnings.end(),
                                     [&](const auto& w) { return w.first == line; });
            if (same == notes.warnings.end())
                notes.warnings.emplace_back(std::move(line), 1);
            else
                ++same->second;
        }
    }
    return notes;
}

std::string joined(const std::vector<std::string>& lines, const char* separator) {
    std::string out;
    for (const std::string& line : lines) out += (out.empty() ? "" : separator) + line;
    return out;
}

// ---------------------------------------------------------------------------------------------
// From tinyobjloader's arrays to meshes.

bool finite(const glm::vec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

glm::vec3 clamp_unit(const glm::vec3& c) {
    return glm::vec3(std::clamp(c.x, 0.0f, 1.0f), std::clamp(c.y, 0.0f, 1.0f),
                     std::clamp(c.z, 0.0f, 1.0f));
}

glm::vec3 vec3_at(const std::vector<tinyobj::real_t>& values, std::size_t i) {
    return glm::vec3(static_cast<float>(values[3 * i]), static_cast<float>(values[3 * i + 1]),
                     static_cast<float>(values[3 * i + 2]));
}

// A "vt u v" flipped to glTF's convention (v down from the image's top row), as every OBJ reader
// flips it: OBJ's v = 0 is the bottom row. -1 (no vt) is (0, 0).
glm::vec2 texcoord_at(const std::vector<tinyobj::real_t>& values, int i) {
    if (i < 0) return glm::vec2(0.0f);
    const auto at = static_cast<std::size_t>(i);
    return glm::vec2(static_cast<float>(values[2 * at]),
                     1.0f - static_cast<float>(values[2 * at + 1]));
}

// The place of the `number`-th (1-based) "v" or "vn" line: "vertex 3 (line 9)".
Place element_place(const std::string& where, std::string_view text, const char* what,
                    std::string_view keyword, std::size_t number) {
    return Place{where, what + std::string(" ") + std::to_string(number),
                 line_of(text, keyword, number)};
}

// The three floats of a .mtl colour, checked.
glm::vec3 mtl_color(const tinyobj::real_t (&c)[3], const std::string& where,
                    const std::string& material, const char* key) {
    const glm::vec3 v(static_cast<float>(c[0]), static_cast<float>(c[1]), static_cast<float>(c[2]));
    if (!finite(v))
        throw Error(Place{where, "material '" + material + "'"},
                    key + std::string(" is not finite"));
    return v;
}

// `unlit`: the names of the materials whose .mtl block says "illum 0" (colour, no lighting).
raster::Material to_material(const tinyobj::material_t& m, const std::string& where,
                             const std::set<std::string>& unlit) {
    raster::Material material;
    material.name = m.name;
    material.unlit = unlit.count(m.name) != 0;
    material.base_color = clamp_unit(mtl_color(m.diffuse, where, m.name, "Kd"));
    const glm::vec3 ks = mtl_color(m.specular, where, m.name, "Ks");
    const auto ns = static_cast<float>(m.shininess);
    if (!std::isfinite(ns))
        throw Error(Place{where, "material '" + m.name + "'"}, "Ns is not finite");
    // tinyobjloader does not say which keys a material had; it starts every material at Ks 0 0 0
    // and Ns 1. So Ns != 1 means Ns was given, and Ks counts as given when it is non-zero or comes
    // with an Ns (exporters write the two together, and "Ks 0 0 0" there means no highlight). A
    // material with neither keeps the defaults of raster::Material.
    const bool has_ns = ns != 1.0f;
    if (has_ns) material.shininess = std::clamp(ns, 1.0f, 1024.0f);
    if (has_ns || ks != glm::vec3(0.0f))
        material.specular = std::clamp(std::max({ks.x, ks.y, ks.z}), 0.0f, 1.0f);
    return material;
}

// The .mtl's "map_Kd [options] file": the file relative to the .mtl's folder, decoded once by
// `textures`, with OBJ's default sampler (REPEAT, or CLAMP_TO_EDGE for "-clamp on"). "-o" and
// "-s" (offset and scale of the texture coordinates, in OBJ's v-up space) become the binding's
// UvTransform; the options that have no equivalent here are named in a warning.
void bind_diffuse_texture(raster::Material& material, const tinyobj::material_t& m,
                          const fs::path& mtl, raster::TextureCache& textures,
                          std::vector<std::string>& found) {
    if (m.diffuse_texname.empty()) return;
    std::string name = m.diffuse_texname;
    // Exporters on Windows write "textures\\wood.png"; no OBJ file name has a backslash.
    std::replace(name.begin(), name.end(), '\\', '/');
    const std::string origin = "material '" + m.name + "' (map_Kd in " + mtl.string() + ")";
    raster::TextureBinding& binding = material.base_color_texture;
    binding.texture = textures.load_file(mtl.parent_path() / name, origin);
    const tinyobj::texture_option_t& o = m.diffuse_texopt;
    if (o.clamp) binding.sampler.wrap_s = binding.sampler.wrap_t = raster::Wrap::clamp_to_edge;
    const glm::vec2 offset(static_cast<float>(o.origin_offset[0]),
                           static_cast<float>(o.origin_offset[1]));
    const glm::vec2 scale(static_cast<float>(o.scale[0]), static_cast<float>(o.scale[1]));
    if (!std::isfinite(offset.x) || !std::isfinite(offset.y) || !std::isfinite(scale.x) ||
        !std::isfinite(scale.y))
        throw Error(Place{mtl.string(), "material '" + m.name + "'"},
                    "map_Kd -o or -s is not finite");
    // OBJ looks up t = s * (u, v) + o with v up; in glTF's v' = 1 - v that is
    // t' = (s_u u' + o_u, s_v v' + 1 - s_v - o_v).
    binding.transform.scale = scale;
    binding.transform.offset = glm::vec2(offset.x, 1.0f - scale.y - offset.y);
    std::vector<std::string> ignored;
    if (o.sharpness != 1.0f) ignored.push_back("-boost");
    if (o.brightness != 0.0f || o.contrast != 1.0f) ignored.push_back("-mm");
    if (o.turbulence[0] != 0.0f || o.turbulence[1] != 0.0f || o.turbulence[2] != 0.0f)
        ignored.push_back("-t");
    if (o.bump_multiplier != 1.0f) ignored.push_back("-bm");
    if (!o.blendu || !o.blendv) ignored.push_back("-blendu/-blendv");
    if (o.imfchan != 'm') ignored.push_back("-imfchan");
    if (o.type != tinyobj::TEXTURE_TYPE_NONE) ignored.push_back("-type");
    if (o.texture_resolution != -1) ignored.push_back("-texres");
    if (!o.colorspace.empty()) ignored.push_back("-colorspace");
    if (!ignored.empty())
        found.push_back("material '" + m.name +
                        "': map_Kd options ignored: " + joined(ignored, ", "));
}

// The .mtl files an OBJ names, looked up beside it. tinyobjloader's own reader opens whatever
// the name leads to, so "mtllib ../../dev/zero" or a named pipe would never finish reading;
// only regular files are read here (and the folder is not split at ':' as tinyobjloader's is).
class MaterialFiles : public tinyobj::MaterialReader {
  public:
    explicit MaterialFiles(fs::path folder) : folder_(std::move(folder)) {}

    bool operator()(const std::string& name, std::vector<tinyobj::material_t>* materials,
                    std::map<std::string, int>* names, std::string* warn,
                    std::string* err) override {
        const fs::path file = folder_ / name;
        const auto skip = [&](const char* why) {
            if (warn) *warn += "material library '" + name + "' " + why + "\n";
            return false;
        };
        if (const std::optional<InputProblem> problem = input_problem(file))
            return skip(problem->kind == InputProblem::Kind::missing ? "not found"
                                                                     : "is not a regular file");
        // Read once: scanned here for what tinyobjloader does not tell, then parsed by it.
        std::string text;
        try {
            text = read_input_file(file, file.string());
        } catch (const Error&) {
            return skip("cannot be opened");
        }
        std::size_t line_number = 0;
        for (std::string_view rest(text); !rest.empty();) {
            const std::size_t end = std::min(rest.find_first_of("\r\n"), rest.size());
            check_exponents(rest.substr(0, end), ++line_number, file.string());
            // "\r\n" ends one line, as "\n" or "\r" alone does.
            const bool crlf = end + 1 < rest.size() && rest[end] == '\r' && rest[end + 1] == '\n';
            rest.remove_prefix(std::min(end + (crlf ? 2 : 1), rest.size()));
        }
        note_illumination(text);
        MemoryStream mtl(text);
        const std::size_t before = materials->size();
        tinyobj::LoadMtl(names, materials, &mtl, warn, err);
        source_.resize(before);
        source_.resize(materials->size(), file);
        return true;
    }

    // Materials whose block's last "illum" is 0.
    const std::set<std::string>& unlit() const { return unlit_; }
    // The .mtl file each material (by tinyobjloader's index) came from.
    const std::vector<fs::path>& sources() const { return source_; }

  private:
    // tinyobjloader starts every material at illum 0, so its value cannot tell "illum 0" from no
    // illum line: the lines are read here as its parser reads them (trailing blanks and CR
    // trimmed, leading blanks skipped, the name the rest of the "newmtl" line).
    void note_illumination(const std::string& text) {
        MemoryStream lines(text);
        std::string line, current;
        const auto blank = [](char c) { return c == ' ' || c == '\t'; };
        while (std::getline(lines, line)) {
            while (!line.empty() && (blank(line.back()) || line.back() == '\r')) line.pop_back();
            std::size_t start = 0;
            while (start < line.size() && blank(line[start])) ++start;
            const std::string_view token = std::string_view(line).substr(start);
            if (token.size() > 6 && token.starts_with("newmtl") && blank(token[6])) {
                current = std::string(token.substr(7));
            } else if (token.size() > 5 && token.starts_with("illum") && blank(token[5])) {
                std::size_t at = 6;
                while (at < token.size() && blank(token[at])) ++at;
                // The integer 0 ("0", "00", "+0"), up to the end or a blank.
                std::string_view value = token.substr(at);
                value = value.substr(0, std::min(value.find_first_of(" \t"), value.size()));
                if (!value.empty() && (value[0] == '+' || value[0] == '-')) value.remove_prefix(1);
                const bool zero = !value.empty() && value.find_first_not_of('0') == value.npos;
                if (zero)
                    unlit_.insert(current);
                else
                    unlit_.erase(current);
            }
        }
    }

    fs::path folder_;
    std::set<std::string> unlit_;
    std::vector<fs::path> source_;
};

using obj::Corner;
using obj::Group;

// What tinyobjloader made of the text.
struct ParsedObj {
    tinyobj::attrib_t attrib;
    std::vector<tinyobj::shape_t> shapes;
    std::vector<tinyobj::material_t> materials;
    std::set<std::string> unlit_materials;
    std::vector<fs::path> material_sources;  // the .mtl of each material
    TinyobjNotes notes;
};

ParsedObj parse_obj(std::string_view text, const fs::path& folder, const std::string& where) {
    ParsedObj parsed;
    std::string tinyobj_warnings, tinyobj_errors;
    MemoryStream in(text);
    MaterialFiles material_files(folder);
    const bool ok = tinyobj::LoadObj(&parsed.attrib, &parsed.shapes, &parsed.materials,
                                     &tinyobj_warnings, &tinyobj_errors, &in, &material_files,
                                     /*triangulate=*/true, /*vertex colours=*/true);
    if (!ok) {
        const std::vector<std::string> errors = message_lines(tinyobj_errors);
        throw Error(Place{where}, errors.empty() ? "cannot read" : joined(errors, "; "));
    }
    parsed.unlit_materials = material_files.unlit();
    parsed.material_sources = material_files.sources();
    parsed.material_sources.resize(parsed.materials.size());
    parsed.notes = sort_notes(tinyobj_warnings + "\n" + tinyobj_errors);
    return parsed;
}

// The numbers of the file, checked in file order, and what they allow.
struct CheckedNumbers {
    bool keep_colors = false;
    std::vector<glm::vec3> unit_normals;
    std::vector<char> normal_usable;  // 0: zero length, so unusable
};

CheckedNumbers check_numbers(const tinyobj::attrib_t& attrib, bool text_has_colors,
                             std::string_view text, const std::string& where) {
    const std::size_t num_positions = attrib.vertices.size() / 3;
    const std::size_t num_normals = attrib.normals.size() / 3;
    for (std::size_t i = 0; i < num_positions; ++i)
        if (!finite(vec3_at(attrib.vertices, i)))
            throw Error(element_place(where, text, "vertex", "v", i + 1), "position is not finite");
    for (std::size_t i = 0; i < attrib.texcoords.size(); ++i)
        if (!std::isfinite(static_cast<float>(attrib.texcoords[i])))
            throw Error(element_place(where, text, "texture coordinate", "vt", i / 2 + 1),
                        "not finite");
    const bool colors_usable = attrib.colors.size() == attrib.vertices.size();
    bool any_non_white = false;
    if (colors_usable) {
        for (std::size_t i = 0; i < num_positions; ++i) {
            const glm::vec3 c = vec3_at(attrib.colors, i);
            if (!finite(c))
                throw Error(element_place(where, text, "vertex", "v", i + 1),
                            "colour is not finite");
            any_non_white = any_non_white || c != glm::vec3(1.0f);
        }
    }
    CheckedNumbers checked;
    // Colours are kept when the text had them; a colour other than white also counts, in case the
    // scan and tinyobjloader ever disagree about what a colour is. (Absent colours are white, which
    // multiplies the base colour by 1, so a wrong "yes" costs memory, never a wrong picture.)
    checked.keep_colors = colors_usable && (text_has_colors || any_non_white);
    checked.unit_normals.resize(num_normals);
    checked.normal_usable.assign(num_normals, 0);
    for (std::size_t i = 0; i < num_normals; ++i) {
        const glm::vec3 n = vec3_at(attrib.normals, i);
        if (!finite(n))
            throw Error(element_place(where, text, "normal", "vn", i + 1), "not finite");
        if (const auto unit = unit_normal(n)) {
            checked.unit_normals[i] = *unit;
            checked.normal_usable[i] = 1;
        }
    }
    return checked;
}

// The triangles of every shape, each index checked, grouped by material in order of first use;
// and the points and lines, which are not drawn.
struct Faces {
    std::vector<Group> groups;
    std::size_t points = 0;
    std::size_t lines = 0;
};

class FaceGatherer {
  public:
    FaceGatherer(const ParsedObj& parsed, std::string_view text, const std::string& where)
        : parsed_(parsed),
          text_(text),
          where_(where),
          num_positions_(parsed.attrib.vertices.size() / 3),
          num_normals_(parsed.attrib.normals.size() / 3),
          num_texcoords_(parsed.attrib.texcoords.size() / 2) {}

    Faces gather() {
        if (parsed_.notes.dropped_bad_face)
            fail_index({}, "a face has a vertex index out of range (file has " +
                               counted(num_positions_, "vertex", "vertices") + ")");
        for (const tinyobj::shape_t& shape : parsed_.shapes) {
            faces_.points += shape.points.indices.size();
            faces_.lines += shape.lines.num_line_vertices.size();
            std::size_t offset = 0;
            for (std::size_t f = 0; f < shape.mesh.num_face_vertices.size(); ++f)
                offset = add_face(shape, f, offset);
        }
        return std::move(faces_);
    }

  private:
    // Throws naming the first bad face in the text, else `path` and `problem`.
    [[noreturn]] void fail_index(std::string path, const std::string& problem) const {
        if (const auto bad = locate_bad_face(text_, num_positions_, num_normals_, num_texcoords_))
            throw Error(Place{where_, "face " + std::to_string(bad->face), bad->line},
                        bad->problem);
        throw Error(Place{where_, std::move(path)}, problem);
    }

    // Face `f` of `shape`, whose corners start at `offset`; returns where the next face starts.
    std::size_t add_face(const tinyobj::shape_t& shape, std::size_t f, std::size_t offset) {
        const tinyobj::mesh_t& mesh = shape.mesh;
        // Only built for a message: this runs once per triangle.
        const auto place = [&] {
            return "shape '" + shape.name + "', triangle " + std::to_string(f + 1);
        };
        const std::size_t count = mesh.num_face_vertices[f];
        if (offset + count > mesh.indices.size())
            throw Error(Place{where_, place()}, "more corners than tinyobjloader stored");
        const int material_id = f < mesh.material_ids.size() ? mesh.material_ids[f] : -1;
        const std::size_t materials = parsed_.materials.size();
        if (material_id < -1 || material_id >= static_cast<long long>(materials))
            throw Error(Place{where_, place()}, "material " + std::to_string(material_id) +
                                                    " out of range (" + std::to_string(materials) +
                                                    " materials)");
        std::array<Corner, 3> corner{};
        std::size_t corners = 0;
        for (std::size_t k = 0; k < count; ++k) {
            const Corner c = checked_corner(mesh.indices[offset + k], place);
            // tinyobjloader emits triangles only; a longer face would be fanned here.
            if (corners < 3) {
                corner[corners++] = c;
            } else {
                corner[1] = corner[2];
                corner[2] = c;
            }
            if (corners == 3) {
                auto [it, added] =
                    group_of_material_.try_emplace(material_id, faces_.groups.size());
                if (added) faces_.groups.push_back(Group{material_id, {}});
                faces_.groups[it->second].triangles.push_back(corner);
            }
        }
        return offset + count;
    }

    template <typename PlaceText>
    Corner checked_corner(const tinyobj::index_t& index, const PlaceText& place) const {
        // Ranges are compared as ints, the type of tinyobjloader's indices; a count beyond
        // INT_MAX cannot be indexed anyway.
        if (index.vertex_index < 0 || index.vertex_index >= static_cast<long long>(num_positions_))
            fail_index(place(), index.vertex_index < 0
                                    ? std::string("a relative vertex index reaches before the "
                                                  "first vertex")
                                    : "vertex index " + std::to_string(index.vertex_index + 1) +
                                          " out of range (file has " +
                                          counted(num_positions_, "vertex", "vertices") + ")");
        // -1 is "no normal"; a relative index resolving to exactly -1 looks the same, and then
        // this corner gets a computed normal.
        if (index.normal_index < -1)
            fail_index(place(), "a relative normal index reaches before the first normal");
        if (index.normal_index >= static_cast<long long>(num_normals_))
            fail_index(place(), "normal index " + std::to_string(index.normal_index + 1) +
                                    " out of range (file has " +
                                    counted(num_normals_, "normal", "normals") + ")");
        if (index.texcoord_index < -1)
            fail_index(place(),
                       "a relative texture coordinate index reaches before the first "
                       "texture coordinate");
        if (index.texcoord_index >= static_cast<long long>(num_texcoords_))
            fail_index(place(),
                       "texture coordinate index " + std::to_string(index.texcoord_index + 1) +
                           " out of range (file has " +
                           counted(num_texcoords_, "texture coordinate", "texture coordinates") +
                           ")");
        return Corner{index.vertex_index, index.normal_index, index.texcoord_index};
    }

    const ParsedObj& parsed_;
    std::string_view text_;
    const std::string& where_;
    std::size_t num_positions_;
    std::size_t num_normals_;
    std::size_t num_texcoords_;
    Faces faces_;
    std::map<int, std::size_t> group_of_material_;
};

// "skipped 2 faces with fewer than 3 vertices, 1 point and 3 lines: only faces are drawn".
std::optional<std::string> skipped_warning(std::size_t degenerate_faces, std::size_t points,
                                           std::size_t lines) {
    if (degenerate_faces == 0 && points == 0 && lines == 0) return std::nullopt;
    std::vector<std::string> parts;
    if (degenerate_faces > 0)
        parts.push_back(counted(degenerate_faces, "face", "faces") + " with fewer than 3 vertices");
    if (points > 0) parts.push_back(counted(points, "point", "points"));
    if (lines > 0) parts.push_back(counted(lines, "line", "lines"));
    std::string list = parts.back();
    if (parts.size() > 1) list = joined({parts.begin(), parts.end() - 1}, ", ") + " and " + list;
    return "skipped " + list + ": only faces are drawn";
}

// The vertex of each (position, normal, texture coordinate) key seen so far, in order of first
// sight. Each position heads a short list of its vertices (most positions have one or two, split
// at seams), all in flat arrays. A list that grows long (one position with many normals, as a
// hostile file could make) sends every key to a hash map, so no file makes this quadratic; the
// vertices are the same either way.
class VertexIndex {
  public:
    VertexIndex(std::size_t positions, std::size_t expected_vertices) {
        resize_for_writing(first_, positions);
        std::fill(first_.begin(), first_.end(), kNone);
        reserve_for_writing(next_, expected_vertices);
        reserve_for_writing(keys_, expected_vertices);
    }

    // The vertex of `key`, and whether it is `next`, new.
    std::pair<std::uint32_t, bool> find_or_add(const Corner& key, std::uint32_t next) {
        if (spilled_) return find_or_add_hashed(key, next);
        std::uint32_t* link = &first_[static_cast<std::size_t>(key.position)];
        for (int length = 0; *link != kNone; link = &next_[*link], ++length) {
            const Corner& k = keys_[*link];
            if (k.normal == key.normal && k.texcoord == key.texcoord) return {*link, false};
            if (length == kLongest) {
                spill();
                return find_or_add_hashed(key, next);
            }
        }
        *link = next;
        keys_.push_back(key);
        next_.push_back(kNone);
        return {next, true};
    }

  private:
    static constexpr std::uint32_t kNone = UINT32_MAX;
    static constexpr int kLongest = 32;

    struct KeyHash {
        std::size_t operator()(const std::tuple<int, int, int>& k) const {
            const std::uint64_t a =
                (static_cast<std::uint64_t>(static_cast<std::uint32_t>(std::get<0>(k))) << 32) |
                static_cast<std::uint32_t>(std::get<1>(k));
            return std::hash<std::uint64_t>{}(a * 0x9E3779B97F4A7C15ull ^
                                              static_cast<std::uint32_t>(std::get<2>(k)));
        }
    };

    void spill() {
        spilled_ = true;
        hashed_.reserve(keys_.size() * 2);
        for (std::size_t v = 0; v < keys_.size(); ++v)
            hashed_.emplace(std::tuple(keys_[v].position, keys_[v].normal, keys_[v].texcoord),
                            static_cast<std::uint32_t>(v));
    }

    std::pair<std::uint32_t, bool> find_or_add_hashed(const Corner& key, std::uint32_t next) {
        const auto [it, added] =
            hashed_.try_emplace(std::tuple(key.position, key.normal, key.texcoord), next);
        return {it->second, added};
    }

    std::vector<std::uint32_t> first_;  // per position: its first vertex
    std::vector<std::uint32_t> next_;   // per vertex: the next vertex of its position
    std::vector<Corner> keys_;          // per vertex
    bool spilled_ = false;
    std::unordered_map<std::tuple<int, int, int>, std::uint32_t, KeyHash> hashed_;
};

// The mesh of one material group. A mesh uses the file's normals only when every corner has a
// usable one; otherwise all of its normals are computed, so that a mesh is never half given,
// half computed.
Mesh build_mesh(const Group& group, const tinyobj::attrib_t& attrib, const CheckedNumbers& numbers,
                std::string name, std::vector<std::string>& found) {
    Mesh mesh;
    mesh.name = std::move(name);
    bool given_normals = true;
    bool some_given = false;
    for (const auto& triangle : group.triangles)
        for (const Corner& c : triangle) {
            const bool usable = c.normal >= 0 && numbers.normal_usable[c.normal];
            given_normals = given_normals && usable;
            some_given = some_given || c.normal >= 0;
        }
    if (!given_normals && some_given)
        found.push_back("mesh '" + mesh.name +
                        "': some corners lack a usable normal, so all its normals are computed");
    // Texture coordinates where any corner has one; a corner without gets (0, 0).
    std::size_t with_texcoord = 0, corners = 0;
    for (const auto& triangle : group.triangles)
        for (const Corner& c : triangle) {
            ++corners;
            if (c.texcoord >= 0) ++with_texcoord;
        }
    const bool uvs = with_texcoord > 0;
    if (uvs && with_texcoord < corners)
        found.push_back("mesh '" + mesh.name + "': " + std::to_string(corners - with_texcoord) +
                        " of " + std::to_string(corners) +
                        " corners lack a texture coordinate and get (0, 0)");

    // One vertex per distinct (position, normal, texture coordinate): a position with another
    // normal or another vt in another face is split, as at a texture seam. With computed normals
    // the normal index is left out of the key, so corners sharing a position share one smooth
    // normal.
    const std::size_t corners_upper = 3 * group.triangles.size();
    reserve_for_writing(mesh.positions, std::min(corners_upper, attrib.vertices.size() / 3 * 4));
    if (given_normals) reserve_for_writing(mesh.normals, mesh.positions.capacity());
    if (numbers.keep_colors) reserve_for_writing(mesh.colors, mesh.positions.capacity());
    if (uvs) reserve_for_writing(mesh.uvs, mesh.positions.capacity());
    reserve_for_writing(mesh.triangles, group.triangles.size());
    const auto add_vertex = [&](const Corner& c) {
        const auto p = static_cast<std::size_t>(c.position);
        mesh.positions.push_back(vec3_at(attrib.vertices, p));
        if (given_normals) mesh.normals.push_back(numbers.unit_normals[c.normal]);
        if (numbers.keep_colors) mesh.colors.push_back(clamp_unit(vec3_at(attrib.colors, p)));
        if (uvs) mesh.uvs.push_back(texcoord_at(attrib.texcoords, c.texcoord));
    };
    VertexIndex index(attrib.vertices.size() / 3, mesh.positions.capacity());
    for (const auto& triangle : group.triangles) {
        glm::uvec3 t;
        for (int k = 0; k < 3; ++k) {
            const Corner& c = triangle[k];
            const Corner key{c.position, given_normals ? c.normal : -1, uvs ? c.texcoord : -1};
            const auto next = static_cast<std::uint32_t>(mesh.positions.size());
            const auto [vertex, added] = index.find_or_add(key, next);
            if (added) add_vertex(c);
            t[k] = vertex;
        }
        mesh.triangles.push_back(t);
    }
    if (!given_normals) mesh.normals = area_weighted_normals(mesh);
    return mesh;
}

// What a parser made of the file, checked.
struct LoadedObj {
    ParsedObj parsed;
    CheckedNumbers numbers;
    Faces faces;
};

// tinyobjloader alone, every check in the order that decides which message a broken file gets.
LoadedObj load_reference(std::string_view text, const fs::path& path, const std::string& where) {
    const TextFacts facts = scan_text(text, where);
    LoadedObj loaded;
    loaded.parsed = parse_obj(text, path.parent_path(), where);
    loaded.numbers = check_numbers(loaded.parsed.attrib, facts.has_vertex_colors, text, where);
    loaded.faces = FaceGatherer(loaded.parsed, text, where).gather();
    return loaded;
}

// What tinyobjloader does with usemtl and mtllib lines, for the fast parser: the same material
// reader, the same map from names to materials, the same warnings in the same order.
class MaterialStatementReader {
  public:
    explicit MaterialStatementReader(fs::path folder) : files_(std::move(folder)) {}

    int operator()(const obj::MaterialStatement& statement) {
        if (statement.kind == obj::MaterialStatement::Kind::usemtl)
            use(statement.rest);
        else
            load_libraries(statement.rest);
        return material_;
    }

    // Moves what was read into `parsed`.
    void finish(ParsedObj& parsed) {
        parsed.materials = std::move(materials_);
        parsed.unlit_materials = files_.unlit();
        parsed.material_sources = files_.sources();
        parsed.material_sources.resize(parsed.materials.size());
        parsed.notes = sort_notes(warnings_ + "\n" + errors_);
    }

  private:
    // The name is the first word, as tinyobjloader's parseString takes it.
    void use(std::string_view rest) {
        rest = trim_leading_blanks(rest);
        const std::string name(rest.substr(0, std::min(rest.find_first_of(" \t\r"), rest.size())));
        const auto it = names_.find(name);
        if (it == names_.end()) warnings_ += "material [ '" + name + "' ] not found in .mtl\n";
        material_ = it == names_.end() ? -1 : it->second;
    }

    // "mtllib a.mtl b\ c.mtl": names split at blanks, '\\' escaping the next character (an
    // empty last name included, as tinyobjloader splits them); the first that loads is used.
    void load_libraries(std::string_view rest) {
        std::vector<std::string> names;
        std::string name;
        bool escaping = false;
        for (const char c : rest) {
            if (escaping) {
                escaping = false;
            } else if (c == '\\') {
                escaping = true;
                continue;
            } else if (c == ' ') {
                if (!name.empty()) names.push_back(std::move(name));
                name.clear();
                continue;
            }
            name += c;
        }
        names.push_back(std::move(name));
        bool found = false;
        for (const std::string& file : names) {
            if (loaded_.count(file)) {
                found = true;
                continue;
            }
            std::string warn, err;
            const bool ok = files_(file, &materials_, &names_, &warn, &err);
            warnings_ += warn;
            errors_ += err;
            if (ok) {
                found = true;
                loaded_.insert(file);
                break;
            }
        }
        if (!found) warnings_ += "Failed to load material file(s). Use default material.\n";
    }

    MaterialFiles files_;
    std::vector<tinyobj::material_t> materials_;
    std::map<std::string, int> names_;
    std::set<std::string> loaded_;
    std::string warnings_, errors_;
    int material_ = -1;
};

// The parallel parser, or nothing where the file needs load_reference (which then gives the
// reference's result or message). A material library that fails to load throws there, so here
// it only sends the file the reference way.
std::optional<LoadedObj> load_fast(std::string_view text, const fs::path& folder,
                                   const std::string& where, const ObjParseOptions& options) {
    static_assert(std::is_same_v<tinyobj::real_t, float>);
    MaterialStatementReader materials(folder);
    std::optional<obj::Geometry> geometry;
    const obj::FastParseOptions fast{
        options.threads > 0 ? options.threads : static_cast<int>(available_cpus()),
        options.chunk_bytes};
    try {
        geometry = obj::parse_geometry(
            text, [&](const obj::MaterialStatement& s) { return materials(s); }, fast);
    } catch (const Error&) {
        return std::nullopt;
    }
    if (!geometry) return std::nullopt;
    LoadedObj loaded;
    materials.finish(loaded.parsed);
    tinyobj::attrib_t& attrib = loaded.parsed.attrib;
    attrib.vertices = std::move(geometry->positions);
    attrib.colors = std::move(geometry->colors);
    attrib.normals = std::move(geometry->normals);
    attrib.texcoords = std::move(geometry->texcoords);
    loaded.numbers = check_numbers(attrib, !attrib.colors.empty(), text, where);
    loaded.faces.groups = std::move(geometry->groups);
    return loaded;
}

}  // namespace

Scene load_obj(const std::filesystem::path& path, std::vector<std::string>* warnings,
               raster::TextureCache* textures, const ObjParseOptions& options) {
    raster::TextureCache own_textures;
    if (!textures) textures = &own_textures;
    const std::string where = path.string();
    // The one read of the file: both parsers and the scans read these bytes. Big files are first
    // touched in huge pages (core/memory.h).
    InputFile file(path, where);
    std::vector<char> bytes;
    resize_for_writing(bytes, static_cast<std::size_t>(file.size()));
    file.read_into(bytes);
    const std::string_view text(bytes.data(), bytes.size());
    std::optional<LoadedObj> fast;
    if (!options.reference_only) fast = load_fast(text, path.parent_path(), where, options);
    const LoadedObj loaded = fast ? std::move(*fast) : load_reference(text, path, where);
    const ParsedObj& parsed = loaded.parsed;
    const CheckedNumbers& numbers = loaded.numbers;
    const Faces& faces = loaded.faces;

    std::vector<std::string> found;  // warnings, without the file name yet
    for (const auto& [message, times] : parsed.notes.warnings)
        found.push_back(message + (times > 1 ? " (" + std::to_string(times) + " times)" : ""));
    if (auto skipped = skipped_warning(parsed.notes.degenerate_faces, faces.points, faces.lines))
        found.push_back(std::move(*skipped));

    Scene scene;
    const std::string stem = path.stem().string();
    const NodeId root = scene.add_node(stem);
    for (const Group& group : faces.groups) {
        raster::Material material =
            group.material_id < 0
                ? raster::Material{}
                : to_material(parsed.materials[group.material_id], where, parsed.unlit_materials);
        if (group.material_id >= 0)
            bind_diffuse_texture(material, parsed.materials[group.material_id],
                                 parsed.material_sources[group.material_id], *textures, found);
        Mesh mesh = build_mesh(group, parsed.attrib, numbers, stem + "/" + material.name, found);
        check_mesh(mesh, where);
        mesh.material = scene.add_material(std::move(material));
        scene.add_instance(root, scene.add_mesh(std::move(mesh)));
    }
    if (faces.groups.empty()) found.push_back("contains no faces");

    if (warnings)
        for (const std::string& message : found) warnings->push_back(where + ": " + message);
    return scene;
}

}  // namespace baryon::scene
