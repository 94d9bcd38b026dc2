// Every metric and counter a run writes has a unit (sim/metric_units.h): a
// metric added to Metrics::Named() without one fails here, not as a blank
// unit in a file.
#include "stewart/sim/metric_units.h"

#include <set>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "stewart/sim/metrics.h"

namespace stewart {
namespace {

TEST(MetricUnits, EveryNamedMetricHasAUnit) {
  const std::set<std::string> known = {"m", "rad", "s", "N", "rad/s", "1"};
  for (const auto& [name, value] : Metrics{}.Named()) {
    SCOPED_TRACE(name);
    std::string unit;
    EXPECT_NO_THROW(unit = MetricUnit(name))
        << "add the unit of '" << name << "' to sim/metric_units.cc";
    EXPECT_TRUE(known.count(unit)) << "unit '" << unit << "'";
  }
}

TEST(MetricUnits, KnownValuesAndAnUnknownName) {
  EXPECT_EQ(MetricUnit("peak_z"), "m");
  EXPECT_EQ(MetricUnit("peak_theta_y"), "rad");
  EXPECT_EQ(MetricUnit("force_settle_time"), "s");
  EXPECT_EQ(MetricUnit("steady_force_error"), "N");
  EXPECT_EQ(MetricUnit("saturated_samples"), "1");
  EXPECT_THROW(MetricUnit("no_such_metric"), std::logic_error);
  EXPECT_STREQ(kCounterUnit, "1");
}

}  // namespace
}  // namespace stewart
