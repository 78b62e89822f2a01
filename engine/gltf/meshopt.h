// EXT_meshopt_compression for gltf/source.cpp: which buffers are placeholders (fallbacks without
// data of their own), the extension's rules checked on the JSON, and the compressed bufferViews
// decoded with meshoptimizer (Debian's libmeshoptimizer-dev 0.18) into those placeholders.
// Internal to engine/gltf.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "gltf/internal.h"

namespace wrinkle::gltf {

/// Per buffer: true when it holds no data wrinkle reads: marked `"fallback": true`, or without a
/// uri and not the GLB BIN chunk (buffer 0 of a .glb). Its bytes come from decoding instead, so it
/// is never read (a fallback with a uri is not loaded either). `root` has passed the type checks.
std::vector<bool> meshoptPlaceholders(const nlohmann::json& root, bool glb);

/// Checks the types and the rules of every bufferView's EXT_meshopt_compression (extension
/// README, "JSON schema updates" and "Fallback buffers"): "" or "<json path>: <what>".
std::string checkMeshopt(const nlohmann::json& root, const std::vector<bool>& placeholders);

/// Decodes every compressed bufferView of `root` into model.buffers (placeholders must already
/// have their byteLength of zeros), applies its filter, then drops the extension from the model:
/// what remains is an uncompressed file. "" or "<json path>: <what>".
std::string decodeMeshopt(const nlohmann::json& root, tinygltf::Model& model);

}  // namespace wrinkle::gltf
