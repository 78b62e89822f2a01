// The playground's window: watches the user's file (its content, every 100 ms), recompiles on a
// change, renders in the worker, and shows the last good image with the status in a small panel.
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

  ShaderBuilder builder(a.file);
  WorkerClient worker({.deadline = std::chrono::milliseconds(a.deadlineMs),
                       .validation = a.scene.validation,
                       .device = a.scene.device});
  ImageData shaded = blankImage(request.width, request.height), heat = shaded;
  PanelState panel{.errorView = a.view == "error", .errorScale = a.errorScale};
  for (std::size_t i = 0; i < std::size(kLadder); ++i)
    if (kLadder[i] == BumpMethod(request.method)) panel.method = int(i);
  std::optional<std::string> lastText;
  bool pending = false;
  auto lastPoll = Clock::now() - std::chrono::seconds(1);
  int frames = 0;
  while (!glfwWindowShouldClose(w)) {
    glfwPollEvents();
    if (Clock::now() - lastPoll >= std::chrono::milliseconds(100)) {
      lastPoll = Clock::now();
      auto text = readText(a.file);
      if (text != lastText) {
        lastText = text;
        pending = true;
        for (MethodNumbers& n : panel.numbers) n = {};  // measured on the old file
      }
    }
    if (pending && !worker.busy()) {
      pending = false;
      RenderRequest r = request;
      r.method = std::uint32_t(kLadder[panel.method]);
      if (Status s = builder.build(r, {kLadder[panel.method]}); !s) {
        panel.error = s.error().message;
        panel.status = "compile error";
        report(s.error().message);  // "error: FILE:LINE: ..." lines, once (stdout only)
      } else if (Status sent = worker.submit(r, builder.absoluteFile()); !sent) {
        panel.error = sent.error().message;
        report("failed: " + sent.error().message);
      } else {
        panel.status = "rendering...";
      }
    }
    if (auto outcome = worker.poll(std::chrono::milliseconds(0))) {
      switch (outcome->kind) {
        case RenderOutcome::Kind::Rendered:
          shaded = std::move(outcome->pixels);
          heat = std::move(outcome->heat);
          panel.renders++;
          panel.renderMs = outcome->renderMs;
          panel.numbers[panel.method] = {true, outcome->error, outcome->gpuMs};
          panel.error.clear();
          panel.status = "rendered";
          if (!a.watchOut.empty())
            if (Status s = writeImage(a.watchOut, panel.errorView ? heat : shaded); !s)
              report("failed: " + s.error().message);
          report("rendered " + std::to_string(panel.renders));
          report(errorLine(kLadder[panel.method], *outcome));
          break;
        case RenderOutcome::Kind::TimedOut:
          panel.error = outcome->message + "; the worker was killed and restarted";
          panel.status = "timeout";
          report("timeout: " + outcome->message + "; killed worker pid " +
                 std::to_string(outcome->killedPid));
          std::fprintf(stderr, "wrinkle-playground: %s\n", outcome->message.c_str());
          break;
        case RenderOutcome::Kind::Failed:
          panel.error = outcome->message;
          panel.status = "render failed";
          report("failed: " + outcome->message);
          break;
      }
    }

    ImGui_ImplVulkan_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    if (uiVisible && drawPanel(a, panel, worker.pid())) pending = true;  // another method
    ImGui::Render();
    auto presented = (*presenter)->present(panel.errorView ? heat : shaded,
                                           uiVisible ? ImGui::GetDrawData() : nullptr);
    if (!presented) {
      std::fprintf(stderr, "wrinkle-playground: error: %s\n", presented.error().message.c_str());
      return kExitRenderFailed;
    }
    if (a.frames > 0 && ++frames >= a.frames) break;
    // Redraws are cheap but not free: the worker shares the two cores. Input wakes the loop.
    glfwWaitEventsTimeout(worker.busy() ? 0.02 : 0.05);
  }
  presenter->reset();
  const std::size_t messages =
      (*window)->context().validationMessageCount() + worker.validationMessages();
  window->reset();
  if (messages > 0) {
    std::fprintf(stderr, "wrinkle-playground: %zu validation messages\n", messages);
    return kExitRenderFailed;
  }
  return kExitOk;
}

}  // namespace wrinkle::playground
