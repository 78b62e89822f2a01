// The synchronization-validation preset (CMakePresets.json, testPreset sync-validation) turns on
// the validation layer's synchronization checks through VK_LAYER_ENABLES. This test proves which
// mode the suite runs in: two copies into one buffer with no barrier between them are a
// write-after-write hazard, reported exactly when synchronization validation is on and never
// otherwise (core validation does not look at hazards).
#include <cstdlib>
#include <cstring>
#include <string>

#include "gpu/buffer.h"
#include "gpu_test.h"

namespace wrinkle::test {
namespace {

bool syncValidationRequested() {
  const char* enables = std::getenv("VK_LAYER_ENABLES");
  return enables &&
         std::strstr(enables, "VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT");
}

TEST(SyncValidation, AMissingBarrierIsReportedExactlyWhenEnabled) {
  gpu().resetValidationMessages();
  const VkBufferUsageFlags usage =
      VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT;
  Buffer src(gpu(), 256, usage, MemoryUsage::Upload, "hazard.src");
  Buffer dst(gpu(), 256, usage, MemoryUsage::DeviceLocal, "hazard.dst");
  Status s = gpu().submitAndWait([&](VkCommandBuffer cmd) {
    const VkBufferCopy region{.size = 256};
    vkCmdCopyBuffer(cmd, src.handle(), dst.handle(), 1, &region);
    vkCmdCopyBuffer(cmd, src.handle(), dst.handle(), 1, &region);  // no barrier: WRITE_AFTER_WRITE
  });
  ASSERT_TRUE(s) << s.error().message;
  std::string hazards;
  for (const std::string& m : gpu().validationMessages())
    if (m.find("SYNC-HAZARD-WRITE-AFTER-WRITE") != std::string::npos) hazards += m + "\n";
  gpu().resetValidationMessages();
  std::printf("synchronization validation %s\n", syncValidationRequested() ? "on" : "off");
  if (syncValidationRequested())
    EXPECT_FALSE(hazards.empty())
        << "VK_LAYER_ENABLES asks for synchronization validation, but the layer "
           "did not report the missing barrier";
  else
    EXPECT_TRUE(hazards.empty()) << hazards;
}

}  // namespace
}  // namespace wrinkle::test
