// The names of temporaries and the clean-up of those of dead runs: a killed
// writer's temporary is removed by the next run, a live process's, another
// host's and an old-form name are never removed.
#include "stewart/io/stale_temporaries.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "io/trace_test_support.h"
#include "stewart/io/message_text.h"
#include "stewart/io/temporary_names.h"

namespace stewart::trace_test {
namespace {

using io_detail::ProcessStartTime;
using io_detail::ThisProcess;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

// A child that lives until killed; its PID.
pid_t StartSleeper() {
  std::fflush(nullptr);
  const pid_t child = ::fork();
  if (child == 0) {
    while (true) ::pause();
  }
  return child;
}

void Kill(pid_t child) {
  ::kill(child, SIGKILL);
  int status = 0;
  ::waitpid(child, &status, 0);
}

class TemporariesTest : public Hdf5Test {
 protected:
  // Creates the empty file `name` in the test folder; returns its path.
  std::string Touch(const std::string& name) const {
    std::ofstream(Path(name)) << "partial";
    return Path(name);
  }
  static std::string Tail(long pid, unsigned long long start, const std::string& host = "") {
    return (host.empty() ? ThisProcess().host : host) + "." + std::to_string(pid) + "." +
           std::to_string(start) + ".0";
  }
};

TEST_F(TemporariesTest, NameCarriesHostPidAndStartTime) {
  TraceFile file(Path("trace.h5"), false, "t", kVersion);
  const std::string name = std::filesystem::path(file.temporary_path()).filename().string();
  const auto start = ProcessStartTime(::getpid());
  ASSERT_TRUE(start.has_value());
  EXPECT_THAT(
      name, ::testing::StartsWith(".trace.h5.tmp." + ThisProcess().host + "." +
                                  std::to_string(::getpid()) + "." + std::to_string(*start) + "."));
  const auto owner =
      io_detail::ParseTemporarySuffix(name.substr(std::string(".trace.h5.tmp.").size()));
  EXPECT_EQ(owner.form, io_detail::TemporaryOwner::Form::kNew);
  EXPECT_EQ(owner.process.pid, ::getpid());
  EXPECT_EQ(owner.process.start, *start);
  EXPECT_EQ(owner.process.host, ThisProcess().host);
  char ns[64] = {};
  ASSERT_GT(::readlink("/proc/self/ns/pid", ns, sizeof ns - 1), 0);
  const std::string inode(ns);  // "pid:[4026531836]"
  EXPECT_THAT(ThisProcess().host, ::testing::EndsWith("~" + inode.substr(5, inode.size() - 6)));
  // A host name with dots parses from the right.
  const auto dotted = io_detail::ParseTemporarySuffix("node1.cluster.org.12.345.6");
  EXPECT_EQ(dotted.process.host, "node1.cluster.org");
  EXPECT_EQ(dotted.process.pid, 12);
  EXPECT_EQ(dotted.process.start, 345u);
  EXPECT_EQ(io_detail::ParseTemporarySuffix("123.4").form, io_detail::TemporaryOwner::Form::kOld);
  EXPECT_EQ(io_detail::ParseTemporarySuffix("x.y").form, io_detail::TemporaryOwner::Form::kNone);
  EXPECT_EQ(io_detail::ParseTemporarySuffix("h.1.2").form, io_detail::TemporaryOwner::Form::kNone);
}

// The next run removes what a SIGKILLed writer left, and says so.
TEST_F(TemporariesTest, KilledWritersTemporaryIsRemovedByTheNextRun) {
  const std::string path = Path("trace.h5");
  int ready[2];
  ASSERT_EQ(::pipe(ready), 0);
  std::fflush(nullptr);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    TraceFile file(path, false, "t", kVersion);
    auto run = file.BeginRun("hover", "", 1u, 1);
    for (long k = 0; k < 3000; ++k) run->OnSample(MakeSample(k));  // two chunks written
    const char byte = 1;
    (void)::write(ready[1], &byte, 1);
    while (true) ::pause();
  }
  char byte = 0;
  ASSERT_EQ(::read(ready[0], &byte, 1), 1);
  ::close(ready[0]);
  ::close(ready[1]);
  Kill(child);
  const std::vector<std::string> left = Temporaries();
  ASSERT_EQ(left.size(), 1u);
  EXPECT_THAT(left[0], HasSubstr("." + std::to_string(child) + "."));

