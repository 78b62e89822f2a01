// A batch of renders through one RenderCache: the same pixels as renders without it, one pipeline
// per distinct variant, one texture per distinct content, one target per size; a failed scene
// leaves no texture behind whose upload never ran.
#include <cstring>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "gpu_test.h"
#include "render/render_cache.h"
#include "render/renderer.h"
#include "scene/procedural_scene.h"

namespace wrinkle::test {
namespace {

class RenderCacheTest : public GpuTest {};

struct Case {
  ProceduralSceneDesc desc;
  std::uint32_t size;
  bool aov;
};

Scene sceneOf(const Case& c) {
  auto scene = makeProceduralScene(c.desc);
  EXPECT_TRUE(scene) << scene.error().message;
  return std::move(*scene);
}

RenderResult render(const Case& c, RenderCache* cache) {
  auto r = renderOffscreen(gpu(), compiler(), sceneOf(c),
                           {.width = c.size, .height = c.size, .normalAov = c.aov, .cache = cache});
  EXPECT_TRUE(r) << r.error().message;
  return std::move(*r);
}

bool sameImage(const ImageData& a, const ImageData& b) {
  return a.width == b.width && a.height == b.height && a.pixels == b.pixels;
}

// The series: shapes, methods, sizes and the AOV mixed, with repeats of each.
std::vector<Case> series() {
  std::vector<Case> out;
  const ShapeKind shapes[] = {ShapeKind::Sphere, ShapeKind::Plane, ShapeKind::Torus};
  const BumpMethod methods[] = {BumpMethod::NormalMap, BumpMethod::Flat, BumpMethod::BlinnHeight,
                                BumpMethod::NormalMap, BumpMethod::SurfaceGradient};
  for (int i = 0; i < 10; ++i) {
    Case c{.size = i % 3 == 2 ? 48u : 32u, .aov = i % 4 == 1};
    c.desc.shape = shapes[i % 3];
    c.desc.method = methods[i % 5];
    c.desc.normalMapSize = 64;
    c.desc.height.frequency = i < 5 ? 3.0f : 4.0f;  // two contents of each map
    c.desc.sphere.segmentsU = c.desc.torus.segmentsU = 32;
    c.desc.sphere.segmentsV = c.desc.torus.segmentsV = 16;
    out.push_back(c);
  }
  return out;
}

TEST_F(RenderCacheTest, ABatchDrawsTheSamePixelsAndCreatesEachThingOnce) {
  const std::vector<Case> cases = series();
  RenderCache cache;
  std::set<std::string> variants;  // counted from the uncached renders' own report
  std::set<std::string> textures;  // distinct (pixels, format, sampling) of the bump textures
  std::set<std::string> targets;
  int draws = 0, textureUses = 0;
  for (const Case& c : cases) {
    const RenderResult alone = render(c, nullptr);
    const RenderResult batched = render(c, &cache);
    EXPECT_TRUE(sameImage(alone.color, batched.color)) << bumpMethodName(c.desc.method);
    EXPECT_TRUE(sameImage(alone.normals, batched.normals)) << bumpMethodName(c.desc.method);
    for (const DrawInfo& d : alone.draws) variants.insert(d.variantKey), ++draws;
    targets.insert(std::to_string(c.size) + (c.aov ? "+aov" : ""));
    for (const SceneObject& obj : sceneOf(c).objects) {
      const Material& m = obj.material;
      const ImageData* img =
          m.method == BumpMethod::NormalMap ? m.normalMap.get()
          : m.method == BumpMethod::BlinnHeight || m.method == BumpMethod::SurfaceGradient
              ? m.heightMap.get()
              : nullptr;
      if (!img) continue;
      ++textureUses;
      textures.insert(
          std::string(bumpMethodName(m.method)) + std::to_string(img->width) +
          std::string(reinterpret_cast<const char*>(img->pixels.data()), img->pixels.size()));
    }
  }
  const RenderCacheStats& s = cache.stats();
  std::printf(
      "%zu renders, %d draws: %d pipelines (%zu variants), %d textures (%zu contents), %d "
      "targets\n",
      cases.size(), draws, s.pipelinesCreated, variants.size(), s.texturesCreated, textures.size(),
      s.targetsCreated);
  ASSERT_LT(variants.size(), std::size_t(draws)) << "the series must repeat variants to show reuse";
  ASSERT_LT(textures.size(), std::size_t(textureUses));
  EXPECT_EQ(s.pipelinesCreated, int(variants.size()));
  EXPECT_EQ(s.pipelinesCreated + s.pipelinesReused, draws);
  EXPECT_EQ(s.texturesCreated, int(textures.size()));
  EXPECT_EQ(s.texturesCreated + s.texturesReused, textureUses);
  EXPECT_EQ(s.targetsCreated, int(targets.size()));
  EXPECT_EQ(s.targetsCreated + s.targetsReused, int(cases.size()));
}

// A scene that fails after one of its textures was recorded (its second object's material has no
// normal map) submits nothing: the texture must not be handed to the next scene.
TEST_F(RenderCacheTest, AFailedSceneLeavesNoUnuploadedTexture) {
  Case c{.size = 32, .aov = false};
  c.desc.normalMapSize = 64;
  RenderCache cache;
  Scene broken = sceneOf(c);
  broken.objects.push_back(broken.objects[0]);
  broken.objects[1].name = "no-map";
  broken.objects[1].material.normalMap.reset();
  auto failed =
      renderOffscreen(gpu(), compiler(), broken, {.width = 32, .height = 32, .cache = &cache});
  ASSERT_FALSE(failed);
  EXPECT_NE(failed.error().message.find("has no normal map"), std::string::npos)
      << failed.error().message;
  EXPECT_EQ(cache.stats().texturesCreated, 1);

  const RenderResult batched = render(c, &cache);
  EXPECT_EQ(cache.stats().texturesCreated, 2) << "the failed scene's texture was reused";
  EXPECT_EQ(cache.stats().texturesReused, 0);
  EXPECT_TRUE(sameImage(batched.color, render(c, nullptr).color));
}

// An exception on the way from recording a texture to its upload (a fill's bad_alloc, say) leaves
// the texture out of the cache, as an Error does (PendingScope, which GpuScene::create holds): the
// next request for the same pixels makes it again.
TEST_F(RenderCacheTest, AnExceptionBeforeTheUploadLeavesNoUnuploadedTexture) {
  auto source = std::make_shared<ImageData>(ImageData::make(16, 16, 4, PixelType::U8));
  for (std::size_t i = 0; i < source->pixels.size(); ++i) source->pixels[i] = std::byte(i * 7);
  const TextureDesc desc{.format = VK_FORMAT_R8G8B8A8_UNORM, .name = "cache-test"};
  RenderCache cache;
  int made = 0;
  const auto request = [&](UploadBatch& batch) {
    auto texture = cache.texture(source, "recipe", [&]() -> Result<Texture> {
      ++made;
      return Texture::create(batch, gpu(), *source, desc);
    });
    ASSERT_TRUE(texture) << texture.error().message;
  };
  try {
    RenderCache::PendingScope pending(cache);
    UploadBatch batch(gpu());
    request(batch);
    throw std::runtime_error("out of memory before the submit");
  } catch (const std::runtime_error&) {
  }
  EXPECT_EQ(made, 1);
  {
    RenderCache::PendingScope pending(cache);
    UploadBatch batch(gpu());
    request(batch);
    ASSERT_TRUE(batch.submit());
    pending.commit();
  }
  EXPECT_EQ(made, 2) << "the texture whose upload never ran was handed out";
  {  // committed: now it is reused
    RenderCache::PendingScope pending(cache);
    UploadBatch batch(gpu());
    request(batch);
    pending.commit();
  }
  EXPECT_EQ(made, 2);
  EXPECT_EQ(cache.stats().texturesReused, 1);
}

}  // namespace
}  // namespace wrinkle::test
