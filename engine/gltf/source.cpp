// glTF 2.0 files parsed with tinygltf 2.7 (the one file that compiles its implementation), for
// import.cpp and export.cpp. tinygltf parses the JSON and loads buffers; everything
// wrinkle then reads is checked here first (indices, offsets, strides, types, values), because
// tinygltf checks little of it and a malformed file must give an Error, never a crash.
//
// Order of the checks: the raw bytes (GLB container), then the JSON (types of the properties
// wrinkle reads, required extensions, buffer sizes against the real data, bufferView ranges),
// then tinygltf's parse, then per primitive and material as the scene is built.
#define TINYGLTF_IMPLEMENTATION
#include "gltf/internal.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/huge_pages.h"
#include "core/memory_budget.h"
#include "gltf/extensions.h"
#include "gltf/meshopt.h"

namespace wrinkle {
namespace gltf {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

// Refused before allocating: no test asset comes near it, and a corrupt byteLength (4 GiB) must
// not turn into an allocation.
constexpr std::uint64_t kMaxBufferBytes = std::uint64_t{1} << 30;
constexpr std::uint64_t kMaxFileBytes = std::uint64_t{2} << 30;

std::string describe(const Json& value) {
  std::string dumped = value.dump();
  if (dumped.size() > 40) dumped = dumped.substr(0, 37) + "...";
  return std::string(value.type_name()) + " " + dumped;
}

// Type checks for the properties wrinkle reads (glTF 2.0 JSON schema, the subset in use). tinygltf
// reports a wrong type as a missing property or not at all; this says where and what it got.
class JsonCheck {
 public:
  bool failed() const { return !error_.empty(); }
  const std::string& error() const { return error_; }

  void fail(const std::string& path, const std::string& what) {
    if (error_.empty()) error_ = path + ": " + what;
  }
  void failWith(const std::string& message) {
    if (error_.empty()) error_ = message;
  }
  // Returns the member or nullptr; a missing required member is an error.
  const Json* member(const Json& o, const char* key, const std::string& path, bool required) {
    auto it = o.find(key);
    if (it == o.end()) {
      if (required) fail(path, std::string("required property '") + key + "' is missing");
      return nullptr;
    }
    return &*it;
  }
  static bool isIndex(const Json& v) {
    if (v.is_number_unsigned()) return true;
    if (v.is_number_integer()) return v.get<std::int64_t>() >= 0;
    return false;
  }
  void index(const Json& o, const char* key, const std::string& path, bool required = false) {
    const Json* v = member(o, key, path, required);
    if (v && !isIndex(*v))
      fail(path + "." + key, "expected a non-negative integer, got " + describe(*v));
  }
  void number(const Json& o, const char* key, const std::string& path, bool required = false) {
    const Json* v = member(o, key, path, required);
    if (v && !v->is_number()) fail(path + "." + key, "expected a number, got " + describe(*v));
  }
  void boolean(const Json& o, const char* key, const std::string& path) {
    const Json* v = member(o, key, path, false);
    if (v && !v->is_boolean())
      fail(path + "." + key, "expected true or false, got " + describe(*v));
  }
  void string(const Json& o, const char* key, const std::string& path, bool required = false) {
    const Json* v = member(o, key, path, required);
    if (v && !v->is_string()) fail(path + "." + key, "expected a string, got " + describe(*v));
  }
  const Json* object(const Json& o, const char* key, const std::string& path,
                     bool required = false) {
    const Json* v = member(o, key, path, required);
    if (v && !v->is_object()) {
      fail(path + "." + key, "expected an object, got " + describe(*v));
      return nullptr;
    }
    return v;
  }
  // An array whose elements pass `isElement`; `size` 0 means any length.
  template <class Pred>
  const Json* array(const Json& o, const char* key, const std::string& path, std::size_t size,
                    Pred isElement, const char* elementWhat, bool required = false) {
    const Json* v = member(o, key, path, required);
    if (!v) return nullptr;
    const std::string p = path + "." + key;
    if (!v->is_array()) {
      fail(p, "expected an array, got " + describe(*v));
      return nullptr;
    }
    if (size != 0 && v->size() != size) {
      fail(p, "expected " + std::to_string(size) + " elements, got " + std::to_string(v->size()));
      return nullptr;
    }
    for (std::size_t i = 0; i < v->size(); ++i) {
      if (!isElement((*v)[i])) {
        fail(p + "[" + std::to_string(i) + "]",
             std::string("expected ") + elementWhat + ", got " + describe((*v)[i]));
        return nullptr;
      }
    }
    return v;
  }
  void numbers(const Json& o, const char* key, const std::string& path, std::size_t size = 0) {
    array(
        o, key, path, size, [](const Json& e) { return e.is_number(); }, "a number");
  }
  void indices(const Json& o, const char* key, const std::string& path) {
    array(o, key, path, 0, isIndex, "a non-negative integer");
  }
  void textureInfo(const Json& o, const char* key, const std::string& path) {
    if (const Json* t = object(o, key, path)) {
      const std::string p = path + "." + key;
      index(*t, "index", p, true);
      index(*t, "texCoord", p);
      number(*t, "scale", p);
      if (const Json* exts = object(*t, "extensions", p)) {
        const std::string ep = p + ".extensions";
        if (const Json* tt = object(*exts, "KHR_texture_transform", ep)) {
          const std::string tp = ep + ".KHR_texture_transform";
          numbers(*tt, "offset", tp, 2);
          number(*tt, "rotation", tp);
          numbers(*tt, "scale", tp, 2);
          index(*tt, "texCoord", tp);
        }
      }
    }
  }

