// Graphics pipelines on dynamic rendering, described by a plain value struct.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <vulkan/vulkan.h>

#include "gpu/device_handle.h"

namespace wrinkle {

class Context;

/// One non-interleaved vertex stream: its own buffer binding holding one attribute.
struct VertexStream {
  std::uint32_t location = 0;
  VkFormat format = VK_FORMAT_R32G32B32_SFLOAT;
  std::uint32_t stride = 12;
};

struct GraphicsPipelineDesc {
  const std::vector<std::uint32_t>* vertexSpirv = nullptr;
  const std::vector<std::uint32_t>* fragmentSpirv = nullptr;
  // Tessellation (both or neither): the topology must then be a patch list of patchControlPoints.
  const std::vector<std::uint32_t>* tessControlSpirv = nullptr;
  const std::vector<std::uint32_t>* tessEvaluationSpirv = nullptr;
  std::uint32_t patchControlPoints = 3;
  std::vector<VertexStream> vertexStreams;  // binding i holds vertexStreams[i]
  std::vector<VkFormat> colorFormats;
  VkFormat depthFormat = VK_FORMAT_UNDEFINED;
  VkPrimitiveTopology topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
  VkCullModeFlags cullMode = VK_CULL_MODE_BACK_BIT;
  VkFrontFace frontFace = VK_FRONT_FACE_COUNTER_CLOCKWISE;  // glTF's front faces
  // Front face set per draw with vkCmdSetFrontFace (core 1.3), so one pipeline draws both
  // mirrored and unmirrored transforms; frontFace is then ignored.
  bool dynamicFrontFace = false;
  VkPolygonMode polygonMode = VK_POLYGON_MODE_FILL;
  bool depthTest = true;
  bool depthWrite = true;
  // Every colour attachment blended as a premultiplied layer over what it holds (colour and
  // alpha: source ONE, destination ONE_MINUS_SRC_ALPHA); off: the fragment replaces it.
  bool premultipliedOver = false;
  std::vector<VkDescriptorSetLayout> setLayouts;
  std::uint32_t pushConstantSize = 0;  // bytes, visible to every stage of the pipeline (pushStages())
  std::string name;
};

/// Owns the pipeline and its layout. Viewport and scissor are dynamic state.
class Pipeline {
 public:
  Pipeline() = default;
  Pipeline(const Context& ctx, const GraphicsPipelineDesc& desc);
  Pipeline(Pipeline&& other) noexcept;
  Pipeline& operator=(Pipeline&& other) noexcept;

  VkPipeline handle() const { return pipeline_.get(); }
  VkPipelineLayout layout() const { return layout_.get(); }
  /// The stages the push-constant range is visible to (vkCmdPushConstants must name exactly these).
  VkShaderStageFlags pushStages() const { return pushStages_; }

 private:
  VkDevice device_ = VK_NULL_HANDLE;
  // Destroyed in reverse order: the pipeline, then its layout.
  UniquePipelineLayout layout_;
  UniquePipeline pipeline_;
  VkShaderStageFlags pushStages_ = 0;
};

}  // namespace wrinkle
