// Move-only owners of 2D images: attachments (colour, float normals, depth) and sampled textures
// with a full mip chain generated on the GPU.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <vulkan/vulkan.h>

#include "core/error.h"
#include "gpu/buffer.h"
#include "gpu/device_handle.h"
#include "image/image_data.h"

namespace wrinkle {

class Context;

struct ImageDesc {
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  VkFormat format = VK_FORMAT_R8G8B8A8_UNORM;
  VkImageUsageFlags usage = 0;
  std::uint32_t mipLevels = 1;
  std::string name;
  // LINEAR tiling in host-visible, coherent memory, mapped, PREINITIALIZED: the host writes its
  // texels (Image::mapped(), at vkGetImageSubresourceLayout's offsets and row pitches).
  bool hostWritten = false;
};

class Image {
 public:
  Image() = default;
  Image(const Context& ctx, const ImageDesc& desc);
  Image(Image&& other) noexcept;
  Image& operator=(Image&& other) noexcept;
  Image(const Image&) = delete;
  Image& operator=(const Image&) = delete;

  VkImage handle() const { return image_.get(); }
  VkImageView view() const { return view_.get(); }
  VkFormat format() const { return format_; }
  std::uint32_t width() const { return width_; }
  std::uint32_t height() const { return height_; }
  std::uint32_t mipLevels() const { return mipLevels_; }
  VkImageAspectFlags aspect() const;
  /// A hostWritten image's memory from the image's first byte (offset 0 of its subresource
  /// layouts), `mappedSize()` bytes; nullptr otherwise.
  std::byte* mapped() const { return mapped_; }
  VkDeviceSize mappedSize() const { return mappedSize_; }

 private:
  VkDevice device_ = VK_NULL_HANDLE;
  // Destroyed in reverse order: the view, the image, then its memory.
  UniqueMemory memory_;
  UniqueImage image_;
  UniqueImageView view_;
  VkFormat format_ = VK_FORMAT_UNDEFINED;
  std::uint32_t width_ = 0, height_ = 0, mipLevels_ = 1;
  std::byte* mapped_ = nullptr;  // unmapped when the memory is freed
  VkDeviceSize mappedSize_ = 0;
};

/// One image layout transition with synchronization2 (all mips and layers).
void transitionImage(VkCommandBuffer cmd, VkImage image, VkImageAspectFlags aspect,
                     VkImageLayout from, VkImageLayout to, VkPipelineStageFlags2 srcStage,
                     VkAccessFlags2 srcAccess, VkPipelineStageFlags2 dstStage,
                     VkAccessFlags2 dstAccess, std::uint32_t baseMip = 0,
                     std::uint32_t mipCount = VK_REMAINING_MIP_LEVELS);

/// One memory barrier making the writes of `srcStage`/`srcAccess` visible to the host's reads
/// once the submission's fence signals (a readback, a mapped image the host presents).
void barrierToHost(VkCommandBuffer cmd, VkPipelineStageFlags2 srcStage, VkAccessFlags2 srcAccess);

struct SamplerDesc {
  VkFilter magFilter = VK_FILTER_LINEAR;
  VkFilter minFilter = VK_FILTER_LINEAR;
  VkSamplerMipmapMode mipmapMode = VK_SAMPLER_MIPMAP_MODE_LINEAR;
  VkSamplerAddressMode addressU = VK_SAMPLER_ADDRESS_MODE_REPEAT;
  VkSamplerAddressMode addressV = VK_SAMPLER_ADDRESS_MODE_REPEAT;
  float maxAnisotropy = 1.0f;  // > 1 only where Capabilities::samplerAnisotropy
};

enum class MipFilter {
  Box,        // 2x2 average (in linear light for sRGB formats)
  NormalMap,  // decode 2 rgb - 1 (RG8: z rebuilt), downsampleNormals() (image/normal_map.h)
};

struct TextureDesc {
  VkFormat format = VK_FORMAT_R8G8B8A8_UNORM;  // see textureFormatSupported()
  bool mipmaps = true;
  MipFilter mipFilter = MipFilter::Box;
  SamplerDesc sampler;
  std::string name;
};

/// Whether `format` is one wrinkle can upload from ImageData: RGBA8 (UNORM or SRGB), R8, RG8,
/// R16, RGBA16 (UNORM) and RGBA16F.
bool textureFormatSupported(VkFormat format);

/// Where Texture::create puts each mip level in its staging memory, or in a linear image's own
/// (Texture::create): level m at regions[m].offset, rowPitches[m] bytes from one row to the next,
/// `size` in all. mipChainLayout()'s rows are tight and each level aligned to 8 bytes (Vulkan
/// wants a buffer offset that is a multiple of the texel size and of 4).
struct MipChainLayout {
  std::vector<UploadBatch::ImageRegion> regions;
  std::vector<VkDeviceSize> rowPitches;
  VkDeviceSize size = 0;
};

/// The layout of a `width` x `height` texture of `format` with a full chain, or level 0 alone.
/// The format must be textureFormatSupported().
MipChainLayout mipChainLayout(std::uint32_t width, std::uint32_t height, VkFormat format, bool mipmaps);

/// The texel bytes Texture::create uploads, written into `out` (layout.size bytes; each row once,
/// the bytes between rows are not touched): level 0 as
/// stored (bit-exact; 3 channels widened with alpha = 1, float as half), each level below the
/// 2 x 2 box mean of the one above in float (in linear light for sRGB; for MipFilter::NormalMap
/// the renormalized mean of the decoded vectors, downsampleNormals()), rounded once. `pixels` must
/// fit desc.format (Texture::create checks it).
void writeMipChain(const ImageData& pixels, const TextureDesc& desc, const MipChainLayout& layout,
                   std::span<std::byte> out);

/// For a texture whose level 0 was decoded into place (decodeInto: an RGB image widened to RGBA8,
/// alpha 255): the levels below 0 made from level 0 as it lies in `out`, the same bytes
/// writeMipChain writes from the RGB image. Only where mipLevelsFromWidenedLevel0() says (RGBA8
/// colour or UNORM normal maps, level 0's rows tight).
bool mipLevelsFromWidenedLevel0(const TextureDesc& desc, const MipChainLayout& layout);
void writeMipLevelsFromWidenedLevel0(const TextureDesc& desc, const MipChainLayout& layout,
                                     std::span<std::byte> out);

class Texture {
 public:
  Texture() = default;
  Texture(Texture&&) noexcept;
  Texture& operator=(Texture&&) noexcept;
  ~Texture();

