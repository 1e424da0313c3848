// Three passes. (1) Each chunk on its own: numbers parsed, face corners resolved as far as the
// chunk knows (a relative index against the chunk's own count, to be moved by the counts before
// the chunk), usemtl / mtllib lines noted with the faces before them. (2) In file order, on one
// thread: the material statements, which give each run of faces its material and the runs their
// places in the groups. (3) Each chunk again: indices moved and checked, quads split, triangles
// and numbers written to their final places. No pass depends on how the text was cut, so the
// result does not depend on the thread count.
#include "scenegraph/io/obj_parse.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <exception>
#include <limits>
#include <map>

#include "core/memory.h"
#include "core/thread_pool.h"

namespace baryon::scene::obj {
namespace {

bool is_blank(char c) {
    return c == ' ' || c == '\t';
}

bool is_line_end(char c) {
    return c == '\n' || c == '\r';
}

bool is_digit(char c) {
    return static_cast<unsigned>(c - '0') < 10u;
}

// ---------------------------------------------------------------------------------------------
// tinyobjloader's arithmetic, operation for operation. Its number parser is not correctly
// rounded (digits are summed times powers of ten in doubles), so a correctly rounding parser
// (std::from_chars) gives other floats in the last bit: for a fifth of the words that lie
// halfway between two floats, measured. Debian's aarch64 build of it contracts the multiply-adds
// into fused ones (seen in its disassembly), its x86-64 build does not; this file is built with
// -ffp-contract=off, so the fused ones are written out where that build has them. Elsewhere
// (i386's x87 registers, other compilers' contractions) the match is not known, and every file
// goes to tinyobjloader.

#if defined(__aarch64__)
constexpr bool kFusedLikeTinyobj = true;
constexpr bool kKnownToMatch = true;
#elif defined(__x86_64__)
constexpr bool kFusedLikeTinyobj = false;
constexpr bool kKnownToMatch = true;
#else
constexpr bool kFusedLikeTinyobj = false;
constexpr bool kKnownToMatch = false;
#endif

double multiply_add(double a, double b, double c) {
    if constexpr (kFusedLikeTinyobj) return std::fma(a, b, c);
    return a * b + c;
}

float multiply_add(float a, float b, float c) {
    if constexpr (kFusedLikeTinyobj) return std::fmaf(a, b, c);
    return a * b + c;
}

// The weight of the `read`-th decimal digit: tinyobjloader's table up to 1e-7, then
// std::pow(10.0, -read), which it calls at run time (so computed here at run time as well:
// a constant-folded pow could round differently from the C library's).
class DecimalWeights {
  public:
    DecimalWeights() {
        const double table[] = {1.0, 0.1, 0.01, 0.001, 0.0001, 0.00001, 0.000001, 0.0000001};
        volatile double ten = 10.0;
        for (int i = 0; i < kSize; ++i) weight_[i] = i < 8 ? table[i] : std::pow(ten, -i);
    }
    double operator()(int read) const {
        return read < kSize ? weight_[read] : std::pow(10.0, -read);
    }

  private:
    static constexpr int kSize = 40;
    double weight_[kSize];
};

const DecimalWeights& decimal_weights() {
    static const DecimalWeights weights;
    return weights;
}

// A word [sign] digits [. digits] [(e|E) [sign] digits], ending at a blank or the line's end,
// read as tinyobjloader's tryParseDouble reads it. Exponents of more than four digits, and words
// of any other form (which tinyobjloader reads in ways of its own: "1x" as 1, "-" as the default
// value), are refused.
class NumberReader {
  public:
    NumberReader() : weights_(decimal_weights()) {}

