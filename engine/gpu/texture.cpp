#include "gpu/texture.h"

#include <algorithm>
#include <bit>
#include <utility>

#include "gpu/buffer.h"
#include "gpu/context.h"
#include "gpu/huge_page_memory.h"
#include "gpu/device_handle.h"
#include "gpu/vk_check.h"
#include "gpu/texture_format.h"

namespace wrinkle {
VkImageAspectFlags Image::aspect() const {
  switch (format_) {
    case VK_FORMAT_D16_UNORM:
    case VK_FORMAT_D32_SFLOAT: return VK_IMAGE_ASPECT_DEPTH_BIT;
    case VK_FORMAT_D24_UNORM_S8_UINT:
    case VK_FORMAT_D32_SFLOAT_S8_UINT: return VK_IMAGE_ASPECT_DEPTH_BIT | VK_IMAGE_ASPECT_STENCIL_BIT;
    default: return VK_IMAGE_ASPECT_COLOR_BIT;
  }
}

Image::Image(const Context& ctx, const ImageDesc& desc)
    : device_(ctx.device()), format_(desc.format), width_(desc.width), height_(desc.height),
      mipLevels_(desc.mipLevels) {
  VkImageCreateInfo info{.sType = VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO,
                         .imageType = VK_IMAGE_TYPE_2D,
                         .format = desc.format,
                         .extent = {desc.width, desc.height, 1},
                         .mipLevels = desc.mipLevels,
                         .arrayLayers = 1,
                         .samples = VK_SAMPLE_COUNT_1_BIT,
                         .tiling = VK_IMAGE_TILING_OPTIMAL,
                         .usage = desc.usage,
                         .sharingMode = VK_SHARING_MODE_EXCLUSIVE,
                         .initialLayout = VK_IMAGE_LAYOUT_UNDEFINED};
  VK_CHECK(vkCreateImage(device_, &info, nullptr, image_.receive(device_)));
  ctx.setName(image_.get(), VK_OBJECT_TYPE_IMAGE, desc.name);
  VkMemoryRequirements req;
  vkGetImageMemoryRequirements(device_, image_.get(), &req);
  // lavapipe's device memory is fresh host memory: on huge pages, the first copy into a 2048^2
  // texture's 21 MB, or the first draw into a 1024^2 attachment, takes a fault per 2 MiB instead
  // of one per 4 KiB (gpu/huge_page_memory.h). A GPU's device-local memory is allocated as asked.
  const std::uint32_t type = ctx.findMemoryType(req.memoryTypeBits, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
  const VkDeviceSize offset = allocateOnHugePages(ctx, req, type, memory_);
  VK_CHECK(vkBindImageMemory(device_, image_.get(), memory_.get(), offset));
  VkImageViewCreateInfo viewInfo{.sType = VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO,
                                 .image = image_.get(),
                                 .viewType = VK_IMAGE_VIEW_TYPE_2D,
                                 .format = desc.format,
                                 .subresourceRange = {aspect(), 0, desc.mipLevels, 0, 1}};
  VK_CHECK(vkCreateImageView(device_, &viewInfo, nullptr, view_.receive(device_)));
  ctx.setName(view_.get(), VK_OBJECT_TYPE_IMAGE_VIEW, desc.name + ".view");
}

Image::Image(Image&& other) noexcept { *this = std::move(other); }
Image& Image::operator=(Image&& other) noexcept {
  if (this != &other) {
    view_ = std::move(other.view_);  // the view goes first, the memory last
    image_ = std::move(other.image_);
    memory_ = std::move(other.memory_);
    device_ = std::exchange(other.device_, VK_NULL_HANDLE);
    format_ = other.format_;
    width_ = other.width_;
    height_ = other.height_;
    mipLevels_ = other.mipLevels_;
  }
  return *this;
}

void transitionImage(VkCommandBuffer cmd, VkImage image, VkImageAspectFlags aspect,
                     VkImageLayout from, VkImageLayout to, VkPipelineStageFlags2 srcStage,
                     VkAccessFlags2 srcAccess, VkPipelineStageFlags2 dstStage,
                     VkAccessFlags2 dstAccess, std::uint32_t baseMip, std::uint32_t mipCount) {
  VkImageMemoryBarrier2 barrier{.sType = VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER_2,
                                .srcStageMask = srcStage,
                                .srcAccessMask = srcAccess,
                                .dstStageMask = dstStage,
                                .dstAccessMask = dstAccess,
                                .oldLayout = from,
                                .newLayout = to,
                                .srcQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED,
                                .dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED,
                                .image = image,
                                .subresourceRange = {aspect, baseMip, mipCount, 0, 1}};
  VkDependencyInfo dep{.sType = VK_STRUCTURE_TYPE_DEPENDENCY_INFO,
                       .imageMemoryBarrierCount = 1,
                       .pImageMemoryBarriers = &barrier};
  vkCmdPipelineBarrier2(cmd, &dep);
}

bool textureFormatSupported(VkFormat format) {
  FormatInfo fi;
  return formatInfo(format, fi);
}

Texture::Texture(Texture&& other) noexcept { *this = std::move(other); }
Texture& Texture::operator=(Texture&& other) noexcept {
  if (this != &other) {
    destroySampler();
    image_ = std::move(other.image_);
    device_ = std::exchange(other.device_, VK_NULL_HANDLE);
    sampler_ = std::exchange(other.sampler_, VK_NULL_HANDLE);
  }
  return *this;
}
void Texture::destroySampler() {
  if (sampler_) {
    vkDestroySampler(device_, sampler_, nullptr);
    countVulkanObject(VK_OBJECT_TYPE_SAMPLER, -1);
  }
}
Texture::~Texture() { destroySampler(); }

Result<Texture> Texture::create(Context& ctx, const ImageData& pixels, const TextureDesc& desc) {
  UploadBatch batch(ctx);
  auto tex = create(batch, ctx, pixels, desc);
  if (!tex) return tex;
  if (Status s = batch.submit(); !s) return Error{desc.name + ": upload: " + s.error().message};
  return tex;
}

Result<Texture> Texture::create(UploadBatch& batch, const Context& ctx, const ImageData& pixels,
                                const TextureDesc& desc) {
  FormatInfo fi;
  if (!formatInfo(desc.format, fi))
    return Error{desc.name + ": texture format " + std::to_string(desc.format) + " is not supported"};
  if (pixels.type != fi.type || pixels.channels > fi.channels ||
      (pixels.channels != fi.channels && !(pixels.channels == 3 && fi.channels == 4)))
    return Error{desc.name + ": " + std::to_string(pixels.channels) + "-channel " +
                 pixelTypeName(pixels.type) + " pixels do not fit the texture format " +
                 std::to_string(desc.format)};
  if (pixels.width <= 0 || pixels.height <= 0) return Error{desc.name + ": empty image"};
  if (pixels.pixels.size() < pixels.byteSize()) return Error{desc.name + ": pixel data is truncated"};

  const auto width = static_cast<std::uint32_t>(pixels.width);
  const auto height = static_cast<std::uint32_t>(pixels.height);
  // The device's limit, before anything is allocated for it (vkCreateImage would fail, or worse).
  if (const std::uint32_t maxSide = ctx.properties().limits.maxImageDimension2D; width > maxSide || height > maxSide)
    return Error{desc.name + ": " + std::to_string(width) + "x" + std::to_string(height) + " is more than the " +
                 std::to_string(maxSide) + " pixels per side of a texture on " + ctx.deviceSummary().name +
                 " (maxImageDimension2D)"};
  const std::uint32_t mips = desc.mipmaps ? std::bit_width(std::max(width, height)) : 1;

  Texture tex;
  tex.device_ = ctx.device();
  tex.image_ = Image(ctx, {.width = width,
                           .height = height,
                           .format = desc.format,
                           .usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT,
                           .mipLevels = mips,
                           .name = desc.name});
  // Written straight into the staging memory: no copy of the texels on the way.
  const MipChainLayout layout = mipChainLayout(width, height, desc.format, desc.mipmaps);
  const std::span<std::byte> staging = batch.image(tex.image_.handle(), mips, layout.size, layout.regions, desc.name);
  writeMipChain(pixels, desc, layout, staging);

  const SamplerDesc& sd = desc.sampler;
  VkSamplerCreateInfo info{.sType = VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO,
                           .magFilter = sd.magFilter,
                           .minFilter = sd.minFilter,
                           .mipmapMode = sd.mipmapMode,
                           .addressModeU = sd.addressU,
                           .addressModeV = sd.addressV,
                           .addressModeW = VK_SAMPLER_ADDRESS_MODE_REPEAT,
                           .anisotropyEnable = sd.maxAnisotropy > 1.0f ? VK_TRUE : VK_FALSE,
                           .maxAnisotropy = sd.maxAnisotropy,
                           .minLod = 0.0f,
                           .maxLod = static_cast<float>(mips)};
  VK_CHECK(vkCreateSampler(ctx.device(), &info, nullptr, &tex.sampler_));
  countVulkanObject(VK_OBJECT_TYPE_SAMPLER, +1);
  ctx.setName(tex.sampler_, VK_OBJECT_TYPE_SAMPLER, desc.name + ".sampler");
  return tex;
}

}  // namespace wrinkle