 private:
  std::string error_;
};

// Checks every element of the top-level array `key` with `each(element, path)`.
template <class Each>
void forEach(JsonCheck& check, const Json& root, const char* key, Each each) {
  const Json* list = check.array(
      root, key, "", 0, [](const Json& e) { return e.is_object(); }, "an object");
  if (!list) return;
  for (std::size_t i = 0; i < list->size() && !check.failed(); ++i) {
    each((*list)[i], std::string(key) + "[" + std::to_string(i) + "]");
  }
}

// The types of the buffer-side objects: buffers, their views and the accessors over them.
void checkDataTypes(JsonCheck& c, const Json& root) {
  forEach(c, root, "buffers", [&](const Json& o, const std::string& p) {
    c.string(o, "uri", p);
    c.index(o, "byteLength", p, true);
  });
  forEach(c, root, "bufferViews", [&](const Json& o, const std::string& p) {
    c.index(o, "buffer", p, true);
    c.index(o, "byteOffset", p);
    c.index(o, "byteLength", p, true);
    c.index(o, "byteStride", p);
    c.index(o, "target", p);
  });
  forEach(c, root, "accessors", [&](const Json& o, const std::string& p) {
    c.index(o, "bufferView", p);
    c.index(o, "byteOffset", p);
    c.index(o, "componentType", p, true);
    c.boolean(o, "normalized", p);
    c.index(o, "count", p, true);
    c.string(o, "type", p, true);
    c.numbers(o, "min", p);
    c.numbers(o, "max", p);
    if (const Json* sparse = c.object(o, "sparse", p)) {
      const std::string sp = p + ".sparse";
      c.index(*sparse, "count", sp, true);
      if (const Json* indices = c.object(*sparse, "indices", sp, true)) {
        c.index(*indices, "bufferView", sp + ".indices", true);
        c.index(*indices, "byteOffset", sp + ".indices");
        c.index(*indices, "componentType", sp + ".indices", true);
      }
      if (const Json* values = c.object(*sparse, "values", sp, true)) {
        c.index(*values, "bufferView", sp + ".values", true);
        c.index(*values, "byteOffset", sp + ".values");
      }
    }
  });
}

// The types of what the scene is made of: meshes, nodes, scenes, materials, textures, images,
// samplers and cameras.
void checkSceneTypes(JsonCheck& c, const Json& root) {
  forEach(c, root, "meshes", [&](const Json& o, const std::string& p) {
    const Json* prims = c.array(
        o, "primitives", p, 0, [](const Json& e) { return e.is_object(); }, "an object", true);
    for (std::size_t i = 0; prims && i < prims->size() && !c.failed(); ++i) {
      const Json& prim = (*prims)[i];
      const std::string pp = p + ".primitives[" + std::to_string(i) + "]";
      if (const Json* attributes = c.object(prim, "attributes", pp, true)) {
        for (const auto& [name, value] : attributes->items()) {
          if (!JsonCheck::isIndex(value)) {
            c.fail(pp + ".attributes." + name,
                   "expected an accessor index, got " + describe(value));
          }
        }
      }
      c.index(prim, "indices", pp);
      c.index(prim, "material", pp);
      c.index(prim, "mode", pp);
    }
  });
  forEach(c, root, "nodes", [&](const Json& o, const std::string& p) {
    c.indices(o, "children", p);
    c.index(o, "mesh", p);
    c.index(o, "camera", p);
    c.numbers(o, "matrix", p, 16);
    c.numbers(o, "rotation", p, 4);
    c.numbers(o, "scale", p, 3);
    c.numbers(o, "translation", p, 3);
  });
  forEach(c, root, "scenes",
          [&](const Json& o, const std::string& p) { c.indices(o, "nodes", p); });
  forEach(c, root, "materials", [&](const Json& o, const std::string& p) {
    if (const Json* pbr = c.object(o, "pbrMetallicRoughness", p)) {
      const std::string pp = p + ".pbrMetallicRoughness";
      c.numbers(*pbr, "baseColorFactor", pp, 4);
      c.textureInfo(*pbr, "baseColorTexture", pp);
    }
    c.textureInfo(o, "normalTexture", p);
    c.boolean(o, "doubleSided", p);
  });
  forEach(c, root, "textures", [&](const Json& o, const std::string& p) {
    c.index(o, "sampler", p);
    c.index(o, "source", p);
  });
  forEach(c, root, "images", [&](const Json& o, const std::string& p) {
    c.string(o, "uri", p);
    c.index(o, "bufferView", p);
    c.string(o, "mimeType", p);
  });
  forEach(c, root, "samplers", [&](const Json& o, const std::string& p) {
    for (const char* key : {"magFilter", "minFilter", "wrapS", "wrapT"}) c.index(o, key, p);
  });
  forEach(c, root, "cameras", [&](const Json& o, const std::string& p) {
    c.string(o, "type", p, true);
    if (const Json* persp = c.object(o, "perspective", p)) {
      for (const char* key : {"yfov", "znear"}) c.number(*persp, key, p + ".perspective", true);
      for (const char* key : {"zfar", "aspectRatio"}) c.number(*persp, key, p + ".perspective");
    }
    if (const Json* ortho = c.object(o, "orthographic", p)) {
      for (const char* key : {"xmag", "ymag", "znear", "zfar"}) {
        c.number(*ortho, key, p + ".orthographic", true);
      }
    }
  });
}

void checkTypes(JsonCheck& c, const Json& root) {
  if (const Json* asset = c.object(root, "asset", "(root)", true)) {
    c.string(*asset, "version", "asset", true);
    c.string(*asset, "minVersion", "asset");
  }
  c.index(root, "scene", "(root)");
  auto isString = [](const Json& e) { return e.is_string(); };
  c.array(root, "extensionsUsed", "(root)", 0, isString, "a string");
  c.array(root, "extensionsRequired", "(root)", 0, isString, "a string");
  checkDataTypes(c, root);
  checkSceneTypes(c, root);
}

std::uint32_t readU32(std::span<const std::byte> bytes, std::size_t at) {
  std::uint32_t v = 0;
  std::memcpy(&v, bytes.data() + at, 4);  // GLB is little-endian, as is every target of wrinkle
  return v;
}

struct Glb {
  std::span<const std::byte> json;
  std::optional<std::span<const std::byte>> bin;
};

// The GLB container (glTF 2.0 §4.4): 12-byte header, a JSON chunk, an optional BIN chunk. Checked
// here because tinygltf 2.7 trusts the chunk lengths.
Result<Glb> parseGlb(std::span<const std::byte> bytes, const std::string& name) {
  auto err = [&](const std::string& what) { return Error{name + ": " + what}; };
  if (bytes.size() < 20) {
    return err("GLB header: file has " + std::to_string(bytes.size()) +
               " bytes, less than a header and one chunk header (20)");
  }
  const std::uint32_t version = readU32(bytes, 4), length = readU32(bytes, 8);
  if (version != 2) return err("GLB header: version " + std::to_string(version) + ", not 2");
  if (length != bytes.size()) {
    return err("GLB header: length " + std::to_string(length) + " but the file has " +
               std::to_string(bytes.size()) + " bytes");
  }
  const std::uint64_t jsonLength = readU32(bytes, 12);
  if (readU32(bytes, 16) != 0x4E4F534Au) return err("GLB chunk 0: type is not JSON");
  if (20 + jsonLength > length) {
    return err("GLB chunk 0 (JSON): chunkLength " + std::to_string(jsonLength) +
               " runs past the end of the file (" + std::to_string(length - 20) +
               " bytes after the chunk header)");
  }
  Glb glb;
  glb.json = bytes.subspan(20, jsonLength);
  std::uint64_t at = 20 + jsonLength;
  at = (at + 3) & ~std::uint64_t{3};
  if (at + 8 <= length) {
    const std::uint64_t binLength = readU32(bytes, at);
    if (readU32(bytes, at + 4) == 0x004E4942u) {
      if (at + 8 + binLength > length) {
        return err("GLB chunk 1 (BIN): chunkLength " + std::to_string(binLength) +
                   " runs past the end of the file (" + std::to_string(length - at - 8) +
                   " bytes after the chunk header)");
      }
      glb.bin = bytes.subspan(at + 8, binLength);
    }
  }
  return glb;
}

// Decoded size of a base64 data URI, without decoding it.
std::optional<std::uint64_t> dataUriSize(const std::string& uri) {
  const std::size_t comma = uri.find(',');
  if (comma == std::string::npos || comma < 7 || uri.compare(comma - 7, 7, ";base64") != 0) {
    return std::nullopt;
  }
  std::uint64_t n = uri.size() - comma - 1;
  std::uint64_t pad = 0;
  for (std::size_t i = uri.size(); i > comma + 1 && uri[i - 1] == '=' && pad < 2; --i) ++pad;
  return n / 4 * 3 - pad + (n % 4 == 0 ? 0 : (n % 4) - 1);
}

// Buffers against the data they claim (before tinygltf allocates or reads them) and bufferViews
// against their buffers.
void checkBuffers(JsonCheck& c, const Json& root, const fs::path& dir, const Glb* glb,
                  const std::vector<bool>& placeholders) {
  std::vector<std::uint64_t> lengths;
  if (auto it = root.find("buffers"); it != root.end()) {
    // All buffers together, before tinygltf allocates or wrinkle reads any of them.
    std::uint64_t claimed = 0;
    for (const Json& buffer : *it)  // saturating: a byteLength may be anything up to 2^64 - 1
      claimed += std::min(buffer["byteLength"].get<std::uint64_t>(), UINT64_MAX - claimed);
    if (Status s = checkMemoryClaim("buffers[*].byteLength (" + std::to_string(it->size()) + " buffers)", claimed); !s) {
      c.failWith(s.error().message);
      return;
    }
    for (std::size_t i = 0; i < it->size() && !c.failed(); ++i) {
      const Json& buffer = (*it)[i];
      const std::string p = "buffers[" + std::to_string(i) + "]";
      const std::uint64_t length = buffer["byteLength"].get<std::uint64_t>();
      lengths.push_back(length);
      if (length > kMaxBufferBytes) {
        c.fail(p + ".byteLength", std::to_string(length) +
                                      " bytes is more than wrinkle's limit of " +
                                      std::to_string(kMaxBufferBytes >> 20) + " MiB");
        return;
      }

      // An EXT_meshopt_compression fallback: filled by decoding, its own data never read.
      if (placeholders[i]) continue;
      std::uint64_t available = 0;
      std::string what;
      auto uriIt = buffer.find("uri");
      if (uriIt == buffer.end()) {
        if (!glb || !glb->bin) {
          c.fail(p, "has no uri and the file has no GLB BIN chunk");
          return;
        }
        available = glb->bin->size();
        what = "the GLB BIN chunk";
      } else {
        const std::string uri = uriIt->get<std::string>();
        if (uri.rfind("data:", 0) == 0) {
          const std::optional<std::uint64_t> size = dataUriSize(uri);
          if (!size) {
            c.fail(p + ".uri", "data URI is not base64");
            return;
          }
          available = *size;
          what = "its data URI";
        } else {
          std::error_code ec;
          const fs::path file = dir / uriToPath(uri);
          available = fs::file_size(file, ec);
          if (ec) {
            c.fail(p + ".uri", "cannot read '" + uri + "': " + ec.message());
            return;
          }
          what = "'" + uri + "'";
        }
      }
      if (available < length) {
        c.fail(p, "byteLength " + std::to_string(length) + " but " + what + " has only " +
                      std::to_string(available) + " bytes (truncated?)");
      }
    }
  }
  if (auto it = root.find("bufferViews"); it != root.end()) {
    for (std::size_t i = 0; i < it->size() && !c.failed(); ++i) {
      const Json& view = (*it)[i];
      const std::string p = "bufferViews[" + std::to_string(i) + "]";
      const std::uint64_t buffer = view["buffer"].get<std::uint64_t>();
      if (buffer >= lengths.size()) {
        c.fail(p + ".buffer", "buffer " + std::to_string(buffer) +
                                  " does not exist (the file has " +
                                  std::to_string(lengths.size()) + " buffers)");
        return;
      }
      const std::uint64_t offset = view.value("byteOffset", std::uint64_t{0});
      const std::uint64_t length = view["byteLength"].get<std::uint64_t>();
      if (offset > lengths[buffer] || length > lengths[buffer] - offset) {
        c.fail(p, "byteOffset " + std::to_string(offset) + " + byteLength " +
                      std::to_string(length) + " runs past the end of buffers[" +
                      std::to_string(buffer) + "] (" + std::to_string(lengths[buffer]) + " bytes)");
      }
    }
  }
  if (auto it = root.find("images"); it != root.end()) {
    const std::size_t views = root.contains("bufferViews") ? root["bufferViews"].size() : 0;
    for (std::size_t i = 0; i < it->size() && !c.failed(); ++i) {
      if (auto v = (*it)[i].find("bufferView");
          v != (*it)[i].end() && v->get<std::uint64_t>() >= views) {
        c.fail("images[" + std::to_string(i) + "].bufferView",
               "bufferView " + v->dump() + " does not exist (the file has " +
                   std::to_string(views) + " bufferViews)");
      }
    }
  }
}

// Why a data URI cannot be a glTF image, or "" when it can. tinygltf decodes base64 data URIs of
// a few MIME types it knows, silently skipping characters outside the alphabet, and takes any
// other data URI for a file name; an empty payload makes it throw. So wrinkle decides first.
std::string dataUriImageProblem(const std::string& uri) {
  const std::size_t comma = uri.find(',');
  if (comma == std::string::npos) return "data URI has no ',' before its data";
  std::string header = uri.substr(5, comma - 5);
  const std::string base64Suffix = ";base64";
  if (header.size() < base64Suffix.size() ||
      header.compare(header.size() - base64Suffix.size(), base64Suffix.size(), base64Suffix) != 0) {
    return "data URI is not base64 ('data:" + header + ",...'; wrinkle reads base64 data URIs)";
  }
  header.resize(header.size() - base64Suffix.size());
  if (header != "image/png" && header != "image/jpeg" && header != "application/octet-stream") {
    return "data URI of type '" + header + "' (glTF images are image/png or image/jpeg)";
  }
  const std::size_t begin = comma + 1, size = uri.size() - begin;
  if (size == 0) return "data URI holds no data";
  std::size_t end = uri.size();  // the data without its '=' padding (at most two)
  while (end > begin && uri[end - 1] == '=' && uri.size() - end < 2) --end;
  for (std::size_t i = begin; i < end; ++i) {
    const char ch = uri[i];
    const bool alphabet = (ch >= 'A' && ch <= 'Z') || (ch >= 'a' && ch <= 'z') ||
                          (ch >= '0' && ch <= '9') || ch == '+' || ch == '/';
    if (!alphabet) {
      return "data URI is not valid base64: character " + std::to_string(i - begin) +
             " of its data is '" + std::string(1, ch) + "'";
    }
  }
  if ((end - begin) % 4 == 1 || (end < uri.size() && size % 4 != 0)) {
    return "data URI is not valid base64: its data has " + std::to_string(size) +
           " characters, which no base64 encoding has";
  }
  return "";
}

// Data URIs of images, before tinygltf decodes them (external files are checked when a material
// uses them).
void checkImageUris(JsonCheck& c, const Json& root) {
  auto it = root.find("images");
  for (std::size_t i = 0; it != root.end() && i < it->size() && !c.failed(); ++i) {
    auto uri = (*it)[i].find("uri");
    if (uri == (*it)[i].end()) continue;
    const std::string text = uri->get<std::string>();
    if (text.rfind("data:", 0) != 0) continue;
    if (const std::string problem = dataUriImageProblem(text); !problem.empty()) {
      c.fail("images[" + std::to_string(i) + "].uri", problem);
    }
  }
}

// Indices into the top-level arrays, checked before tinygltf (which refuses some of them with a
// message that names neither the file nor the element).
void checkReferences(JsonCheck& c, const Json& root) {
  auto size = [&](const char* key) -> std::size_t {
    auto it = root.find(key);
    return it == root.end() ? 0 : it->size();
  };
  auto ref = [&](const Json& value, const std::string& path, const char* collection,
                 const char* what) {
    const std::uint64_t i = value.get<std::uint64_t>();
    if (i >= size(collection)) {
      c.fail(path, std::string(what) + " " + std::to_string(i) + " does not exist (the file has " +
                       std::to_string(size(collection)) + " " + collection + ")");
    }
  };
  auto refMember = [&](const Json& o, const char* key, const std::string& path,
                       const char* collection, const char* what) {
    if (auto it = o.find(key); it != o.end()) ref(*it, path + "." + key, collection, what);
  };
  auto each = [&](const char* key, auto fn) {
    auto it = root.find(key);
    for (std::size_t i = 0; it != root.end() && i < it->size() && !c.failed(); ++i) {
      fn((*it)[i], std::string(key) + "[" + std::to_string(i) + "]");
    }
  };
  each("meshes", [&](const Json& mesh, const std::string& p) {
    const Json& prims = mesh["primitives"];
    for (std::size_t i = 0; i < prims.size() && !c.failed(); ++i) {
      const std::string pp = p + ".primitives[" + std::to_string(i) + "]";
      refMember(prims[i], "indices", pp, "accessors", "accessor");
      refMember(prims[i], "material", pp, "materials", "material");
      for (const auto& [name, value] : prims[i]["attributes"].items()) {
        ref(value, pp + ".attributes." + name, "accessors", "accessor");
      }
    }
  });
  each("accessors", [&](const Json& a, const std::string& p) {
    refMember(a, "bufferView", p, "bufferViews", "bufferView");
  });
  each("nodes", [&](const Json& n, const std::string& p) {
    refMember(n, "mesh", p, "meshes", "mesh");
    refMember(n, "camera", p, "cameras", "camera");
    if (auto it = n.find("children"); it != n.end()) {
      for (std::size_t i = 0; i < it->size(); ++i) {
        ref((*it)[i], p + ".children[" + std::to_string(i) + "]", "nodes", "node");
      }
    }
  });
  each("scenes", [&](const Json& sc, const std::string& p) {
    if (auto it = sc.find("nodes"); it != sc.end()) {
      for (std::size_t i = 0; i < it->size(); ++i) {
        ref((*it)[i], p + ".nodes[" + std::to_string(i) + "]", "nodes", "node");
      }
    }
  });
  each("textures", [&](const Json& t, const std::string& p) {
    refMember(t, "source", p, "images", "image");
    refMember(t, "sampler", p, "samplers", "sampler");
  });
  if (auto it = root.find("scene"); it != root.end()) ref(*it, "scene", "scenes", "scene");
}

// "<major>.<minor>" (the schema's pattern ^[0-9]+\.[0-9]+$) as two numbers; nullopt otherwise.
std::optional<std::pair<unsigned long, unsigned long>> parseVersion(const std::string& text) {
  const std::size_t dot = text.find('.');
  auto digits = [](const std::string& part) {
    return !part.empty() && part.size() <= 9 &&
           std::all_of(part.begin(), part.end(), [](char ch) { return ch >= '0' && ch <= '9'; });
  };
  if (dot == std::string::npos || !digits(text.substr(0, dot)) || !digits(text.substr(dot + 1))) {
    return std::nullopt;
  }
  return std::make_pair(std::stoul(text.substr(0, dot)), std::stoul(text.substr(dot + 1)));
}

// glTF 2.0 §3.2 (asset): a loader refuses a major version it does not know and an asset whose
// minVersion is newer than what it implements (2.0); a newer minor version alone (2.1 without
// minVersion) is promised to be readable as 2.0.
void checkAssetVersion(JsonCheck& c, const Json& root) {
  const Json& asset = root["asset"];
  const std::string version = asset["version"].get<std::string>();
  const auto v = parseVersion(version);
  if (!v) {
    c.fail("asset.version", "'" + version + "' is not a version of the form <major>.<minor>");
    return;
  }
  if (v->first != 2) {
    c.fail("asset.version", "glTF " + version + ": wrinkle reads glTF 2.0 (major version 2) only");
    return;
  }
  if (auto it = asset.find("minVersion"); it != asset.end()) {
    const std::string minVersion = it->get<std::string>();
    const auto m = parseVersion(minVersion);
    if (!m) {
      c.fail("asset.minVersion",
             "'" + minVersion + "' is not a version of the form <major>.<minor>");
    } else if (m->first != 2 || m->second > 0) {
      c.fail("asset.minVersion",
             "the file needs a glTF " + minVersion + " loader; wrinkle implements glTF 2.0");
    }
  }
}

// Required extensions must be ones wrinkle implements (gltf/extensions.h); each used one that it
// does not implement is ignored with one warning line.
void checkExtensions(JsonCheck& c, const Json& root, std::vector<std::string>& warnings) {
  if (auto it = root.find("extensionsRequired"); it != root.end()) {
    for (std::size_t i = 0; i < it->size() && !c.failed(); ++i) {
      const std::string name = (*it)[i].get<std::string>();
      const ExtensionInfo* info = findExtension(name);
      if (info && info->support == ExtensionSupport::Supported) continue;
      c.fail("extensionsRequired[" + std::to_string(i) + "]",
             "extension '" + name + "' is required but wrinkle does not implement it" +
                 (info ? " (" + std::string(info->note) + ")" : ""));
    }
  }
  if (auto it = root.find("extensionsUsed"); it != root.end()) {
    for (const Json& e : *it) {
      const std::string name = e.get<std::string>();
      const ExtensionInfo* info = findExtension(name);
      if (info && info->support == ExtensionSupport::Supported) continue;
      warnings.push_back("extensionsUsed: '" + name + "' is ignored: " +
                         (info ? std::string(info->note) : "wrinkle does not implement it"));
    }
  }
}

// The JSON tinygltf parses: the file's own, except that meshopt placeholder buffers become 4-byte
// data URIs (tinygltf refuses a buffer without uri, and must not load a fallback); they get
// their byteLength back, as zeros, when the file is parsed.
Json withoutPlaceholders(Json root, const std::vector<bool>& placeholders) {
  for (std::size_t i = 0; i < placeholders.size(); ++i) {
    if (!placeholders[i]) continue;
    Json& b = root["buffers"][i];
    b.erase("extensions");
    b["uri"] = "data:application/octet-stream;base64,AAAAAA==";
    b["byteLength"] = 4;
  }
  return root;
}

// A GLB container of `json` and `bin` (glTF 2.0 section 4.4).
std::vector<std::byte> makeGlb(const std::string& json, std::span<const std::byte> bin,
                               bool hasBin) {
  auto put32 = [](std::vector<std::byte>& out, std::uint32_t v) {
    for (int k = 0; k < 4; ++k) out.push_back(std::byte((v >> (8 * k)) & 0xff));
  };
  const std::size_t jsonLength = (json.size() + 3) & ~std::size_t{3};
  const std::size_t binLength = (bin.size() + 3) & ~std::size_t{3};
  const std::size_t total = 12 + 8 + jsonLength + (hasBin ? 8 + binLength : 0);
  std::vector<std::byte> out;
  out.reserve(total);
  put32(out, 0x46546C67u);
  put32(out, 2);
  put32(out, std::uint32_t(total));
  put32(out, std::uint32_t(jsonLength));
  put32(out, 0x4E4F534Au);
  for (char ch : json) out.push_back(std::byte(ch));
  out.resize(20 + jsonLength, std::byte{' '});
  if (hasBin) {
    put32(out, std::uint32_t(binLength));
    put32(out, 0x004E4942u);
    out.insert(out.end(), bin.begin(), bin.end());
    out.resize(total, std::byte{0});
  }
  return out;
}

// tinygltf's own messages end in newlines and name no file; one line, prefixed.
std::string oneLine(std::string text) {
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  std::replace(text.begin(), text.end(), '\n', ';');
  return text;
}

// Keeps the bytes of data-URI and bufferView images (tinygltf calls this for those only, since
// TINYGLTF_NO_EXTERNAL_IMAGE); decoding waits until a material needs the image.
bool keepImageBytes(tinygltf::Image*, const int index, std::string*, std::string*, int, int,
                    const unsigned char* bytes, int size, void* user) {
  auto& store = *static_cast<std::vector<std::vector<std::byte>>*>(user);
  if (index < 0 || size < 0) return false;
  if (store.size() <= std::size_t(index)) store.resize(std::size_t(index) + 1);
  const auto* first = reinterpret_cast<const std::byte*>(bytes);
  store[std::size_t(index)].assign(first, first + size);
  return true;
}

// tinygltf's ReadWholeFile, for external buffers, with the bytes on huge pages: a 1M-triangle
// .bin is ~30 MB, which in fresh 4 KiB pages costs more than the rest of the load.
bool readWholeFile(std::vector<unsigned char>* out, std::string* err, const std::string& path,
                   void*) {
  std::error_code ec;
  const std::uintmax_t size = fs::is_regular_file(path, ec) ? fs::file_size(path, ec) : 0;
  std::FILE* file = ec ? nullptr : std::fopen(path.c_str(), "rb");
  if (!file) {
    if (err) *err += "File open error : " + path + "\n";
    return false;
  }
  out->clear();
  reserveHuge(*out, size);
  out->resize(size);
  const std::size_t done = size ? std::fread(out->data(), 1, size, file) : 0;
  std::fclose(file);
  if (done != size) {
    if (err) *err += "File read error : " + path + "\n";
    return false;
  }
  return true;
}

}  // namespace

Error fail(const Source& source, const std::string& jsonPath, const std::string& what) {
  return Error{source.name + ": " + jsonPath + ": " + what};
}

std::string primitivePath(int meshIndex, int primitiveIndex) {
  return "meshes[" + std::to_string(meshIndex) + "].primitives[" + std::to_string(primitiveIndex) +
         "]";
}

fs::path uriToPath(const std::string& uri) {
  std::string out;
  for (std::size_t i = 0; i < uri.size(); ++i) {
    auto hex = [](char ch) {
      if (ch >= '0' && ch <= '9') return ch - '0';
      if (ch >= 'a' && ch <= 'f') return ch - 'a' + 10;
      if (ch >= 'A' && ch <= 'F') return ch - 'A' + 10;
      return -1;
    };
    if (uri[i] == '%' && i + 2 < uri.size() && hex(uri[i + 1]) >= 0 && hex(uri[i + 2]) >= 0) {
      out += static_cast<char>(hex(uri[i + 1]) * 16 + hex(uri[i + 2]));
      i += 2;
    } else {
      out += uri[i];
    }
  }
  return fs::path(out);
}

namespace {

// The whole file, refused past kMaxFileBytes.
Result<std::vector<std::byte>> readSceneFile(const fs::path& path, const std::string& name) {
  std::error_code ec;
  const std::uint64_t fileSize = fs::file_size(path, ec);
  if (ec) return Error{path.string() + ": cannot read: " + ec.message()};
  if (fileSize > kMaxFileBytes) return Error{name + ": file is larger than 2 GiB"};
  std::vector<std::byte> bytes;
  reserveHuge(bytes, fileSize);
  bytes.resize(fileSize);
  std::ifstream in(path, std::ios::binary);
  if (!in.read(reinterpret_cast<char*>(bytes.data()), std::streamsize(fileSize)))
    return Error{path.string() + ": cannot read the file"};
  return bytes;
}

// Not text at all (an image, a .bin given as the scene): say what it looks like instead of
// quoting the parser's first unexpected byte, which is unprintable.
Status refuseNonText(std::span<const std::byte> bytes, const std::string& name) {
  if (bytes.empty()) return {};
  const auto starts = [&](const char* magic, std::size_t n) {
    return bytes.size() >= n && std::memcmp(bytes.data(), magic, n) == 0;
  };
  const unsigned char c0 = static_cast<unsigned char>(bytes[0]);
  const char* kind = starts("\x89PNG", 4)        ? "it is a PNG image"
                     : starts("\xFF\xD8\xFF", 3) ? "it is a JPEG image"
                     : (c0 < 0x20 && !std::isspace(c0)) || (c0 >= 0x80 && c0 != 0xEF)
                         ? "a binary file"
                         : nullptr;
  if (kind) return Error{name + ": not valid JSON (" + kind + "); give a .gltf or .glb scene"};
  return {};
}

// tinygltf parses the checked (and, for meshopt, rewritten) bytes; images stay encoded, kept in
// source.embeddedImages for the engine's own decoder.
Status loadWithTinygltf(Source& source, const std::vector<std::byte>& bytes) {
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(&keepImageBytes, &source.embeddedImages);
  loader.SetFsCallbacks({&tinygltf::FileExists, &tinygltf::ExpandFilePath, &readWholeFile,
                         &tinygltf::WriteWholeFile, nullptr});
  std::string err, warn;
  const std::string base = source.dir.string();
  const auto* data = reinterpret_cast<const unsigned char*>(bytes.data());
  const bool ok = source.binary
                      ? loader.LoadBinaryFromMemory(&source.model, &err, &warn, data,
                                                    static_cast<unsigned int>(bytes.size()), base)
                      : loader.LoadASCIIFromString(&source.model, &err, &warn,
                                                   reinterpret_cast<const char*>(data),
                                                   static_cast<unsigned int>(bytes.size()), base);
  if (!warn.empty()) source.warnings.push_back("tinygltf: " + oneLine(warn));
  if (!ok) return Error{source.name + ": tinygltf: " + oneLine(err.empty() ? "load failed" : err)};
  return {};
}

}  // namespace

Result<Source> loadSource(const fs::path& path) {
  Source source;
  source.name = path.filename().string();
  source.dir = path.parent_path();

  Result<std::vector<std::byte>> read = readSceneFile(path, source.name);
  if (!read) return read.error();
  std::vector<std::byte> bytes = std::move(*read);
  const std::uint64_t fileSize = bytes.size();

  const bool binary = fileSize >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
  source.binary = binary;
  Glb glb;
  std::span<const std::byte> jsonBytes(bytes);
  if (binary) {
    Result<Glb> parsed = parseGlb(bytes, source.name);
    if (!parsed) return parsed.error();
    glb = parsed.value();
    jsonBytes = glb.json;
  }
  if (!binary)
    if (Status s = refuseNonText(bytes, source.name); !s) return s.error();
  Json root;
  try {
    const auto* first = reinterpret_cast<const char*>(jsonBytes.data());
    root = Json::parse(first, first + jsonBytes.size());
  } catch (const Json::exception& e) {
    return Error{source.name + ": not valid JSON: " + e.what()};
  }
  if (!root.is_object()) return Error{source.name + ": (root): expected a JSON object"};
  JsonCheck check;
  checkTypes(check, root);
  if (!check.failed()) checkAssetVersion(check, root);
  if (!check.failed()) checkExtensions(check, root, source.warnings);
  if (!check.failed()) checkReferences(check, root);
  const std::vector<bool> placeholders =
      check.failed() ? std::vector<bool>{} : meshoptPlaceholders(root, binary);
  if (!check.failed()) {
    checkBuffers(check, root, source.dir, binary ? &glb : nullptr, placeholders);
  }
  if (!check.failed()) {
    if (std::string error = checkMeshopt(root, placeholders); !error.empty()) check.failWith(error);
  }
  if (!check.failed()) checkImageUris(check, root);
  if (check.failed()) return Error{source.name + ": " + check.error()};
  const bool rewrite =
      std::find(placeholders.begin(), placeholders.end(), true) != placeholders.end();
  if (rewrite) {
    const std::string json = withoutPlaceholders(root, placeholders).dump();
    if (binary) {
      bytes = makeGlb(json, glb.bin ? *glb.bin : std::span<const std::byte>{}, glb.bin.has_value());
    } else {
      bytes.assign(reinterpret_cast<const std::byte*>(json.data()),
                   reinterpret_cast<const std::byte*>(json.data() + json.size()));
    }
  }

  if (Status s = loadWithTinygltf(source, bytes); !s) return s.error();
  for (std::size_t i = 0; i < placeholders.size(); ++i) {
    if (!placeholders[i]) continue;
    auto& decoded = source.model.buffers[i].data;
    const std::size_t length = root["buffers"][i]["byteLength"].get<std::size_t>();
    decoded.clear();
    reserveHuge(decoded, length);
    decoded.resize(length);
    source.model.buffers[i].uri.clear();
  }
  if (std::string error = decodeMeshopt(root, source.model); !error.empty()) {
    return Error{source.name + ": " + error};
  }
  source.embeddedImages.resize(source.model.images.size());
  const auto& used = source.model.extensionsUsed;
  source.meshQuantization =
      std::find(used.begin(), used.end(), "KHR_mesh_quantization") != used.end();
  return source;
}

void forEachNodeOnce(const tinygltf::Model& model, const std::vector<int>& roots,
                     const std::function<void(const tinygltf::Node&)>& visit) {
  std::vector<int> stack(roots.rbegin(), roots.rend());
  std::vector<bool> visited(model.nodes.size(), false);
  while (!stack.empty()) {
    const int n = stack.back();
    stack.pop_back();
    if (n < 0 || std::size_t(n) >= model.nodes.size() || visited[std::size_t(n)]) continue;
    visited[std::size_t(n)] = true;
    const tinygltf::Node& node = model.nodes[std::size_t(n)];
    visit(node);
    stack.insert(stack.end(), node.children.rbegin(), node.children.rend());
  }
}

}  // namespace gltf
}  // namespace wrinkle