    // Advances `p` past the word and stores its value; false for a word of another form.
    bool read(const char*& p, const char* end, float& out) const {
        const char* s = p;
        const bool negative = s < end && *s == '-';
        if (s < end && (*s == '+' || *s == '-')) ++s;
        double mantissa = 0.0;
        int digits = 0;
        for (; s < end && is_digit(*s); ++s, ++digits)
            mantissa = multiply_add(mantissa, 10.0, static_cast<double>(*s - '0'));
        if (s < end && *s == '.') {
            ++s;
            for (int read = 1; s < end && is_digit(*s); ++s, ++read, ++digits)
                mantissa = multiply_add(static_cast<double>(*s - '0'), weights_(read), mantissa);
        }
        if (digits == 0) return false;
        int exponent = 0;
        if (s < end && (*s == 'e' || *s == 'E')) {
            ++s;
            const bool exponent_negative = s < end && *s == '-';
            if (s < end && (*s == '+' || *s == '-')) ++s;
            int exponent_digits = 0;
            for (; s < end && is_digit(*s); ++s, ++exponent_digits) {
                if (exponent_digits == 4) return false;
                exponent = exponent * 10 + (*s - '0');
            }
            if (exponent_digits == 0) return false;
            if (exponent_negative) exponent = -exponent;
        }
        if (s < end && !is_blank(*s) && !is_line_end(*s)) return false;
        const double value =
            exponent != 0 ? std::ldexp(mantissa * std::pow(5.0, exponent), exponent) : mantissa;
        out = static_cast<float>(negative ? -value : value);
        p = s;
        return true;
    }

  private:
    const DecimalWeights& weights_;
};

// tinyobjloader's choice of diagonal for a quad: the shorter one, by squared lengths in floats.
bool split_along_02(const float* a, const float* b, const float* c, const float* d) {
    const auto squared = [](const float* from, const float* to) {
        const float x = to[0] - from[0], y = to[1] - from[1], z = to[2] - from[2];
        if constexpr (kFusedLikeTinyobj) return multiply_add(z, z, multiply_add(x, x, y * y));
        return x * x + y * y + z * z;
    };
    return squared(a, c) < squared(b, d);
}

// ---------------------------------------------------------------------------------------------
// Pass 1: one chunk.

enum Attribute { kPosition, kNormal, kTexcoord };

// A corner index written relative (negative): resolved against the chunk's own count, it still
// needs the count of the chunks before.
struct Fixup {
    std::uint32_t corner;
    Attribute attribute;
};

struct Statement {
    MaterialStatement statement;
    std::size_t triangles_before;  // the chunk's triangles before it
};

struct Chunk {
    std::string_view text;
    bool ok = true;
    std::exception_ptr
        failure;  // what a pass threw (std::bad_alloc), rethrown on the caller's thread
    std::vector<float> positions, colors, normals, texcoords;
    bool has_colors = false;
    std::vector<Corner> corners;            // 3 per triangle face, 4 per quad
    std::vector<std::uint8_t> quad;         // per face: 1 for a quad
    std::vector<std::uint32_t> quad_limit;  // per quad: the chunk's positions above it
    std::vector<Fixup> fixups;
    std::vector<Statement> statements;
    std::size_t triangles = 0;
};

class ChunkParser {
  public:
    explicit ChunkParser(Chunk& chunk)
        : chunk_(chunk), p_(chunk.text.data()), end_(p_ + chunk.text.size()) {}

    // False when the reference parser must read the file.
    bool parse() {
        reserve();
        while (p_ < end_ && chunk_.ok) {
            while (p_ < end_ && is_line_end(*p_)) ++p_;
            skip_blanks();
            if (p_ == end_) break;
            chunk_.ok = statement();
        }
        return chunk_.ok;
    }

  private:
    // Room for what the chunk's lines will add, counted by their first letters (an upper bound
    // but for files whose lines end in a lone "\r", which grow their arrays as they go), reserved
    // before anything is written so that it is first touched in huge pages (core/memory.h).
    void reserve() {
        std::size_t v = 0, vn = 0, vt = 0, f = 0;
        for (const char* p = p_; p < end_;) {
            while (p < end_ && is_blank(*p)) ++p;
            if (end_ - p >= 3) {
                v += p[0] == 'v' && is_blank(p[1]);
                vn += p[0] == 'v' && p[1] == 'n';
                vt += p[0] == 'v' && p[1] == 't';
                f += p[0] == 'f' && is_blank(p[1]);
            }
            const void* newline = std::memchr(p, '\n', static_cast<std::size_t>(end_ - p));
            p = newline ? static_cast<const char*>(newline) + 1 : end_;
        }
        reserve_for_writing(chunk_.positions, 3 * v);
        reserve_for_writing(chunk_.normals, 3 * vn);
        reserve_for_writing(chunk_.texcoords, 2 * vt);
        reserve_for_writing(chunk_.corners, 4 * f);
        reserve_for_writing(chunk_.quad, f);
    }

