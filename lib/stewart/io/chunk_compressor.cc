#include "stewart/io/chunk_compressor.h"

#include <array>
#include <cmath>
#include <cstdint>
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

// Byte j of element i to byte j·count + i of `shuffled` (HDF5's shuffle).
void Shuffle(const double* values, std::size_t count, std::vector<unsigned char>* shuffled) {
  constexpr std::size_t kSize = sizeof(double);
  shuffled->resize(count * kSize);
  const auto* in = reinterpret_cast<const unsigned char*>(values);
  for (std::size_t j = 0; j < kSize; ++j) {
    unsigned char* plane = shuffled->data() + j * count;
    for (std::size_t i = 0; i < count; ++i) plane[i] = in[i * kSize + j];
  }
}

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
  if (size < 256) return true;  // tiny planes: no statistics, and cheap anyway
  return PlaneEntropyBits(bytes, size) < stored_entropy_fraction * 8.0;
}

struct ChunkCompressor::Stream {
  z_stream z{};
};

ChunkCompressor::ChunkCompressor(const ChunkSettings& settings)
    : settings_(settings), stream_(std::make_unique<Stream>()) {
  if (deflateInit2(&stream_->z, settings_.deflate_level, Z_DEFLATED, settings_.window_bits,
                   settings_.mem_level, Z_DEFAULT_STRATEGY) != Z_OK) {
    throw std::bad_alloc();
  }
}

ChunkCompressor::~ChunkCompressor() { deflateEnd(&stream_->z); }

void ChunkCompressor::Compress(const double* values, std::size_t count,
                               std::vector<unsigned char>* out) {
  constexpr std::size_t kSize = sizeof(double);
  const std::size_t bytes = count * kSize;
  // Shuffled: eight byte planes of `count` bytes; otherwise one plane.
  const std::size_t planes = settings_.shuffle ? kSize : 1;
  const std::size_t plane_size = bytes / planes;
  const unsigned char* data = reinterpret_cast<const unsigned char*>(values);
  if (settings_.shuffle) {
    Shuffle(values, count, &shuffled_);
    data = shuffled_.data();
  }
  // Stored blocks cost 5 bytes per 64 KiB and per level switch: room for
  // the worst case of a switch at every plane, with a margin.
  out->resize(compressBound(static_cast<uLong>(bytes)) + 64 * kSize);
  z_stream& z = stream_->z;
  Check(deflateReset(&z), "deflateReset");
  z.next_out = out->data();
  z.avail_out = static_cast<uInt>(out->size());
  int level = -2;  // none yet
  for (std::size_t j = 0; j < planes; ++j) {
    const unsigned char* plane = data + j * plane_size;
    const bool deflated =
        PlaneWorthDeflating(plane, plane_size, settings_.stored_entropy_fraction);
    const int wanted = deflated ? settings_.deflate_level : 0;
    if (wanted != level) {
      Check(deflateParams(&z, wanted, Z_DEFAULT_STRATEGY), "deflateParams");
      level = wanted;
    }
    z.next_in = const_cast<unsigned char*>(plane);  // zlib does not write its input
    z.avail_in = static_cast<uInt>(plane_size);
    Check(deflate(&z, Z_NO_FLUSH), "deflate");
    if (z.avail_in != 0) throw std::logic_error("deflate: output bound too small");
  }
  if (deflate(&z, Z_FINISH) != Z_STREAM_END) {
    throw std::logic_error("deflate: output bound too small");
  }
  out->resize(out->size() - z.avail_out);
}

}  // namespace stewart::io_detail
