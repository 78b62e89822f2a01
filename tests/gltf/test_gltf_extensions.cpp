// The glTF extensions pipelines write, on files built here one accessor at a time: every
// component type KHR_mesh_quantization allows (decoded with the int-to-float table of its README,
// written out again here), the types it does not allow refused with their JSON path, sparse
// accessors, KHR_texture_transform values and texCoord overrides, the extension table's ignored
// and refused extensions, and EXT_meshopt_compression against gltfpack's uncompressed output.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "temp_dir.h"

#include "gltf/extensions.h"
#include "gltf/import.h"
#include "image/image_data.h"
#include "scene/uv_transform.h"

namespace wrinkle {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;
using wrinkle::test::TempDir;

const fs::path kAssets = fs::path(WRINKLE_ASSETS_DIR) / "gltf";
const fs::path kGltfpack = fs::path(WRINKLE_GLTFPACK_DIR) / "node_modules" / "gltfpack" / "cli.js";

constexpr int kByte = 5120, kUByte = 5121, kShort = 5122, kUShort = 5123, kFloat = 5126;

bool contains(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}

std::string base64(const std::vector<std::uint8_t>& data) {
  static const char* digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < data.size(); i += 3) {
    const std::size_t n = std::min<std::size_t>(3, data.size() - i);
    std::uint32_t bits = 0;
    for (std::size_t k = 0; k < 3; ++k) bits = bits << 8 | (k < n ? data[i + k] : 0u);
    for (std::size_t k = 0; k < 4; ++k) {
      out += k <= n ? digits[(bits >> (18 - 6 * k)) & 63] : '=';
    }
  }
  return out;
}

// A 4x4 RGB normal map holding the flat normal (128, 128, 255), as flat.png in `dir`.
void writeFlatPng(const TempDir& dir) {
  ImageData img = ImageData::make(4, 4, 3, PixelType::U8);
  for (int i = 0; i < 16; ++i) {
    img.data<std::uint8_t>()[3 * i] = 128;
    img.data<std::uint8_t>()[3 * i + 1] = 128;
    img.data<std::uint8_t>()[3 * i + 2] = 255;
  }
  Status st = writeImage(dir.path() / "flat.png", img);
  ASSERT_TRUE(st.ok()) << st.error().message;
}

// A one-triangle file whose attributes are added one accessor at a time; every element is padded
// to 4 bytes (KHR_mesh_quantization's alignment rule).
class Builder {
 public:
  Builder() {
    doc_ = {{"asset", {{"version", "2.0"}}},
            {"scene", 0},
            {"scenes", Json::array({{{"nodes", {0}}}})},
            {"nodes", Json::array({{{"mesh", 0}}})},
            {"meshes",
             Json::array({{{"primitives", Json::array({{{"attributes", Json::object()}}})}}})},
            {"accessors", Json::array()},
            {"bufferViews", Json::array()}};
  }
  // Adds an accessor of `values` (3 elements of `components` each) stored as `componentType`.
  int add(const std::string& semantic, int componentType, bool normalized, int components,
          const std::vector<double>& values) {
    const int size = componentType == kFloat ? 4 : componentType >= kShort ? 2 : 1;
    const int stride = (components * size + 3) / 4 * 4;
    const std::size_t offset = bin_.size();
    bin_.resize(offset + std::size_t(3 * stride), 0);
    for (std::size_t i = 0; i < values.size(); ++i) {
      std::uint8_t* at = &bin_[offset + (i / std::size_t(components)) * std::size_t(stride) +
                               (i % std::size_t(components)) * std::size_t(size)];
      const double x = values[i];
      if (componentType == kFloat) {
        const float f = float(x);
        std::memcpy(at, &f, 4);
      } else if (size == 2) {
        const std::uint16_t bits =
            componentType == kShort ? std::uint16_t(std::int16_t(x)) : std::uint16_t(x);
        std::memcpy(at, &bits, 2);
      } else {
        *at = componentType == kByte ? std::uint8_t(std::int8_t(x)) : std::uint8_t(x);
      }
    }
    const int view = int(doc_["bufferViews"].size());
    doc_["bufferViews"].push_back({{"buffer", 0},
                                   {"byteOffset", offset},
                                   {"byteLength", 3 * stride},
                                   {"byteStride", stride}});
    const int accessor = int(doc_["accessors"].size());
    Json a = {{"bufferView", view},
              {"componentType", componentType},
              {"count", 3},
              {"type", components == 2   ? "VEC2"
                       : components == 3 ? "VEC3"
                                         : "VEC4"}};
    if (normalized) a["normalized"] = true;
    if (semantic == "POSITION") {  // min and max are required on POSITION
      std::vector<double> lo(3, 1e300), hi(3, -1e300);
      for (std::size_t i = 0; i < values.size(); ++i) {
        lo[i % 3] = std::min(lo[i % 3], values[i]);
        hi[i % 3] = std::max(hi[i % 3], values[i]);
      }
      a["min"] = lo;
      a["max"] = hi;
    }
    doc_["accessors"].push_back(a);
    if (!semantic.empty()) primitive()["attributes"][semantic] = accessor;
    return accessor;
  }
  void quantized() {
    doc_["extensionsUsed"] = {"KHR_mesh_quantization"};
    doc_["extensionsRequired"] = {"KHR_mesh_quantization"};
  }
  Json& doc() { return doc_; }
  Json& primitive() { return doc_["meshes"][0]["primitives"][0]; }
  std::vector<std::uint8_t>& bin() { return bin_; }

