// glTF images by every way they reach the engine: an external file, a data URI, a bufferView of a
// .gltf and a bufferView of a .glb (tests/data/gltf-images, made by make_images.py), as PNG grey,
// RGB, RGBA and 16-bit and as JPEG, used as normal texture and as base colour. Each decoded
// texture is compared texel by texel with the same image file read by readImage().
//
// Before this test no embedded image was ever decoded by the suite (the .glb round trip keeps
// external image URIs), so OpenImageIO's dropped memory reader (docs/platform.md, OpenImageIO 2.4) went unseen.
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "gltf/import.h"
#include "image/image_data.h"

namespace wrinkle {
namespace {

namespace fs = std::filesystem;

const fs::path kImages = fs::path(WRINKLE_TEST_DATA_DIR) / "gltf-images";

// Image i of make_images.py is drawn by node i with material i.
constexpr const char* kImageFiles[] = {"rgb8.png", "rgba8.png", "rgb16.png", "rgb8.jpg",
                                       "grey8.png"};
constexpr int kNormalMapped = 4;  // materials 0-3 also use their image as normal texture

const SceneObject* objectNamed(const Scene& scene, const std::string& name) {
  for (const SceneObject& o : scene.objects) {
    if (o.name == name) return &o;
  }
  return nullptr;
}

// `decoded` holds the texels of `file` as the engine keeps them: the normal texture as read
// (RGB or RGBA, 8 or 16 bit); the base colour with grey widened to RGB (+ alpha) and 16-bit
// values rounded to 8 (the base colour texture is 8-bit sRGB on the GPU).
void expectTexelsOf(const ImageData& decoded, const ImageData& file, bool baseColour) {
  ASSERT_EQ(decoded.width, file.width);
  ASSERT_EQ(decoded.height, file.height);
  const bool grey = file.channels <= 2;
  const int channels = baseColour && grey ? file.channels + 2 : file.channels;
  ASSERT_EQ(decoded.channels, channels);
  const bool narrowed = baseColour && file.type == PixelType::U16;
  ASSERT_EQ(decoded.type, narrowed ? PixelType::U8 : file.type);
  const float tolerance = narrowed ? 0.5f / 255.0f + 1e-6f : 0.0f;
  int wrong = 0;
  for (int y = 0; y < file.height; ++y) {
    for (int x = 0; x < file.width; ++x) {
      for (int c = 0; c < channels; ++c) {
        const int from = grey && baseColour ? (c < 3 ? 0 : 1) : c;
        const float expected = file.at(x, y, from), actual = decoded.at(x, y, c);
        if (std::fabs(actual - expected) > tolerance && wrong++ < 5) {
          ADD_FAILURE() << "texel (" << x << ", " << y << ") channel " << c << ": " << actual
                        << ", the file has " << expected;
        }
      }
    }
  }
  EXPECT_EQ(wrong, 0);
}

class GltfImages : public ::testing::TestWithParam<const char*> {};

TEST_P(GltfImages, DecodeLikeTheImageFiles) {
  const fs::path scenePath = kImages / GetParam();
  GltfLoadReport report;
  Result<Scene> scene = loadGltf(scenePath, {}, &report);
  ASSERT_TRUE(scene.ok()) << scene.error().message;
  ASSERT_EQ(scene->objects.size(), 5u);
  for (int i = 0; i < 5; ++i) {
    SCOPED_TRACE(kImageFiles[i]);
    const Result<ImageData> file = readImage(kImages / kImageFiles[i]);
    ASSERT_TRUE(file.ok()) << file.error().message;
    const SceneObject* o = objectNamed(*scene, kImageFiles[i]);
    ASSERT_NE(o, nullptr);
    ASSERT_TRUE(o->material.baseColorTexture);
    expectTexelsOf(*o->material.baseColorTexture, *file, true);
    if (i < kNormalMapped) {
      ASSERT_TRUE(o->material.normalMap);
      EXPECT_EQ(o->material.method, BumpMethod::NormalMap);
      expectTexelsOf(*o->material.normalMap, *file, false);
      EXPECT_EQ(o->material.normalMapFormat, file->type == PixelType::U16
                                                 ? VK_FORMAT_R16G16B16A16_UNORM
                                                 : VK_FORMAT_R8G8B8A8_UNORM);
    } else {
      EXPECT_FALSE(o->material.normalMap);
    }
  }
  EXPECT_EQ(report.generatedTangentPrimitives, kNormalMapped);
}

// With the JPEG's decoding left for its texture (decodeImagesAtUpload, as `wrinkle render` loads):
// the JPEG alone waits, by every way it reaches the engine (its bytes kept, no pixels yet), as
// normal texture and base colour; decoded, it holds the file's texels. The PNGs are decoded at
// once, as without the option.
TEST_P(GltfImages, OnlyTheJpegWaitsForItsTextureAndDecodesLikeTheFile) {
  GltfLoadReport report;
  Result<Scene> scene = loadGltf(kImages / GetParam(), {.decodeImagesAtUpload = true}, &report);
  ASSERT_TRUE(scene.ok()) << scene.error().message;
  ASSERT_EQ(scene->objects.size(), 5u);
  EXPECT_EQ(report.imagesDeferred, 1);
  EXPECT_EQ(report.imagesDecoded, 4);
  for (int i = 0; i < 5; ++i) {
    SCOPED_TRACE(kImageFiles[i]);
    const bool jpeg = fs::path(kImageFiles[i]).extension() == ".jpg";
    const SceneObject* o = objectNamed(*scene, kImageFiles[i]);
    ASSERT_NE(o, nullptr);
    const Result<ImageData> file = readImage(kImages / kImageFiles[i]);
    ASSERT_TRUE(file.ok()) << file.error().message;
    for (const auto& image : {o->material.baseColorTexture, o->material.normalMap}) {
      if (!image) continue;
      EXPECT_EQ(bool(image->encoded), jpeg);
      EXPECT_EQ(image->pixels.empty(), jpeg);
      const Result<ImageData> decoded = decodeImage(*image);
      ASSERT_TRUE(decoded.ok()) << decoded.error().message;
      expectTexelsOf(*decoded, *file, image == o->material.baseColorTexture);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(EveryWay, GltfImages,
                         ::testing::Values("external.gltf", "datauri.gltf", "bufferview.gltf",
                                           "embedded.glb"),
                         [](const ::testing::TestParamInfo<const char*>& p) {
                           return fs::path(p.param).stem().string() +
                                  (fs::path(p.param).extension() == ".glb" ? "Glb" : "Gltf");
                         });

}  // namespace
}  // namespace wrinkle
