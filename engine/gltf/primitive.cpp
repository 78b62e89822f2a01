// Mesh primitives read from a checked glTF model (gltf/source.cpp): every accessor is
// bounds-checked against its bufferView and buffer, typed against the attribute table of the
// glTF 2.0 specification, and its float values checked finite, before a byte of it is read.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

#include "core/huge_pages.h"
#include "core/memory_budget.h"
#include "gltf/internal.h"

namespace wrinkle {
namespace gltf {
namespace {

const char* componentName(int componentType) {
  static constexpr std::pair<int, const char*> kNames[] = {
      {TINYGLTF_COMPONENT_TYPE_BYTE, "BYTE"},   {TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, "UNSIGNED_BYTE"},
      {TINYGLTF_COMPONENT_TYPE_SHORT, "SHORT"}, {TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, "UNSIGNED_SHORT"},
      {TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, "UNSIGNED_INT"}, {TINYGLTF_COMPONENT_TYPE_FLOAT, "FLOAT"}};
  for (const auto& [code, name] : kNames)
    if (code == componentType) return name;
  return "unknown component type";
}

const char* typeName(int components) {
  switch (components) {
    case 1:
      return "SCALAR";
    case 2:
      return "VEC2";
    case 3:
      return "VEC3";
    case 4:
      return "VEC4";
    case 9:
      return "MAT3";
    case 16:
      return "MAT4";
  }
  return "MAT2";
}

std::string accessorPath(int index) { return "accessors[" + std::to_string(index) + "]"; }

// Component c of element i as a float; normalized integers as glTF 2.0 §3.11 decodes them.
float component(const AccessorView& v, std::size_t i, int c) {
  if (!v.data) return 0.0f;
  const unsigned char* p = v.data + i * v.stride;
  auto load = [&](auto value) {
    std::memcpy(&value, p + std::size_t(c) * sizeof(value), sizeof(value));
    return value;
  };
  const bool n = v.normalized;
  switch (v.componentType) {
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      return load(float{});
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: {
      const float x = load(std::uint8_t{});
      return n ? x / 255.0f : x;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      const float x = load(std::uint16_t{});
      return n ? x / 65535.0f : x;
    }
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
      const float x = load(std::int8_t{});
      return n ? std::max(x / 127.0f, -1.0f) : x;
    }
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
      const float x = load(std::int16_t{});
      return n ? std::max(x / 32767.0f, -1.0f) : x;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
      return static_cast<float>(load(std::uint32_t{}));
  }
  return 0.0f;
}

std::uint32_t indexValue(const AccessorView& v, std::size_t i) {
  if (!v.data) return 0;
  const unsigned char* p = v.data + i * v.stride;
  switch (v.componentType) {
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return *p;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      std::uint16_t x;
      std::memcpy(&x, p, 2);
      return x;
    }
    default: {
      std::uint32_t x;
      std::memcpy(&x, p, 4);
      return x;
    }
  }
}

// The component types an attribute may have: one bit per (componentType, normalized).
constexpr unsigned bit(int componentType, bool normalized) {
  return 1u << unsigned(2 * (componentType - TINYGLTF_COMPONENT_TYPE_BYTE) + (normalized ? 1 : 0));
}
constexpr unsigned kFloat = bit(TINYGLTF_COMPONENT_TYPE_FLOAT, false);
constexpr unsigned kSignedNormalized =
    bit(TINYGLTF_COMPONENT_TYPE_BYTE, true) | bit(TINYGLTF_COMPONENT_TYPE_SHORT, true);
constexpr unsigned kUnsignedNormalized = bit(TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, true) |
                                         bit(TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, true);
constexpr unsigned kAnyEightOrSixteen =
    kSignedNormalized | kUnsignedNormalized | bit(TINYGLTF_COMPONENT_TYPE_BYTE, false) |
    bit(TINYGLTF_COMPONENT_TYPE_SHORT, false) | bit(TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, false) |
    bit(TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, false);

// Which accessor formats an attribute may have: glTF 2.0 §3.7.2.1 (the table of attributes), and
// with KHR_mesh_quantization the table of its README ("Extending Mesh Attributes").
struct Format {
  int components;
  unsigned core;       // bits of `bit()`
  unsigned quantized;  // what KHR_mesh_quantization allows
};
constexpr Format kPosition{3, kFloat, kFloat | kAnyEightOrSixteen};
constexpr Format kNormal{3, kFloat, kFloat | kSignedNormalized};
constexpr Format kTangent{4, kFloat, kFloat | kSignedNormalized};
constexpr Format kTexcoord{2, kFloat | kUnsignedNormalized, kFloat | kAnyEightOrSixteen};

// "VEC3 of FLOAT, normalized BYTE or normalized SHORT" (FLOAT first, as the tables list it).
std::string formatText(int components, unsigned allowed) {
  std::vector<std::string> names;
  for (int type : {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_BYTE,
                   TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_SHORT,
                   TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT}) {
    for (bool normalized : {false, true}) {
      if (!(allowed & bit(type, normalized))) continue;
      names.push_back((normalized ? "normalized " : "") + std::string(componentName(type)));
    }
  }
  std::string text = std::string(typeName(components)) + " of ";
  for (std::size_t i = 0; i < names.size(); ++i) {
    text += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i];
  }
  return text;
}

