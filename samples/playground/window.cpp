// The playground's window: watches the user's file (its content, every 100 ms), recompiles on a
// change, renders in the worker, and shows the last good image (or its error heat map) with the
// status and every method's numbers in a small panel.
// The window never waits on the worker: a render in flight is polled each turn of the loop.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <optional>
#include <sstream>

#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_vulkan.h>

#include "gpu/live_objects.h"
#include "image/image_data.h"
#include "options.h"
#include "playground.h"
#include "presenter.h"
#include "scene/scene.h"
#include "window.h"

namespace wrinkle::playground {
namespace {

using Clock = std::chrono::steady_clock;

std::optional<std::string> readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The background of the engine's scenes, sRGB-encoded, until the first render arrives.
ImageData blankImage(std::uint32_t width, std::uint32_t height) {
  ImageData img = ImageData::make(int(width), int(height), 4, PixelType::U8);
  const glm::vec4 bg = Scene{}.background;
  auto encode = [](float c) {
    const float s = c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
    return static_cast<std::uint8_t>(std::lround(std::clamp(s, 0.0f, 1.0f) * 255.0f));
  };
  const std::uint8_t px[4] = {encode(bg.r), encode(bg.g), encode(bg.b), 255};
  auto* p = img.data<std::uint8_t>();
  for (std::size_t i = 0; i < std::size_t(width) * height; ++i) std::memcpy(p + 4 * i, px, 4);
  return img;
}

// What the window asks the worker for: the shown method on every change of the file or of the
// method, and while the worker is otherwise idle the other methods of the ladder on the same
// version of the file, so that the panel's table holds them all. One request at a time.
class Renders {
 public:
  Renders(const Args& a, const RenderRequest& request, PanelState& panel)
      : a_(a), request_(request), panel_(panel), builder_(a.file),
        worker_({.deadline = std::chrono::milliseconds(a.deadlineMs),
                 .validation = a.scene.validation,
                 .device = a.scene.device,
                 .heapBudgetKiB = std::int64_t(a.workerHeapBudgetMiB) * 1024}),
        shaded_(blankImage(request.width, request.height)), heat_(shaded_) {}

  void fileChanged() {
    ++version_;
    for (MethodNumbers& n : panel_.numbers) n = {};  // measured on the old file
    methodChanged();
  }
  void methodChanged() {
    pending_ = true;
    queue_.clear();
    for (std::size_t i = 0; i < std::size(kLadder); ++i)
      if (int(i) != panel_.method && !panel_.numbers[i].measured) queue_.push_back(int(i));
  }
  // Submits what is due when the worker is free, and takes in what it finished. With nothing left
  // to do, a worker whose heap passed its budget is restarted (before the stats line, so that a
  // soak reading it finds the restart done).
  void step() {
    if (!worker_.busy() && pending_) {
      pending_ = false;
      submit(panel_.method, true);
    } else if (!worker_.busy() && !queue_.empty()) {
      const int next = queue_.front();
      queue_.erase(queue_.begin());
      submit(next, false);
    }
    std::optional<RenderOutcome> outcome = worker_.poll(std::chrono::milliseconds(0));
    if (outcome) take(*outcome);
    if (!worker_.busy() && !pending_ && queue_.empty()) restartIfOverBudget();
    if (outcome && a_.stats) reportStats(*outcome);
  }
  const ImageData& shown() const { return panel_.errorView ? heat_ : shaded_; }
  bool busy() const { return worker_.busy(); }
  pid_t workerPid() const { return worker_.pid(); }
  std::size_t validationMessages() const { return worker_.validationMessages(); }

