// glTF 2.0 scenes as wrinkle Scenes: node hierarchy, materials, textures, camera. The file itself
// is parsed and checked by source.cpp; this file turns the checked model into plain values.
#include "gltf/import.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>

#include "core/clock.h"
#include "core/workers.h"
#include "geometry/tangents.h"
#include "gltf/internal.h"
#include "image/image_header.h"

namespace wrinkle {
namespace {

namespace fs = std::filesystem;
using gltf::fail;
using gltf::Source;

// Sampler enums (glTF 2.0 §5.26, the WebGL values) -> Vulkan. No sampler: repeat, linear,
// mipmapped (the spec leaves filtering to the implementation).
SamplerDesc samplerDesc(const tinygltf::Sampler& s, bool* mipmaps) {
  SamplerDesc d;
  auto wrap = [](int mode) {
    switch (mode) {
      case TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE:
        return VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
      case TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT:
        return VK_SAMPLER_ADDRESS_MODE_MIRRORED_REPEAT;
      default:
        return VK_SAMPLER_ADDRESS_MODE_REPEAT;
    }
  };
  d.addressU = wrap(s.wrapS);
  d.addressV = wrap(s.wrapT);
  if (s.magFilter == TINYGLTF_TEXTURE_FILTER_NEAREST) d.magFilter = VK_FILTER_NEAREST;
  switch (s.minFilter) {
    case TINYGLTF_TEXTURE_FILTER_NEAREST:
      d.minFilter = VK_FILTER_NEAREST;
      *mipmaps = false;
      break;
    case TINYGLTF_TEXTURE_FILTER_LINEAR:
      *mipmaps = false;
      break;
    case TINYGLTF_TEXTURE_FILTER_NEAREST_MIPMAP_NEAREST:
      d.minFilter = VK_FILTER_NEAREST;
      d.mipmapMode = VK_SAMPLER_MIPMAP_MODE_NEAREST;
      break;
    case TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_NEAREST:
      d.mipmapMode = VK_SAMPLER_MIPMAP_MODE_NEAREST;
      break;
    case TINYGLTF_TEXTURE_FILTER_NEAREST_MIPMAP_LINEAR:
      d.minFilter = VK_FILTER_NEAREST;
      break;
    default:
      break;  // LINEAR_MIPMAP_LINEAR or unset
  }
  if (!*mipmaps) d.mipmapMode = VK_SAMPLER_MIPMAP_MODE_NEAREST;
  return d;
}

// A textureInfo's KHR_texture_transform (its JSON types checked by source.cpp), with its texCoord
// override applied to `texCoord`; `path` names the textureInfo.
Result<UvTransform> textureTransform(const Source& s, const tinygltf::ExtensionMap& extensions,
                                     const std::string& path, int& texCoord) {
  UvTransform t;
  auto it = extensions.find("KHR_texture_transform");
  if (it == extensions.end() || !it->second.IsObject()) return t;
  const tinygltf::Value& v = it->second;
  auto pair = [](const tinygltf::Value& a, glm::vec2& out) {
    if (a.IsArray() && a.ArrayLen() == 2) {
      out = {float(a.Get(0).GetNumberAsDouble()), float(a.Get(1).GetNumberAsDouble())};
    }
  };
  if (v.Has("offset")) pair(v.Get("offset"), t.offset);
  if (v.Has("scale")) pair(v.Get("scale"), t.scale);
  if (v.Has("rotation")) t.rotation = float(v.Get("rotation").GetNumberAsDouble());
  if (v.Has("texCoord")) texCoord = v.Get("texCoord").GetNumberAsInt();
  for (float x : {t.offset.x, t.offset.y, t.scale.x, t.scale.y, t.rotation}) {
    if (!std::isfinite(x)) {
      return fail(s, path + ".extensions.KHR_texture_transform", "a value is not finite");
    }
  }
  return t;
}

// 16-bit samples rounded to the nearest 8-bit value: v / 65535 = w / 255.
ImageData narrowTo8Bit(const ImageData& wide) {
  ImageData narrow = ImageData::make(wide.width, wide.height, wide.channels, PixelType::U8);
  const std::size_t samples = narrow.pixels.size();
  const std::uint16_t* from = wide.data<std::uint16_t>();
  std::uint8_t* to = narrow.data<std::uint8_t>();
  for (std::size_t i = 0; i < samples; ++i) {
    to[i] = std::uint8_t((std::uint32_t(from[i]) * 255u + 32767u) / 65535u);
  }
  return narrow;
}

// Builds the Scene; caches decoded images and converted materials by index.
class SceneBuilder {
 public:
  SceneBuilder(Source& source, const GltfLoadOptions& options, GltfLoadReport& report)
      : s_(source), options_(options), report_(report) {}

