#include "stewart/io/temporary_names.h"

#include <unistd.h>

#include <cctype>
#include <fstream>
#include <limits>
#include <sstream>
#include <vector>

namespace stewart::io_detail {
namespace {

// The host's name, sanitised, and the PID namespace's inode: containers
// that share a host name (Kubernetes pods on the host's network) each number
// their processes apart, so a PID means something only within its namespace.
std::string MachineName() {
  char name[256] = {};
  std::string host = ::gethostname(name, sizeof name - 1) == 0 && name[0] != '\0'
                         ? std::string(name)
                         : std::string("unknown-host");
  for (char& c : host) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (!std::isalnum(u) && c != '-' && c != '_' && c != '.') c = '_';
  }
  char link[64] = {};
  const ssize_t n = ::readlink("/proc/self/ns/pid", link, sizeof link - 1);
  const std::string ns(link, n > 0 ? static_cast<std::size_t>(n) : 0);  // "pid:[4026531836]"
  const std::size_t open = ns.find('['), close = ns.find(']');
  if (open != std::string::npos && close != std::string::npos && close > open + 1) {
    host += "~" + ns.substr(open + 1, close - open - 1);
  }
  return host;
}

// A non-empty string of decimal digits, as a number that fits.
std::optional<unsigned long long> Digits(const std::string& text) {
  if (text.empty() || text.size() > 19) return std::nullopt;
  unsigned long long value = 0;
  for (char c : text) {
    if (c < '0' || c > '9') return std::nullopt;
    value = value * 10 + static_cast<unsigned long long>(c - '0');
  }
  return value;
}

std::vector<std::string> SplitDots(const std::string& text) {
  std::vector<std::string> parts;
  std::size_t begin = 0;
  while (true) {
    const std::size_t dot = text.find('.', begin);
    parts.push_back(text.substr(begin, dot == std::string::npos ? std::string::npos : dot - begin));
    if (dot == std::string::npos) return parts;
    begin = dot + 1;
  }
}

}  // namespace

std::optional<unsigned long long> ProcessStartTime(long pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(in, line)) return std::nullopt;
  // Field 2, the command, is in parentheses and may hold spaces and ')'.
  const std::size_t close = line.rfind(')');
  if (close == std::string::npos) return std::nullopt;
  std::istringstream fields(line.substr(close + 1));
  std::string field;
  for (int k = 3; k <= 22; ++k) {  // fields 3 … 22
    if (!(fields >> field)) return std::nullopt;
  }
  return Digits(field);
}

const ProcessMark& ThisProcess() {
  // Computed once: the host's name and the start time do not change while
  // the process lives (a fork gets its own PID, so the PID is read anew).
  static const ProcessMark base = [] {
    ProcessMark m;
    m.host = MachineName();
    return m;
  }();
  thread_local ProcessMark mark;
  const long pid = static_cast<long>(::getpid());
  if (mark.pid != pid) {
    mark.host = base.host;
    mark.pid = pid;
    mark.start = ProcessStartTime(pid).value_or(0);
  }
  return mark;
}

std::string TemporarySuffix(long n) {
  const ProcessMark& me = ThisProcess();
  return me.host + "." + std::to_string(me.pid) + "." + std::to_string(me.start) + "." +
         std::to_string(n);
}

TemporaryOwner ParseTemporarySuffix(const std::string& suffix) {
  const std::vector<std::string> parts = SplitDots(suffix);
  TemporaryOwner owner;
  const std::size_t k = parts.size();
  if (k == 2) {  // <pid>.<n>
    const auto pid = Digits(parts[0]);
    if (pid && Digits(parts[1]) && *pid <= std::numeric_limits<long>::max()) {
      owner.form = TemporaryOwner::Form::kOld;
      owner.process.pid = static_cast<long>(*pid);
    }
    return owner;
  }
  if (k < 4) return owner;
  const auto pid = Digits(parts[k - 3]);
  const auto start = Digits(parts[k - 2]);
  if (!pid || !start || !Digits(parts[k - 1]) || *pid > std::numeric_limits<long>::max()) {
    return owner;
  }
  std::string host = parts[0];
  for (std::size_t i = 1; i + 3 < k; ++i) host += "." + parts[i];
  if (host.empty()) return owner;
  owner.form = TemporaryOwner::Form::kNew;
  owner.process = {host, static_cast<long>(*pid), *start};
  return owner;
}

std::string KeptPathFor(const std::string& target) {
  const std::string ext = ".h5";
  const bool h5 = target.size() > ext.size() &&
                  target.compare(target.size() - ext.size(), ext.size(), ext) == 0;
  const ProcessMark& me = ThisProcess();
  return (h5 ? target.substr(0, target.size() - ext.size()) : target) + ".kept." + me.host + "." +
         std::to_string(me.pid) + "." + std::to_string(me.start) + ext;
}

}  // namespace stewart::io_detail
