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
// Where the speed comes from (callgrind, one 8 s step run with feedforward,
// every sample kept, plant.method adams: 8001 samples). HDF5's own pipeline
// at level 4 spent 70 k instructions a sample in zlib. Shuffled float64 has
// two kinds of byte planes: the sign/exponent/high-mantissa planes, which
// compress, and the low-mantissa planes, near noise, on which deflate spends
// ~100 instructions a byte to save a few per cent. So a plane whose order-0
// entropy is above a fraction of 8 bits a byte is stored (deflate level 0, a
// copy inside the zlib stream) and the others are deflated at level 1 (with
// the fraction 0.90, against HDF5's pipeline: the whole process 2.30 → 1.93
// G instructions, BDF, for a file 3 % larger than level 4's).
//
// That fraction was 0.90, then 0.80 (issue #16: the trace at most 15 % of
// a traced run). Per sample: the whole process 215.1 k → 206.8 k
// instructions, the trace (traced − untraced process) 36.6 k → 28.2 k, of
// which zlib's deflate 23.9 k → 16.7 k; the trace's share of the run 17.0 %
// → 13.7 % in instructions (11.2 % with BDF), about 19 % → 15 % in CPU time
// (median over interleaved runs on a loaded machine; ±3 points). The
// entropy estimate went from 2.5 k to 1.5 k by the same arithmetic on two
// interleaved histograms and a log2 table (the same decisions, the same
// bytes). Files: that run 3.60 → 3.80 MB (+5.3 %; uncompressed 5.5 MB),
// experiments/step.yaml 6.89 → 7.27 MB, the seven experiments 68.9 → 72.2
// MB (+4.8 %).
//
// Measured and not taken (the same run: the trace's instructions a sample,
// its chunks compressed alone plus the rest of the trace, 7.2 k; the file):
// Z_RLE 41.0 k, 4.04 MB and Z_HUFFMAN_ONLY 45.5 k, 4.19 MB for the
// deflated planes (more instructions than level 1's matches on these
// planes, which repeat from row to row; Z_RLE ~12 % less time); level 2
// 35.8 k, 3.60 MB, level 4 43.7 k, level 6 49.2 k for 1 % smaller files;
// fractions 0.85: 29.8 k, 3.76 MB, 0.75: 27.4 k, 3.84 MB, 0: 14.9 k, 5.57
// MB; 2048 or 4096 rows a chunk: 27.9 k or 25.1 k at 3.73 or 3.75 MB on
// this run, but over the seven experiments (69.0 / 68.8 MB) 10–20 % more
// instructions and ~50 % more time than 0.80 at 1024 rows; zlib memLevel 6
// and deflateTune: within 3 %. A second, compressing thread (threads 2)
// would take the 21 k of compression off the run's thread, so off a --jobs 1
// run's wall time on an idle core, but not off the process's CPU time: not
// implemented.
//
// zlib's window and hash (issue #16; the same run; ChunkCompressor::Compress
// a sample: the file): windowBits 15 / memLevel 8 (zlib's default) 21.2 k:
// 3.797 MB; 15/6 20.6 k; 14/6 19.0 k; 13/6 17.2 k; 13/5 16.8 k; 12/6 17.9
// k; 12/5 16.5 k: 3.794 MB (taken); 12/4 17.4 k: 3.802 MB; 11/5 17.7 k;
// 11/8 41.7 k; 9/8 124 k. zlib slides its window (rewriting every hash head
// and chain link) each window's worth of input, and clears the hash heads
// at every deflateReset and every switch back from a stored plane: a small
// window with a hash to match costs the least, and the rows repeat within a
// few hundred bytes, so the file does not grow.
//
// The shuffle by SSE2 unpacks of 16 elements (8×8 byte transposes in
// 64-bit words for a remaining 8) and its buffer grown once, not resized
// (zero-filled) per chunk (issue #16; the same run, the same bytes):
// ChunkCompressor::Compress 16.5 k → 15.4 k instructions a sample, the
// shuffle 1.4 k → 0.45 k. Not taken: zlib's output into a buffer kept at
// its largest size and copied to `out` (no zero-fill of `out` up to
// compressBound): the copy cost more than the fill, 15.6 k. Then raw
// deflate, with the 2-byte zlib header and the Adler-32 trailer written
// here (the same stream, byte for byte) and the Adler-32 by SSE2 sums of
// 16-byte blocks: Compress 15.4 k → 13.7 k, the checksum 2.5 k → 0.8 k
// (zlib's scalar adler32; plain C++ 16-byte blocks were 3.6 k).
//
// Stored planes written here, and a fresh raw deflate stream for each
// deflated plane (issue #16; the same run). zlib copied stored planes into
// its window as well as out, and slid the window (rewriting every hash
// head and chain link) each window's worth of input: fill_window was 4.3 k
// instructions a sample. Now a stored plane is stored blocks written here
// (one copy), and each deflated plane is deflated from a deflateReset,
// ended on a byte boundary by a sync flush (its 5-byte empty stored block)
// or, for the last plane, as the final block; the stream ends with an empty
// final block when no plane did. Compress 13.7 k → 10.9 k (window 12, hash
// 5); the window then large enough for a plane (they are 1024 rows × up to
// 18 columns) so that it never slides: windowBits / memLevel 13/5 10.5 k,
// 14/5 10.2 k: 3.796 MB, 14/6 10.2 k: 3.794 MB (taken), 15/5 and 15/6 the
// same as 14, 15/4 11.6 k. The file is 0.01 % larger than before (the
// seven experiments within ±0.15 %); the datasets are the same values.
// The stream is no longer zlib's own byte for byte: a test inflates it.
//
// A run's last chunk, judged by its data (issue #16; the 8 s step, 8001
// rows: 7 chunks and 833 rows padded with 191 rows of zeros). The padding
// pulled the entropy of noisy planes under the threshold: mh-ekf's x̂ and
// P_diag under H0 (f̂ = 0, its variance 0) went from about 6.6 to 6.3 bits
// a byte, and were deflated at ~100 instructions a byte to 75 % of their
// size. Now each plane is judged on its data alone, and a stored plane's
// padding is deflated after it (zeros: a few bytes). mh-ekf: the trace's
// compression 143.5 M → 120.5 M instructions a run (17.9 k → 15.1 k a
// sample), the file 3.396 → 3.395 MB; ekf: 81.6 M → 81.2 M, the file 3.794
// → 3.726 MB (the stored planes' padding no longer stored). The values are
// the same.
//
// The fraction 0.80 → 0.70 (issue #16; the same run, after the change
// above; callgrind, instructions a sample): a plane is deflated only when
// its order-0 entropy promises 30 % (was 20 %); planes of 5.6 to 6.4 bits
// deflated to ~75 % at the highest cost a byte (few matches, mostly
// literals), e.g. mh-ekf's x̂ byte plane 6 under H0. ekf: the trace 9.5 k →
// 8.3 k, the process 121.0 k → 119.5 k; mh-ekf: the trace 14.8 k → 10.8 k,
// the process 183.4 k → 179.7 k. Files: the 8 s step 3.726 → 3.798 MB
// (ekf), 3.395 → 3.516 MB (mh-ekf); the eight experiments 74.7 → 77.6 MB
// (+3.9 %; still 30 % under the raw float64). Time (25 interleaved runs on
// a noisy host, medians of paired ratios, this and the commit's other
// changes against the last): trace share 12.1 % → 10.5 %, mh-ekf / ekf
// 1.62 → 1.44.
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
  /// deflated (measurements above).
  double stored_entropy_fraction = 0.70;
  /// zlib's window (2^window_bits bytes, 8 … 15) and hash size (memLevel,
  /// 2^(mem_level + 7) heads): a 16 KiB window, larger than a plane of a
  /// chunk, and 8192 heads, not zlib's 32 KiB and 32768 (measurements
  /// above). The stream stays a standard zlib stream, which any inflate
  /// (HDF5's deflate filter) reads.
  int window_bits = 14;
  int mem_level = 6;
  /// Threads compressing the chunks of one run: 1, the run's own thread
  /// (the only value implemented; a sweep's runs compress in parallel).
  int threads = 1;
};

