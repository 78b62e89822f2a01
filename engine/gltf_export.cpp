// `wrinkle tangents`: a copy of a glTF asset with generated TANGENT accessors (what
// glTF-Transform's `tangents` command does). generateTangents may split vertices, so every
// per-vertex accessor of a processed primitive is rewritten through the new vertex -> old vertex
// map.
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cstring>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "gltf_import.h"
#include "gltf_internal.h"
#include "tangents.h"

namespace wrinkle {
namespace {

namespace fs = std::filesystem;
using gltf::Source;

// Appends `bytes` as a new bufferView (4-byte aligned, glTF 2.0 §3.6.2.4) of buffer 0 and an
// accessor on it; returns the accessor index.
class Appender {
 public:
  explicit Appender(tinygltf::Model& model) : model_(model) {}

  int add(const void* bytes, std::size_t count, std::size_t elementSize, std::size_t stride,
          int componentType, int type, bool normalized, int target) {
    auto& data = model_.buffers[0].data;
    while (data.size() % 4 != 0) data.push_back(0);
    tinygltf::BufferView view;
    view.buffer = 0;
    view.byteOffset = data.size();
    view.byteLength = count * stride;
    view.byteStride = target == TINYGLTF_TARGET_ARRAY_BUFFER && stride != elementSize ? stride : 0;
    view.target = target;
    data.resize(data.size() + count * stride, 0);
    for (std::size_t i = 0; i < count; ++i) {
      std::memcpy(data.data() + view.byteOffset + i * stride,
                  static_cast<const unsigned char*>(bytes) + i * elementSize, elementSize);
    }
    model_.bufferViews.push_back(view);
    tinygltf::Accessor accessor;
    accessor.bufferView = int(model_.bufferViews.size() - 1);
    accessor.componentType = componentType;
    accessor.type = type;
    accessor.count = count;
    accessor.normalized = normalized;
    model_.accessors.push_back(accessor);
    return int(model_.accessors.size() - 1);
  }

  template <class Vec>
  int addFloats(const std::vector<Vec>& values, int type, bool withBounds = false) {
    const int index = add(values.data(), values.size(), sizeof(Vec), sizeof(Vec),
                          TINYGLTF_COMPONENT_TYPE_FLOAT, type, false, TINYGLTF_TARGET_ARRAY_BUFFER);
    if (withBounds) {  // POSITION must have min and max (glTF 2.0 §3.7.2.1)
      Vec lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
      for (const Vec& v : values) {
        lo = glm::min(lo, v);
        hi = glm::max(hi, v);
      }
      auto& a = model_.accessors[std::size_t(index)];
      for (int c = 0; c < Vec::length(); ++c) {
        a.minValues.push_back(lo[c]);
        a.maxValues.push_back(hi[c]);
      }
    }
    return index;
  }

