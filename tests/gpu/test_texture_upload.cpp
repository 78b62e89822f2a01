// The two ways a texture reaches the device (Texture::create): written in place into a mapped
// LINEAR image on a CPU device (lavapipe), or through a staging buffer and a copy (any device;
// ContextOptions::stagedTextures forces it). Every level of every format must read back as the
// same texels either way, at the driver's own row pitches, and a render must not change by a bit.
// Buffers likewise (UploadBatch::buffer): written in place on a CPU device, or staged
// (ContextOptions::stagedBuffers), the same bytes either way.
#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>
#include <vector>

#include "gltf/import.h"
#include "gpu/buffer.h"
#include "gpu/texture.h"
#include "gpu_test.h"
#include "render/renderer.h"
#include "scene/procedural_scene.h"
#include "temp_dir.h"

namespace wrinkle::test {
namespace {

// A second device on the suite's, with every texture and buffer staged.
class TextureUpload : public GpuTest {
 protected:
  static void SetUpTestSuite() {
    ContextOptions options{.validation = true, .stagedTextures = true, .stagedBuffers = true};
    if (const char* d = std::getenv("WRINKLE_TEST_DEVICE")) options.device = d;
    auto created = Context::create(options);
    ASSERT_TRUE(created) << created.error().message;
    staged_ = std::move(*created);
  }
  static void TearDownTestSuite() { staged_.reset(); }
  static Context& staged() { return *staged_; }
  void TearDown() override {
    EXPECT_EQ(staged_->validationMessages().size(), 0u)
        << "validation messages on the staged device";
    staged_->resetValidationMessages();
    GpuTest::TearDown();
  }
  static inline std::unique_ptr<Context> staged_;
};

ImageData noise(int width, int height, int channels, PixelType type, std::uint32_t seed) {
  ImageData image = ImageData::make(width, height, channels, type);
  if (type == PixelType::F32) {
    for (std::size_t i = 0; i < image.pixels.size() / 4; ++i) {
      seed = seed * 1664525u + 1013904223u;
      image.data<float>()[i] = float(seed >> 8) / float(1 << 24) * 2.0f - 0.5f;
    }
    return image;
  }
  for (std::byte& b : image.pixels) {
    seed = seed * 1664525u + 1013904223u;
    b = std::byte(seed >> 24);
  }
  return image;
}

// Every level of `tex` copied into a buffer at `layout`'s tight offsets (vkCmdCopyImageToBuffer:
// the driver reads its own layout of the image, whichever tiling).
std::vector<std::byte> readLevels(Context& ctx, const Texture& tex, const MipChainLayout& layout) {
  Buffer out(ctx, layout.size, VK_BUFFER_USAGE_TRANSFER_DST_BIT, MemoryUsage::Readback,
             "test.levels");
  const VkImage image = tex.image().handle();
  Status s = ctx.submitAndWait([&](VkCommandBuffer cmd) {
    transitionImage(cmd, image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
                    VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_PIPELINE_STAGE_2_NONE,
                    VK_ACCESS_2_NONE, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT);
    std::vector<VkBufferImageCopy> copies;
    for (const UploadBatch::ImageRegion& r : layout.regions)
      copies.push_back({.bufferOffset = r.offset,
                        .imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, r.mipLevel, 0, 1},
                        .imageExtent = {r.width, r.height, 1}});
    vkCmdCopyImageToBuffer(cmd, image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, out.handle(),
                           std::uint32_t(copies.size()), copies.data());
    barrierToHost(cmd, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT);
    transitionImage(cmd, image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                    VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_PIPELINE_STAGE_2_COPY_BIT,
                    VK_ACCESS_2_NONE, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
                    VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
  });
  EXPECT_TRUE(s) << s.error().message;
  out.invalidate();
  std::vector<std::byte> bytes(layout.size);
  std::memcpy(bytes.data(), out.mapped(), bytes.size());
  return bytes;
}

bool isCpuDevice(const Context& ctx) {
  return ctx.deviceSummary().type == VK_PHYSICAL_DEVICE_TYPE_CPU;
}

// On lavapipe the common texture formats are written in place; a staged context never is.
TEST_F(TextureUpload, CpuDeviceWritesInPlaceAndStagedContextCopies) {
  EXPECT_EQ(gpu().capabilities().hostWrittenTextures, isCpuDevice(gpu()));
  EXPECT_FALSE(staged().capabilities().hostWrittenTextures);
  for (VkFormat format :
       {VK_FORMAT_R8G8B8A8_UNORM, VK_FORMAT_R8G8B8A8_SRGB, VK_FORMAT_R8G8_UNORM}) {
    const int channels = format == VK_FORMAT_R8G8_UNORM ? 2 : 3;
    const ImageData pixels = noise(64, 32, channels, PixelType::U8, 5);
    const TextureDesc desc{.format = format, .name = "test.inPlace"};
    auto inPlace = Texture::create(gpu(), pixels, desc);
    auto copied = Texture::create(staged(), pixels, desc);
    ASSERT_TRUE(inPlace && copied);
    if (isCpuDevice(gpu())) {
      EXPECT_TRUE(inPlace->hostWritten()) << "format " << format;
    }
    EXPECT_FALSE(copied->hostWritten()) << "format " << format;
  }
}

// Odd sizes, whose small levels have rows that lavapipe pads (a row narrower than 64 bytes takes
// 64), every supported format, box and normal-map levels, with and without a chain.
TEST_F(TextureUpload, EveryLevelReadsBackTheSameInPlaceAndStaged) {
  struct Case {
    VkFormat format;
    int channels;
    PixelType type;
    int width, height;
    MipFilter filter;
    bool mipmaps;
  };
  const Case cases[] = {
      {VK_FORMAT_R8G8B8A8_UNORM, 3, PixelType::U8, 37, 20, MipFilter::NormalMap, true},
      {VK_FORMAT_R8G8B8A8_UNORM, 4, PixelType::U8, 20, 37, MipFilter::Box, true},
      {VK_FORMAT_R8G8B8A8_SRGB, 3, PixelType::U8, 300, 7, MipFilter::Box, true},
      {VK_FORMAT_R8G8B8A8_SRGB, 4, PixelType::U8, 64, 64, MipFilter::Box, false},
      {VK_FORMAT_R8G8_UNORM, 2, PixelType::U8, 33, 17, MipFilter::NormalMap, true},
      {VK_FORMAT_R8_UNORM, 1, PixelType::U8, 1, 9, MipFilter::Box, true},
      {VK_FORMAT_R16_UNORM, 1, PixelType::U16, 19, 23, MipFilter::Box, true},
      {VK_FORMAT_R16G16B16A16_UNORM, 3, PixelType::U16, 16, 5, MipFilter::NormalMap, true},
      {VK_FORMAT_R16G16B16A16_SFLOAT, 4, PixelType::F32, 21, 5, MipFilter::Box, true},
      {VK_FORMAT_R32_SFLOAT, 1, PixelType::F32, 13, 11, MipFilter::Box, true},
  };
  int inPlace = 0;
  for (const Case& c : cases) {
    const std::string what = "format " + std::to_string(c.format) + ", " + std::to_string(c.width) +
                             "x" + std::to_string(c.height);
    const ImageData pixels =
        noise(c.width, c.height, c.channels, c.type, std::uint32_t(c.format + c.width));
    const TextureDesc desc{
        .format = c.format, .mipmaps = c.mipmaps, .mipFilter = c.filter, .name = "test.levels"};
    const MipChainLayout layout =
        mipChainLayout(std::uint32_t(c.width), std::uint32_t(c.height), c.format, c.mipmaps);
    std::vector<std::byte> expected(layout.size);
    writeMipChain(pixels, desc, layout, expected);
    auto a = Texture::create(gpu(), pixels, desc);
    auto b = Texture::create(staged(), pixels, desc);
    ASSERT_TRUE(a && b) << what;
    inPlace += a->hostWritten();
    // Bytes between levels (alignment) are not part of any level: compare level by level.
    const std::vector<std::byte> readA = readLevels(gpu(), *a, layout),
                                 readB = readLevels(staged(), *b, layout);
    for (std::size_t m = 0; m < layout.regions.size(); ++m) {
      const auto& r = layout.regions[m];
      const std::size_t from = std::size_t(r.offset),
                        size = std::size_t(layout.rowPitches[m]) * r.height;
      const auto level = [&](const std::vector<std::byte>& v) {
        return std::vector<std::byte>(v.begin() + std::ptrdiff_t(from),
                                      v.begin() + std::ptrdiff_t(from + size));
      };
      EXPECT_EQ(level(readA), level(expected))
          << what << ", level " << m << (a->hostWritten() ? " (in place)" : "");
      EXPECT_EQ(level(readB), level(expected)) << what << ", level " << m << " (staged)";
    }
  }
  if (isCpuDevice(gpu())) {
    EXPECT_GE(inPlace, 4) << "textures written in place on " << gpu().deviceSummary().name;
  }
}

// The bytes a device buffer holds, copied out by the device.
std::vector<std::byte> readBuffer(Context& ctx, const Buffer& buffer, std::size_t size) {
  Buffer out(ctx, size, VK_BUFFER_USAGE_TRANSFER_DST_BIT, MemoryUsage::Readback, "test.bufferOut");
  Status s = ctx.submitAndWait([&](VkCommandBuffer cmd) {
    const VkBufferCopy region{.size = size};
    vkCmdCopyBuffer(cmd, buffer.handle(), out.handle(), 1, &region);
    barrierToHost(cmd, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT);
  });
  EXPECT_TRUE(s) << s.error().message;
  out.invalidate();
  std::vector<std::byte> bytes(size);
  std::memcpy(bytes.data(), out.mapped(), size);
  return bytes;
}

// On lavapipe a buffer's bytes go straight into it, with nothing left for submit() to copy; a
// staged context copies. The device reads the same bytes either way.
TEST_F(TextureUpload, CpuDeviceWritesBuffersInPlaceAndStagedContextCopies) {
  EXPECT_EQ(gpu().capabilities().hostWrittenBuffers, isCpuDevice(gpu()));
  EXPECT_FALSE(staged().capabilities().hostWrittenBuffers);
  const ImageData bytes = noise(3 << 18, 1, 1, PixelType::U8, 11);  // 768 KiB, and a small one
  for (std::size_t size : {bytes.pixels.size(), std::size_t{20}}) {
    const std::span<const std::byte> data(bytes.pixels.data(), size);
    for (Context* ctx : {&gpu(), &staged()}) {
      UploadBatch batch(*ctx);
      const Buffer buffer =
          batch.buffer(data, VK_BUFFER_USAGE_VERTEX_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT,
                       "test.buffer");
      const bool inPlace = ctx->capabilities().hostWrittenBuffers;
      EXPECT_EQ(batch.stagedBuffers(), inPlace ? 0u : 1u) << size << " bytes";
      ASSERT_TRUE(batch.submit());
      EXPECT_TRUE(readBuffer(*ctx, buffer, size) ==
                  std::vector<std::byte>(data.begin(), data.end()))
          << size << " bytes" << (inPlace ? " (in place)" : " (staged)");
    }
  }
}

RenderResult renderOn(Context& ctx, const Scene& scene, std::uint32_t size);

// `pixels` as a JPEG file's bytes (written through writeImage).
std::vector<std::byte> jpegBytes(const ImageData& pixels) {
  TempDir dir;
  const std::filesystem::path path = dir.path() / "texture.jpg";
  const Status written = writeImage(path, pixels);
  EXPECT_TRUE(written) << written.error().message;
  std::ifstream in(path, std::ios::binary);
  std::vector<std::byte> bytes;
  for (std::istreambuf_iterator<char> it(in), end; it != end; ++it) bytes.push_back(std::byte(*it));
  return bytes;
}

// A JPEG whose decoding waited for its texture (ImageData::encoded, as `wrinkle render` loads
// one): decoded into level 0 where it lies and its levels made from there when the batch is
// submitted, written in place (lavapipe) and staged, at a size whose linear rows are tight and at
// sizes whose rows lavapipe pads (decoded apart first): every level reads back as the texture of
// the decoded image, and the batch reports one decode per image.
TEST_F(TextureUpload, AJpegDecodedIntoItsTextureIsTheTextureOfItsPixels) {
  const int sides[][2] = {{64, 32}, {67, 33}, {1, 1}, {2048, 1024}};
  const TextureDesc descs[] = {
      {.format = VK_FORMAT_R8G8B8A8_SRGB, .name = "test.colour"},
      {.format = VK_FORMAT_R8G8B8A8_UNORM,
       .mipFilter = MipFilter::NormalMap,
       .name = "test.normal"},
      {.format = VK_FORMAT_R8G8B8A8_UNORM, .mipmaps = false, .name = "test.noMips"},
  };
  for (const auto& side : sides) {
    const std::vector<std::byte> bytes = jpegBytes(noise(side[0], side[1], 3, PixelType::U8, 9));
    const Result<std::optional<ImageData>> deferred = deferImageDecode(bytes, "test.jpg");
    ASSERT_TRUE(deferred && deferred->has_value());
    const Result<ImageData> decoded = readImageFromMemory(bytes, "test.jpg");
    ASSERT_TRUE(decoded) << decoded.error().message;
    for (const TextureDesc& desc : descs)
      for (Context* ctx : {&gpu(), &staged()}) {
        const std::string what = std::to_string(side[0]) + "x" + std::to_string(side[1]) + " " +
                                 desc.name + (ctx == &staged() ? " (staged)" : " (in place)");
        UploadBatch batch(*ctx);
        auto fromJpeg = Texture::create(batch, *ctx, **deferred, desc);
        ASSERT_TRUE(fromJpeg) << fromJpeg.error().message;
        const Status submitted = batch.submit();
        ASSERT_TRUE(submitted) << submitted.error().message;
        EXPECT_EQ(batch.fillReport().decodes, 1) << what;
        auto fromPixels = Texture::create(*ctx, *decoded, desc);
        ASSERT_TRUE(fromPixels) << fromPixels.error().message;
        const MipChainLayout layout = mipChainLayout(std::uint32_t(side[0]), std::uint32_t(side[1]),
                                                     desc.format, desc.mipmaps);
        const std::vector<std::byte> a = readLevels(*ctx, *fromJpeg, layout),
                                     b = readLevels(*ctx, *fromPixels, layout);
        // Level by level: the bytes between levels (alignment) belong to none.
        for (std::size_t m = 0; m < layout.regions.size(); ++m) {
          const auto from = std::ptrdiff_t(layout.regions[m].offset),
                     size = std::ptrdiff_t(layout.rowPitches[m] * layout.regions[m].height);
          EXPECT_TRUE(std::equal(a.begin() + from, a.begin() + from + size, b.begin() + from))
              << what << ", level " << m;
        }
      }
  }
}

// A deferred JPEG that does not decode fails the batch's submit with an Error that names the
// image and says it is the input's fault (Error::badInput: `wrinkle render` exits 2).
TEST_F(TextureUpload, AJpegThatDoesNotDecodeFailsTheUploadAsBadInput) {
  std::vector<std::byte> bytes = jpegBytes(noise(64, 32, 3, PixelType::U8, 3));
  bytes.resize(bytes.size() / 2);
  const Result<std::optional<ImageData>> deferred = deferImageDecode(bytes, "scene.glb: images[4]");
  ASSERT_TRUE(deferred && deferred->has_value());
  UploadBatch batch(gpu());
  auto tex = Texture::create(batch, gpu(), **deferred, {.name = "test.cut"});
  ASSERT_TRUE(tex) << tex.error().message;
  const Status s = batch.submit();
  ASSERT_FALSE(s);
  EXPECT_TRUE(s.error().badInput);
  EXPECT_NE(s.error().message.find("scene.glb: images[4]: truncated JPEG"), std::string::npos)
      << s.error().message;
}

// A glTF scene whose JPEGs wait for their textures (tests/data/gltf-images: the JPEG as base
// colour and normal map) renders exactly as the scene decoded at load.
TEST_F(TextureUpload, ASceneWhoseJpegsWaitRendersAsOneDecodedAtLoad) {
  for (const char* file : {"embedded.glb", "external.gltf"}) {
    const std::string path = std::string(WRINKLE_TEST_DATA_DIR) + "/gltf-images/" + file;
    auto now = loadGltf(path);
    GltfLoadReport report;
    auto later = loadGltf(path, {.decodeImagesAtUpload = true}, &report);
    ASSERT_TRUE(now && later) << (now ? later.error().message : now.error().message);
    EXPECT_EQ(report.imagesDeferred, 1) << file;
    for (Context* ctx : {&gpu(), &staged()}) {
      const RenderResult a = renderOn(*ctx, *now, 96), b = renderOn(*ctx, *later, 96);
      ASSERT_FALSE(a.color.pixels.empty());
      EXPECT_EQ(a.color.pixels, b.color.pixels) << file;
      EXPECT_EQ(a.normals.pixels, b.normals.pixels) << file;
      EXPECT_EQ(b.times.imagesDecoded, 2) << file;  // the JPEG as base colour and as normal map
    }
  }
}

RenderResult renderOn(Context& ctx, const Scene& scene, std::uint32_t size) {
  auto r =
      renderOffscreen(ctx, compiler(), scene, {.width = size, .height = size, .normalAov = true});
  EXPECT_TRUE(r) << r.error().message;
  return r ? std::move(*r) : RenderResult{};
}

// A glTF with a base colour and a normal map (1024^2 PNGs), and a procedural normal-mapped sphere,
// at sizes that sample from level 0 down to the small levels: the same pixels, colour and AOV,
// with textures and vertex and index buffers written in place and staged.
TEST_F(TextureUpload, RendersAreIdenticalInPlaceAndStaged) {
  std::vector<Scene> scenes;
  auto gltf = loadGltf(WRINKLE_ASSETS_DIR "/gltf/NormalTangentTest/glTF/NormalTangentTest.gltf");
  ASSERT_TRUE(gltf) << gltf.error().message;
  scenes.push_back(std::move(*gltf));
  auto sphere = makeProceduralScene(
      {.shape = ShapeKind::Sphere, .method = BumpMethod::NormalMap, .normalMapSize = 256});
  ASSERT_TRUE(sphere) << sphere.error().message;
  scenes.push_back(std::move(*sphere));
  for (std::size_t i = 0; i < scenes.size(); ++i)
    for (std::uint32_t size : {256u, 40u}) {
      const RenderResult a = renderOn(gpu(), scenes[i], size),
                         b = renderOn(staged(), scenes[i], size);
      ASSERT_FALSE(a.color.pixels.empty());
      EXPECT_EQ(a.color.pixels, b.color.pixels) << "scene " << i << " at " << size << ": colour";
      EXPECT_EQ(a.normals.pixels, b.normals.pixels) << "scene " << i << " at " << size << ": AOV";
    }
}

}  // namespace
}  // namespace wrinkle::test