 private:
  void submit(int method, bool shown) {
    RenderRequest r = request_;
    r.method = std::uint32_t(kLadder[method]);
    if (Status s = builder_.build(r, {kLadder[method]}); !s) {
      queue_.clear();  // the other methods include the same file
      panel_.error = s.error().message;
      panel_.status = "compile error";
      report(s.error().message);  // "error: FILE:LINE: ..." lines, once (stdout only)
    } else if (Status sent = worker_.submit(r, builder_.absoluteFile()); !sent) {
      panel_.error = sent.error().message;
      report("failed: " + sent.error().message);
    } else {
      inFlight_ = method;
      inFlightShown_ = shown;
      inFlightVersion_ = version_;
      if (shown) panel_.status = "rendering...";
    }
  }
  void take(RenderOutcome& outcome) {
    switch (outcome.kind) {
      case RenderOutcome::Kind::Rendered:
        if (inFlightVersion_ == version_) panel_.numbers[inFlight_] = {true, outcome.error, outcome.gpuMs};
        if (inFlightShown_) showRendered(outcome);
        report(errorLine(kLadder[inFlight_], outcome));
        if (a_.workerHeapBudgetMiB == 0) warmUp(outcome);
        break;
      case RenderOutcome::Kind::TimedOut:
        queue_.clear();
        panel_.error = outcome.message + "; the worker was killed and restarted";
        panel_.status = "timeout";
        report("timeout: " + outcome.message + "; killed worker pid " +
               std::to_string(outcome.killedPid));
        std::fprintf(stderr, "wrinkle-playground: %s\n", outcome.message.c_str());
        break;
      case RenderOutcome::Kind::Failed:
        queue_.clear();
        panel_.error = outcome.message;
        panel_.status = "render failed";
        report("failed: " + outcome.message);
        break;
    }
  }
  // Without --worker-heap-budget-mib each worker gets its own budget: an eighth above its heap
  // once it has measured one version of the file with every method (its pipelines, textures and
  // targets made; how much depends on the file, so a budget from another worker could be short).
  void warmUp(const RenderOutcome& outcome) {
    if (outcome.workerPid != warmupPid_) {  // a fresh worker (a restart, a timeout)
      warmupPid_ = outcome.workerPid;
      warmupMethods_ = 0;
      worker_.setHeapBudgetKiB(0);
    }
    if (worker_.heapBudgetKiB() > 0 || inFlightVersion_ != version_) return;
    if (warmupVersion_ != version_) warmupMethods_ = 0;
    warmupVersion_ = version_;
    warmupMethods_ |= 1u << inFlight_;
    if (warmupMethods_ != (1u << std::size(kLadder)) - 1) return;
    worker_.setHeapBudgetKiB(warmupHeapBudgetKiB(outcome.workerHeapKiB));
    report("worker heap budget: " + std::to_string(worker_.heapBudgetKiB()) +
           " KiB, an eighth above its heap after its first whole ladder (" +
           std::to_string(outcome.workerHeapKiB) + " KiB; pid " + std::to_string(warmupPid_) + ")");
  }
  void restartIfOverBudget() {
    const std::optional<WorkerRestart> r = worker_.restartIfOverBudget();
    if (!r) return;
    report("worker restarted while idle: its heap in use, " + std::to_string(r->heapKiB) +
           " KiB, passed the budget of " + std::to_string(r->budgetKiB) + " KiB (pid " +
           std::to_string(r->oldPid) + ", now " + std::to_string(r->newPid) + ")");
  }
  // The worker's figures as it sent them with its reply; "restarted" after a timeout.
  static void reportStats(const RenderOutcome& outcome) {
    auto worker = [](std::int64_t n) { return n < 0 ? std::string("restarted") : std::to_string(n); };
    report("stats: live Vulkan objects: worker " + worker(outcome.workerLiveObjects) + ", window " +
           liveVulkanObjectsSummary() + "; heap in use: worker " + worker(outcome.workerHeapKiB) +
           " KiB, window " + std::to_string(heapInUseKiB()) + " KiB; worker pid " +
           std::to_string(outcome.workerPid) + ", resident " + worker(outcome.workerResidentKiB) +
           " KiB, fds " + worker(outcome.workerFds));
  }
  void showRendered(RenderOutcome& outcome) {
    shaded_ = std::move(outcome.pixels);
    heat_ = std::move(outcome.heat);
    panel_.renders++;
    panel_.renderMs = outcome.renderMs;
    panel_.error.clear();
    panel_.status = "rendered";
    if (!a_.watchOut.empty())
      if (Status s = writeImage(a_.watchOut, shown()); !s) report("failed: " + s.error().message);
    report("rendered " + std::to_string(panel_.renders));
  }

