// `wrinkle tangents`: a copy of a glTF asset with generated TANGENT accessors (what
// glTF-Transform's `tangents` command does). generateTangents may split vertices, so every
// per-vertex accessor of a processed primitive is rewritten through the new vertex -> old vertex
// map.
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cstring>
#include <deque>
#include <fstream>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "gltf/import.h"
#include "gltf/internal.h"
#include "core/huge_pages.h"
#include "core/temporaries.h"
#include "geometry/tangents.h"
#include "geometry/tangents_internal.h"

namespace wrinkle {
namespace {

namespace fs = std::filesystem;
using gltf::Source;

// tinygltf's GLB without its buffer, in the temporary folder, before the real one is assembled.
constexpr const char* kJsonOnlyName = ".json-only.glb";

// The output's one buffer (a GLB holds one BIN chunk) as pieces written one after another: the
// old buffers and the new arrays where they already are (the generated MeshData), so that nothing
// is copied into one large vector first (a 1M-triangle mesh: ~70 MB of fresh pages and copies).
struct Pieces {
  std::vector<std::pair<const unsigned char*, std::size_t>> parts;
  std::deque<std::vector<unsigned char>> owned;  // pieces that exist only for the output
  std::size_t size = 0;

  void append(const void* bytes, std::size_t n) {
    if (n != 0) parts.emplace_back(static_cast<const unsigned char*>(bytes), n);
    size += n;
  }
  void pad(std::size_t alignment) {
    static const unsigned char zeros[8] = {};
    append(zeros, (alignment - size % alignment) % alignment);
  }
  const unsigned char* keep(std::vector<unsigned char> bytes) {
    owned.push_back(std::move(bytes));
    return owned.back().data();
  }
};

// Appends `bytes` as a new bufferView (4-byte aligned, glTF 2.0 §3.6.2.4) of buffer 0 and an
// accessor on it; returns the accessor index. `bytes` must live until the file is written.
class Appender {
 public:
  Appender(tinygltf::Model& model, Pieces& pieces) : model_(model), pieces_(pieces) {}

