#include "texture.h"

#include <algorithm>
#include <bit>
#include <cstring>
#include <utility>

#include <glm/gtc/packing.hpp>

#include "buffer.h"
#include "context.h"
#include "vk_check.h"

namespace wrinkle {
namespace {

struct FormatInfo {
  int channels;
  PixelType type;     // what the ImageData must hold
  int bytesPerTexel;
};

bool formatInfo(VkFormat format, FormatInfo& out) {
  switch (format) {
    case VK_FORMAT_R8_UNORM: out = {1, PixelType::U8, 1}; return true;
    case VK_FORMAT_R8G8_UNORM: out = {2, PixelType::U8, 2}; return true;
    case VK_FORMAT_R8G8B8A8_UNORM:
    case VK_FORMAT_R8G8B8A8_SRGB: out = {4, PixelType::U8, 4}; return true;
    case VK_FORMAT_R16_UNORM: out = {1, PixelType::U16, 2}; return true;
    case VK_FORMAT_R16G16B16A16_UNORM: out = {4, PixelType::U16, 8}; return true;
    case VK_FORMAT_R16G16B16A16_SFLOAT: out = {4, PixelType::F32, 8}; return true;
    default: return false;
  }
}

const char* pixelTypeName(PixelType t) {
  switch (t) {
    case PixelType::U8: return "8-bit";
    case PixelType::U16: return "16-bit";
    case PixelType::F32: return "float";
  }
  return "?";
}

// Texel bytes for `format` from `src`: widens RGB to RGBA (alpha = 1), converts float to half.
std::vector<std::byte> texelBytes(const ImageData& src, const FormatInfo& fi) {
  const std::size_t count = std::size_t(src.width) * src.height;
  std::vector<std::byte> out(count * fi.bytesPerTexel);
  const std::size_t size = pixelTypeSize(src.type);
  for (std::size_t i = 0; i < count; ++i) {
    for (int c = 0; c < fi.channels; ++c) {
      std::byte* dst = out.data() + (i * fi.channels + c) * (fi.bytesPerTexel / fi.channels);
      if (c < src.channels) {
        const std::byte* s = src.pixels.data() + (i * src.channels + c) * size;
        if (fi.type == PixelType::F32) {
          float f;
          std::memcpy(&f, s, 4);
          std::uint16_t h = glm::packHalf1x16(f);
          std::memcpy(dst, &h, 2);
        } else {
          std::memcpy(dst, s, size);
        }
      } else {  // missing alpha
        if (fi.type == PixelType::U8) *dst = std::byte{0xff};
        if (fi.type == PixelType::U16) std::memset(dst, 0xff, 2);
        if (fi.type == PixelType::F32) {
          std::uint16_t h = glm::packHalf1x16(1.0f);
          std::memcpy(dst, &h, 2);
        }
      }
    }
  }
  return out;
}

}  // namespace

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
  VK_CHECK(vkCreateImage(device_, &info, nullptr, &image_));
  ctx.setName(image_, VK_OBJECT_TYPE_IMAGE, desc.name);
  VkMemoryRequirements req;
  vkGetImageMemoryRequirements(device_, image_, &req);
  VkMemoryAllocateInfo alloc{
      .sType = VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO,
      .allocationSize = req.size,
      .memoryTypeIndex = ctx.findMemoryType(req.memoryTypeBits, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT)};
  VK_CHECK(vkAllocateMemory(device_, &alloc, nullptr, &memory_));
  VK_CHECK(vkBindImageMemory(device_, image_, memory_, 0));
  VkImageViewCreateInfo viewInfo{.sType = VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO,
                                 .image = image_,
                                 .viewType = VK_IMAGE_VIEW_TYPE_2D,
                                 .format = desc.format,
                                 .subresourceRange = {aspect(), 0, desc.mipLevels, 0, 1}};
  VK_CHECK(vkCreateImageView(device_, &viewInfo, nullptr, &view_));
  ctx.setName(view_, VK_OBJECT_TYPE_IMAGE_VIEW, desc.name + ".view");
}

Image::~Image() { release(); }
Image::Image(Image&& other) noexcept { *this = std::move(other); }
Image& Image::operator=(Image&& other) noexcept {
  if (this != &other) {
    release();
    device_ = std::exchange(other.device_, VK_NULL_HANDLE);
    image_ = std::exchange(other.image_, VK_NULL_HANDLE);
    memory_ = std::exchange(other.memory_, VK_NULL_HANDLE);
    view_ = std::exchange(other.view_, VK_NULL_HANDLE);
    format_ = other.format_;
    width_ = other.width_;
    height_ = other.height_;
    mipLevels_ = other.mipLevels_;
  }
  return *this;
}

void Image::release() {
  if (!device_) return;
  vkDestroyImageView(device_, view_, nullptr);
  vkDestroyImage(device_, image_, nullptr);
  vkFreeMemory(device_, memory_, nullptr);
  device_ = VK_NULL_HANDLE;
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
    if (device_) vkDestroySampler(device_, sampler_, nullptr);
    image_ = std::move(other.image_);
    device_ = std::exchange(other.device_, VK_NULL_HANDLE);
    sampler_ = std::exchange(other.sampler_, VK_NULL_HANDLE);
  }
  return *this;
}
Texture::~Texture() {
  if (device_) vkDestroySampler(device_, sampler_, nullptr);
}

