// A tangent-space normal map read from a user's file: which layout it has, and whether its
// texels look like unit normals at all (a colour texture or an EXR of eye-space normals given as
// a normal map renders garbage without complaint otherwise).
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include <vulkan/vulkan.h>

#include "core/error.h"
#include "image/image_data.h"

namespace wrinkle {

struct NormalMapFile {
  std::shared_ptr<ImageData> image;
  VkFormat format = VK_FORMAT_UNDEFINED;  // what the texture is uploaded as
  bool twoChannel = false;                // x, y stored; z rebuilt as sqrt(1 - x^2 - y^2)
  std::optional<std::string> warning;     // far from unit length (see normalLengthWarning)
};

/// Layouts read, by what the file holds (rgb = 0.5 n + 0.5):
/// - 3 or 4 channels: x, y, z (alpha ignored); 8-bit, 16-bit or float.
/// - 3 or 4 channels of 8 bits whose third channel is 0 in every texel: the two-channel layout
///   that `wrinkle bake --format rg8` writes (x, y, 0). A stored z of 0 would decode to -1, a
///   normal pointing into the surface, so the zero channel is unambiguous; z is rebuilt.
/// - 2 channels of 8 bits (x, y; how older wrinkle wrote rg8): z rebuilt.
/// Anything else is an Error naming the file.
Result<NormalMapFile> readNormalMapFile(const std::filesystem::path& path);

/// Whether `image` (in the layout above) decodes to unit vectors: quantisation keeps an 8-bit
/// map's texels within 0.01 of length 1, so when more than a tenth of them are over 0.1 away the
/// map is not a normal map (a colour texture, an unsigned eye-space AOV...). The message names
/// that share and the mean length.
std::optional<std::string> normalLengthWarning(const ImageData& image, bool twoChannel);

}  // namespace wrinkle
