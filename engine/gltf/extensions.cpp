// The table of gltf/extensions.h.
#include "gltf/extensions.h"

#include <array>
#include <utility>

#include "core/enum_names.h"

namespace wrinkle::gltf {
namespace {

using enum ExtensionSupport;

constexpr std::array kExtensions{
    ExtensionInfo{"KHR_mesh_quantization", Supported,
                  "8- and 16-bit vertex attributes, dequantized by node and texture transforms"},
    ExtensionInfo{"KHR_texture_transform", Supported,
                  "offset, rotation, scale and texCoord on every texture; the normal map's tangent "
                  "frame turns and mirrors with it"},
    ExtensionInfo{"EXT_meshopt_compression", Supported,
                  "buffer views decoded with meshoptimizer (filters included), fallback buffers "
                  "never read"},
    // Optional material, lighting and metadata extensions: wrinkle shades with one Phong light of
    // its own and a base colour, so none of these changes its render.
    ExtensionInfo{"KHR_materials_emissive_strength", Ignored, "wrinkle draws no emission"},
    ExtensionInfo{"KHR_materials_clearcoat", Ignored, "Phong shading has no clearcoat layer"},
    ExtensionInfo{"KHR_materials_sheen", Ignored, "Phong shading has no sheen"},
    ExtensionInfo{"KHR_materials_specular", Ignored, "wrinkle's specular term is its own"},
    ExtensionInfo{"KHR_materials_ior", Ignored, "Phong shading has no index of refraction"},
    ExtensionInfo{"KHR_materials_transmission", Ignored, "wrinkle draws opaque surfaces"},
    ExtensionInfo{"KHR_materials_volume", Ignored, "wrinkle draws opaque surfaces"},
    ExtensionInfo{"KHR_materials_iridescence", Ignored, "Phong shading has no thin film"},
    ExtensionInfo{"KHR_materials_anisotropy", Ignored, "Phong shading is isotropic"},
    ExtensionInfo{"KHR_materials_dispersion", Ignored, "wrinkle draws opaque surfaces"},
    ExtensionInfo{"KHR_materials_diffuse_transmission", Ignored, "wrinkle draws opaque surfaces"},
    ExtensionInfo{"KHR_materials_unlit", Ignored,
                  "wrinkle lights every surface with its own light"},
    ExtensionInfo{"KHR_materials_variants", Ignored, "the default material of each primitive"},
    ExtensionInfo{"KHR_lights_punctual", Ignored, "wrinkle renders with its own light"},
    ExtensionInfo{"KHR_xmp_json_ld", Ignored, "metadata"},
    ExtensionInfo{"KHR_texture_basisu", Refused,
                  "KTX2 / Basis Universal images: no decoder in Debian 12"},
    ExtensionInfo{"KHR_draco_mesh_compression", Refused, "Draco geometry is not decoded"},
    ExtensionInfo{"EXT_texture_webp", Refused, "WebP images are not decoded"},
};

}  // namespace

std::span<const ExtensionInfo> knownExtensions() { return kExtensions; }

const ExtensionInfo* findExtension(std::string_view name) {
  for (const ExtensionInfo& e : kExtensions) {
    if (e.name == name) return &e;
  }
  return nullptr;
}

const char* extensionSupportName(ExtensionSupport support) {
  static constexpr std::pair<ExtensionSupport, const char*> kNames[] = {
      {Supported, "supported"}, {Ignored, "ignored"}, {Refused, "refused"}};
  return enumName<ExtensionSupport>(kNames, support);
}

}  // namespace wrinkle::gltf
