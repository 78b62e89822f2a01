#include "core/temporaries.h"

#include <signal.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <string>
#include <system_error>

namespace fs = std::filesystem;

namespace wrinkle {
namespace {

constexpr char kMarker[] = ".wrinkle-tmp-";

// The registered temporaries, readable from a signal handler: fixed storage, no allocation.
struct Slot {
  std::atomic<int> state{0};  // 0 free, 1 being filled or emptied, 2 registered
  char path[4096] = {};
};
std::array<Slot, 64> slots;
std::atomic<int> requested{0};
std::atomic<bool> deferring{false};
std::atomic<pid_t> installedBy{0};  // a forked child before its exec removes nothing of ours

int registerPath(const fs::path& p) {
  const std::string& text = p.native();
  if (text.size() >= sizeof(Slot::path)) return -1;
  for (std::size_t i = 0; i < slots.size(); ++i) {
    int expected = 0;
    if (!slots[i].state.compare_exchange_strong(expected, 1)) continue;
    std::memcpy(slots[i].path, text.c_str(), text.size() + 1);
    slots[i].state.store(2);
    return int(i);
  }
  return -1;  // full: the destructor still removes it, a signal does not
}

void unregister(int slot) {
  if (slot >= 0) slots[std::size_t(slot)].state.store(0);
}

// Async-signal-safe: unlink and rmdir only. Files first, then the (by then empty) folders.
void removeRegistered() {
  for (Slot& s : slots)
    if (s.state.load() == 2) ::unlink(s.path);
  for (Slot& s : slots)
    if (s.state.load() == 2) ::rmdir(s.path);
}

void onSignal(int signal) {
  if (::getpid() != installedBy.load()) {
    ::signal(signal, SIG_DFL);
    ::raise(signal);
    return;
  }
  if (deferring.load() && requested.load() == 0) {
    requested.store(signal);
    return;
  }
  removeRegistered();
  ::signal(signal, SIG_DFL);
  ::raise(signal);
}

}  // namespace

fs::path temporaryPath(const fs::path& final) {
  static std::atomic<unsigned> counter{0};
  std::string name = ".";
  name += final.stem().string();
  name += kMarker + std::to_string(::getpid()) + "-" + std::to_string(counter++);
  name += final.extension().string();
  return final.parent_path() / name;
}

Temporary::Temporary(fs::path path) : path_(std::move(path)), slot_(registerPath(path_)) {}

Temporary::Temporary(Temporary&& other) noexcept : path_(std::move(other.path_)), slot_(other.slot_) {
  other.path_.clear();
  other.slot_ = -1;
}

Temporary::~Temporary() {
  if (!path_.empty()) {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  unregister(slot_);
}

void Temporary::release() {
  unregister(slot_);
  slot_ = -1;
  path_.clear();
}

void installInterruptHandler(bool defer) {
  deferring.store(defer);
  installedBy.store(::getpid());
  struct sigaction action {};
  action.sa_handler = onSignal;
  sigemptyset(&action.sa_mask);
  for (int signal : {SIGINT, SIGTERM, SIGHUP}) ::sigaction(signal, &action, nullptr);
}

int interruptRequested() { return requested.load(); }

void removeStaleTemporaries(const fs::path& dir) {
  std::error_code ec;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir.empty() ? fs::path(".") : dir, ec)) {
    const std::string name = entry.path().filename().string();
    const std::size_t at = name.find(kMarker);
    if (name.empty() || name[0] != '.' || at == std::string::npos) continue;
    const long pid = std::strtol(name.c_str() + at + sizeof(kMarker) - 1, nullptr, 10);
    if (pid <= 0 || pid == ::getpid()) continue;
    if (::kill(pid_t(pid), 0) == 0 || errno != ESRCH) continue;  // alive (or not ours to ask)
    std::error_code ignored;
    fs::remove_all(entry.path(), ignored);
  }
}

}  // namespace wrinkle
