#include "raster/detail/deflate_join.h"

#include <algorithm>
#include <bit>
#include <cstring>

namespace baryon::raster::detail {

namespace {

constexpr int kMaxCodeLength = 15;
// Codes up to this long are decoded by one table lookup, longer ones bit by bit.
constexpr int kFastBits = 10;

// The extra bits after each length code (257..285) and distance code (0..29).
constexpr std::uint8_t kLengthExtra[29] = {0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2,
                                           2, 3, 3, 3, 3, 4, 4, 4, 4, 5, 5, 5, 5, 0};
constexpr std::uint8_t kDistanceExtra[30] = {0, 0, 0, 0, 1, 1, 2, 2,  3,  3,  4,  4,  5,  5,  6,
                                             6, 7, 7, 8, 8, 9, 9, 10, 10, 11, 11, 12, 12, 13, 13};
// The order in which a dynamic block lists the lengths of the code-length code.
constexpr std::uint8_t kCodeLengthOrder[19] = {16, 17, 18, 0, 8,  7, 9,  6, 10, 5,
                                               11, 4,  12, 3, 13, 2, 14, 1, 15};

// The stream's bits, lowest bit of each byte first; reading past the end gives zeros and sets
// overrun(), which the walker checks before it trusts a result.
class Bits {
  public:
    explicit Bits(std::span<const std::uint8_t> data) : data_(data) {}

    // The next 32 bits.
    std::uint32_t peek() const {
        const std::size_t byte = position_ >> 3;
        std::uint64_t word = 0;
        if (std::endian::native == std::endian::little && byte + 8 <= data_.size()) {
            std::memcpy(&word, data_.data() + byte, 8);
        } else {
            const std::size_t end = std::min(data_.size(), byte + 8);
            for (std::size_t i = byte; i < end; ++i)
                word |= std::uint64_t{data_[i]} << (8 * (i - byte));
        }
        return std::uint32_t(word >> (position_ & 7));
    }
    // The next n bits (n <= 16) as a number, the first bit lowest.
    std::uint32_t take(int n) {
        const std::uint32_t v = peek() & ((std::uint32_t{1} << n) - 1);
        position_ += std::size_t(n);
        return v;
    }
    void skip(std::size_t n) { position_ += n; }
    void align() { position_ = (position_ + 7) & ~std::size_t{7}; }
    std::size_t position() const { return position_; }
    bool overrun() const { return position_ > 8 * data_.size(); }

  private:
    std::span<const std::uint8_t> data_;
    std::size_t position_ = 0;
};

// A canonical Huffman code (RFC 1951, 3.2.2) from its code lengths, for decoding.
class Huffman {
  public:
    // False when the lengths over-subscribe the code (more codes than a prefix code can have);
    // an incomplete code is allowed, as DEFLATE allows it for a single distance code.
    bool build(const std::uint8_t* lengths, int n) {
        std::fill(std::begin(count_), std::end(count_), std::uint16_t{0});
        for (int s = 0; s < n; ++s) ++count_[lengths[s]];
        count_[0] = 0;
        int left = 1;
        for (int len = 1; len <= kMaxCodeLength; ++len) {
            left = 2 * left - count_[len];
            if (left < 0) return false;
        }
        std::uint16_t offset[kMaxCodeLength + 2] = {};
        for (int len = 1; len <= kMaxCodeLength; ++len)
            offset[len + 1] = std::uint16_t(offset[len] + count_[len]);
        std::uint32_t next_code[kMaxCodeLength + 1] = {};
        for (int len = 1; len <= kMaxCodeLength; ++len)
            next_code[len] = (next_code[len - 1] + count_[len - 1]) << 1;
        std::fill(std::begin(fast_), std::end(fast_), Fast{});
        for (int s = 0; s < n; ++s) {
            const int len = lengths[s];
            if (len == 0) continue;
            symbol_[offset[len]++] = std::uint16_t(s);
            const std::uint32_t code = next_code[len]++;
            if (len > kFastBits) continue;
            // The stream holds a code's bits first bit first: the table is indexed by the code
            // reversed, and every entry whose low bits are that holds the symbol.
            std::uint32_t reversed = 0;
            for (int i = 0; i < len; ++i) reversed |= ((code >> i) & 1u) << (len - 1 - i);
            for (std::uint32_t i = reversed; i < (1u << kFastBits); i += 1u << len)
                fast_[i] = Fast{std::uint16_t(s), std::uint8_t(len)};
        }
        return true;
    }

    // The next symbol, or -1 when the bits are no code of this table.
    int decode(Bits& bits) const {
        const std::uint32_t next = bits.peek();
        const Fast f = fast_[next & ((1u << kFastBits) - 1)];
        if (f.length != 0) {
            bits.skip(f.length);
            return f.symbol;
        }
        // Longer codes: canonical decoding one bit at a time; the codes of each length are
        // consecutive numbers, starting where those of the length before ended, doubled.
        int code = 0, first = 0, index = 0;
        for (int len = 1; len <= kMaxCodeLength; ++len) {
            code |= int((next >> (len - 1)) & 1u);
            const int count = count_[len];
            if (code - first < count) {
                bits.skip(std::size_t(len));
                return symbol_[index + code - first];
            }
            index += count;
            first = (first + count) << 1;
            code <<= 1;
        }
        return -1;
    }