  Result<Scene> build();

 private:
  struct Texture {
    std::shared_ptr<const ImageData> image;
    SamplerDesc sampler;
    bool mipmaps = true;
  };
  struct MaterialInfo {
    Material material;
    int normalUv = -1;  // TEXCOORD set of the normal map; -1: none
    int baseUv = -1;    // of the base colour texture
  };

  Result<Texture> texture(int index, const std::string& usedBy, bool normalMap);
  Result<ImageData> decodeImage(int index, const std::string& usedBy);
  Result<ImageData> readImageData(int index, const std::string& usedBy = "") const;
  bool needsImageIo(int index) const;
  bool defersDecode(int index) const;
  void prefetchImages(const std::vector<int>& roots);
  Result<MaterialInfo> material(int index);
  Status addPrimitives(int nodeIndex, const glm::mat4& world, Scene& scene);
  Result<glm::mat4> localMatrix(int nodeIndex);
  Camera camera(int cameraIndex, const glm::mat4& world);
  Camera framingCamera(const Scene& scene) const;

  Source& s_;
  const GltfLoadOptions& options_;
  GltfLoadReport& report_;
  std::map<std::pair<int, bool>, Texture> textures_;
  std::map<int, MaterialInfo> materials_;
  std::map<int, Result<ImageData>> prefetched_;  // by image index, from prefetchImages
};

// glTF images are PNG or JPEG (glTF 2.0 §3.8.4.1; other formats come with extensions wrinkle
// lacks): refused by their first bytes before a decoder sees them, so that a GIF or a corrupt
// payload gets a message about the file, not one from whichever decoder OIIO would pick.
std::optional<std::string> notPngOrJpeg(std::span<const std::byte> head) {
  if (sniffImageFormat(head)) return std::nullopt;
  std::string hex;
  for (std::size_t i = 0; i < std::min<std::size_t>(head.size(), 4); ++i) {
    static const char* digits = "0123456789abcdef";
    const unsigned b = std::to_integer<unsigned>(head[i]);
    hex += std::string(hex.empty() ? "" : " ") + digits[b >> 4] + digits[b & 15];
  }
  return "the image is neither PNG nor JPEG (" +
         (hex.empty() ? std::string("it is empty") : "it starts with " + hex) +
         "; glTF 2.0 images are PNG or JPEG)";
}

// The first bytes of a file, for notPngOrJpeg (8) and decodingNeedsImageIo (a JPEG's frame
// header may follow 64 KiB of EXIF).
std::vector<std::byte> fileHead(const fs::path& file, std::size_t bytes = 8) {
  std::vector<std::byte> head(bytes);
  std::ifstream in(file, std::ios::binary);
  in.read(reinterpret_cast<char*>(head.data()), std::streamsize(head.size()));
  head.resize(std::size_t(std::max<std::streamsize>(in.gcount(), 0)));
  return head;
}

// Whether decoding the image needs OpenImageIO (image_data.h), from its embedded bytes or the
// first of its file.
bool SceneBuilder::needsImageIo(int index) const {
  const auto& bytes = s_.embeddedImages[std::size_t(index)];
  if (!bytes.empty()) return decodingNeedsImageIo(bytes);
  const tinygltf::Image& image = s_.model.images[std::size_t(index)];
  if (image.bufferView >= 0 || image.uri.empty() || image.uri.rfind("data:", 0) == 0) return false;
  return decodingNeedsImageIo(fileHead(s_.dir / gltf::uriToPath(image.uri), 70000));
}

// Whether readImageData leaves the image's decoding to its texture (decodeImagesAtUpload): an
// 8-bit RGB JPEG, found from its embedded bytes or the first of its file.
bool SceneBuilder::defersDecode(int index) const {
  if (!options_.decodeImagesAtUpload || options_.flipNormalMapGreen) return false;
  const auto& bytes = s_.embeddedImages[std::size_t(index)];
  if (!bytes.empty()) return decodeCanBeDeferred(bytes);
  const tinygltf::Image& image = s_.model.images[std::size_t(index)];
  if (image.bufferView >= 0 || image.uri.empty() || image.uri.rfind("data:", 0) == 0) return false;
  return decodeCanBeDeferred(fileHead(s_.dir / gltf::uriToPath(image.uri), 70000));
}

// The whole file, for a deferred decode (which keeps the bytes).
std::optional<std::vector<std::byte>> fileBytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary | std::ios::ate);
  if (!in) return std::nullopt;
  std::vector<std::byte> bytes(std::size_t(std::max<std::streamoff>(in.tellg(), 0)));
  in.seekg(0);
  if (!in.read(reinterpret_cast<char*>(bytes.data()), std::streamsize(bytes.size())))
    return std::nullopt;
  return bytes;
}

