// The fast way through a Wavefront OBJ's geometry: the text cut into chunks at line ends, each
// chunk parsed on its own thread, the chunks stitched in file order. It reads exactly what
// tinyobjloader reads, to the bit (its own number parser, its quad split), for the statements
// big files are made of: v (with or without colour), vn, vt, f with 3 or 4 corners, usemtl,
// mtllib, g, o, s, comments. Anything else, and anything tinyobjloader or the loader's checks
// would reject or warn about (a bad index or number, a long polygon, points and lines), makes it
// give up, and the loader reads the file the reference way, with the reference messages. So it
// does on platforms where its arithmetic is not known to match tinyobjloader's build (only
// x86-64 and aarch64 are).
#pragma once

#include <array>
#include <cstddef>
#include <functional>
#include <optional>
#include <string_view>
#include <vector>

namespace baryon::scene::obj {

struct Corner {
    int position;
    int normal;    // -1: none
    int texcoord;  // -1: none
};

using Triangle = std::array<Corner, 3>;

// The triangles of one material, in file order.
struct Group {
    int material_id;  // into the materials, -1 for faces without one
    std::vector<Triangle> triangles;
};

// A usemtl or mtllib line: what follows the keyword as tinyobjloader sees it ("usemtl": the
// rest after its six letters; "mtllib": after its blank), cut at a NUL.
struct MaterialStatement {
    enum class Kind { usemtl, mtllib };
    Kind kind;
    std::string_view rest;
};

// Told every usemtl and mtllib statement in file order, answers the material id in force after
// it. It may throw; the parse then throws the same.
using MaterialStatements = std::function<int(const MaterialStatement&)>;

struct Geometry {
    std::vector<float> positions;  // x y z per vertex
    std::vector<float> colors;     // r g b per vertex (white where none given); empty: none given
    std::vector<float> normals;    // x y z
    std::vector<float> texcoords;  // u v, as written (v up)
    std::vector<Group> groups;     // by material, in order of first use
};

struct FastParseOptions {
    int threads = 1;              // >= 1
    std::size_t chunk_bytes = 0;  // 0: from the size of the text and the threads
};

// The geometry of `text`, or nothing when the file needs the reference parser (see above).
// Only what was checked is returned: every index in range, every number finite.
std::optional<Geometry> parse_geometry(std::string_view text, const MaterialStatements& materials,
                                       const FastParseOptions& options);

// Whether `word` begins as tinyobjloader's number parser reads one (sign, digits, point, digits)
// and goes on to an exponent of ten or more significant digits. That parser multiplies such an
// exponent past INT_MAX (signed overflow: undefined behaviour) before its own check can notice;
// no float needs an exponent anywhere near that long.
bool has_overflowing_exponent(std::string_view word);

}  // namespace baryon::scene::obj