  fs::path write(const TempDir& dir, const std::string& name = "built.gltf") {
    Json doc = doc_;
    std::vector<std::uint8_t> bin = bin_;
    bin.resize((bin.size() + 3) / 4 * 4, 0);
    doc["buffers"] =
        Json::array({{{"byteLength", bin.size()},
                      {"uri", "data:application/octet-stream;base64," + base64(bin)}}});
    const fs::path path = dir.path() / name;
    std::ofstream(path) << doc.dump(1);
    return path;
  }

 private:
  Json doc_;
  std::vector<std::uint8_t> bin_;
};

// The int-to-float table of KHR_mesh_quantization ("Decoding Quantized Data"), or the plain value.
double decoded(int componentType, bool normalized, double c) {
  if (!normalized) return c;
  switch (componentType) {
    case kByte:
      return std::max(c / 127.0, -1.0);
    case kUByte:
      return c / 255.0;
    case kShort:
      return std::max(c / 32767.0, -1.0);
    case kUShort:
      return c / 65535.0;
  }
  return c;
}

const std::vector<double> kRawPositions = {0, 0, 0, 100, 0, 0, 0, 100, 0};

struct TypeCase {
  int componentType;
  bool normalized;
};

// The types of the README's table ("Extending Mesh Attributes").
const TypeCase kPositionTypes[] = {{kFloat, false}, {kByte, false},   {kByte, true},
                                   {kUByte, false}, {kUByte, true},   {kShort, false},
                                   {kShort, true},  {kUShort, false}, {kUShort, true}};
const TypeCase kNormalTypes[] = {{kFloat, false}, {kByte, true}, {kShort, true}};
const TypeCase (&kTexcoordTypes)[9] = kPositionTypes;

TEST(GltfQuantization, EveryAllowedPositionTypeDecodes) {
  for (const TypeCase& t : kPositionTypes) {
    SCOPED_TRACE(std::to_string(t.componentType) + (t.normalized ? " normalized" : ""));
    // Values that fit every type: 0..100 signed, and -100 for the signed types.
    const bool isSigned = t.componentType == kByte || t.componentType == kShort;
    const std::vector<double> raw = {0, 0, isSigned ? -100.0 : 0.0, 100, 0, 0, 0, 100, 0};
    Builder b;
    b.quantized();
    b.add("POSITION", t.componentType, t.normalized, 3, raw);
    TempDir dir;
    Result<Scene> scene = loadGltf(b.write(dir));
    ASSERT_TRUE(scene.ok()) << scene.error().message;
    const MeshData& m = scene->objects.at(0).mesh;
    // No NORMAL: flat normals unweld the triangle, in index order 0, 1, 2.
    ASSERT_EQ(m.positions.size(), 3u);
    for (int i = 0; i < 9; ++i) {
      EXPECT_NEAR(m.positions[std::size_t(i / 3)][i % 3],
                  decoded(t.componentType, t.normalized, raw[std::size_t(i)]), 1e-6)
          << "component " << i;
    }
  }
}