  int add(const void* bytes, std::size_t count, std::size_t elementSize, std::size_t stride,
          int componentType, int type, bool normalized, int target) {
    pieces_.pad(4);
    tinygltf::BufferView view;
    view.buffer = 0;
    view.byteOffset = pieces_.size;
    view.byteLength = count * stride;
    view.byteStride = target == TINYGLTF_TARGET_ARRAY_BUFFER && stride != elementSize ? stride : 0;
    view.target = target;
    if (stride == elementSize) {
      pieces_.append(bytes, count * stride);
    } else {
      std::vector<unsigned char> strided(count * stride, 0);
      for (std::size_t i = 0; i < count; ++i) {
        std::memcpy(strided.data() + i * stride,
                    static_cast<const unsigned char*>(bytes) + i * elementSize, elementSize);
      }
      pieces_.append(pieces_.keep(std::move(strided)), count * stride);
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

  Pieces& pieces() { return pieces_; }

  template <class Values>
  int addFloats(const Values& values, int type, bool withBounds = false) {
    using Vec = typename Values::value_type;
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
  Pieces& pieces_;
};

// Every accessor index the model holds, for `visit(int&)`. Extensions that refer to accessors or
// buffer data (compression, GPU instancing) are not rewritten: see keepsEveryView().
template <class Visit>
void visitAccessorRefs(tinygltf::Model& m, Visit&& visit) {
  for (tinygltf::Mesh& mesh : m.meshes)
    for (tinygltf::Primitive& p : mesh.primitives) {
      for (auto& [name, a] : p.attributes) visit(a);
      visit(p.indices);
      for (auto& target : p.targets)
        for (auto& [name, a] : target) visit(a);
    }
  for (tinygltf::Skin& skin : m.skins) visit(skin.inverseBindMatrices);
  for (tinygltf::Animation& animation : m.animations)
    for (tinygltf::AnimationSampler& sampler : animation.samplers) {
      visit(sampler.input);
      visit(sampler.output);
    }
}

// Every bufferView index the model holds.
template <class Visit>
void visitViewRefs(tinygltf::Model& m, Visit&& visit) {
  for (tinygltf::Accessor& a : m.accessors) {
    visit(a.bufferView);
    if (a.sparse.isSparse) {
      visit(a.sparse.indices.bufferView);
      visit(a.sparse.values.bufferView);
    }
  }
  for (tinygltf::Image& image : m.images) visit(image.bufferView);
}

// Keeps the items something refers to, in their order, and renumbers the references.
template <class T, class VisitRefs>
void dropUnreferenced(std::vector<T>& items, VisitRefs&& visitRefs) {
  std::vector<int> newIndex(items.size(), -1);
  auto valid = [&](int i) { return i >= 0 && std::size_t(i) < items.size(); };
  visitRefs([&](int& i) {
    if (valid(i)) newIndex[std::size_t(i)] = 0;
  });
  std::vector<T> kept;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (newIndex[i] < 0) continue;
    newIndex[i] = int(kept.size());
    kept.push_back(std::move(items[i]));
  }
  visitRefs([&](int& i) {
    if (valid(i)) i = newIndex[std::size_t(i)];
  });
  items = std::move(kept);
}

// Files whose extensions point into buffers from places visitAccessorRefs does not see keep
// every old bufferView and accessor as they were.
bool keepsEveryView(const tinygltf::Model& m) {
  for (const std::string& e : m.extensionsUsed)
    if (e == "KHR_draco_mesh_compression" || e == "EXT_meshopt_compression" ||
        e == "EXT_mesh_gpu_instancing")
      return true;
  return false;
}

// The output's one buffer: the bytes of the old bufferViews still referred to (each 4-byte
// aligned: no glTF component is wider, so every accessor keeps its alignment, and a pass over
// its own output lays it out the same), then `added` (the new arrays, whose views
// were numbered from `firstNewView` and laid out from 0). The old buffers move to `keep`: the
// pieces point into them.
// With `wholeBuffers` the old buffers are laid out whole instead, bytes no view covers included.
Pieces layOutBuffer(tinygltf::Model& model, std::size_t firstNewView, Pieces&& added,
                    bool wholeBuffers, std::vector<tinygltf::Buffer>& keep) {
  Pieces pieces;
  std::vector<std::size_t> base;
  for (const tinygltf::Buffer& b : model.buffers) {
    if (!wholeBuffers) break;
    pieces.pad(8);
    base.push_back(pieces.size);
    pieces.append(b.data.data(), b.data.size());
  }
  for (std::size_t i = 0; i < firstNewView; ++i) {
    tinygltf::BufferView& v = model.bufferViews[i];
    if (wholeBuffers) {
      v.byteOffset += base[std::size_t(v.buffer)];
    } else {
      pieces.pad(4);
      const std::size_t at = pieces.size;
      pieces.append(model.buffers[std::size_t(v.buffer)].data.data() + v.byteOffset, v.byteLength);
      v.byteOffset = at;
    }
    v.buffer = 0;
  }
  pieces.pad(4);
  const std::size_t shift = pieces.size;
  for (std::size_t i = firstNewView; i < model.bufferViews.size(); ++i)
    model.bufferViews[i].byteOffset += shift;
  pieces.parts.insert(pieces.parts.end(), added.parts.begin(), added.parts.end());
  pieces.size += added.size;
  for (auto& bytes : added.owned) pieces.owned.push_back(std::move(bytes));  // moving keeps .data()
  keep = std::move(model.buffers);
  model.buffers.assign(1, tinygltf::Buffer{});
  return pieces;
}

// Tangents generated for one primitive, before anything is appended (so that the buffer can be
// sized once).
struct Generated {
  int mesh = 0;
  int primitive = 0;
  MeshData in;
  TangentFrames frames;
  HugeVector<glm::vec3> positions, normals;  // per output vertex: frames.source's
  HugeVector<glm::vec2> uvs;
};

// A per-vertex accessor copied through `sourceVertex`; -1 when it cannot be (a warning says why).
int remapAccessor(Source& s, Appender& out, int accessor, const std::string& usedBy,
                  const HugeVector<std::uint32_t>& sourceVertex, std::size_t vertexCount) {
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
  const unsigned char* kept = out.pieces().keep(std::move(bytes));
  return out.add(kept, sourceVertex.size(), v->elementSize, stride, a.componentType, a.type,
                 a.normalized, TINYGLTF_TARGET_ARRAY_BUFFER);
}

// Reads a primitive with NORMAL and TEXCOORD_0 and generates its tangents; false (and no error)
// when the primitive has nothing to generate from.
Result<bool> generateFor(Source& s, int meshIndex, int primIndex, std::vector<Generated>& out) {
  const tinygltf::Primitive& prim =
      s.model.meshes[std::size_t(meshIndex)].primitives[std::size_t(primIndex)];
  const std::string path = gltf::primitivePath(meshIndex, primIndex);
  if (!prim.attributes.count("NORMAL") || !prim.attributes.count("TEXCOORD_0") ||
      !prim.attributes.count("POSITION")) {
    return false;  // nothing to do: a tangent frame needs normals and UVs
  }
  Result<gltf::PrimitiveRead> read = gltf::readPrimitive(s, meshIndex, primIndex, 0, false);
  if (!read) return read.error();
  Generated g;
  g.mesh = meshIndex;
  g.primitive = primIndex;
  g.in = std::move(read->mesh);
  g.frames = generateTangentFrames(g.in);
  if (g.frames.indices.size() != g.in.indices.size()) {
    return gltf::fail(s, path, "generateTangents changed the number of triangles");
  }
  const std::size_t n = g.frames.source.size();
  g.positions.resize(n);
  g.normals.resize(n);
  g.uvs.resize(n);
  for (std::size_t o = 0; o < n; ++o) {
    const std::uint32_t v = g.frames.source[o];
    g.positions[o] = g.in.positions[v];
    g.normals[o] = g.in.normals[v];
    g.uvs[o] = g.in.uvs[v];
  }
  out.push_back(std::move(g));
  return true;
}

Status addTangents(Source& s, const Generated& g, Appender& out) {
  const int meshIndex = g.mesh, primIndex = g.primitive;
  tinygltf::Primitive& prim =
      s.model.meshes[std::size_t(meshIndex)].primitives[std::size_t(primIndex)];
  const std::string path = gltf::primitivePath(meshIndex, primIndex);
  const MeshData& in = g.in;
  const TangentFrames& result = g.frames;
  // generateTangents keeps the triangles in order, so corner k of the result is corner k of the
  // input: the new vertex at result.indices[k] comes from the old vertex in.indices[k].
  // Only for attributes other than the four written here (and morph targets).
  HugeVector<std::uint32_t> sourceVertex;
  bool others = !prim.targets.empty();
  for (const auto& [name, accessor] : prim.attributes) {
    others |= name != "POSITION" && name != "NORMAL" && name != "TEXCOORD_0" && name != "TANGENT";
  }
  if (others) {
    sourceVertex.assign(result.source.size(), 0);
    for (std::size_t k = 0; k < result.indices.size(); ++k) {
      sourceVertex[result.indices[k]] = in.indices[k];
    }
  }
  std::map<std::string, int> attributes;
  attributes["POSITION"] = out.addFloats(g.positions, TINYGLTF_TYPE_VEC3, true);
  attributes["NORMAL"] = out.addFloats(g.normals, TINYGLTF_TYPE_VEC3);
  attributes["TEXCOORD_0"] = out.addFloats(g.uvs, TINYGLTF_TYPE_VEC2);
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
  if (result.source.size() <= 65536) {
    std::vector<unsigned char> small(result.indices.size() * 2);
    for (std::size_t i = 0; i < result.indices.size(); ++i) {
      const auto index = static_cast<std::uint16_t>(result.indices[i]);
      std::memcpy(&small[2 * i], &index, 2);
    }
    const std::size_t count = result.indices.size();
    prim.indices = out.add(out.pieces().keep(std::move(small)), count, 2, 2,
                           TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, TINYGLTF_TYPE_SCALAR, false,
                           TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
  } else {
    prim.indices = out.add(result.indices.data(), result.indices.size(), 4, 4,
                           TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TYPE_SCALAR, false,
                           TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
  }
  prim.mode = TINYGLTF_MODE_TRIANGLES;  // strips and fans were read as lists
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

// Writes `pieces` one after another; false on a write error.
bool writePieces(std::ofstream& o, const Pieces& pieces) {
  for (const auto& [bytes, n] : pieces.parts) {
    o.write(reinterpret_cast<const char*>(bytes), std::streamsize(n));
  }
  return bool(o);
}

// The file as tinygltf writes it, with buffer 0 made of `pieces`: tinygltf writes the JSON with an
// empty buffer 0 (it would copy a full one into a second vector for a GLB), its byteLength is set
// to the real one, and the bytes are written from where they are. `file` is a .glb, or a .gltf
// whose buffer 0 is the .bin `binFile`.
Status writeOutput(tinygltf::Model& model, const Pieces& pieces, const fs::path& tempDir,
                   const fs::path& file, bool binary, const fs::path& binFile) {
  model.buffers[0].data.clear();
  const fs::path jsonOnly = binary ? tempDir / kJsonOnlyName : file;
  tinygltf::TinyGLTF writer;
  if (!writer.WriteGltfSceneToFile(&model, jsonOnly.string(), false, false, !binary, binary)) {
    return Error{"tinygltf could not write the file"};
  }
  std::ifstream in(jsonOnly, std::ios::binary);
  const std::string written((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  in.close();
  std::size_t jsonBegin = 0, jsonLength = written.size();
  if (binary) {
    std::uint32_t length = 0;
    if (written.size() < 20) return Error{"tinygltf wrote no GLB header"};
    std::memcpy(&length, written.data() + 12, 4);
    if (written.size() < 20 + std::size_t(length)) return Error{"tinygltf wrote a short GLB"};
    jsonBegin = 20;
    jsonLength = length;
  }
  nlohmann::json json;
  try {
    json = nlohmann::json::parse(written.begin() + std::ptrdiff_t(jsonBegin),
                                 written.begin() + std::ptrdiff_t(jsonBegin + jsonLength));
  } catch (const nlohmann::json::exception& e) {
    return Error{std::string("tinygltf wrote JSON that does not parse: ") + e.what()};
  }
  json["buffers"][0]["byteLength"] = pieces.size;
  std::string content = json.dump(binary ? -1 : 2);
  if (binary) {
    while (content.size() % 4 != 0) content += ' ';
  }
  std::ofstream o(file, std::ios::binary | std::ios::trunc);
  if (binary) {
    const std::size_t binPadded = (pieces.size + 3) / 4 * 4;
    auto u32 = [](std::size_t v) { return static_cast<std::uint32_t>(v); };
    const std::size_t total = 12 + 8 + content.size() + (pieces.size ? 8 + binPadded : 0);
    const std::uint32_t header[5] = {0x46546C67u, 2u, u32(total), u32(content.size()),
                                     0x4E4F534Au};
    o.write(reinterpret_cast<const char*>(header), sizeof header);
    o.write(content.data(), std::streamsize(content.size()));
    if (pieces.size) {
      const std::uint32_t chunk[2] = {u32(binPadded), 0x004E4942u};
      o.write(reinterpret_cast<const char*>(chunk), sizeof chunk);
      writePieces(o, pieces);
      const char zeros[4] = {};
      o.write(zeros, std::streamsize(binPadded - pieces.size));
    }
  } else {
    o.write(content.data(), std::streamsize(content.size()));
  }
  o.close();
  if (!o) return Error{"cannot write the file"};
  if (!binary) {
    std::ofstream bin(binFile, std::ios::binary | std::ios::trunc);
    writePieces(bin, pieces);
    bin.close();
    if (!bin) return Error{"cannot write '" + binFile.string() + "'"};
  } else {
    std::error_code ec;
    fs::remove(jsonOnly, ec);
  }
  return {};
}

// Image files stay where they are: their URIs, relative to `inDir`, become relative to `outDir`.
void rebaseImageUris(tinygltf::Model& model, const fs::path& inDir, const fs::path& outDir) {
  for (tinygltf::Image& image : model.images) {
    if (image.uri.empty() || image.uri.rfind("data:", 0) == 0) continue;
    const fs::path file = (inDir / gltf::uriToPath(image.uri)).lexically_normal();
    image.uri = pathToUri(file.lexically_relative(outDir));
  }
}

// Tangents for every primitive that can have them (generateFor says which); a primitive's own
// TANGENT is replaced, with a warning, unless options.keepTangents. Returns how many were kept.
Result<int> generateAll(Source& s, const TangentsExportOptions& options, std::vector<Generated>& generated) {
  tinygltf::Model& model = s.model;
  int kept = 0;
  for (std::size_t m = 0; m < model.meshes.size(); ++m) {
    for (std::size_t p = 0; p < model.meshes[m].primitives.size(); ++p) {
      const std::string path = gltf::primitivePath(int(m), int(p));
      if (model.meshes[m].primitives[p].attributes.count("TANGENT")) {
        if (options.keepTangents) {
          ++kept;
          continue;
        }
        s.warnings.push_back(
            path + ": its own TANGENT is replaced by generated ones (--keep-tangents keeps it)");
      }
      if (Result<bool> r = generateFor(s, int(m), int(p), generated); !r) return r.error();
    }
  }
  return kept;
}

// Written into a fresh hidden folder beside OUT, then renamed into place: the .bin first, so
// the new .gltf never names a missing buffer.
// Each piece is registered, so that SIGINT removes them too (core/temporaries.h).
Status placeOutput(tinygltf::Model& model, const Pieces& pieces, const fs::path& out,
                   const fs::path& outDir, bool binary) {
  std::error_code ec;
  const Temporary folder(temporaryPath(outDir / "tangents"));
  const fs::path& tempDir = folder.path();
  fs::create_directory(tempDir, ec);
  if (ec) return Error{out.string() + ": cannot create a temporary folder: " + ec.message()};
  const std::string binName = out.stem().string() + ".bin";
  model.buffers[0].uri = binary ? "" : pathToUri(binName);
  const fs::path tempOut = tempDir / out.filename();
  const Temporary pieceFiles[] = {Temporary(tempOut), Temporary(tempDir / binName),
                                  Temporary(tempDir / kJsonOnlyName)};
  if (Status st = writeOutput(model, pieces, tempDir, tempOut, binary, tempDir / binName); !st) {
    return Error{out.string() + ": " + st.error().message};
  }
  if (!binary) {
    fs::rename(tempDir / binName, outDir / binName, ec);
    if (ec) return Error{(outDir / binName).string() + ": cannot move into place: " + ec.message()};
  }
  fs::rename(tempOut, out, ec);
  if (ec) return Error{out.string() + ": cannot move into place: " + ec.message()};
  return {};
}

}  // namespace

Status writeGltfWithTangents(const fs::path& in, const fs::path& out,
                             const TangentsExportOptions& options,
                             std::vector<std::string>* warnings, TangentsFailure* failure) {
  if (failure) *failure = TangentsFailure::BadInput;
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
  rebaseImageUris(model, inDir, outAbs);

  std::vector<Generated> generated;
  Result<int> kept = generateAll(s, options, generated);  // primitives whose own TANGENT stays
  if (!kept) return kept.error();
  if (generated.empty() && *kept == 0) {
    return Error{s.name + ": no primitive has both NORMAL and TEXCOORD_0: no tangents to write"};
  }
  // The pieces point into the old buffers and `generated` until the file is written. The new
  // arrays are laid out from 0 while remapAccessor still reads the old views; then what nothing
  // refers to any more (the replaced accessors, their views) goes, and the old views that stay
  // are put before the new arrays.
  Pieces added;
  Appender appender(model, added);
  const std::size_t oldViewCount = model.bufferViews.size();
  for (const Generated& g : generated) {
    if (Status st = addTangents(s, g, appender); !st) return st;
  }
  std::size_t firstNewView = oldViewCount;
  const bool keepAll = keepsEveryView(model);
  if (!keepAll) {
    dropUnreferenced(model.accessors, [&](auto&& visit) { visitAccessorRefs(model, visit); });
    // Every new view is referred to (by its new accessor): only old ones are dropped.
    std::size_t newViews = model.bufferViews.size() - oldViewCount;
    dropUnreferenced(model.bufferViews, [&](auto&& visit) { visitViewRefs(model, visit); });
    firstNewView = model.bufferViews.size() - newViews;
  }
  std::vector<tinygltf::Buffer> oldBuffers;
  Pieces pieces = layOutBuffer(model, firstNewView, std::move(added), keepAll, oldBuffers);
  if (warnings) warnings->insert(warnings->end(), s.warnings.begin(), s.warnings.end());

  if (Status st = placeOutput(model, pieces, out, outDir, binary); !st) {
    if (failure) *failure = TangentsFailure::Write;
    return st;
  }
  return {};
}

}  // namespace wrinkle
