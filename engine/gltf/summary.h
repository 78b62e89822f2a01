// What a glTF file holds, as `wrinkle info` reports it (in the spirit of `gltf-transform
// inspect`): meshes and primitives with their vertex counts and attribute types, materials and the
// textures a render would decode (with their sizes, read from the image headers: nothing is
// decoded), which primitives carry TANGENT and which would have them generated, cameras, and the
// extensions used with what wrinkle does with each. The file is read and checked as loadGltf
// reads it (gltf/internal.h), so a file it refuses gives the same Error here.
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/error.h"

namespace wrinkle {

struct GltfAttributeSummary {
  std::string name;           // "POSITION", "TEXCOORD_0"...
  std::string type;           // "VEC3"...
  std::string componentType;  // "float", "unsigned short"...
  bool normalized = false;
};

enum class TangentSource {
  None,       // no normal map draws this primitive: no tangent stream
  Supplied,   // the file's TANGENT
  Generated,  // wrinkle generates them (MikkTSpace-compatible), the file has no TANGENT
  NoUvs,      // the normal map's TEXCOORD set is missing: drawn without the normal map
};

struct GltfPrimitiveSummary {
  int mesh = 0;
  int primitive = 0;
  std::string mode;           // "triangles", "triangle strip", "lines"...
  std::size_t vertices = 0;   // POSITION's count
  std::size_t indices = 0;    // 0: not indexed
  std::size_t triangles = 0;  // drawn triangles (0 for points and lines)
  int material = -1;          // -1: the default material
  bool hasTangentAttribute = false;
  TangentSource tangents = TangentSource::None;
  bool drawn = false;  // reached from the scene a render draws
  std::vector<GltfAttributeSummary> attributes;
};

struct GltfMeshSummary {
  std::string name;
  std::vector<GltfPrimitiveSummary> primitives;
};

struct GltfTextureUse {
  std::string slot;  // "normalTexture", "pbrMetallicRoughness.baseColorTexture"...
  int texture = -1;
  int image = -1;
  int texCoord = 0;
  bool decoded = false;  // wrinkle draws with it (base colour and normal textures)
};

struct GltfMaterialSummary {
  std::string name;
  bool doubleSided = false;
  std::vector<GltfTextureUse> textures;
};

struct GltfImageSummary {
  std::string name;
  std::string storage;                // "file 'x.png'", "data URI", "bufferView 4"
  std::size_t bytes = 0;              // encoded size; 0 when the file cannot be read
  std::optional<std::string> format;  // "PNG", "JPEG"; none: not a PNG or JPEG header
  int width = 0, height = 0, channels = 0, bits = 0;
  bool decodedByRender = false;  // a drawn primitive's material samples it
};

struct GltfCameraSummary {
  std::string name;
  std::string type;  // "perspective" or "orthographic"
  double yfov = 0, aspectRatio = 0, xmag = 0, ymag = 0, znear = 0, zfar = 0;
};

struct GltfExtensionSummary {
  std::string name;
  bool required = false;
  std::string support;  // "supported", "ignored", "refused", or "unknown" (not in wrinkle's table)
  std::string note;
};

struct GltfSummary {
  std::string file;
  bool binary = false;  // GLB container
  std::string version, minVersion, generator;
  std::size_t nodes = 0, scenes = 0;
  int scene = -1;  // the scene a render draws; -1: none
  std::vector<GltfMeshSummary> meshes;
  std::vector<GltfMaterialSummary> materials;
  std::vector<GltfImageSummary> images;
  std::vector<GltfCameraSummary> cameras;
  std::vector<GltfExtensionSummary> extensions;
  std::vector<std::string> warnings;  // the loader's
};

/// Reads and checks `path` as loadGltf does, and describes it.
Result<GltfSummary> summarizeGltf(const std::filesystem::path& path);

/// "none", "supplied", "generated", "none (normal map's TEXCOORD missing)".
const char* tangentSourceName(TangentSource source);

}  // namespace wrinkle