Result<AccessorView> viewAttribute(const Source& s, const tinygltf::Primitive& prim,
                                   const std::string& semantic, const std::string& path,
                                   const Format& format, std::size_t vertexCount) {
  const std::string p = path + ".attributes." + semantic;
  Result<AccessorView> v = viewAccessor(s, prim.attributes.at(semantic), p);
  if (!v) return v;
  const int accessor = prim.attributes.at(semantic);
  const bool isFloat = v->componentType == TINYGLTF_COMPONENT_TYPE_FLOAT;
  const unsigned allowed = s.meshQuantization ? format.quantized : format.core;
  const bool known = v->componentType >= TINYGLTF_COMPONENT_TYPE_BYTE &&
                     v->componentType <= TINYGLTF_COMPONENT_TYPE_FLOAT;
  if (v->components != format.components ||
      !(known && (allowed & bit(v->componentType, v->normalized)))) {
    std::string why = accessorPath(accessor) + " is " + typeName(v->components) + " of " +
                      componentName(v->componentType) + (v->normalized ? " (normalized)" : "") +
                      "; " + semantic + " must be " + formatText(format.components, allowed);
    if (!s.meshQuantization && known && v->components == format.components &&
        (format.quantized & bit(v->componentType, v->normalized))) {
      why += " (KHR_mesh_quantization would allow it, but the file does not use that extension)";
    } else if (s.meshQuantization) {
      why += " (the types KHR_mesh_quantization allows)";
    }
    return fail(s, p, why);
  }
  if (vertexCount != 0 && v->count != vertexCount) {
    return fail(s, p,
                accessorPath(accessor) + " has " + std::to_string(v->count) +
                    " elements but POSITION has " + std::to_string(vertexCount));
  }
  if (isFloat && v->data) {
    // One pass over the raw floats first (fast); the message's loop only runs when one fails.
    bool allFinite = true;
    for (std::size_t i = 0; i < v->count && allFinite; ++i) {
      const unsigned char* e = v->data + i * v->stride;
      for (int c = 0; c < v->components; ++c) {
        float x;
        std::memcpy(&x, e + 4 * c, 4);
        allFinite &= std::isfinite(x);
      }
    }
    for (std::size_t i = 0; i < v->count && !allFinite; ++i) {
      for (int c = 0; c < v->components; ++c) {
        if (!std::isfinite(component(*v, i, c))) {
          return fail(s, accessorPath(accessor),
                      "element " + std::to_string(i) + " is not finite (" +
                          std::to_string(component(*v, i, c)) + ") (used by " + p + ")");
        }
      }
    }
  }
  return v;
}

// Element i of a float accessor as a glm vector (N components), without the per-component switch.
template <int N>
glm::vec<N, float> floatElement(const AccessorView& v, std::size_t i) {
  glm::vec<N, float> out;
  std::memcpy(&out, v.data + i * v.stride, sizeof out);
  return out;
}

