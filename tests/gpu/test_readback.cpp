// The offscreen target: what is cleared reads back exactly; a known triangle covers exactly the
// pixels whose centres the rasterization rules put inside it.
#include <malloc.h>

#include <array>
#include <cmath>

#include "gpu_test.h"
#include "huge_pages.h"
#include "gpu/buffer.h"
#include "gpu/offscreen.h"
#include "oracle.h"
#include "gpu/pipeline.h"
#include "scene/procedural_scene.h"
#include "render/renderer.h"

namespace wrinkle::test {
namespace {

class Readback : public GpuTest {};

// Timed rendering records one GPU (timestamp), wall and CPU time per timed frame, none for the
// warm-up, and reads back the last frame (the same image as an untimed render).
// Every attachment and readback buffer against the device's own limits, before anything is
// allocated: RGBA32F normals at 11585^2 (2.0 GiB) pass the 16384 per-side limit but not lavapipe's
// 2 GiB maxMemoryAllocationSize (they failed late in vkBindImageMemory). The figures come from
// the device, so the test asks it rather than assuming lavapipe's.
TEST_F(Readback, TargetSizeIsCheckedAgainstTheDevicesLimitsForEveryAttachment) {
  const Capabilities& caps = gpu().capabilities();
  ASSERT_GT(caps.maxMemoryAllocationSize, 0u);
  // The smallest square whose RGBA32F attachment exceeds one allocation, if within the side limit.
  const auto side =
      std::uint32_t(std::ceil(std::sqrt(double(caps.maxMemoryAllocationSize) / 16.0))) + 1;
  if (side > kMaxTargetSize)
    GTEST_SKIP() << "this device allocates " << caps.maxMemoryAllocationSize << " bytes at once";
  EXPECT_TRUE(checkOffscreenTarget(gpu(), {512, 512, true}));
  EXPECT_TRUE(checkOffscreenTarget(gpu(), {side, side, false})) << "RGBA8 and D32 at that size fit";
  Status s = checkOffscreenTarget(gpu(), {side, side, true});
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message.find("normal"), std::string::npos) << s.error().message;
  EXPECT_NE(s.error().message.find("maxMemoryAllocationSize"), std::string::npos)
      << s.error().message;
  // And renderOffscreen refuses it the same way instead of failing in the driver.
  auto scene = makeProceduralScene({.method = BumpMethod::Flat});
  ASSERT_TRUE(scene);
  auto r = renderOffscreen(gpu(), compiler(), *scene,
                           {.width = side, .height = side, .normalAov = true});
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("maxMemoryAllocationSize"), std::string::npos)
      << r.error().message;
}

TEST_F(Readback, TimedFramesRecordEachTimeOncePerFrame) {
  auto scene = makeProceduralScene({.shape = ShapeKind::Sphere, .method = BumpMethod::Flat});
  ASSERT_TRUE(scene);
  auto timed = renderOffscreen(gpu(), compiler(), *scene, {.width = 64, .height = 64, .warmupFrames = 2, .timedFrames = 3});
  auto once = renderOffscreen(gpu(), compiler(), *scene, {.width = 64, .height = 64});
  ASSERT_TRUE(timed && once);
  ASSERT_TRUE(gpu().capabilities().timestamps) << "lavapipe has timestamps on its graphics queue";
  EXPECT_EQ(timed->gpuMs.size(), 3u);
  EXPECT_EQ(timed->wallMs.size(), 3u);
  EXPECT_EQ(timed->cpuMs.size(), 3u);
  for (std::size_t i = 0; i < timed->wallMs.size(); ++i) {
    EXPECT_GT(timed->gpuMs[i], 0.0);
    EXPECT_GT(timed->wallMs[i], 0.0);
    EXPECT_GT(timed->cpuMs[i], 0.0) << "lavapipe rasterizes in this process";
  }
  EXPECT_TRUE(once->gpuMs.empty() && once->wallMs.empty() && once->cpuMs.empty());
  EXPECT_EQ(timed->color.pixels, once->color.pixels);
}

TEST_F(Readback, ClearedTargetReadsBackTheClearColourExactly) {
  // Clear values chosen as the exact sRGB decodings of these codes, so the sRGB attachment must
  // store exactly these bytes (a conversion off by one code shows up here).
  const std::array<std::uint8_t, 3> codes = {10, 128, 201};
  const glm::vec4 clear(srgbDecode(codes[0]), srgbDecode(codes[1]), srgbDecode(codes[2]), 1.0f);
  OffscreenTarget target(gpu(), {.width = 37, .height = 23, .normalAov = true});
  ASSERT_TRUE(gpu().submitAndWait([&](VkCommandBuffer cmd) {
    target.beginRendering(cmd, clear);
    target.endRenderingAndCopy(cmd);
  }));
  ImageData color = target.readColor();
  ImageData normals = target.readNormals();
  ASSERT_EQ(color.width, 37);
  ASSERT_EQ(color.height, 23);
  int wrong = 0;
  for (int y = 0; y < color.height; ++y)
    for (int x = 0; x < color.width; ++x) {
      const auto* p = color.data<std::uint8_t>() + (y * color.width + x) * 4;
      if (p[0] != codes[0] || p[1] != codes[1] || p[2] != codes[2] || p[3] != 255) ++wrong;
      const glm::vec4 n = pixelNormal(normals, x, y);
      if (n != glm::vec4(0.0f)) ++wrong;
    }
  EXPECT_EQ(wrong, 0);
}

