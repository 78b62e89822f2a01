// The panel as a cached layer (samples/common/panel_layer.h) against Dear ImGui's Vulkan backend
// drawing the same panel straight over the frame, on lavapipe with validation on: the same
// pixels within rounding, over two different frames from one drawing of the layer, and a new
// drawing exactly when the panel changes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <functional>
#include <vector>

#include <imgui.h>
#include <imgui_impl_vulkan.h>

#include "gpu/buffer.h"
#include "gpu/texture.h"
#include "gpu/vk_check.h"
#include "gpu_test.h"
#include "panel_layer.h"
#include "viewer.h"

namespace wrinkle {
namespace {

using samples::PanelLayer;
constexpr VkFormat kWindowFormat = VK_FORMAT_B8G8R8A8_SRGB;  // the MIT-SHM images' format
constexpr std::uint32_t kWidth = 480, kHeight = 600;
constexpr VkImageAspectFlags kColor = VK_IMAGE_ASPECT_COLOR_BIT;
constexpr VkPipelineStageFlags2 kTransfer = VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT;
constexpr VkPipelineStageFlags2 kAttachmentStage = VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT;
constexpr VkAccessFlags2 kAttachment =
    VK_ACCESS_2_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT;

using Pixels = std::vector<std::uint8_t>;  // kWidth x kHeight x BGRA, sRGB codes

// A frame for the panel to cover: stripes and a gradient (so the panel's translucency shows),
// in two variants.
Pixels frame(int variant) {
  Pixels p(std::size_t(kWidth) * kHeight * 4);
  for (std::uint32_t y = 0; y < kHeight; ++y)
    for (std::uint32_t x = 0; x < kWidth; ++x) {
      std::uint8_t* px = &p[(std::size_t(y) * kWidth + x) * 4];
      const bool stripe = ((x + y * variant) / 7) % 2 == 0;
      px[0] = std::uint8_t(variant == 0 ? x * 255 / kWidth : 255 - y * 255 / kHeight);
      px[1] = stripe ? 230 : 20;
      px[2] = std::uint8_t(variant == 0 ? y * 255 / kHeight : 128);
      px[3] = 255;
    }
  return p;
}

// The viewer's own panel, laid out for a display of the test's size; `frameMs` is one of the
// numbers it shows (a change of the panel). The draw data live until the next call.
ImDrawData* panel(double frameMs) {
  ImGuiIO& io = ImGui::GetIO();
  io.DisplaySize = ImVec2(float(kWidth), float(kHeight));
  io.DeltaTime = 1.0f / 60.0f;
  samples::SceneSettings settings;
  glm::vec3 light(1.0f, 2.0f, 3.0f);
  float splitAt = 0.5f;
  samples::PanelInfo info{
      .deviceName = "llvmpipe", .presentMode = "x11-shm", .methods = {"flat", "normal-map"}};
  info.frameMs = frameMs;
  info.renderMs = 12.5;
  // A few frames: a window that appears is laid out unseen first, then sized to fit.
  for (int i = 0; i < 4; ++i) {
    ImGui::NewFrame();
    samples::drawPanel(settings, light, splitAt, info);
    ImGui::Render();
  }
  return ImGui::GetDrawData();
}

class PanelLayerTest : public test::GpuTest {
 protected:
  void SetUp() override {
    GpuTest::SetUp();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;
    ImGui::StyleColorsDark();
    unsigned char* pixels = nullptr;
    int w = 0, h = 0;
    ImGui::GetIO().Fonts->GetTexDataAsRGBA32(&pixels, &w, &h);  // builds the default font
    VkDescriptorPoolSize size{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 4};
    VkDescriptorPoolCreateInfo info{.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO,
                                    .flags = VK_DESCRIPTOR_POOL_CREATE_FREE_DESCRIPTOR_SET_BIT,
                                    .maxSets = 4,
                                    .poolSizeCount = 1,
                                    .pPoolSizes = &size};
    VK_CHECK(vkCreateDescriptorPool(test::gpu().device(), &info, nullptr, &imguiPool_));
    target_ = Image(test::gpu(),
                    {.width = kWidth,
                     .height = kHeight,
                     .format = kWindowFormat,
                     .usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT |
                              VK_IMAGE_USAGE_TRANSFER_DST_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT,
                     .name = "test.window"});
    staging_ = Buffer(test::gpu(), kWidth * kHeight * 4,
                      VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                      MemoryUsage::Readback, "test.staging");
  }
  void TearDown() override {
    vkDeviceWaitIdle(test::gpu().device());
    endBackend();
    ImGui::DestroyContext();
    vkDestroyDescriptorPool(test::gpu().device(), imguiPool_, nullptr);
    GpuTest::TearDown();
  }

