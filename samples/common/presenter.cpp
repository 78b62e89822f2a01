#include "presenter.h"

#include <cstring>
#include <string>

#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_vulkan.h>

#include "gpu/context.h"
#include "gpu/vk_check.h"
#include "window.h"

namespace wrinkle::samples {
namespace {

void checkImguiVk(VkResult result) {
  if (result != VK_SUCCESS) throwVulkanError(result, "ImGui Vulkan backend", __FILE__, __LINE__);
}

constexpr VkPipelineStageFlags2 kTransfer = VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT;
// The stage a swapchain frame's "render finished" semaphore is signalled at, and the second scope
// of the frame's last barrier (the change to PRESENT_SRC_KHR): the two must meet, or the signal
// is not ordered after that layout change and the present may read the image during it.
constexpr VkPipelineStageFlags2 kFrameDone = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;

// Every frame is a blit from an R8G8B8A8_SRGB image (optimal tiling) onto a window image
// (optimal for the swapchain's, linear for MIT-SHM's).
Status checkBlitFormats(const Context& ctx, VkFormat swapchainFormat, bool linear) {
  VkFormatProperties src{}, dst{};
  vkGetPhysicalDeviceFormatProperties(ctx.physicalDevice(), VK_FORMAT_R8G8B8A8_SRGB, &src);
  vkGetPhysicalDeviceFormatProperties(ctx.physicalDevice(), swapchainFormat, &dst);
  const VkFormatFeatureFlags dstFeatures =
      linear ? dst.linearTilingFeatures : dst.optimalTilingFeatures;
  if (!(src.optimalTilingFeatures & VK_FORMAT_FEATURE_BLIT_SRC_BIT) ||
      !(dstFeatures & VK_FORMAT_FEATURE_BLIT_DST_BIT))
    return Error{"device '" + ctx.deviceSummary().name +
                 "' cannot blit R8G8B8A8_SRGB images onto its swapchain's format"};
  return {};
}

}  // namespace

Result<std::unique_ptr<Presenter>> Presenter::create(Context& ctx, GLFWwindow* window,
                                                     VkSurfaceKHR surface,
                                                     const PresenterOptions& options) {
  std::unique_ptr<Presenter> p(new Presenter(ctx, window, surface, options.vsync));
  VkDevice device = ctx.device();
  VkCommandPoolCreateInfo poolInfo{.sType = VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO,
                                   .flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT,
                                   .queueFamilyIndex = ctx.queueFamily()};
  VK_CHECK(vkCreateCommandPool(device, &poolInfo, nullptr, &p->commandPool_));
  for (std::size_t i = 0; i < kFramesInFlight; ++i) {
    FrameResources& f = p->frames_[i];
    VkCommandBufferAllocateInfo alloc{.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO,
                                      .commandPool = p->commandPool_,
                                      .level = VK_COMMAND_BUFFER_LEVEL_PRIMARY,
                                      .commandBufferCount = 1};
    VK_CHECK(vkAllocateCommandBuffers(device, &alloc, &f.cmd));
    VkFenceCreateInfo fence{.sType = VK_STRUCTURE_TYPE_FENCE_CREATE_INFO,
                            .flags = VK_FENCE_CREATE_SIGNALED_BIT};
    VK_CHECK(vkCreateFence(device, &fence, nullptr, &f.fence));
    VkSemaphoreCreateInfo sem{.sType = VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
    VK_CHECK(vkCreateSemaphore(device, &sem, nullptr, &f.imageAvailable));
    const std::string name = "window.frame" + std::to_string(i);
    ctx.setName(f.cmd, VK_OBJECT_TYPE_COMMAND_BUFFER, name + ".cmd");
    ctx.setName(f.fence, VK_OBJECT_TYPE_FENCE, name + ".fence");
    ctx.setName(f.imageAvailable, VK_OBJECT_TYPE_SEMAPHORE, name + ".imageAvailable");
  }
  const bool cpuDevice = ctx.deviceSummary().type == VK_PHYSICAL_DEVICE_TYPE_CPU;
  if (options.path == PresentPath::X11Shm ||
      (options.path == PresentPath::Auto && !options.vsync && cpuDevice)) {
    auto shm = X11ShmOutput::open(ctx, window, p->framebufferSize());
    if (shm) {
      p->shm_ = std::move(*shm);
    } else if (options.path == PresentPath::X11Shm) {
      return Error{"cannot present through X11 shared memory: " + shm.error().message};
    }
  }
  if (Status s = p->recreateSwapchain(); !s) return s.error();
  if (Status s = checkBlitFormats(ctx, p->format(), p->shm_ != nullptr); !s) return s.error();
  auto panel = PanelLayer::create(ctx, p->format());
  if (!panel) return panel.error();
  p->panel_ = std::move(*panel);
  p->panel_.resize(p->extent());

  // The backend allocates one combined image sampler (its font atlas).
  VkDescriptorPoolSize size{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 4};
  VkDescriptorPoolCreateInfo dpInfo{.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO,
                                    .flags = VK_DESCRIPTOR_POOL_CREATE_FREE_DESCRIPTOR_SET_BIT,
                                    .maxSets = 4,
                                    .poolSizeCount = 1,
                                    .pPoolSizes = &size};
  VK_CHECK(vkCreateDescriptorPool(device, &dpInfo, nullptr, &p->imguiPool_));

  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini left in the working folder
  ImGui::StyleColorsDark();
  p->imguiGlfw_ = ImGui_ImplGlfw_InitForVulkan(window, true);
  ImGui_ImplVulkan_InitInfo init{};
  init.Instance = ctx.instance();
  init.PhysicalDevice = ctx.physicalDevice();
  init.Device = device;
  init.QueueFamily = ctx.queueFamily();
  init.Queue = ctx.queue();
  init.DescriptorPool = p->imguiPool_;
  init.MinImageCount = p->shm_ ? X11ShmOutput::kImageCount : p->swapchain_.minImageCount();
  init.ImageCount = p->imageCount();
  init.MSAASamples = VK_SAMPLE_COUNT_1_BIT;
  init.CheckVkResultFn = checkImguiVk;
  p->imguiVulkan_ = ImGui_ImplVulkan_Init(&init, p->panel_.renderPass());
  if (!p->imguiGlfw_ || !p->imguiVulkan_) return Error{"Dear ImGui could not start its backends"};
  if (Status s =
          ctx.submitAndWait([](VkCommandBuffer cmd) { ImGui_ImplVulkan_CreateFontsTexture(cmd); });
      !s)
    return s.error();
  ImGui_ImplVulkan_DestroyFontUploadObjects();
  return p;
}

Presenter::~Presenter() {
  VkDevice device = ctx_.device();
  vkDeviceWaitIdle(device);
  if (imguiVulkan_) ImGui_ImplVulkan_Shutdown();
  if (imguiGlfw_) ImGui_ImplGlfw_Shutdown();
  if (ImGui::GetCurrentContext()) ImGui::DestroyContext();
  destroySwapchainResources();
  for (FrameResources& f : frames_) {
    vkDestroyFence(device, f.fence, nullptr);
    vkDestroySemaphore(device, f.imageAvailable, nullptr);
  }
  vkDestroyCommandPool(device, commandPool_, nullptr);
  vkDestroyDescriptorPool(device, imguiPool_, nullptr);
}

VkExtent2D Presenter::framebufferSize() const { return samples::framebufferSize(window_); }

VkFormat Presenter::format() const { return shm_ ? X11ShmOutput::kFormat : swapchain_.format(); }

std::string Presenter::presentPathName() const {
  return shm_ ? "x11-shm" : presentModeName(swapchain_.presentMode());
}

std::uint32_t Presenter::imageCount() const {
  return shm_ ? X11ShmOutput::kImageCount : static_cast<std::uint32_t>(swapchain_.images().size());
}

void Presenter::destroySwapchainResources() {
  for (VkSemaphore s : renderFinished_) vkDestroySemaphore(ctx_.device(), s, nullptr);
  renderFinished_.clear();
}

Status Presenter::recreateSwapchain() {
  const VkExtent2D size = framebufferSize();
  if (size.width == 0 || size.height == 0) return Error{"minimized"};
  // Every frame in flight may still use the old images, framebuffers and semaphores.
  VK_CHECK(vkDeviceWaitIdle(ctx_.device()));
  destroySwapchainResources();
  if (Status s = shm_ ? shm_->resize(size) : swapchain_.recreate(size.width, size.height); !s)
    return s;
  ++recreations_;
  // The layer's image too, while the device is idle. Else PanelLayer::record() waits for the
  // device itself, in the middle of a frame, after its acquire: valid, but it stalls the frame
  // before, and the validation layer 1.3.239 crashes there with its checks between submissions.
  if (panel_.renderPass() != VK_NULL_HANDLE) panel_.resize(extent());
  VkSemaphoreCreateInfo sem{.sType = VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
  for (std::uint32_t i = 0; !shm_ && i < imageCount(); ++i) {  // MIT-SHM has no semaphores
    VkSemaphore s = VK_NULL_HANDLE;
    VK_CHECK(vkCreateSemaphore(ctx_.device(), &sem, nullptr, &s));
    ctx_.setName(s, VK_OBJECT_TYPE_SEMAPHORE, "window.renderFinished" + std::to_string(i));
    renderFinished_.push_back(s);
  }
  if (imguiVulkan_)
    ImGui_ImplVulkan_SetMinImageCount(shm_ ? X11ShmOutput::kImageCount
                                           : swapchain_.minImageCount());
  return {};
}

Result<Presenter::Frame> Presenter::present(const ImageData& pixels, ImDrawData* ui) {
  if (pixels.channels != 4 || pixels.type != PixelType::U8 || pixels.width <= 0 ||
      pixels.height <= 0)
    return Error{"the presenter shows 4-channel 8-bit images only"};
  return presentFrame(
      [&](FrameResources& f, VkCommandBuffer cmd) { return recordUpload(f, cmd, pixels); }, ui);
}

Result<Presenter::Frame> Presenter::present(const GpuImage& source, ImDrawData* ui) {
  if (source.image == VK_NULL_HANDLE || source.width == 0 || source.height == 0)
    return Error{"the presenter was given no image to show"};
  return presentFrame([&](FrameResources&, VkCommandBuffer) { return source; }, ui);
}

Result<Presenter::Frame> Presenter::presentFrame(const Upload& upload, ImDrawData* ui) {
  const VkExtent2D size = framebufferSize();
  if (size.width == 0 || size.height == 0) return Frame::Skipped;  // minimized: nothing to show
  if (size.width != extent().width || size.height != extent().height) {
    if (Status s = recreateSwapchain(); !s) return Frame::Skipped;
  }
  if (shm_) return presentShm(upload, ui);

  FrameResources& f = frames_[frameIndex_];
  VK_CHECK(vkWaitForFences(ctx_.device(), 1, &f.fence, VK_TRUE, UINT64_MAX));
  std::uint32_t imageIndex = 0;
  VkResult acquired = vkAcquireNextImageKHR(ctx_.device(), swapchain_.handle(), UINT64_MAX,
                                            f.imageAvailable, VK_NULL_HANDLE, &imageIndex);
  if (acquired == VK_ERROR_OUT_OF_DATE_KHR) {
    (void)recreateSwapchain();  // the semaphore was not signalled: the frame's state is unchanged
    return Frame::Skipped;
  }
  if (acquired != VK_SUBOPTIMAL_KHR) VK_CHECK(acquired);
  VK_CHECK(vkResetFences(ctx_.device(), 1, &f.fence));

  recordCommands(f, upload, imageIndex, ui);

  VkSemaphoreSubmitInfo wait{.sType = VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO,
                             .semaphore = f.imageAvailable,
                             .stageMask = kTransfer};
  VkSemaphoreSubmitInfo signal{.sType = VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO,
                               .semaphore = renderFinished_[imageIndex],
                               // after the frame's last layout change (kFrameDone)
                               .stageMask = kFrameDone};
  VkCommandBufferSubmitInfo cmdInfo{.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_SUBMIT_INFO,
                                    .commandBuffer = f.cmd};
  VkSubmitInfo2 submit{.sType = VK_STRUCTURE_TYPE_SUBMIT_INFO_2,
                       .waitSemaphoreInfoCount = 1,
                       .pWaitSemaphoreInfos = &wait,
                       .commandBufferInfoCount = 1,
                       .pCommandBufferInfos = &cmdInfo,
                       .signalSemaphoreInfoCount = 1,
                       .pSignalSemaphoreInfos = &signal};
  VK_CHECK(vkQueueSubmit2(ctx_.queue(), 1, &submit, f.fence));

  VkSwapchainKHR sc = swapchain_.handle();
  VkPresentInfoKHR presentInfo{.sType = VK_STRUCTURE_TYPE_PRESENT_INFO_KHR,
                               .waitSemaphoreCount = 1,
                               .pWaitSemaphores = &renderFinished_[imageIndex],
                               .swapchainCount = 1,
                               .pSwapchains = &sc,
                               .pImageIndices = &imageIndex};
  VkResult presented = vkQueuePresentKHR(ctx_.queue(), &presentInfo);
  frameIndex_ = (frameIndex_ + 1) % kFramesInFlight;
  if (presented == VK_ERROR_OUT_OF_DATE_KHR || presented == VK_SUBOPTIMAL_KHR ||
      acquired == VK_SUBOPTIMAL_KHR) {
    (void)recreateSwapchain();  // the frame was still shown (or dropped): next one fits
  } else {
    VK_CHECK(presented);
  }
  return Frame::Presented;
}

Result<Presenter::Frame> Presenter::presentShm(const Upload& upload, ImDrawData* ui) {
  FrameResources& f = frames_[frameIndex_];
  auto imageIndex = shm_->acquire();
  if (!imageIndex) return imageIndex.error();
  VK_CHECK(vkResetFences(ctx_.device(), 1, &f.fence));  // signalled: waited on below last time
  recordCommands(f, upload, *imageIndex, ui);
  VkCommandBufferSubmitInfo cmdInfo{.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_SUBMIT_INFO,
                                    .commandBuffer = f.cmd};
  VkSubmitInfo2 submit{.sType = VK_STRUCTURE_TYPE_SUBMIT_INFO_2,
                       .commandBufferInfoCount = 1,
                       .pCommandBufferInfos = &cmdInfo};
  VK_CHECK(vkQueueSubmit2(ctx_.queue(), 1, &submit, f.fence));
  // The server reads the pixels as soon as it has the request: they must be there (as Mesa's
  // software present waits for the frame too).
  VK_CHECK(vkWaitForFences(ctx_.device(), 1, &f.fence, VK_TRUE, UINT64_MAX));
  if (Status s = shm_->present(*imageIndex); !s) return s.error();
  frameIndex_ = (frameIndex_ + 1) % kFramesInFlight;
  return Frame::Presented;
}

void Presenter::recordCommands(FrameResources& f, const Upload& upload, std::uint32_t imageIndex,
                               ImDrawData* ui) {
  // The frame's fence has signalled: its command buffer, staging buffer and source image are free.
  VK_CHECK(vkResetCommandBuffer(f.cmd, 0));
  VkCommandBufferBeginInfo begin{.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO,
                                 .flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT};
  VK_CHECK(vkBeginCommandBuffer(f.cmd, &begin));
  recordBlitAndUi(f.cmd, upload(f, f.cmd), imageIndex, ui);
  VK_CHECK(vkEndCommandBuffer(f.cmd));
}

Presenter::GpuImage Presenter::recordUpload(FrameResources& f, VkCommandBuffer cmd,
                                            const ImageData& pixels) {
  const auto w = static_cast<std::uint32_t>(pixels.width),
             h = static_cast<std::uint32_t>(pixels.height);
  const std::string name = "window.frame" + std::to_string(frameIndex_);
  if (f.staging.size() < pixels.byteSize())
    f.staging = Buffer(ctx_, pixels.byteSize(), VK_BUFFER_USAGE_TRANSFER_SRC_BIT,
                       MemoryUsage::Upload, name + ".staging");
  if (f.source.width() != w || f.source.height() != h)
    f.source = Image(ctx_, {.width = w,
                            .height = h,
                            .format = VK_FORMAT_R8G8B8A8_SRGB,
                            // SAMPLED only because the engine's Image always makes a view,
                            // which needs one usage a view can have.
                            .usage = VK_IMAGE_USAGE_TRANSFER_DST_BIT |
                                     VK_IMAGE_USAGE_TRANSFER_SRC_BIT | VK_IMAGE_USAGE_SAMPLED_BIT,
                            .name = name + ".source"});
  std::memcpy(f.staging.mapped(), pixels.pixels.data(), pixels.byteSize());
  constexpr VkImageAspectFlags kColor = VK_IMAGE_ASPECT_COLOR_BIT;
  transitionImage(cmd, f.source.handle(), kColor, VK_IMAGE_LAYOUT_UNDEFINED,
                  VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_PIPELINE_STAGE_2_NONE, VK_ACCESS_2_NONE,
                  kTransfer, VK_ACCESS_2_TRANSFER_WRITE_BIT);
  VkBufferImageCopy region{.imageSubresource = {kColor, 0, 0, 1}, .imageExtent = {w, h, 1}};
  vkCmdCopyBufferToImage(cmd, f.staging.handle(), f.source.handle(),
                         VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &region);
  transitionImage(cmd, f.source.handle(), kColor, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                  VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, kTransfer, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                  kTransfer, VK_ACCESS_2_TRANSFER_READ_BIT);
  return {f.source.handle(), VK_FORMAT_R8G8B8A8_SRGB, w, h};
}

void Presenter::recordBlit(VkCommandBuffer cmd, const GpuImage& source, VkImage target) {
  const std::uint32_t w = source.width, h = source.height;
  const VkExtent2D ext = extent();
  constexpr VkImageAspectFlags kColor = VK_IMAGE_ASPECT_COLOR_BIT;
  if (w != ext.width || h != ext.height) {
    // A frame rendered for the previous size (one frame during a resize): scaled to fill.
    VkClearColorValue black{};
    VkImageSubresourceRange range{kColor, 0, 1, 0, 1};
    vkCmdClearColorImage(cmd, target, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, &black, 1, &range);
    transitionImage(cmd, target, kColor, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                    VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, kTransfer, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                    kTransfer, VK_ACCESS_2_TRANSFER_WRITE_BIT);
  }
  VkImageBlit blit{.srcSubresource = {kColor, 0, 0, 1},
                   .srcOffsets = {{0, 0, 0}, {int(w), int(h), 1}},
                   .dstSubresource = {kColor, 0, 0, 1},
                   .dstOffsets = {{0, 0, 0}, {int(ext.width), int(ext.height), 1}}};
  // Nearest and the same size: every byte arrives unchanged (both formats are sRGB, and the
  // decode and re-encode of 8-bit values is exact; the channel order is the blit's to swap), so
  // the window shows exactly what `wrinkle render` writes.
  vkCmdBlitImage(cmd, source.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, target,
                 VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &blit, VK_FILTER_NEAREST);
}

void Presenter::recordBlitAndUi(VkCommandBuffer cmd, const GpuImage& source,
                                std::uint32_t imageIndex, ImDrawData* ui) {
  const std::uint32_t w = source.width, h = source.height;
  const VkExtent2D ext = extent();
  VkImage target = windowImage(imageIndex);
  constexpr VkImageAspectFlags kColor = VK_IMAGE_ASPECT_COLOR_BIT;
  // The source scope is the acquire semaphore's wait stage, so the layout change happens after
  // the presentation engine has let go of the image.
  transitionImage(cmd, target, kColor, VK_IMAGE_LAYOUT_UNDEFINED,
                  VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, kTransfer, VK_ACCESS_2_NONE, kTransfer,
                  VK_ACCESS_2_TRANSFER_WRITE_BIT);
  if (source.format == format() && w == ext.width && h == ext.height) {
    // The same format and size: the bytes as they are (the viewer's frames).
    VkImageCopy region{.srcSubresource = {kColor, 0, 0, 1},
                       .dstSubresource = {kColor, 0, 0, 1},
                       .extent = {w, h, 1}};
    vkCmdCopyImage(cmd, source.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, target,
                   VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &region);
  } else {
    recordBlit(cmd, source, target);
  }
  VkImageLayout last = VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL;
  VkPipelineStageFlags2 lastStage = kTransfer;
  VkAccessFlags2 lastAccess = VK_ACCESS_2_TRANSFER_WRITE_BIT;
  if (ui) {
    constexpr VkAccessFlags2 kAttachment =
        VK_ACCESS_2_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT;
    last = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
    lastStage = VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT;
    lastAccess = VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT;
    transitionImage(cmd, target, kColor, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, last, kTransfer,
                    VK_ACCESS_2_TRANSFER_WRITE_BIT, lastStage, kAttachment);
    panel_.record(cmd, ui, windowView(imageIndex), ext);
  }
  // To the presentation engine, or (MIT-SHM) made visible to the host, whose reads the X server's
  // are.
  if (shm_)
    transitionImage(cmd, target, kColor, last, VK_IMAGE_LAYOUT_GENERAL, lastStage, lastAccess,
                    VK_PIPELINE_STAGE_2_HOST_BIT, VK_ACCESS_2_HOST_READ_BIT);
  else
    transitionImage(cmd, target, kColor, last, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR, lastStage,
                    lastAccess, kFrameDone, VK_ACCESS_2_NONE);
}

}  // namespace wrinkle::samples
