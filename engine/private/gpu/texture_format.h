// What each texture format Texture::create uploads holds per texel. Internal.
#pragma once

#include <vulkan/vulkan.h>

#include "image/image_data.h"

namespace wrinkle {

struct FormatInfo {
  int channels;
  PixelType type;  // what the ImageData must hold
  int bytesPerTexel;
};

inline bool formatInfo(VkFormat format, FormatInfo& out) {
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

}  // namespace wrinkle
