// Every Vulkan object has one owner: when a constructor that creates several objects throws
// halfway (a failed VK_CHECK, forced here with failNthVkCheck), what it created before is
// destroyed. The judge is the validation layer's object tracker, which lists every object still
// alive when a device is destroyed: each test runs on a device of its own and destroys it.
#include <functional>
#include <string>
#include <vector>

#include "gpu/buffer.h"
#include "gpu/live_objects.h"
#include "gpu/pipeline.h"
#include "gpu/texture.h"
#include "gpu/vk_check.h"
#include "gpu_test.h"
#include "render/renderer.h"
#include "scene/procedural_scene.h"

namespace wrinkle::test {
namespace {

std::string joined(const std::vector<std::string>& messages) {
  std::string all;
  for (const std::string& m : messages) all += m + "\n";
  return all;
}

// Builds an object with `make` on a fresh device, making its 1st, 2nd, ... VK_CHECK fail in turn
// until it is built without reaching the failing check. Returns how many checks were made to fail
// (each one threw); `messages` gets everything the validation layer said, up to and including the
// destruction of the device.
int failEachCheckInTurn(const std::function<void(Context&)>& make,
                        std::vector<std::string>& messages) {
  int thrown = 0;
  {
    auto ctx =
        Context::create({.validation = true, .onValidationMessage = [&](const std::string& m) {
                           messages.push_back(m);
                         }});
    if (!ctx) {
      ADD_FAILURE() << ctx.error().message;
      return 0;
    }
    for (int n = 1; n < 64; ++n) {
      failNthVkCheck(n);
      try {
        make(**ctx);
      } catch (const VulkanError& e) {
        EXPECT_EQ(e.result(), VK_ERROR_OUT_OF_DEVICE_MEMORY) << e.what();
        ++thrown;
        continue;
      }
      break;
    }
    failNthVkCheck(0);
  }  // vkDestroyDevice: the object tracker reports any object left alive
  return thrown;
}

TEST(Ownership, BufferDestroysWhatItCreatedWhenItsConstructorThrows) {
  std::vector<std::string> messages;
  const int thrown = failEachCheckInTurn(
      [](Context& ctx) {
        Buffer b(ctx, 4096, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, MemoryUsage::Upload,
                 "ownership.buffer");
      },
      messages);
  EXPECT_EQ(thrown, 4) << "create, allocate, bind, map";
  EXPECT_TRUE(messages.empty()) << joined(messages);
}

TEST(Ownership, ImageDestroysWhatItCreatedWhenItsConstructorThrows) {
  std::vector<std::string> messages;
  const int thrown = failEachCheckInTurn(
      [](Context& ctx) {
        Image image(ctx, {.width = 16,
                          .height = 16,
                          .usage = VK_IMAGE_USAGE_SAMPLED_BIT,
                          .name = "ownership.image"});
      },
      messages);
  EXPECT_EQ(thrown, 4) << "create, allocate, bind, view";
  EXPECT_TRUE(messages.empty()) << joined(messages);
}

TEST(Ownership, PipelineDestroysWhatItCreatedWhenItsConstructorThrows) {
  auto vs = compiler().compileFile(WRINKLE_TEST_DATA_DIR "/shaders/gpu/triangle.vert",
                                   ShaderStage::Vertex);
  auto fs = compiler().compileFile(WRINKLE_TEST_DATA_DIR "/shaders/gpu/constant.frag",
                                   ShaderStage::Fragment);
  ASSERT_TRUE(vs && fs);
  std::vector<std::string> messages;
  const int thrown = failEachCheckInTurn(
      [&](Context& ctx) {
        Pipeline pipeline(ctx, {.vertexSpirv = &vs->spirv,
                                .fragmentSpirv = &fs->spirv,
                                .colorFormats = {VK_FORMAT_R8G8B8A8_UNORM},
                                .pushConstantSize = 32,  // what triangle.vert reads
                                .name = "ownership.pipeline"});
      },
      messages);
  EXPECT_EQ(thrown, 4) << "layout, two shader modules, pipeline";
  EXPECT_TRUE(messages.empty()) << joined(messages);
}

// The live-object count (gpu/live_objects.h) follows every creation and destruction: a context's
// own objects, a buffer's two, a render's, and a constructor that throws halfway leaves it as it
// was. Baselines are taken in the test: the suite's shared objects stay alive around it.
TEST(Ownership, LiveObjectCountFollowsCreationAndDestruction) {
  auto scene = makeProceduralScene({.shape = ShapeKind::Sphere, .method = BumpMethod::NormalMap});
  ASSERT_TRUE(scene);
  const std::int64_t base = liveVulkanObjects();
  {
    auto ctx = Context::create({.validation = true});
    ASSERT_TRUE(ctx) << ctx.error().message;
    EXPECT_EQ(liveVulkanObjects(), base + 5) << "instance, messenger, device, command pool, fence: "
                                             << liveVulkanObjectsSummary();
    const std::int64_t withContext = liveVulkanObjects();
    {
      Buffer b(**ctx, 4096, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, MemoryUsage::Upload, "live.buffer");
      EXPECT_EQ(liveVulkanObjects(), withContext + 2) << "buffer and memory: " << liveVulkanObjectsSummary();
      Buffer moved = std::move(b);
      EXPECT_EQ(liveVulkanObjects(), withContext + 2) << "a move is no new object";
    }
    EXPECT_EQ(liveVulkanObjects(), withContext) << liveVulkanObjectsSummary();
    for (int n = 1; n <= 4; ++n) {  // create, allocate, bind, map
      failNthVkCheck(n);
      EXPECT_THROW(Buffer(**ctx, 4096, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, MemoryUsage::Upload, "live.fail"),
                   VulkanError);
      failNthVkCheck(0);
      EXPECT_EQ(liveVulkanObjects(), withContext) << "check " << n << " failed: " << liveVulkanObjectsSummary();
    }
    ASSERT_TRUE(renderOffscreen(**ctx, compiler(), *scene, {.width = 32, .height = 32, .normalAov = true}));
    EXPECT_EQ(liveVulkanObjects(), withContext) << "a render without a cache keeps nothing: "
                                                << liveVulkanObjectsSummary();
  }
  EXPECT_EQ(liveVulkanObjects(), base) << liveVulkanObjectsSummary();
}

// The timestamp query pool of a timed render: made to fail at the render's last check, the
// query-result read, after the pool and everything else of the render exist.
TEST(Ownership, RenderOffscreenDestroysItsQueryPoolWhenItThrows) {
  auto scene = makeProceduralScene({.shape = ShapeKind::Plane, .method = BumpMethod::Flat});
  ASSERT_TRUE(scene);
  std::vector<std::string> messages;
  std::string what;
  {
    auto ctx =
        Context::create({.validation = true, .onValidationMessage = [&](const std::string& m) {
                           messages.push_back(m);
                         }});
    ASSERT_TRUE(ctx) << ctx.error().message;
    ASSERT_TRUE((*ctx)->capabilities().timestamps);
    const RenderOptions options{.width = 16, .height = 16, .timedFrames = 1};
    const long before = vkCheckCount();
    ASSERT_TRUE(renderOffscreen(**ctx, compiler(), *scene, options));
    const long checks = vkCheckCount() - before;  // the same render makes the same checks again
    failNthVkCheck(int(checks));
    try {
      (void)renderOffscreen(**ctx, compiler(), *scene, options);
    } catch (const VulkanError& e) {
      what = e.what();
    }
    failNthVkCheck(0);
  }
  EXPECT_NE(what.find("vkGetQueryPoolResults"), std::string::npos) << "failed elsewhere: " << what;
  EXPECT_TRUE(messages.empty()) << joined(messages);
}

}  // namespace
}  // namespace wrinkle::test
