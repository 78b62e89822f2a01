// The presenter's frames back to back, under the validation layer's synchronization validation
// with its checks between submissions (presenter_sync.sh starts Xvfb and sets VK_LAYER_ENABLES;
// the probe below fails the test where they are off): no host wait between frames beyond the
// presenter's own (the fence of the frame two back), so a dependency missing between one frame's
// commands and the next's is a hazard the layer reports: the panel layer, read by one frame's
// composite and cleared by the next one's redraw; the swapchain image, between the frame's last
// layout change, its present, the next acquire and the next frame's first layout change.
// Two kinds of source, as the samples have them: CPU pixels uploaded by the presenter (the
// playground, whose renders happen in another process: its frames are in flight together), and
// an image rendered on the GPU (the viewer; here not waited for either, which the viewer does).
// The panel changes every third frame and is hidden on some, so the layer is redrawn in some
// frames, reused in others, and some frames have no panel; between the two sources the window is
// resized, frames in flight (the swapchain or MIT-SHM images and the layer's image made anew). Any
// validation message fails it, those printed while a device is destroyed included.
//
// What the layer (1.3.239) does not see here: a layout change whose first scope misses a read of
// an earlier submission when that read followed a write of a third one not waited for: the
// offscreen target, rendered, copied to the window, rendered again, each in its own submission
// (with the target's barrier made to wait for nothing, nothing is reported; the same barrier after
// a read whose write the host had waited for is reported, and so is the whole in one command
// buffer). Nor anything the host does (the staging buffer's writes, the X server's reads of the
// MIT-SHM images), nor the presentation engine beyond Vulkan's model of it.
#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cstdio>
#include <cstring>
#include <functional>
#include <memory>
#include <regex>
#include <string>

#include <imgui.h>

#include "gpu/offscreen.h"
#include "gpu/vk_check.h"
#include "presenter.h"
#include "window.h"

namespace wrinkle::samples {
namespace {

constexpr std::uint32_t kWidth = 320, kHeight = 240;
constexpr int kFrames = 12;  // of each source

// Validation messages outside the probe's, counted by every context's messenger (also while a
// device is destroyed, after a test's own checks): main() fails the run on any.
std::atomic<int> gMessages{0};
std::atomic<bool> gInProbe{false};
void countMessage(const std::string&) {
  if (!gInProbe) ++gMessages;
}

std::string joined(const std::vector<std::string>& lines) {
  std::string all;
  for (const std::string& l : lines) all += l + "\n";
  return all;
}

// Frames with the panel hidden (frame % 6 == 4): the presenter's path without it; the frame after
// shows the unchanged panel again, from the layer as it was.
bool panelShown(int frame) { return frame % 6 != 4; }
// The panel's text changes every third frame: 0, 3, 6, 9 draw it anew.
int panelVersion(int frame) { return frame / 3; }

// A panel at a fixed place and size (so its draw data depend on the text and the display alone).
ImDrawData* panel(int version, VkExtent2D display) {
  ImGuiIO& io = ImGui::GetIO();
  io.DisplaySize = ImVec2(float(display.width), float(display.height));
  io.DeltaTime = 1.0f / 60.0f;
  ImGui::NewFrame();
  ImGui::SetNextWindowPos(ImVec2(10, 10), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(180, 90), ImGuiCond_Always);
  ImGui::SetNextWindowBgAlpha(0.6f);
  ImGui::Begin("sync", nullptr, ImGuiWindowFlags_NoSavedSettings);
  ImGui::Text("panel version %d", version);
  ImGui::Text("frame times %.2f ms", 10.0 + version);
  ImGui::End();
  ImGui::Render();
  return ImGui::GetDrawData();
}

// Two command buffers with their fences, for submissions not waited for (the next use of one
// waits for its previous submission, two back), as the presenter's own frames are.
class Submissions {
  static constexpr std::uint32_t kSlots = 2;  // frames in flight, as the presenter has them
 public:
  explicit Submissions(Context& ctx) : ctx_(ctx) {
    VkCommandPoolCreateInfo pool{.sType = VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO,
                                 .flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT,
                                 .queueFamilyIndex = ctx.queueFamily()};
    VK_CHECK(vkCreateCommandPool(ctx.device(), &pool, nullptr, &pool_));
    VkCommandBufferAllocateInfo alloc{.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO,
                                      .commandPool = pool_,
                                      .level = VK_COMMAND_BUFFER_LEVEL_PRIMARY,
                                      .commandBufferCount = kSlots};
    VK_CHECK(vkAllocateCommandBuffers(ctx.device(), &alloc, cmds_.data()));
    for (VkFence& f : fences_) {
      VkFenceCreateInfo info{.sType = VK_STRUCTURE_TYPE_FENCE_CREATE_INFO,
                             .flags = VK_FENCE_CREATE_SIGNALED_BIT};
      VK_CHECK(vkCreateFence(ctx.device(), &info, nullptr, &f));
    }
  }
  ~Submissions() {
    vkDeviceWaitIdle(ctx_.device());
    for (VkFence f : fences_) vkDestroyFence(ctx_.device(), f, nullptr);
    vkDestroyCommandPool(ctx_.device(), pool_, nullptr);
  }
  Submissions(const Submissions&) = delete;
  Submissions& operator=(const Submissions&) = delete;

