// Frames to an X11 window through MIT-SHM, for a CPU Vulkan device (lavapipe). Mesa 22.3's X11
// WSI takes its shared-memory path only where the server has DRI3 (Xvfb has not): otherwise each
// present sends the whole image through the socket with xcb_put_image, and the server reads the
// 4 MiB of a 1024x1024 frame into a freshly allocated request buffer, faulting in every page
// (~1000 faults and ~20 ms of server CPU a frame measured here). Here each image is a linear
// VkImage bound to a SysV shared memory segment (imported with VK_EXT_external_memory_host)
// that the server also maps: a present is one small ShmPutImage request, and the server copies
// straight from the segment.
//
// The images are in B8G8R8A8_SRGB, the byte order of a 24-bit TrueColor visual with 32 bits a
// pixel on a little-endian server (B, G, R, unused). The caller renders an image, waits for that
// work to finish, then present()s it; acquire() hands out the images in turn, each once the
// server has finished reading it.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <vulkan/vulkan.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "core/error.h"
#include "gpu/device_handle.h"

struct xcb_connection_t;

namespace wrinkle {
class Context;
}

namespace wrinkle::samples {

class X11ShmOutput {
 public:
  static constexpr VkFormat kFormat = VK_FORMAT_B8G8R8A8_SRGB;
  static constexpr std::uint32_t kImageCount = 2;

  /// Opens its own connection to the window's X server and makes the images at `size`. An Error
  /// says why this window cannot take frames this way (not X11, no MIT-SHM, another visual, a
  /// server that cannot attach this process's memory (a remote one), no host memory import); the
  /// caller then presents through the Vulkan swapchain.
  static Result<std::unique_ptr<X11ShmOutput>> open(Context& ctx, GLFWwindow* window,
                                                    VkExtent2D size);
  ~X11ShmOutput();
  X11ShmOutput(const X11ShmOutput&) = delete;
  X11ShmOutput& operator=(const X11ShmOutput&) = delete;

  /// (Re)makes the images at `size` (nothing when they have it); the caller has waited for the
  /// device to be idle.
  Status resize(VkExtent2D size);
  VkExtent2D extent() const { return extent_; }
  VkImage image(std::uint32_t i) const;
  VkImageView view(std::uint32_t i) const;

  /// The next image to render into, once the server has read it (a round trip at most).
  Result<std::uint32_t> acquire();
  /// Shows image `i` (its rendering has finished, the memory written is visible to the host).
  Status present(std::uint32_t i);

 private:
  struct ShmImage;
  explicit X11ShmOutput(Context& ctx);
  Status makeImage(ShmImage& image);
  Status waitForServer(ShmImage& image);
  void destroyImages();

  Context& ctx_;
  xcb_connection_t* conn_ = nullptr;
  std::uint32_t window_ = 0, gc_ = 0;
  std::uint8_t depth_ = 0;
  PFN_vkGetMemoryHostPointerPropertiesEXT hostPointerProperties_ = nullptr;
  VkDeviceSize importAlignment_ = 4096;
  VkExtent2D extent_{};
  std::vector<std::unique_ptr<ShmImage>> images_;
  std::uint32_t next_ = 0;
};

}  // namespace wrinkle::samples