// Copies a VEC<N> attribute (float, or normalized integers) into `out`, on huge pages.
template <int N>
void readVectors(const AccessorView& v, std::vector<glm::vec<N, float>>& out) {
  reserveHuge(out, v.count);
  out.resize(v.count);
  if (v.data && v.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT) {
    if (v.stride == sizeof(glm::vec<N, float>)) {
      std::memcpy(out.data(), v.data, v.count * v.stride);
    } else {
      for (std::size_t i = 0; i < v.count; ++i) out[i] = floatElement<N>(v, i);
    }
    return;
  }
  for (std::size_t i = 0; i < v.count; ++i) {
    for (int c = 0; c < N; ++c) out[i][c] = component(v, i, c);
  }
}

// The accessor's elements as stored (glTF 2.0 §3.6.2): its bufferView, or zeros without one.
Result<AccessorView> viewDense(const Source& s, int index, const std::string& usedBy) {
  const auto& accessors = s.model.accessors;
  if (index < 0 || std::size_t(index) >= accessors.size()) {
    return fail(s, usedBy,
                "accessor " + std::to_string(index) + " does not exist (the file has " +
                    std::to_string(accessors.size()) + " accessors)");
  }
  const tinygltf::Accessor& a = accessors[std::size_t(index)];
  const std::string p = accessorPath(index);
  const std::string by = " (used by " + usedBy + ")";
  AccessorView v;
  v.componentType = a.componentType;
  v.normalized = a.normalized;
  const int componentSize = tinygltf::GetComponentSizeInBytes(std::uint32_t(a.componentType));
  v.components = tinygltf::GetNumComponentsInType(std::uint32_t(a.type));
  if (componentSize <= 0) {
    return fail(s, p + ".componentType",
                "unknown component type " + std::to_string(a.componentType) + by);
  }
  if (v.components <= 0) return fail(s, p + ".type", "unknown type" + by);
  v.elementSize = std::size_t(componentSize) * std::size_t(v.components);
  v.count = a.count;
  if (a.count == 0 || a.count > (std::size_t{1} << 31)) {
    return fail(s, p + ".count", "count " + std::to_string(a.count) + " is out of range" + by);
  }
  if (a.bufferView < 0) {  // all zeros (§3.6.2.1), which the loader allocates: no file bytes back the claim
    if (Status claim = checkMemoryClaim(s.name + ": " + p + ".count " + std::to_string(a.count) + " without a bufferView",
                                        std::uint64_t(a.count) * v.components * sizeof(float));
        !claim)
      return claim.error();
    return v;
  }
  const auto& views = s.model.bufferViews;
  if (std::size_t(a.bufferView) >= views.size()) {
    return fail(s, p + ".bufferView",
                "bufferView " + std::to_string(a.bufferView) + " does not exist (the file has " +
                    std::to_string(views.size()) + " bufferViews)" + by);
  }
  const tinygltf::BufferView& view = views[std::size_t(a.bufferView)];
  const std::string vp = "bufferViews[" + std::to_string(a.bufferView) + "]";
  if (view.buffer < 0 || std::size_t(view.buffer) >= s.model.buffers.size()) {
    return fail(s, vp + ".buffer",
                "buffer " + std::to_string(view.buffer) + " does not exist" + by);
  }
  const auto& data = s.model.buffers[std::size_t(view.buffer)].data;
  if (view.byteOffset > data.size() || view.byteLength > data.size() - view.byteOffset) {
    return fail(s, vp, "runs past the end of buffers[" + std::to_string(view.buffer) + "]" + by);
  }
  v.stride = view.byteStride != 0 ? view.byteStride : v.elementSize;
  if (v.stride < v.elementSize) {
    return fail(s, vp + ".byteStride",
                "byteStride " + std::to_string(v.stride) + " is less than the element size " +
                    std::to_string(v.elementSize) + " of " + p);
  }
  // All sizes are below 2^31 or checked against buffers of at most 1 GiB: no overflow in 64 bits.
  const std::uint64_t needed =
      std::uint64_t(a.byteOffset) + std::uint64_t(v.stride) * (a.count - 1) + v.elementSize;
  if (a.byteOffset > view.byteLength || needed > view.byteLength) {
    return fail(s, p,
                "byteOffset " + std::to_string(a.byteOffset) + " + " + std::to_string(a.count) +
                    " elements of stride " + std::to_string(v.stride) + " need " +
                    std::to_string(needed) + " bytes, but " + vp + " has " +
                    std::to_string(view.byteLength) + by);
  }
  if (a.byteOffset % std::size_t(componentSize) != 0) {
    return fail(s, p + ".byteOffset", "is not a multiple of the component size" + by);
  }
  v.data = data.data() + view.byteOffset + a.byteOffset;
  return v;
}

