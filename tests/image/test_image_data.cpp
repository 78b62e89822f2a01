// Pixel containers and image files (OpenImageIO): round trips, alpha kept as stored, and failures
// that name the file and leave nothing behind.
#include <unistd.h>

#include <algorithm>
#include <csetjmp>
#include <cstdint>
#include <cstdlib>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <malloc.h>

#include <gtest/gtest.h>
#include <png.h>

#include "image/image_data.h"
#include "huge_pages.h"

// OpenImageIO's leaked error string (a truncated PNG read through it) is suppressed for
// LeakSanitizer by the engine's one __lsan_default_suppressions (gpu/context.cpp).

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


// A PNG written by libpng directly, in layouts wrinkle's writer never makes (palette, 1-4 bits,
// Adam7 interlace, tRNS): `rows` hold the packed samples as the PNG specification lays them out.
struct PngSpec {
  int width, height, bitDepth, colorType;
  bool interlaced = false;
  std::vector<png_color> palette;
  std::vector<png_byte> paletteAlpha;  // tRNS of a palette image
  std::vector<std::vector<png_byte>> rows;
};

bool writePng(const fs::path& path, PngSpec& spec) {
  std::FILE* file = std::fopen(path.c_str(), "wb");
  if (!file) return false;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  std::vector<png_bytep> rows;
  for (auto& row : spec.rows) rows.push_back(row.data());
  const bool ok = [&] {
    if (setjmp(png_jmpbuf(png))) return false;
    png_init_io(png, file);
    png_set_IHDR(png, info, png_uint_32(spec.width), png_uint_32(spec.height), spec.bitDepth,
                 spec.colorType, spec.interlaced ? PNG_INTERLACE_ADAM7 : PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    if (!spec.palette.empty()) png_set_PLTE(png, info, spec.palette.data(), int(spec.palette.size()));
    if (!spec.paletteAlpha.empty())
      png_set_tRNS(png, info, spec.paletteAlpha.data(), int(spec.paletteAlpha.size()), nullptr);
    png_write_info(png, info);
    png_write_image(png, rows.data());
    png_write_end(png, info);
    return true;
  }();
  png_destroy_write_struct(&png, &info);
  std::fclose(file);
  return ok;
}

// Rows of `height` x `bytesPerRow` bytes that differ everywhere.
std::vector<std::vector<png_byte>> patternRows(int height, int bytesPerRow) {
  std::vector<std::vector<png_byte>> rows(std::size_t(height),
                                          std::vector<png_byte>(std::size_t(bytesPerRow), 0));
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < bytesPerRow; ++x) rows[y][x] = png_byte((x * 131 + y * 71 + 17) & 0xff);
  return rows;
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

// A decoded 1024^2 RGBA8 image (4 MB) lies on huge pages from its first byte: two faults, where
// a block that glibc starts 16 bytes into a mapping had its first 2 MiB on 4 KiB pages (512 faults,
// ~10 ms here). Its pixels are the file's.
TEST_F(ImageFileTest, LargeDecodedImageLiesOnHugePagesFromItsFirstByte) {
  if (!test::hugePagePlacementTestable()) GTEST_SKIP() << "transparent huge pages are off on this machine (or malloc is not glibc's: ASan)";
  // glibc serves 4 MB with an mmap of its own below its threshold, which grows as large blocks are
  // freed (earlier tests in this process): pinned at its default, as in a fresh process.
  mallopt(M_MMAP_THRESHOLD, 128 * 1024);
  // But a free block of the heap that is large enough serves it whatever the threshold: memory
  // this process touched before, whose pages are no fresh faults. ctest runs each test in a
  // process of its own; a whole run of the binary has freed large blocks in earlier tests.
  if (const std::size_t free = mallinfo2().fordblks; free >= std::size_t{4} << 20)
    GTEST_SKIP() << "the heap holds " << (free >> 20) << " MiB of blocks that earlier tests freed, "
                 << "which glibc reuses for the image: run this test alone, as ctest does";
  const ImageData image = pattern<std::uint8_t>(1024, 1024, 4, PixelType::U8, [](int i) {
    return static_cast<std::uint8_t>(i % 4 == 3 ? 255 : (i / 4) % 251);
  });
  const fs::path path = dir_ / "large.png";
  ASSERT_TRUE(writeImage(path, image).ok());
  const Result<ImageData> read = readImage(path);
  ASSERT_TRUE(read.ok()) << read.error().message;
  expectSameImage(*read, image);
  EXPECT_GE(test::hugePageBytesAround(read->pixels.data(), read->pixels.size()), std::size_t{4} << 20);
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


// libpng reads what OpenImageIO read before it, value for value, in every layout a PNG can have:
// OIIO's reader (reached with unassociatedAlpha = false, which premultiplies nothing in an image
// without alpha) is the reference. Palette and low bit depths expand to 8 bits, 16 bits stay 16.
TEST_F(ImageFileTest, PngReadsMatchOpenImageIoInEveryLayout) {
  std::vector<png_color> palette;
  for (int i = 0; i < 256; ++i) palette.push_back({png_byte(i), png_byte(255 - i), png_byte(i * 7)});
  struct Case {
    const char* name;
    PngSpec spec;
  };
  std::vector<Case> cases = {
      {"grey1", {13, 5, 1, PNG_COLOR_TYPE_GRAY, false, {}, {}, patternRows(5, 2)}},
      {"grey4", {13, 5, 4, PNG_COLOR_TYPE_GRAY, false, {}, {}, patternRows(5, 7)}},
      {"grey16", {13, 5, 16, PNG_COLOR_TYPE_GRAY, false, {}, {}, patternRows(5, 26)}},
      {"palette8", {13, 5, 8, PNG_COLOR_TYPE_PALETTE, false, palette, {}, patternRows(5, 13)}},
      {"palette2", {13, 5, 2, PNG_COLOR_TYPE_PALETTE, false, {palette.begin(), palette.begin() + 4}, {}, patternRows(5, 4)}},
      {"rgb8-adam7", {13, 9, 8, PNG_COLOR_TYPE_RGB, true, {}, {}, patternRows(9, 39)}},
      {"rgb16", {13, 5, 16, PNG_COLOR_TYPE_RGB, false, {}, {}, patternRows(5, 78)}},
  };
  for (Case& c : cases) {
    SCOPED_TRACE(c.name);
    const fs::path path = dir_ / (std::string(c.name) + ".png");
    ASSERT_TRUE(writePng(path, c.spec));
    const Result<ImageData> ours = readImage(path);
    ASSERT_TRUE(ours.ok()) << ours.error().message;
    const Result<ImageData> oiio = readImage(path, {.unassociatedAlpha = false});
    ASSERT_TRUE(oiio.ok()) << oiio.error().message;
    expectSameImage(*ours, *oiio);
    EXPECT_EQ(ours->type, c.spec.bitDepth == 16 ? PixelType::U16 : PixelType::U8);
  }
}

// A palette's tRNS becomes a fourth channel, its values as stored (not premultiplied).
TEST_F(ImageFileTest, PaletteTransparencyBecomesAlpha) {
  PngSpec spec{4, 1, 8, PNG_COLOR_TYPE_PALETTE, false,
               {{200, 10, 20}, {30, 40, 50}}, {0, 128}, {{0, 1, 1, 0}}};
  const fs::path path = dir_ / "trns.png";
  ASSERT_TRUE(writePng(path, spec));
  const Result<ImageData> read = readImage(path);
  ASSERT_TRUE(read.ok()) << read.error().message;
  ASSERT_EQ(read->channels, 4);
  const std::uint8_t* p = read->data<std::uint8_t>();
  EXPECT_EQ(std::vector<int>(p, p + 8), (std::vector<int>{200, 10, 20, 0, 30, 40, 50, 128}));
}

// From 1 MiB of pixels the writer deflates two bands of rows on two threads and joins them into one
// zlib stream (image/png_write.cpp): every channel count and bit depth reads back exactly, with an
// odd number of rows (the bands differ by one) and a pattern whose filtered bytes vary.
TEST_F(ImageFileTest, LargeImagesRoundTripThroughTheBandedWriter) {
  for (PixelType type : {PixelType::U8, PixelType::U16})
    for (int channels = 1; channels <= 4; ++channels) {
      const int width = 1024, rowBytes = width * channels * int(pixelTypeSize(type));
      const int rows = ((1 << 20) + rowBytes - 1) / rowBytes + 1, height = rows + (rows % 2 == 0);
      ImageData image = ImageData::make(width, height, channels, type);
      ASSERT_GE(image.byteSize(), std::size_t{1} << 20);
      std::uint32_t state = 12345u + std::uint32_t(channels);
      for (std::size_t i = 0; i < image.pixels.size(); ++i) {
        state = state * 1664525u + 1013904223u;  // runs of equal bytes, and noise, by halves
        image.pixels[i] = std::byte((i / 4096) % 2 ? (state >> 24) : std::uint32_t(i / 8192));
      }
      const fs::path path = dir_ / ("large" + std::to_string(channels) + ".png");
      ASSERT_TRUE(writeImage(path, image).ok());
      const Result<ImageData> read = readImage(path);
      ASSERT_TRUE(read.ok()) << read.error().message;
      EXPECT_EQ(height % 2, 1) << "an odd number of rows";
      EXPECT_TRUE(read->pixels == image.pixels) << channels << " channels, " << pixelTypeSize(type) * 8 << " bits";
    }
}

// What the writer puts in the file, chunk by chunk: IHDR with the bit depth and colour type of
// the channels (grey, grey + alpha, RGB, RGBA), image data, end; no colour chunk (sRGB, gAMA,
// iCCP, cHRM), as OpenImageIO wrote none either, so viewers treat the bytes as they did.
TEST_F(ImageFileTest, PngWriterChunksSayWhatThePixelsAre) {
  const int colorTypes[] = {0, 4, 2, 6};
  for (PixelType type : {PixelType::U8, PixelType::U16})
    for (int channels = 1; channels <= 4; ++channels) {
      const fs::path path = dir_ / ("c" + std::to_string(channels) + ".png");
      ASSERT_TRUE(writeImage(path, ImageData::make(3, 2, channels, type)).ok());
      const std::vector<std::byte> bytes = fileBytes(path);
      ASSERT_GE(bytes.size(), 33u);
      auto u8 = [&](std::size_t i) { return std::to_integer<int>(bytes[i]); };
      EXPECT_EQ(u8(24), type == PixelType::U16 ? 16 : 8) << "bit depth";
      EXPECT_EQ(u8(25), colorTypes[channels - 1]) << "colour type";
      EXPECT_EQ(u8(28), 0) << "not interlaced";
      std::vector<std::string> chunks;
      for (std::size_t at = 8; at + 8 <= bytes.size();) {
        const std::size_t length = std::size_t(u8(at)) << 24 | std::size_t(u8(at + 1)) << 16 |
                                   std::size_t(u8(at + 2)) << 8 | std::size_t(u8(at + 3));
        chunks.emplace_back(reinterpret_cast<const char*>(bytes.data() + at + 4), 4);
        at += 12 + length;
      }
      chunks.erase(std::unique(chunks.begin(), chunks.end()), chunks.end());
      EXPECT_EQ(chunks, (std::vector<std::string>{"IHDR", "IDAT", "IEND"}));
    }
}


// Whether this process has mapped the OpenImageIO module (the dynamic loader lists every mapped
// object in /proc/self/maps).
bool imageIoMapped() {
  std::ifstream maps("/proc/self/maps");
  std::string line;
  while (std::getline(maps, line))
    if (line.find("libwrinkle-oiio") != std::string::npos) return true;
  return false;
}

// Issue 12: PNG, the format of every render, golden image and normal map, never loads
// OpenImageIO (~0.4 s of dynamic linking). Checked in a fresh process (a "threadsafe" death test
// re-runs this binary for this test alone), as another test of this binary may have loaded it.
TEST_F(ImageFileTest, PngNeedsNoOpenImageIo) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  const fs::path path = dir_ / "no-oiio.png";
  EXPECT_EXIT(
      {
        const ImageData image = pattern<std::uint16_t>(5, 3, 4, PixelType::U16,
                                                       [](int i) { return std::uint16_t(i * 999); });
        const bool ok = writeImage(path, image).ok() && readImage(path).ok() &&
                        readImageFromMemory(fileBytes(path), "memory").ok() &&
                        !readImage(dir_ / "absent.png").ok();
        std::_Exit(!ok ? 2 : imageIoMapped() ? 1 : 0);
      },
      ::testing::ExitedWithCode(0), "");
  // The probe sees the module once something needs it.
  ASSERT_TRUE(loadImageIo().ok());
  EXPECT_TRUE(imageIoMapped());
}


// libjpeg decodes the JPEGs glTF files hold (8-bit colour and grey) to the texels OpenImageIO's
// reader gives (reached with unassociatedAlpha = false), and a cut-off file is an error, not a
// picture completed in grey.
TEST_F(ImageFileTest, JpegReadsMatchOpenImageIo) {
  for (int channels : {1, 3}) {
    SCOPED_TRACE(channels);
    const fs::path path = dir_ / ("c" + std::to_string(channels) + ".jpg");
    ASSERT_TRUE(writeImage(path, pattern<std::uint8_t>(37, 21, channels, PixelType::U8, [](int i) {
                  return std::uint8_t((i * 2654435761u) >> 24);
                })).ok());
    const Result<ImageData> ours = readImage(path);
    ASSERT_TRUE(ours.ok()) << ours.error().message;
    const Result<ImageData> oiio = readImage(path, {.unassociatedAlpha = false});
    ASSERT_TRUE(oiio.ok()) << oiio.error().message;
    expectSameImage(*ours, *oiio);
    std::vector<std::byte> bytes = fileBytes(path);
    bytes.resize(bytes.size() * 2 / 3);
    const Result<ImageData> cut = readImageFromMemory(bytes, "scene.glb: images[1]");
    ASSERT_FALSE(cut.ok());
    EXPECT_TRUE(contains(cut.error().message, "scene.glb: images[1]: truncated JPEG")) << cut.error().message;
  }
}

// A JPEG with an APP13 segment (Photoshop's IPTC records) after stray bytes reaches OpenImageIO
// with it made APP15 (OIIO 2.4's IPTC parser overflows on a malformed record:
// tests/fuzz/regressions/fuzz_image; test_jpeg_io.cpp checks the bytes) and reads as the same
// picture, from a file and from memory.
TEST_F(ImageFileTest, JpegWithIptcReadsThroughOpenImageIo) {
  const fs::path plain = dir_ / "plain.jpg";
  ASSERT_TRUE(writeImage(plain, pattern<std::uint8_t>(29, 17, 3, PixelType::U8, [](int i) {
                return std::uint8_t((i * 40503u) >> 8);
              })).ok());
  std::vector<std::byte> bytes = fileBytes(plain);
  // After the first segment (the file still starts FF D8 FF): two stray bytes (libjpeg skips them
  // to the next marker), then APP13 holding an IPTC record whose length runs past the segment.
  const unsigned char app13[] = {0x00, 0x00, 0xFF, 0xED, 0x00, 0x16, 'P', 'h', 'o', 't', 'o', 's', 'h', 'o',
                                 'p', ' ', '3', '.', '0', 0x00, '8', 'B', 'I', 'M', 0x04, 0x04, 0x00, 0x00};
  ASSERT_EQ(std::to_integer<int>(bytes[2]), 0xFF);
  const auto first = std::ptrdiff_t(4 + (std::to_integer<int>(bytes[4]) << 8 | std::to_integer<int>(bytes[5])));
  bytes.insert(bytes.begin() + first, reinterpret_cast<const std::byte*>(app13),
               reinterpret_cast<const std::byte*>(app13) + sizeof app13);
  const fs::path withIptc = dir_ / "iptc.jpg";
  {
    std::ofstream out(withIptc, std::ios::binary);
    out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
  }
  const Result<ImageData> ours = readImage(plain);
  ASSERT_TRUE(ours.ok()) << ours.error().message;
  const Result<ImageData> fromFile = readImage(withIptc, {.unassociatedAlpha = false});
  ASSERT_TRUE(fromFile.ok()) << fromFile.error().message;
  expectSameImage(*ours, *fromFile);
  const Result<ImageData> fromMemory = readImageFromMemory(bytes, "iptc.jpg", {.unassociatedAlpha = false});
  ASSERT_TRUE(fromMemory.ok()) << fromMemory.error().message;
  expectSameImage(*ours, *fromMemory);
}

TEST_F(ImageFileTest, MemoryReadOfGarbageNamesTheImage) {
  std::vector<std::byte> bytes(100);
  for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = std::byte(i * 7919 & 0xff);
  const Result<ImageData> read = readImageFromMemory(bytes, "scene.glb: images[3]");
  ASSERT_FALSE(read.ok());
  EXPECT_EQ(read.error().message.rfind("scene.glb: images[3]: ", 0), 0u) << read.error().message;
  EXPECT_TRUE(contains(read.error().message, "neither PNG nor JPEG")) << read.error().message;
  // A real image of another format too: from a file it reads, from memory OIIO never sees it.
  const fs::path exr = dir_ / "f.exr";
  ASSERT_TRUE(writeImage(exr, pattern<float>(4, 4, 3, PixelType::F32, [](int i) { return float(i); })).ok());
  ASSERT_TRUE(readImage(exr).ok());
  const Result<ImageData> other = readImageFromMemory(fileBytes(exr), "scene.glb: images[5]");
  ASSERT_FALSE(other.ok());
  EXPECT_TRUE(contains(other.error().message, "scene.glb: images[5]: the bytes are neither PNG nor JPEG"))
      << other.error().message;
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
