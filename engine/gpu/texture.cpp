#include "gpu/texture.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <thread>
#include <utility>
#include <vector>

#include <glm/gtc/packing.hpp>

#include "gpu/buffer.h"
#include "gpu/context.h"
#include "gpu/huge_page_memory.h"
#include "gpu/device_handle.h"
#include "gpu/vk_check.h"
#include "core/huge_pages.h"
#include "image/normal_map.h"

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
    case VK_FORMAT_R32_SFLOAT: out = {1, PixelType::F32, 4}; return true;
    default: return false;
  }
}

// Level 0's texel bytes for `format` from `src`, written to `out`: widens RGB to RGBA
// (alpha = 1), converts float to half where the format holds half floats. Same channel count and
// an integer type: one copy.
void writeLevel0(const ImageData& src, const FormatInfo& fi, std::byte* out) {
  const std::size_t count = std::size_t(src.width) * src.height;
  if (src.channels == fi.channels && fi.type != PixelType::F32) {
    std::memcpy(out, src.pixels.data(), count * fi.bytesPerTexel);
    return;
  }
  if (src.channels == 3 && fi.channels == 4 && fi.type == PixelType::U8) {  // most colour maps
    const std::uint8_t* from = src.data<std::uint8_t>();
    auto* to = reinterpret_cast<std::uint8_t*>(out);
    for (std::size_t i = 0; i < count; ++i, from += 3, to += 4) {
      to[0] = from[0], to[1] = from[1], to[2] = from[2], to[3] = 0xff;
    }
    return;
  }
  const std::size_t size = pixelTypeSize(src.type);
  for (std::size_t i = 0; i < count; ++i) {
    for (int c = 0; c < fi.channels; ++c) {
      std::byte* dst = out + (i * fi.channels + c) * (fi.bytesPerTexel / fi.channels);
      if (c < src.channels) {
        const std::byte* s = src.pixels.data() + (i * src.channels + c) * size;
        if (fi.type == PixelType::F32 && fi.bytesPerTexel / fi.channels == 2) {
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

namespace {

// Level `level` of the chain: halves each side (at least 1). Odd sides drop their last row or
// column into the clamped neighbour, which is what a 2x2 box does at the border.
struct Level {
  std::uint32_t width, height;
  // channels x width x height, linear values; on huge pages and not zero-filled first (every
  // value is written): fresh 4 KiB pages cost ~5 ms per MB here (core/huge_pages.h).
  HugeVector<float> texels;
};

float srgbToLinear(float s) { return s <= 0.04045f ? s / 12.92f : std::pow((s + 0.055f) / 1.055f, 2.4f); }

// 8-bit sRGB both ways without a pow per texel (2048^2 colour maps have 12M channels): the 256
// decoded values, and the linear values halfway between consecutive codes, so that encoding is
// round(255 * srgb(l)) found by binary search.
struct SrgbTables {
  float decode[256];
  float unorm[256];  // b / 255, the UNORM value, without a division per texel
  float threshold[255];
  SrgbTables() {
    for (int i = 0; i < 256; ++i) decode[i] = srgbToLinear(float(i) / 255.0f);
    for (int i = 0; i < 256; ++i) unorm[i] = float(i) / 255.0f;
    for (int i = 0; i < 255; ++i) threshold[i] = srgbToLinear((float(i) + 0.5f) / 255.0f);
  }
  std::uint8_t encode(float linear) const {
    return static_cast<std::uint8_t>(std::upper_bound(threshold, threshold + 255, linear) - threshold);
  }
};
const SrgbTables& srgbTables() {
  static const SrgbTables tables;
  return tables;
}

Level downsample(const Level& src, int channels) {
  Level dst{std::max(1u, src.width / 2), std::max(1u, src.height / 2), {}};
  dst.texels.resize(std::size_t(dst.width) * dst.height * channels);
  for (std::uint32_t y = 0; y < dst.height; ++y)
    for (std::uint32_t x = 0; x < dst.width; ++x) {
      const std::uint32_t xs[2] = {std::min(2 * x, src.width - 1), std::min(2 * x + 1, src.width - 1)};
      const std::uint32_t ys[2] = {std::min(2 * y, src.height - 1), std::min(2 * y + 1, src.height - 1)};
      float* out = &dst.texels[(std::size_t(y) * dst.width + x) * channels];
      for (int c = 0; c < channels; ++c) {
        float sum = 0;
        for (auto sy : ys)
          for (auto sx : xs) sum += src.texels[(std::size_t(sy) * src.width + sx) * channels + c];
        out[c] = sum * 0.25f;
      }
    }
  return dst;
}

// Channel c of source texel i as the float level 0 holds it: 8/16-bit normalized (8-bit sRGB
// colour decoded to linear), float as is, a missing alpha 1.
float sourceValue(const ImageData& src, std::size_t i, int c, bool srgb) {
  if (c >= src.channels) return 1.0f;
  const std::size_t k = i * std::size_t(src.channels) + std::size_t(c);
  if (src.type == PixelType::U8) {
    const std::uint8_t b = src.data<std::uint8_t>()[k];
    return srgb && c != 3 ? srgbTables().decode[b] : srgbTables().unorm[b];
  }
  if (src.type == PixelType::U16) return float(src.data<std::uint16_t>()[k]) / 65535.0f;
  return src.data<float>()[k];
}

// The 2 x 2 block of level 1's texel (x, y) in a w x h level 0: source texel indices in the
// order downsample() adds them (rows, then columns; clamped at an odd or single border).
std::array<std::size_t, 4> sourceBlock(std::uint32_t x, std::uint32_t y, std::uint32_t w, std::uint32_t h) {
  const std::size_t x0 = std::min(2 * x, w - 1), x1 = std::min(2 * x + 1, w - 1);
  const std::size_t y0 = std::min(2 * y, h - 1), y1 = std::min(2 * y + 1, h - 1);
  return {y0 * w + x0, y0 * w + x1, y1 * w + x0, y1 * w + x1};
}

// fn(y0, y1) over [0, rows) split into one band per core: the first mips of a 2048^2 map are
// ~10^7 independent texel reductions. Small levels stay on this thread.
template <class Fn>
void forRowBands(std::uint32_t rows, std::size_t texels, const Fn& fn) {
  const std::uint32_t cores = std::max(1u, std::thread::hardware_concurrency());
  const std::uint32_t bands = texels < (std::size_t(1) << 18) ? 1u : std::min(cores, rows);
  std::vector<std::thread> threads;
  for (std::uint32_t b = 1; b < bands; ++b)
    threads.emplace_back([&fn, rows, bands, b] { fn(rows * b / bands, rows * (b + 1) / bands); });
  fn(0, rows / bands);
  for (std::thread& t : threads) t.join();
}

// Level 1 straight from the source, decoding each texel once: the same values as downsample() of
// a float level 0, without that level (64 MB for a 2048^2 RGBA map).
Level firstMip(const ImageData& src, int channels, bool srgb) {
  const auto w = std::uint32_t(src.width), h = std::uint32_t(src.height);
  Level dst{std::max(1u, w / 2), std::max(1u, h / 2), {}};
  dst.texels.resize(std::size_t(dst.width) * dst.height * channels);
  forRowBands(dst.height, std::size_t(dst.width) * dst.height, [&](std::uint32_t y0, std::uint32_t y1) {
    for (std::uint32_t y = y0; y < y1; ++y)
      for (std::uint32_t x = 0; x < dst.width; ++x) {
        const std::array<std::size_t, 4> block = sourceBlock(x, y, w, h);
        float* out = &dst.texels[(std::size_t(y) * dst.width + x) * channels];
        for (int c = 0; c < channels; ++c) {
          float sum = 0;
          for (std::size_t i : block) sum += sourceValue(src, i, c, srgb);
          out[c] = sum * 0.25f;
        }
      }
  });
  return dst;
}

// A source texel as a vector: n = 2 rgb - 1 (two channels: x, y, and z >= 0 rebuilt, as the
// shader does), so that the mips come from the same reduction as the bake's (image/normal_map.h).
glm::vec3 sourceNormal(const ImageData& src, std::size_t i, int channels, bool srgb) {
  glm::vec3 n(2 * sourceValue(src, i, 0, srgb) - 1, 2 * sourceValue(src, i, 1, srgb) - 1, 0.0f);
  n.z = channels == 2 ? std::sqrt(std::max(0.0f, 1.0f - n.x * n.x - n.y * n.y))
                      : 2 * sourceValue(src, i, 2, srgb) - 1;
  return n;
}

// Level 1 of a normal map's vectors: downsampleNormals() of the decoded level 0, without it.
NormalField firstNormalMip(const ImageData& src, int channels, bool srgb) {
  const auto w = std::uint32_t(src.width), h = std::uint32_t(src.height);
  NormalField field{int(std::max(1u, w / 2)), int(std::max(1u, h / 2)), {}};
  reserveHuge(field.normals, std::size_t(field.width) * field.height);
  field.normals.resize(std::size_t(field.width) * field.height);
  forRowBands(std::uint32_t(field.height), field.normals.size(), [&](std::uint32_t y0, std::uint32_t y1) {
    for (std::uint32_t y = y0; y < y1; ++y)
      for (std::uint32_t x = 0; x < std::uint32_t(field.width); ++x) {
        glm::vec3 sum(0.0f);
        for (std::size_t i : sourceBlock(x, y, w, h)) sum += sourceNormal(src, i, channels, srgb);
        field.normals[std::size_t(y) * field.width + x] = blockMeanNormal(sum);
      }
  });
  return field;
}

// Writes rgb = 0.5 n + 0.5 (x, y for two channels) over the level's normal channels; alpha keeps
// its box average.
void storeNormalLevel(const NormalField& field, int channels, Level& level) {
  const int stored = std::min(channels, 3);
  for (std::size_t i = 0; i < field.normals.size(); ++i)
    for (int c = 0; c < stored; ++c)
      level.texels[i * channels + c] = 0.5f * field.normals[i][c] + 0.5f;
}

// Quantizes linear level values into the format's texel bytes at `out`.
void encodeLevel(const Level& level, const FormatInfo& fi, bool srgb, std::byte* out) {
  const std::size_t count = std::size_t(level.width) * level.height * fi.channels;
  const int bytes = fi.bytesPerTexel / fi.channels;
  for (std::size_t i = 0; i < count; ++i) {
    const float v = level.texels[i];
    std::byte* dst = out + i * bytes;
    if (srgb && (i % 4) != 3) {
      *dst = std::byte(srgbTables().encode(v));
    } else if (fi.type == PixelType::U8) {
      *dst = std::byte(static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f)));
    } else if (fi.type == PixelType::U16) {
      auto u = static_cast<std::uint16_t>(std::lround(std::clamp(v, 0.0f, 1.0f) * 65535.0f));
      std::memcpy(dst, &u, 2);
    } else if (fi.bytesPerTexel / fi.channels == 4) {
      std::memcpy(dst, &v, 4);
    } else {
      std::uint16_t h = glm::packHalf1x16(v);
      std::memcpy(dst, &h, 2);
    }
  }
}

}  // namespace

MipChainLayout mipChainLayout(std::uint32_t width, std::uint32_t height, VkFormat format, bool mipmaps) {
  FormatInfo fi{};
  formatInfo(format, fi);
  const std::uint32_t mips = mipmaps ? std::bit_width(std::max(width, height)) : 1;
  MipChainLayout layout;
  for (std::uint32_t m = 0; m < mips; ++m) {
    layout.size = (layout.size + 7) / 8 * 8;
    layout.regions.push_back({layout.size, m, width, height});
    layout.size += VkDeviceSize(width) * height * fi.bytesPerTexel;
    width = std::max(1u, width / 2);
    height = std::max(1u, height / 2);
  }
  return layout;
}

void writeMipChain(const ImageData& pixels, const TextureDesc& desc, const MipChainLayout& layout,
                   std::span<std::byte> out) {
  FormatInfo fi{};
  formatInfo(desc.format, fi);
  const bool srgb = desc.format == VK_FORMAT_R8G8B8A8_SRGB;
  writeLevel0(pixels, fi, out.data());  // as stored (bit-exact)
  if (layout.regions.size() < 2) return;
  // Lower levels in float, each from the one above, rounded once when stored.
  const bool normalMap = desc.mipFilter == MipFilter::NormalMap && fi.channels >= 2;
  Level level = firstMip(pixels, fi.channels, srgb);
  NormalField normals = normalMap ? firstNormalMip(pixels, fi.channels, srgb) : NormalField{};
  for (std::size_t m = 1; m < layout.regions.size(); ++m) {
    if (m > 1) {
      level = downsample(level, fi.channels);
      if (normalMap) normals = downsampleNormals(normals);
    }
    if (normalMap) storeNormalLevel(normals, fi.channels, level);
    encodeLevel(level, fi, srgb, out.data() + layout.regions[m].offset);
  }
}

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