  // ImGui's Vulkan backend, its pipeline made for `pass`, its font uploaded.
  void startBackend(VkRenderPass pass) {
    endBackend();
    ImGui_ImplVulkan_InitInfo init{};
    init.Instance = test::gpu().instance();
    init.PhysicalDevice = test::gpu().physicalDevice();
    init.Device = test::gpu().device();
    init.QueueFamily = test::gpu().queueFamily();
    init.Queue = test::gpu().queue();
    init.DescriptorPool = imguiPool_;
    init.MinImageCount = 2;
    init.ImageCount = 2;
    init.MSAASamples = VK_SAMPLE_COUNT_1_BIT;
    ASSERT_TRUE(ImGui_ImplVulkan_Init(&init, pass));
    backend_ = true;
    ASSERT_TRUE(test::gpu().submitAndWait(
        [](VkCommandBuffer cmd) { ImGui_ImplVulkan_CreateFontsTexture(cmd); }));
    ImGui_ImplVulkan_DestroyFontUploadObjects();
  }
  void endBackend() {
    if (backend_) ImGui_ImplVulkan_Shutdown();
    backend_ = false;
  }

  // Writes `background` into the window image, records `draw` with the image in
  // COLOR_ATTACHMENT_OPTIMAL, and reads the image back.
  Pixels drawOver(const Pixels& background, const std::function<void(VkCommandBuffer)>& draw) {
    std::memcpy(staging_.mapped(), background.data(), background.size());
    VkBufferImageCopy region{.imageSubresource = {kColor, 0, 0, 1},
                             .imageExtent = {kWidth, kHeight, 1}};
    Status done = test::gpu().submitAndWait([&](VkCommandBuffer cmd) {
      VkImage image = target_.handle();
      transitionImage(cmd, image, kColor, VK_IMAGE_LAYOUT_UNDEFINED,
                      VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, kTransfer, VK_ACCESS_2_NONE, kTransfer,
                      VK_ACCESS_2_TRANSFER_WRITE_BIT);
      vkCmdCopyBufferToImage(cmd, staging_.handle(), image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1,
                             &region);
      transitionImage(cmd, image, kColor, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                      VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, kTransfer,
                      VK_ACCESS_2_TRANSFER_WRITE_BIT, kAttachmentStage, kAttachment);
      draw(cmd);
      transitionImage(cmd, image, kColor, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                      VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, kAttachmentStage,
                      VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, kTransfer,
                      VK_ACCESS_2_TRANSFER_READ_BIT);
      vkCmdCopyImageToBuffer(cmd, image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, staging_.handle(), 1,
                             &region);
      barrierToHost(cmd, kTransfer, VK_ACCESS_2_TRANSFER_WRITE_BIT);
    });
    EXPECT_TRUE(done);
    Pixels out(background.size());
    std::memcpy(out.data(), staging_.mapped(), out.size());
    return out;
  }