// The image's pixels (or, where defersDecode, its bytes for the texture to decode, keeping
// `usedBy` for that decode's errors); errors name the image, decodeImage adds who uses it. Reads
// the Source only, so that prefetchImages may run it on several threads.
Result<ImageData> SceneBuilder::readImageData(int index, const std::string& usedBy) const {
  const tinygltf::Image& image = s_.model.images[std::size_t(index)];
  const std::string p = "images[" + std::to_string(index) + "]";
  const auto& bytes = s_.embeddedImages[std::size_t(index)];
  const bool ktx2 =
      image.mimeType == "image/ktx2" ||
      (image.uri.size() > 5 && image.uri.compare(image.uri.size() - 5, 5, ".ktx2") == 0);
  if (ktx2) {
    return fail(s_, p,
                "is a KTX2 image (KHR_texture_basisu), which wrinkle cannot decode: Debian 12 "
                "packages no KTX2 / Basis Universal decoder");
  }
  Result<ImageData> decoded = Error{};
  if (!bytes.empty()) {
    const std::string where = image.bufferView >= 0 ? p : p + ".uri";
    if (auto why = notPngOrJpeg(bytes)) return fail(s_, where, *why);
    if (defersDecode(index)) {
      Result<std::optional<ImageData>> deferred = deferImageDecode(bytes, s_.name + ": " + where, usedBy);
      if (!deferred) return deferred.error();
      if (*deferred) return std::move(**deferred);
    }
    decoded = readImageFromMemory(bytes, s_.name + ": " + where);
  } else if (image.bufferView >= 0) {
    return fail(s_, p + ".bufferView", "the image's bufferView is empty");
  } else if (!image.uri.empty() && image.uri.rfind("data:", 0) == 0) {
    // source.cpp refuses the data URIs tinygltf would not decode; kept as a guard.
    return fail(s_, p + ".uri", "data URI that wrinkle cannot decode");
  } else if (!image.uri.empty()) {
    const fs::path file = s_.dir / gltf::uriToPath(image.uri);
    std::error_code ec;
    if (!fs::is_regular_file(file, ec)) {
      return fail(s_, p + ".uri", "image file '" + image.uri + "' does not exist");
    }
    if (auto why = notPngOrJpeg(fileHead(file))) {
      return fail(s_, p + ".uri", "'" + image.uri + "': " + *why);
    }
    if (defersDecode(index)) {
      const std::string name = s_.name + ": " + p + ": " + file.string();
      if (const std::optional<std::vector<std::byte>> whole = fileBytes(file)) {
        Result<std::optional<ImageData>> deferred = deferImageDecode(*whole, name, usedBy);
        if (!deferred) return deferred.error();
        if (*deferred) return std::move(**deferred);
      }
    }
    decoded = readImage(file);
    if (!decoded) return fail(s_, p, decoded.error().message);
  } else {
    return fail(s_, p, "has neither uri nor bufferView");
  }
  return decoded;
}

Result<ImageData> SceneBuilder::decodeImage(int index, const std::string& usedBy) {
  Result<ImageData> decoded = Error{};
  if (auto it = prefetched_.find(index); it != prefetched_.end()) {
    decoded = std::move(it->second);  // taken once; a second use (rare) decodes again
    prefetched_.erase(it);
  } else {
    decoded = readImageData(index, usedBy);  // a deferred image's errors say who uses it
  }
  if (!decoded) return Error{decoded.error().message + " (used by " + usedBy + ")"};
  return decoded;
}