TEST(GltfQuantization, EveryAllowedNormalAndTangentTypeDecodesAndIsRenormalized) {
  for (const TypeCase& t : kNormalTypes) {
    SCOPED_TRACE(std::to_string(t.componentType) + (t.normalized ? " normalized" : ""));
    const double one = t.componentType == kByte ? 127 : t.componentType == kShort ? 32767 : 1;
    // Directions whose quantized lengths are not 1: (0.6, 0, 0.8) rounds off unit length.
    const std::vector<double> normals = {
        std::round(0.6 * one), 0, std::round(0.8 * one), 0, 0, one, 0, -one, 0};
    const std::vector<double> tangents = {one, 0, 0, one, 0, one, 0, -one, one, 0, 0, one};
    Builder b;
    b.quantized();
    b.add("POSITION", kFloat, false, 3, kRawPositions);
    b.add("NORMAL", t.componentType, t.normalized, 3, normals);
    b.add("TANGENT", t.componentType, t.normalized, 4, tangents);
    b.add("TEXCOORD_0", kFloat, false, 2, {0, 0, 1, 0, 0, 1});
    b.doc()["materials"] = {{{"normalTexture", {{"index", 0}}}}};
    b.doc()["textures"] = {{{"source", 0}}};
    b.doc()["images"] = {{{"uri", "flat.png"}}};
    b.primitive()["material"] = 0;
    TempDir dir;
    writeFlatPng(dir);
    GltfLoadReport report;
    Result<Scene> scene = loadGltf(b.write(dir), {}, &report);
    ASSERT_TRUE(scene.ok()) << scene.error().message;
    EXPECT_EQ(report.suppliedTangentPrimitives, 1);
    const MeshData& m = scene->objects.at(0).mesh;
    ASSERT_EQ(m.normals.size(), 3u);
    ASSERT_EQ(m.tangents.size(), 3u);
    for (std::size_t i = 0; i < 3; ++i) {
      glm::dvec3 expected;
      for (int c = 0; c < 3; ++c) {
        expected[c] = decoded(t.componentType, t.normalized, normals[3 * i + std::size_t(c)]);
      }
      expected = glm::normalize(expected);
      EXPECT_NEAR(glm::length(m.normals[i]), 1.0, 1e-6) << "normal " << i;
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(m.normals[i][c], expected[c], 1e-6) << i;
      EXPECT_NEAR(glm::length(glm::vec3(m.tangents[i])), 1.0, 1e-6) << "tangent " << i;
      EXPECT_EQ(m.tangents[i].w, i == 1 ? -1.0f : 1.0f);  // the sign of w, renormalized to +-1
    }
  }
}

TEST(GltfQuantization, EveryAllowedTexcoordTypeDecodes) {
  for (const TypeCase& t : kTexcoordTypes) {
    SCOPED_TRACE(std::to_string(t.componentType) + (t.normalized ? " normalized" : ""));
    const bool isSigned = t.componentType == kByte || t.componentType == kShort;
    const std::vector<double> raw = {0, isSigned ? -3.0 : 3.0, 100, 0, 7, 100};
    Builder b;
    b.quantized();
    b.add("POSITION", kFloat, false, 3, kRawPositions);
    b.add("NORMAL", kFloat, false, 3, {0, 0, 1, 0, 0, 1, 0, 0, 1});
    b.add("TEXCOORD_0", t.componentType, t.normalized, 2, raw);
    TempDir dir;
    Result<Scene> scene = loadGltf(b.write(dir));
    ASSERT_TRUE(scene.ok()) << scene.error().message;
    const MeshData& m = scene->objects.at(0).mesh;  // no material: TEXCOORD_0 is read
    ASSERT_EQ(m.uvs.size(), 3u);
    for (int i = 0; i < 6; ++i) {
      EXPECT_NEAR(m.uvs[std::size_t(i / 2)][i % 2],
                  decoded(t.componentType, t.normalized, raw[std::size_t(i)]), 1e-6);
    }
  }
}

