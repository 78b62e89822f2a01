// Tangent-space normal maps on the CPU: the stored formats, the glTF encoding rgb = 0.5 n + 0.5
// and its decode, and the renormalized mip reduction. One implementation for every producer (the
// procedural bake in scene/height, the height-map bake in geometry/bake) and for the texture
// upload's mip chain (gpu/texture).
#pragma once

#include <string_view>
#include <vector>

#include <glm/glm.hpp>

#include "core/error.h"
#include "image/image_data.h"

namespace wrinkle {

enum class NormalMapFormat {
  Rgb8,   // 8-bit codes: rgb = round(255 (0.5 n + 0.5))
  Rgb16,  // 16-bit codes: rgb = round(65535 (0.5 n + 0.5))
  Rg8,    // 8-bit x, y only; z = sqrt(1 - x^2 - y^2) is rebuilt when decoding
};
/// "rgb8", "rg8", "rgb16"; an unknown name is an Error that lists them.
Result<NormalMapFormat> parseNormalMapFormat(std::string_view name);
const char* normalMapFormatName(NormalMapFormat format);

enum class NormalConvention {
  OpenGl,   // +Y = image-up (glTF, wrinkle)
  DirectX,  // +Y = image-down: the green code is max - the OpenGL code
};
/// "opengl", "directx"; an unknown name is an Error that lists them.
Result<NormalConvention> parseNormalConvention(std::string_view name);

/// Normals, row-major, row 0 at the top. Unit vectors, except where downsampleNormals() found no
/// direction (see there).
struct NormalField {
  int width = 0;
  int height = 0;
  std::vector<glm::vec3> normals;

  const glm::vec3& at(int x, int y) const {
    return normals[std::size_t(y) * std::size_t(width) + std::size_t(x)];
  }
};

/// Below this length a decoded normal has no usable direction: the shader falls back to the
/// geometric normal (the same threshold, kMinDecodedLength, is in
/// shaders/include/normal_decode.glsl).
constexpr float kMinNormalLength = 0.03f;

/// The next mip level: each texel the mean of a 2 x 2 block, half the size rounded down, at least 1
/// (an odd last row or column is left out; a side of 1 repeats itself). The mean is renormalized,
/// in float before any quantisation so rounding does not accumulate down the chain; a mean shorter
/// than kMinNormalLength (the block's normals cancel, or were already "no normal") is kept short so
/// that the decode falls back as it does for level 0.
NormalField downsampleNormals(const NormalField& level);

/// One texel of downsampleNormals(): `sum` (the block's four normals added in row order) / 4,
/// renormalized unless shorter than kMinNormalLength. For code that reduces a block it decodes
/// on the fly (the texture upload's first mip), so that both give the same bits.
/// Inline: the mip chain calls it once per texel of a normal map's levels below 0 (~1.4M for a
/// 2048^2 map).
inline glm::vec3 blockMeanNormal(const glm::vec3& sum) {
  // The mean of unit vectors is shorter than 1 where they disagree; the shader normalizes after
  // decoding anyway, but a stored unit vector keeps the quantisation error bounded.
  const glm::vec3 mean = 0.25f * sum;
  const float length = glm::length(mean);
  return length > kMinNormalLength ? mean / length : mean;
}

/// Number of levels below the base that downsampleNormals can make before reaching 1 x 1.
int maxMipLevels(int width, int height);

enum class NormalMapAlpha {
  None,    // 3 channels (2 for Rg8): what a normal-map file holds
  Opaque,  // a 4th channel at the format's maximum (not for Rg8): the RGBA texel of a texture
};

/// The glTF encoding rgb = round(max (0.5 n + 0.5)) per component, clamped to [0, max]; Rg8 keeps
/// x and y. Rgb8 and Rg8 give U8 pixels, Rgb16 U16.
ImageData encodeNormals(const NormalField& field, NormalMapFormat format,
                        NormalConvention convention, NormalMapAlpha alpha = NormalMapAlpha::None);

/// 2 c - 1 per channel, green negated back for DirectX, z = sqrt(max(0, 1 - x^2 - y^2)) for a
/// 2-channel image. Not normalized (the caller decides, as the shader does).
glm::vec3 decodeNormal(const ImageData& image, int x, int y, NormalConvention convention);

}  // namespace wrinkle
