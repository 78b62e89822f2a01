#include "gpu/vk_check.h"

#include <vulkan/vk_enum_string_helper.h>

namespace wrinkle {

const char* vkResultName(VkResult result) { return string_VkResult(result); }

void throwVulkanError(VkResult result, const char* call, const char* file, int line) {
  throw VulkanError(result, std::string(file) + ":" + std::to_string(line) + ": " + call +
                                " failed with " + vkResultName(result));
}

void failNthVkCheck(int n) { detail::vkCheckFailCountdown = n > 0 ? n : 0; }

long vkCheckCount() { return detail::vkChecksPassed; }

}  // namespace wrinkle