struct Refusal {
  const char* semantic;
  int componentType;
  bool normalized;
  int components;
  bool quantized;    // KHR_mesh_quantization used
  const char* hint;  // a fragment the message must hold
};

TEST(GltfQuantization, TypesTheTablesDoNotAllowAreRefusedWithTheirPath) {
  const Refusal cases[] = {
      {"NORMAL", kUByte, true, 3, true, "normalized BYTE or normalized SHORT"},
      {"NORMAL", kShort, false, 3, true, "KHR_mesh_quantization allows"},
      {"TANGENT", kUShort, true, 4, true, "normalized BYTE or normalized SHORT"},
      {"POSITION", 5125, false, 3, true, "UNSIGNED_INT"},
      {"TEXCOORD_0", 5125, false, 2, true, "UNSIGNED_INT"},
      // Allowed by the extension only: refused when the file does not use it.
      {"POSITION", kUShort, false, 3, false, "the file does not use that extension"},
      {"NORMAL", kByte, true, 3, false, "the file does not use that extension"},
      {"TEXCOORD_0", kShort, false, 2, false, "the file does not use that extension"},
  };
  for (const Refusal& r : cases) {
    SCOPED_TRACE(std::string(r.semantic) + " " + std::to_string(r.componentType));
    Builder b;
    if (r.quantized) b.quantized();
    const std::string semantic = r.semantic;
    if (semantic != "POSITION") b.add("POSITION", kFloat, false, 3, kRawPositions);
    if (semantic == "TANGENT") {
      b.add("NORMAL", kFloat, false, 3, {0, 0, 1, 0, 0, 1, 0, 0, 1});
      b.add("TEXCOORD_0", kFloat, false, 2, {0, 0, 1, 0, 0, 1});
    }
    std::vector<double> values(std::size_t(3 * r.components), 1.0);
    if (r.componentType == 5125) {
      // UNSIGNED_INT elements by hand: the builder writes 8/16-bit and float only.
      b.add(semantic, kFloat, false, r.components, values);
      b.doc()["accessors"].back()["componentType"] = 5125;
    } else {
      b.add(semantic, r.componentType, r.normalized, r.components, values);
    }
    if (semantic == "TANGENT") {
      b.doc()["materials"] = {{{"normalTexture", {{"index", 0}}}}};
      b.doc()["textures"] = {{{"source", 0}}};
      b.doc()["images"] = {{{"uri", "flat.png"}}};
      b.primitive()["material"] = 0;
    }
    TempDir dir;
    writeFlatPng(dir);
    Result<Scene> scene = loadGltf(b.write(dir, "refused.gltf"));
    ASSERT_FALSE(scene.ok());
    const std::string& m = scene.error().message;
    std::printf("[ message  ] %s\n", m.c_str());
    EXPECT_EQ(m.rfind("refused.gltf: meshes[0].primitives[0].attributes." + semantic + ": ", 0), 0u)
        << m;
    EXPECT_TRUE(contains(m, r.hint)) << m;
  }
}

