// glTF import: the three Khronos assets (values checked against the JSON by hand), a .glb round
// trip, a data-URI file, tangents only where a normal map needs them, a corpus of broken files that
// must each give an Error naming the file and the JSON path, and Khronos' glTF-Validator as an
// independent judge of which files are valid.
#include <unistd.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "temp_dir.h"

#include "gltf/import.h"
#include "image/image_data.h"

namespace wrinkle {
namespace {

namespace fs = std::filesystem;

const fs::path kAssets = fs::path(WRINKLE_ASSETS_DIR) / "gltf";
const fs::path kBad = fs::path(WRINKLE_TEST_DATA_DIR) / "gltf-bad";
const fs::path kValidator = WRINKLE_VALIDATOR_DIR;

fs::path asset(const std::string& name) { return kAssets / name / "glTF" / (name + ".gltf"); }

bool contains(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}

// A fresh folder per test, removed afterwards.
using wrinkle::test::TempDir;

Scene loadOrFail(const fs::path& path, GltfLoadReport* report = nullptr,
                 const GltfLoadOptions& options = {}) {
  Result<Scene> scene = loadGltf(path, options, report);
  EXPECT_TRUE(scene.ok()) << (scene.ok() ? "" : scene.error().message);
  return scene.ok() ? std::move(scene).value() : Scene{};
}

void expectNear(const glm::vec4& actual, const glm::vec4& expected, const char* what) {
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(actual[i], expected[i], 1e-4f) << what << "[" << i << "]";
}

TEST(GltfImport, NormalTangentTestGeneratesTangents) {
  GltfLoadReport report;
  const Scene scene = loadOrFail(asset("NormalTangentTest"), &report);
  ASSERT_EQ(scene.objects.size(), 1u);
  EXPECT_EQ(report.primitives, 1);
  EXPECT_EQ(report.generatedTangentPrimitives, 1);  // the file has no TANGENT
  EXPECT_EQ(report.suppliedTangentPrimitives, 0);
  const SceneObject& o = scene.objects[0];
  EXPECT_EQ(o.material.method, BumpMethod::NormalMap);
  EXPECT_TRUE(o.material.doubleSided);
  EXPECT_FLOAT_EQ(o.material.normalScale, 1.0f);  // normalTexture has no scale: default 1
  ASSERT_TRUE(o.material.normalMap);
  EXPECT_EQ(o.material.normalMap->width, 2048);
  EXPECT_EQ(o.material.normalMap->height, 2048);
  EXPECT_EQ(o.material.normalMapFormat, VK_FORMAT_R8G8B8A8_UNORM);
  ASSERT_TRUE(o.material.baseColorTexture);
  EXPECT_EQ(o.material.baseColorTexture->width, 2048);
  // samplers[0]: magFilter 9729 LINEAR, minFilter 9986 NEAREST_MIPMAP_LINEAR, wrap 10497 REPEAT.
  EXPECT_EQ(o.material.normalSampler.magFilter, VK_FILTER_LINEAR);
  EXPECT_EQ(o.material.normalSampler.minFilter, VK_FILTER_NEAREST);
  EXPECT_EQ(o.material.normalSampler.mipmapMode, VK_SAMPLER_MIPMAP_MODE_LINEAR);
  EXPECT_EQ(o.material.normalSampler.addressU, VK_SAMPLER_ADDRESS_MODE_REPEAT);
  // glTF default baseColorFactor is 1 (the file gives none).
  EXPECT_FLOAT_EQ(o.material.baseColor.r, 1.0f);
  EXPECT_FALSE(o.mesh.tangents.empty());
  EXPECT_EQ(o.mesh.tangents.size(), o.mesh.positions.size());
  EXPECT_EQ(o.mesh.uvs.size(), o.mesh.positions.size());
  EXPECT_EQ(o.mesh.indices.size(), 23322u);  // accessors[0].count
  // nodes[0].matrix turns the model 180° about Y: diag(-1, 1, -1); nodes[1] (the mesh) is its
  // child.
  expectNear(o.model[0], {-1, 0, 0, 0}, "column 0");
  expectNear(o.model[1], {0, 1, 0, 0}, "column 1");
  expectNear(o.model[2], {0, 0, -1, 0}, "column 2");
  expectNear(o.model[3], {0, 0, 0, 1}, "column 3");
}

TEST(GltfImport, NormalTangentMirrorTestUsesSuppliedTangents) {
  GltfLoadReport report;
  const Scene scene = loadOrFail(asset("NormalTangentMirrorTest"), &report);
  ASSERT_EQ(scene.objects.size(), 1u);
  EXPECT_EQ(report.suppliedTangentPrimitives, 1);
  EXPECT_EQ(report.generatedTangentPrimitives, 0);
  const SceneObject& o = scene.objects[0];
  EXPECT_TRUE(o.material.doubleSided);
  EXPECT_EQ(o.mesh.positions.size(), 2770u);  // supplied tangents: no vertex is split
  ASSERT_EQ(o.mesh.tangents.size(), 2770u);
  int mirrored = 0;
  for (const glm::vec4& t : o.mesh.tangents) mirrored += t.w < 0 ? 1 : 0;
  EXPECT_GT(mirrored, 0);  // the mirrored UVs have w = -1
  EXPECT_LT(mirrored, 2770);

  GltfLoadOptions ignore;
  ignore.ignoreSuppliedTangents = true;
  GltfLoadReport generated;
  loadOrFail(asset("NormalTangentMirrorTest"), &generated, ignore);
  EXPECT_EQ(generated.generatedTangentPrimitives, 1);
  EXPECT_EQ(generated.suppliedTangentPrimitives, 0);
}

TEST(GltfImport, FlipNormalMapGreenInvertsGreen) {
  const Scene plain = loadOrFail(asset("NormalTangentTest"));
  GltfLoadOptions flip;
  flip.flipNormalMapGreen = true;
  const Scene flipped = loadOrFail(asset("NormalTangentTest"), nullptr, flip);
  ASSERT_FALSE(plain.objects.empty());
  ASSERT_FALSE(flipped.objects.empty());
  const ImageData& a = *plain.objects[0].material.normalMap;
  const ImageData& b = *flipped.objects[0].material.normalMap;
  for (int x : {0, 700, 1500}) {
    EXPECT_NEAR(a.at(x, 1000, 1) + b.at(x, 1000, 1), 1.0f, 1e-6f);
    EXPECT_EQ(a.at(x, 1000, 0), b.at(x, 1000, 0));
  }
}

const SceneObject* find(const Scene& scene, const std::string& name) {
  for (const SceneObject& o : scene.objects) {
    if (o.name == name) return &o;
  }
  return nullptr;
}

TEST(GltfImport, OrientationTestNodeTransforms) {
  GltfLoadReport report;
  const Scene scene = loadOrFail(asset("OrientationTest"), &report);
  EXPECT_EQ(scene.objects.size(), 13u);
  EXPECT_EQ(report.primitives, 13);
  EXPECT_EQ(report.generatedTangentPrimitives, 0);
  for (const SceneObject& o : scene.objects) {
    EXPECT_EQ(o.material.method, BumpMethod::Flat) << o.name;
    EXPECT_TRUE(o.mesh.tangents.empty()) << o.name;  // no normal map: no tangents
    EXPECT_FALSE(o.material.doubleSided) << o.name;
  }
  // By hand from the JSON. ArrowX1: rotation (-0.3007, 0, 0, 0.9537) is -35° about X
  // (cos 17.5° = 0.9537), translation (5, 0, 0): world = T * Rx(-35°), so column 1 = Rx e_y =
  // (0, cos 35°, -sin 35°) and column 3 = (5, 0, 0, 1).
  const SceneObject* x1 = find(scene, "ArrowX1");
  ASSERT_NE(x1, nullptr);
  expectNear(x1->model[0], {1, 0, 0, 0}, "ArrowX1 column 0");
  expectNear(x1->model[1], {0, 0.819152f, -0.573576f, 0}, "ArrowX1 column 1");
  expectNear(x1->model[3], {5, 0, 0, 1}, "ArrowX1 column 3");
  // ArrowY1: rotation (0, -0.5736, 0, 0.8192) is -70° about Y (cos 35° = 0.8192): column 0 =
  // Ry e_x = (cos 70°, 0, sin 70°); translation (0, 5, 0).
  const SceneObject* y1 = find(scene, "ArrowY1");
  ASSERT_NE(y1, nullptr);
  expectNear(y1->model[0], {0.342020f, 0, 0.939693f, 0}, "ArrowY1 column 0");
  expectNear(y1->model[3], {0, 5, 0, 1}, "ArrowY1 column 3");
  // ArrowX2: a column-major matrix, column 1 = (0, 0.99619, 0.08716) (5° about X), at (-5, 0, 0).
  const SceneObject* x2 = find(scene, "ArrowX2");
  ASSERT_NE(x2, nullptr);
  expectNear(x2->model[1], {0, 0.996195f, 0.087156f, 0}, "ArrowX2 column 1");
  expectNear(x2->model[3], {-5, 0, 0, 1}, "ArrowX2 column 3");
  // MatX1 baseColorFactor (0.8, 0, 0).
  EXPECT_NEAR(x1->material.baseColor.r, 0.8f, 1e-6f);
  EXPECT_EQ(x1->material.baseColor.g, 0.0f);
  // No camera in the file: the framing camera looks at the scene from +Z.
  const glm::mat4 eyeFromWorld = glm::inverse(scene.camera.view);
  EXPECT_GT(eyeFromWorld[3].z, 5.0f);
}

TEST(GltfImport, ThreeAssetsLoadTimes) {
  for (const char* name : {"NormalTangentTest", "NormalTangentMirrorTest", "OrientationTest"}) {
    const auto start = std::chrono::steady_clock::now();
    const Scene scene = loadOrFail(asset(name));
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    EXPECT_FALSE(scene.objects.empty());
    std::printf("[ timing   ] loadGltf(%s): %.1f ms\n", name, ms);
  }
}

std::string base64(const std::vector<unsigned char>& data) {
  static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < data.size(); i += 3) {
    unsigned v = unsigned(data[i]) << 16;
    if (i + 1 < data.size()) v |= unsigned(data[i + 1]) << 8;
    if (i + 2 < data.size()) v |= data[i + 2];
    out += table[(v >> 18) & 63];
    out += table[(v >> 12) & 63];
    out += i + 1 < data.size() ? table[(v >> 6) & 63] : '=';
    out += i + 2 < data.size() ? table[v & 63] : '=';
  }
  return out;
}

void writeText(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

// One triangle: positions and normals (float), u8 indices, as a base64 data URI; no material.
std::string dataUriTriangle() {
  const float floats[] = {0, 0, 0, 2, 0, 0, 0, 2, 0, 0, 0, 1, 0, 0, 1, 0, 0, 1};
  std::vector<unsigned char> bytes(sizeof(floats) + 4, 0);
  std::memcpy(bytes.data(), floats, sizeof(floats));
  bytes[72] = 0;
  bytes[73] = 1;
  bytes[74] = 2;
  return R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
  "nodes": [{"mesh": 0, "translation": [1, 0, 0]}],
  "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1}, "indices": 2}]}],
  "accessors": [
    {"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [2, 2, 0]},
    {"bufferView": 0, "byteOffset": 36, "componentType": 5126, "count": 3, "type": "VEC3"},
    {"bufferView": 1, "componentType": 5121, "count": 3, "type": "SCALAR"}],
  "bufferViews": [{"buffer": 0, "byteLength": 72}, {"buffer": 0, "byteOffset": 72, "byteLength": 3}],
  "buffers": [{"byteLength": 76, "uri": "data:application/octet-stream;base64,)" +
         base64(bytes) + "\"}]}";
}

TEST(GltfImport, DataUriTriangleWithByteIndices) {
  TempDir dir;
  const fs::path file = dir.path() / "triangle.gltf";
  writeText(file, dataUriTriangle());
  GltfLoadReport report;
  const Scene scene = loadOrFail(file, &report);
  ASSERT_EQ(scene.objects.size(), 1u);
  const MeshData& mesh = scene.objects[0].mesh;
  ASSERT_EQ(mesh.positions.size(), 3u);
  EXPECT_EQ(mesh.positions[1], glm::vec3(2, 0, 0));
  EXPECT_EQ(mesh.normals[2], glm::vec3(0, 0, 1));
  EXPECT_EQ(mesh.indices, (std::vector<std::uint32_t>{0, 1, 2}));
  // Only what is needed: no material, no normal map, so no tangents.
  EXPECT_TRUE(mesh.tangents.empty());
  EXPECT_EQ(scene.objects[0].material.method, BumpMethod::Flat);
  expectNear(scene.objects[0].model[3], {1, 0, 0, 1}, "translation");
}

TEST(GltfImport, GlbRoundTripWithGeneratedTangents) {
  TempDir dir;
  const fs::path glb = dir.path() / "NormalTangentTest.glb";
  Status written = writeGltfWithTangents(asset("NormalTangentTest"), glb);
  ASSERT_TRUE(written.ok()) << written.error().message;
  GltfLoadReport report;
  const Scene scene = loadOrFail(glb, &report);
  ASSERT_EQ(scene.objects.size(), 1u);
  EXPECT_EQ(report.suppliedTangentPrimitives, 1);  // the tangents written are now the file's
  EXPECT_EQ(report.generatedTangentPrimitives, 0);
  const SceneObject& o = scene.objects[0];
  ASSERT_TRUE(o.material.normalMap);  // image URIs still resolve from the new folder
  EXPECT_EQ(o.material.normalMap->width, 2048);
  EXPECT_EQ(o.mesh.indices.size(), 23322u);
  EXPECT_EQ(o.mesh.tangents.size(), o.mesh.positions.size());
  expectNear(o.model[0], {-1, 0, 0, 0}, "column 0");

  // And as .gltf + .bin; no temporary left behind.
  const fs::path gltf = dir.path() / "sub" / "copy.gltf";
  fs::create_directories(gltf.parent_path());
  written = writeGltfWithTangents(asset("NormalTangentTest"), gltf);
  ASSERT_TRUE(written.ok()) << written.error().message;
  EXPECT_TRUE(fs::exists(dir.path() / "sub" / "copy.bin"));
  int entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(gltf.parent_path())) ++entries;
  EXPECT_EQ(entries, 2);
  GltfLoadReport again;
  loadOrFail(gltf, &again);
  EXPECT_EQ(again.suppliedTangentPrimitives, 1);
}

// A pass over its own output gives the same file size: the replaced accessors and their bytes are
// not carried along (they were: 415 kB -> 654 kB -> 892 kB, accessors 4 -> 9 -> 14). Replacing a
// file's own TANGENT says so; keepTangents leaves it.
TEST(GltfImport, TangentsPassesDoNotGrowTheFile) {
  TempDir dir;
  const fs::path first = dir.path() / "first.glb", second = dir.path() / "second.glb",
                 third = dir.path() / "third.glb", keptFile = dir.path() / "kept.glb";
  std::vector<std::string> warnings;
  Status st = writeGltfWithTangents(asset("NormalTangentTest"), first, {}, &warnings);
  ASSERT_TRUE(st.ok()) << st.error().message;
  for (const std::string& w : warnings)
    EXPECT_FALSE(contains(w, "TANGENT")) << "the input has no TANGENT: " << w;
  warnings.clear();
  st = writeGltfWithTangents(first, second, {}, &warnings);
  ASSERT_TRUE(st.ok()) << st.error().message;
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_TRUE(contains(warnings[0], "mesh") && contains(warnings[0], "TANGENT is replaced") &&
              contains(warnings[0], "--keep-tangents"))
      << warnings[0];
  st = writeGltfWithTangents(second, third);
  ASSERT_TRUE(st.ok()) << st.error().message;
  EXPECT_EQ(fs::file_size(second), fs::file_size(first));
  EXPECT_EQ(fs::file_size(third), fs::file_size(first));
  // The first output holds only what it refers to: per vertex a position, normal, UV and tangent
  // (48 bytes), 16-bit indices, and the JSON (a few kB), not the input's 174 kB of replaced data.
  GltfLoadReport firstReport;
  const Scene firstScene = loadOrFail(first, &firstReport);
  const MeshData& mesh = firstScene.objects.at(0).mesh;
  const std::uintmax_t needed = mesh.positions.size() * 48 + mesh.indices.size() * 2;
  EXPECT_LT(fs::file_size(first), needed + 16384)
      << "vertex and index data: " << needed << " bytes";

  warnings.clear();
  st = writeGltfWithTangents(first, keptFile, {.keepTangents = true}, &warnings);
  ASSERT_TRUE(st.ok()) << st.error().message;
  EXPECT_TRUE(warnings.empty());
  EXPECT_EQ(fs::file_size(keptFile), fs::file_size(first));
  GltfLoadReport report;
  const Scene scene = loadOrFail(keptFile, &report);
  EXPECT_EQ(report.suppliedTangentPrimitives, 1);
  EXPECT_EQ(scene.objects.at(0).mesh.indices.size(), 23322u);
}

TEST(GltfImport, WriteRefusesBadOutput) {
  Status st = writeGltfWithTangents(asset("NormalTangentTest"), "/nonexistent-folder/x.gltf");
  ASSERT_FALSE(st.ok());
  EXPECT_TRUE(contains(st.error().message, "does not exist")) << st.error().message;
  st = writeGltfWithTangents(asset("NormalTangentTest"), "/tmp/x.obj");
  ASSERT_FALSE(st.ok());
}

struct BadCase {
  const char* file;
  const char* path;         // JSON path the message must hold ("" where there is none)
  const char* what;         // another fragment of the message
  bool writerFails = true;  // writeGltfWithTangents reads no images: a missing one is no error
};

const BadCase kBadCases[] = {
    {"truncated_bin.gltf", "buffers[0]", "truncated"},
    {"index_out_of_range.gltf", "meshes[0].primitives[0].indices", "index 5"},
    {"accessor_missing.gltf", "meshes[0].primitives[0].indices", "accessor 7 does not exist"},
    {"accessor_past_view.gltf", "accessors[0]", "bufferViews[0] has 36"},
    {"bufferview_past_buffer.gltf", "bufferViews[3]", "runs past the end of buffers[0]"},
    {"missing_image.gltf", "images[0].uri", "does_not_exist.png", false},
    {"nan_positions.gltf", "accessors[0]", "not finite"},
    {"wrong_json_types.gltf", "accessors[0].count", "got string \"three\""},
    {"wrong_attribute_type.gltf", "meshes[0].primitives[0].attributes.POSITION", "VEC3"},
    {"lines_mode.gltf", "meshes[0].primitives[0].mode", "triangles"},
    {"buffer_4gib.gltf", "buffers[0].byteLength", "limit"},
    {"required_extension.gltf", "extensionsRequired[0]", "KHR_draco_mesh_compression"},
    {"not_json.gltf", "", "not valid JSON"},
    {"bad_chunk_length.glb", "GLB chunk 0", "runs past the end"},
    {"quantized_type_not_allowed.gltf", "meshes[0].primitives[0].attributes.NORMAL",
     "normalized BYTE or normalized SHORT"},
    {"meshopt_does_not_decode.gltf", "bufferViews[0].extensions.EXT_meshopt_compression",
     "does not decode"},
    {"version_3.gltf", "asset.version", "glTF 3.0"},
    {"min_version_2_1.gltf", "asset.minVersion", "2.1"},
    {"image_data_uri_not_base64.gltf", "images[0].uri", "not base64"},
    {"image_not_png_or_jpeg.gltf", "images[0]", "neither PNG nor JPEG", false},
    {"image_jpeg_cut_short.gltf", "images[0]", "truncated JPEG", false},
};

TEST(GltfImport, BadCorpusGivesErrorsWithFileAndPath) {
  for (const BadCase& c : kBadCases) {
    SCOPED_TRACE(c.file);
    Result<Scene> scene = loadGltf(kBad / c.file);
    ASSERT_FALSE(scene.ok());
    const std::string& m = scene.error().message;
    std::printf("[ message  ] %s\n", m.c_str());
    EXPECT_EQ(m.rfind(std::string(c.file) + ": ", 0), 0u) << m;
    EXPECT_TRUE(contains(m, c.path)) << m;
    EXPECT_TRUE(contains(m, c.what)) << m;
    // The writer checks the same way.
    TempDir dir;
    Status st = writeGltfWithTangents(kBad / c.file, dir.path() / "out.glb");
    EXPECT_EQ(st.ok(), !c.writerFails) << (st.ok() ? "" : st.error().message);
  }
}

// Loaded as `wrinkle render` loads it, the cut-off JPEG waits for its texture; its decode's
// Error then says what the load's would: the file, the image, and who uses it.
TEST(GltfImport, ACutOffJpegLeftForItsTextureFailsThereAsAtLoad) {
  Result<Scene> scene = loadGltf(kBad / "image_jpeg_cut_short.gltf", {.decodeImagesAtUpload = true});
  ASSERT_TRUE(scene.ok()) << scene.error().message;
  ASSERT_EQ(scene->objects.size(), 1u);
  const auto& normalMap = scene->objects[0].material.normalMap;
  ASSERT_TRUE(normalMap && normalMap->encoded);
  const Result<ImageData> decoded = decodeImage(*normalMap);
  ASSERT_FALSE(decoded.ok());
  const std::string& m = decoded.error().message;
  EXPECT_EQ(m.rfind("image_jpeg_cut_short.gltf: images[0]: truncated JPEG", 0), 0u) << m;
  EXPECT_TRUE(contains(m, "(used by materials[0].normalTexture)")) << m;
  EXPECT_EQ(m, loadGltf(kBad / "image_jpeg_cut_short.gltf").error().message);
}

TEST(GltfImport, MissingFile) {
  Result<Scene> scene = loadGltf(kBad / "no_such_file.gltf");
  ASSERT_FALSE(scene.ok());
  EXPECT_TRUE(contains(scene.error().message, "no_such_file.gltf")) << scene.error().message;
}

// numErrors of Khronos glTF-Validator (tests/validator/validate.js) for `file`; -1 on failure.
int validatorErrors(const fs::path& file) {
  const std::string command =
      "node '" + (kValidator / "validate.js").string() + "' '" + file.string() + "' 2>/dev/null";
  FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe) return -1;
  char line[64] = {};
  const bool read = std::fgets(line, sizeof line, pipe) != nullptr;
  const int status = ::pclose(pipe);
  if (!read || status != 0) return -1;
  return std::atoi(line);
}

// Files the validator accepts although wrinkle refuses them: valid glTF that wrinkle cannot draw,
// a meshopt stream that does not decode: glTF-Validator 2.0.0-dev.3.10 does not implement
// EXT_meshopt_compression (it reports UNSUPPORTED_EXTENSION, an info, and reads no compressed
// data), so it cannot see that the stream is broken; and a JPEG cut off in its scan data, as the
// validator reads an image's header only (its size and format, for IMAGE_* issues).
bool validatorCallsValid(const std::string& name) {
  return name == "lines_mode.gltf" || name == "required_extension.gltf" ||
         name == "meshopt_does_not_decode.gltf" || name == "image_jpeg_cut_short.gltf";
}

TEST(GltfValidator, JudgesCorpusAndAssets) {
  if (!fs::exists(kValidator / "node_modules" / "gltf-validator")) {
    FAIL() << "gltf-validator is not installed: run `npm ci --prefix tests/validator`";
  }
  for (const char* name : {"NormalTangentTest", "NormalTangentMirrorTest", "OrientationTest"}) {
    EXPECT_EQ(validatorErrors(asset(name)), 0) << name;
  }
  for (const BadCase& c : kBadCases) {
    const int errors = validatorErrors(kBad / c.file);
    std::printf("[ validator] %s: %d errors\n", c.file, errors);
    if (validatorCallsValid(c.file)) {
      EXPECT_EQ(errors, 0) << c.file;
    } else {
      EXPECT_GT(errors, 0) << c.file;
    }
  }
  // What the writer produces is valid glTF.
  TempDir dir;
  for (const char* out : {"written.glb", "written.gltf"}) {
    Status st = writeGltfWithTangents(asset("NormalTangentMirrorTest"), dir.path() / out);
    ASSERT_TRUE(st.ok()) << st.error().message;
    EXPECT_EQ(validatorErrors(dir.path() / out), 0) << out;
  }
}

}  // namespace
}  // namespace wrinkle
