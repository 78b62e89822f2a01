// Descriptor set layouts, a pool and the two kinds of writes wrinkle uses (uniform buffers and
// combined image samplers). Binding numbers come from shaders/include/wrinkle_shared.h, the one
// header both GLSL and C++ read.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <vulkan/vulkan.h>

namespace wrinkle {

class Context;

struct DescriptorBinding {
  std::uint32_t binding = 0;
  VkDescriptorType type = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER;
  VkShaderStageFlags stages = VK_SHADER_STAGE_ALL_GRAPHICS;
};

class DescriptorSetLayout {
 public:
  DescriptorSetLayout() = default;
  DescriptorSetLayout(const Context& ctx, const std::vector<DescriptorBinding>& bindings,
                      const std::string& name);
  ~DescriptorSetLayout();
  DescriptorSetLayout(DescriptorSetLayout&& other) noexcept;
  DescriptorSetLayout& operator=(DescriptorSetLayout&& other) noexcept;

  VkDescriptorSetLayout handle() const { return layout_; }
  const std::vector<DescriptorBinding>& bindings() const { return bindings_; }

 private:
  void destroy();
  VkDevice device_ = VK_NULL_HANDLE;
  VkDescriptorSetLayout layout_ = VK_NULL_HANDLE;
  std::vector<DescriptorBinding> bindings_;
};

/// A pool sized for `maxSets` sets of up to `perSet` descriptors of each type; sets live as long
/// as the pool.
class DescriptorPool {
 public:
  DescriptorPool() = default;
  DescriptorPool(const Context& ctx, std::uint32_t maxSets, std::uint32_t perSet,
                 const std::string& name);
  ~DescriptorPool();
  DescriptorPool(DescriptorPool&& other) noexcept;
  DescriptorPool& operator=(DescriptorPool&& other) noexcept;

  VkDescriptorSet allocate(const DescriptorSetLayout& layout);

 private:
  void destroy();
  VkDevice device_ = VK_NULL_HANDLE;
  VkDescriptorPool pool_ = VK_NULL_HANDLE;
};

void writeUniformBuffer(VkDevice device, VkDescriptorSet set, std::uint32_t binding,
                        VkBuffer buffer, VkDeviceSize size);
void writeCombinedImageSampler(VkDevice device, VkDescriptorSet set, std::uint32_t binding,
                               VkImageView view, VkSampler sampler);

}  // namespace wrinkle