TEST(GltfSparse, SparseValuesReplaceTheirElementsWithAndWithoutABufferView) {
  for (bool withBase : {true, false}) {
    SCOPED_TRACE(withBase ? "over a bufferView" : "over zeros");
    Builder b;
    const int position = b.add("POSITION", kFloat, false, 3, kRawPositions);
    // Sparse part: element 2 becomes (5, 6, 7); indices as UNSIGNED_SHORT (padded), then values.
    const std::size_t at = b.bin().size();
    b.bin().resize(at + 4 + 12, 0);
    const std::uint16_t index = 2;
    const float values[3] = {5, 6, 7};
    std::memcpy(&b.bin()[at], &index, 2);
    std::memcpy(&b.bin()[at + 4], values, 12);
    Json& views = b.doc()["bufferViews"];
    views.push_back({{"buffer", 0}, {"byteOffset", at}, {"byteLength", 2}});
    views.push_back({{"buffer", 0}, {"byteOffset", at + 4}, {"byteLength", 12}});
    Json& a = b.doc()["accessors"][std::size_t(position)];
    a["sparse"] = {{"count", 1},
                   {"indices", {{"bufferView", 1}, {"componentType", kUShort}}},
                   {"values", {{"bufferView", 2}}}};
    a["max"] = {100, 100, 7};
    if (!withBase) {
      a.erase("bufferView");
      a["min"] = {0, 0, 0};
    }
    TempDir dir;
    Result<Scene> scene = loadGltf(b.write(dir));
    ASSERT_TRUE(scene.ok()) << scene.error().message;
    const MeshData& m = scene->objects.at(0).mesh;
    ASSERT_EQ(m.positions.size(), 3u);
    EXPECT_EQ(m.positions[0], glm::vec3(0, 0, 0));
    EXPECT_EQ(m.positions[1], withBase ? glm::vec3(100, 0, 0) : glm::vec3(0, 0, 0));
    EXPECT_EQ(m.positions[2], glm::vec3(5, 6, 7));
  }
}

TEST(GltfSparse, AnIndexPastTheCountIsRefusedWithItsPath) {
  Builder b;
  b.add("POSITION", kFloat, false, 3, kRawPositions);
  const std::size_t at = b.bin().size();
  b.bin().resize(at + 16, 0);
  const std::uint16_t index = 3;  // the accessor has 3 elements
  std::memcpy(&b.bin()[at], &index, 2);
  b.doc()["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", at}, {"byteLength", 2}});
  b.doc()["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", at + 4}, {"byteLength", 12}});
  b.doc()["accessors"][0]["sparse"] = {{"count", 1},
                                       {"indices", {{"bufferView", 1}, {"componentType", kUShort}}},
                                       {"values", {{"bufferView", 2}}}};
  TempDir dir;
  Result<Scene> scene = loadGltf(b.write(dir, "sparse.gltf"));
  ASSERT_FALSE(scene.ok());
  EXPECT_TRUE(
      contains(scene.error().message, "sparse.gltf: accessors[0].sparse.indices: element 0"))
      << scene.error().message;
}

// A file with a normal map and a base colour texture over TEXCOORD_0 and TEXCOORD_1.
Builder texturedTriangle() {
  Builder b;
  b.add("POSITION", kFloat, false, 3, kRawPositions);
  b.add("NORMAL", kFloat, false, 3, {0, 0, 1, 0, 0, 1, 0, 0, 1});
  b.add("TEXCOORD_0", kFloat, false, 2, {0, 0, 1, 0, 0, 1});
  b.add("TEXCOORD_1", kFloat, false, 2, {0.5, 0.5, 0.75, 0.5, 0.5, 0.75});
  b.doc()["textures"] = {{{"source", 0}}};
  b.doc()["images"] = {{{"uri", "flat.png"}}};
  b.primitive()["material"] = 0;
  return b;
}

TEST(GltfTextureTransform, ValuesReachTheMaterialAndTexCoordOverridesTheSet) {
  Builder b = texturedTriangle();
  const Json transform = {
      {"offset", {0.25, -0.5}}, {"rotation", 0.5}, {"scale", {2, -3}}, {"texCoord", 1}};
  Json material = Json::object();
  material["normalTexture"]["index"] = 0;
  material["normalTexture"]["extensions"]["KHR_texture_transform"] = transform;
  Json& base = material["pbrMetallicRoughness"]["baseColorTexture"];
  base["index"] = 0;
  base["texCoord"] = 1;
  base["extensions"]["KHR_texture_transform"]["offset"] = {0.125, 0};
  b.doc()["materials"] = Json::array({material});
  b.doc()["extensionsUsed"] = {"KHR_texture_transform"};
  TempDir dir;
  writeFlatPng(dir);
  GltfLoadReport report;
  Result<Scene> scene = loadGltf(b.write(dir), {}, &report);
  ASSERT_TRUE(scene.ok()) << scene.error().message;
  const SceneObject& o = scene->objects.at(0);
  EXPECT_EQ(o.material.normalUv.offset, glm::vec2(0.25f, -0.5f));
  EXPECT_EQ(o.material.normalUv.rotation, 0.5f);
  EXPECT_EQ(o.material.normalUv.scale, glm::vec2(2.0f, -3.0f));
  EXPECT_EQ(o.material.baseColorUv.offset, glm::vec2(0.125f, 0.0f));
  EXPECT_TRUE(o.material.baseColorUv.scale == glm::vec2(1.0f));
  // The normal map's texCoord 0 is overridden to 1: the primitive's UVs are TEXCOORD_1's.
  ASSERT_EQ(o.mesh.uvs.size(), 3u);
  EXPECT_EQ(o.mesh.uvs[1], glm::vec2(0.75f, 0.5f));
  for (const std::string& w : report.warnings) {
    EXPECT_FALSE(contains(w, "KHR_texture_transform")) << w;  // supported: no warning
    EXPECT_FALSE(contains(w, "TEXCOORD")) << w;               // both textures on TEXCOORD_1
  }
}

