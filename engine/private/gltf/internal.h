// Internal to import.cpp and export.cpp: a glTF file parsed by tinygltf and checked
// against what wrinkle relies on, and primitives read from it with every access bounds-checked.
// Not part of the engine's API.
#pragma once

#include <cstddef>
#include <deque>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

// Images are decoded by OpenImageIO (image_data.h), never by tinygltf's stb_image; external image
// files are read by wrinkle itself, only when a material uses them. Defined here so that every
// file including tinygltf sees the same class definitions.
#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#include <tiny_gltf.h>

#include "core/error.h"
#include "scene/mesh_data.h"

namespace wrinkle::gltf {

/// A parsed file. Buffers are checked against their byteLength and the size limit; bufferViews
/// against their buffers; images keep the bytes of data-URI and bufferView images (external
/// image files are read only when a material needs them).
struct Source {
  std::string name;           // file name as messages start with it
  std::filesystem::path dir;  // folder that relative URIs start from
  bool binary = false;        // a GLB container
  tinygltf::Model model;
  std::vector<std::vector<std::byte>> embeddedImages;  // by image index; empty: not embedded
  std::vector<std::string> warnings;
  bool meshQuantization = false;  // KHR_mesh_quantization in extensionsUsed: its attribute types
  // Dense copies of sparse accessors (viewAccessor); a deque, so views into them stay valid.
  mutable std::deque<std::vector<unsigned char>> denseAccessors;
};

/// "<file>: <json path>: <what>".
Error fail(const Source& source, const std::string& jsonPath, const std::string& what);

/// Reads, pre-checks (JSON types, GLB chunks, buffer sizes, required extensions) and parses.
Result<Source> loadSource(const std::filesystem::path& path);

/// Calls `visit` once for every node reachable from `roots`, depth first in file order (a node
/// that two parents name, or a cycle in a malformed file, is visited once).
void forEachNodeOnce(const tinygltf::Model& model, const std::vector<int>& roots,
                     const std::function<void(const tinygltf::Node&)>& visit);

struct PrimitiveRead {
  MeshData mesh;           // indexed triangle list (strips and fans triangulated)
  bool hadNormals = true;  // false: flat normals were generated (and vertices unwelded)
  bool hadTangents = false;
};

/// Reads positions, normals (flat ones generated when absent: glTF 2.0 §3.7.2.1), TEXCOORD_<uvSet>
/// (none when uvSet < 0 or the attribute is absent) and, with readTangents, TANGENT.
Result<PrimitiveRead> readPrimitive(Source& source, int meshIndex, int primitiveIndex, int uvSet,
                                    bool readTangents);

/// The bytes of one accessor's elements, checked: element i lives at data + i * stride.
/// data == nullptr means "all zeros" (an accessor without bufferView, glTF 2.0 §3.6.2.1).
struct AccessorView {
  const unsigned char* data = nullptr;
  std::size_t stride = 0;
  std::size_t count = 0;
  std::size_t elementSize = 0;
  int componentType = 0;
  int components = 0;
  bool normalized = false;
};

/// Checks accessor `index` as referenced from `usedBy` (a JSON path) and returns its view.
Result<AccessorView> viewAccessor(const Source& source, int index, const std::string& usedBy);

/// "meshes[m].primitives[p]".
std::string primitivePath(int meshIndex, int primitiveIndex);

/// Percent-decodes a relative URI into a path (glTF URIs are RFC 3986).
std::filesystem::path uriToPath(const std::string& uri);

}  // namespace wrinkle::gltf
