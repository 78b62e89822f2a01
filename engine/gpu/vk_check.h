// Vulkan calls that should never fail go through VK_CHECK: on failure it throws VulkanError with
// the VkResult's name, the call and file:line (in every build type: a check that vanishes in
// Release checks nothing). Expected failures are values instead (core/error.h).
#pragma once

#include <stdexcept>
#include <string>

#include <vulkan/vulkan.h>

namespace wrinkle {

class VulkanError : public std::runtime_error {
 public:
  VulkanError(VkResult result, const std::string& what) : std::runtime_error(what), result_(result) {}
  VkResult result() const { return result_; }

 private:
  VkResult result_;
};

const char* vkResultName(VkResult result);

[[noreturn]] void throwVulkanError(VkResult result, const char* call, const char* file, int line);

}  // namespace wrinkle

#define VK_CHECK(call)                                                          \
  do {                                                                          \
    VkResult vkCheckResult_ = (call);                                           \
    if (vkCheckResult_ != VK_SUCCESS)                                           \
      ::wrinkle::throwVulkanError(vkCheckResult_, #call, __FILE__, __LINE__);   \
  } while (0)