TEST(GltfTextureTransform, TexCoordOneWhereTheMaterialAsksForIt) {
  Builder b = texturedTriangle();
  b.doc()["materials"] = {{{"normalTexture", {{"index", 0}, {"texCoord", 1}}}}};
  TempDir dir;
  writeFlatPng(dir);
  Result<Scene> scene = loadGltf(b.write(dir));
  ASSERT_TRUE(scene.ok()) << scene.error().message;
  EXPECT_EQ(scene->objects.at(0).mesh.uvs.at(2), glm::vec2(0.5f, 0.75f));
}

// The extension's example: offset (0, 1), rotation pi/2, scale 0.5 "utilizes only the lower left
// quadrant of the source image, rotated clockwise 90 degrees" (v grows downwards in the image).
TEST(GltfTextureTransform, RotationFollowsTheExtensionsExample) {
  const UvTransform t{.offset = {0.0f, 1.0f}, .rotation = 1.57079632679f, .scale = {0.5f, 0.5f}};
  glm::vec3 r0, r1;
  t.rows(r0, r1);
  auto at = [&](float u, float v) {
    return glm::vec2(glm::dot(r0, glm::vec3(u, v, 1)), glm::dot(r1, glm::vec3(u, v, 1)));
  };
  for (glm::vec2 uv : {glm::vec2(0, 0), glm::vec2(1, 0), glm::vec2(0, 1), glm::vec2(1, 1),
                       glm::vec2(0.3f, 0.8f)}) {
    const glm::vec2 p = at(uv.x, uv.y);
    EXPECT_GE(p.x, -1e-6f);
    EXPECT_LE(p.x, 0.5f + 1e-6f);
    EXPECT_GE(p.y, 0.5f - 1e-6f);
    EXPECT_LE(p.y, 1.0f + 1e-6f);
  }
  // Turned clockwise, the top edge (v = 0) lands on the quadrant's left edge (u' = 0).
  EXPECT_NEAR(at(0.7f, 0.0f).x, 0.0f, 1e-6f);
}

TEST(GltfExtensions, OptionalOnesThatChangeNothingAreIgnoredWithOneWarningEach) {
  Builder b;
  b.add("POSITION", kFloat, false, 3, kRawPositions);
  b.doc()["extensionsUsed"] = {"KHR_materials_emissive_strength", "KHR_lights_punctual",
                               "KHR_materials_clearcoat", "EXT_unknown_to_wrinkle"};
  TempDir dir;
  GltfLoadReport report;
  Result<Scene> scene = loadGltf(b.write(dir), {}, &report);
  ASSERT_TRUE(scene.ok()) << scene.error().message;
  for (const char* name : {"KHR_materials_emissive_strength", "KHR_lights_punctual",
                           "KHR_materials_clearcoat", "EXT_unknown_to_wrinkle"}) {
    int lines = 0;
    for (const std::string& w : report.warnings) lines += contains(w, name);
    EXPECT_EQ(lines, 1) << name;
  }
}