// The images that the materials of the drawn primitives sample (base colour and normal
// textures), decoded at once on up to one thread per core (the process's workers): decoding (PNG
// inflate, JPEG IDCT) is most of a textured asset's load and each image is independent. Failures are kept and reported
// by decodeImage when a material asks for the image, as a sequential load would.
void SceneBuilder::prefetchImages(const std::vector<int>& roots) {
  const tinygltf::Model& model = s_.model;
  std::vector<int> images;
  auto addTexture = [&](int texture) {
    if (texture < 0 || std::size_t(texture) >= model.textures.size()) return;
    const int image = model.textures[std::size_t(texture)].source;
    if (image < 0 || std::size_t(image) >= model.images.size()) return;
    if (std::find(images.begin(), images.end(), image) == images.end()) images.push_back(image);
  };
  gltf::forEachNodeOnce(model, roots, [&](const tinygltf::Node& node) {
    if (node.mesh < 0 || std::size_t(node.mesh) >= model.meshes.size()) return;
    for (const tinygltf::Primitive& prim : model.meshes[std::size_t(node.mesh)].primitives) {
      if (prim.material < 0 || std::size_t(prim.material) >= model.materials.size()) continue;
      const tinygltf::Material& m = model.materials[std::size_t(prim.material)];
      addTexture(m.pbrMetallicRoughness.baseColorTexture.index);
      addTexture(m.normalTexture.index);
    }
  });
  // Those whose decoding waits for their textures (defersDecode) are read when a material asks.
  const auto deferred =
      std::remove_if(images.begin(), images.end(), [&](int i) { return defersDecode(i); });
  report_.imagesDeferred = int(images.end() - deferred);
  images.erase(deferred, images.end());
  if (images.empty()) return;

  // OpenImageIO's load (~0.4 s of dynamic linking), when an image needs it (PNG and JPEG do
  // not), is timed apart from the decoding; a failure to load is reported by each image's decode.
  if (std::any_of(images.begin(), images.end(), [&](int i) { return needsImageIo(i); })) {
    const auto t0 = Clock::now();
    (void)loadImageIo();
    report_.imageIoLoadMs = msSince(t0);
  }
  const auto start = Clock::now();
  std::vector<Result<ImageData>> results(images.size(), Error{});
  std::vector<double> ms(images.size(), 0.0), cpuMs(images.size(), 0.0);
  forEachInParallel(images.size(), [&](std::size_t i) {  // on the process's workers (core/workers.h)
    const auto t0 = Clock::now();
    const double cpu0 = threadCpuMs();
    results[i] = readImageData(images[i]);
    ms[i] = msSince(t0);
    cpuMs[i] = threadCpuMs() - cpu0;
  });
  report_.imageDecodeWallMs = msSince(start);
  for (std::size_t i = 0; i < images.size(); ++i) {
    report_.imageDecodeSumMs += ms[i];
    report_.imageDecodeCpuMs += cpuMs[i];
    prefetched_.emplace(images[i], std::move(results[i]));
  }
  report_.imagesDecoded = int(images.size());
}

