#include "stewart/io/temporary_registry.h"

#include <unistd.h>

#include <atomic>
#include <cstring>

namespace stewart::io_detail {
namespace {

constexpr int kMaxTemporaries = 64;
constexpr std::size_t kMaxTemporaryPath = 4096;
enum SlotState : int { kSlotFree = 0, kSlotFilling = 1, kSlotLive = 2 };

struct TemporarySlot {
  std::atomic<int> state;
  char path[kMaxTemporaryPath];
};
static_assert(std::atomic<int>::is_always_lock_free, "signal safety needs lock-free atomics");

TemporarySlot g_temporaries[kMaxTemporaries];  // zero-initialised: all free

}  // namespace

int RegisterTemporary(const std::string& path) {
  if (path.size() + 1 > kMaxTemporaryPath) return -1;
  for (int i = 0; i < kMaxTemporaries; ++i) {
    int expected = kSlotFree;
    if (g_temporaries[i].state.compare_exchange_strong(expected, kSlotFilling)) {
      std::memcpy(g_temporaries[i].path, path.c_str(), path.size() + 1);
      g_temporaries[i].state.store(kSlotLive);
      return i;
    }
  }
  return -1;
}

void UnregisterTemporary(int slot) {
  if (slot >= 0) g_temporaries[slot].state.store(kSlotFree);
}

void UnlinkRegisteredTemporaries() noexcept {
  for (TemporarySlot& slot : g_temporaries) {
    if (slot.state.load() == kSlotLive) ::unlink(slot.path);
  }
}

}  // namespace stewart::io_detail
