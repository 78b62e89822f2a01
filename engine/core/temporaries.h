// Temporary files beside an output, and what becomes of them when the run is stopped. Every
// writer puts its output under temporaryPath(final) and renames it into place once complete, so
// an interrupted run never leaves a half-written file where the output goes, and the old file
// stays intact. The temporaries themselves:
//  - SIGINT, SIGTERM, SIGHUP (installInterruptHandler): the handler removes every registered
//    temporary before the process ends, or, in a deferring run (bench, golden), only records the
//    request, so the run can finish what it writes (a second signal ends it at once, as above);
//  - SIGKILL cannot be caught: a temporary being written stays, hidden (".NAME.wrinkle-tmp-PID-N"),
//    and the next run that checks an output in that folder removes it (removeStaleTemporaries).
#pragma once

#include <filesystem>

namespace wrinkle {

/// "<dir>/.<stem>.wrinkle-tmp-<pid>-<n><ext>": the same folder (rename is atomic), hidden, unique
/// per process and call; the extension stays (image writers pick the format by it).
std::filesystem::path temporaryPath(const std::filesystem::path& final);

/// A temporary file or folder, registered for the interrupt handler while it exists; removed by
/// the destructor unless release()d (after the rename). A folder is removed with what is in it.
class Temporary {
 public:
  explicit Temporary(std::filesystem::path path);
  ~Temporary();
  Temporary(const Temporary&) = delete;
  Temporary& operator=(const Temporary&) = delete;
  Temporary(Temporary&& other) noexcept;
  Temporary& operator=(Temporary&&) = delete;

  const std::filesystem::path& path() const { return path_; }
  /// Forgets the path (it was renamed into place): neither the destructor nor a signal removes it.
  void release();

 private:
  std::filesystem::path path_;
  int slot_ = -1;
};

/// Installs the handler for SIGINT, SIGTERM and SIGHUP. With `defer`, the first signal only sets
/// interruptRequested(); without, or at the second, it removes the registered temporaries and ends
/// the process by that signal (a shell reports 128 + the signal: 130 for SIGINT).
void installInterruptHandler(bool defer = false);

/// The signal a deferring run was asked to stop by (0: none yet).
int interruptRequested();

/// Removes the temporaries in `dir` left by wrinkle processes that no longer exist (SIGKILL).
void removeStaleTemporaries(const std::filesystem::path& dir);

}  // namespace wrinkle