TEST(GltfExtensions, RequiredOnesWrinkleLacksAreRefusedByName) {
  for (const char* name :
       {"KHR_texture_basisu", "KHR_materials_emissive_strength", "EXT_unknown_to_wrinkle"}) {
    Builder b;
    b.add("POSITION", kFloat, false, 3, kRawPositions);
    b.doc()["extensionsUsed"] = {"KHR_mesh_quantization", name};
    b.doc()["extensionsRequired"] = {"KHR_mesh_quantization", name};
    TempDir dir;
    Result<Scene> scene = loadGltf(b.write(dir, "required.gltf"));
    ASSERT_FALSE(scene.ok()) << name;
    const std::string& m = scene.error().message;
    EXPECT_EQ(m.rfind("required.gltf: extensionsRequired[1]: ", 0), 0u) << m;
    EXPECT_TRUE(contains(m, name)) << m;
  }
}

TEST(GltfExtensions, Ktx2ImagesAreRefusedByName) {
  Builder b = texturedTriangle();
  b.doc()["materials"] = {{{"normalTexture", {{"index", 0}}}}};
  b.doc()["images"] = {{{"uri", "normal.ktx2"}, {"mimeType", "image/ktx2"}}};
  b.doc()["textures"] = {{{"source", 0}}};
  TempDir dir;
  Result<Scene> scene = loadGltf(b.write(dir, "ktx2.gltf"));
  ASSERT_FALSE(scene.ok());
  const std::string& m = scene.error().message;
  EXPECT_EQ(m.rfind("ktx2.gltf: images[0]: ", 0), 0u) << m;
  EXPECT_TRUE(contains(m, "KHR_texture_basisu")) << m;
}

TEST(GltfExtensions, TheTableNamesWhatTheLoaderSupports) {
  for (const char* name :
       {"KHR_mesh_quantization", "KHR_texture_transform", "EXT_meshopt_compression"}) {
    const gltf::ExtensionInfo* info = gltf::findExtension(name);
    ASSERT_NE(info, nullptr) << name;
    EXPECT_EQ(info->support, gltf::ExtensionSupport::Supported) << name;
  }
  ASSERT_NE(gltf::findExtension("KHR_texture_basisu"), nullptr);
  EXPECT_EQ(gltf::findExtension("KHR_texture_basisu")->support, gltf::ExtensionSupport::Refused);
  EXPECT_EQ(gltf::findExtension("KHR_lights_punctual")->support, gltf::ExtensionSupport::Ignored);
  EXPECT_EQ(gltf::findExtension("EXT_unknown_to_wrinkle"), nullptr);
}

// gltfpack (npm, tests/gltfpack) on `model` with `options` into `dir`; the output's path.
fs::path gltfpack(const std::string& model, const std::string& options, const TempDir& dir,
                  const std::string& out) {
  const fs::path in = kAssets / model / "glTF" / (model + ".gltf");
  const fs::path path = dir.path() / out;
  const std::string command = "node '" + kGltfpack.string() + "' -i '" + in.string() + "' -o '" +
                              path.string() + "' " + options + " >/dev/null 2>&1";
  EXPECT_EQ(std::system(command.c_str()), 0) << command;
  return path;
}

// One triangle's corners as (position, uv) keys, rotated to start at the smallest, and the
// normals at those corners; the list sorted by keys.
struct Corners {
  std::array<std::array<float, 5>, 3> key;
  std::array<glm::vec3, 3> normal;
};
std::vector<Corners> triangles(const MeshData& m) {
  std::vector<Corners> out;
  for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3) {
    Corners c;
    for (std::size_t k = 0; k < 3; ++k) {
      const std::uint32_t v = m.indices[t + k];
      const glm::vec2 uv = m.uvs.empty() ? glm::vec2(0) : m.uvs[v];
      c.key[k] = {m.positions[v].x, m.positions[v].y, m.positions[v].z, uv.x, uv.y};
      c.normal[k] = m.normals[v];
    }
    const std::size_t first =
        std::size_t(std::min_element(c.key.begin(), c.key.end()) - c.key.begin());
    std::rotate(c.key.begin(), c.key.begin() + std::ptrdiff_t(first), c.key.end());
    std::rotate(c.normal.begin(), c.normal.begin() + std::ptrdiff_t(first), c.normal.end());
    out.push_back(c);
  }
  std::sort(out.begin(), out.end(),
            [](const Corners& x, const Corners& y) { return x.key < y.key; });
  return out;
}

