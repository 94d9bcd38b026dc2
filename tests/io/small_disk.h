// Runs a check in a child process that sees a small tmpfs over a folder: a
// disk that fills after a few hundred KiB, without touching the machine's.
#pragma once

#include <fcntl.h>
#include <sched.h>
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <string>

#include <gtest/gtest.h>

namespace stewart::trace_test {

// Exit codes of the child of RunOnSmallDisk.
constexpr int kChildPassed = 0;
constexpr int kChildFailed = 1;
constexpr int kChildCannotMount = 77;

// Enters a mount namespace of its own (as root; otherwise inside a user
// namespace mapping the caller to root, as `unshare -rm` does) and mounts a
// tmpfs of `size` ("256k") over `dir`. False when neither is allowed.
inline bool MountPrivateTmpfs(const std::string& dir, const std::string& size) {
  if (::unshare(CLONE_NEWNS) != 0) {
    const uid_t uid = ::getuid();
    const gid_t gid = ::getgid();
    if (::unshare(CLONE_NEWUSER | CLONE_NEWNS) != 0) return false;
    std::ofstream("/proc/self/setgroups") << "deny";
    std::ofstream("/proc/self/uid_map") << "0 " << uid << " 1";
    std::ofstream("/proc/self/gid_map") << "0 " << gid << " 1";
  }
  return ::mount(nullptr, "/", nullptr, MS_REC | MS_PRIVATE, nullptr) == 0 &&
         ::mount("tmpfs", dir.c_str(), "tmpfs", 0, ("size=" + size).c_str()) == 0;
}

// Runs `check` in a forked child on a tmpfs of `size` mounted over `dir`;
// the child exits with kChildPassed when `check` returns true, through
// std::exit (so HDF5's exit handlers run and a crash there shows).
// Records a failure when the child fails or dies; skips the test when no
// tmpfs can be mounted.
inline void RunOnSmallDisk(const std::string& dir, const std::string& size,
                           const std::function<bool()>& check) {
  std::fflush(nullptr);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    if (!MountPrivateTmpfs(dir, size)) ::_exit(kChildCannotMount);
    std::exit(check() ? kChildPassed : kChildFailed);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  if (WIFEXITED(status) && WEXITSTATUS(status) == kChildCannotMount) {
    GTEST_SKIP() << "cannot mount a small tmpfs in a private mount namespace, neither as root "
                    "nor in a user namespace";
  }
  ASSERT_FALSE(WIFSIGNALED(status)) << "the child died of signal " << WTERMSIG(status);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), kChildPassed);
}

}  // namespace stewart::trace_test
