// The GLFW side both windowed front ends share: start GLFW (or say in one line that there is no
// display and where the offscreen path is), open a fixed-size window without a client API, and
// create the engine Context with the surface extensions GLFW asks for plus VK_KHR_swapchain.
#pragma once

#include <memory>
#include <string>

#include <vulkan/vulkan.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "cli/front_end.h"
#include "core/error.h"
#include "gpu/context.h"

namespace wrinkle::samples {

/// Exit code when there is no display: the same as a bad command line, since nothing ran.
constexpr int kExitNoDisplay = kExitBadInput;

/// Starts GLFW. On failure prints "PROGRAM: no display (REASON); use OFFSCREEN_HINT instead" as
/// one line on stderr and returns false.
bool initGlfwOrExplain(const char* program, const char* offscreenHint);

/// The window's framebuffer size as of the last glfwPollEvents (0x0 while iconified), without a
/// round trip to the display server. Windows made by Window::create are tracked; for others it
/// asks GLFW.
VkExtent2D framebufferSize(GLFWwindow* window);

/// Owns the GLFW window and its Vulkan surface; the Context is created here because the surface
/// extensions must be known when the instance is made.
class Window {
 public:
  struct Desc {
    int width = 1024;
    int height = 1024;
    std::string title;
    ContextOptions context;  // the surface and swapchain extensions are added here
  };
  static Result<std::unique_ptr<Window>> create(const Desc& desc);
  ~Window();
  Window(const Window&) = delete;
  Window& operator=(const Window&) = delete;

  GLFWwindow* handle() const { return window_; }
  Context& context() { return *ctx_; }
  VkSurfaceKHR surface() const { return surface_; }

 private:
  Window() = default;
  GLFWwindow* window_ = nullptr;
  std::unique_ptr<Context> ctx_;
  VkSurfaceKHR surface_ = VK_NULL_HANDLE;
};

}  // namespace wrinkle::samples