// -cc stores the same quantized attributes as the default mode, compressed: decoded, the meshes
// must match (normals and tangents go through the octahedral filter, so they match as directions).
TEST(GltfMeshopt, GltfpackCompressedFilesDecodeToTheUncompressedOnes) {
  if (!fs::exists(kGltfpack))
    FAIL() << "gltfpack is not installed: run `npm ci --prefix tests/gltfpack`";
  for (const char* model : {"NormalTangentTest", "NormalTangentMirrorTest", "OrientationTest"}) {
    SCOPED_TRACE(model);
    TempDir dir;
    Result<Scene> plain = loadGltf(gltfpack(model, "", dir, "plain.gltf"));
    // OrientationTest (no images) packed as a .glb: its fallback buffer is buffer 1 there.
    const std::string out = std::string(model) == "OrientationTest" ? "packed.glb" : "packed.gltf";
    Result<Scene> packed = loadGltf(gltfpack(model, "-cc", dir, out));
    ASSERT_TRUE(plain.ok()) << plain.error().message;
    ASSERT_TRUE(packed.ok()) << packed.error().message;
    ASSERT_EQ(plain->objects.size(), packed->objects.size());
    for (std::size_t o = 0; o < plain->objects.size(); ++o) {
      const MeshData& a = plain->objects[o].mesh;
      const MeshData& b = packed->objects[o].mesh;
      ASSERT_EQ(a.positions.size(), b.positions.size());
      ASSERT_EQ(a.indices.size(), b.indices.size());
      // -cc reorders vertices and starts triangles at another corner (for the index codec):
      // compare the triangles as sets, each from its smallest corner on (its winding kept).
      const std::vector<Corners> ta = triangles(a), tb = triangles(b);
      int differ = 0;
      double worst = 0;
      for (std::size_t t = 0; t < ta.size(); ++t) {
        for (int k = 0; k < 3; ++k) {
          differ += ta[t].key[std::size_t(k)] != tb[t].key[std::size_t(k)];
          const float c = glm::dot(ta[t].normal[std::size_t(k)], tb[t].normal[std::size_t(k)]);
          worst = std::max(worst, double(glm::degrees(std::acos(std::min(1.0f, c)))));
        }
      }
      std::printf(
          "[ meshopt  ] %s: %zu triangles, %d corners differ, largest normal difference "
          "%.2f deg\n",
          model, ta.size(), differ, worst);
      EXPECT_EQ(differ, 0);
      EXPECT_LT(worst, 2.0);  // 8-bit octahedral against 8-bit xyz
    }
  }
}

TEST(GltfMeshopt, ACompressedViewThatDoesNotDecodeIsRefusedWithItsPath) {
  if (!fs::exists(kGltfpack))
    FAIL() << "gltfpack is not installed: run `npm ci --prefix tests/gltfpack`";
  TempDir dir;
  const fs::path packed = gltfpack("OrientationTest", "-cc", dir, "packed.gltf");
  // Overwrite the compressed stream of bufferView 0 with its own bytes shifted by one: the
  // ATTRIBUTES header byte (0xa0) is gone.
  std::ifstream in(packed);
  Json doc = Json::parse(in);
  const Json& e = doc["bufferViews"][0]["extensions"]["EXT_meshopt_compression"];
  const fs::path bin =
      dir.path() / doc["buffers"][e["buffer"].get<std::size_t>()]["uri"].get<std::string>();
  std::fstream f(bin, std::ios::in | std::ios::out | std::ios::binary);
  f.seekp(std::streamoff(e.value("byteOffset", 0)));
  f.put(char(0x17));
  f.close();
  Result<Scene> scene = loadGltf(packed);
  ASSERT_FALSE(scene.ok());
  const std::string& m = scene.error().message;
  EXPECT_EQ(m.rfind("packed.gltf: bufferViews[0].extensions.EXT_meshopt_compression: ", 0), 0u)
      << m;
  EXPECT_TRUE(contains(m, "does not decode")) << m;
}

}  // namespace
}  // namespace wrinkle
