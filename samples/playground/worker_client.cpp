#include "worker_client.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>

namespace wrinkle::playground {
namespace {

using Clock = std::chrono::steady_clock;

// Waits until `fd` is readable or `until`; false on timeout.
bool waitReadable(int fd, Clock::time_point until) {
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(until - Clock::now());
    pollfd p{.fd = fd, .events = POLLIN};
    const int n = ::poll(&p, 1, int(std::max<long long>(left.count(), 0)));
    if (n > 0) return true;
    if (n == 0) return false;
    if (errno != EINTR) return true;  // let the read report the error
  }
}

}  // namespace

WorkerClient::~WorkerClient() {
  if (pid_ <= 0) return;
  if (busy_) {
    kill();  // it may be stuck in a shader: no polite ending
    return;
  }
  ::close(toWorker_);  // EOF: the worker tears down Vulkan and exits
  ::close(fromWorker_);
  int status = 0;
  for (int i = 0; i < 200 && ::waitpid(pid_, &status, WNOHANG) == 0; ++i) ::usleep(10000);
  if (::waitpid(pid_, &status, WNOHANG) == 0) {
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, &status, 0);
  }
}

void WorkerClient::kill() {
  if (pid_ > 0) {
    ::kill(pid_, SIGKILL);
    int status = 0;
    while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
  }
  if (toWorker_ >= 0) ::close(toWorker_);
  if (fromWorker_ >= 0) ::close(fromWorker_);
  toWorker_ = fromWorker_ = -1;
  pid_ = 0;
  busy_ = ready_ = false;
  lastHeapKiB_ = -1;
  pastValidation_ += lastValidation_;
  lastValidation_ = 0;
}

RenderOutcome WorkerClient::fail(const std::string& message) {
  kill();
  return {.kind = RenderOutcome::Kind::Failed, .message = message};
}

Status WorkerClient::ensureStarted() {
  if (pid_ <= 0)
    if (Status s = spawn(); !s) return s;
  return ready_ ? Status{} : awaitReady();
}

Status WorkerClient::spawn() {
  int request[2], reply[2];
  if (::pipe2(request, O_CLOEXEC) != 0) return Error{std::string("pipe: ") + std::strerror(errno)};
  if (::pipe2(reply, O_CLOEXEC) != 0) {
    ::close(request[0]);
    ::close(request[1]);
    return Error{std::string("pipe: ") + std::strerror(errno)};
  }
  std::vector<std::string> args = {"/proc/self/exe", "--worker"};
  if (options_.validation) args.push_back("--validation");
  if (!options_.device.empty()) args.insert(args.end(), {"--device", options_.device});
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) {
    for (int fd : {request[0], request[1], reply[0], reply[1]}) ::close(fd);
    return Error{std::string("fork: ") + std::strerror(errno)};
  }
  if (pid == 0) {
    // In the child only async-signal-safe calls until exec. The worker dies with its parent, so
    // a killed playground never leaves a shader spinning.
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(1);
    // Via fds above 10 first: a pipe end that already is 3 or 4 would keep its close-on-exec
    // flag through a dup2 onto itself.
    const int in = ::fcntl(request[0], F_DUPFD, 10), out = ::fcntl(reply[1], F_DUPFD, 10);
    if (in < 0 || out < 0 || ::dup2(in, 3) < 0 || ::dup2(out, 4) < 0) ::_exit(126);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  ::close(request[0]);
  ::close(reply[1]);
  pid_ = pid;
  ready_ = false;
  lastHeapKiB_ = -1;
  toWorker_ = request[1];
  fromWorker_ = reply[0];
  // A worker that exits must not kill the parent with SIGPIPE on the next write.
  ::signal(SIGPIPE, SIG_IGN);
  return {};
}

Status WorkerClient::awaitReady() {
  std::uint32_t ready = 0;
  if (!waitReadable(fromWorker_, Clock::now() + options_.startTimeout)) {
    kill();
    return Error{"the render worker did not start within " +
                 std::to_string(options_.startTimeout.count()) + " ms"};
  }
  if (!readAll(fromWorker_, &ready, sizeof(ready)) || ready != kReadyMagic) {
    // A failed Context::create sends an error reply instead of the ready word.
    std::string why = "the render worker could not start";
    RenderReply r;
    r.magic = ready;
    if (ready == kReplyMagic && readAll(fromWorker_, &r.ok, sizeof(r) - sizeof(r.magic)) &&
        r.messageBytes < 65536) {
      std::string message(r.messageBytes, '\0');
      if (readAll(fromWorker_, message.data(), message.size())) why += ": " + message;
    }
    kill();
    return Error{why};
  }
  ready_ = true;
  return {};
}

