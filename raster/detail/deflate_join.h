// Independently compressed DEFLATE streams joined into one, so that the bands of a PNG can be
// compressed on every core and still form the single zlib stream that PNG requires (the way
// pigz joins its blocks). libdeflate compresses a buffer whole and ends it with a final block,
// at a bit position it does not report; the walker below finds that block by reading the
// stream's block structure (Huffman tables and symbols, RFC 1951), without producing any output,
// and the join then clears the block's final bit and closes the band with an empty stored block,
// which ends on a byte boundary where the next band's stream begins.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace baryon::raster::detail {

// Where a raw DEFLATE stream's final block starts (its header's first bit, the BFINAL bit) and
// where it ends (one past its end-of-block code), in bits from the stream's first byte, whose
// lowest bit is bit 0.
struct FinalBlock {
    std::size_t header_bit = 0;
    std::size_t end_bit = 0;
};

// Walks `stream` block by block to its final block. False when it is not valid DEFLATE up to
// there (a reserved block type, a code that no table has, a stored block's length check, or
// the data running out): the caller then does not join it.
bool find_final_block(std::span<const std::uint8_t> stream, FinalBlock& out);

// Appends `stream` to `out` as a stream that goes on: its final block (`final`) made non-final,
// the bits after its end cleared, and an empty stored block after it, so that the bytes appended
// next are read as the following block.
void append_continued(std::vector<std::uint8_t>& out, std::span<const std::uint8_t> stream,
                      const FinalBlock& final);

}  // namespace baryon::raster::detail