    void skip_blanks() {
        while (p_ < end_ && is_blank(*p_)) ++p_;
    }
    bool at_line_end() const { return p_ == end_ || is_line_end(*p_); }
    bool blank_at(std::size_t i) const { return p_ + i < end_ && is_blank(p_[i]); }
    bool keyword(std::string_view word) const {
        return static_cast<std::size_t>(end_ - p_) > word.size() &&
               std::string_view(p_, word.size()) == word && is_blank(p_[word.size()]);
    }
    std::string_view rest_of_line() {
        const char* start = p_;
        while (p_ < end_ && !is_line_end(*p_)) ++p_;
        return {start, static_cast<std::size_t>(p_ - start)};
    }

    // One line, from its first non-blank character; false when the reference parser must read
    // the file. The order of the tests is tinyobjloader's.
    bool statement() {
        const char c = *p_;
        if (c == '#') return rest_of_line(), true;
        if (c == 'v' && blank_at(1)) return p_ += 2, vertex();
        if (keyword("vn")) return p_ += 3, numbers(chunk_.normals, 3);
        if (keyword("vt")) return p_ += 3, texcoord();
        if (keyword("vw") || keyword("l") || keyword("p")) return false;
        if (c == 'f' && blank_at(1)) return p_ += 2, face();
        if (std::string_view(p_, std::min<std::size_t>(6, end_ - p_)) == "usemtl")
            return material_statement(MaterialStatement::Kind::usemtl, 6);
        if (keyword("mtllib")) return material_statement(MaterialStatement::Kind::mtllib, 7);
        if (c == 'g' && blank_at(1)) {
            // A "g" without a name is warned about, with its line.
            const char* name = p_ + 1;
            while (name < end_ && is_blank(*name)) ++name;
            if (name == end_ || is_line_end(*name)) return false;
        }
        return ignored_line(rest_of_line());
    }

    // A line whose content does not matter here ("o", "s", "g NAME", unknown statements), but
    // whose numbers the loader still checks, as it does every line's.
    static bool ignored_line(std::string_view line) {
        if (line.find('\0') != std::string_view::npos) return false;
        if (line.find_first_of("eE") == std::string_view::npos) return true;
        while (!line.empty()) {
            const std::size_t start = line.find_first_not_of(" \t");
            if (start == std::string_view::npos || line[start] == '#') return true;
            line.remove_prefix(start);
            const std::size_t end = std::min(line.find_first_of(" \t"), line.size());
            if (has_overflowing_exponent(line.substr(0, end))) return false;
            line.remove_prefix(end);
        }
        return true;
    }

    bool material_statement(MaterialStatement::Kind kind, std::size_t skip) {
        std::string_view line = rest_of_line();
        if (!ignored_line(line)) return false;
        chunk_.statements.push_back({{kind, line.substr(skip)}, chunk_.triangles});
        return true;
    }

    // `count` numbers and the end of the line, appended to `out`.
    bool numbers(std::vector<float>& out, int count) {
        for (int i = 0; i < count; ++i) {
            skip_blanks();
            float value;
            if (!reader_.read(p_, end_, value) || !std::isfinite(value)) return false;
            out.push_back(value);
        }
        skip_blanks();
        return at_line_end();
    }

    // "v x y z", "v x y z w" (w dropped) or "v x y z r g b".
    bool vertex() {
        float values[6];
        int count = 0;
        for (skip_blanks(); !at_line_end() && count < 6; skip_blanks())
            if (!reader_.read(p_, end_, values[count++]) || !std::isfinite(values[count - 1]))
                return false;
        if (!at_line_end() || count == 5 || count < 3) return false;
        chunk_.positions.insert(chunk_.positions.end(), values, values + 3);
        const bool color = count == 6;
        if (color && !chunk_.has_colors) {
            chunk_.has_colors = true;
            reserve_for_writing(chunk_.colors, chunk_.positions.capacity());
            chunk_.colors.assign(chunk_.positions.size() - 3, 1.0f);
        }
        if (chunk_.has_colors) {
            if (color)
                chunk_.colors.insert(chunk_.colors.end(), values + 3, values + 6);
            else
                chunk_.colors.insert(chunk_.colors.end(), 3, 1.0f);
        }
        return true;
    }

    // "vt u v" or "vt u v w" (w dropped).
    bool texcoord() {
        if (!numbers(chunk_.texcoords, 2)) {
            float w;
            if (at_line_end() || !reader_.read(p_, end_, w) || !std::isfinite(w)) return false;
            skip_blanks();
            if (!at_line_end()) return false;
        }
        return true;
    }

