#include "gpu/texture.h"

#include <algorithm>
#include <bit>
#include <utility>

#include "core/clock.h"
#include "gpu/buffer.h"
#include "gpu/context.h"
#include "gpu/device_handle.h"
#include "gpu/huge_page_memory.h"
#include "gpu/texture_format.h"
#include "gpu/vk_check.h"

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
                         .tiling = desc.hostWritten ? VK_IMAGE_TILING_LINEAR : VK_IMAGE_TILING_OPTIMAL,
                         .usage = desc.usage,
                         .sharingMode = VK_SHARING_MODE_EXCLUSIVE,
                         .initialLayout = desc.hostWritten ? VK_IMAGE_LAYOUT_PREINITIALIZED : VK_IMAGE_LAYOUT_UNDEFINED};
  VK_CHECK(vkCreateImage(device_, &info, nullptr, image_.receive(device_)));
  ctx.setName(image_.get(), VK_OBJECT_TYPE_IMAGE, desc.name);
  VkMemoryRequirements req;
  vkGetImageMemoryRequirements(device_, image_.get(), &req);
  // lavapipe's device memory is fresh host memory: on huge pages, the first copy into a 2048^2
  // texture's 21 MB, or the first draw into a 1024^2 attachment, takes a fault per 2 MiB instead
  // of one per 4 KiB (gpu/huge_page_memory.h). A GPU's device-local memory is allocated as asked.
  const std::uint32_t type =
      desc.hostWritten ? ctx.findMemoryType(req.memoryTypeBits,
                                            VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT,
                                            VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT)
                       : ctx.findMemoryType(req.memoryTypeBits, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
  const VkDeviceSize offset = allocateOnHugePages(ctx, req, type, memory_);
  VK_CHECK(vkBindImageMemory(device_, image_.get(), memory_.get(), offset));
  if (desc.hostWritten) {
    void* p = nullptr;
    VK_CHECK(vkMapMemory(device_, memory_.get(), offset, req.size, 0, &p));
    mapped_ = static_cast<std::byte*>(p);
    mappedSize_ = req.size;
  }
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
    mapped_ = std::exchange(other.mapped_, nullptr);
    mappedSize_ = std::exchange(other.mappedSize_, 0);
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

void barrierToHost(VkCommandBuffer cmd, VkPipelineStageFlags2 srcStage, VkAccessFlags2 srcAccess) {
  VkMemoryBarrier2 toHost{.sType = VK_STRUCTURE_TYPE_MEMORY_BARRIER_2,
                          .srcStageMask = srcStage,
                          .srcAccessMask = srcAccess,
                          .dstStageMask = VK_PIPELINE_STAGE_2_HOST_BIT,
                          .dstAccessMask = VK_ACCESS_2_HOST_READ_BIT};
  VkDependencyInfo dep{.sType = VK_STRUCTURE_TYPE_DEPENDENCY_INFO,
                       .memoryBarrierCount = 1,
                       .pMemoryBarriers = &toHost};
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

namespace {

// Sampled, and a copy source (tests read each level back); staged textures are copied into.
constexpr VkImageUsageFlags kTextureUsage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;

// Whether a `width` x `height` texture of `format` with `mips` levels can be a host-written
// LINEAR image here: a CPU device (Capabilities::hostWrittenTextures) whose linear tiling of the
// format is sampled, filtered and copied from, at that size and mip count. lavapipe allows 15
// levels; the specification guarantees only one (a GPU driver may well stop there).
bool writableInPlace(const Context& ctx, VkFormat format, std::uint32_t width, std::uint32_t height,
                     std::uint32_t mips) {
  if (!ctx.capabilities().hostWrittenTextures) return false;
  VkFormatProperties props;
  vkGetPhysicalDeviceFormatProperties(ctx.physicalDevice(), format, &props);
  constexpr VkFormatFeatureFlags kNeeded = VK_FORMAT_FEATURE_SAMPLED_IMAGE_BIT |
                                           VK_FORMAT_FEATURE_SAMPLED_IMAGE_FILTER_LINEAR_BIT |
                                           VK_FORMAT_FEATURE_TRANSFER_SRC_BIT;
  if ((props.linearTilingFeatures & kNeeded) != kNeeded) return false;
  VkImageFormatProperties limits;
  if (vkGetPhysicalDeviceImageFormatProperties(ctx.physicalDevice(), format, VK_IMAGE_TYPE_2D,
                                               VK_IMAGE_TILING_LINEAR, kTextureUsage, 0, &limits) != VK_SUCCESS)
    return false;
  return limits.maxMipLevels >= mips && limits.maxExtent.width >= width && limits.maxExtent.height >= height;
}

// Where the driver keeps each level of a host-written image: offsets and row pitches from
// vkGetImageSubresourceLayout, no tight packing assumed. `size` ends at the last byte written
// (the last row's texels): lavapipe gives each level's `size` as the whole image's.
MipChainLayout linearLayout(const Context& ctx, const Image& image, const FormatInfo& fi) {
  MipChainLayout layout;
  std::uint32_t width = image.width(), height = image.height();
  for (std::uint32_t m = 0; m < image.mipLevels(); ++m) {
    const VkImageSubresource sub{VK_IMAGE_ASPECT_COLOR_BIT, m, 0};
    VkSubresourceLayout placed;
    vkGetImageSubresourceLayout(ctx.device(), image.handle(), &sub, &placed);
    layout.regions.push_back({placed.offset, m, width, height});
    layout.rowPitches.push_back(placed.rowPitch);
    const VkDeviceSize rowBytes = VkDeviceSize(width) * VkDeviceSize(fi.bytesPerTexel);
    layout.size = std::max(layout.size, placed.offset + placed.rowPitch * (height - 1) + rowBytes);
    width = std::max(1u, width / 2);
    height = std::max(1u, height / 2);
  }
  return layout;
}

}  // namespace

void Texture::writeTexels(UploadBatch& batch, const Context& ctx, const ImageData& pixels, const TextureDesc& desc,
                          std::uint32_t mips) {
  const auto width = static_cast<std::uint32_t>(pixels.width);
  const auto height = static_cast<std::uint32_t>(pixels.height);
  const bool inPlace = writableInPlace(ctx, desc.format, width, height, mips);
  image_ = Image(ctx, {.width = width,
                       .height = height,
                       .format = desc.format,
                       .usage = kTextureUsage | (inPlace ? 0 : VK_IMAGE_USAGE_TRANSFER_DST_BIT),
                       .mipLevels = mips,
                       .name = desc.name,
                       .hostWritten = inPlace});
  MipChainLayout layout;
  std::span<std::byte> out;
  if (inPlace) {  // no staging memory and no copy: the texels go where the sampler reads them
    FormatInfo fi{};
    formatInfo(desc.format, fi);
    layout = linearLayout(ctx, image_, fi);
    if (layout.size > image_.mappedSize())
      throw VulkanError(VK_ERROR_UNKNOWN, desc.name + ": the image's levels lie beyond its memory");
    out = {image_.mapped(), std::size_t(layout.size)};
    batch.hostWrittenImage(image_.handle(), mips);
  } else {  // written straight into the staging memory: no copy of the texels on the way
    layout = mipChainLayout(width, height, desc.format, desc.mipmaps);
    out = batch.image(image_.handle(), mips, layout.size, layout.regions, desc.name);
  }
  if (!pixels.encoded) {
    writeMipChain(pixels, desc, layout, out);
    return;
  }
  // Decoded when the batch is submitted, all the batch's images at once. In place (a CPU device's
  // host memory) straight into level 0 and the levels below made from it: each byte of the
  // texture touched once (the decoded RGB, 12 MB of fresh memory for a 2048^2 map, and the
  // widening copy are not made). Staging memory is only written, never read back (on a discrete
  // GPU it is write-combined, slow to read): decoded apart first.
  batch.fill([image = pixels, desc, layout, out, inPlace](UploadBatch::FillTimes& t) -> Status {
    const auto t0 = Clock::now();
    const double cpu0 = threadCpuMs();
    const bool fromLevel0 = inPlace && mipLevelsFromWidenedLevel0(desc, layout);
    Status decoded;
    Result<ImageData> rgb = Error{};
    if (fromLevel0) {
      decoded = decodeInto(image, out.data() + layout.regions[0].offset,
                           std::size_t(layout.rowPitches[0]));
    } else if (rgb = decodeImage(image); !rgb) {  // rows the mip chain cannot read where they lie
      decoded = rgb.error();
    }
    t.decodeMs = msSince(t0);
    t.decodeCpuMs = threadCpuMs() - cpu0;
    if (!decoded) return Error{decoded.error().message, true};
    if (fromLevel0)
      writeMipLevelsFromWidenedLevel0(desc, layout, out);
    else
      writeMipChain(*rgb, desc, layout, out);
    return {};
  });
}

Result<Texture> Texture::create(Context& ctx, const ImageData& pixels, const TextureDesc& desc) {
  UploadBatch batch(ctx);
  auto tex = create(batch, ctx, pixels, desc);
  if (!tex) return tex;
  if (Status s = batch.submit(); !s) return Error{desc.name + ": upload: " + s.error().message, s.error().badInput};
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
  if (!pixels.encoded && pixels.pixels.size() < pixels.byteSize())
    return Error{desc.name + ": pixel data is truncated"};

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
  tex.writeTexels(batch, ctx, pixels, desc, mips);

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