// The window's format (the viewer renders in it to copy frames to its swapchain): the same sRGB
// codes come back, in RGBA order.
// A 1024^2 readback (4 MB, copied out of the mapped buffer) lies on huge pages from its first
// byte (core/huge_pages.h): two faults where it took 512 on the 4 KiB pages of its first 2 MiB.
TEST_F(Readback, LargeReadbackLiesOnHugePagesFromItsFirstByte) {
  if (!hugePagePlacementTestable()) GTEST_SKIP() << "transparent huge pages are off on this machine (or malloc is not glibc's: ASan)";
  mallopt(M_MMAP_THRESHOLD, 128 * 1024);  // glibc's default, which earlier tests' frees have raised
  const std::array<std::uint8_t, 3> codes = {10, 128, 201};
  const glm::vec4 clear(srgbDecode(codes[0]), srgbDecode(codes[1]), srgbDecode(codes[2]), 1.0f);
  OffscreenTarget target(gpu(), {.width = 1024, .height = 1024});
  ASSERT_TRUE(gpu().submitAndWait([&](VkCommandBuffer cmd) {
    target.beginRendering(cmd, clear);
    target.endRenderingAndCopy(cmd);
  }));
  const ImageData color = target.readColor();
  ASSERT_EQ(color.pixels.size(), std::size_t{4} << 20);
  std::size_t wrong = 0;
  for (std::size_t i = 0; i < color.pixels.size(); i += 4) {
    const auto* p = color.data<std::uint8_t>() + i;
    wrong += p[0] != codes[0] || p[1] != codes[1] || p[2] != codes[2] || p[3] != 255;
  }
  EXPECT_EQ(wrong, 0u);
  EXPECT_GE(hugePageBytesAround(color.pixels.data(), color.pixels.size()), std::size_t{4} << 20);
}

TEST_F(Readback, BgraTargetReadsBackAsRgba) {
  const std::array<std::uint8_t, 3> codes = {10, 128, 201};
  const glm::vec4 clear(srgbDecode(codes[0]), srgbDecode(codes[1]), srgbDecode(codes[2]), 1.0f);
  OffscreenTarget target(gpu(), {.width = 5, .height = 3, .colorFormat = VK_FORMAT_B8G8R8A8_SRGB});
  EXPECT_EQ(target.colorFormats(), std::vector<VkFormat>{VK_FORMAT_B8G8R8A8_SRGB});
  ASSERT_TRUE(gpu().submitAndWait([&](VkCommandBuffer cmd) {
    target.beginRendering(cmd, clear);
    target.endRenderingAndCopy(cmd);
  }));
  ImageData color = target.readColor();
  ASSERT_EQ(color.byteSize(), 5u * 3u * 4u);
  for (int i = 0; i < 15; ++i) {
    const auto* p = color.data<std::uint8_t>() + i * 4;
    ASSERT_EQ(std::vector<int>(p, p + 4), (std::vector<int>{codes[0], codes[1], codes[2], 255}))
        << "pixel " << i;
  }
}

// Whether the centre of pixel (x, y) lies inside the triangle, with its signed distance to the
// nearest edge in pixels (negative outside).
double centreInside(const std::array<glm::dvec2, 3>& v, int x, int y) {
  const glm::dvec2 c(x + 0.5, y + 0.5);
  double dmin = 1e9;
  // The triangle is counter-clockwise on screen with y down, i.e. clockwise in these coordinates;
  // take the orientation from the area so the test holds for either.
  const double area = (v[1].x - v[0].x) * (v[2].y - v[0].y) - (v[1].y - v[0].y) * (v[2].x - v[0].x);
  for (int i = 0; i < 3; ++i) {
    const glm::dvec2 a = v[i], b = v[(i + 1) % 3];
    const double cross = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
    dmin = std::min(dmin, (area > 0 ? cross : -cross) / glm::length(b - a));
  }
  return dmin;
}

