// Internal to lib/stewart/io/: the compression of a trace's chunks, and its
// parameters in one place (kTraceChunks).
//
// Chunks are shuffled and deflated here, by the thread of the run, outside
// the HDF5 mutex, and handed to HDF5 already filtered (H5Dwrite_chunk), so
// that the runs of a sweep compress in parallel. They are what HDF5's own
// shuffle + deflate pipeline reads back: the shuffle filter groups byte j of
// every element together (byte j·n + i of the output is byte j of element
// i), and the deflate filter inflates any zlib stream. The file stores IEEE
// little-endian float64, which must be the in-memory double for the bytes
// to be copied as they are.
//
// Chunks are compressed at the cost of the byte planes that pay for it.
// Shuffled float64 has two kinds of byte planes: the sign, exponent and
// high-mantissa planes, which compress well, and the low-mantissa planes,
// near noise, on which deflate spends the most time a byte for a few per
// cent. So a plane whose order-0 entropy is at least a fraction of 8 bits a
// byte is stored (stored blocks written here, one copy), and every other
// plane is deflated at level 1 by zlib, each from a reset of one raw
// deflate stream ended on a byte boundary (a sync flush; the last plane
// ends the final block). The zlib header and the Adler-32 trailer (zlib's
// adler32) are written here around them: one standard zlib stream (RFC
// 1950), which any inflate reads. A run's last chunk is judged by its data
// alone: the zero padding past the run's rows would pull a noisy plane's
// entropy under the threshold; a stored plane's padding is deflated after
// it (a few bytes).
//
// Why this and not a kept library (libdeflate writing the whole shuffled
// chunk's zlib stream, or HDF5's own shuffle and deflate filters, which
// deflate the noisy planes too), and the measurements behind the fraction,
// the level, the window and hash sizes and the chunk's rows:
// doc/benchmarks.md, "The trace's chunk compression".
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

