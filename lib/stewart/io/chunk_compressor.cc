#include "stewart/io/chunk_compressor.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <new>
#include <stdexcept>
#include <string>

#include <zlib.h>

namespace stewart::io_detail {
namespace {

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__ && sizeof(double) == 8,
              "chunks are written as raw little-endian float64");

void Check(int rc, const char* what) {
  if (rc == Z_MEM_ERROR) throw std::bad_alloc();
  if (rc != Z_OK) throw std::logic_error(std::string("zlib ") + what + " failed");
}

// The 8×8 byte matrix of 8 little-endian elements (row i = element i, byte
// j of a row its byte j) transposed in place: word j then holds byte j of
// elements 0 … 7, as bytes 0 … 7. Three rounds of swapping blocks across
// the diagonal (4×4, 2×2, 1×1 bytes), each a shift, an xor and a mask.
inline void SwapBlocks(std::uint64_t& a, std::uint64_t& b, int shift, std::uint64_t mask) {
  const std::uint64_t t = ((a >> shift) ^ b) & mask;
  a ^= t << shift;
  b ^= t;
}

void Transpose8x8(std::uint64_t (&w)[8]) {
  for (int i = 0; i < 4; ++i) SwapBlocks(w[i], w[i + 4], 32, 0x00000000FFFFFFFFull);
  for (int i : {0, 1, 4, 5}) SwapBlocks(w[i], w[i + 2], 16, 0x0000FFFF0000FFFFull);
  for (int i : {0, 2, 4, 6}) SwapBlocks(w[i], w[i + 1], 8, 0x00FF00FF00FF00FFull);
}

}  // namespace

void ShuffleBytes(const double* values, std::size_t count, unsigned char* shuffled) {
  constexpr std::size_t kSize = sizeof(double);
  const auto* in = reinterpret_cast<const unsigned char*>(values);
  std::size_t i = 0;
  for (; i + 8 <= count; i += 8) {  // 8 elements: one 8×8 transpose
    std::uint64_t w[8];
    std::memcpy(w, in + i * kSize, sizeof w);
    Transpose8x8(w);
    for (std::size_t j = 0; j < kSize; ++j) std::memcpy(shuffled + j * count + i, &w[j], 8);
  }
  for (; i < count; ++i) {  // the last count % 8 elements, byte by byte
    for (std::size_t j = 0; j < kSize; ++j) shuffled[j * count + i] = in[i * kSize + j];
  }
}

namespace {

// std::log2(c), the same values from a table for the counts of planes up to
// 32 KiB (every 4th byte counted), a chunk of 1024 rows × 32 columns.
double Log2(std::size_t c) {
  constexpr std::size_t kTable = 8193;
  static const std::array<double, kTable> table = [] {
    std::array<double, kTable> t{};
    for (std::size_t k = 1; k < kTable; ++k) t[k] = std::log2(static_cast<double>(k));
    return t;
  }();
  return c < kTable ? table[c] : std::log2(static_cast<double>(c));
}

// The 2-byte zlib header (RFC 1950) zlib's deflate writes for this window
// and the level of the first block: CMF, then FLG with zlib's level flags
// (0 below level 2, as for levels 0 and 1) and FCHECK making it a multiple
// of 31.
void PutZlibHeader(int window_bits, int level, unsigned char* out) {
  unsigned header = (Z_DEFLATED + ((window_bits - 8) << 4)) << 8;
  const unsigned level_flags = level < 2 ? 0 : level < 6 ? 1 : level == 6 ? 2 : 3;
  header |= level_flags << 6;
  header += 31 - header % 31;
  out[0] = static_cast<unsigned char>(header >> 8);
  out[1] = static_cast<unsigned char>(header & 0xff);
}

}  // namespace

double PlaneEntropyBits(const unsigned char* bytes, std::size_t size) {
  const std::size_t stride = size >= 4096 ? 4 : 1;
  // Two histograms, filled alternately: a run of equal bytes does not wait
  // on its own previous increment (HDF5 chunks are under 4 GiB: the counts
  // fit in 32 bits).
  std::uint32_t counts[2][256] = {};
  std::size_t n = 0;
  std::size_t i = 0;
  for (; i + stride < size; i += 2 * stride, n += 2) {
    ++counts[0][bytes[i]];
    ++counts[1][bytes[i + stride]];
  }
  for (; i < size; i += stride, ++n) ++counts[0][bytes[i]];
  if (n == 0) return 0;
  // n·H = n·log2(n) − Σ c·log2(c)
  double sum = 0;
  for (std::size_t value = 0; value < 256; ++value) {
    const std::size_t c = std::size_t{counts[0][value]} + counts[1][value];
    if (c > 0) sum += static_cast<double>(c) * Log2(c);
  }
  const double dn = static_cast<double>(n);
  return (dn * Log2(n) - sum) / dn;
}

