// Internal to lib/stewart/io/: the names of temporary and kept files, which
// say which process wrote them, so that a later run can tell the
// temporaries of dead processes from those of live ones (no HDF5).
//
//   <folder>/.<basename>.tmp.<host>.<pid>.<start>.<n>
//
// <host> is this machine's name (characters other than letters, digits,
// '-', '_' and '.' replaced by '_') and "~<inode>" of its PID namespace
// (e.g. "node1~4026531836"), <pid> the writing process, <start> its
// start time (field 22 of /proc/<pid>/stat: clock ticks since boot; a later
// process with the same PID starts later), <n> a counter of the process's
// temporaries. Output folders may be shared by a cluster's nodes and PIDs
// are reused: the host and the start time make the name's process unique.
// The old form, "<folder>/.<basename>.tmp.<pid>.<n>", records neither.
#pragma once

#include <optional>
#include <string>

namespace stewart::io_detail {

/// The process that writes a file.
struct ProcessMark {
  std::string host;  // sanitised host name and PID namespace
  long pid = 0;
  unsigned long long start = 0;  // clock ticks since boot
};

/// This process. Its start time is 0 when /proc cannot be read.
const ProcessMark& ThisProcess();

/// The start time of process `pid` (field 22 of /proc/<pid>/stat), or none
/// when that file cannot be read.
std::optional<unsigned long long> ProcessStartTime(long pid);

/// The suffix after "<basename>.tmp." of this process's n-th temporary:
/// "<host>.<pid>.<start>.<n>".
std::string TemporarySuffix(long n);

/// What the tail of a temporary's name (after ".tmp.") says.
struct TemporaryOwner {
  enum class Form { kNew, kOld, kNone } form = Form::kNone;  // kNone: not a temporary's tail
  ProcessMark process;  // kNew: host, pid and start; kOld: pid only
};
TemporaryOwner ParseTemporarySuffix(const std::string& suffix);

/// Where a complete file is kept when it cannot be moved into `target`
/// (another run's file appeared there): "<target without .h5>.kept.<host>.
/// <pid>.<start>.h5", a name no clean-up of temporaries removes.
std::string KeptPathFor(const std::string& target);

}  // namespace stewart::io_detail
