// Files from a real pipeline: gltfpack 1.3 (npm, pinned by tests/gltfpack/package-lock.json) run
// here on the shared Khronos models, in its default mode (KHR_mesh_quantization with the UV
// dequantization in KHR_texture_transform and the position dequantization in the node) and with
// -cc (EXT_meshopt_compression on top), also over float attributes (-vpf -vtf -vnf). Each must
// render, and its eye-space normals (the normal AOV) must stay within 0.5 degrees mean of the
// original file's render from the same camera (issue 10; three.js keeps 0.22 degrees on this
// quantization).
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "gltf/import.h"
#include "gpu_test.h"
#include "oracle.h"
#include "render/renderer.h"
#include "temp_dir.h"

namespace wrinkle::test {
namespace {

namespace fs = std::filesystem;

const fs::path kAssets = fs::path(WRINKLE_ASSETS_DIR) / "gltf";
const fs::path kGltfpack = fs::path(WRINKLE_GLTFPACK_DIR) / "node_modules" / "gltfpack" / "cli.js";
constexpr int kSize = 384;

struct Model {
  const char* name;
  glm::vec3 from;  // the side the camera looks from (the model's front)
};
// NormalTangentTest's root node turns the model 180 degrees about Y: its front faces -Z.
const Model kModels[] = {{"NormalTangentTest", {0, 0, -1}},
                         {"NormalTangentMirrorTest", {0, 0, 1}},
                         {"OrientationTest", {0.3f, 0.4f, 1.0f}}};

// A perspective camera framing the original's world bounds from `from`: the same for every copy.
Camera framing(const Scene& scene, glm::vec3 from) {
  glm::vec3 lo(1e30f), hi(-1e30f);
  for (const SceneObject& o : scene.objects)
    for (const glm::vec3& p : o.mesh.positions) {
      const glm::vec3 w = glm::vec3(o.model * glm::vec4(p, 1.0f));
      lo = glm::min(lo, w), hi = glm::max(hi, w);
    }
  const glm::vec3 centre = 0.5f * (lo + hi);
  const float radius = 0.5f * glm::length(hi - lo);
  const float distance = radius / std::sin(glm::radians(20.0f));
  return perspectiveCamera(centre + glm::normalize(from) * distance, centre, 40.0f, 1.0f,
                           distance - radius * 1.1f, distance + radius * 1.1f);
}

struct Difference {
  int both = 0, onlyOne = 0;
  double meanDegrees = 0, maxDegrees = 0;
};

Difference difference(const ImageData& a, const ImageData& b) {
  Difference d;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      const glm::vec4 na = pixelNormal(a, x, y), nb = pixelNormal(b, x, y);
      const bool ca = na.w > 0.5f, cb = nb.w > 0.5f;
      if (ca != cb) ++d.onlyOne;
      if (!ca || !cb) continue;
      const double angle = angleDegrees(glm::vec3(na), glm::vec3(nb));
      d.meanDegrees += angle;
      d.maxDegrees = std::max(d.maxDegrees, angle);
      ++d.both;
    }
  if (d.both) d.meanDegrees /= d.both;
  return d;
}

Result<RenderResult> renderFile(const fs::path& file, const Camera* camera, Camera* used,
                                GltfLoadReport* report) {
  Result<Scene> scene = loadGltf(file, {}, report);
  if (!scene) return scene.error();
  if (camera) scene->camera = *camera;
  if (used) *used = scene->camera;
  return renderOffscreen(gpu(), compiler(), *scene,
                         {.width = kSize, .height = kSize, .normalAov = true});
}

class GltfpackRenders : public GpuTest {};

TEST_F(GltfpackRenders, QuantizedAndMeshoptCopiesMatchTheOriginalsNormals) {
  if (!fs::exists(kGltfpack))
    FAIL() << "gltfpack is not installed: run `npm ci --prefix tests/gltfpack`";
  const char* keep = std::getenv("WRINKLE_GLTFPACK_KEEP");  // a folder: keep the files and PNGs
  for (const Model& model : kModels) {
    const fs::path original = kAssets / model.name / "glTF" / (std::string(model.name) + ".gltf");
    Result<Scene> scene = loadGltf(original);
    ASSERT_TRUE(scene) << scene.error().message;
    const Camera camera = framing(*scene, model.from);
    auto reference = renderFile(original, &camera, nullptr, nullptr);
    ASSERT_TRUE(reference) << reference.error().message;
    TempDir dir;
    const fs::path out = keep ? fs::path(keep) : dir.path();
    if (keep) (void)writeImage(out / (std::string(model.name) + ".png"), reference->color);
    // The default, meshopt, and meshopt over float attributes (its EXPONENTIAL filter).
    for (const char* mode : {"", "-cc", "-cc -vpf -vtf -vnf"}) {
      SCOPED_TRACE(std::string(model.name) + " " + mode);
      std::string tag = *mode ? mode : "-default";
      std::replace(tag.begin(), tag.end(), ' ', '_');
      const fs::path packed = out / (std::string(model.name) + tag + ".gltf");
      const std::string command = "node '" + kGltfpack.string() + "' -i '" + original.string() +
                                  "' -o '" + packed.string() + "' " + mode + " >/dev/null 2>&1";
      ASSERT_EQ(std::system(command.c_str()), 0) << command;
      GltfLoadReport report;
      auto r = renderFile(packed, &camera, nullptr, &report);
      ASSERT_TRUE(r) << r.error().message;
      for (const std::string& w : report.warnings) {
        EXPECT_TRUE(w.find("KHR_") == std::string::npos && w.find("EXT_") == std::string::npos)
            << w;
      }
      if (keep) (void)writeImage(packed.string() + ".png", r->color);
      const Difference d = difference(reference->normals, r->normals);
      std::printf(
          "[ gltfpack ] %s %s: eye-space normals against the original: mean %.3f, max %.2f "
          "deg over %d pixels (%d covered in one render only)\n",
          model.name, *mode ? mode : "default", d.meanDegrees, d.maxDegrees, d.both, d.onlyOne);
      EXPECT_GT(d.both, kSize * kSize / 10);
      EXPECT_LT(d.meanDegrees, 0.5);
      EXPECT_LT(d.onlyOne,
                d.both / 100);  // quantized positions move silhouettes by a pixel at most
    }
  }
}

}  // namespace
}  // namespace wrinkle::test