// A bufferView range of `bytes` bytes from `byteOffset`, for the parts of a sparse accessor.
Result<const unsigned char*> sparseRange(const Source& s, int bufferView, std::size_t byteOffset,
                                         std::size_t bytes, const std::string& p,
                                         const std::string& by) {
  const auto& views = s.model.bufferViews;
  if (bufferView < 0 || std::size_t(bufferView) >= views.size()) {
    return fail(s, p + ".bufferView",
                "bufferView " + std::to_string(bufferView) + " does not exist (the file has " +
                    std::to_string(views.size()) + " bufferViews)" + by);
  }
  const tinygltf::BufferView& view = views[std::size_t(bufferView)];
  const std::string vp = "bufferViews[" + std::to_string(bufferView) + "]";
  if (view.buffer < 0 || std::size_t(view.buffer) >= s.model.buffers.size()) {
    return fail(s, vp + ".buffer",
                "buffer " + std::to_string(view.buffer) + " does not exist" + by);
  }
  const auto& data = s.model.buffers[std::size_t(view.buffer)].data;
  if (view.byteOffset > data.size() || view.byteLength > data.size() - view.byteOffset ||
      byteOffset > view.byteLength || bytes > view.byteLength - byteOffset) {
    return fail(s, p,
                "byteOffset " + std::to_string(byteOffset) + " + " + std::to_string(bytes) +
                    " bytes runs past the end of " + vp + by);
  }
  return data.data() + view.byteOffset + byteOffset;
}

// glTF 2.0 §3.6.2.3: a dense copy of the base elements with the sparse ones substituted; the
// indices must increase strictly and stay below the accessor's count.
Result<AccessorView> applySparse(const Source& s, int index, AccessorView v,
                                 const std::string& usedBy) {
  const tinygltf::Accessor& a = s.model.accessors[std::size_t(index)];
  const std::string p = accessorPath(index) + ".sparse";
  const std::string by = " (used by " + usedBy + ")";
  const std::size_t count = std::size_t(std::max(a.sparse.count, 0));
  if (count == 0 || count > v.count) {
    return fail(s, p + ".count",
                "count " + std::to_string(a.sparse.count) +
                    " is not between 1 and the accessor's " + std::to_string(v.count) + by);
  }
  const int indexType = a.sparse.indices.componentType;
  const std::size_t indexSize = indexType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE    ? 1
                                : indexType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT ? 2
                                : indexType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT   ? 4
                                                                                      : 0;
  if (indexSize == 0) {
    return fail(s, p + ".indices.componentType",
                std::string(componentName(indexType)) +
                    " is not UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT" + by);
  }
  Result<const unsigned char*> indices =
      sparseRange(s, a.sparse.indices.bufferView, std::size_t(a.sparse.indices.byteOffset),
                  count * indexSize, p + ".indices", by);
  if (!indices) return indices.error();
  Result<const unsigned char*> values =
      sparseRange(s, a.sparse.values.bufferView, std::size_t(a.sparse.values.byteOffset),
                  count * v.elementSize, p + ".values", by);
  if (!values) return values.error();
  std::vector<unsigned char>& dense = s.denseAccessors.emplace_back(v.count * v.elementSize);
  for (std::size_t i = 0; v.data && i < v.count; ++i) {
    std::memcpy(&dense[i * v.elementSize], v.data + i * v.stride, v.elementSize);
  }
  const AccessorView indexView{*indices, indexSize, count, indexSize, indexType, 1, false};
  std::uint32_t previous = 0;
  for (std::size_t k = 0; k < count; ++k) {
    const std::uint32_t at = indexValue(indexView, k);
    if (at >= v.count || (k > 0 && at <= previous)) {
      return fail(
          s, p + ".indices",
          "element " + std::to_string(k) + " is " + std::to_string(at) +
              (at >= v.count ? ", past the accessor's " + std::to_string(v.count) + " elements"
                             : ", not above the one before it") +
              by);
    }
    std::memcpy(&dense[at * v.elementSize], *values + k * v.elementSize, v.elementSize);
    previous = at;
  }
  v.data = dense.data();
  v.stride = v.elementSize;
  return v;
}

}  // namespace