namespace stewart::io_detail {

/// How the datasets of a run are chunked and compressed. Changing a value
/// changes the bytes of every trace written (not what they decode to).
struct ChunkSettings {
  /// Byte-shuffle each chunk (HDF5's shuffle filter) before deflating it.
  bool shuffle = true;
  /// zlib level of the byte planes worth deflating (1 … 9), and the level
  /// HDF5's deflate filter is described with.
  int deflate_level = 1;
  /// Rows per chunk and per buffered flush (fewer when a whole run is
  /// shorter).
  std::size_t chunk_rows = 1024;
  /// A byte plane (all of a chunk without shuffle) whose order-0 entropy is
  /// at least this fraction of 8 bits a byte is stored (level 0), not
  /// deflated: a plane must promise to shrink by 30 % to be worth deflate's
  /// time.
  double stored_entropy_fraction = 0.70;
  /// zlib's window (2^window_bits bytes, 8 … 15) and hash size (memLevel,
  /// 2^(mem_level + 7) heads): a 16 KiB window, whose buffer (twice the
  /// window) holds a whole plane of a chunk (1024 rows × up to 18 columns),
  /// so that zlib never slides it (rewriting every hash head and chain
  /// link), and 8192 heads, not zlib's 32 KiB and 32768: the rows repeat
  /// within a few hundred bytes, so the file does not grow. The
  /// stream stays a standard zlib stream, which any inflate (HDF5's deflate
  /// filter) reads.
  int window_bits = 14;
  int mem_level = 6;
};

/// The settings of every trace file written.
inline constexpr ChunkSettings kTraceChunks{};

/// Half the children of a node of a trace dataset's chunk index (HDF5
/// 1.8's version-1 B-tree, the file-creation property istore_k), whose
/// nodes are allocated whole. HDF5's default of 32 allocates some 2.5 KiB a
/// dataset, more than half of the file of a sweep of short runs; with 8
/// (16 children) a node is some 700 bytes, one node indexes a run of up to
/// 16 chunks (16 384 rows), two levels 256 chunks (262 s at 1 ms), three
/// 4096.
inline constexpr unsigned kChunkIndexHalfWidth = 8;

/// The order-0 entropy, in bits a byte, of every byte of a plane under 4096
/// bytes and of every 4th byte of a larger one (at least 1024 samples of
/// 256 values: the estimate of noise stays above 97 % of 8 bits). 0 for an
/// empty plane.
double PlaneEntropyBits(const unsigned char* bytes, std::size_t size);

/// Planes of fewer bytes are stored: deflating one costs a fixed part (the
/// reset of the stream's hash heads and the three Huffman trees of its
/// block, as much as deflating a few kilobytes)
/// to save at most the plane's own few dozen bytes. A plane holds one byte
/// of each value of a chunk (rows × columns), so only short runs have such
/// planes (t's, one column, in a run of under 64 samples), and the last
/// chunk of a run that fills only a few of its rows.
inline constexpr std::size_t kSmallestDeflatedPlane = 64;

/// Whether a byte plane is worth deflating: it has kSmallestDeflatedPlane
/// bytes or more and its PlaneEntropyBits are below
/// `stored_entropy_fraction` of 8 bits a byte. Planes from
/// kSmallestDeflatedPlane to 255 bytes always are (no statistics).
bool PlaneWorthDeflating(const unsigned char* bytes, std::size_t size,
                         double stored_entropy_fraction);

/// HDF5's shuffle of `count` doubles: byte j of element i to byte
/// j·count + i of `shuffled` (count·8 bytes), by 8×8 byte transposes in
/// 64-bit words (plain C++).
void ShuffleBytes(const double* values, std::size_t count, unsigned char* shuffled);

/// The most bytes ChunkCompressor::Compress writes for a chunk of `count`
/// doubles of which the first `filled` are data and the rest padding
/// (zeros), with `settings`. Each byte plane of data is stored, in blocks of
/// at most 65535 bytes with a 5-byte header (always under
/// kSmallestDeflatedPlane bytes of data, its padding then deflated apart),
/// or deflated, which costs no more
/// than storing plus a block header (zlib emits a block stored when that is
/// smaller; a dynamic block's header is bounded by 128 bytes here) for each
/// of zlib's blocks of at most 2^(mem_level + 6) symbols; padding is
/// deflated (runs of zeros: under 2 bytes a 258-byte match), the block
/// where data and padding meet costing at most 9/8 of its data (fixed
/// codes); then the sync flush ending a plane, the zlib header, the final
/// block and the Adler-32 trailer.
std::size_t CompressedChunkBound(std::size_t count, std::size_t filled,
                                 const ChunkSettings& settings);

/// Compresses chunks of float64 the way HDF5's shuffle (when
/// settings.shuffle) + deflate filters would read them back: a zlib stream
/// (RFC 1950) of stored blocks written here and deflated planes, each from
/// a reset of one raw zlib deflate stream. Keeps that stream and one scratch
/// buffer from chunk to chunk (RAII), sized by the largest chunk so far.
class ChunkCompressor {
 public:
  explicit ChunkCompressor(const ChunkSettings& settings);
  ~ChunkCompressor();
  ChunkCompressor(const ChunkCompressor&) = delete;
  ChunkCompressor& operator=(const ChunkCompressor&) = delete;

  /// Shuffles and deflates `count` doubles from `values` into `out` (resized
  /// to the compressed size). Throws std::bad_alloc when zlib runs out of
  /// memory.
  void Compress(const double* values, std::size_t count, std::vector<unsigned char>* out);
  /// The same, for a chunk whose first `filled` values (≤ count) are data
  /// and the rest padding (a run's last chunk, zero-filled to the chunk's
  /// rows): each plane is stored or deflated by the entropy of its data
  /// alone, and the padding of a stored plane is deflated after it. Any
  /// values decode the same; zeros past `filled` take a few bytes. Throws
  /// std::invalid_argument if filled > count.
  void Compress(const double* values, std::size_t count, std::size_t filled,
                std::vector<unsigned char>* out);

 private:
  struct Stream;  // the zlib stream (zlib.h stays in the .cc)
  ChunkSettings settings_;
  std::unique_ptr<Stream> stream_;
  std::vector<unsigned char> shuffled_;  // the byte planes
};

}  // namespace stewart::io_detail
