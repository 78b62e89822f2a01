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

/// Test hook (fault injection): the n-th VK_CHECK from now on, on this thread, throws
/// VK_ERROR_OUT_OF_DEVICE_MEMORY although its call succeeded, as if that call had failed. n = 0
/// turns it off. Lets a test make any constructor throw halfway and check that what it created
/// before is destroyed (tests/gpu/test_ownership.cpp).
void failNthVkCheck(int n);
/// How many VK_CHECKs this thread has passed since it started (what to give failNthVkCheck to
/// reach a given check of a call that was counted once before).
long vkCheckCount();

namespace detail {
inline thread_local int vkCheckFailCountdown = 0;
inline thread_local long vkChecksPassed = 0;
// An injected failure for the check that has just succeeded, if failNthVkCheck asked for it.
inline VkResult injectedVkResult(VkResult result) {
  ++vkChecksPassed;
  if (result == VK_SUCCESS && vkCheckFailCountdown > 0 && --vkCheckFailCountdown == 0)
    return VK_ERROR_OUT_OF_DEVICE_MEMORY;
  return result;
}
}  // namespace detail

}  // namespace wrinkle

#define VK_CHECK(call)                                                        \
  do {                                                                        \
    VkResult vkCheckResult_ = ::wrinkle::detail::injectedVkResult(call);      \
    if (vkCheckResult_ != VK_SUCCESS)                                         \
      ::wrinkle::throwVulkanError(vkCheckResult_, #call, __FILE__, __LINE__); \
  } while (0)