Result<AccessorView> viewAccessor(const Source& s, int index, const std::string& usedBy) {
  Result<AccessorView> v = viewDense(s, index, usedBy);
  if (!v || !s.model.accessors[std::size_t(index)].sparse.isSparse) return v;
  return applySparse(s, index, *v, usedBy);
}

namespace {

// The primitive's indices (all of them checked against its n vertices), or 0 .. n-1 without any.
Result<std::vector<std::uint32_t>> readIndices(Source& s, const tinygltf::Primitive& prim,
                                               const std::string& path, std::size_t n) {
  std::vector<std::uint32_t> raw;
  if (prim.indices >= 0) {
    const std::string ip = path + ".indices";
    Result<AccessorView> idx = viewAccessor(s, prim.indices, ip);
    if (!idx) return idx.error();
    if (idx->components != 1 || idx->normalized ||
        (idx->componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
         idx->componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
         idx->componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)) {
      return fail(s, ip,
                  accessorPath(prim.indices) + " is " + typeName(idx->components) + " of " +
                      componentName(idx->componentType) +
                      "; indices must be SCALAR of UNSIGNED_BYTE, SHORT or INT");
    }
    reserveHuge(raw, idx->count);
    raw.resize(idx->count);
    if (idx->data && idx->componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT &&
        idx->stride == 4) {
      std::memcpy(raw.data(), idx->data, 4 * idx->count);
    } else {
      for (std::size_t i = 0; i < idx->count; ++i) raw[i] = indexValue(*idx, i);
    }
    std::uint32_t largest = 0;
    for (std::uint32_t index : raw) largest = std::max(largest, index);
    for (std::size_t i = 0; i < idx->count && largest >= n; ++i) {
      if (raw[i] >= n) {
        return fail(s, ip,
                    "index " + std::to_string(raw[i]) + " (element " + std::to_string(i) + " of " +
                        accessorPath(prim.indices) + ") is out of range: the primitive has " +
                        std::to_string(n) + " vertices");
      }
    }
  } else {
    reserveHuge(raw, n);
    raw.resize(n);
    for (std::size_t i = 0; i < n; ++i) raw[i] = std::uint32_t(i);
  }
  return raw;
}

// "When normals are not specified, client implementations MUST calculate flat normals"
// (glTF 2.0 §3.7.2.1): one vertex per corner, the face normal on each.
MeshData flatShaded(const MeshData& mesh) {
  MeshData flat;
  for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    const glm::vec3 a = mesh.positions[mesh.indices[t]], b = mesh.positions[mesh.indices[t + 1]],
                    c = mesh.positions[mesh.indices[t + 2]];
    glm::vec3 normal = glm::cross(b - a, c - a);
    const float len = glm::length(normal);
    normal = len > 1e-30f ? normal / len : glm::vec3(0, 0, 1);
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t v = mesh.indices[t + std::size_t(k)];
      flat.indices.push_back(std::uint32_t(flat.positions.size()));
      flat.positions.push_back(mesh.positions[v]);
      flat.normals.push_back(normal);
      if (!mesh.uvs.empty()) flat.uvs.push_back(mesh.uvs[v]);
    }
  }
  return flat;
}

}  // namespace

