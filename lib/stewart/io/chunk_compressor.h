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
// Where the speed comes from (callgrind, one 8 s step run, every sample
// kept): HDF5's own pipeline at level 4 spent 70k instructions a sample in
// zlib, a third of the whole closed loop. Shuffled float64 has two kinds of
// byte planes: the sign/exponent/high-mantissa planes, which compress, and
// the low-mantissa planes, near noise, on which deflate spends ~100
// instructions a byte to save a few per cent. So a plane whose order-0
// entropy is above 90 % of 8 bits a byte is stored (deflate level 0, a
// copy inside the zlib stream) and the others are deflated at level 1.
// On that run: 2.30 → 1.93 G instructions for the whole process (the trace
// alone 619 → 243 M), for a file 3 % larger than level 4's (3.54 MB against
// 3.44 MB; uncompressed 4.9 MB).
#pragma once

#include <cstddef>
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
  /// deflated.
  double stored_entropy_fraction = 0.90;
  /// Threads compressing the chunks of one run: 1, the run's own thread
  /// (the only value implemented; a sweep's runs compress in parallel).
  int threads = 1;
};

/// The settings of every trace file written.
inline constexpr ChunkSettings kTraceChunks{};

/// Whether a byte plane is worth deflating: its order-0 entropy, estimated
/// from every 4th byte of planes of 4096 bytes and more (at least 1024
/// samples of 256 values: the estimate of noise stays above 97 % of 8 bits),
/// is below `stored_entropy_fraction` of 8 bits a byte. Planes under 256
/// bytes always are.
bool PlaneWorthDeflating(const unsigned char* bytes, std::size_t size,
                         double stored_entropy_fraction);

/// Compresses chunks of float64 the way HDF5's shuffle (when
/// settings.shuffle) + deflate filters would read them back. Keeps one zlib
/// stream and one scratch buffer from chunk to chunk (RAII).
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

 private:
  struct Stream;  // the zlib stream (zlib.h stays in the .cc)
  ChunkSettings settings_;
  std::unique_ptr<Stream> stream_;
  std::vector<unsigned char> shuffled_;
};

}  // namespace stewart::io_detail
