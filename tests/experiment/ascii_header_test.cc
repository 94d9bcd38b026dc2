// The CSV export's headers in ASCII (experiment/ascii_header.h): every
// symbol the trace's column names and units use is spelled out, and any
// other non-ASCII character is refused instead of written.
#include "stewart/experiment/ascii_header.h"

#include <stdexcept>

#include <gtest/gtest.h>

#include "stewart/experiment/spec.h"

namespace stewart {
namespace {

TEST(AsciiHeader, SpellsTheTraceSymbols) {
  EXPECT_EQ(AsciiHeader("q.θy"), "q.theta_y");
  EXPECT_EQ(AsciiHeader("qdot.ωz"), "qdot.omega_z");
  EXPECT_EQ(AsciiHeader("qdot.ẋ, ẏ, ż"), "qdot.xdot, ydot, zdot");
  EXPECT_EQ(AsciiHeader("kg·m²"), "kg*m^2");
  EXPECT_EQ(AsciiHeader("1/(state unit)²"), "1/(state unit)^2");
  EXPECT_EQ(AsciiHeader("plain ascii [m/s]"), "plain ascii [m/s]");
  EXPECT_THROW(AsciiHeader("ψ"), std::logic_error);
}

TEST(AsciiHeader, CellsCarryAUnit) {
  EXPECT_EQ(CsvHeaderCell("q.θx", "rad", true), "q.theta_x [rad]");
  EXPECT_EQ(CsvHeaderCell("seed", "", true), "seed [1]");
  EXPECT_EQ(CsvHeaderCell("run", "", false), "run [-]");
}

// Every unit of every spec key (a swept key's unit heads its summary column).
TEST(AsciiHeader, EveryKeyUnitHasASpelling) {
  for (const SpecKeyDoc& key : DocumentSpecKeys()) {
    EXPECT_NO_THROW(AsciiHeader(key.key + " [" + key.unit + "]")) << key.key;
    EXPECT_TRUE([&] {
      for (char c : AsciiHeader(key.unit)) {
        if (static_cast<unsigned char>(c) >= 0x80) return false;
      }
      return true;
    }()) << key.unit;
  }
}

}  // namespace
}  // namespace stewart