Result<PrimitiveRead> readPrimitive(Source& s, int meshIndex, int primitiveIndex, int uvSet,
                                    bool readTangents) {
  const tinygltf::Primitive& prim =
      s.model.meshes[std::size_t(meshIndex)].primitives[std::size_t(primitiveIndex)];
  const std::string path = primitivePath(meshIndex, primitiveIndex);
  // glTF 2.0 §3.7.2.1: 4 TRIANGLES, 5 TRIANGLE_STRIP, 6 TRIANGLE_FAN.
  if (prim.mode != TINYGLTF_MODE_TRIANGLES && prim.mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
      prim.mode != TINYGLTF_MODE_TRIANGLE_FAN) {
    return fail(s, path + ".mode",
                "mode " + std::to_string(prim.mode) +
                    " (points or lines) is not supported: wrinkle draws "
                    "triangles (modes 4, 5 and 6)");
  }
  if (!prim.attributes.count("POSITION")) return fail(s, path + ".attributes", "no POSITION");
  PrimitiveRead out;
  MeshData& mesh = out.mesh;
  Result<AccessorView> pos = viewAttribute(s, prim, "POSITION", path, kPosition, 0);
  if (!pos) return pos.error();
  const std::size_t n = pos->count;
  readVectors(*pos, mesh.positions);
  out.hadNormals = prim.attributes.count("NORMAL") != 0;
  if (out.hadNormals) {
    Result<AccessorView> nor = viewAttribute(s, prim, "NORMAL", path, kNormal, n);
    if (!nor) return nor.error();
    readVectors(*nor, mesh.normals);
    for (glm::vec3& normal : mesh.normals) {
      const float len = glm::length(normal);
      normal = len > 1e-20f ? normal / len : glm::vec3(0, 0, 1);
    }
  }
  const std::string uvName = "TEXCOORD_" + std::to_string(uvSet);
  if (uvSet >= 0 && prim.attributes.count(uvName)) {
    Result<AccessorView> uv = viewAttribute(s, prim, uvName, path, kTexcoord, n);
    if (!uv) return uv.error();
    readVectors(*uv, mesh.uvs);
  }
  out.hadTangents = readTangents && out.hadNormals && prim.attributes.count("TANGENT");
  if (out.hadTangents) {
    Result<AccessorView> tan = viewAttribute(s, prim, "TANGENT", path, kTangent, n);
    if (!tan) return tan.error();
    mesh.tangents.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      glm::vec3 t{component(*tan, i, 0), component(*tan, i, 1), component(*tan, i, 2)};
      const float len = glm::length(t);
      t = len > 1e-20f ? t / len : glm::vec3(1, 0, 0);
      mesh.tangents[i] = glm::vec4(t, component(*tan, i, 3) < 0.0f ? -1.0f : 1.0f);
    }
  }

  Result<std::vector<std::uint32_t>> indices = readIndices(s, prim, path, n);
  if (!indices) return indices.error();
  std::vector<std::uint32_t> raw = std::move(*indices);
  // Strips and fans as lists, with the vertex order of glTF 2.0 §3.7.2.1 (front faces kept).
  if (prim.mode == TINYGLTF_MODE_TRIANGLES) {
    if (raw.size() % 3 != 0) {
      return fail(
          s, path,
          std::to_string(raw.size()) + " vertices (indices) is not a whole number of triangles");
    }
    mesh.indices = std::move(raw);
  } else {
    for (std::size_t i = 0; i + 2 < raw.size(); ++i) {
      if (prim.mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
        mesh.indices.insert(mesh.indices.end(), {raw[i], raw[i + 1 + i % 2], raw[i + 2 - i % 2]});
      } else {
        mesh.indices.insert(mesh.indices.end(), {raw[i + 1], raw[i + 2], raw[0]});
      }
    }
  }
  if (!out.hadNormals) {
    mesh = flatShaded(mesh);
    s.warnings.push_back(path + ": no NORMAL: flat normals generated (glTF 2.0 3.7.2.1)");
  }
  return out;
}

}  // namespace gltf
}  // namespace wrinkle
