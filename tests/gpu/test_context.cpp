// A Context enables an optional device extension where the device has it and leaves out one it
// has not, instead of failing to create the device; hasDeviceExtension() says which it enabled.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "gpu/context.h"

namespace wrinkle::test {
namespace {

bool deviceOffers(VkPhysicalDevice device, const std::string& name) {
  std::uint32_t n = 0;
  vkEnumerateDeviceExtensionProperties(device, nullptr, &n, nullptr);
  std::vector<VkExtensionProperties> all(n);
  vkEnumerateDeviceExtensionProperties(device, nullptr, &n, all.data());
  for (const VkExtensionProperties& e : all)
    if (name == e.extensionName) return true;
  return false;
}

TEST(Context, OptionalDeviceExtensionsAreEnabledWhereTheDeviceHasThem) {
  const char* kHost = VK_EXT_EXTERNAL_MEMORY_HOST_EXTENSION_NAME;
  const char* kNone = "VK_WRINKLE_no_such_extension";
  std::vector<std::string> messages;
  auto ctx = Context::create(
      {.validation = true,
       .optionalDeviceExtensions = {kHost, kNone},
       .onValidationMessage = [&](const std::string& m) { messages.push_back(m); }});
  ASSERT_TRUE(ctx) << ctx.error().message;
  EXPECT_EQ((*ctx)->hasDeviceExtension(kHost), deviceOffers((*ctx)->physicalDevice(), kHost));
  EXPECT_FALSE((*ctx)->hasDeviceExtension(kNone));
  EXPECT_FALSE((*ctx)->hasDeviceExtension(VK_KHR_SWAPCHAIN_EXTENSION_NAME)) << "neither asked for";
  // Enabled means callable without a validation message: the extension's own query.
  if ((*ctx)->hasDeviceExtension(kHost)) {
    auto query = reinterpret_cast<PFN_vkGetMemoryHostPointerPropertiesEXT>(
        vkGetDeviceProcAddr((*ctx)->device(), "vkGetMemoryHostPointerPropertiesEXT"));
    ASSERT_NE(query, nullptr);
    alignas(65536) static unsigned char page[65536];
    VkMemoryHostPointerPropertiesEXT props{
        .sType = VK_STRUCTURE_TYPE_MEMORY_HOST_POINTER_PROPERTIES_EXT};
    EXPECT_EQ(query((*ctx)->device(), VK_EXTERNAL_MEMORY_HANDLE_TYPE_HOST_ALLOCATION_BIT_EXT, page,
                    &props),
              VK_SUCCESS);
    EXPECT_NE(props.memoryTypeBits, 0u);
  }
  EXPECT_TRUE(messages.empty()) << messages.front();
}

}  // namespace
}  // namespace wrinkle::test