TEST_F(Readback, TriangleCoversExactlyThePixelsWhoseCentresAreInside) {
  const int w = 24, h = 16;
  // Vertices on lavapipe's 1/256 sub-pixel grid (no snapping), with no pixel centre on an edge.
  const std::array<glm::dvec2, 3> v = {glm::dvec2(2.25, 1.75), glm::dvec2(5.5, 14.125), glm::dvec2(21.0625, 6.5)};
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      ASSERT_GT(std::abs(centreInside(v, x, y)), 1e-3) << "pixel centre on an edge: choose other vertices";

  auto vs = compiler().compileFile(WRINKLE_TEST_DATA_DIR "/shaders/gpu/triangle.vert", ShaderStage::Vertex);
  auto fs = compiler().compileFile(WRINKLE_TEST_DATA_DIR "/shaders/gpu/constant.frag", ShaderStage::Fragment);
  ASSERT_TRUE(vs) << vs.error().message;
  ASSERT_TRUE(fs) << fs.error().message;
  OffscreenTarget target(gpu(), {.width = w, .height = h});
  Pipeline pipeline(gpu(), {.vertexSpirv = &vs->spirv,
                            .fragmentSpirv = &fs->spirv,
                            .colorFormats = target.colorFormats(),
                            .depthFormat = kDepthFormat,
                            .cullMode = VK_CULL_MODE_NONE,
                            .depthTest = false,
                            .depthWrite = false,
                            .pushConstantSize = 32,
                            .name = "test.triangle"});
  const float pc[8] = {float(v[0].x), float(v[0].y), float(v[1].x), float(v[1].y),
                       float(v[2].x), float(v[2].y), float(w), float(h)};
  ASSERT_TRUE(gpu().submitAndWait([&](VkCommandBuffer cmd) {
    target.beginRendering(cmd, glm::vec4(0, 0, 0, 1));
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline.handle());
    vkCmdPushConstants(cmd, pipeline.layout(), VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0,
                       sizeof(pc), pc);
    vkCmdDraw(cmd, 3, 1, 0, 0);
    target.endRenderingAndCopy(cmd);
  }));
  ImageData img = target.readColor();

  int covered = 0, mismatches = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const bool expected = centreInside(v, x, y) > 0;
      const bool drawn = img.data<std::uint8_t>()[(y * w + x) * 4] == 255;
      covered += expected;
      if (expected != drawn) {
        ++mismatches;
        ADD_FAILURE() << "pixel (" << x << "," << y << "): expected " << (expected ? "covered" : "empty");
      }
    }
  EXPECT_EQ(mismatches, 0);
  EXPECT_GT(covered, 50);  // the triangle is not trivially small
  // A few pixels worked out by hand: the vertex corners' neighbours and the orientation (row 0 top).
  auto at = [&](int x, int y) { return img.data<std::uint8_t>()[(y * w + x) * 4] == 255; };
  EXPECT_TRUE(at(2, 2));    // centre (2.5, 2.5) just right of vertex 0's steep edge
  EXPECT_FALSE(at(1, 1));   // above-left of vertex 0
  EXPECT_TRUE(at(5, 13));   // near the bottom vertex: the bottom of the image is row 15
  EXPECT_FALSE(at(5, 1));   // centre (5.5, 1.5) is above the upper edge (y = 2.57 there)
  EXPECT_TRUE(at(20, 6));   // just left of the right vertex
  EXPECT_FALSE(at(22, 6));  // beyond it
}

// lavapipe's device memory is host memory: a buffer or image of 1 MiB or more is bound where its
// host address is 2 MiB-aligned, so that the first writes fault once per huge page
// (gpu/huge_page_memory.h). Checked on the mapping, and through the GPU: bytes written at the
// offset come back from a copy, so the offset is the one the buffer is bound at.
TEST_F(Readback, LargeHostBuffersStartOnAHugePageBoundaryAndCopyThroughIt) {
  const VkDeviceSize size = (VkDeviceSize{3} << 20) + 4096;  // not a whole number of huge pages
  Buffer src(gpu(), size, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, MemoryUsage::Upload, "test.hugeSrc");
  Buffer dst(gpu(), size, VK_BUFFER_USAGE_TRANSFER_DST_BIT, MemoryUsage::Readback, "test.hugeDst");
  for (const Buffer* b : {&src, &dst}) {
    ASSERT_NE(b->mapped(), nullptr);
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(b->mapped()) % (std::uintptr_t{2} << 20), 0u)
        << "lavapipe's memory is host memory, so the mapping is placed";
  }
  auto* in = static_cast<std::uint32_t*>(src.mapped());
  for (std::size_t i = 0; i < size / 4; ++i) in[i] = std::uint32_t(i * 2654435761u);
  ASSERT_TRUE(gpu().submitAndWait([&](VkCommandBuffer cmd) {
    const VkBufferCopy region{0, 0, size};
    vkCmdCopyBuffer(cmd, src.handle(), dst.handle(), 1, &region);
    barrierToHost(cmd, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT);
  }));
  dst.invalidate();
  const auto* out = static_cast<const std::uint32_t*>(dst.mapped());
  std::size_t wrong = 0;
  for (std::size_t i = 0; i < size / 4; ++i) wrong += out[i] != std::uint32_t(i * 2654435761u);
  EXPECT_EQ(wrong, 0u);
  // A small buffer is allocated as asked; it works the same.
  Buffer small(gpu(), 4096, VK_BUFFER_USAGE_TRANSFER_DST_BIT, MemoryUsage::Readback, "test.small");
  EXPECT_NE(small.mapped(), nullptr);
}

}  // namespace
}  // namespace wrinkle::test