  const TemporaryCleanup cleanup = RemoveDeadTemporaries(path);
  EXPECT_THAT(cleanup.removed, ElementsAre(Path(left[0])));
  EXPECT_GT(cleanup.removed_bytes, 100000u);  // the two chunks
  EXPECT_TRUE(Temporaries().empty());
  const std::string line = DescribeCleanup(cleanup);
  EXPECT_THAT(line, HasSubstr("removed 1 temporary"));
  EXPECT_THAT(line, HasSubstr(Path(left[0])));
  EXPECT_EQ(line.find('\n'), std::string::npos);
}

TEST_F(TemporariesTest, LiveProcessesAndOtherHostsAreNeverTouched) {
  const std::string path = Path("trace.h5");
  const pid_t sleeper = StartSleeper();
  ASSERT_GT(sleeper, 0);
  const auto sleeper_start = ProcessStartTime(sleeper);
  ASSERT_TRUE(sleeper_start.has_value());
  TraceFile mine(path, false, "t", kVersion);  // this process's own temporary
  const std::string live = Touch(".trace.h5.tmp." + Tail(sleeper, *sleeper_start));
  // The same PID with another start time: a process that died, its PID reused.
  const std::string reused = Touch(".trace.h5.tmp." + Tail(sleeper, *sleeper_start + 1));
  const std::string foreign =
      Touch(".trace.h5.tmp." + Tail(sleeper, *sleeper_start + 1, "other-host"));
  // This host's name in another PID namespace (a container on the host's
  // network): its PIDs are not ours to judge.
  const std::string& me = ThisProcess().host;
  const std::string other_namespace = Touch(
      ".trace.h5.tmp." + Tail(sleeper, *sleeper_start + 1, me.substr(0, me.find('~')) + "~1"));
  const std::string old_form = Touch(".trace.h5.tmp.999999.0");
  const std::string other_output = Touch(".other.h5.tmp." + Tail(sleeper, *sleeper_start + 1));
  const TemporaryCleanup cleanup = RemoveDeadTemporaries(path);
  Kill(sleeper);
  EXPECT_THAT(cleanup.removed, ElementsAre(reused));
  EXPECT_THAT(cleanup.old_form, ElementsAre(old_form));
  EXPECT_TRUE(cleanup.unremovable.empty());
  EXPECT_TRUE(Exists(mine.temporary_path()));
  EXPECT_TRUE(Exists(live));
  EXPECT_FALSE(Exists(reused));
  EXPECT_TRUE(Exists(foreign));
  EXPECT_TRUE(Exists(other_namespace));
  EXPECT_TRUE(Exists(old_form));
  EXPECT_TRUE(Exists(other_output));
  EXPECT_THAT(DescribeCleanup(cleanup),
              HasSubstr("kept 1 temporary named by an older stewart-run"));
}

// A --resume folder: the partial point files of any point.
TEST_F(TemporariesTest, PartialPointFilesOfAResumeFolder) {
  const pid_t dead = StartSleeper();
  ASSERT_GT(dead, 0);
  const auto start = ProcessStartTime(dead);
  ASSERT_TRUE(start.has_value());
  Kill(dead);
  const std::string partial = Touch(".3.h5.tmp." + Tail(dead, *start));
  const std::string kept_point = Touch("2.h5");
  const std::string old_form = Touch(".4.h5.tmp.123.7");
  const TemporaryCleanup cleanup = RemoveDeadTemporariesIn(dir_);
  EXPECT_THAT(cleanup.removed, ElementsAre(partial));
  EXPECT_THAT(cleanup.old_form, ElementsAre(old_form));
  EXPECT_FALSE(Exists(partial));
  EXPECT_TRUE(Exists(kept_point));
  EXPECT_EQ(DescribeCleanup(TemporaryCleanup{}), "");
}

TEST(MessageText, BytesAndLists) {
  EXPECT_EQ(FormatBytes(0), "0 B");
  EXPECT_EQ(FormatBytes(999), "999 B");
  EXPECT_EQ(FormatBytes(1000), "1.00 kB");
  EXPECT_EQ(FormatBytes(6'123'456), "6.12 MB");
  EXPECT_EQ(FormatBytes(41'234'000'000), "41.2 GB");
  EXPECT_EQ(FormatBytes(999'600), "1.00 MB");
  EXPECT_EQ(FormatBytes(523'000'000'000'000), "523 TB");
  EXPECT_EQ(ListSome({"a", "b", "c", "d", "e"}, 3), "a, b, c and 2 more");
  EXPECT_EQ(ListSome({"a", "b"}, 3), "a, b");
}

}  // namespace
}  // namespace stewart::trace_test
