#include "gpu/descriptors.h"

#include <utility>

#include "gpu/context.h"
#include "gpu/live_objects.h"
#include "gpu/vk_check.h"

namespace wrinkle {

DescriptorSetLayout::DescriptorSetLayout(const Context& ctx,
                                         const std::vector<DescriptorBinding>& bindings,
                                         const std::string& name)
    : device_(ctx.device()), bindings_(bindings) {
  std::vector<VkDescriptorSetLayoutBinding> vk;
  for (const auto& b : bindings)
    vk.push_back({.binding = b.binding, .descriptorType = b.type, .descriptorCount = 1, .stageFlags = b.stages});
  VkDescriptorSetLayoutCreateInfo info{.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO,
                                       .bindingCount = static_cast<std::uint32_t>(vk.size()),
                                       .pBindings = vk.data()};
  VK_CHECK(vkCreateDescriptorSetLayout(device_, &info, nullptr, &layout_));
  countVulkanObject(VK_OBJECT_TYPE_DESCRIPTOR_SET_LAYOUT, +1);
  ctx.setName(layout_, VK_OBJECT_TYPE_DESCRIPTOR_SET_LAYOUT, name);
}

void DescriptorSetLayout::destroy() {
  if (layout_) {
    vkDestroyDescriptorSetLayout(device_, layout_, nullptr);
    countVulkanObject(VK_OBJECT_TYPE_DESCRIPTOR_SET_LAYOUT, -1);
  }
}
DescriptorSetLayout::~DescriptorSetLayout() { destroy(); }
DescriptorSetLayout::DescriptorSetLayout(DescriptorSetLayout&& other) noexcept { *this = std::move(other); }
DescriptorSetLayout& DescriptorSetLayout::operator=(DescriptorSetLayout&& other) noexcept {
  if (this != &other) {
    destroy();
    device_ = std::exchange(other.device_, VK_NULL_HANDLE);
    layout_ = std::exchange(other.layout_, VK_NULL_HANDLE);
    bindings_ = std::move(other.bindings_);
  }
  return *this;
}

DescriptorPool::DescriptorPool(const Context& ctx, std::uint32_t maxSets, std::uint32_t perSet,
                               const std::string& name)
    : device_(ctx.device()) {
  VkDescriptorPoolSize sizes[] = {
      {VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, maxSets * perSet},
      {VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, maxSets * perSet},
  };
  VkDescriptorPoolCreateInfo info{.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO,
                                  .maxSets = maxSets,
                                  .poolSizeCount = 2,
                                  .pPoolSizes = sizes};
  VK_CHECK(vkCreateDescriptorPool(device_, &info, nullptr, &pool_));
  countVulkanObject(VK_OBJECT_TYPE_DESCRIPTOR_POOL, +1);
  ctx.setName(pool_, VK_OBJECT_TYPE_DESCRIPTOR_POOL, name);
}

void DescriptorPool::destroy() {
  if (pool_) {
    vkDestroyDescriptorPool(device_, pool_, nullptr);
    countVulkanObject(VK_OBJECT_TYPE_DESCRIPTOR_POOL, -1);
  }
}
DescriptorPool::~DescriptorPool() { destroy(); }
DescriptorPool::DescriptorPool(DescriptorPool&& other) noexcept { *this = std::move(other); }
DescriptorPool& DescriptorPool::operator=(DescriptorPool&& other) noexcept {
  if (this != &other) {
    destroy();
    device_ = std::exchange(other.device_, VK_NULL_HANDLE);
    pool_ = std::exchange(other.pool_, VK_NULL_HANDLE);
  }
  return *this;
}

VkDescriptorSet DescriptorPool::allocate(const DescriptorSetLayout& layout) {
  VkDescriptorSetLayout l = layout.handle();
  VkDescriptorSetAllocateInfo info{.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO,
                                   .descriptorPool = pool_,
                                   .descriptorSetCount = 1,
                                   .pSetLayouts = &l};
  VkDescriptorSet set = VK_NULL_HANDLE;
  VK_CHECK(vkAllocateDescriptorSets(device_, &info, &set));
  return set;
}

void writeUniformBuffer(VkDevice device, VkDescriptorSet set, std::uint32_t binding,
                        VkBuffer buffer, VkDeviceSize size) {
  VkDescriptorBufferInfo info{.buffer = buffer, .offset = 0, .range = size};
  VkWriteDescriptorSet write{.sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET,
                             .dstSet = set,
                             .dstBinding = binding,
                             .descriptorCount = 1,
                             .descriptorType = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER,
                             .pBufferInfo = &info};
  vkUpdateDescriptorSets(device, 1, &write, 0, nullptr);
}

void writeCombinedImageSampler(VkDevice device, VkDescriptorSet set, std::uint32_t binding,
                               VkImageView view, VkSampler sampler) {
  VkDescriptorImageInfo info{.sampler = sampler,
                             .imageView = view,
                             .imageLayout = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
  VkWriteDescriptorSet write{.sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET,
                             .dstSet = set,
                             .dstBinding = binding,
                             .descriptorCount = 1,
                             .descriptorType = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER,
                             .pImageInfo = &info};
  vkUpdateDescriptorSets(device, 1, &write, 0, nullptr);
}

}  // namespace wrinkle