  // ImGui's backend straight over `background`, as the presenter drew the panel before the layer.
  Pixels direct(const Pixels& background, ImDrawData* ui) {
    VkAttachmentDescription color{.format = kWindowFormat,
                                  .samples = VK_SAMPLE_COUNT_1_BIT,
                                  .loadOp = VK_ATTACHMENT_LOAD_OP_LOAD,
                                  .storeOp = VK_ATTACHMENT_STORE_OP_STORE,
                                  .stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE,
                                  .stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE,
                                  .initialLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                                  .finalLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
    VkAttachmentReference ref{0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
    VkSubpassDescription subpass{.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS,
                                 .colorAttachmentCount = 1,
                                 .pColorAttachments = &ref};
    VkRenderPassCreateInfo info{.sType = VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO,
                                .attachmentCount = 1,
                                .pAttachments = &color,
                                .subpassCount = 1,
                                .pSubpasses = &subpass};
    UniqueRenderPass pass;
    VK_CHECK(vkCreateRenderPass(test::gpu().device(), &info, nullptr,
                                pass.receive(test::gpu().device())));
    VkImageView view = target_.view();
    VkFramebufferCreateInfo fbInfo{.sType = VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO,
                                   .renderPass = pass.get(),
                                   .attachmentCount = 1,
                                   .pAttachments = &view,
                                   .width = kWidth,
                                   .height = kHeight,
                                   .layers = 1};
    UniqueFramebuffer fb;
    VK_CHECK(vkCreateFramebuffer(test::gpu().device(), &fbInfo, nullptr,
                                 fb.receive(test::gpu().device())));
    startBackend(pass.get());
    return drawOver(background, [&](VkCommandBuffer cmd) {
      VkRenderPassBeginInfo rp{.sType = VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO,
                               .renderPass = pass.get(),
                               .framebuffer = fb.get(),
                               .renderArea = {{0, 0}, {kWidth, kHeight}}};
      vkCmdBeginRenderPass(cmd, &rp, VK_SUBPASS_CONTENTS_INLINE);
      ImGui_ImplVulkan_RenderDrawData(ui, cmd);
      vkCmdEndRenderPass(cmd);
    });
  }

  Pixels layered(PanelLayer& layer, const Pixels& background, ImDrawData* ui) {
    return drawOver(background, [&](VkCommandBuffer cmd) {
      layer.record(cmd, ui, target_.view(), {kWidth, kHeight});
    });
  }

  VkDescriptorPool imguiPool_ = VK_NULL_HANDLE;
  bool backend_ = false;
  Image target_;
  Buffer staging_;
};

struct Difference {
  int max = 0;             // the largest difference of one channel, in codes
  std::size_t pixels = 0;  // pixels with any channel different
};
Difference compare(const Pixels& a, const Pixels& b) {
  Difference d;
  for (std::size_t i = 0; i < a.size(); i += 4) {
    int most = 0;
    for (int c = 0; c < 4; ++c) most = std::max(most, std::abs(int(a[i + c]) - int(b[i + c])));
    d.max = std::max(d.max, most);
    d.pixels += most > 0;
  }
  return d;
}

TEST_F(PanelLayerTest, LooksLikeTheDirectDrawOverEveryFrameAndRedrawsOnlyWhatChanged) {
  const Pixels backgrounds[2] = {frame(0), frame(1)};
  ImDrawData* ui = panel(16.25);
  Pixels expected[2] = {direct(backgrounds[0], ui), direct(backgrounds[1], ui)};
  // The panel is there, and shows the frames through it: they differ under it.
  const Difference shown = compare(expected[0], backgrounds[0]);
  EXPECT_GT(shown.pixels, std::size_t(kWidth) * kHeight / 4);
  EXPECT_GT(compare(expected[0], expected[1]).pixels, std::size_t(kWidth) * kHeight / 2);

  auto layer = PanelLayer::create(test::gpu(), kWindowFormat);
  ASSERT_TRUE(layer) << layer.error().message;
  startBackend(layer->renderPass());
  for (int i = 0; i < 2; ++i) {
    const Pixels got = layered(*layer, backgrounds[i], ui);
    const Difference d = compare(got, expected[i]);
    // Rounding only: the direct draws round to 8-bit sRGB after each draw, the layer to half floats
    // (in this panel, a fifth of its pixels differ by one code, none by more).
    EXPECT_LE(d.max, 1) << "frame " << i;
    EXPECT_LT(d.pixels, shown.pixels / 2) << "frame " << i;
    // Outside the panel the frame is untouched.
    EXPECT_EQ(got[0 * 4 + 1], backgrounds[i][0 * 4 + 1]);
    const std::size_t last = (std::size_t(kWidth) * kHeight - 1) * 4;
    EXPECT_EQ(std::memcmp(&got[last], &backgrounds[i][last], 4), 0);
  }
  EXPECT_EQ(layer->redraws(), 1);  // the second frame reused the layer
  EXPECT_EQ(layer->composites(), 2);

  // A changed number is a changed panel: drawn again, and shown as ImGui would draw it.
  ImDrawData* changed = panel(33.5);
  const Pixels got = layered(*layer, backgrounds[0], changed);
  EXPECT_EQ(layer->redraws(), 2);
  endBackend();
  const Pixels want = direct(backgrounds[0], changed);
  EXPECT_GT(compare(want, expected[0]).pixels, 0u);  // the text did change
  EXPECT_LE(compare(got, want).max, 1);
}

TEST(PanelDrawData, BytesChangeWithWhatIsDrawnAndBoundsAreThePanels) {
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;
  unsigned char* pixels = nullptr;
  int w = 0, h = 0;
  ImGui::GetIO().Fonts->GetTexDataAsRGBA32(&pixels, &w, &h);
  const std::vector<std::byte> a = samples::drawDataBytes(*panel(16.25));
  EXPECT_EQ(samples::drawDataBytes(*panel(16.25)), a);
  EXPECT_NE(samples::drawDataBytes(*panel(16.5)), a);
  ImDrawData* ui = panel(16.25);
  const VkRect2D r = samples::drawDataBounds(*ui, {kWidth, kHeight});
  // The panel's window, not the display (whether the bounds hold every pixel drawn: the test
  // above, whose composite draws only within them).
  EXPECT_GT(r.extent.width, 100u);
  EXPECT_LT(std::uint64_t(r.extent.width) * r.extent.height, std::uint64_t(kWidth) * kHeight);
  ImGui::DestroyContext();
}

}  // namespace
}  // namespace wrinkle