bool PlaneWorthDeflating(const unsigned char* bytes, std::size_t size,
                         double stored_entropy_fraction) {
  if (size < kSmallestDeflatedPlane) return false;
  if (size < 256) return true;  // small planes: no statistics, and cheap anyway
  return PlaneEntropyBits(bytes, size) < stored_entropy_fraction * 8.0;
}

struct ChunkCompressor::Stream {
  z_stream z{};
};

ChunkCompressor::ChunkCompressor(const ChunkSettings& settings)
    : settings_(settings), stream_(std::make_unique<Stream>()) {
  // Raw deflate: Compress writes the zlib header and checksum itself.
  if (deflateInit2(&stream_->z, settings_.deflate_level, Z_DEFLATED, -settings_.window_bits,
                   settings_.mem_level, Z_DEFAULT_STRATEGY) != Z_OK) {
    throw std::bad_alloc();
  }
}

ChunkCompressor::~ChunkCompressor() { deflateEnd(&stream_->z); }

namespace {

// Stored blocks (RFC 1951 3.2.4) of `size` bytes from `data`, from a byte
// boundary: a byte holding BFINAL (on the last block when `last`) and BTYPE
// 00, then LEN and its complement NLEN (little-endian), then the bytes; at
// most 65535 bytes a block. Returns the end of what was written.
unsigned char* PutStoredBlocks(const unsigned char* data, std::size_t size, bool last,
                               unsigned char* out) {
  constexpr std::size_t kMaxStored = 65535;
  do {
    const std::size_t n = std::min(size, kMaxStored);
    size -= n;
    *out++ = last && size == 0 ? 1 : 0;
    const unsigned len = static_cast<unsigned>(n);
    const unsigned nlen = ~len & 0xffffu;
    *out++ = static_cast<unsigned char>(len & 0xff);
    *out++ = static_cast<unsigned char>(len >> 8);
    *out++ = static_cast<unsigned char>(nlen & 0xff);
    *out++ = static_cast<unsigned char>(nlen >> 8);
    std::memcpy(out, data, n);
    out += n;
    data += n;
  } while (size > 0);
  return out;
}

// The bytes a stored plane takes: 5 a block of up to 65535 bytes.
std::size_t StoredSize(std::size_t size) { return size + 5 * (size / 65535 + 1); }

}  // namespace

std::size_t CompressedChunkBound(std::size_t count, std::size_t filled,
                                 const ChunkSettings& settings) {
  constexpr std::size_t kSize = sizeof(double);
  const std::size_t planes = settings.shuffle ? kSize : 1;
  const std::size_t per_element = kSize / planes;  // bytes an element puts in a plane
  const std::size_t data = std::min(filled, count) * per_element;
  const std::size_t padding = count * per_element - data;
  const std::size_t symbols_per_block = std::size_t{1} << (settings.mem_level + 6);
  constexpr std::size_t kBlockHeader = 128;
  constexpr std::size_t kMeeting = 512;  // 1/8 of the data of a block of 4096 symbols
  constexpr std::size_t kSyncFlush = 6;
  std::size_t per_plane = 0;
  if (data < kSmallestDeflatedPlane) {  // stored, its padding (if any) deflated apart
    per_plane = StoredSize(data);
    if (padding > 0) per_plane += padding / 64 + kBlockHeader + kSyncFlush;
  } else {
    per_plane = data + kBlockHeader * (data / symbols_per_block + 2) + kSyncFlush;
    if (padding > 0) per_plane += padding / 64 + kMeeting + kBlockHeader;
  }
  constexpr std::size_t kHeaderFinalTrailer = 2 + 2 + 4;
  return planes * per_plane + kHeaderFinalTrailer;
}

void ChunkCompressor::Compress(const double* values, std::size_t count,
                               std::vector<unsigned char>* out) {
  Compress(values, count, count, out);
}