Result<SceneBuilder::Texture> SceneBuilder::texture(int index, const std::string& usedBy,
                                                    bool normalMap) {
  if (auto it = textures_.find({index, normalMap}); it != textures_.end()) return it->second;
  const auto& textures = s_.model.textures;
  if (index < 0 || std::size_t(index) >= textures.size()) {
    return fail(s_, usedBy + ".index",
                "texture " + std::to_string(index) + " does not exist (the file has " +
                    std::to_string(textures.size()) + " textures)");
  }
  const tinygltf::Texture& t = textures[std::size_t(index)];
  const std::string p = "textures[" + std::to_string(index) + "]";
  if (t.source < 0 && t.extensions.count("KHR_texture_basisu")) {
    return fail(s_, p,
                "has only a KHR_texture_basisu (KTX2) source, which wrinkle cannot decode: Debian "
                "12 packages no KTX2 / Basis Universal decoder (used by " +
                    usedBy + ")");
  }
  if (t.source < 0 || std::size_t(t.source) >= s_.model.images.size()) {
    return fail(s_, p + ".source",
                "image " + std::to_string(t.source) + " does not exist (the file has " +
                    std::to_string(s_.model.images.size()) + " images)");
  }
  Texture out;
  if (t.sampler >= 0) {
    if (std::size_t(t.sampler) >= s_.model.samplers.size()) {
      return fail(s_, p + ".sampler", "sampler " + std::to_string(t.sampler) + " does not exist");
    }
    out.sampler = samplerDesc(s_.model.samplers[std::size_t(t.sampler)], &out.mipmaps);
  }
  Result<ImageData> image = decodeImage(t.source, usedBy);
  if (!image) return image.error();
  ImageData& img = *image;
  const std::string ip = "images[" + std::to_string(t.source) + "]";
  if (normalMap) {
    // glTF normal textures are linear RGB: n = 2 * rgb - 1 (glTF 2.0 §3.9.3), 8 or 16 bit.
    if (img.channels < 3 || img.type == PixelType::F32) {
      return fail(s_, ip,
                  "a normal map must be 8- or 16-bit RGB or RGBA, not " +
                      std::to_string(img.channels) + " channels of " +
                      (img.type == PixelType::F32 ? "float" : "integers") + " (used by " + usedBy +
                      ")");
    }
    if (options_.flipNormalMapGreen) {
      const std::size_t texels = std::size_t(img.width) * std::size_t(img.height);
      for (std::size_t i = 0; i < texels; ++i) {
        const std::size_t at = i * std::size_t(img.channels) + 1;
        if (img.type == PixelType::U8) {
          img.data<std::uint8_t>()[at] = std::uint8_t(255 - img.data<std::uint8_t>()[at]);
        } else {
          img.data<std::uint16_t>()[at] = std::uint16_t(65535 - img.data<std::uint16_t>()[at]);
        }
      }
    }
  } else if (img.type == PixelType::U16) {
    // The base colour is an 8-bit sRGB texture on the GPU (renderer.cpp): 16-bit colour is
    // rounded to 8 bits here rather than refused at upload.
    img = narrowTo8Bit(img);
  }
  if (!normalMap && img.channels <= 2) {
    // Grey (+ alpha) as RGB(A): the texture upload takes 3 or 4 channels.
    ImageData rgb = ImageData::make(img.width, img.height, img.channels + 2, img.type);
    const std::size_t size = pixelTypeSize(img.type);
    const std::size_t texels = std::size_t(img.width) * std::size_t(img.height);
    for (std::size_t i = 0; i < texels; ++i) {
      for (int c = 0; c < rgb.channels; ++c) {
        const int from = c < 3 ? 0 : 1;
        std::memcpy(&rgb.pixels[(i * std::size_t(rgb.channels) + std::size_t(c)) * size],
                    &img.pixels[(i * std::size_t(img.channels) + std::size_t(from)) * size], size);
      }
    }
    img = std::move(rgb);
  }
  out.image = std::make_shared<const ImageData>(std::move(img));
  textures_[{index, normalMap}] = out;
  return out;
}

Result<SceneBuilder::MaterialInfo> SceneBuilder::material(int index) {
  if (auto it = materials_.find(index); it != materials_.end()) return it->second;
  MaterialInfo info;
  const auto& materials = s_.model.materials;
  if (std::size_t(index) >= materials.size()) {
    return Error{"material " + std::to_string(index) + " does not exist (the file has " +
                 std::to_string(materials.size()) + " materials)"};
  }
  const tinygltf::Material& m = materials[std::size_t(index)];
  const std::string p = "materials[" + std::to_string(index) + "]";
  Material& mat = info.material;
  // Phong parameters (ka, kd, ks, shininess) keep wrinkle's defaults: glTF's metallic-roughness
  // has no faithful Phong equivalent.
  const auto& factor = m.pbrMetallicRoughness.baseColorFactor;
  if (factor.size() >= 3) {
    mat.baseColor = glm::vec3(float(factor[0]), float(factor[1]), float(factor[2]));
  }
  mat.doubleSided = m.doubleSided;
  const auto& base = m.pbrMetallicRoughness.baseColorTexture;
  if (base.index >= 0) {
    Result<Texture> t = texture(base.index, p + ".pbrMetallicRoughness.baseColorTexture", false);
    if (!t) return t.error();
    mat.baseColorTexture = t->image;
    mat.baseColorSampler = t->sampler;
    info.baseUv = base.texCoord;
    Result<UvTransform> placed = textureTransform(
        s_, base.extensions, p + ".pbrMetallicRoughness.baseColorTexture", info.baseUv);
    if (!placed) return placed.error();
    mat.baseColorUv = *placed;
  }
  const auto& normal = m.normalTexture;
  if (normal.index >= 0) {
    Result<Texture> t = texture(normal.index, p + ".normalTexture", true);
    if (!t) return t.error();
    mat.method = BumpMethod::NormalMap;
    mat.normalMap = t->image;
    mat.normalSampler = t->sampler;
    mat.normalMipmaps = t->mipmaps;
    mat.normalScale = float(normal.scale);
    mat.normalMapFormat =
        t->image->type == PixelType::U16 ? VK_FORMAT_R16G16B16A16_UNORM : VK_FORMAT_R8G8B8A8_UNORM;
    info.normalUv = normal.texCoord;
    Result<UvTransform> placed =
        textureTransform(s_, normal.extensions, p + ".normalTexture", info.normalUv);
    if (!placed) return placed.error();
    mat.normalUv = *placed;
    if (info.baseUv >= 0 && info.baseUv != info.normalUv) {
      s_.warnings.push_back(p + ": baseColorTexture uses TEXCOORD_" + std::to_string(info.baseUv) +
                            " but the normal map TEXCOORD_" + std::to_string(info.normalUv) +
                            "; wrinkle has one UV set per primitive and uses the normal map's");
    }
  }
  materials_[index] = info;
  return info;
}