    // An index as atoi reads it, but only digits with an optional '-', never 0 and never beyond
    // an int; resolved as tinyobjloader resolves it, against the chunk's `count` so far (a
    // negative one is noted for the counts before the chunk).
    bool index(std::size_t count, Attribute attribute, int& out) {
        const bool negative = p_ < end_ && *p_ == '-';
        if (negative) ++p_;
        long long value = 0;
        int digits = 0;
        for (; p_ < end_ && is_digit(*p_); ++p_)
            if (++digits > 10 || (value = value * 10 + (*p_ - '0')) > INT32_MAX) return false;
        if (value == 0) return false;
        if (!negative) {
            out = static_cast<int>(value - 1);
            return true;
        }
        out = static_cast<int>(static_cast<long long>(count) - value);
        chunk_.fixups.push_back({static_cast<std::uint32_t>(chunk_.corners.size()), attribute});
        return true;
    }

    // "v", "v/t", "v//n" or "v/t/n", up to a blank or the line's end.
    bool corner(Corner& c) {
        c = {0, -1, -1};
        if (!index(chunk_.positions.size() / 3, kPosition, c.position)) return false;
        if (p_ < end_ && *p_ == '/') {
            ++p_;
            if (p_ < end_ && *p_ != '/' &&
                !index(chunk_.texcoords.size() / 2, kTexcoord, c.texcoord))
                return false;
            if (p_ < end_ && *p_ == '/') {
                ++p_;
                if (!index(chunk_.normals.size() / 3, kNormal, c.normal)) return false;
            }
        }
        return p_ == end_ || is_blank(*p_) || is_line_end(*p_);
    }

    bool face() {
        const std::size_t first = chunk_.corners.size();
        skip_blanks();
        while (!at_line_end()) {
            if (chunk_.corners.size() - first == 4) return false;  // ear clipping: the reference
            Corner c;
            if (!corner(c)) return false;
            chunk_.corners.push_back(c);
            skip_blanks();
        }
        const std::size_t count = chunk_.corners.size() - first;
        if (count < 3) return false;
        chunk_.quad.push_back(count == 4);
        if (count == 4)
            chunk_.quad_limit.push_back(static_cast<std::uint32_t>(chunk_.positions.size() / 3));
        chunk_.triangles += count - 2;
        return true;
    }

    Chunk& chunk_;
    const char* p_;
    const char* end_;
    NumberReader reader_;
};

// Chunks of about `bytes` each, every one starting at a line's start (after a "\n" or "\r").
std::vector<Chunk> cut(std::string_view text, std::size_t bytes) {
    std::vector<Chunk> chunks;
    std::size_t start = 0;
    while (start < text.size()) {
        std::size_t end = std::min(text.size(), start + bytes);
        while (end < text.size() && !is_line_end(text[end - 1])) ++end;
        chunks.emplace_back().text = text.substr(start, end - start);
        start = end;
    }
    return chunks;
}

// ---------------------------------------------------------------------------------------------
// Pass 2: the material of each run of faces, and the runs' places in the groups.

struct Run {
    std::size_t first_triangle, last_triangle;  // in the chunk
    std::size_t group, offset;                  // where its triangles go
};

struct Layout {
    std::vector<std::vector<Run>> runs;  // per chunk
    std::vector<int> group_materials;
    std::vector<std::size_t> group_sizes;
};

Layout lay_out(const std::vector<Chunk>& chunks, const MaterialStatements& materials) {
    Layout layout;
    layout.runs.resize(chunks.size());
    std::map<int, std::size_t> group_of_material;
    int material = -1;
    for (std::size_t c = 0; c < chunks.size(); ++c) {
        std::size_t from = 0;
        const auto run_to = [&](std::size_t to) {
            if (to == from) return;
            auto [it, added] = group_of_material.try_emplace(material, layout.group_sizes.size());
            if (added) {
                layout.group_materials.push_back(material);
                layout.group_sizes.push_back(0);
            }
            layout.runs[c].push_back({from, to, it->second, layout.group_sizes[it->second]});
            layout.group_sizes[it->second] += to - from;
            from = to;
        };
        for (const Statement& s : chunks[c].statements) {
            run_to(s.triangles_before);
            material = materials(s.statement);
        }
        run_to(chunks[c].triangles);
    }
    return layout;
}

// ---------------------------------------------------------------------------------------------
// Pass 3: one chunk's indices checked and its triangles and numbers put in place.

struct Counts {
    std::size_t positions = 0, normals = 0, texcoords = 0;
};

class ChunkStitcher {
  public:
    ChunkStitcher(Chunk& chunk, const Counts& before, const Counts& total, Geometry& out)
        : chunk_(chunk), before_(before), total_(total), out_(out) {}

