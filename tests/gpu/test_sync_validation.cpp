// The synchronization-validation preset (CMakePresets.json, testPreset sync-validation) turns on
// the validation layer's synchronization checks through VK_LAYER_ENABLES, those between
// submissions included (VALIDATION_CHECK_ENABLE_SYNCHRONIZATION_VALIDATION_QUEUE_SUBMIT: without
// it the layer 1.3.239 compares accesses within each command buffer only). These tests prove which
// mode the suite runs in: two copies into one buffer with no barrier between them are a
// write-after-write hazard, reported exactly when synchronization validation is on and never
// otherwise (core validation does not look at hazards); in two submissions, reported exactly when
// the checks between submissions are on too.
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "gpu/buffer.h"
#include "gpu/device_handle.h"
#include "gpu/vk_check.h"
#include "gpu_test.h"

namespace wrinkle::test {
namespace {

bool enabled(const char* feature) {
  const char* enables = std::getenv("VK_LAYER_ENABLES");
  return enables && std::strstr(enables, feature);
}
bool syncValidationRequested() {
  return enabled("VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT");
}
bool betweenSubmissionsRequested() {
  return syncValidationRequested() &&
         enabled("VALIDATION_CHECK_ENABLE_SYNCHRONIZATION_VALIDATION_QUEUE_SUBMIT");
}

std::string hazardsIn(const std::vector<std::string>& messages) {
  std::string hazards;
  for (const std::string& m : messages)
    if (m.find("SYNC-HAZARD-WRITE-AFTER-WRITE") != std::string::npos) hazards += m + "\n";
  return hazards;
}

// The two buffers each hazard test copies between, 256 bytes each.
struct CopyBuffers {
  static constexpr VkBufferUsageFlags kUsage =
      VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT;
  Buffer src{gpu(), 256, kUsage, MemoryUsage::Upload, "hazard.src"};
  Buffer dst{gpu(), 256, kUsage, MemoryUsage::DeviceLocal, "hazard.dst"};
};

TEST(SyncValidation, AMissingBarrierIsReportedExactlyWhenEnabled) {
  gpu().resetValidationMessages();
  const CopyBuffers buffers;
  const Buffer &src = buffers.src, &dst = buffers.dst;
  Status s = gpu().submitAndWait([&](VkCommandBuffer cmd) {
    const VkBufferCopy region{.size = 256};
    vkCmdCopyBuffer(cmd, src.handle(), dst.handle(), 1, &region);
    vkCmdCopyBuffer(cmd, src.handle(), dst.handle(), 1, &region);  // no barrier: WRITE_AFTER_WRITE
  });
  ASSERT_TRUE(s) << s.error().message;
  const std::string hazards = hazardsIn(gpu().validationMessages());
  gpu().resetValidationMessages();
  std::printf("synchronization validation %s\n", syncValidationRequested() ? "on" : "off");
  if (syncValidationRequested())
    EXPECT_FALSE(hazards.empty())
        << "VK_LAYER_ENABLES asks for synchronization validation, but the layer "
           "did not report the missing barrier";
  else
    EXPECT_TRUE(hazards.empty()) << hazards;
}

// Two batches of one submit, each a copy into one buffer, with nothing between them (a fence
// wait between them would order them for the layer too).
TEST(SyncValidation, AHazardBetweenSubmissionsIsReportedExactlyWhenEnabled) {
  gpu().resetValidationMessages();
  const CopyBuffers buffers;
  const Buffer &src = buffers.src, &dst = buffers.dst;
  const VkDevice device = gpu().device();
  VkCommandPoolCreateInfo poolInfo{.sType = VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO,
                                   .queueFamilyIndex = gpu().queueFamily()};
  UniqueCommandPool pool;
  VK_CHECK(vkCreateCommandPool(device, &poolInfo, nullptr, pool.receive(device)));
  VkCommandBuffer cmds[2] = {};
  VkCommandBufferAllocateInfo alloc{.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO,
                                    .commandPool = pool.get(),
                                    .level = VK_COMMAND_BUFFER_LEVEL_PRIMARY,
                                    .commandBufferCount = 2};
  VK_CHECK(vkAllocateCommandBuffers(device, &alloc, cmds));
  VkCommandBufferSubmitInfo cmdInfo[2] = {};
  VkSubmitInfo2 batches[2] = {};
  for (int i = 0; i < 2; ++i) {
    VkCommandBufferBeginInfo begin{.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    VK_CHECK(vkBeginCommandBuffer(cmds[i], &begin));
    const VkBufferCopy region{.size = 256};
    vkCmdCopyBuffer(cmds[i], src.handle(), dst.handle(), 1, &region);
    VK_CHECK(vkEndCommandBuffer(cmds[i]));
    cmdInfo[i] = {.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_SUBMIT_INFO, .commandBuffer = cmds[i]};
    batches[i] = {.sType = VK_STRUCTURE_TYPE_SUBMIT_INFO_2,
                  .commandBufferInfoCount = 1,
                  .pCommandBufferInfos = &cmdInfo[i]};
  }
  VK_CHECK(vkQueueSubmit2(gpu().queue(), 2, batches, VK_NULL_HANDLE));
  VK_CHECK(vkQueueWaitIdle(gpu().queue()));
  const std::string hazards = hazardsIn(gpu().validationMessages());
  gpu().resetValidationMessages();
  std::printf("synchronization validation between submissions %s\n",
              betweenSubmissionsRequested() ? "on" : "off");
  if (betweenSubmissionsRequested())
    EXPECT_FALSE(hazards.empty()) << "VK_LAYER_ENABLES asks for the checks between submissions, "
                                     "but the layer did not report the missing dependency";
  else
    EXPECT_TRUE(hazards.empty()) << hazards;
}

}  // namespace
}  // namespace wrinkle::test
