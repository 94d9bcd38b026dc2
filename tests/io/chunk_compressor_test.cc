// The chunk compressor's choice between deflating and storing a byte plane,
// against the entropy of planes built to have a known one (log2 k bits a
// byte for k equally frequent values) and against the entropy computed here
// directly, and the size of what it makes. That
// HDF5 reads its chunks back exactly is checked through whole trace files
// (hdf5_writer_test.cc: MixedEntropyChunksRoundTripExactly).
#include "stewart/io/chunk_compressor.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>
#include <zlib.h>

namespace stewart::io_detail {
namespace {

// A plane of `size` bytes cycling through the values 0 … k−1, each byte
// repeated `repeat` times in a row.
std::vector<unsigned char> Cycling(int k, std::size_t size, std::size_t repeat = 1) {
  std::vector<unsigned char> plane(size);
  for (std::size_t i = 0; i < size; ++i) plane[i] = static_cast<unsigned char>((i / repeat) % k);
  return plane;
}

bool WorthDeflating(const std::vector<unsigned char>& plane) {
  return PlaneWorthDeflating(plane.data(), plane.size(), kTraceChunks.stored_entropy_fraction);
}

TEST(ChunkCompressor, PlanesAboveTheEntropyThresholdAreStored) {
  // k equally frequent values: log2 k bits a byte. The largest k below the
  // threshold (0.7 · 8 = 5.6 bits: k = 48) is deflated, the next stored.
  const double threshold_bits = 8 * kTraceChunks.stored_entropy_fraction;
  int below = static_cast<int>(std::floor(std::exp2(threshold_bits)));
  if (std::log2(below) >= threshold_bits) --below;  // an exact power of two
  ASSERT_GT(below, 1);
  ASSERT_LT(below, 255);
  // Planes under 4096 bytes: every byte counts.
  EXPECT_TRUE(WorthDeflating(Cycling(below, 16 * static_cast<std::size_t>(below))));
  EXPECT_FALSE(WorthDeflating(Cycling(below + 1, 16 * static_cast<std::size_t>(below + 1))));
  EXPECT_TRUE(WorthDeflating(Cycling(1, 2048)));     // constant: 0 bits
  EXPECT_FALSE(WorthDeflating(Cycling(256, 2048)));  // 8 bits
  // From 4096 bytes every 4th byte is counted: runs of 4 equal bytes make
  // the counted ones cycle through all k values.
  EXPECT_TRUE(WorthDeflating(Cycling(below, 64 * static_cast<std::size_t>(below), 4)));
  EXPECT_FALSE(WorthDeflating(Cycling(below + 1, 64 * static_cast<std::size_t>(below + 1), 4)));
  // From kSmallestDeflatedPlane to 255 bytes there are no statistics:
  // always deflated; under it, always stored, constant or not.
  EXPECT_TRUE(WorthDeflating(Cycling(255, 255)));
  EXPECT_TRUE(WorthDeflating(Cycling(1, kSmallestDeflatedPlane)));
  EXPECT_FALSE(WorthDeflating(Cycling(1, kSmallestDeflatedPlane - 1)));
  EXPECT_FALSE(WorthDeflating(Cycling(2, 1)));
  // Counts past the compressor's log2 table (8192): 8200 of each value.
  constexpr std::size_t kMany = 8200;
  EXPECT_TRUE(WorthDeflating(Cycling(below, 4 * kMany * static_cast<std::size_t>(below), 4)));
  EXPECT_FALSE(
      WorthDeflating(Cycling(below + 1, 4 * kMany * static_cast<std::size_t>(below + 1), 4)));
}

// The order-0 entropy in bits a byte of the bytes the compressor counts
// (every byte, or every 4th from 4096 bytes on), computed directly.
double DirectEntropy(const std::vector<unsigned char>& plane) {
  const std::size_t stride = plane.size() >= 4096 ? 4 : 1;
  std::vector<long double> counts(256, 0.0L);
  long double n = 0;
  for (std::size_t i = 0; i < plane.size(); i += stride, n += 1) counts[plane[i]] += 1;
  long double h = 0;
  for (long double c : counts) {
    if (c > 0) h -= c / n * std::log2(c / n);
  }
  return static_cast<double>(h);
}

TEST(ChunkCompressor, EntropyAndChoiceOfSkewedPlanes) {
  // Bytes drawn from geometric distributions of every spread, in planes of
  // sizes around the stride change (4096), of odd lengths, and with counts
  // past the compressor's log2 table (8192): the estimate is the directly
  // computed entropy (to 1e-12 bits: double against long double sums of up
  // to 256 terms), and the choice the one that entropy makes against the
  // threshold (planes within 1e-9 bits of it skipped).
  std::mt19937 rng(11);
  const double threshold_bits = 8 * kTraceChunks.stored_entropy_fraction;
  int deflated = 0;
  int stored = 0;
  for (const std::size_t size : {300u, 1001u, 4095u, 4096u, 5001u, 18432u, 40003u}) {
    for (double p = 0.004; p < 0.9; p *= 1.25) {
      std::geometric_distribution<int> geometric(p);
      std::vector<unsigned char> plane(size);
      for (unsigned char& b : plane) b = static_cast<unsigned char>(std::min(geometric(rng), 255));
      const double h = DirectEntropy(plane);
      EXPECT_NEAR(PlaneEntropyBits(plane.data(), plane.size()), h, 1e-12)
          << "size " << size << ", p " << p;
      if (std::abs(h - threshold_bits) < 1e-9) continue;
      const bool expected = h < threshold_bits;
      EXPECT_EQ(WorthDeflating(plane), expected) << "size " << size << ", p " << p << ", H " << h;
      ++(expected ? deflated : stored);
    }
  }
  // Both sides of the threshold were tried.
  EXPECT_GT(deflated, 10);
  EXPECT_GT(stored, 10);
  EXPECT_EQ(PlaneEntropyBits(nullptr, 0), 0.0);
}

// HDF5's shuffle byte by byte: byte j of element i to byte j·count + i.
std::vector<unsigned char> ReferenceShuffle(const std::vector<double>& values) {
  const std::size_t count = values.size();
  std::vector<unsigned char> shuffled(count * sizeof(double));
  for (std::size_t i = 0; i < count; ++i) {
    unsigned char element[sizeof(double)];
    std::memcpy(element, &values[i], sizeof element);
    for (std::size_t j = 0; j < sizeof(double); ++j) shuffled[j * count + i] = element[j];
  }
  return shuffled;
}

TEST(ChunkCompressor, ShuffleIsHdf5sOnEverySize) {
  // Random bit patterns (every byte distinct from its neighbours with high
  // probability), counts of 0, 1, under, at and past one 8-element block,
  // rows × columns of odd row counts: every byte equals the reference's.
  std::mt19937_64 rng(5);
  std::vector<std::size_t> counts = {0, 1, 2, 7, 8, 9, 15, 16, 17, 63, 64, 65};
  for (const std::size_t columns : {1u, 3u, 6u, 7u, 12u}) {
    for (const std::size_t rows : {1u, 5u, 999u, 1023u, 1024u}) counts.push_back(rows * columns);
  }
  for (const std::size_t count : counts) {
    std::vector<double> values(count);
    for (double& v : values) {
      const std::uint64_t bits = rng();
      std::memcpy(&v, &bits, sizeof v);
    }
    // Guard bytes past the end stay untouched.
    std::vector<unsigned char> shuffled(count * sizeof(double) + 16, 0xA5);
    ShuffleBytes(values.data(), count, shuffled.data());
    const std::vector<unsigned char> expected = ReferenceShuffle(values);
    ASSERT_TRUE(std::equal(expected.begin(), expected.end(), shuffled.begin()))
        << "count " << count;
    for (std::size_t k = expected.size(); k < shuffled.size(); ++k) {
      ASSERT_EQ(shuffled[k], 0xA5) << "count " << count;
    }
  }
}

TEST(ChunkCompressor, ConstantChunksShrinkAndNoiseIsStored) {
  constexpr std::size_t kCount = 1024 * 6;  // a chunk of q
  const std::size_t raw = kCount * sizeof(double);
  ChunkCompressor compressor(kTraceChunks);
  std::vector<unsigned char> out;

  const std::vector<double> constant(kCount, 0.125);
  compressor.Compress(constant.data(), constant.size(), &out);
  EXPECT_LT(out.size(), raw / 100);

  // Random bit patterns: every plane near 8 bits, so all are stored: the
  // raw bytes, zlib's header and checksum (6 bytes) and one stored block's
  // 5 bytes a plane (6144 bytes, under a block's 65535).
  std::mt19937_64 rng(3);
  std::vector<double> noise(kCount);
  for (double& v : noise) {
    const std::uint64_t bits = rng();
    std::memcpy(&v, &bits, sizeof v);
  }
  compressor.Compress(noise.data(), noise.size(), &out);  // the stream is reused
  EXPECT_EQ(out.size(), raw + 6 + 5 * 8);

  // Compressing the constant chunk again gives the same bytes as the first
  // time: nothing carries over from chunk to chunk.
  std::vector<unsigned char> again;
  ChunkCompressor fresh(kTraceChunks);
  fresh.Compress(constant.data(), constant.size(), &again);
  compressor.Compress(constant.data(), constant.size(), &out);
  EXPECT_EQ(out, again);
}

TEST(ChunkCompressor, BytesDoNotDependOnEarlierChunks) {
  // zlib's stored blocks depend on the output room it is given, and the
  // compressor's buffers keep the size of the largest chunk so far: a small
  // chunk after a large one is compressed to the same bytes as by a fresh
  // compressor. Trace-like chunks: smooth signals (deflated planes) with
  // noisy low mantissas (stored planes), of 1024 × 12 and 37 × 3 values.
  std::mt19937_64 rng(7);
  auto trace_like = [&rng](std::size_t count) {
    std::vector<double> values(count);
    for (std::size_t i = 0; i < count; ++i) values[i] = std::sin(0.001 * i) + 1e-9 * (rng() % 1000);
    return values;
  };
  const std::vector<double> large = trace_like(1024 * 12);
  const std::vector<double> small = trace_like(37 * 3);
  ChunkCompressor reused(kTraceChunks);
  std::vector<unsigned char> out;
  reused.Compress(large.data(), large.size(), &out);
  const std::size_t large_size = out.size();
  reused.Compress(small.data(), small.size(), &out);
  std::vector<unsigned char> fresh_out;
  ChunkCompressor fresh(kTraceChunks);
  fresh.Compress(small.data(), small.size(), &fresh_out);
  EXPECT_EQ(out, fresh_out);
  EXPECT_LT(out.size(), large_size);
  reused.Compress(large.data(), large.size(), &out);
  ChunkCompressor fresh_large(kTraceChunks);
  fresh_large.Compress(large.data(), large.size(), &fresh_out);
  EXPECT_EQ(out, fresh_out);
}

// The chunk back from the stream with zlib's own inflate (what HDF5's
// deflate filter runs), unshuffled by the reference: the values, bit for bit.
std::vector<double> Inflated(const std::vector<unsigned char>& stream, std::size_t count,
                             bool shuffled) {
  std::vector<unsigned char> bytes(count * sizeof(double) + 1);  // + 1: room to overrun
  uLongf size = static_cast<uLongf>(bytes.size());
  EXPECT_EQ(uncompress(bytes.data(), &size, stream.data(), static_cast<uLong>(stream.size())),
            Z_OK);
  EXPECT_EQ(size, count * sizeof(double));
  std::vector<double> values(count);
  for (std::size_t i = 0; i < count; ++i) {
    unsigned char element[sizeof(double)];
    for (std::size_t j = 0; j < sizeof(double); ++j) {
      element[j] = shuffled ? bytes[j * count + i] : bytes[i * sizeof(double) + j];
    }
    std::memcpy(&values[i], element, sizeof element);
  }
  return values;
}

TEST(ChunkCompressor, SmallPlanesAreStored) {
  // A chunk of 7 doubles: eight planes of 7 bytes, each stored even where
  // constant (zlib's header and checksum, 6 bytes, and a stored block's 5
  // bytes a plane), and inflating to the chunk.
  const std::vector<double> values(7, 0.125);
  ChunkCompressor compressor(kTraceChunks);
  std::vector<unsigned char> out;
  compressor.Compress(values.data(), values.size(), &out);
  EXPECT_EQ(out.size(), values.size() * sizeof(double) + 6 + 5 * 8);
  EXPECT_LE(out.size(), CompressedChunkBound(values.size(), values.size(), kTraceChunks));
  EXPECT_EQ(Inflated(out, values.size(), /*shuffled=*/true), values);
  // The same 7 values as the first rows of a chunk of 64: stored, then
  // the padding deflated apart, within the bound.
  std::vector<double> padded(64, 0.0);
  std::copy(values.begin(), values.end(), padded.begin());
  compressor.Compress(padded.data(), padded.size(), values.size(), &out);
  EXPECT_GT(out.size(), values.size() * sizeof(double) + 6 + 5 * 8);
  EXPECT_LE(out.size(), CompressedChunkBound(padded.size(), values.size(), kTraceChunks));
  EXPECT_EQ(Inflated(out, padded.size(), /*shuffled=*/true), padded);
}

TEST(ChunkCompressor, TraceChunksAreShuffledThenDeflated) {
  // What HDF5's filters, declared as shuffle then deflate, read back: zlib's
  // inflate gives the shuffle of the chunk (not the chunk), and a chunk of
  // kTraceChunks.chunk_rows rows of a trace-like signal comes out smaller:
  // its sign, exponent and top mantissa planes (two of the eight) deflate
  // to a few per cent, its noisy low-mantissa planes are stored.
  const std::size_t count = kTraceChunks.chunk_rows * 6;
  std::vector<double> values(count);
  for (std::size_t i = 0; i < count; ++i) values[i] = 1.0 + 0.01 * std::sin(0.003 * i + i % 6);
  ChunkCompressor compressor(kTraceChunks);
  std::vector<unsigned char> out;
  compressor.Compress(values.data(), count, &out);
  std::vector<unsigned char> inflated(count * sizeof(double));
  uLongf size = static_cast<uLongf>(inflated.size());
  ASSERT_EQ(uncompress(inflated.data(), &size, out.data(), static_cast<uLong>(out.size())), Z_OK);
  ASSERT_EQ(size, inflated.size());
  EXPECT_TRUE(inflated == ReferenceShuffle(values));
  EXPECT_LT(out.size(), count * sizeof(double) * 8 / 10);
}

TEST(ChunkCompressor, StreamInflatesToTheChunk) {
  // Stored planes written here, deflated planes by zlib (a fresh raw stream
  // each, ended on a byte boundary), the zlib header and the Adler-32
  // trailer: zlib's inflate (which checks the trailer) gives back every
  // value bit for bit, for chunks of random bits (all planes stored,
  // planes over one stored block's 65535 bytes), constants (all deflated),
  // trace-like signals (both), one value, none, without the shuffle, and
  // after a larger chunk.
  std::mt19937_64 rng(17);
  auto noise = [&rng](std::size_t count) {
    std::vector<double> values(count);
    for (double& v : values) {
      const std::uint64_t bits = rng();
      std::memcpy(&v, &bits, sizeof v);
    }
    return values;
  };
  auto trace_like = [&rng](std::size_t count) {
    std::vector<double> values(count);
    for (std::size_t i = 0; i < count; ++i) values[i] = std::cos(0.002 * i) + 1e-7 * (rng() % 100);
    return values;
  };
  ChunkSettings unshuffled = kTraceChunks;
  unshuffled.shuffle = false;
  int last_plane_stored = 0;
  int last_plane_deflated = 0;
  for (const ChunkSettings& settings : {kTraceChunks, unshuffled}) {
    ChunkCompressor compressor(settings);
    std::vector<unsigned char> out;
    for (const std::vector<double>& values :
         {noise(1024 * 6), trace_like(1024 * 12), std::vector<double>(1024 * 3, -2.5), noise(37),
          trace_like(999 * 7), noise(0), trace_like(1), noise(70001), trace_like(1024 * 18)}) {
      compressor.Compress(values.data(), values.size(), &out);
      const std::vector<double> back = Inflated(out, values.size(), settings.shuffle);
      // Bit for bit (memcmp, not ==: no NaN here, but -0.0 == 0.0); memcmp
      // is not given the null data() of an empty vector.
      ASSERT_TRUE(values.empty() ||
                  std::memcmp(back.data(), values.data(), values.size() * sizeof(double)) == 0)
          << values.size() << " values, shuffle " << settings.shuffle;
      // The zlib header (RFC 1950): deflate with the settings' window,
      // a multiple of 31, no preset dictionary.
      ASSERT_GE(out.size(), 6u);
      EXPECT_EQ(out[0], 8 + ((settings.window_bits - 8) << 4));
      EXPECT_EQ((out[0] * 256 + out[1]) % 31, 0);
      EXPECT_EQ(out[1] & 0x20, 0);
      if (settings.shuffle && values.size() >= 256) {
        // Whether the last plane (the sign and exponent bytes) was stored
        // or deflated: both ways of ending the stream are tried.
        std::vector<unsigned char> shuffled(values.size() * sizeof(double));
        ShuffleBytes(values.data(), values.size(), shuffled.data());
        const bool deflated = PlaneWorthDeflating(shuffled.data() + 7 * values.size(),
                                                  values.size(), settings.stored_entropy_fraction);
        ++(deflated ? last_plane_deflated : last_plane_stored);
      }
    }
  }
  EXPECT_GT(last_plane_stored, 0);
  EXPECT_GT(last_plane_deflated, 0);
}

}  // namespace
}  // namespace stewart::io_detail

