#include "window.h"

#include <cstdio>

namespace wrinkle::samples {
namespace {

std::string gLastGlfwError;

void onGlfwError(int /*code*/, const char* description) {
  // Kept, not printed: GLFW reports the missing display several ways and the user needs one line.
  gLastGlfwError = description ? description : "unknown GLFW error";
}

}  // namespace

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
  auto ctx = Context::create(options);
  if (!ctx) return ctx.error();
  w->ctx_ = std::move(*ctx);

  glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
  glfwWindowHint(GLFW_RESIZABLE, GLFW_TRUE);
  w->window_ = glfwCreateWindow(desc.width, desc.height, desc.title.c_str(), nullptr, nullptr);
  if (!w->window_) return Error{"could not open a window: " + gLastGlfwError};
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
  if (window_) glfwDestroyWindow(window_);
  ctx_.reset();  // after the surface, which belongs to its instance
}

}  // namespace wrinkle::samples