Result<Texture> Texture::create(Context& ctx, const ImageData& pixels, const TextureDesc& desc) {
  FormatInfo fi;
  if (!formatInfo(desc.format, fi))
    return Error{desc.name + ": texture format " + std::to_string(desc.format) + " is not supported"};
  if (pixels.type != fi.type || pixels.channels > fi.channels ||
      (pixels.channels != fi.channels && !(pixels.channels == 3 && fi.channels == 4)))
    return Error{desc.name + ": " + std::to_string(pixels.channels) + "-channel " +
                 pixelTypeName(pixels.type) + " pixels do not fit the texture format " +
                 std::to_string(desc.format)};
  if (pixels.width <= 0 || pixels.height <= 0) return Error{desc.name + ": empty image"};

  const auto width = static_cast<std::uint32_t>(pixels.width);
  const auto height = static_cast<std::uint32_t>(pixels.height);
  std::uint32_t mips = desc.mipmaps ? std::bit_width(std::max(width, height)) : 1;
  if (mips > 1) {
    VkFormatProperties props;
    vkGetPhysicalDeviceFormatProperties(ctx.physicalDevice(), desc.format, &props);
    const VkFormatFeatureFlags need = VK_FORMAT_FEATURE_BLIT_SRC_BIT | VK_FORMAT_FEATURE_BLIT_DST_BIT |
                                      VK_FORMAT_FEATURE_SAMPLED_IMAGE_FILTER_LINEAR_BIT;
    if ((props.optimalTilingFeatures & need) != need)
      return Error{desc.name + ": the device cannot blit format " + std::to_string(desc.format) +
                   " with linear filtering to build mip levels; use --no-mipmaps"};
  }

  Texture tex;
  tex.device_ = ctx.device();
  tex.image_ = Image(ctx, {.width = width,
                           .height = height,
                           .format = desc.format,
                           .usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT |
                                    VK_IMAGE_USAGE_TRANSFER_SRC_BIT,
                           .mipLevels = mips,
                           .name = desc.name});
  std::vector<std::byte> bytes = texelBytes(pixels, fi);
  Buffer staging(ctx, bytes.size(), VK_BUFFER_USAGE_TRANSFER_SRC_BIT, MemoryUsage::Upload,
                 desc.name + ".staging");
  std::memcpy(staging.mapped(), bytes.data(), bytes.size());

  VkImage img = tex.image_.handle();
  const auto color = VK_IMAGE_ASPECT_COLOR_BIT;
  Status s = ctx.submitAndWait([&](VkCommandBuffer cmd) {
    transitionImage(cmd, img, color, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                    VK_PIPELINE_STAGE_2_NONE, VK_ACCESS_2_NONE, VK_PIPELINE_STAGE_2_COPY_BIT,
                    VK_ACCESS_2_TRANSFER_WRITE_BIT);
    VkBufferImageCopy copy{.imageSubresource = {color, 0, 0, 1}, .imageExtent = {width, height, 1}};
    vkCmdCopyBufferToImage(cmd, staging.handle(), img, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &copy);
    // Each level is a linear-filtered 2x2 box of the one above. (Normal maps want renormalized
    // mips; that is the bake tool's job, which can upload its own levels.)
    std::int32_t w = static_cast<std::int32_t>(width), h = static_cast<std::int32_t>(height);
    for (std::uint32_t level = 1; level < mips; ++level) {
      transitionImage(cmd, img, color, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                      VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_PIPELINE_STAGE_2_TRANSFER_BIT,
                      VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_2_BLIT_BIT,
                      VK_ACCESS_2_TRANSFER_READ_BIT, level - 1, 1);
      std::int32_t nw = std::max(1, w / 2), nh = std::max(1, h / 2);
      VkImageBlit blit{.srcSubresource = {color, level - 1, 0, 1},
                       .srcOffsets = {{0, 0, 0}, {w, h, 1}},
                       .dstSubresource = {color, level, 0, 1},
                       .dstOffsets = {{0, 0, 0}, {nw, nh, 1}}};
      vkCmdBlitImage(cmd, img, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, img,
                     VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &blit, VK_FILTER_LINEAR);
      w = nw;
      h = nh;
    }
    // Levels 0..mips-2 are now TRANSFER_SRC, the last one TRANSFER_DST.
    if (mips > 1)
      transitionImage(cmd, img, color, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                      VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_PIPELINE_STAGE_2_BLIT_BIT,
                      VK_ACCESS_2_TRANSFER_READ_BIT, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
                      VK_ACCESS_2_SHADER_SAMPLED_READ_BIT, 0, mips - 1);
    transitionImage(cmd, img, color, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                    VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_PIPELINE_STAGE_2_TRANSFER_BIT,
                    VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
                    VK_ACCESS_2_SHADER_SAMPLED_READ_BIT, mips - 1, 1);
  });
  if (!s) return Error{desc.name + ": upload: " + s.error().message};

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
  ctx.setName(tex.sampler_, VK_OBJECT_TYPE_SAMPLER, desc.name + ".sampler");
  return tex;
}

}  // namespace wrinkle
