// The one base of bad input and the exit code decided from it
// (common/user_error.h).
#include "stewart/common/user_error.h"

#include <new>
#include <stdexcept>
#include <type_traits>

#include <gtest/gtest.h>

#include "stewart/experiment/merge.h"
#include "stewart/io/output_error.h"

namespace stewart {
namespace {

TEST(UserError, EveryBadInputErrorIsOneAndAnInvalidArgument) {
  static_assert(std::is_base_of_v<std::invalid_argument, UserError>);
  static_assert(std::is_base_of_v<UserError, InvalidParameter>);
  static_assert(std::is_base_of_v<UserError, OutputError>);
  static_assert(std::is_base_of_v<UserError, MergeError>);
  // Not a runtime_error: the catches that turn a failed design into a
  // message do not take bad input for one.
  static_assert(!std::is_base_of_v<std::runtime_error, UserError>);
  const InvalidParameter e("estimator.process_std.force", "must be finite and >= 0, got -1");
  EXPECT_STREQ(e.what(), "estimator.process_std.force: must be finite and >= 0, got -1");
  EXPECT_EQ(e.field(), "estimator.process_std.force");
}

TEST(ExitCodeFor, BadInputIsTwoAnythingElseOne) {
  EXPECT_EQ(ExitCodeFor(UserError("--jobs must be a positive integer, got '0'")), kExitBadInput);
  EXPECT_EQ(ExitCodeFor(InvalidParameter("platform.mass", "must be > 0")), kExitBadInput);
  EXPECT_EQ(ExitCodeFor(OutputError("cannot write 'x.h5'")), kExitBadInput);
  EXPECT_EQ(ExitCodeFor(MergeError("not shards of one experiment")), kExitBadInput);
  // A bare invalid_argument is a broken precondition, not the user's input.
  EXPECT_EQ(ExitCodeFor(std::invalid_argument("dt must be > 0")), kExitOther);
  EXPECT_EQ(ExitCodeFor(std::runtime_error("the Riccati solution is not accurate")), kExitOther);
  EXPECT_EQ(ExitCodeFor(std::bad_alloc()), kExitOther);
  EXPECT_EQ(kExitOk, 0);
  EXPECT_EQ(kExitOther, 1);
  EXPECT_EQ(kExitBadInput, 2);
  EXPECT_EQ(kExitNumerical, 3);
}

}  // namespace
}  // namespace stewart
