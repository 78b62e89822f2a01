#include "gpu/pipeline.h"

#include <cassert>
#include <utility>

#include "gpu/context.h"
#include "gpu/device_handle.h"
#include "gpu/vk_check.h"

namespace wrinkle {
namespace {

UniqueShaderModule createModule(VkDevice device, const std::vector<std::uint32_t>& spirv) {
  VkShaderModuleCreateInfo info{.sType = VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO,
                                .codeSize = spirv.size() * sizeof(std::uint32_t),
                                .pCode = spirv.data()};
  UniqueShaderModule module;
  VK_CHECK(vkCreateShaderModule(device, &info, nullptr, module.receive(device)));
  return module;
}

// The pipeline's stages, with the shader modules they need while the pipeline is created.
struct ShaderStages {
  std::vector<UniqueShaderModule> modules;
  std::vector<VkPipelineShaderStageCreateInfo> stages;
};

ShaderStages shaderStagesFor(VkDevice device, const GraphicsPipelineDesc& desc, bool tessellated) {
  std::vector<std::pair<VkShaderStageFlagBits, const std::vector<std::uint32_t>*>> code = {
      {VK_SHADER_STAGE_VERTEX_BIT, desc.vertexSpirv}};
  if (tessellated) {
    code.push_back({VK_SHADER_STAGE_TESSELLATION_CONTROL_BIT, desc.tessControlSpirv});
    code.push_back({VK_SHADER_STAGE_TESSELLATION_EVALUATION_BIT, desc.tessEvaluationSpirv});
  }
  code.push_back({VK_SHADER_STAGE_FRAGMENT_BIT, desc.fragmentSpirv});
  ShaderStages out;
  for (const auto& [stage, spirv] : code) {
    out.modules.push_back(createModule(device, *spirv));
    out.stages.push_back({.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO,
                          .stage = stage,
                          .module = out.modules.back().get(),
                          .pName = "main"});
  }
  return out;
}

// One binding per vertex stream (separate buffers, tightly packed), one attribute each.
struct VertexInput {
  std::vector<VkVertexInputBindingDescription> bindings;
  std::vector<VkVertexInputAttributeDescription> attributes;
  VkPipelineVertexInputStateCreateInfo info() const {
    return {.sType = VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO,
            .vertexBindingDescriptionCount = static_cast<std::uint32_t>(bindings.size()),
            .pVertexBindingDescriptions = bindings.data(),
            .vertexAttributeDescriptionCount = static_cast<std::uint32_t>(attributes.size()),
            .pVertexAttributeDescriptions = attributes.data()};
  }
};

VertexInput vertexInputFor(const GraphicsPipelineDesc& desc) {
  VertexInput out;
  for (std::uint32_t i = 0; i < desc.vertexStreams.size(); ++i) {
    const VertexStream& s = desc.vertexStreams[i];
    out.bindings.push_back({.binding = i, .stride = s.stride, .inputRate = VK_VERTEX_INPUT_RATE_VERTEX});
    out.attributes.push_back({.location = s.location, .binding = i, .format = s.format, .offset = 0});
  }
  return out;
}

}  // namespace

Pipeline::Pipeline(const Context& ctx, const GraphicsPipelineDesc& desc) : device_(ctx.device()) {
  const bool tessellated = desc.tessControlSpirv && desc.tessEvaluationSpirv;
  assert(tessellated || (!desc.tessControlSpirv && !desc.tessEvaluationSpirv));  // both or neither
  pushStages_ = VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT;
  if (tessellated)
    pushStages_ |= VK_SHADER_STAGE_TESSELLATION_CONTROL_BIT | VK_SHADER_STAGE_TESSELLATION_EVALUATION_BIT;
  VkPushConstantRange push{.stageFlags = pushStages_,
                           .offset = 0,
                           .size = desc.pushConstantSize};
  VkPipelineLayoutCreateInfo layoutInfo{
      .sType = VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO,
      .setLayoutCount = static_cast<std::uint32_t>(desc.setLayouts.size()),
      .pSetLayouts = desc.setLayouts.data(),
      .pushConstantRangeCount = desc.pushConstantSize ? 1u : 0u,
      .pPushConstantRanges = &push};
  VK_CHECK(vkCreatePipelineLayout(device_, &layoutInfo, nullptr, layout_.receive(device_)));
  ctx.setName(layout_.get(), VK_OBJECT_TYPE_PIPELINE_LAYOUT, desc.name + ".layout");

  // Modules are only needed while the pipeline is created: they go when this function returns or
  // throws.
  const ShaderStages stages = shaderStagesFor(device_, desc, tessellated);
  VkPipelineTessellationStateCreateInfo tessellation{
      .sType = VK_STRUCTURE_TYPE_PIPELINE_TESSELLATION_STATE_CREATE_INFO,
      .patchControlPoints = desc.patchControlPoints};

  const VertexInput vertex = vertexInputFor(desc);
  const VkPipelineVertexInputStateCreateInfo vertexInput = vertex.info();
  VkPipelineInputAssemblyStateCreateInfo inputAssembly{
      .sType = VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO, .topology = desc.topology};
  VkPipelineViewportStateCreateInfo viewport{.sType = VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO,
                                             .viewportCount = 1,
                                             .scissorCount = 1};
  VkPipelineRasterizationStateCreateInfo raster{
      .sType = VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO,
      .polygonMode = desc.polygonMode,
      .cullMode = desc.cullMode,
      .frontFace = desc.frontFace,
      .lineWidth = 1.0f};
  VkPipelineMultisampleStateCreateInfo multisample{
      .sType = VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO,
      .rasterizationSamples = VK_SAMPLE_COUNT_1_BIT};
  VkPipelineDepthStencilStateCreateInfo depth{
      .sType = VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO,
      .depthTestEnable = desc.depthTest ? VK_TRUE : VK_FALSE,
      .depthWriteEnable = desc.depthWrite ? VK_TRUE : VK_FALSE,
      .depthCompareOp = VK_COMPARE_OP_LESS};
  const VkBlendFactor over = VK_BLEND_FACTOR_ONE_MINUS_SRC_ALPHA;
  std::vector<VkPipelineColorBlendAttachmentState> blend(
      desc.colorFormats.size(),
      {.blendEnable = desc.premultipliedOver ? VK_TRUE : VK_FALSE,
       .srcColorBlendFactor = VK_BLEND_FACTOR_ONE,
       .dstColorBlendFactor = over,
       .colorBlendOp = VK_BLEND_OP_ADD,
       .srcAlphaBlendFactor = VK_BLEND_FACTOR_ONE,
       .dstAlphaBlendFactor = over,
       .alphaBlendOp = VK_BLEND_OP_ADD,
       .colorWriteMask = VK_COLOR_COMPONENT_R_BIT | VK_COLOR_COMPONENT_G_BIT |
                         VK_COLOR_COMPONENT_B_BIT | VK_COLOR_COMPONENT_A_BIT});
  VkPipelineColorBlendStateCreateInfo colorBlend{
      .sType = VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO,
      .attachmentCount = static_cast<std::uint32_t>(blend.size()),
      .pAttachments = blend.data()};
  VkDynamicState dynamicStates[] = {VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR,
                                    VK_DYNAMIC_STATE_FRONT_FACE};
  VkPipelineDynamicStateCreateInfo dynamic{.sType = VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO,
                                           .dynamicStateCount = desc.dynamicFrontFace ? 3u : 2u,
                                           .pDynamicStates = dynamicStates};
  VkPipelineRenderingCreateInfo rendering{
      .sType = VK_STRUCTURE_TYPE_PIPELINE_RENDERING_CREATE_INFO,
      .colorAttachmentCount = static_cast<std::uint32_t>(desc.colorFormats.size()),
      .pColorAttachmentFormats = desc.colorFormats.data(),
      .depthAttachmentFormat = desc.depthFormat};
  VkGraphicsPipelineCreateInfo info{.sType = VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO,
                                    .pNext = &rendering,
                                    .stageCount = static_cast<std::uint32_t>(stages.stages.size()),
                                    .pStages = stages.stages.data(),
                                    .pVertexInputState = &vertexInput,
                                    .pInputAssemblyState = &inputAssembly,
                                    .pTessellationState = tessellated ? &tessellation : nullptr,
                                    .pViewportState = &viewport,
                                    .pRasterizationState = &raster,
                                    .pMultisampleState = &multisample,
                                    .pDepthStencilState = &depth,
                                    .pColorBlendState = &colorBlend,
                                    .pDynamicState = &dynamic,
                                    .layout = layout_.get()};
  VK_CHECK(vkCreateGraphicsPipelines(device_, VK_NULL_HANDLE, 1, &info, nullptr,
                                     pipeline_.receive(device_)));
  ctx.setName(pipeline_.get(), VK_OBJECT_TYPE_PIPELINE, desc.name);
}

Pipeline::Pipeline(Pipeline&& other) noexcept { *this = std::move(other); }
Pipeline& Pipeline::operator=(Pipeline&& other) noexcept {
  if (this != &other) {
    pipeline_ = std::move(other.pipeline_);  // the pipeline goes before its layout
    layout_ = std::move(other.layout_);
    device_ = std::exchange(other.device_, VK_NULL_HANDLE);
    pushStages_ = std::exchange(other.pushStages_, 0);
  }
  return *this;
}

}  // namespace wrinkle
