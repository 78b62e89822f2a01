// The window's swapchain: an sRGB format (so the engine's sRGB-encoded pixels are blitted without
// a change), images usable as blit destinations and colour attachments (the UI pass), FIFO with
// vsync, else MAILBOX or IMMEDIATE where the surface has them. Recreated on resize.
#pragma once

#include <cstdint>
#include <vector>

#include <vulkan/vulkan.h>

#include "core/error.h"

namespace wrinkle {
class Context;
}

namespace wrinkle::samples {

class Swapchain {
 public:
  Swapchain(Context& ctx, VkSurfaceKHR surface, bool vsync)
      : ctx_(ctx), surface_(surface), vsync_(vsync) {}
  ~Swapchain();
  Swapchain(const Swapchain&) = delete;
  Swapchain& operator=(const Swapchain&) = delete;

  /// (Re)creates for a framebuffer of `width` x `height` (the surface's current extent wins where
  /// it has one). The caller has waited for the device to be idle.
  Status recreate(std::uint32_t width, std::uint32_t height);

  VkSwapchainKHR handle() const { return swapchain_; }
  VkFormat format() const { return format_; }
  VkExtent2D extent() const { return extent_; }
  VkPresentModeKHR presentMode() const { return presentMode_; }
  std::uint32_t minImageCount() const { return minImageCount_; }
  const std::vector<VkImage>& images() const { return images_; }
  const std::vector<VkImageView>& views() const { return views_; }

 private:
  void destroyViews();
  Context& ctx_;
  VkSurfaceKHR surface_;
  bool vsync_;
  VkSwapchainKHR swapchain_ = VK_NULL_HANDLE;
  VkFormat format_ = VK_FORMAT_UNDEFINED;
  VkExtent2D extent_{};
  VkPresentModeKHR presentMode_ = VK_PRESENT_MODE_FIFO_KHR;
  std::uint32_t minImageCount_ = 2;
  std::vector<VkImage> images_;
  std::vector<VkImageView> views_;
};

const char* presentModeName(VkPresentModeKHR mode);

}  // namespace wrinkle::samples
