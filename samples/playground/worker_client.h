// The parent's side of the render worker (worker.h): starts `wrinkle-playground --worker` with
// two pipes, sends a request, and waits for the reply against a deadline. On the deadline the
// worker is sent SIGKILL (no Vulkan teardown: a stuck lavapipe device would block it), reaped,
// and a fresh one is started for the next render.
//
// A worker's heap grows with every new version of the user's file (lavapipe's, ~70-140 KiB a
// reload: docs/platform.md), so once the heap in use it reports passes a budget the worker is
// restarted, but only while it is idle: between requests it holds nothing but caches, so the next
// render is the same from a fresh one (it compiles its pipelines again, as after every edit).
#pragma once

#include <sys/types.h>

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/error.h"
#include "image/image_data.h"
#include "image/normal_error.h"
#include "worker.h"

namespace wrinkle::playground {

struct WorkerOptions {
  std::chrono::milliseconds deadline{2000};
  std::chrono::milliseconds startTimeout{20000};  // instance + device, with validation
  bool validation = false;
  std::string device;
  // Restart the worker, while idle, once the heap in use it reported passes this (KiB); 0: none
  // until setHeapBudgetKiB.
  std::int64_t heapBudgetKiB = 0;
};

/// The budget a warm-up sets: an eighth above the worker's heap once it has measured one version
/// of the file with every method (each method's pipelines, textures and targets made). At 64x64
/// that is ~8 MiB above ~62.7 MiB (ripples.glsl; bricks.glsl holds 13 MiB more); at 512x512 ~12
/// MiB above ~99 MiB.
constexpr std::int64_t warmupHeapBudgetKiB(std::int64_t warmupHeapKiB) {
  return warmupHeapKiB + warmupHeapKiB / 8;
}

/// How one render ended.
struct RenderOutcome {
  enum class Kind { Rendered, TimedOut, Failed } kind = Kind::Failed;
  ImageData pixels;     // Rendered: the method's image
  ImageData heat;       // Rendered: the angle to the reference, heat-mapped
  ImageData normals, referenceNormals;  // Rendered, when the request asked for them
  AngleStats error;     // Rendered: the angle to the reference, in degrees
  double gpuMs = 0;     // Rendered: the method's GPU time per frame (NaN without timestamps)
  std::string message;  // TimedOut / Failed: what to tell the user
  pid_t killedPid = 0;  // TimedOut: the worker that was killed
  double renderMs = 0;  // as the worker measured it
  std::uint32_t validationMessages = 0;
  std::int64_t workerLiveObjects = -1;  // Rendered, Failed: as the worker counted them
  std::int64_t workerHeapKiB = -1;       // Rendered, Failed: the worker's heap in use after it
  std::int64_t workerResidentKiB = -1;   // Rendered, Failed: its resident memory then
  std::int64_t workerFds = -1;           // Rendered, Failed: its open file descriptors then
  pid_t workerPid = 0;                   // Rendered, Failed: the worker that replied
};

/// What restartIfOverBudget did.
struct WorkerRestart {
  pid_t oldPid = 0, newPid = 0;  // newPid 0: the new one failed to start (the next submit retries)
  std::int64_t heapKiB = 0, budgetKiB = 0;
};

class WorkerClient {
 public:
  explicit WorkerClient(WorkerOptions options) : options_(std::move(options)) {}
  ~WorkerClient();
  WorkerClient(const WorkerClient&) = delete;
  WorkerClient& operator=(const WorkerClient&) = delete;

  /// Starts the worker if none runs and waits for its device; an Error if it cannot start.
  Status ensureStarted();
  /// When no render is in flight and the heap the worker last reported is above the budget: ends
  /// it (SIGKILL: it only waits for a request) and starts a fresh one without waiting for its
  /// device (the next submit does). The caller calls it only when it has nothing to submit.
  std::optional<WorkerRestart> restartIfOverBudget();
  /// The heap budget in KiB; 0: none (yet).
  std::int64_t heapBudgetKiB() const { return options_.heapBudgetKiB; }
  void setHeapBudgetKiB(std::int64_t kib) { options_.heapBudgetKiB = kib; }
  /// Sends a render; poll() then reports its end. One render at a time.
  Status submit(const RenderRequest& request, const std::string& file);
  bool busy() const { return busy_; }
  /// Waits up to `wait` for the reply of the render in flight; nothing while it is still within
  /// its deadline. Past the deadline the worker is killed and TimedOut returned.
  std::optional<RenderOutcome> poll(std::chrono::milliseconds wait);
  /// submit() and poll() until it ends.
  RenderOutcome render(const RenderRequest& request, const std::string& file);
  /// Validation messages the workers reported, summed over restarts.
  std::uint32_t validationMessages() const { return pastValidation_ + lastValidation_; }
  pid_t pid() const { return pid_; }

 private:
  void kill();  // SIGKILL, reap, forget the pipes
  Status spawn();       // fork and exec a worker; ready_ false until awaitReady
  Status awaitReady();  // its ready word, or its start-up error
  RenderOutcome fail(const std::string& message);
  RenderOutcome readRendered(const RenderReply& reply);  // the payload of an ok reply
  void noteReply(const RenderReply& reply, RenderOutcome& outcome);  // its memory figures

  WorkerOptions options_;
  pid_t pid_ = 0;
  int toWorker_ = -1, fromWorker_ = -1;
  bool busy_ = false, ready_ = false;
  std::chrono::steady_clock::time_point deadline_;
  std::int64_t lastHeapKiB_ = -1;  // as the running worker last reported it
  std::uint32_t pastValidation_ = 0, lastValidation_ = 0;
};

}  // namespace wrinkle::playground
