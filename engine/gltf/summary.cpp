// gltf/summary.h: the checked model (gltf/internal.h) described, without decoding an image or
// building a mesh. What "a render would decode" and "tangents generated" follow import.cpp's
// rules: the default scene's primitives are drawn; their materials' base colour and normal
// textures are decoded; a normal-mapped primitive without TANGENT gets generated tangents.
#include "gltf/summary.h"

#include <fstream>
#include <iterator>
#include <span>
#include <utility>

#include "core/enum_names.h"
#include "gltf/extensions.h"
#include "gltf/internal.h"
#include "image/image_header.h"

namespace wrinkle {
namespace {

namespace fs = std::filesystem;

// A glTF code's name from its table, or `fallback` for a code the table lacks.
std::string codeName(std::span<const std::pair<int, const char*>> names, int code, std::string fallback) {
  for (const auto& [c, name] : names)
    if (c == code) return name;
  return fallback;
}

std::string typeName(int type) {
  static constexpr std::pair<int, const char*> kNames[] = {
      {TINYGLTF_TYPE_SCALAR, "SCALAR"}, {TINYGLTF_TYPE_VEC2, "VEC2"}, {TINYGLTF_TYPE_VEC3, "VEC3"},
      {TINYGLTF_TYPE_VEC4, "VEC4"},     {TINYGLTF_TYPE_MAT2, "MAT2"}, {TINYGLTF_TYPE_MAT3, "MAT3"},
      {TINYGLTF_TYPE_MAT4, "MAT4"}};
  return codeName(kNames, type, "type " + std::to_string(type));
}

std::string componentTypeName(int componentType) {
  static constexpr std::pair<int, const char*> kNames[] = {
      {TINYGLTF_COMPONENT_TYPE_BYTE, "byte"},   {TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, "unsigned byte"},
      {TINYGLTF_COMPONENT_TYPE_SHORT, "short"}, {TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, "unsigned short"},
      {TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, "unsigned int"}, {TINYGLTF_COMPONENT_TYPE_FLOAT, "float"}};
  return codeName(kNames, componentType, "component type " + std::to_string(componentType));
}

std::string modeName(int mode) {
  static constexpr std::pair<int, const char*> kNames[] = {
      {TINYGLTF_MODE_POINTS, "points"},         {TINYGLTF_MODE_LINE, "lines"},
      {TINYGLTF_MODE_LINE_LOOP, "line loop"},   {TINYGLTF_MODE_LINE_STRIP, "line strip"},
      {TINYGLTF_MODE_TRIANGLE_STRIP, "triangle strip"}, {TINYGLTF_MODE_TRIANGLE_FAN, "triangle fan"}};
  // 4, and tinygltf's -1 for an absent mode (glTF's default), are triangles.
  return codeName(kNames, mode, "triangles");
}

std::size_t trianglesOf(int mode, std::size_t elements) {
  switch (mode) {
    case TINYGLTF_MODE_TRIANGLE_STRIP:
    case TINYGLTF_MODE_TRIANGLE_FAN:
      return elements >= 3 ? elements - 2 : 0;
    case TINYGLTF_MODE_POINTS:
    case TINYGLTF_MODE_LINE:
    case TINYGLTF_MODE_LINE_LOOP:
    case TINYGLTF_MODE_LINE_STRIP:
      return 0;
    default:
      return elements / 3;
  }
}

// The meshes the default scene draws (the loader's traversal: each node once).
std::vector<bool> drawnMeshes(const tinygltf::Model& model, int scene) {
  std::vector<bool> drawn(model.meshes.size(), false);
  if (scene < 0 || std::size_t(scene) >= model.scenes.size()) return drawn;
  gltf::forEachNodeOnce(model, model.scenes[std::size_t(scene)].nodes, [&](const tinygltf::Node& node) {
    if (node.mesh >= 0 && std::size_t(node.mesh) < drawn.size()) drawn[std::size_t(node.mesh)] = true;
  });
  return drawn;
}

std::vector<std::byte> readFile(const fs::path& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return {};
  std::ifstream in(path, std::ios::binary);
  if (!in) return {};
  std::vector<char> chars((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<std::byte> bytes(chars.size());
  for (std::size_t i = 0; i < chars.size(); ++i) bytes[i] = std::byte(chars[i]);
  return bytes;
}

GltfImageSummary imageSummary(const gltf::Source& s, std::size_t index) {
  const tinygltf::Image& image = s.model.images[index];
  GltfImageSummary out;
  out.name = image.name;
  std::vector<std::byte> fileBytes;
  std::span<const std::byte> bytes = s.embeddedImages[index];
  // tinygltf keeps the uri of external images only; data-URI bytes are in embeddedImages.
  if (image.bufferView >= 0) {
    out.storage = "bufferView " + std::to_string(image.bufferView);
  } else if (!bytes.empty() || image.uri.empty()) {
    out.storage = "data URI";
  } else {
    out.storage = "file '" + image.uri + "'";
    fileBytes = readFile(s.dir / gltf::uriToPath(image.uri));
    bytes = fileBytes;
  }
  out.bytes = bytes.size();
  if (const std::optional<ImageHeader> h = readImageHeader(bytes)) {
    out.format = imageFormatName(h->format);
    out.width = h->width;
    out.height = h->height;
    out.channels = h->channels;
    out.bits = h->bits;
  }
  return out;
}

GltfMaterialSummary materialSummary(const tinygltf::Material& m, const tinygltf::Model& model) {
  GltfMaterialSummary out;
  out.name = m.name;
  out.doubleSided = m.doubleSided;
  auto use = [&](const char* slot, int texture, int texCoord, bool decoded) {
    if (texture < 0) return;
    GltfTextureUse t{slot, texture, -1, texCoord, decoded};
    if (std::size_t(texture) < model.textures.size())
      t.image = model.textures[std::size_t(texture)].source;
    out.textures.push_back(t);
  };
  const auto& pbr = m.pbrMetallicRoughness;
  use("pbrMetallicRoughness.baseColorTexture", pbr.baseColorTexture.index,
      pbr.baseColorTexture.texCoord, true);
  use("normalTexture", m.normalTexture.index, m.normalTexture.texCoord, true);
  use("pbrMetallicRoughness.metallicRoughnessTexture", pbr.metallicRoughnessTexture.index,
      pbr.metallicRoughnessTexture.texCoord, false);
  use("occlusionTexture", m.occlusionTexture.index, m.occlusionTexture.texCoord, false);
  use("emissiveTexture", m.emissiveTexture.index, m.emissiveTexture.texCoord, false);
  return out;
}

GltfPrimitiveSummary primitiveSummary(const tinygltf::Model& model, int mesh, int index) {
  const tinygltf::Primitive& p = model.meshes[std::size_t(mesh)].primitives[std::size_t(index)];
  GltfPrimitiveSummary out;
  out.mesh = mesh;
  out.primitive = index;
  out.mode = modeName(p.mode);
  out.material = p.material;
  for (const auto& [name, accessor] : p.attributes) {
    const tinygltf::Accessor& a = model.accessors[std::size_t(accessor)];
    out.attributes.push_back(
        {name, typeName(a.type), componentTypeName(a.componentType), a.normalized});
    if (name == "POSITION") out.vertices = a.count;
    if (name == "TANGENT") out.hasTangentAttribute = true;
  }
  if (p.indices >= 0) out.indices = model.accessors[std::size_t(p.indices)].count;
  out.triangles = trianglesOf(p.mode, p.indices >= 0 ? out.indices : out.vertices);
  const tinygltf::Material* m = p.material >= 0 && std::size_t(p.material) < model.materials.size()
                                    ? &model.materials[std::size_t(p.material)]
                                    : nullptr;
  if (m && m->normalTexture.index >= 0) {
    const std::string uvs = "TEXCOORD_" + std::to_string(m->normalTexture.texCoord);
    if (!p.attributes.count(uvs)) {
      out.tangents = TangentSource::NoUvs;
    } else {
      out.tangents = out.hasTangentAttribute ? TangentSource::Supplied : TangentSource::Generated;
    }
  }
  return out;
}

GltfExtensionSummary extensionSummary(const std::string& name, const tinygltf::Model& model) {
  GltfExtensionSummary out;
  out.name = name;
  for (const std::string& r : model.extensionsRequired) out.required = out.required || r == name;
  // One table for the loader and this report (gltf/extensions.h).
  if (const gltf::ExtensionInfo* info = gltf::findExtension(name)) {
    out.support = gltf::extensionSupportName(info->support);
    out.note = std::string(info->note);
  } else {
    out.support = "unknown";
    out.note =
        out.required ? "not implemented: the file is refused" : "not known to wrinkle: ignored";
  }
  return out;
}

}  // namespace

const char* tangentSourceName(TangentSource source) {
  static constexpr std::pair<TangentSource, const char*> kNames[] = {
      {TangentSource::None, "none"},
      {TangentSource::Supplied, "supplied"},
      {TangentSource::Generated, "generated"},
      {TangentSource::NoUvs, "none (the normal map's TEXCOORD is missing)"}};
  return enumName<TangentSource>(kNames, source);
}

Result<GltfSummary> summarizeGltf(const fs::path& path) {
  Result<gltf::Source> loaded = gltf::loadSource(path);
  if (!loaded) return loaded.error();
  const gltf::Source& s = *loaded;
  const tinygltf::Model& model = s.model;
  GltfSummary out;
  out.file = s.name;
  out.binary = s.binary;
  out.version = model.asset.version;
  out.minVersion = model.asset.minVersion;
  out.generator = model.asset.generator;
  out.nodes = model.nodes.size();
  out.scenes = model.scenes.size();
  out.scene = model.scenes.empty() ? -1 : model.defaultScene >= 0 ? model.defaultScene : 0;
  out.warnings = s.warnings;

  const std::vector<bool> drawn = drawnMeshes(model, out.scene);
  for (std::size_t i = 0; i < model.materials.size(); ++i) {
    out.materials.push_back(materialSummary(model.materials[i], model));
  }
  for (std::size_t i = 0; i < model.images.size(); ++i) out.images.push_back(imageSummary(s, i));
  for (std::size_t m = 0; m < model.meshes.size(); ++m) {
    GltfMeshSummary mesh{model.meshes[m].name, {}};
    for (std::size_t p = 0; p < model.meshes[m].primitives.size(); ++p) {
      GltfPrimitiveSummary prim = primitiveSummary(model, int(m), int(p));
      prim.drawn = drawn[m];
      if (prim.drawn && prim.material >= 0 && std::size_t(prim.material) < out.materials.size()) {
        // Decoded with the material, even where the primitive then lacks the UVs (import.cpp).
        for (const GltfTextureUse& t : out.materials[std::size_t(prim.material)].textures) {
          if (t.decoded && t.image >= 0 && std::size_t(t.image) < out.images.size()) {
            out.images[std::size_t(t.image)].decodedByRender = true;
          }
        }
      }
      mesh.primitives.push_back(std::move(prim));
    }
    out.meshes.push_back(std::move(mesh));
  }
  for (const tinygltf::Camera& c : model.cameras) {
    GltfCameraSummary cam{c.name, c.type};
    if (c.type == "orthographic") {
      cam.xmag = c.orthographic.xmag;
      cam.ymag = c.orthographic.ymag;
      cam.znear = c.orthographic.znear;
      cam.zfar = c.orthographic.zfar;
    } else {
      cam.yfov = c.perspective.yfov;
      cam.aspectRatio = c.perspective.aspectRatio;
      cam.znear = c.perspective.znear;
      cam.zfar = c.perspective.zfar;
    }
    out.cameras.push_back(cam);
  }
  for (const std::string& name : model.extensionsUsed) {
    out.extensions.push_back(extensionSummary(name, model));
  }
  return out;
}

}  // namespace wrinkle