  private:
    struct Fast {
        std::uint16_t symbol = 0;
        std::uint8_t length = 0;  // 0: no code this short starts with these bits
    };
    std::uint16_t count_[kMaxCodeLength + 1]{};
    std::uint16_t symbol_[288]{};
    Fast fast_[1u << kFastBits]{};
};

// The symbols of one compressed block, up to and including its end-of-block code.
bool walk_symbols(Bits& bits, const Huffman& literals, const Huffman& distances) {
    for (;;) {
        const int symbol = literals.decode(bits);
        if (symbol < 0 || bits.overrun()) return false;
        if (symbol < 256) continue;
        if (symbol == 256) return true;
        const int length = symbol - 257;
        if (length >= 29) return false;
        bits.skip(kLengthExtra[length]);
        const int distance = distances.decode(bits);
        if (distance < 0 || distance >= 30) return false;
        bits.skip(kDistanceExtra[distance]);
    }
}

void fixed_codes(Huffman& literals, Huffman& distances) {
    std::uint8_t lengths[288];
    std::fill(lengths, lengths + 144, std::uint8_t{8});
    std::fill(lengths + 144, lengths + 256, std::uint8_t{9});
    std::fill(lengths + 256, lengths + 280, std::uint8_t{7});
    std::fill(lengths + 280, lengths + 288, std::uint8_t{8});
    literals.build(lengths, 288);
    std::fill(lengths, lengths + 30, std::uint8_t{5});
    distances.build(lengths, 30);
}

// A dynamic block's code tables (RFC 1951, 3.2.7).
bool dynamic_codes(Bits& bits, Huffman& literals, Huffman& distances) {
    const int literal_count = int(bits.take(5)) + 257;
    const int distance_count = int(bits.take(5)) + 1;
    const int code_length_count = int(bits.take(4)) + 4;
    if (literal_count > 286 || distance_count > 30) return false;
    std::uint8_t code_lengths[19] = {};
    for (int i = 0; i < code_length_count; ++i)
        code_lengths[kCodeLengthOrder[i]] = std::uint8_t(bits.take(3));
    Huffman code_length_code;
    if (!code_length_code.build(code_lengths, 19)) return false;
    std::uint8_t lengths[286 + 30] = {};
    const int total = literal_count + distance_count;
    for (int i = 0; i < total;) {
        const int symbol = code_length_code.decode(bits);
        if (symbol < 0 || bits.overrun()) return false;
        if (symbol < 16) {
            lengths[i++] = std::uint8_t(symbol);
            continue;
        }
        std::uint8_t value = 0;
        int repeat = 0;
        if (symbol == 16) {
            if (i == 0) return false;
            value = lengths[i - 1];
            repeat = 3 + int(bits.take(2));
        } else if (symbol == 17) {
            repeat = 3 + int(bits.take(3));
        } else {
            repeat = 11 + int(bits.take(7));
        }
        if (i + repeat > total) return false;
        std::fill_n(lengths + i, repeat, value);
        i += repeat;
    }
    if (lengths[256] == 0) return false;  // a block must be able to end
    return literals.build(lengths, literal_count) &&
           distances.build(lengths + literal_count, distance_count);
}

}  // namespace

bool find_final_block(std::span<const std::uint8_t> stream, FinalBlock& out) {
    Bits bits(stream);
    Huffman literals, distances;
    for (;;) {
        const std::size_t header = bits.position();
        const bool final = bits.take(1) != 0;
        const std::uint32_t type = bits.take(2);
        if (type == 0) {
            bits.align();
            const std::uint32_t length = bits.take(16), check = bits.take(16);
            if ((length ^ 0xffffu) != check) return false;
            bits.skip(8 * std::size_t(length));
        } else if (type == 1) {
            fixed_codes(literals, distances);
            if (!walk_symbols(bits, literals, distances)) return false;
        } else if (type == 2) {
            if (!dynamic_codes(bits, literals, distances) ||
                !walk_symbols(bits, literals, distances))
                return false;
        } else {
            return false;
        }
        if (bits.overrun()) return false;
        if (final) {
            out = FinalBlock{header, bits.position()};
            return true;
        }
    }
}

void append_continued(std::vector<std::uint8_t>& out, std::span<const std::uint8_t> stream,
                      const FinalBlock& final) {
    const std::size_t start = out.size();
    out.insert(out.end(), stream.begin(), stream.begin() + std::ptrdiff_t((final.end_bit + 7) / 8));
    out[start + final.header_bit / 8] &= std::uint8_t(~(1u << (final.header_bit % 8)));
    const int used = int(final.end_bit % 8);  // bits of the last byte in the block; 0: all
    if (used != 0) out.back() &= std::uint8_t((1u << used) - 1);
    // The stored block's header is three zero bits (not final, stored): in the last byte's free
    // bits, or in a byte of its own when fewer than three are free; then, from the next byte
    // boundary, its length 0 and the length's complement.
    if (used == 0 || 8 - used < 3) out.push_back(0);
    for (const std::uint8_t b : {0x00, 0x00, 0xff, 0xff}) out.push_back(b);
}

}  // namespace baryon::raster::detail