  /// Uploads `pixels` (channels and type must fit the format: U8 for 8-bit formats, U16 for
  /// R16/RGBA16, F32 for RGBA16F; 3 channels are widened to 4 with alpha = 1) with its mip chain,
  /// built on the CPU (exact level 0, rounded box or renormalized levels below). An unsupported
  /// combination is an Error naming both. On a CPU device the chain is written straight into a
  /// mapped LINEAR image where the format allows (hostWritten()), else into staging memory whose
  /// copy is recorded into `batch`; either way the texture is ready once batch.submit() has
  /// returned (which moves a host-written image to SHADER_READ_ONLY_OPTIMAL). An image still
  /// encoded (ImageData::encoded: an 8-bit RGB JPEG, into RGBA8) is decoded by batch.submit(),
  /// straight into level 0 where the levels are written, and its levels made from there
  /// (UploadBatch::fill; the same texels as from the decoded image); a JPEG that does not decode
  /// fails that submit with an Error naming the image, marked Error::badInput. The Texture must
  /// then outlive that submit (its fill writes the Texture's memory or the batch's staging).
  static Result<Texture> create(UploadBatch& batch, const Context& ctx, const ImageData& pixels,
                                const TextureDesc& desc);
  /// The same, submitted and waited on at once.
  static Result<Texture> create(Context& ctx, const ImageData& pixels, const TextureDesc& desc);

  const Image& image() const { return image_; }
  VkSampler sampler() const { return sampler_; }
  /// Whether the texels were written in place into a LINEAR image (Capabilities::
  /// hostWrittenTextures and a format that allows it), not copied from a staging buffer.
  bool hostWritten() const { return image_.mapped() != nullptr; }

 private:
  // The image and its texels: in place where writable (hostWritten()), else through staging.
  void writeTexels(UploadBatch& batch, const Context& ctx, const ImageData& pixels, const TextureDesc& desc,
                   std::uint32_t mips);
  void destroySampler();
  Image image_;
  VkDevice device_ = VK_NULL_HANDLE;
  VkSampler sampler_ = VK_NULL_HANDLE;
};

}  // namespace wrinkle