Result<glm::mat4> SceneBuilder::localMatrix(int nodeIndex) {
  const tinygltf::Node& node = s_.model.nodes[std::size_t(nodeIndex)];
  const std::string p = "nodes[" + std::to_string(nodeIndex) + "]";
  auto finite = [](const std::vector<double>& v) {
    for (double x : v) {
      if (!std::isfinite(x)) return false;
    }
    return true;
  };
  if (!finite(node.matrix) || !finite(node.translation) || !finite(node.rotation) ||
      !finite(node.scale)) {
    return fail(s_, p, "transform has a value that is not finite");
  }
  if (node.matrix.size() == 16) {
    glm::mat4 m;  // column-major, as glm (glTF 2.0 §5.25)
    for (int i = 0; i < 16; ++i) m[i / 4][i % 4] = float(node.matrix[std::size_t(i)]);
    return m;
  }
  // T * R * S (glTF 2.0 §3.5.3); rotation is a unit quaternion (x, y, z, w).
  glm::mat4 m(1.0f);
  if (node.translation.size() == 3) {
    m = glm::translate(m, glm::vec3(float(node.translation[0]), float(node.translation[1]),
                                    float(node.translation[2])));
  }
  if (node.rotation.size() == 4) {
    glm::quat q(float(node.rotation[3]), float(node.rotation[0]), float(node.rotation[1]),
                float(node.rotation[2]));
    if (glm::length(q) > 0.0f) m *= glm::mat4_cast(glm::normalize(q));
  }
  if (node.scale.size() == 3) {
    m = glm::scale(m, glm::vec3(float(node.scale[0]), float(node.scale[1]), float(node.scale[2])));
  }
  return m;
}