namespace stewart::io_detail {
namespace {

// Bit for bit (random bit patterns include NaNs, which == would reject).
bool SameBits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

TEST(ChunkCompressor, PaddingIsJudgedApartAndInflatesBack) {
  // A run's last chunk: `filled` values of data, zeros to the chunk's rows.
  // Each plane is stored or deflated by its data alone; a stored plane's
  // padding is deflated after it. Random bits in half of the rows: judged
  // over the whole chunk (about 5 bits a byte) a plane would be deflated at
  // any threshold above 0.63 · 8 bits, over its data (8 bits) it is stored.
  // The stream inflates to the chunk bit for bit, for every split (none
  // padded, all padded, one row), with the shuffle and without.
  std::mt19937_64 rng(23);
  constexpr std::size_t kWidth = 18;
  constexpr std::size_t kRows = 1024;
  constexpr std::size_t kCount = kRows * kWidth;
  std::vector<double> chunk(kCount, 0.0);
  const std::size_t filled_rows = kRows / 2;
  for (std::size_t i = 0; i < filled_rows * kWidth; ++i) {
    const std::uint64_t bits = rng();
    std::memcpy(&chunk[i], &bits, sizeof(double));
  }
  const std::size_t filled = filled_rows * kWidth;
  std::vector<unsigned char> shuffled(kCount * sizeof(double));
  ShuffleBytes(chunk.data(), kCount, shuffled.data());
  const double fraction = kTraceChunks.stored_entropy_fraction;
  // Byte plane 0 (the lowest mantissa byte, like the others): judged over
  // the whole chunk it would be deflated, over its data it is stored.
  ASSERT_TRUE(PlaneWorthDeflating(shuffled.data(), kCount, fraction));
  ASSERT_FALSE(PlaneWorthDeflating(shuffled.data(), filled, fraction));

  ChunkCompressor compressor(kTraceChunks);
  std::vector<unsigned char> out;
  compressor.Compress(chunk.data(), kCount, filled, &out);
  EXPECT_TRUE(SameBits(Inflated(out, kCount, true), chunk));
  // Stored: the planes' data in full (the noise does not compress), and
  // the padding in a few bytes a plane, not its 512 × 18 raw bytes.
  std::size_t stored_planes = 0;
  for (std::size_t j = 0; j < 8; ++j) {
    stored_planes += PlaneWorthDeflating(shuffled.data() + j * kCount, filled, fraction) ? 0 : 1;
  }
  EXPECT_EQ(stored_planes, 8u);
  EXPECT_GT(out.size(), stored_planes * filled);
  EXPECT_LT(out.size(), stored_planes * (filled + 100) + (8 - stored_planes) * kCount);

  for (const std::size_t split : {kCount, std::size_t{0}, kWidth, filled}) {
    for (const bool shuffle : {true, false}) {
      ChunkSettings settings = kTraceChunks;
      settings.shuffle = shuffle;
      ChunkCompressor c(settings);
      c.Compress(chunk.data(), kCount, split, &out);
      EXPECT_TRUE(SameBits(Inflated(out, kCount, shuffle), chunk))
          << "filled " << split << ", shuffle " << shuffle;
    }
  }
  // All data: the same bytes as the three-argument Compress.
  std::vector<unsigned char> whole;
  compressor.Compress(chunk.data(), kCount, &whole);
  compressor.Compress(chunk.data(), kCount, kCount, &out);
  EXPECT_EQ(out, whole);
  EXPECT_THROW(compressor.Compress(chunk.data(), kCount, kCount + 1, &out), std::invalid_argument);
}

}  // namespace
}  // namespace stewart::io_detail