std::optional<WorkerRestart> WorkerClient::restartIfOverBudget() {
  const std::int64_t budget = heapBudgetKiB();
  if (busy_ || pid_ <= 0 || budget <= 0 || lastHeapKiB_ <= budget) return std::nullopt;
  WorkerRestart restart{.oldPid = pid_, .heapKiB = lastHeapKiB_, .budgetKiB = budget};
  kill();
  if (spawn()) restart.newPid = pid_;
  return restart;
}

void WorkerClient::noteReply(const RenderReply& reply, RenderOutcome& outcome) {
  outcome.workerLiveObjects = reply.liveObjects;
  outcome.workerHeapKiB = lastHeapKiB_ = reply.heapKiB;
  outcome.workerResidentKiB = reply.residentKiB;
  outcome.workerFds = reply.openFds;
  outcome.workerPid = pid_;
}

Status WorkerClient::submit(const RenderRequest& request, const std::string& file) {
  if (busy_) return Error{"a render is already in flight"};
  if (Status s = ensureStarted(); !s) return s;
  RenderRequest r = request;
  r.fileBytes = std::uint32_t(file.size());
  if (!writeAll(toWorker_, &r, sizeof(r)) || !writeAll(toWorker_, file.data(), file.size())) {
    kill();
    return Error{"the render worker stopped reading requests"};
  }
  busy_ = true;
  deadline_ = Clock::now() + options_.deadline;
  return {};
}

std::optional<RenderOutcome> WorkerClient::poll(std::chrono::milliseconds wait) {
  if (!busy_) return std::nullopt;
  const auto until = std::min(Clock::now() + wait, deadline_);
  if (!waitReadable(fromWorker_, until)) {
    if (Clock::now() < deadline_) return std::nullopt;
    const pid_t killed = pid_;
    kill();
    return RenderOutcome{.kind = RenderOutcome::Kind::TimedOut,
                         .message = "shader did not finish within " +
                                    std::to_string(options_.deadline.count()) +
                                    " ms (endless loop?); if it is only slow (a large "
                                    "--size), raise --deadline-ms",
                         .killedPid = killed};
  }
  // The reply has begun: the rest follows at once (the worker writes it in one go).
  RenderReply reply;
  if (!readAll(fromWorker_, &reply, sizeof(reply)) || reply.magic != kReplyMagic)
    return fail("the render worker died during the render");
  busy_ = false;
  lastValidation_ = reply.validationMessages;
  if (!reply.ok) {
    std::string message(std::min<std::uint32_t>(reply.messageBytes, 65536), '\0');
    if (!readAll(fromWorker_, message.data(), message.size()))
      return fail("the render worker died");
    RenderOutcome failed{.kind = RenderOutcome::Kind::Failed,
                         .message = message,
                         .validationMessages = reply.validationMessages};
    noteReply(reply, failed);
    return failed;
  }
  RenderOutcome rendered = readRendered(reply);
  if (rendered.kind == RenderOutcome::Kind::Rendered) noteReply(reply, rendered);
  return rendered;
}

RenderOutcome WorkerClient::readRendered(const RenderReply& reply) {
  RenderOutcome out{.kind = RenderOutcome::Kind::Rendered,
                    .error = {reply.errorPixels, reply.errorMean, reply.errorP95, reply.errorMax},
                    .gpuMs = reply.gpuMs,
                    .renderMs = reply.renderMs,
                    .validationMessages = reply.validationMessages};
  const int w = int(reply.width), h = int(reply.height);
  out.pixels = ImageData::make(w, h, 4, PixelType::U8);
  out.heat = ImageData::make(w, h, 4, PixelType::U8);
  if (!readAll(fromWorker_, out.pixels.pixels.data(), out.pixels.byteSize()) ||
      !readAll(fromWorker_, out.heat.pixels.data(), out.heat.byteSize()))
    return fail("the render worker died while sending the pixels");
  if (reply.hasNormals) {
    out.normals = ImageData::make(w, h, 4, PixelType::F32);
    out.referenceNormals = ImageData::make(w, h, 4, PixelType::F32);
    if (!readAll(fromWorker_, out.normals.pixels.data(), out.normals.byteSize()) ||
        !readAll(fromWorker_, out.referenceNormals.pixels.data(), out.referenceNormals.byteSize()))
      return fail("the render worker died while sending the normals");
  }
  return out;
}

RenderOutcome WorkerClient::render(const RenderRequest& request, const std::string& file) {
  if (Status s = submit(request, file); !s)
    return {.kind = RenderOutcome::Kind::Failed, .message = s.error().message};
  for (;;)
    if (auto outcome = poll(std::chrono::milliseconds(100))) return std::move(*outcome);
}

}  // namespace wrinkle::playground