Status SceneBuilder::addPrimitives(int nodeIndex, const glm::mat4& world, Scene& scene) {
  const tinygltf::Node& node = s_.model.nodes[std::size_t(nodeIndex)];
  const std::string np = "nodes[" + std::to_string(nodeIndex) + "]";
  if (std::size_t(node.mesh) >= s_.model.meshes.size()) {
    return fail(s_, np + ".mesh",
                "mesh " + std::to_string(node.mesh) + " does not exist (the file has " +
                    std::to_string(s_.model.meshes.size()) + " meshes)");
  }
  const tinygltf::Mesh& mesh = s_.model.meshes[std::size_t(node.mesh)];
  for (std::size_t pi = 0; pi < mesh.primitives.size(); ++pi) {
    const tinygltf::Primitive& prim = mesh.primitives[pi];
    const std::string pp = gltf::primitivePath(node.mesh, int(pi));
    MaterialInfo info;
    if (prim.material >= 0) {
      Result<MaterialInfo> m = material(prim.material);
      if (!m) {
        // Material errors already carry their own path, except an index out of range.
        if (m.error().message.rfind(s_.name, 0) == 0) return m.error();
        return fail(s_, pp + ".material", m.error().message);
      }
      info = *m;
    }
    Material& mat = info.material;
    const int uvSet = mat.method == BumpMethod::NormalMap ? info.normalUv
                      : info.baseUv >= 0                  ? info.baseUv
                                                          : 0;
    const bool useTangents =
        mat.method == BumpMethod::NormalMap && !options_.ignoreSuppliedTangents;
    Result<gltf::PrimitiveRead> read =
        gltf::readPrimitive(s_, node.mesh, int(pi), uvSet, useTangents);
    if (!read) return read.error();
    MeshData& data = read->mesh;
    const std::string uvName = "TEXCOORD_" + std::to_string(uvSet);
    if (mat.method == BumpMethod::NormalMap && data.uvs.empty()) {
      s_.warnings.push_back(pp + ": the normal map uses " + uvName +
                            ", which the primitive lacks: drawn without the normal map");
      mat.method = BumpMethod::Flat;
      mat.normalMap.reset();
    }
    if (mat.baseColorTexture && data.uvs.empty()) {
      s_.warnings.push_back(pp + ": the base colour texture uses " + uvName +
                            ", which the primitive lacks: drawn without it");
      mat.baseColorTexture.reset();
    }
    if (mat.method == BumpMethod::NormalMap) {
      if (read->hadTangents) {
        ++report_.suppliedTangentPrimitives;
      } else {
        // From the primitive's own TEXCOORD, not the texture's transformed one: the frame belongs
        // to the UV set (as a supplied TANGENT does), and the shader turns the texel into it by
        // the texture transform's frame (UvTransform::normalFrame). For gltfpack's dequantization
        // (offset and positive scales) both give the same frame.
        data.tangents.clear();
        data = generateTangents(data);
        ++report_.generatedTangentPrimitives;
      }
    } else {
      data.tangents.clear();  // no normal map: no tangent stream (scene.h DrawRequirements)
    }
    SceneObject object;
    object.name = !node.name.empty() ? node.name : !mesh.name.empty() ? mesh.name : np;
    if (mesh.primitives.size() > 1) object.name += "#" + std::to_string(pi);
    object.mesh = std::move(data);
    object.model = world;
    object.material = std::move(mat);
    scene.objects.push_back(std::move(object));
    ++report_.primitives;
  }
  return {};
}

// view = inverse(world) with the scale removed: glTF cameras look down their node's -Z with +Y up
// (glTF 2.0 §3.10.1) and "the node's transform MUST NOT contain scale"... in practice some do.
Camera SceneBuilder::camera(int cameraIndex, const glm::mat4& world) {
  const tinygltf::Camera& c = s_.model.cameras[std::size_t(cameraIndex)];
  const glm::vec3 eye(world[3]);
  glm::vec3 forward = -glm::vec3(world[2]), up = glm::vec3(world[1]);
  forward = glm::length(forward) > 0 ? glm::normalize(forward) : glm::vec3(0, 0, -1);
  up = glm::length(up) > 0 ? glm::normalize(up) : glm::vec3(0, 1, 0);
  const float aspect = options_.aspect;
  if (c.type == "orthographic") {
    const auto& o = c.orthographic;
    return orthographicCamera(eye, eye + forward, float(o.ymag), aspect, float(o.znear),
                              float(o.zfar), up);
  }
  const auto& p = c.perspective;
  // zfar absent: an infinite projection in glTF; a far plane far away is close enough here.
  const float zNear = p.znear > 0 ? float(p.znear) : 0.01f;
  const float zFar = p.zfar > p.znear ? float(p.zfar) : zNear * 1e5f;
  return perspectiveCamera(eye, eye + forward, glm::degrees(float(p.yfov)), aspect, zNear, zFar,
                           up);
}

