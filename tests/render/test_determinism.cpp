// Determinism: the same scene renders bit for bit the same, colour and float normal AOV, over
// repeated runs and on lavapipe devices with 1, 2 and 8 raster threads. lavapipe reads
// LP_NUM_THREADS when its instance is created, so each thread count gets its own Context in this
// process; the count in effect is checked by the raster threads it started.
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include "extremes.h"
#include "scene/procedural_scene.h"

namespace wrinkle::test {
namespace {

// Threads of this process whose name starts with "llvmpipe-" (lavapipe's raster threads; each
// names itself once it runs, so a count may lag its device's creation or destruction).
int rasterThreads() {
  int n = 0;
  for (const auto& task : std::filesystem::directory_iterator("/proc/self/task")) {
    std::ifstream comm(task.path() / "comm");
    std::string name;
    std::getline(comm, name);
    n += name.rfind("llvmpipe-", 0) == 0;
  }
  return n;
}

// The count once it is `expected`, or after 10 s, whatever it is then.
int waitForRasterThreads(int expected) {
  for (int i = 0; i < 1000 && rasterThreads() != expected; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  return rasterThreads();
}

std::vector<Scene> scenes() {
  std::vector<Scene> out;
  const ProceduralSceneDesc descs[] = {
      {.shape = ShapeKind::Sphere, .method = BumpMethod::NormalMap},
      {.shape = ShapeKind::Plane,
       .method = BumpMethod::SurfaceGradient,
       .height = {.function = HeightFunction::Bricks, .amplitude = 0.02f, .frequency = 4.0f}},
      {.shape = ShapeKind::Torus,
       .method = BumpMethod::BlinnHeight,
       .heightFilter = HeightFilter::Gather},
      {.shape = ShapeKind::Sphere,
       .method = BumpMethod::Displaced,
       .displacedSegments = 64,
       .displacement = Displacement::Tessellation},
      {.shape = ShapeKind::Cone,
       .method = BumpMethod::NormalMapCotangent,
       .precision = ShadingPrecision::Fp16}};
  for (ProceduralSceneDesc d : descs) {
    d.normalMapSize = 128;
    auto scene = makeProceduralScene(d);
    EXPECT_TRUE(scene) << scene.error().message;
    if (scene) out.push_back(std::move(*scene));
  }
  return out;
}

RenderResult renderOn(Context& ctx, const Scene& scene) {
  auto r = renderOffscreen(ctx, compiler(), scene, {.width = 96, .height = 80, .normalAov = true});
  EXPECT_TRUE(r) << r.error().message;
  return r ? std::move(*r) : RenderResult{};
}

TEST_F(GpuTest, DeterminismOverRunsAndRasterThreadCounts) {
  const std::vector<Scene> all = scenes();
  std::vector<RenderResult> reference;
  for (const Scene& s : all) reference.push_back(renderOn(gpu(), s));
  for (std::size_t i = 0; i < all.size(); ++i) {
    const RenderResult again = renderOn(gpu(), all[i]);
    EXPECT_EQ(again.color.pixels, reference[i].color.pixels)
        << "scene " << i << ": colour, second run";
    EXPECT_EQ(again.normals.pixels, reference[i].normals.pixels)
        << "scene " << i << ": AOV, second run";
  }
  const char* before = std::getenv("LP_NUM_THREADS");
  const std::string saved = before ? before : "";
  const int running = rasterThreads();  // the suite's own device's
  for (int threads : {1, 2, 8}) {
    // The previous device's threads end shortly after it.
    waitForRasterThreads(running);
    setenv("LP_NUM_THREADS", std::to_string(threads).c_str(), 1);
    auto ctx = Context::create({.validation = true});
    ASSERT_TRUE(ctx) << ctx.error().message;
    EXPECT_EQ(waitForRasterThreads(running + threads) - running, threads)
        << "the new device's raster threads";
    for (std::size_t i = 0; i < all.size(); ++i) {
      const RenderResult r = renderOn(**ctx, all[i]);
      EXPECT_EQ(r.color.pixels, reference[i].color.pixels)
          << "scene " << i << ": colour, " << threads << " threads";
      EXPECT_EQ(r.normals.pixels, reference[i].normals.pixels)
          << "scene " << i << ": AOV, " << threads << " threads";
    }
    EXPECT_EQ((*ctx)->validationMessages().size(), 0u);
  }
  if (before)
    setenv("LP_NUM_THREADS", saved.c_str(), 1);
  else
    unsetenv("LP_NUM_THREADS");
}

}  // namespace
}  // namespace wrinkle::test