  const Args& a_;
  const RenderRequest request_;
  PanelState& panel_;
  ShaderBuilder builder_;
  WorkerClient worker_;
  ImageData shaded_, heat_;
  bool pending_ = false;
  std::vector<int> queue_;  // kLadder indices still to measure on this version of the file
  int version_ = 0;  // of the file: a change makes every number stale
  int inFlight_ = 0, inFlightVersion_ = 0;
  bool inFlightShown_ = false;
  pid_t warmupPid_ = 0;           // the worker warming up, or warmed up (its budget set)
  int warmupVersion_ = -1;        // the version of the file it is measuring
  std::uint32_t warmupMethods_ = 0;  // bits of kLadder: the methods it measured on that version
};

}  // namespace

int runWindow(const Args& a, const RenderRequest& request) {
  auto window = samples::Window::create({.width = int(request.width),
                                         .height = int(request.height),
                                         .title = "wrinkle-playground - " + a.file,
                                         .context = {.validation = a.scene.validation,
                                                     .device = a.scene.device,
                                                     .appName = "wrinkle-playground"}});
  if (!window) {
    std::fprintf(stderr, "wrinkle-playground: error: %s\n", window.error().message.c_str());
    return kExitRenderFailed;
  }
  GLFWwindow* w = (*window)->handle();
  static bool uiVisible = true;
  glfwSetKeyCallback(w, [](GLFWwindow* win, int key, int, int action, int) {
    if (action != GLFW_PRESS) return;
    if (key == GLFW_KEY_ESCAPE) glfwSetWindowShouldClose(win, GLFW_TRUE);
    if (key == GLFW_KEY_H && !ImGui::GetIO().WantCaptureKeyboard) uiVisible = !uiVisible;
  });
  auto presenter = samples::Presenter::create((*window)->context(), w, (*window)->surface(),
                                              {.vsync = !a.noVsync});
  if (!presenter) {
    std::fprintf(stderr, "wrinkle-playground: error: %s\n", presenter.error().message.c_str());
    return kExitRenderFailed;
  }

  PanelState panel{.errorView = a.view == "error", .errorScale = a.errorScale};
  for (std::size_t i = 0; i < std::size(kLadder); ++i)
    if (kLadder[i] == BumpMethod(request.method)) panel.method = int(i);
  Renders renders(a, request, panel);
  std::optional<std::string> lastText;
  auto lastPoll = Clock::now() - std::chrono::seconds(1);
  int frames = 0;
  while (!glfwWindowShouldClose(w)) {
    glfwPollEvents();
    if (Clock::now() - lastPoll >= std::chrono::milliseconds(100)) {
      lastPoll = Clock::now();
      auto text = readText(a.file);
      if (text != lastText) {
        lastText = text;
        renders.fileChanged();
      }
    }
    renders.step();

    ImGui_ImplVulkan_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    if (uiVisible && drawPanel(a, panel, renders.workerPid())) renders.methodChanged();
    ImGui::Render();
    auto presented = (*presenter)->present(renders.shown(), uiVisible ? ImGui::GetDrawData() : nullptr);
    if (!presented) {
      std::fprintf(stderr, "wrinkle-playground: error: %s\n", presented.error().message.c_str());
      return kExitRenderFailed;
    }
    if (a.frames > 0 && ++frames >= a.frames) break;
    // Redraws are cheap but not free: the worker shares the two cores. Input wakes the loop.
    glfwWaitEventsTimeout(renders.busy() ? 0.02 : 0.05);
  }
  presenter->reset();
  const std::size_t messages =
      (*window)->context().validationMessageCount() + renders.validationMessages();
  window->reset();
  if (messages > 0) {
    std::fprintf(stderr, "wrinkle-playground: %zu validation messages\n", messages);
    return kExitRenderFailed;
  }
  return kExitOk;
}

}  // namespace wrinkle::playground