void ChunkCompressor::Compress(const double* values, std::size_t count, std::size_t filled,
                               std::vector<unsigned char>* out) {
  constexpr std::size_t kSize = sizeof(double);
  if (filled > count) throw std::invalid_argument("ChunkCompressor: filled > count");
  const std::size_t bytes = count * kSize;
  // Shuffled: eight byte planes of `count` bytes; otherwise one plane.
  const std::size_t planes = settings_.shuffle ? kSize : 1;
  const std::size_t plane_size = bytes / planes;
  // The part of each plane its decision is taken on: the first `filled`
  // elements' bytes (shuffled: the first `filled` bytes of each plane, the
  // elements being in order; unshuffled: the first filled·8 bytes).
  const std::size_t judged = settings_.shuffle ? filled : filled * kSize;
  const unsigned char* data = reinterpret_cast<const unsigned char*>(values);
  if (settings_.shuffle) {
    if (shuffled_.size() < bytes) shuffled_.resize(bytes);  // grows once
    ShuffleBytes(values, count, shuffled_.data());
    data = shuffled_.data();
  }
  z_stream& z = stream_->z;
  // Room for every plane the larger of its two forms: zlib's bound for the
  // stream's settings plus a sync flush's empty stored block (5 bytes) and
  // a margin, or stored blocks followed by the deflated rest of the plane.
  constexpr std::size_t kHeader = 2;
  constexpr std::size_t kFinalBlock = 2;
  constexpr std::size_t kTrailer = 4;
  const auto deflated_room = [&z](std::size_t size) {
    return deflateBound(&z, static_cast<uLong>(size)) + 16;
  };
  const std::size_t tail = plane_size - judged;
  const std::size_t stored_room = StoredSize(judged) + (tail > 0 ? deflated_room(tail) : 0);
  out->resize(kHeader + planes * std::max(deflated_room(plane_size), stored_room) + kFinalBlock +
              kTrailer);
  PutZlibHeader(settings_.window_bits, settings_.deflate_level, out->data());
  unsigned char* next = out->data() + kHeader;
  unsigned char* const end = out->data() + out->size() - kTrailer;
  // Deflates `size` bytes from `in` from a fresh raw deflate stream, ended on
  // a byte boundary (a sync flush) or, when `last`, as the final block.
  const auto deflate_piece = [&](const unsigned char* in, std::size_t size, bool last) {
    Check(deflateReset(&z), "deflateReset");
    z.next_in = const_cast<unsigned char*>(in);  // zlib does not write its input
    z.avail_in = static_cast<uInt>(size);
    z.next_out = next;
    z.avail_out = static_cast<uInt>(end - next);
    const int rc = deflate(&z, last ? Z_FINISH : Z_SYNC_FLUSH);
    if (z.avail_in != 0 || z.avail_out == 0 || rc != (last ? Z_STREAM_END : Z_OK)) {
      throw std::logic_error("deflate: output bound too small");
    }
    next = z.next_out;
  };
  for (std::size_t j = 0; j < planes && plane_size > 0; ++j) {
    const unsigned char* plane = data + j * plane_size;
    const bool last = j + 1 == planes;
    if (PlaneWorthDeflating(plane, judged, settings_.stored_entropy_fraction)) {
      deflate_piece(plane, plane_size, last);
      continue;
    }
    // Stored, and the rest past the judged part (the padding of a run's
    // last chunk: zeros, which deflate in a few instructions a match)
    // deflated apart.
    next = PutStoredBlocks(plane, judged, last && judged == plane_size, next);
    if (tail > 0) deflate_piece(plane + judged, tail, last);
  }
  if (plane_size == 0) {  // no bytes: one empty final block (fixed codes, end of block)
    *next++ = 0x03;
    *next++ = 0x00;
  }
  // The trailer: the Adler-32 of all the planes (zlib's), big-endian.
  const std::uint32_t adler =
      static_cast<std::uint32_t>(adler32_z(adler32_z(0, Z_NULL, 0), data, bytes));
  for (std::size_t k = 0; k < kTrailer; ++k) {
    *next++ = static_cast<unsigned char>(adler >> (8 * (kTrailer - 1 - k)));
  }
  out->resize(static_cast<std::size_t>(next - out->data()));
}

}  // namespace stewart::io_detail
