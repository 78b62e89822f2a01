// The parent's side of the render worker (worker.h): starts `wrinkle-playground --worker` with
// two pipes, sends a request, and waits for the reply against a deadline. On the deadline the
// worker is sent SIGKILL (no Vulkan teardown: a stuck lavapipe device would block it), reaped,
// and a fresh one is started for the next render.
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
};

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
};

class WorkerClient {
 public:
  explicit WorkerClient(WorkerOptions options) : options_(std::move(options)) {}
  ~WorkerClient();
  WorkerClient(const WorkerClient&) = delete;
  WorkerClient& operator=(const WorkerClient&) = delete;

  /// Starts the worker if none runs and waits for its device; an Error if it cannot start.
  Status ensureStarted();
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
  RenderOutcome fail(const std::string& message);
  RenderOutcome readRendered(const RenderReply& reply);  // the payload of an ok reply

  WorkerOptions options_;
  pid_t pid_ = 0;
  int toWorker_ = -1, fromWorker_ = -1;
  bool busy_ = false;
  std::chrono::steady_clock::time_point deadline_;
  std::uint32_t pastValidation_ = 0, lastValidation_ = 0;
};

}  // namespace wrinkle::playground
