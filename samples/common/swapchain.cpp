#include "swapchain.h"

#include <algorithm>
#include <string>

#include "gpu/context.h"
#include "gpu/vk_check.h"

namespace wrinkle::samples {

const char* presentModeName(VkPresentModeKHR mode) {
  switch (mode) {
    case VK_PRESENT_MODE_IMMEDIATE_KHR:
      return "immediate";
    case VK_PRESENT_MODE_MAILBOX_KHR:
      return "mailbox";
    case VK_PRESENT_MODE_FIFO_KHR:
      return "fifo (vsync)";
    case VK_PRESENT_MODE_FIFO_RELAXED_KHR:
      return "fifo-relaxed";
    default:
      return "other";
  }
}

Swapchain::~Swapchain() {
  destroyViews();
  if (swapchain_ != VK_NULL_HANDLE) vkDestroySwapchainKHR(ctx_.device(), swapchain_, nullptr);
}

void Swapchain::destroyViews() {
  for (VkImageView v : views_) vkDestroyImageView(ctx_.device(), v, nullptr);
  views_.clear();
}

Status Swapchain::recreate(std::uint32_t width, std::uint32_t height) {
  VkPhysicalDevice pd = ctx_.physicalDevice();
  VkSurfaceCapabilitiesKHR caps;
  VK_CHECK(vkGetPhysicalDeviceSurfaceCapabilitiesKHR(pd, surface_, &caps));
  const VkImageUsageFlags usage =
      VK_IMAGE_USAGE_TRANSFER_DST_BIT | VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT;
  if ((caps.supportedUsageFlags & usage) != usage)
    return Error{"the window surface cannot be a blit destination (no TRANSFER_DST usage)"};

  std::uint32_t n = 0;
  VK_CHECK(vkGetPhysicalDeviceSurfaceFormatsKHR(pd, surface_, &n, nullptr));
  std::vector<VkSurfaceFormatKHR> formats(n);
  VK_CHECK(vkGetPhysicalDeviceSurfaceFormatsKHR(pd, surface_, &n, formats.data()));
  // Only an sRGB swapchain shows the engine's sRGB-encoded bytes unchanged through the blit (it
  // decodes and re-encodes exactly); a UNORM one would show linear values, too dark.
  VkFormat chosen = VK_FORMAT_UNDEFINED;
  for (VkFormat want : {VK_FORMAT_B8G8R8A8_SRGB, VK_FORMAT_R8G8B8A8_SRGB})
    for (const auto& f : formats)
      if (chosen == VK_FORMAT_UNDEFINED && f.format == want &&
          f.colorSpace == VK_COLOR_SPACE_SRGB_NONLINEAR_KHR)
        chosen = want;
  if (chosen == VK_FORMAT_UNDEFINED)
    return Error{"the window surface offers no B8G8R8A8_SRGB or R8G8B8A8_SRGB format"};
  if (format_ != VK_FORMAT_UNDEFINED && chosen != format_)
    return Error{"the window surface changed its format"};
  format_ = chosen;

  VK_CHECK(vkGetPhysicalDeviceSurfacePresentModesKHR(pd, surface_, &n, nullptr));
  std::vector<VkPresentModeKHR> modes(n);
  VK_CHECK(vkGetPhysicalDeviceSurfacePresentModesKHR(pd, surface_, &n, modes.data()));
  presentMode_ = VK_PRESENT_MODE_FIFO_KHR;  // always there
  if (!vsync_) {
    for (VkPresentModeKHR want : {VK_PRESENT_MODE_MAILBOX_KHR, VK_PRESENT_MODE_IMMEDIATE_KHR})
      if (presentMode_ == VK_PRESENT_MODE_FIFO_KHR &&
          std::find(modes.begin(), modes.end(), want) != modes.end())
        presentMode_ = want;
  }

  if (caps.currentExtent.width != 0xFFFFFFFFu) {
    extent_ = caps.currentExtent;
  } else {
    extent_.width = std::clamp(width, caps.minImageExtent.width, caps.maxImageExtent.width);
    extent_.height = std::clamp(height, caps.minImageExtent.height, caps.maxImageExtent.height);
  }
  if (extent_.width == 0 || extent_.height == 0) return Error{"the window is 0x0 (minimized)"};
  minImageCount_ = std::max(2u, caps.minImageCount);
  std::uint32_t imageCount = minImageCount_ + 1;
  if (caps.maxImageCount != 0) imageCount = std::min(imageCount, caps.maxImageCount);

  VkSwapchainCreateInfoKHR info{.sType = VK_STRUCTURE_TYPE_SWAPCHAIN_CREATE_INFO_KHR,
                                .surface = surface_,
                                .minImageCount = imageCount,
                                .imageFormat = format_,
                                .imageColorSpace = VK_COLOR_SPACE_SRGB_NONLINEAR_KHR,
                                .imageExtent = extent_,
                                .imageArrayLayers = 1,
                                .imageUsage = usage,
                                .imageSharingMode = VK_SHARING_MODE_EXCLUSIVE,
                                .preTransform = caps.currentTransform,
                                .compositeAlpha = VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR,
                                .presentMode = presentMode_,
                                .clipped = VK_TRUE,
                                .oldSwapchain = swapchain_};
  VkSwapchainKHR fresh = VK_NULL_HANDLE;
  VK_CHECK(vkCreateSwapchainKHR(ctx_.device(), &info, nullptr, &fresh));
  destroyViews();
  if (swapchain_ != VK_NULL_HANDLE) vkDestroySwapchainKHR(ctx_.device(), swapchain_, nullptr);
  swapchain_ = fresh;
  ctx_.setName(swapchain_, VK_OBJECT_TYPE_SWAPCHAIN_KHR, "window.swapchain");

  VK_CHECK(vkGetSwapchainImagesKHR(ctx_.device(), swapchain_, &n, nullptr));
  images_.resize(n);
  VK_CHECK(vkGetSwapchainImagesKHR(ctx_.device(), swapchain_, &n, images_.data()));
  for (std::uint32_t i = 0; i < n; ++i) {
    VkImageViewCreateInfo view{.sType = VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO,
                               .image = images_[i],
                               .viewType = VK_IMAGE_VIEW_TYPE_2D,
                               .format = format_,
                               .subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1}};
    VkImageView v = VK_NULL_HANDLE;
    VK_CHECK(vkCreateImageView(ctx_.device(), &view, nullptr, &v));
    views_.push_back(v);
    ctx_.setName(images_[i], VK_OBJECT_TYPE_IMAGE, "window.swapchain.image" + std::to_string(i));
  }
  return {};
}

}  // namespace wrinkle::samples