    void copy_numbers() {
        copy(chunk_.positions, out_.positions, 3 * before_.positions);
        copy(chunk_.normals, out_.normals, 3 * before_.normals);
        copy(chunk_.texcoords, out_.texcoords, 2 * before_.texcoords);
        if (!out_.colors.empty() && chunk_.has_colors)
            copy(chunk_.colors, out_.colors, 3 * before_.positions);
        // Freed at once, which lowers the peak for big files by their size.
        for (std::vector<float>* v :
             {&chunk_.positions, &chunk_.normals, &chunk_.texcoords, &chunk_.colors})
            std::vector<float>().swap(*v);
    }

    bool stitch(const std::vector<Run>& runs) {
        if (!resolve_relative() || !in_range()) return false;
        std::size_t face = 0, corner = 0, quad = 0, triangle = 0;
        for (const Run& run : runs) {
            Triangle* to = out_.groups[run.group].triangles.data() + run.offset;
            while (triangle < run.last_triangle) {
                const Corner* c = chunk_.corners.data() + corner;
                if (!chunk_.quad[face++]) {
                    *to++ = {c[0], c[1], c[2]};
                    corner += 3;
                    triangle += 1;
                    continue;
                }
                if (!quad_known(c, chunk_.quad_limit[quad++])) return false;
                const auto at = [&](int k) { return out_.positions.data() + 3 * c[k].position; };
                if (split_along_02(at(0), at(1), at(2), at(3))) {
                    *to++ = {c[0], c[1], c[2]};
                    *to++ = {c[0], c[2], c[3]};
                } else {
                    *to++ = {c[0], c[1], c[3]};
                    *to++ = {c[1], c[2], c[3]};
                }
                corner += 4;
                triangle += 2;
            }
        }
        return true;
    }

  private:
    static void copy(const std::vector<float>& from, std::vector<float>& to, std::size_t at) {
        std::copy(from.begin(), from.end(), to.begin() + static_cast<std::ptrdiff_t>(at));
    }

    // A relative index that reaches before the file's first element is the reference's error
    // (and one resolving to -1 would read as "none" there).
    bool resolve_relative() {
        for (const Fixup& f : chunk_.fixups) {
            Corner& c = chunk_.corners[f.corner];
            int& index = f.attribute == kPosition ? c.position
                         : f.attribute == kNormal ? c.normal
                                                  : c.texcoord;
            const std::size_t shift = f.attribute == kPosition ? before_.positions
                                      : f.attribute == kNormal ? before_.normals
                                                               : before_.texcoords;
            const long long resolved =
                static_cast<long long>(index) + static_cast<long long>(shift);
            if (resolved < 0 || resolved > INT32_MAX) return false;
            index = static_cast<int>(resolved);
        }
        return true;
    }

    bool in_range() const {
        const auto below = [](int index, std::size_t count) {
            return static_cast<std::size_t>(index) < count;
        };
        for (const Corner& c : chunk_.corners)
            if (!below(c.position, total_.positions) ||
                (c.normal >= 0 && !below(c.normal, total_.normals)) ||
                (c.texcoord >= 0 && !below(c.texcoord, total_.texcoords)))
                return false;
        return true;
    }

    // tinyobjloader drops a quad whose positions it does not have yet when it stores the face
    // (at the next g, o, usemtl or the end); only quads whose positions come before them are
    // certain to be kept.
    bool quad_known(const Corner* c, std::uint32_t chunk_positions_above) const {
        const std::size_t above = before_.positions + chunk_positions_above;
        for (int k = 0; k < 4; ++k)
            if (static_cast<std::size_t>(c[k].position) >= above) return false;
        return true;
    }

