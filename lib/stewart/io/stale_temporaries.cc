#include "stewart/io/stale_temporaries.h"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>
#include <system_error>

#include "stewart/io/message_text.h"
#include "stewart/io/output_path.h"
#include "stewart/io/temporary_names.h"

namespace stewart {

using namespace io_detail;

namespace {

constexpr char kMarker[] = ".tmp.";
constexpr std::size_t kShown = 3;  // paths named in the one line

// Whether the process `owner` (of this host) no longer runs: no process
// with its PID, or one that started at another time (the PID reused).
bool IsDead(const ProcessMark& owner) {
  const ProcessMark& me = ThisProcess();
  if (owner.pid == me.pid && owner.start == me.start) return false;
  if (const auto start = ProcessStartTime(owner.pid)) return *start != owner.start;
  // No /proc entry to read (hidden by hidepid, or gone): only ESRCH says gone.
  return owner.pid > 0 && ::kill(static_cast<pid_t>(owner.pid), 0) != 0 && errno == ESRCH;
}

// Sorts the temporary at `path`, whose name's tail after ".tmp." is
// `suffix`, into `cleanup`; removes it when its process is dead. False when
// the tail is not a temporary's.
bool Handle(const std::filesystem::path& path, const std::string& suffix,
            TemporaryCleanup* cleanup) {
  const TemporaryOwner owner = ParseTemporarySuffix(suffix);
  switch (owner.form) {
    case TemporaryOwner::Form::kNone:
      return false;
    case TemporaryOwner::Form::kOld:
      cleanup->old_form.push_back(path.string());
      return true;
    case TemporaryOwner::Form::kNew:
      break;
  }
  if (owner.process.host != ThisProcess().host || !IsDead(owner.process)) return true;
  std::error_code ec;
  const std::uintmax_t bytes = std::filesystem::file_size(path, ec);
  if (::unlink(path.c_str()) != 0) {
    cleanup->unremovable.push_back(path.string() + " (" + ErrnoText(errno) + ")");
    return true;
  }
  cleanup->removed.push_back(path.string());
  if (!ec) cleanup->removed_bytes += bytes;
  return true;
}

// Calls Handle on every regular file of `folder` whose name starts with
// `prefix` (with `prefix` empty: every ".<name>.tmp.<tail>").
TemporaryCleanup Scan(const std::string& folder, const std::string& prefix) {
  TemporaryCleanup cleanup;
  if (ThisProcess().start == 0) return cleanup;
  std::error_code ec;
  for (std::filesystem::directory_iterator it(folder, ec), end; !ec && it != end;
       it.increment(ec)) {
    const std::string name = it->path().filename().string();
    std::error_code type_error;
    if (name.size() < 2 || name[0] != '.' || !it->is_regular_file(type_error) ||
        it->is_symlink(type_error)) {
      continue;
    }
    if (!prefix.empty()) {
      if (name.compare(0, prefix.size(), prefix) == 0) {
        Handle(it->path(), name.substr(prefix.size()), &cleanup);
      }
      continue;
    }
    // Any ".<name>.tmp.<tail>": the first ".tmp." whose tail parses.
    for (std::size_t at = name.find(kMarker, 1); at != std::string::npos;
         at = name.find(kMarker, at + 1)) {
      if (Handle(it->path(), name.substr(at + sizeof kMarker - 1), &cleanup)) break;
    }
  }
  return cleanup;
}

std::string Temporaries(std::size_t n) {
  return std::to_string(n) + (n == 1 ? " temporary" : " temporaries");
}

}  // namespace

TemporaryCleanup RemoveDeadTemporaries(const std::string& target) {
  return Scan(FolderOf(target), "." + BasenameOf(target) + kMarker);
}

TemporaryCleanup RemoveDeadTemporariesIn(const std::string& folder) { return Scan(folder, ""); }

std::string DescribeCleanup(const TemporaryCleanup& cleanup) {
  std::string line;
  const auto add = [&line](const std::string& part) { line += (line.empty() ? "" : "; ") + part; };
  if (!cleanup.removed.empty()) {
    const bool one = cleanup.removed.size() == 1;
    add("removed " + Temporaries(cleanup.removed.size()) + " left by " + (one ? "a run" : "runs") +
        " of this host that no longer " + (one ? "runs" : "run") + " (" +
        FormatBytes(cleanup.removed_bytes) + "): " + ListSome(cleanup.removed, kShown));
  }
  if (!cleanup.unremovable.empty()) {
    add("cannot remove " + Temporaries(cleanup.unremovable.size()) +
        " of dead runs: " + ListSome(cleanup.unremovable, kShown));
  }
  if (!cleanup.old_form.empty()) {
    add("kept " + Temporaries(cleanup.old_form.size()) + " named by an older stewart-run " +
        "without host and start time, so whether its run still writes cannot be told: " +
        ListSome(cleanup.old_form, kShown) + " (remove by hand once no run writes there)");
  }
  return line;
}

}  // namespace stewart