  void submit(const std::function<void(VkCommandBuffer)>& record) {
    const std::size_t k = next_++ % kSlots;
    VK_CHECK(vkWaitForFences(ctx_.device(), 1, &fences_[k], VK_TRUE, UINT64_MAX));
    VK_CHECK(vkResetFences(ctx_.device(), 1, &fences_[k]));
    VK_CHECK(vkResetCommandBuffer(cmds_[k], 0));
    VkCommandBufferBeginInfo begin{.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO,
                                   .flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT};
    VK_CHECK(vkBeginCommandBuffer(cmds_[k], &begin));
    record(cmds_[k]);
    VK_CHECK(vkEndCommandBuffer(cmds_[k]));
    VkCommandBufferSubmitInfo cmdInfo{.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_SUBMIT_INFO,
                                      .commandBuffer = cmds_[k]};
    VkSubmitInfo2 submit{.sType = VK_STRUCTURE_TYPE_SUBMIT_INFO_2,
                         .commandBufferInfoCount = 1,
                         .pCommandBufferInfos = &cmdInfo};
    VK_CHECK(vkQueueSubmit2(ctx_.queue(), 1, &submit, fences_[k]));
  }

 private:
  Context& ctx_;
  VkCommandPool pool_ = VK_NULL_HANDLE;
  std::array<VkCommandBuffer, kSlots> cmds_{};
  std::array<VkFence, kSlots> fences_{};
  std::size_t next_ = 0;
};

// Two submissions, each a copy into one buffer, with nothing between them: the hazard between
// submissions that synchronization validation reports (core validation does not). True when the
// layer reported it.
bool syncValidationSeesAcrossSubmissions(Context& ctx) {
  std::printf("a hazard made on purpose, to show synchronization validation is on:\n");
  std::fflush(stdout);
  ctx.resetValidationMessages();
  gInProbe = true;
  const VkBufferUsageFlags usage =
      VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT;
  Buffer src(ctx, 256, usage, MemoryUsage::Upload, "probe.src");
  Buffer dst(ctx, 256, usage, MemoryUsage::DeviceLocal, "probe.dst");
  {
    Submissions submissions(ctx);
    for (int i = 0; i < 2; ++i)
      submissions.submit([&](VkCommandBuffer cmd) {
        const VkBufferCopy region{.size = 256};
        vkCmdCopyBuffer(cmd, src.handle(), dst.handle(), 1, &region);
      });
  }
  bool reported = false;
  for (const std::string& m : ctx.validationMessages())
    reported = reported || m.find("SYNC-HAZARD-WRITE-AFTER-WRITE") != std::string::npos;
  ctx.resetValidationMessages();
  gInProbe = false;
  return reported;
}

// Clears `target` to a colour of frame `i`'s, as the viewer's render, submitted without waiting.
void render(Submissions& submissions, const OffscreenTarget& target, int i) {
  submissions.submit([&](VkCommandBuffer cmd) {
    target.beginRendering(cmd, glm::vec4(0.1f * float(i % 10), 0.3f, 0.6f, 1.0f));
    target.endRendering(cmd);
  });
}

// Resizes the window and waits (10 s at most) for the X server's answer to reach GLFW.
bool resizeWindow(GLFWwindow* window, const Presenter& p, VkExtent2D extent) {
  glfwSetWindowSize(window, int(extent.width), int(extent.height));
  for (int i = 0; i < 200; ++i) {
    glfwWaitEventsTimeout(0.05);
    const VkExtent2D now = p.framebufferSize();
    if (now.width == extent.width && now.height == extent.height) return true;
  }
  return false;
}

// What the frames are made of, and what they should have done to the panel layer.
struct Frames {
  Frames(Context& ctx, VkFormat windowFormat)
      : pixels(ImageData::make(int(kWidth), int(kHeight), 4, PixelType::U8)),
        target(ctx,
               {.width = kResized.width, .height = kResized.height, .colorFormat = windowFormat}),
        small(ctx, {.width = kResized.width / 2, .height = kResized.height / 2}),
        renders(ctx) {}
  static constexpr VkExtent2D kResized{256, 200};  // the window's size for the GPU frames
  ImageData pixels;
  OffscreenTarget target;  // the window's size and format: copied as it is
  OffscreenTarget small;   // another size and format, one frame: the blit that scales it
  Submissions renders;     // after the targets: gone first, waiting for the device
  int shown = 0, redrawsWanted = 0, lastVersion = -1, presented = 0;
};

// Frame `i` (of 2 kFrames): CPU pixels for the first kFrames, then images rendered on the GPU.
void presentFrame(Presenter& p, Frames& f, int i) {
  const int frame = i % kFrames;
  glfwPollEvents();
  ImDrawData* ui = panelShown(frame) ? panel(panelVersion(i), p.framebufferSize()) : nullptr;
  if (ui) {
    ++f.shown;
    f.redrawsWanted += panelVersion(i) != f.lastVersion;
    f.lastVersion = panelVersion(i);
  }
  Result<Presenter::Frame> result = Presenter::Frame::Skipped;
  if (i < kFrames) {
    std::memset(f.pixels.pixels.data(), 40 + 10 * frame, f.pixels.byteSize());
    result = p.present(f.pixels, ui);
  } else {
    const OffscreenTarget& t = frame == 5 ? f.small : f.target;
    render(f.renders, t, i);
    result = p.present({t.colorImage(), t.desc().colorFormat, t.desc().width, t.desc().height}, ui);
  }
  ASSERT_TRUE(result) << result.error().message;
  f.presented += *result == Presenter::Frame::Presented;
}

// kFrames of CPU pixels, the window resized, then kFrames of GPU-rendered images, through `path`;
// checks the layer said nothing and the panel was drawn anew exactly when it changed.
void presentFramesBackToBack(PresentPath path, const std::string& wantPath) {
  auto window = Window::create(
      {.width = int(kWidth),
       .height = int(kHeight),
       .title = "wrinkle presenter sync",
       .context = {
           .validation = true, .appName = "presenter-sync", .onValidationMessage = countMessage}});
  ASSERT_TRUE(window) << window.error().message;
  Context& ctx = (*window)->context();
  ASSERT_TRUE(syncValidationSeesAcrossSubmissions(ctx))
      << "synchronization validation between submissions is off: run presenter_sync.sh";
  auto presenter = Presenter::create(ctx, (*window)->handle(), (*window)->surface(),
                                     {.vsync = false, .path = path});
  ASSERT_TRUE(presenter) << presenter.error().message;
  Presenter& p = **presenter;
  EXPECT_TRUE(std::regex_search(p.presentPathName(), std::regex("^(" + wantPath + ")$")))
      << p.presentPathName();
  glfwPollEvents();
  ASSERT_EQ(p.framebufferSize().width, kWidth);
  ASSERT_EQ(p.framebufferSize().height, kHeight);

  Frames f(ctx, p.format());
  // A window's first frames differ (ImGui focuses it on the next one): laid out before any is
  // shown.
  for (int i = 0; i < 3; ++i) panel(0, p.framebufferSize());
  for (int i = 0; i < kFrames; ++i) ASSERT_NO_FATAL_FAILURE(presentFrame(p, f, i));
  // Frames still in flight; the next present makes the swapchain (or MIT-SHM images) and the
  // layer's image anew, and draws the panel anew.
  ASSERT_TRUE(resizeWindow((*window)->handle(), p, Frames::kResized));
  f.lastVersion = -1;
  for (int i = kFrames; i < 2 * kFrames; ++i) ASSERT_NO_FATAL_FAILURE(presentFrame(p, f, i));
  VK_CHECK(vkDeviceWaitIdle(ctx.device()));
  EXPECT_EQ(f.presented, 2 * kFrames);
  EXPECT_EQ(p.recreations(), 2);  // the first and the resize: no other frame skipped
  EXPECT_EQ(p.panelFrames(), f.shown);
  EXPECT_EQ(p.panelRedraws(), f.redrawsWanted);
  EXPECT_LT(p.panelRedraws(), p.panelFrames());
  EXPECT_EQ(ctx.validationMessageCount(), 0u) << joined(ctx.validationMessages());
}

TEST(PresenterSync, SwapchainFramesInFlightHaveNoHazard) {
  presentFramesBackToBack(PresentPath::Swapchain, "mailbox|immediate");
}

TEST(PresenterSync, SharedMemoryFramesHaveNoHazard) {
  presentFramesBackToBack(PresentPath::X11Shm, "x11-shm");
}

}  // namespace
}  // namespace wrinkle::samples

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  if (!wrinkle::samples::initGlfwOrExplain("wrinkle-presenter-sync-tests", "(none)")) return 77;
  const int code = RUN_ALL_TESTS();
  glfwTerminate();
  if (const int messages = wrinkle::samples::gMessages; messages > 0) {
    std::fprintf(stderr, "%d validation messages in all (see above)\n", messages);
    return 1;
  }
  return code;
}
