#include "stewart/control/design_cache.h"

#include <cstring>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "stewart/control/controller.h"
#include "stewart/model/linearization.h"

namespace stewart {
namespace {

PlantJacobians Linearized(double mass) {
  PlatformParameters p;
  p.mass = mass;
  return LinearizeAtOperatingPoint(PlatformModel(p));
}

// Every bit of two designs' gains and canonical forms.
void ExpectSameBits(const PolePlacement& a, const PolePlacement& b) {
  EXPECT_EQ(std::memcmp(a.K.data(), b.K.data(), sizeof(double) * 72), 0);
  EXPECT_EQ(std::memcmp(a.K_bar.data(), b.K_bar.data(), sizeof(double) * 72), 0);
  EXPECT_EQ(std::memcmp(a.canonical.T.data(), b.canonical.T.data(), sizeof(double) * 144), 0);
  EXPECT_EQ(std::memcmp(a.closed_loop_eigenvalues.data(), b.closed_loop_eigenvalues.data(),
                        sizeof(std::complex<double>) * 12),
            0);
}

TEST(DesignCache, GivesThePlacementBitForBitAndHitsOnTheSameInputs) {
  const PlantJacobians jac = Linearized(1.5);
  const std::array<double, 2> poles{-2.0, -3.0};
  const PolePlacement direct = PlacePoles(jac.A, jac.D, poles);
  const DesignCacheCounts before = GetDesignCacheCounts();
  const PolePlacement first = CachedPlacePoles(jac.A, jac.D, poles);
  const PolePlacement second = CachedPlacePoles(jac.A, jac.D, poles);
  const DesignCacheCounts after = GetDesignCacheCounts();
  ExpectSameBits(direct, first);
  ExpectSameBits(direct, second);
  EXPECT_GE(after.hits - before.hits, 1);  // the second call at least
}

TEST(DesignCache, AnotherPlatformOrOtherPolesMiss) {
  const PlantJacobians light = Linearized(1.25);
  const PlantJacobians heavy = Linearized(1.75);
  const std::array<double, 2> poles{-2.5, -3.5};
  const std::array<double, 2> other{-2.5, -4.0};
  (void)CachedPlacePoles(light.A, light.D, poles);
  const DesignCacheCounts before = GetDesignCacheCounts();
  const PolePlacement heavy_design = CachedPlacePoles(heavy.A, heavy.D, poles);
  const PolePlacement other_design = CachedPlacePoles(light.A, light.D, other);
  const DesignCacheCounts after = GetDesignCacheCounts();
  EXPECT_EQ(after.misses - before.misses, 2);
  EXPECT_EQ(after.hits, before.hits);
  ExpectSameBits(heavy_design, PlacePoles(heavy.A, heavy.D, poles));
  ExpectSameBits(other_design, PlacePoles(light.A, light.D, other));
  // A sign of zero is a different input too: -0.0 is not 0.0 bit for bit.
  Matrix12d A = light.A;
  for (int i = 0; i < 144; ++i) {
    if (A.data()[i] == 0.0) {
      A.data()[i] = -0.0;
      break;
    }
  }
  const DesignCacheCounts zero_before = GetDesignCacheCounts();
  (void)CachedPlacePoles(A, light.D, poles);
  EXPECT_EQ(GetDesignCacheCounts().misses - zero_before.misses, 1);
}

TEST(DesignCache, KeepsOnlyTheNewestDesigns) {
  const PlantJacobians jac = Linearized(1.5);
  const std::array<double, 2> first{-1.0, -7.0};
  (void)CachedPlacePoles(jac.A, jac.D, first);
  for (std::size_t i = 0; i < kDesignCacheSize; ++i) {
    (void)CachedPlacePoles(jac.A, jac.D, {-1.5, -8.0 - static_cast<double>(i)});
  }
  const DesignCacheCounts before = GetDesignCacheCounts();
  ExpectSameBits(CachedPlacePoles(jac.A, jac.D, first), PlacePoles(jac.A, jac.D, first));
  EXPECT_EQ(GetDesignCacheCounts().misses - before.misses, 1);  // pushed out, designed again
}

TEST(DesignCache, AFailedDesignThrowsEveryTime) {
  const PlantJacobians jac = Linearized(1.5);
  const Matrix12x6d no_input = Matrix12x6d::Zero();
  for (int i = 0; i < 2; ++i) {
    EXPECT_THROW(CachedPlacePoles(jac.A, no_input, {-2.0, -3.0}), std::runtime_error);
  }
}

TEST(DesignCache, ThreadsGetTheSameDesign) {
  const PlantJacobians a = Linearized(1.4);
  const PlantJacobians b = Linearized(1.6);
  const std::array<double, 2> poles{-2.0, -3.0};
  const PolePlacement want_a = PlacePoles(a.A, a.D, poles);
  const PolePlacement want_b = PlacePoles(b.A, b.D, poles);
  constexpr int kThreads = 4;
  constexpr int kCalls = 50;
  std::vector<std::vector<PolePlacement>> got(kThreads);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      for (int i = 0; i < kCalls; ++i) {
        const PlantJacobians& jac = (i + t) % 2 == 0 ? a : b;
        got[t].push_back(CachedPlacePoles(jac.A, jac.D, poles));
      }
    });
  }
  for (std::thread& t : threads) t.join();
  for (int t = 0; t < kThreads; ++t) {
    for (int i = 0; i < kCalls; ++i) ExpectSameBits(got[t][i], (i + t) % 2 == 0 ? want_a : want_b);
  }
}

TEST(DesignCache, TheControllerUsesTheCachedDesign) {
  PlatformParameters p;
  p.mass = 1.45;
  const PlatformModel model(p);
  ControllerOptions options;
  options.poles = {-2.25, -3.25};
  const LinearController first(model, options);
  const DesignCacheCounts before = GetDesignCacheCounts();
  const LinearController second(model, options);
  EXPECT_EQ(GetDesignCacheCounts().hits - before.hits, 1);
  const PlantJacobians jac = LinearizeAtOperatingPoint(model);
  ExpectSameBits(second.design(), PlacePoles(jac.A, jac.D, options.poles));
  ExpectSameBits(first.design(), second.design());
}

}  // namespace
}  // namespace stewart
