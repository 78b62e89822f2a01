// Shows frames in the window: each frame blits a source image onto the swapchain image (nearest,
// 1:1 when the sizes match), lays the Dear ImGui panel over it (panel_layer.h: drawn only when it
// changes) and presents. The source is either an image the
// caller rendered on the GPU (the viewer's offscreen target: no trip through host memory), or CPU
// pixels (the playground worker's), first copied into a staging buffer and a source image.
//
// Two frames in flight, each with its own command buffer, fence, acquire semaphore, staging
// buffer and source image; one "render finished" semaphore per swapchain image, because a
// present may still wait on it after the next frame's fence has signalled. Through MIT-SHM
// (x11_shm.h) the window's images are the shared-memory ones instead: each frame's commands are
// waited for, then the X server is sent the image; no swapchain, semaphores or vsync.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <vulkan/vulkan.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "core/error.h"
#include "gpu/buffer.h"
#include "gpu/texture.h"
#include "image/image_data.h"
#include "panel_layer.h"
#include "swapchain.h"
#include "x11_shm.h"

struct ImDrawData;

namespace wrinkle {
class Context;
}

namespace wrinkle::samples {

/// How frames reach the window: the Vulkan swapchain, or MIT-SHM (x11_shm.h). Auto takes MIT-SHM
/// where it can for a CPU device without vsync (the swapchain's FIFO is the only pacing there
/// is), else the swapchain.
enum class PresentPath { Auto, Swapchain, X11Shm };

struct PresenterOptions {
  bool vsync = true;
  PresentPath path = PresentPath::Auto;
};

class Presenter {
 public:
  /// Creates the swapchain, the UI render pass and the ImGui context with its GLFW and Vulkan
  /// backends (installing ImGui's GLFW callbacks, which chain to any the caller set before).
  static Result<std::unique_ptr<Presenter>> create(Context& ctx, GLFWwindow* window,
                                                   VkSurfaceKHR surface,
                                                   const PresenterOptions& options);
  ~Presenter();
  Presenter(const Presenter&) = delete;
  Presenter& operator=(const Presenter&) = delete;

  enum class Frame { Presented, Skipped };
  /// Presents `pixels` (4 x U8, sRGB-encoded) with `ui` drawn over it (nullptr: no UI). Skipped
  /// when the window is 0x0 (minimized) or the swapchain had to be recreated first; the caller
  /// simply tries again next frame.
  Result<Frame> present(const ImageData& pixels, ImDrawData* ui);

  /// An image on the GPU to show: R8G8B8A8_SRGB or B8G8R8A8_SRGB, in TRANSFER_SRC_OPTIMAL,
  /// written by commands submitted before present() to the same queue, whose barrier into that
  /// layout has copies and blits (transfer read) in its second scope. The image must stay alive
  /// and unwritten until the commands that follow present() on the queue have run; the next write
  /// to it must wait for the copy and blit stages (OffscreenTarget does both). In the swapchain's
  /// format and size it is copied as it is; otherwise blitted (converted, scaled to fit).
  struct GpuImage {
    VkImage image = VK_NULL_HANDLE;
    VkFormat format = VK_FORMAT_R8G8B8A8_SRGB;
    std::uint32_t width = 0, height = 0;
  };
  /// Presents `source` with `ui` over it, as present(pixels, ui) does.
  Result<Frame> present(const GpuImage& source, ImDrawData* ui);

  /// The size a frame should be rendered at to be shown 1:1 (the window's framebuffer size).
  VkExtent2D framebufferSize() const;
  /// The window images' format (B8G8R8A8_SRGB or R8G8B8A8_SRGB).
  VkFormat format() const;
  /// "mailbox", "fifo (vsync)", ... or "x11-shm".
  std::string presentPathName() const;
  /// Swapchain (or MIT-SHM image) creations, the first included.
  int recreations() const { return recreations_; }
  /// Frames with the panel, and how many of them drew it anew (the others reused the last).
  int panelFrames() const { return panel_.composites(); }
  int panelRedraws() const { return panel_.redraws(); }

 private:
  static constexpr std::size_t kFramesInFlight = 2;
  struct FrameResources {
    VkCommandBuffer cmd = VK_NULL_HANDLE;
    VkFence fence = VK_NULL_HANDLE;
    VkSemaphore imageAvailable = VK_NULL_HANDLE;
    Buffer staging;
    Image source;  // RGBA8 sRGB, the blit's source
  };

  Presenter(Context& ctx, GLFWwindow* window, VkSurfaceKHR surface, bool vsync)
      : ctx_(ctx), window_(window), swapchain_(ctx, surface, vsync) {}
  Status recreateSwapchain();
  VkExtent2D extent() const { return shm_ ? shm_->extent() : swapchain_.extent(); }
  std::uint32_t imageCount() const;
  VkImage windowImage(std::uint32_t i) const {
    return shm_ ? shm_->image(i) : swapchain_.images()[i];
  }
  VkImageView windowView(std::uint32_t i) const {
    return shm_ ? shm_->view(i) : swapchain_.views()[i];
  }
  void destroySwapchainResources();
  /// Acquires an image, records `upload` (which returns the image to blit from, in
  /// TRANSFER_SRC_OPTIMAL) then the blit and the UI, submits and presents.
  using Upload = std::function<GpuImage(FrameResources&, VkCommandBuffer)>;
  Result<Frame> presentFrame(const Upload& upload, ImDrawData* ui);
  /// presentFrame() through shm_: render into its image, wait, then put it on the window.
  Result<Frame> presentShm(const Upload& upload, ImDrawData* ui);
  /// Begins, records the upload, the blit and the UI into `f.cmd`, and ends it.
  void recordCommands(FrameResources& f, const Upload& upload, std::uint32_t imageIndex,
                      ImDrawData* ui);
  GpuImage recordUpload(FrameResources& f, VkCommandBuffer cmd, const ImageData& pixels);
  void recordBlitAndUi(VkCommandBuffer cmd, const GpuImage& source, std::uint32_t imageIndex,
                       ImDrawData* ui);
  void recordBlit(VkCommandBuffer cmd, const GpuImage& source, VkImage target);

  Context& ctx_;
  GLFWwindow* window_;
  Swapchain swapchain_;  // not made when shm_ shows the frames
  std::unique_ptr<X11ShmOutput> shm_;
  PanelLayer panel_;  // the ImGui panel, drawn when it changes and laid over every frame
  VkDescriptorPool imguiPool_ = VK_NULL_HANDLE;
  VkCommandPool commandPool_ = VK_NULL_HANDLE;
  std::array<FrameResources, kFramesInFlight> frames_;
  std::vector<VkSemaphore> renderFinished_;  // per swapchain image
  std::size_t frameIndex_ = 0;
  bool imguiVulkan_ = false, imguiGlfw_ = false;
  int recreations_ = 0;
};

}  // namespace wrinkle::samples
