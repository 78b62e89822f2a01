// EXT_meshopt_compression: the checks and the decoding of gltf/meshopt.h.
#include "gltf/meshopt.h"

#include <algorithm>
#include <cstdint>
#include <string>

#include <meshoptimizer.h>

namespace wrinkle::gltf {
namespace {

using Json = nlohmann::json;
constexpr const char* kName = "EXT_meshopt_compression";

const Json* extensionOf(const Json& o) {
  auto exts = o.find("extensions");
  if (exts == o.end() || !exts->is_object()) return nullptr;
  auto e = exts->find(kName);
  return e == exts->end() ? nullptr : &*e;
}

bool isIndex(const Json& v) {
  return v.is_number_unsigned() || (v.is_number_integer() && v.get<std::int64_t>() >= 0);
}

// One bufferView's extension object, read after its types have been checked.
struct Compressed {
  std::uint64_t buffer = 0, offset = 0, length = 0, stride = 0, count = 0;
  std::string mode, filter = "NONE";
};

// Types first (every member the extension defines), then the values; "" when it is fine.
std::string read(const Json& e, const std::string& p, Compressed& out) {
  if (!e.is_object()) return p + ": expected an object, got " + std::string(e.type_name());
  for (const char* key : {"buffer", "byteLength", "byteStride", "count", "mode"}) {
    if (!e.contains(key)) return p + ": required property '" + key + "' is missing";
  }
  for (const char* key : {"buffer", "byteOffset", "byteLength", "byteStride", "count"}) {
    if (e.contains(key) && !isIndex(e[key])) {
      return p + "." + key + ": expected a non-negative integer, got " + e[key].dump();
    }
  }
  for (const char* key : {"mode", "filter"}) {
    if (e.contains(key) && !e[key].is_string()) {
      return p + "." + key + ": expected a string, got " + e[key].dump();
    }
  }
  out.buffer = e["buffer"].get<std::uint64_t>();
  out.offset = e.value("byteOffset", std::uint64_t{0});
  out.length = e["byteLength"].get<std::uint64_t>();
  out.stride = e["byteStride"].get<std::uint64_t>();
  out.count = e["count"].get<std::uint64_t>();
  out.mode = e["mode"].get<std::string>();
  out.filter = e.value("filter", std::string("NONE"));
  if (out.mode != "ATTRIBUTES" && out.mode != "TRIANGLES" && out.mode != "INDICES") {
    return p + ".mode: '" + out.mode + "' is not ATTRIBUTES, TRIANGLES or INDICES";
  }
  if (out.filter != "NONE" && out.filter != "OCTAHEDRAL" && out.filter != "QUATERNION" &&
      out.filter != "EXPONENTIAL") {
    return p + ".filter: '" + out.filter + "' is not NONE, OCTAHEDRAL, QUATERNION or EXPONENTIAL";
  }
  return "";
}

// The rules of the extension's README ("For the extension object to be valid..."): they are also
// what meshoptimizer's decoders assert, so nothing reaches them that they would abort on.
std::string checkRules(const Compressed& c, const Json& view, const std::string& p) {
  const std::string stride = std::to_string(c.stride);
  if (view.contains("byteStride") && view["byteStride"].get<std::uint64_t>() != c.stride) {
    return p + ".byteStride: " + stride + " but the bufferView's byteStride is " +
           view["byteStride"].dump();
  }
  if (view["byteLength"].get<std::uint64_t>() != c.stride * c.count) {
    return p + ": byteStride " + stride + " x count " + std::to_string(c.count) +
           " is not the bufferView's byteLength " + view["byteLength"].dump();
  }
  if (c.mode == "ATTRIBUTES" && (c.stride == 0 || c.stride % 4 != 0 || c.stride > 256)) {
    return p + ".byteStride: " + stride + " (ATTRIBUTES needs a multiple of 4, at most 256)";
  }
  if (c.mode != "ATTRIBUTES") {
    if (c.stride != 2 && c.stride != 4) return p + ".byteStride: " + stride + " (indices: 2 or 4)";
    if (c.filter != "NONE") return p + ".filter: " + c.filter + " with mode " + c.mode;
    if (c.mode == "TRIANGLES" && c.count % 3 != 0) {
      return p + ".count: " + std::to_string(c.count) + " is not a whole number of triangles";
    }
  }
  if ((c.filter == "OCTAHEDRAL" && c.stride != 4 && c.stride != 8) ||
      (c.filter == "QUATERNION" && c.stride != 8)) {
    return p + ".byteStride: " + stride + " does not fit filter " + c.filter;
  }
  return "";
}

std::uint64_t bufferLength(const Json& root, std::uint64_t buffer) {
  return root["buffers"][buffer]["byteLength"].get<std::uint64_t>();
}

}  // namespace

std::vector<bool> meshoptPlaceholders(const Json& root, bool glb) {
  std::vector<bool> out;
  auto buffers = root.find("buffers");
  if (buffers == root.end()) return out;
  for (std::size_t i = 0; i < buffers->size(); ++i) {
    const Json& b = (*buffers)[i];
    const Json* e = extensionOf(b);
    const bool marked = e && e->is_object() && e->value("fallback", false) == true;
    out.push_back(marked || (!b.contains("uri") && !(glb && i == 0)));
  }
  return out;
}

std::string checkMeshopt(const Json& root, const std::vector<bool>& placeholders) {
  if (auto buffers = root.find("buffers"); buffers != root.end()) {
    for (std::size_t i = 0; i < buffers->size(); ++i) {
      const Json* e = extensionOf((*buffers)[i]);
      const std::string p = "buffers[" + std::to_string(i) + "].extensions." + kName;
      if (e && !e->is_object()) return p + ": expected an object";
      if (e && e->contains("fallback") && !(*e)["fallback"].is_boolean()) {
        return p + ".fallback: expected true or false, got " + (*e)["fallback"].dump();
      }
    }
  }
  auto views = root.find("bufferViews");
  if (views == root.end()) return "";
  for (std::size_t i = 0; i < views->size(); ++i) {
    const Json& view = (*views)[i];
    const std::string vp = "bufferViews[" + std::to_string(i) + "]";
    const std::uint64_t target = view["buffer"].get<std::uint64_t>();
    const Json* e = extensionOf(view);
    if (!e) {
      if (target < placeholders.size() && placeholders[target]) {
        return vp + ".buffer: buffers[" + std::to_string(target) +
               "] has no data of its own (an EXT_meshopt_compression fallback) but this "
               "bufferView is not compressed";
      }
      continue;
    }
    const std::string p = vp + ".extensions." + kName;
    Compressed c;
    if (std::string error = read(*e, p, c); !error.empty()) return error;
    if (std::string error = checkRules(c, view, p); !error.empty()) return error;
    if (c.buffer >= placeholders.size()) {
      return p + ".buffer: buffer " + std::to_string(c.buffer) + " does not exist (the file has " +
             std::to_string(placeholders.size()) + " buffers)";
    }
    if (placeholders[c.buffer]) {
      return p + ".buffer: buffers[" + std::to_string(c.buffer) +
             "] is a fallback without data; compressed data cannot come from it";
    }
    const std::uint64_t available = bufferLength(root, c.buffer);
    if (c.offset > available || c.length > available - c.offset) {
      return p + ": byteOffset " + std::to_string(c.offset) + " + byteLength " +
             std::to_string(c.length) + " runs past the end of buffers[" +
             std::to_string(c.buffer) + "] (" + std::to_string(available) + " bytes)";
    }
  }
  return "";
}

std::string decodeMeshopt(const Json& root, tinygltf::Model& model) {
  auto views = root.find("bufferViews");
  for (std::size_t i = 0; views != root.end() && i < views->size(); ++i) {
    const Json* e = extensionOf((*views)[i]);
    if (!e) continue;
    const std::string p = "bufferViews[" + std::to_string(i) + "].extensions." + kName;
    Compressed c;
    read(*e, p, c);  // checked by checkMeshopt
    const tinygltf::BufferView& view = model.bufferViews[i];
    const auto& source = model.buffers[std::size_t(c.buffer)].data;
    auto& target = model.buffers[std::size_t(view.buffer)].data;
    if (c.offset + c.length > source.size() || view.byteOffset + view.byteLength > target.size()) {
      return p + ": the data is shorter than its byteLength";
    }
    const unsigned char* in = source.data() + c.offset;
    unsigned char* out = target.data() + view.byteOffset;
    const std::size_t count = std::size_t(c.count), stride = std::size_t(c.stride);
    int result = 0;
    if (c.mode == "ATTRIBUTES") {
      result = meshopt_decodeVertexBuffer(out, count, stride, in, std::size_t(c.length));
    } else if (c.mode == "TRIANGLES") {
      result = meshopt_decodeIndexBuffer(out, count, stride, in, std::size_t(c.length));
    } else {
      result = meshopt_decodeIndexSequence(out, count, stride, in, std::size_t(c.length));
    }
    if (result != 0) {
      return p + ": the compressed data does not decode (" + c.mode + ", " +
             std::to_string(c.length) + " bytes, meshoptimizer error " + std::to_string(result) +
             ")";
    }
    if (c.filter == "OCTAHEDRAL") meshopt_decodeFilterOct(out, count, stride);
    if (c.filter == "QUATERNION") meshopt_decodeFilterQuat(out, count, stride);
    if (c.filter == "EXPONENTIAL") meshopt_decodeFilterExp(out, count, stride);
    model.bufferViews[i].extensions.erase(kName);
  }
  for (auto* list : {&model.extensionsUsed, &model.extensionsRequired}) {
    list->erase(std::remove(list->begin(), list->end(), kName), list->end());
  }
  for (tinygltf::Buffer& b : model.buffers) b.extensions.erase(kName);
  return "";
}

}  // namespace wrinkle::gltf
