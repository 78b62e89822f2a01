#include "window.h"

#include <algorithm>
#include <cstdio>
#include <map>

namespace wrinkle::samples {
namespace {

// The framebuffer size of each window as GLFW last reported it through its callbacks (0x0 while
// iconified). Asking instead (glfwGetFramebufferSize) is a round trip to the X server, which
// answers only once it has drawn the frame presented last: a frame loop that asked first would
// wait for that, where it can render its next frame meanwhile.
struct TrackedSize {
  VkExtent2D size{};
  bool iconified = false;
};
std::map<GLFWwindow*, TrackedSize>& trackedSizes() {
  static std::map<GLFWwindow*, TrackedSize> sizes;
  return sizes;
}

VkExtent2D toExtent(int w, int h) {
  return {static_cast<std::uint32_t>(std::max(w, 0)), static_cast<std::uint32_t>(std::max(h, 0))};
}

void trackSize(GLFWwindow* window) {
  int w = 0, h = 0;
  glfwGetFramebufferSize(window, &w, &h);
  trackedSizes()[window].size = toExtent(w, h);
  glfwSetFramebufferSizeCallback(window, [](GLFWwindow* win, int width, int height) {
    trackedSizes()[win].size = toExtent(width, height);
  });
  glfwSetWindowIconifyCallback(window, [](GLFWwindow* win, int iconified) {
    trackedSizes()[win].iconified = iconified == GLFW_TRUE;
  });
}

std::string gLastGlfwError;

void onGlfwError(int /*code*/, const char* description) {
  // Kept, not printed: GLFW reports the missing display several ways and the user needs one line.
  gLastGlfwError = description ? description : "unknown GLFW error";
}

}  // namespace

VkExtent2D framebufferSize(GLFWwindow* window) {
  const auto it = trackedSizes().find(window);
  if (it == trackedSizes().end()) {
    int w = 0, h = 0;
    glfwGetFramebufferSize(window, &w, &h);
    return toExtent(w, h);
  }
  return it->second.iconified ? VkExtent2D{0, 0} : it->second.size;
}

bool initGlfwOrExplain(const char* program, const char* offscreenHint) {
  glfwSetErrorCallback(onGlfwError);
  if (glfwInit() == GLFW_TRUE && glfwVulkanSupported() == GLFW_TRUE) return true;
  const std::string reason = gLastGlfwError.empty() ? "GLFW could not start" : gLastGlfwError;
  std::fprintf(stderr, "%s: no display (%s); render without a window instead: %s\n", program,
               reason.c_str(), offscreenHint);
  glfwTerminate();
  return false;
}

Result<std::unique_ptr<Window>> Window::create(const Desc& desc) {
  std::unique_ptr<Window> w(new Window());
  ContextOptions options = desc.context;
  std::uint32_t count = 0;
  const char** required = glfwGetRequiredInstanceExtensions(&count);
  if (!required) return Error{"GLFW found no Vulkan surface extensions: " + gLastGlfwError};
  for (std::uint32_t i = 0; i < count; ++i) options.instanceExtensions.push_back(required[i]);
  options.deviceExtensions.push_back(VK_KHR_SWAPCHAIN_EXTENSION_NAME);
  // MIT-SHM presents (x11_shm.h) render into shared memory imported with it.
  options.optionalDeviceExtensions.push_back(VK_EXT_EXTERNAL_MEMORY_HOST_EXTENSION_NAME);
  auto ctx = Context::create(options);
  if (!ctx) return ctx.error();
  w->ctx_ = std::move(*ctx);

  glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
  glfwWindowHint(GLFW_RESIZABLE, GLFW_TRUE);
  w->window_ = glfwCreateWindow(desc.width, desc.height, desc.title.c_str(), nullptr, nullptr);
  if (!w->window_) return Error{"could not open a window: " + gLastGlfwError};
  trackSize(w->window_);
  if (glfwCreateWindowSurface(w->ctx_->instance(), w->window_, nullptr, &w->surface_) != VK_SUCCESS)
    return Error{"could not create a Vulkan surface for the window: " + gLastGlfwError};
  VkBool32 supported = VK_FALSE;
  vkGetPhysicalDeviceSurfaceSupportKHR(w->ctx_->physicalDevice(), w->ctx_->queueFamily(),
                                       w->surface_, &supported);
  if (!supported)
    return Error{"device '" + w->ctx_->deviceSummary().name +
                 "' cannot present to this window from its queue (choose another with --device)"};
  return w;
}

Window::~Window() {
  if (surface_ != VK_NULL_HANDLE) vkDestroySurfaceKHR(ctx_->instance(), surface_, nullptr);
  if (window_) {
    trackedSizes().erase(window_);
    glfwDestroyWindow(window_);
  }
  ctx_.reset();  // after the surface, which belongs to its instance
}

}  // namespace wrinkle::samples