// No camera in the file: 40° perspective from +Z framing the world-space bounding sphere.
Camera SceneBuilder::framingCamera(const Scene& scene) const {
  glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
  for (const SceneObject& o : scene.objects) {
    for (const glm::vec3& p : o.mesh.positions) {
      const glm::vec3 w(o.model * glm::vec4(p, 1.0f));
      lo = glm::min(lo, w);
      hi = glm::max(hi, w);
    }
  }
  if (lo.x > hi.x) return perspectiveCamera({0, 0, 5}, {0, 0, 0}, 40.0f, options_.aspect);
  const glm::vec3 center = 0.5f * (lo + hi);
  float radius = 0.0f;
  for (const SceneObject& o : scene.objects) {
    for (const glm::vec3& p : o.mesh.positions) {
      radius = std::max(radius, glm::length(glm::vec3(o.model * glm::vec4(p, 1.0f)) - center));
    }
  }
  radius = std::max(radius, 1e-3f);
  const float halfFov = glm::radians(20.0f);
  // The narrower of the vertical and horizontal fields of view decides the distance.
  const float halfMin = std::min(halfFov, std::atan(std::tan(halfFov) * options_.aspect));
  const float distance = radius / std::sin(halfMin);
  const glm::vec3 eye = center + glm::vec3(0, 0, distance);
  return perspectiveCamera(eye, center, 40.0f, options_.aspect,
                           std::max(distance - radius, distance * 0.01f) * 0.5f,
                           (distance + radius) * 1.5f);
}

Result<Scene> SceneBuilder::build() {
  Scene scene;
  const tinygltf::Model& model = s_.model;
  std::vector<int> roots;
  std::string rootsPath;
  if (!model.scenes.empty()) {
    const int si = model.defaultScene >= 0 ? model.defaultScene : 0;
    if (std::size_t(si) >= model.scenes.size()) {
      return fail(s_, "scene",
                  "scene " + std::to_string(si) + " does not exist (the file has " +
                      std::to_string(model.scenes.size()) + " scenes)");
    }
    roots = model.scenes[std::size_t(si)].nodes;
    rootsPath = "scenes[" + std::to_string(si) + "].nodes";
    prefetchImages(roots);
  } else {
    s_.warnings.push_back("the file has no scenes: nothing to draw");
  }
  // Depth-first, parent * child (glTF 2.0 §3.5.2). Each node may be visited once: the hierarchy is
  // a forest, and a cycle or a shared child would otherwise loop or duplicate.
  struct Item {
    int node;
    glm::mat4 parent;
    std::string referencedBy;
  };
  std::vector<Item> stack;
  for (auto it = roots.rbegin(); it != roots.rend(); ++it)
    stack.push_back({*it, glm::mat4(1.0f), rootsPath});
  std::vector<bool> visited(model.nodes.size(), false);
  std::optional<Camera> fileCamera;
  while (!stack.empty()) {
    Item item = std::move(stack.back());
    stack.pop_back();
    if (item.node < 0 || std::size_t(item.node) >= model.nodes.size()) {
      return fail(s_, item.referencedBy,
                  "node " + std::to_string(item.node) + " does not exist (the file has " +
                      std::to_string(model.nodes.size()) + " nodes)");
    }
    if (visited[std::size_t(item.node)]) {
      return fail(s_, item.referencedBy,
                  "node " + std::to_string(item.node) +
                      " is reached twice (the node hierarchy must be a "
                      "set of disjoint trees, glTF 2.0 3.5.1)");
    }
    visited[std::size_t(item.node)] = true;
    Result<glm::mat4> local = localMatrix(item.node);
    if (!local) return local.error();
    const glm::mat4 world = item.parent * *local;
    const tinygltf::Node& node = model.nodes[std::size_t(item.node)];
    const std::string np = "nodes[" + std::to_string(item.node) + "]";
    if (node.mesh >= 0) {
      if (Status st = addPrimitives(item.node, world, scene); !st) return st.error();
    }
    if (node.camera >= 0 && !fileCamera) {
      if (std::size_t(node.camera) >= model.cameras.size()) {
        return fail(s_, np + ".camera",
                    "camera " + std::to_string(node.camera) + " does not exist (the file has " +
                        std::to_string(model.cameras.size()) + " cameras)");
      }
      fileCamera = camera(node.camera, world);
    }
    for (auto it = node.children.rbegin(); it != node.children.rend(); ++it) {
      stack.push_back({*it, world, np + ".children"});
    }
  }
  scene.camera = fileCamera ? *fileCamera : framingCamera(scene);
  return scene;
}

}  // namespace

Result<Scene> loadGltf(const fs::path& path, const GltfLoadOptions& options,
                       GltfLoadReport* report) {
  GltfLoadReport local;
  GltfLoadReport& r = report ? *report : local;
  r = {};
  Result<Source> source = gltf::loadSource(path);
  if (!source) return source.error();
  SceneBuilder builder(*source, options, r);
  Result<Scene> scene = builder.build();
  r.warnings = std::move(source->warnings);
  return scene;
}

}  // namespace wrinkle
