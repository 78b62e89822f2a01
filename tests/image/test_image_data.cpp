// Pixel containers and image files (OpenImageIO): round trips, alpha kept as stored, and failures
// that name the file and leave nothing behind.
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "image/image_data.h"

// OpenImageIO 2.4.7 leaks one error string per truncated PNG: PNGInput's libpng read callback
// copies geterror() into a std::string and libpng then longjmps past its destructor. Not ours to
// fix; LeakSanitizer reads this hook (no effect without -fsanitize). OIIO has no frame pointers, so
// the fast unwinder's stack ends at geterror, the only frame this can name.
extern "C" const char* __lsan_default_suppressions() {
  return "leak:OpenImageIO_v2_4::ImageInput::geterror\n";
}

namespace wrinkle {
namespace {

namespace fs = std::filesystem;

bool contains(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}

std::vector<std::string> listFolder(const fs::path& dir) {
  std::vector<std::string> names;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir)) {
    names.push_back(entry.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

class ImageFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("wrinkle-image-test-" + std::to_string(::getpid()) + "-" + info->name());
    fs::remove_all(dir_);
    ASSERT_TRUE(fs::create_directories(dir_));
  }
  void TearDown() override {
    std::error_code ignored;
    fs::remove_all(dir_, ignored);
  }

  fs::path dir_;
};

// A pattern that differs per pixel and channel, so a swapped axis, channel or byte order shows.
template <class T>
ImageData pattern(int width, int height, int channels, PixelType type, T (*value)(int)) {
  ImageData image = ImageData::make(width, height, channels, type);
  T* p = image.data<T>();
  for (int i = 0; i < width * height * channels; ++i) p[i] = value(i);
  return image;
}

void expectSameImage(const ImageData& actual, const ImageData& expected) {
  EXPECT_EQ(actual.width, expected.width);
  EXPECT_EQ(actual.height, expected.height);
  EXPECT_EQ(actual.channels, expected.channels);
  EXPECT_EQ(actual.type, expected.type);
  ASSERT_EQ(actual.pixels.size(), expected.pixels.size());
  // Byte comparison: bit exact, including float signs and values half precision cannot hold.
  const auto mismatch =
      std::mismatch(actual.pixels.begin(), actual.pixels.end(), expected.pixels.begin());
  EXPECT_TRUE(mismatch.first == actual.pixels.end())
      << "first difference at byte " << (mismatch.first - actual.pixels.begin());
}

TEST(ImageDataTest, PixelTypeSizes) {
  EXPECT_EQ(pixelTypeSize(PixelType::U8), sizeof(std::uint8_t));
  EXPECT_EQ(pixelTypeSize(PixelType::U16), sizeof(std::uint16_t));
  EXPECT_EQ(pixelTypeSize(PixelType::F32), sizeof(float));
}

TEST(ImageDataTest, MakeAllocatesZeroedPixels) {
  const ImageData image = ImageData::make(3, 5, 2, PixelType::U16);
  EXPECT_EQ(image.rowBytes(), 3u * 2u * 2u);
  ASSERT_EQ(image.pixels.size(), 3u * 5u * 2u * 2u);
  EXPECT_TRUE(std::all_of(image.pixels.begin(), image.pixels.end(),
                          [](std::byte b) { return b == std::byte{0}; }));
}

TEST(ImageDataTest, AtNormalizesIntegersAndAddressesRowMajor) {
  ImageData a = ImageData::make(4, 3, 2, PixelType::U8);
  a.data<std::uint8_t>()[(2 * 4 + 1) * 2 + 1] = 51;  // pixel (1, 2), channel 1
  EXPECT_FLOAT_EQ(a.at(1, 2, 1), 51.0f / 255.0f);
  EXPECT_EQ(a.at(2, 1, 1), 0.0f);
  ImageData b = ImageData::make(2, 2, 1, PixelType::U16);
  b.data<std::uint16_t>()[3] = 65535;
  EXPECT_EQ(b.at(1, 1, 0), 1.0f);
  ImageData c = ImageData::make(2, 1, 3, PixelType::F32);
  c.data<float>()[5] = -2.5f;
  EXPECT_EQ(c.at(1, 0, 2), -2.5f);
}

TEST_F(ImageFileTest, RoundTripsRgba8Png) {
  const ImageData image = pattern<std::uint8_t>(7, 5, 4, PixelType::U8, [](int i) {
    return static_cast<std::uint8_t>(i % 4 == 3 ? 255 : i * 37);
  });
  const fs::path path = dir_ / "rgba8.png";
  ASSERT_TRUE(writeImage(path, image).ok());
  const Result<ImageData> read = readImage(path);
  ASSERT_TRUE(read.ok()) << read.error().message;
  expectSameImage(*read, image);
}

TEST_F(ImageFileTest, UnassociatedAlphaReadsBackAsWritten) {
  // Colour above alpha cannot be premultiplied data: OIIO must neither divide it on write nor
  // multiply it on read.
  ImageData image = ImageData::make(16, 16, 4, PixelType::U8);
  std::uint8_t* p = image.data<std::uint8_t>();
  for (int i = 0; i < 256; ++i) {
    p[4 * i] = 200;
    p[4 * i + 1] = static_cast<std::uint8_t>(255 - i);
    p[4 * i + 2] = static_cast<std::uint8_t>(i);
    p[4 * i + 3] = static_cast<std::uint8_t>(i);  // alpha 0..255, including 0
  }
  const fs::path path = dir_ / "alpha.png";
  ASSERT_TRUE(writeImage(path, image).ok());
  const Result<ImageData> read = readImage(path);
  ASSERT_TRUE(read.ok()) << read.error().message;
  expectSameImage(*read, image);

  // And the option does matter: asked for associated alpha, OIIO premultiplies.
  const Result<ImageData> premultiplied = readImage(path, {.unassociatedAlpha = false});
  ASSERT_TRUE(premultiplied.ok()) << premultiplied.error().message;
  const int x = 3, y = 4;  // pixel 67: alpha 67, red 200
  EXPECT_NEAR(premultiplied->at(x, y, 0), (200.0f / 255.0f) * (67.0f / 255.0f), 1.0f / 255.0f);
  EXPECT_EQ(premultiplied->at(x, y, 3), 67.0f / 255.0f);
}

TEST_F(ImageFileTest, RoundTripsU16Png) {
  // Values with distinct high and low bytes catch a byte-order mistake.
  const ImageData image = pattern<std::uint16_t>(9, 4, 3, PixelType::U16, [](int i) {
    return static_cast<std::uint16_t>(i == 0 ? 65535 : 0x0102 * i + 1);
  });
  const fs::path path = dir_ / "rgb16.png";
  ASSERT_TRUE(writeImage(path, image).ok());
  const Result<ImageData> read = readImage(path);
  ASSERT_TRUE(read.ok()) << read.error().message;
  expectSameImage(*read, image);
}

TEST_F(ImageFileTest, RoundTripsF32ExrBitExact) {
  // 1/3, 1e-8 and 1e6 are not representable in half: a HALF file would change them.
  const ImageData image = pattern<float>(6, 3, 4, PixelType::F32, [](int i) {
    const float values[] = {1.0f / 3.0f, -0.0f, 1e-8f, 1e6f, -7.25f, 0.1f, 65504.0f * 3.0f};
    return values[i % 7] * static_cast<float>(1 + i / 7);
  });
  const fs::path path = dir_ / "normals.exr";
  ASSERT_TRUE(writeImage(path, image).ok());
  const Result<ImageData> read = readImage(path);
  ASSERT_TRUE(read.ok()) << read.error().message;
  expectSameImage(*read, image);
}

TEST_F(ImageFileTest, WriteReplacesAnExistingFile) {
  const fs::path path = dir_ / "twice.png";
  ImageData image = ImageData::make(2, 2, 1, PixelType::U8);
  ASSERT_TRUE(writeImage(path, image).ok());
  image.data<std::uint8_t>()[2] = 99;
  ASSERT_TRUE(writeImage(path, image).ok());
  const Result<ImageData> read = readImage(path);
  ASSERT_TRUE(read.ok()) << read.error().message;
  expectSameImage(*read, image);
}

TEST_F(ImageFileTest, SuccessfulWriteLeavesNoTemporaryFiles) {
  ASSERT_TRUE(writeImage(dir_ / "a.png", ImageData::make(3, 3, 4, PixelType::U8)).ok());
  ASSERT_TRUE(writeImage(dir_ / "b.exr", ImageData::make(3, 3, 3, PixelType::F32)).ok());
  EXPECT_EQ(listFolder(dir_), (std::vector<std::string>{"a.png", "b.exr"}));
}

TEST(ImageAssetTest, ReadsCrateHeight) {
  const Result<ImageData> read =
      readImage(fs::path(WRINKLE_ASSETS_DIR) / "textures" / "crate01_height.png");
  ASSERT_TRUE(read.ok()) << read.error().message;
  EXPECT_EQ(read->width, 512);
  EXPECT_EQ(read->height, 512);
  EXPECT_EQ(read->type, PixelType::U8);
  EXPECT_EQ(read->pixels.size(), read->byteSize());
}

TEST(ImageAssetTest, ReadsTerrainHeightAs16Bit) {
  const Result<ImageData> read =
      readImage(fs::path(WRINKLE_ASSETS_DIR) / "textures" / "terrain_height_r16.png");
  ASSERT_TRUE(read.ok()) << read.error().message;
  EXPECT_EQ(read->width, 1024);
  EXPECT_EQ(read->height, 1024);
  EXPECT_EQ(read->type, PixelType::U16);
  EXPECT_EQ(read->channels, 1);
}

TEST_F(ImageFileTest, MissingFileNamesThePath) {
  const fs::path path = dir_ / "absent.png";
  const Result<ImageData> read = readImage(path);
  ASSERT_FALSE(read.ok());
  EXPECT_TRUE(contains(read.error().message, path.string())) << read.error().message;
  EXPECT_TRUE(contains(read.error().message, "no such file")) << read.error().message;
}

TEST_F(ImageFileTest, CorruptFileNamesThePath) {
  const fs::path path = dir_ / "garbage.png";
  {
    std::ofstream out(path, std::ios::binary);
    for (int i = 0; i < 1000; ++i) out.put(static_cast<char>((i * 7919) & 0xff));
  }
  const Result<ImageData> read = readImage(path);
  ASSERT_FALSE(read.ok());
  EXPECT_TRUE(contains(read.error().message, path.string())) << read.error().message;
}

TEST_F(ImageFileTest, TruncatedPngNamesThePath) {
  const fs::path path = dir_ / "truncated.png";
  const ImageData image = pattern<std::uint8_t>(64, 64, 4, PixelType::U8, [](int i) {
    return static_cast<std::uint8_t>((i * 2654435761u) >> 24);
  });
  ASSERT_TRUE(writeImage(path, image).ok());
  fs::resize_file(path, fs::file_size(path) / 2);  // valid header, half the pixel data
  const Result<ImageData> read = readImage(path);
  ASSERT_FALSE(read.ok());
  EXPECT_TRUE(contains(read.error().message, path.string())) << read.error().message;
}

TEST_F(ImageFileTest, WriteIntoMissingFolderNamesTheFolder) {
  const fs::path folder = dir_ / "not-here";
  const fs::path path = folder / "out.png";
  const Status status = writeImage(path, ImageData::make(2, 2, 4, PixelType::U8));
  ASSERT_FALSE(status.ok());
  EXPECT_TRUE(contains(status.error().message, path.string())) << status.error().message;
  // Built with += : GCC 12 at -O3 warns falsely (-Wrestrict) on "'" + string + "'".
  std::string quotedFolder = "'";
  quotedFolder += folder.string();
  quotedFolder += "'";
  EXPECT_TRUE(contains(status.error().message, quotedFolder)) << status.error().message;
  EXPECT_FALSE(fs::exists(path));
  EXPECT_TRUE(listFolder(dir_).empty());
}

TEST_F(ImageFileTest, WriteRefusesTypesTheFormatCannotHold) {
  const Status floatPng = writeImage(dir_ / "f.png", ImageData::make(2, 2, 3, PixelType::F32));
  ASSERT_FALSE(floatPng.ok());
  EXPECT_TRUE(contains(floatPng.error().message, (dir_ / "f.png").string()));
  const Status bytesExr = writeImage(dir_ / "b.exr", ImageData::make(2, 2, 3, PixelType::U8));
  ASSERT_FALSE(bytesExr.ok());
  EXPECT_TRUE(contains(bytesExr.error().message, (dir_ / "b.exr").string()));
  EXPECT_TRUE(listFolder(dir_).empty());
}

TEST_F(ImageFileTest, WriteRefusesInconsistentImages) {
  ImageData image = ImageData::make(4, 4, 4, PixelType::U8);
  image.pixels.resize(10);  // fewer bytes than 4x4x4 promises
  EXPECT_FALSE(writeImage(dir_ / "short.png", image).ok());
  EXPECT_FALSE(writeImage(dir_ / "empty.png", ImageData{}).ok());
  EXPECT_FALSE(
      writeImage(dir_ / "unknown.notaformat", ImageData::make(2, 2, 1, PixelType::U8)).ok());
  EXPECT_TRUE(listFolder(dir_).empty());
}

std::vector<std::byte> fileBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::vector<char> chars((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<std::byte> bytes(chars.size());
  std::memcpy(bytes.data(), chars.data(), chars.size());
  return bytes;
}

// Encoded bytes in memory (a glTF data URI or bufferView image) decode to the same texels as the
// same bytes read from a file, for every kind of image glTF allows. OpenImageIO 2.4 dropped the
// memory reader whenever read options were given (docs/platform.md, OpenImageIO 2.4): every
// embedded image failed with 'Could not open file "memory.png"'.
TEST_F(ImageFileTest, MemoryReadsMatchFileReads) {
  struct Case {
    const char* name;
    ImageData image;
  };
  const Case cases[] = {
      {"grey8.png",
       pattern<std::uint8_t>(7, 5, 1, PixelType::U8, [](int i) { return std::uint8_t(i * 37); })},
      {"rgb8.png", pattern<std::uint8_t>(7, 5, 3, PixelType::U8,
                                         [](int i) { return std::uint8_t(i * 53 + 1); })},
      // Colour above alpha: premultiplied on read unless the options reach the memory reader.
      {"rgba8.png",
       pattern<std::uint8_t>(7, 5, 4, PixelType::U8,
                             [](int i) { return std::uint8_t(i % 4 == 3 ? 40 : 250); })},
      {"rgb16.png", pattern<std::uint16_t>(7, 5, 3, PixelType::U16,
                                           [](int i) { return std::uint16_t(0x0102 * i + 1); })},
      {"rgb8.jpg",
       pattern<std::uint8_t>(16, 8, 3, PixelType::U8, [](int i) { return std::uint8_t(i * 11); })},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const fs::path path = dir_ / c.name;
    ASSERT_TRUE(writeImage(path, c.image).ok());
    const Result<ImageData> fromFile = readImage(path);
    ASSERT_TRUE(fromFile.ok()) << fromFile.error().message;
    const std::vector<std::byte> bytes = fileBytes(path);
    const Result<ImageData> fromMemory = readImageFromMemory(bytes, "embedded");
    ASSERT_TRUE(fromMemory.ok()) << fromMemory.error().message;
    expectSameImage(*fromMemory, *fromFile);
    // Lossless formats also give back what was written (JPEG only the file's decoding).
    if (path.extension() == ".png") expectSameImage(*fromMemory, c.image);
  }
}

TEST_F(ImageFileTest, MemoryReadOfGarbageNamesTheImage) {
  std::vector<std::byte> bytes(100);
  for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = std::byte(i * 7919 & 0xff);
  const Result<ImageData> read = readImageFromMemory(bytes, "scene.glb: images[3]");
  ASSERT_FALSE(read.ok());
  EXPECT_EQ(read.error().message.rfind("scene.glb: images[3]: ", 0), 0u) << read.error().message;
  // A PNG signature over a truncated file: the PNG reader's own error, still named.
  const fs::path path = dir_ / "t.png";
  ASSERT_TRUE(writeImage(path, pattern<std::uint8_t>(
                                   32, 32, 3, PixelType::U8,
                                   [](int i) { return std::uint8_t((i * 2654435761u) >> 24); }))
                  .ok());
  std::vector<std::byte> png = fileBytes(path);
  png.resize(png.size() / 2);
  const Result<ImageData> truncated = readImageFromMemory(png, "scene.glb: images[4]");
  ASSERT_FALSE(truncated.ok());
  EXPECT_EQ(truncated.error().message.rfind("scene.glb: images[4]: ", 0), 0u)
      << truncated.error().message;
}

}  // namespace
}  // namespace wrinkle