/// The settings of every trace file written.
inline constexpr ChunkSettings kTraceChunks{};

/// The order-0 entropy, in bits a byte, of every byte of a plane under 4096
/// bytes and of every 4th byte of a larger one (at least 1024 samples of
/// 256 values: the estimate of noise stays above 97 % of 8 bits). 0 for an
/// empty plane.
double PlaneEntropyBits(const unsigned char* bytes, std::size_t size);

/// Whether a byte plane is worth deflating: its PlaneEntropyBits are below
/// `stored_entropy_fraction` of 8 bits a byte. Planes under 256 bytes always
/// are.
bool PlaneWorthDeflating(const unsigned char* bytes, std::size_t size,
                         double stored_entropy_fraction);

/// HDF5's shuffle of `count` doubles: byte j of element i to byte
/// j·count + i of `shuffled` (count·8 bytes), by 8×8 byte transposes.
void ShuffleBytes(const double* values, std::size_t count, unsigned char* shuffled);

/// The Adler-32 checksum of `size` bytes (RFC 1950), zlib's adler32, by
/// 16-byte blocks summed in 32 bits.
std::uint32_t Adler32(const unsigned char* bytes, std::size_t size);

/// The most bytes ChunkCompressor::Compress writes for a chunk of `count`
/// doubles of which the first `filled` are data and the rest padding
/// (zeros), with `settings`. Each byte plane of data is stored, in blocks of
/// at most 65535 bytes with a 5-byte header, or deflated, which costs no more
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
