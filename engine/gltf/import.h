// glTF 2.0 scenes (tinygltf) as wrinkle Scenes: .gltf with external or data-URI buffers and
// images, and .glb. Every failure is an Error naming the file and the JSON path of the offending
// element ("scene.gltf: meshes[0].primitives[1].indices: ..."), never a crash.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "core/error.h"
#include "scene/scene.h"

namespace wrinkle {

struct GltfLoadOptions {
  float aspect = 1.0f;  // of the target, for the camera
  // Debug switch for tests: ignore the file's TANGENT and generate tangents instead (shows that
  // supplied tangents matter on mirrored UVs).
  bool ignoreSuppliedTangents = false;
  // Debug switch for tests: flip the normal map's green channel (DirectX convention by mistake).
  bool flipNormalMapGreen = false;
  // 8-bit RGB JPEG images (embedded or files) are not decoded here: the scene's ImageData keeps
  // their bytes (ImageData::encoded) and Texture::create decodes them straight into the texture's
  // memory, all at once when the upload is submitted. For a renderer that reads the scene's
  // images only through textures (`wrinkle render`): a 2048^2 map then touches its memory once.
  // A JPEG that does not decode is an Error of the upload (Error::badInput), not of the load.
  bool decodeImagesAtUpload = false;
};

struct GltfLoadReport {
  std::vector<std::string> warnings;  // e.g. an optional extension that is ignored
  int primitives = 0;
  int generatedTangentPrimitives = 0;  // primitives whose tangents wrinkle generated
  int suppliedTangentPrimitives = 0;   // primitives that used the file's TANGENT
  int imagesDecoded = 0;               // images the drawn materials sample, decoded in parallel
  int imagesDeferred = 0;              // left for their textures to decode (decodeImagesAtUpload)
  double imageDecodeWallMs = 0;        // the parallel decode, start to end
  double imageDecodeSumMs = 0;         // each image's decode time, summed (one core's worth)
  double imageDecodeCpuMs = 0;         // the CPU time of those decodes (threadCpuMs), summed
  double imageIoLoadMs = 0;            // loading OpenImageIO before the decode (image_data.h)
};

/// Loads the default scene (or scene 0) of the file: every mesh primitive of every node under the
/// node hierarchy (TRS and matrices, negative determinants), as one SceneObject each with its world
/// matrix; materials (baseColorFactor/Texture, normalTexture with scale and texCoord, doubleSided,
/// sampler wrap and filter modes); the first camera of the scene with its node transform, else a
/// perspective camera framing the scene's bounds. Tangents: TANGENT when present, otherwise
/// generated (tangents.h) only for primitives whose material has a normal map.
Result<Scene> loadGltf(const std::filesystem::path& path, const GltfLoadOptions& options = {},
                       GltfLoadReport* report = nullptr);

struct TangentsExportOptions {
  /// Leave primitives that already have TANGENT as they are (default: regenerate them, with a
  /// warning per primitive).
  bool keepTangents = false;
};

/// Which part of writeGltfWithTangents failed, for the exit code: the input or OUT's name (bad
/// input: a malformed asset, one past the memory budget, no primitive to give tangents), or
/// writing OUT once the asset was read and its tangents made.
enum class TangentsFailure { BadInput, Write };

/// `wrinkle tangents`: writes a copy of the asset with generated TANGENT accessors for every
/// primitive that has NORMAL and TEXCOORD_0 (what glTF-Transform's `tangents` command does).
/// Only what the output refers to is written: the replaced accessors and their bytes go, so a
/// second pass over the output gives a file of the same size. Writes to a temporary name, then
/// renames. `warnings` (when given) receives what was dropped or replaced.
Status writeGltfWithTangents(const std::filesystem::path& in, const std::filesystem::path& out,
                             const TangentsExportOptions& options = {},
                             std::vector<std::string>* warnings = nullptr,
                             TangentsFailure* failure = nullptr);

}  // namespace wrinkle