    Chunk& chunk_;
    Counts before_, total_;
    Geometry& out_;
};

std::size_t chunk_size(std::size_t text_bytes, const FastParseOptions& options) {
    // Below a few MiB threads cost more than they save; above, a few chunks per thread even out
    // the threads' loads. At most 256 MiB, so that a chunk's counts and corners (a line has at
    // least two bytes, a corner takes two) always fit the 32-bit numbers Chunk keeps them in.
    constexpr std::size_t kMinimum = std::size_t(4) << 20;
    constexpr std::size_t kMaximum = std::size_t(256) << 20;
    if (options.chunk_bytes > 0) return std::min(options.chunk_bytes, kMaximum);
    const std::size_t pieces = static_cast<std::size_t>(std::max(1, options.threads)) * 4;
    return std::clamp(text_bytes / pieces + 1, kMinimum, kMaximum);
}

Counts counts_of(const Chunk& chunk) {
    return {chunk.positions.size() / 3, chunk.normals.size() / 3, chunk.texcoords.size() / 2};
}

}  // namespace

bool has_overflowing_exponent(std::string_view word) {
    const auto digit = [&](std::size_t i) { return i < word.size() && is_digit(word[i]); };
    const auto sign = [&](std::size_t i) {
        return i < word.size() && (word[i] == '+' || word[i] == '-');
    };
    std::size_t i = sign(0) ? 1 : 0;
    const std::size_t start = i;
    while (digit(i)) ++i;
    if (i < word.size() && word[i] == '.')
        for (++i; digit(i);) ++i;
    if (i == start || i >= word.size() || (word[i] != 'e' && word[i] != 'E')) return false;
    i = sign(i + 1) ? i + 2 : i + 1;
    while (i < word.size() && word[i] == '0') ++i;
    std::size_t significant = 0;
    for (; digit(i); ++i) ++significant;
    return significant >= 10;
}

std::optional<Geometry> parse_geometry(std::string_view text, const MaterialStatements& materials,
                                       const FastParseOptions& options) {
    if (!kKnownToMatch) return std::nullopt;
    std::vector<Chunk> chunks = cut(text, chunk_size(text.size(), options));
    const std::size_t threads =
        std::min<std::size_t>(static_cast<std::size_t>(std::max(1, options.threads)),
                              std::max<std::size_t>(1, chunks.size()));
    ThreadPool pool(static_cast<int>(threads));
    // Runs `pass` on every chunk; false when one gave up. The pool's tasks must not throw, so
    // what one throws is carried over to this thread.
    const auto each_chunk = [&](const auto& pass) {
        pool.parallel_for(chunks.size(), [&](std::size_t c) {
            try {
                if (!pass(c)) chunks[c].ok = false;
            } catch (...) {
                chunks[c].failure = std::current_exception();
                chunks[c].ok = false;
            }
        });
        for (const Chunk& chunk : chunks)
            if (chunk.failure) std::rethrow_exception(chunk.failure);
        return std::all_of(chunks.begin(), chunks.end(), [](const Chunk& c) { return c.ok; });
    };
    if (!each_chunk([&](std::size_t c) { return ChunkParser(chunks[c]).parse(); }))
        return std::nullopt;

    const Layout layout = lay_out(chunks, materials);
    std::vector<Counts> before(chunks.size());
    Counts total;
    bool colors = false;
    for (std::size_t c = 0; c < chunks.size(); ++c) {
        before[c] = total;
        const Counts n = counts_of(chunks[c]);
        total.positions += n.positions;
        total.normals += n.normals;
        total.texcoords += n.texcoords;
        colors = colors || chunks[c].has_colors;
    }
    // Indices are ints, as tinyobjloader's are.
    if (std::max({total.positions, total.normals, total.texcoords}) >
        static_cast<std::size_t>(INT32_MAX))
        return std::nullopt;

    Geometry out;
    resize_for_writing(out.positions, 3 * total.positions);
    resize_for_writing(out.normals, 3 * total.normals);
    resize_for_writing(out.texcoords, 2 * total.texcoords);
    if (colors) {
        reserve_for_writing(out.colors, 3 * total.positions);
        out.colors.assign(3 * total.positions, 1.0f);
    }
    for (std::size_t g = 0; g < layout.group_sizes.size(); ++g) {
        out.groups.push_back({layout.group_materials[g], {}});
        resize_for_writing(out.groups.back().triangles, layout.group_sizes[g]);
    }
    const auto stitcher = [&](std::size_t c) {
        return ChunkStitcher(chunks[c], before[c], total, out);
    };
    each_chunk([&](std::size_t c) { return stitcher(c).copy_numbers(), true; });
    // After every chunk's numbers: a quad may use positions of another chunk.
    if (!each_chunk([&](std::size_t c) { return stitcher(c).stitch(layout.runs[c]); }))
        return std::nullopt;
    return out;
}

}  // namespace baryon::scene::obj
