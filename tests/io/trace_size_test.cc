// The upper bound of a trace file's size against files written: chunks of
// every kind of data within CompressedChunkBound, and whole files of
// incompressible samples within FileBoundBytes; free space and byte counts.
#include "stewart/io/trace_size.h"

#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "io/small_disk.h"
#include "io/trace_test_support.h"
#include "stewart/io/chunk_compressor.h"
#include "stewart/io/trace_columns.h"

namespace stewart::trace_test {
namespace {

using io_detail::ChunkCompressor;
using io_detail::CompressedChunkBound;
using io_detail::kTraceChunks;

// Doubles whose bytes are drawn from `symbols` values: byte planes of
// log2(symbols) bits a byte, deflated below the stored-plane threshold.
std::vector<double> FewSymbols(std::size_t count, int symbols, std::mt19937* rng) {
  std::vector<double> v(count);
  std::uniform_int_distribution<int> pick(0, symbols - 1);
  auto* bytes = reinterpret_cast<unsigned char*>(v.data());
  for (std::size_t i = 0; i < count * sizeof(double); ++i) {
    bytes[i] = static_cast<unsigned char>(pick(*rng) * (256 / symbols));
  }
  return v;
}

TEST(TraceSize, CompressedChunksStayWithinTheirBound) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> noise(-1, 1);
  ChunkCompressor compressor(kTraceChunks);
  std::vector<unsigned char> out;
  for (std::size_t count : {1u, 7u, 1024u, 1024u * 18u}) {
    for (int kind = 0; kind < 5; ++kind) {
      std::vector<double> v(count);
      if (kind == 0)
        for (double& x : v) x = noise(rng);            // stored planes
      if (kind == 1) v = FewSymbols(count, 32, &rng);  // deflated, few matches
      if (kind == 2) v = FewSymbols(count, 2, &rng);   // deflated, many matches
      if (kind == 3)
        for (std::size_t i = 0; i < count; ++i) v[i] = std::sin(1e-3 * i);
      // kind 4: zeros
      for (std::size_t filled : {count, count / 2, std::size_t{1}}) {
        std::fill(v.begin() + static_cast<std::ptrdiff_t>(filled), v.end(), 0.0);
        compressor.Compress(v.data(), count, filled, &out);
        EXPECT_LE(out.size(), CompressedChunkBound(count, filled, kTraceChunks))
            << "count " << count << " kind " << kind << " filled " << filled;
      }
    }
  }
  // Random bytes nearly fill their bound: the bound is not loose.
  const std::vector<double> v = FewSymbols(1024 * 18, 256, &rng);
  compressor.Compress(v.data(), v.size(), &out);
  EXPECT_GT(out.size(), CompressedChunkBound(v.size(), v.size(), kTraceChunks) * 0.9);
}

class TraceSizeTest : public Hdf5Test {
 protected:
  // Writes runs of `rows` incompressible samples (mode probabilities
  // included), each with a spec of `spec_bytes`; returns the file's size
  // and sets *bound to FileBoundBytes of the same plans.
  std::uintmax_t WriteNoise(const std::string& name, int runs, long rows, std::size_t spec_bytes,
                            std::uint64_t* bound) {
    std::mt19937 rng(5);
    const std::string spec(spec_bytes, 'x');
    std::vector<RunSizePlan> plans;
    const std::string path = Path(name);
    {
      TraceFile file(path, false, "noise", kVersion);
      for (int j = 0; j < runs; ++j) {
        const std::string group = "sweep-of-noise/" + std::to_string(j);
        auto run = file.BeginRun(group, spec, 1u, 1);
        for (long k = 0; k < rows; ++k) {
          Sample s = NoisySample(k, &rng);
          s.nis = s.t = s.nees = s.chi(0);
          s.q_ref = s.u;
          s.mode_probability << s.f(0), s.f(1);
          run->OnSample(s);
        }
        run->Finish(MakeMetrics(), MakeCounters(), Status{});
        plans.push_back({rows, group.size(), spec.size()});
      }
      file.Commit();
    }
    *bound = FileBoundBytes(plans, 512, 0);
    return std::filesystem::file_size(path);
  }
};

TEST_F(TraceSizeTest, FilesOfNoiseStayWithinTheBound) {
  // 17 000 rows: 17 chunks, one more than a node of the chunk index holds.
  for (long rows : {1L, 5L, 1023L, 1025L, 3000L, 17'000L}) {
    std::uint64_t bound = 0;
    const std::uintmax_t size =
        WriteNoise("rows" + std::to_string(rows) + ".h5", 2, rows, 300, &bound);
    EXPECT_LE(size, bound) << rows << " rows";
    EXPECT_GT(size, bound / 3) << rows << " rows";
  }
  std::uint64_t bound = 0;
  EXPECT_LE(WriteNoise("many.h5", 60, 3, 2000, &bound), bound);    // many small groups
  EXPECT_LE(WriteNoise("spec.h5", 1, 10, 300000, &bound), bound);  // a spec in dense storage
}

TEST_F(TraceSizeTest, BoundGrowsWithTheRows) {
  const std::uint64_t one = RunBoundBytes({1, 3, 10});
  const std::uint64_t many = RunBoundBytes({80'000'001, 3, 10});
  // 80 million rows of every dataset's columns, 8 bytes each, at least.
  long width = 0;
  for (const auto& c : io_detail::kColumns) width += c.width;
  EXPECT_GT(many, 80'000'001ULL * 8 * static_cast<std::uint64_t>(width));
  EXPECT_LT(many, 80'000'001ULL * 8 * static_cast<std::uint64_t>(width) * 11 / 10);
  EXPECT_LT(one, 200'000u);
  EXPECT_GT(FileBoundBytes({{1, 3, 10}, {1, 3, 10}}, 0, 0), 2 * one);
}

TEST_F(TraceSizeTest, FreeBytesOfASmallDisk) {
  EXPECT_THROW(FreeBytes(Path("missing")), OutputError);
  RunOnSmallDisk(dir_, "1m", [this] {
    const std::uint64_t empty = FreeBytes(dir_);
    WriteText(Path("filler"), std::string(300'000, 'f'));
    const std::uint64_t less = FreeBytes(dir_);
    return empty <= 1024 * 1024 && empty > 900 * 1024 && less < empty - 290'000;
  });
}

}  // namespace
}  // namespace stewart::trace_test