 private:
  tinygltf::Model& model_;
};

// One buffer for everything (a GLB holds one BIN chunk): the old buffers concatenated, 8-byte
// aligned so that every old bufferView keeps its alignment.
void mergeBuffers(tinygltf::Model& model) {
  std::vector<unsigned char> merged;
  std::vector<std::size_t> base;
  for (const tinygltf::Buffer& b : model.buffers) {
    while (merged.size() % 8 != 0) merged.push_back(0);
    base.push_back(merged.size());
    merged.insert(merged.end(), b.data.begin(), b.data.end());
  }
  for (tinygltf::BufferView& v : model.bufferViews) {
    v.byteOffset += base[std::size_t(v.buffer)];
    v.buffer = 0;
  }
  model.buffers.assign(1, tinygltf::Buffer{});
  model.buffers[0].data = std::move(merged);
}

// A per-vertex accessor copied through `sourceVertex`; -1 when it cannot be (a warning says why).
int remapAccessor(Source& s, Appender& out, int accessor, const std::string& usedBy,
                  const std::vector<std::uint32_t>& sourceVertex, std::size_t vertexCount) {
  Result<gltf::AccessorView> v = gltf::viewAccessor(s, accessor, usedBy);
  if (!v || v->count != vertexCount) {
    s.warnings.push_back(usedBy + ": dropped (" +
                         (v ? "its count is not the vertex count" : v.error().message) + ")");
    return -1;
  }
  std::vector<unsigned char> bytes(sourceVertex.size() * v->elementSize, 0);
  if (v->data) {
    for (std::size_t i = 0; i < sourceVertex.size(); ++i) {
      std::memcpy(&bytes[i * v->elementSize], v->data + sourceVertex[i] * v->stride,
                  v->elementSize);
    }
  }
  const tinygltf::Accessor a = s.model.accessors[std::size_t(accessor)];
  const std::size_t stride = (v->elementSize + 3) / 4 * 4;  // vertex attributes: 4-byte aligned
  return out.add(bytes.data(), sourceVertex.size(), v->elementSize, stride, a.componentType, a.type,
                 a.normalized, TINYGLTF_TARGET_ARRAY_BUFFER);
}

Status addTangents(Source& s, int meshIndex, int primIndex, Appender& out, int* processed) {
  tinygltf::Primitive& prim =
      s.model.meshes[std::size_t(meshIndex)].primitives[std::size_t(primIndex)];
  const std::string path = gltf::primitivePath(meshIndex, primIndex);
  if (!prim.attributes.count("NORMAL") || !prim.attributes.count("TEXCOORD_0") ||
      !prim.attributes.count("POSITION")) {
    return {};  // nothing to do: a tangent frame needs normals and UVs
  }
  Result<gltf::PrimitiveRead> read = gltf::readPrimitive(s, meshIndex, primIndex, 0, false);
  if (!read) return read.error();
  const MeshData& in = read->mesh;
  const MeshData result = generateTangents(in);
  if (result.indices.size() != in.indices.size()) {
    return gltf::fail(s, path, "generateTangents changed the number of triangles");
  }
  // generateTangents keeps the triangles in order, so corner k of the result is corner k of the
  // input: the new vertex at result.indices[k] comes from the old vertex in.indices[k].
  std::vector<std::uint32_t> sourceVertex(result.positions.size(), 0);
  for (std::size_t k = 0; k < result.indices.size(); ++k) {
    sourceVertex[result.indices[k]] = in.indices[k];
  }
  std::map<std::string, int> attributes;
  attributes["POSITION"] = out.addFloats(result.positions, TINYGLTF_TYPE_VEC3, true);
  attributes["NORMAL"] = out.addFloats(result.normals, TINYGLTF_TYPE_VEC3);
  attributes["TEXCOORD_0"] = out.addFloats(result.uvs, TINYGLTF_TYPE_VEC2);
  attributes["TANGENT"] = out.addFloats(result.tangents, TINYGLTF_TYPE_VEC4);
  for (const auto& [name, accessor] : prim.attributes) {
    if (attributes.count(name)) continue;
    const int copy = remapAccessor(s, out, accessor, path + ".attributes." + name, sourceVertex,
                                   in.positions.size());
    if (copy >= 0) attributes[name] = copy;
  }
  for (std::size_t t = 0; t < prim.targets.size(); ++t) {  // morph targets are per vertex too
    for (auto& [name, accessor] : prim.targets[t]) {
      const std::string usedBy = path + ".targets[" + std::to_string(t) + "]." + name;
      accessor = remapAccessor(s, out, accessor, usedBy, sourceVertex, in.positions.size());
    }
    for (auto it = prim.targets[t].begin(); it != prim.targets[t].end();) {
      it = it->second < 0 ? prim.targets[t].erase(it) : std::next(it);
    }
  }
  prim.attributes = std::move(attributes);
  if (result.positions.size() <= 65536) {
    std::vector<std::uint16_t> small(result.indices.begin(), result.indices.end());
    prim.indices = out.add(small.data(), small.size(), 2, 2, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
                           TINYGLTF_TYPE_SCALAR, false, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
  } else {
    prim.indices = out.add(result.indices.data(), result.indices.size(), 4, 4,
                           TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TYPE_SCALAR, false,
                           TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
  }
  prim.mode = TINYGLTF_MODE_TRIANGLES;  // strips and fans were read as lists
  ++*processed;
  return {};
}

// RFC 3986 escaping for the characters a relative file path may hold that a URI may not.
std::string pathToUri(const fs::path& path) {
  std::string out;
  for (unsigned char ch : path.generic_string()) {
    if (std::isalnum(ch) || std::strchr("-._~/!$&'()*+,;=:@", ch)) {
      out += char(ch);
    } else {
      static const char* hex = "0123456789ABCDEF";
      out += '%';
      out += hex[ch >> 4];
      out += hex[ch & 15];
    }
  }
  return out;
}

std::string uniqueSuffix() {
  static std::atomic<unsigned> counter{0};
  return std::to_string(::getpid()) + "-" + std::to_string(counter++);
}

}  // namespace

Status writeGltfWithTangents(const fs::path& in, const fs::path& out) {
  std::string ext = out.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext != ".gltf" && ext != ".glb") {
    return Error{out.string() + ": the output must end in .gltf or .glb"};
  }
  const bool binary = ext == ".glb";
  const fs::path outDir = out.parent_path().empty() ? fs::path(".") : out.parent_path();
  std::error_code ec;
  if (!fs::is_directory(outDir, ec)) {
    return Error{out.string() + ": folder '" + outDir.string() + "' does not exist"};
  }
  Result<Source> loaded = gltf::loadSource(in);
  if (!loaded) return loaded.error();
  Source& s = *loaded;
  tinygltf::Model& model = s.model;

  // Image files stay where they are; their URIs are rewritten relative to the new file.
  const fs::path inDir = fs::absolute(s.dir.empty() ? fs::path(".") : s.dir, ec);
  const fs::path outAbs = fs::absolute(outDir, ec);
  for (tinygltf::Image& image : model.images) {
    if (image.uri.empty() || image.uri.rfind("data:", 0) == 0) continue;
    const fs::path file = (inDir / gltf::uriToPath(image.uri)).lexically_normal();
    image.uri = pathToUri(file.lexically_relative(outAbs));
  }

  mergeBuffers(model);
  Appender appender(model);
  int processed = 0;
  for (std::size_t m = 0; m < model.meshes.size(); ++m) {
    for (std::size_t p = 0; p < model.meshes[m].primitives.size(); ++p) {
      if (Status st = addTangents(s, int(m), int(p), appender, &processed); !st) return st;
    }
  }
  if (processed == 0) {
    return Error{s.name + ": no primitive has both NORMAL and TEXCOORD_0: no tangents to write"};
  }

  // Written into a fresh hidden folder beside OUT, then renamed into place: the .bin first, so
  // the new .gltf never names a missing buffer.
  const fs::path tempDir = outDir / (".wrinkle-tangents-" + uniqueSuffix());
  fs::create_directory(tempDir, ec);
  if (ec) return Error{out.string() + ": cannot create a temporary folder: " + ec.message()};
  struct Cleanup {
    fs::path dir;
    ~Cleanup() {
      std::error_code ignored;
      fs::remove_all(dir, ignored);
    }
  } cleanup{tempDir};
  const std::string binName = out.stem().string() + ".bin";
  model.buffers[0].uri = binary ? "" : pathToUri(binName);
  tinygltf::TinyGLTF writer;
  const fs::path tempOut = tempDir / out.filename();
  if (!writer.WriteGltfSceneToFile(&model, tempOut.string(), false, false, !binary, binary)) {
    return Error{out.string() + ": tinygltf could not write the file"};
  }
  if (!binary) {
    fs::rename(tempDir / binName, outDir / binName, ec);
    if (ec) return Error{(outDir / binName).string() + ": cannot move into place: " + ec.message()};
  }
  fs::rename(tempOut, out, ec);
  if (ec) return Error{out.string() + ": cannot move into place: " + ec.message()};
  return {};
}

}  // namespace wrinkle
