// jpeg::withoutIptc (engine/image/jpeg_io.cpp) against libjpeg itself: the segments OpenImageIO's
// JPEG reader would save from the new bytes are the ones it would save from the old, each APP13
// turned into APP15 with the same contents, in every way libjpeg finds a marker.
#include <csetjmp>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
// jpeglib.h needs size_t and FILE declared first.
#include <jpeglib.h>

#include "image/image_data.h"
#include "image/jpeg_io.h"

namespace wrinkle {
namespace {

using Bytes = std::vector<std::byte>;

struct Jump {
  jpeg_error_mgr base;
  std::jmp_buf jump;
};

[[noreturn]] void jumpOnError(j_common_ptr info) {
  std::longjmp(reinterpret_cast<Jump*>(info->err)->jump, 1);
}
void quiet(j_common_ptr, int) {}

// How the test's JPEGs are encoded: every way libjpeg reads a file's markers differently.
struct Encoding {
  bool progressive = false;  // several scans, read when decompression starts
  bool arithmetic = false;   // arithmetic coding: its own decoder finds markers in scan data
  int restartInterval = 0;   // RSTn markers in the scan data, in MCUs
  bool cmyk = false;         // 4 components (the JPEGs OIIO is still given), Adobe APP14
  bool grey = false;         // 1 component
  bool storedAsRgb = false;  // RGB components, not YCbCr (Adobe APP14, transform 0)
  bool subsampled = true;    // libjpeg's default 2x2 chroma; false: every component full size
};

// A 48x40 pattern encoded by libjpeg.
bool encodeSteps(jpeg_compress_struct* info, Jump* errors, const Encoding& e, unsigned char** out,
                 unsigned long* size) {
  if (setjmp(errors->jump)) return false;
  jpeg_create_compress(info);
  jpeg_mem_dest(info, out, size);
  info->image_width = 48;
  info->image_height = 40;
  info->input_components = e.cmyk ? 4 : e.grey ? 1 : 3;
  info->in_color_space = e.cmyk ? JCS_CMYK : e.grey ? JCS_GRAYSCALE : JCS_RGB;
  jpeg_set_defaults(info);
  if (e.storedAsRgb) jpeg_set_colorspace(info, JCS_RGB);
  if (!e.subsampled)
    for (int c = 0; c < info->num_components; ++c)
      info->comp_info[c].h_samp_factor = info->comp_info[c].v_samp_factor = 1;
  info->arith_code = e.arithmetic ? TRUE : FALSE;
  info->restart_interval = static_cast<unsigned>(e.restartInterval);
  if (e.progressive) jpeg_simple_progression(info);
  jpeg_start_compress(info, TRUE);
  unsigned char row[48 * 4];
  while (info->next_scanline < info->image_height) {
    for (int i = 0; i < 48 * info->input_components; ++i)
      row[i] = static_cast<unsigned char>((i * 7 + int(info->next_scanline) * 13) & 0xFF);
    JSAMPROW rows[1] = {row};
    jpeg_write_scanlines(info, rows, 1);
  }
  jpeg_finish_compress(info);
  return true;
}

Bytes encode(const Encoding& e = {}) {
  jpeg_compress_struct info{};
  Jump errors;
  info.err = jpeg_std_error(&errors.base);
  errors.base.error_exit = jumpOnError;
  unsigned char* data = nullptr;
  unsigned long size = 0;
  const bool ok = encodeSteps(&info, &errors, e, &data, &size);
  jpeg_destroy_compress(&info);
  Bytes bytes;
  if (ok)
    bytes.assign(reinterpret_cast<std::byte*>(data), reinterpret_cast<std::byte*>(data) + size);
  std::free(data);
  return bytes;
}

// What OpenImageIO 2.4's reader has libjpeg save before it parses them: every APPn and COM, read
// through the header and the start of decompression (every scan of a progressive file).
using Markers = std::vector<std::pair<int, std::vector<unsigned char>>>;

void readSteps(jpeg_decompress_struct* info, Jump* errors, const Bytes& bytes) {
  if (setjmp(errors->jump)) return;
  jpeg_create_decompress(info);
  jpeg_mem_src(info, reinterpret_cast<const unsigned char*>(bytes.data()),
               static_cast<unsigned long>(bytes.size()));
  for (int n = 0; n < 16; ++n) jpeg_save_markers(info, JPEG_APP0 + n, 0xFFFF);
  jpeg_save_markers(info, JPEG_COM, 0xFFFF);
  if (jpeg_read_header(info, FALSE) != JPEG_HEADER_OK) return;
  jpeg_start_decompress(info);
}

Markers savedMarkers(const Bytes& bytes) {
  jpeg_decompress_struct info{};
  Jump errors;
  info.err = jpeg_std_error(&errors.base);
  errors.base.error_exit = jumpOnError;
  errors.base.emit_message = quiet;
  readSteps(&info, &errors, bytes);
  Markers markers;
  for (jpeg_saved_marker_ptr m = info.marker_list; m; m = m->next)
    markers.emplace_back(m->marker, std::vector<unsigned char>(m->data, m->data + m->data_length));
  jpeg_destroy_decompress(&info);
  return markers;
}

// The pixels libjpeg decodes (as stored: RGB, or CMYK), however damaged the file; an error ends
// them where it happened.
void decodeSteps(jpeg_decompress_struct* info, Jump* errors, const Bytes& bytes,
                 std::vector<unsigned char>* pixels) {
  if (setjmp(errors->jump)) return;
  jpeg_create_decompress(info);
  jpeg_mem_src(info, reinterpret_cast<const unsigned char*>(bytes.data()),
               static_cast<unsigned long>(bytes.size()));
  if (jpeg_read_header(info, FALSE) != JPEG_HEADER_OK) return;
  jpeg_start_decompress(info);
  std::vector<unsigned char> row(std::size_t(info->output_width) *
                                 std::size_t(info->output_components));
  while (info->output_scanline < info->output_height) {
    JSAMPROW rows[1] = {row.data()};
    jpeg_read_scanlines(info, rows, 1);
    pixels->insert(pixels->end(), row.begin(), row.end());
  }
}

std::vector<unsigned char> decodedPixels(const Bytes& bytes) {
  jpeg_decompress_struct info{};
  Jump errors;
  info.err = jpeg_std_error(&errors.base);
  errors.base.error_exit = jumpOnError;
  errors.base.emit_message = quiet;
  std::vector<unsigned char> pixels;
  decodeSteps(&info, &errors, bytes, &pixels);
  jpeg_destroy_decompress(&info);
  return pixels;
}

int count(const Markers& markers, int marker) {
  int n = 0;
  for (const auto& m : markers) n += m.first == marker;
  return n;
}

Bytes bytesOf(std::initializer_list<int> values) {
  Bytes out;
  for (int v : values) out.push_back(std::byte(v));
  return out;
}

// APP13 holding a Photoshop IPTC record whose length runs past the segment (what overflowed OIIO).
Bytes app13() {
  Bytes out = bytesOf({0xFF, 0xED, 0x00, 0x16});
  for (char c : std::string("Photoshop 3.0")) out.push_back(std::byte(c));
  const Bytes record = bytesOf({0x00, '8', 'B', 'I', 'M', 0x04, 0x04, 0x00, 0x00});
  out.insert(out.end(), record.begin(), record.end());
  return out;
}

Bytes joined(std::initializer_list<Bytes> parts) {
  Bytes out;
  for (const Bytes& p : parts) out.insert(out.end(), p.begin(), p.end());
  return out;
}

// Where the first segment after SOI ends (libjpeg's writer puts JFIF's APP0 there).
std::size_t afterFirstSegment(const Bytes& jpeg) {
  return 4 + (std::to_integer<std::size_t>(jpeg[4]) << 8 | std::to_integer<std::size_t>(jpeg[5]));
}

// The property, for one input: exactly `codes` bytes change, each the 0xED after an 0xFF of an
// APP13 libjpeg reads (`saved` of them hold data OIIO would parse; a length below 2 saves
// nothing); libjpeg saves from the new bytes the old segments with APP15 for APP13, and decodes
// the same pixels.
void expectIptcNeutralised(const Bytes& input, int codes, int saved) {
  const Markers before = savedMarkers(input);
  ASSERT_EQ(count(before, JPEG_APP0 + 13), saved) << "the input holds the APP13 the case means";
  const Result<Bytes> without = jpeg::withoutIptc(input);
  ASSERT_TRUE(without.ok()) << without.error().message;
  ASSERT_EQ(without->size(), input.size());
  int changed = 0;
  for (std::size_t i = 0; i < input.size(); ++i) {
    if ((*without)[i] == input[i]) continue;
    ++changed;
    EXPECT_EQ(input[i], std::byte{0xED}) << "at " << i;
    EXPECT_EQ((*without)[i], std::byte{0xEF}) << "at " << i;
    EXPECT_TRUE(i > 0 && input[i - 1] == std::byte{0xFF}) << "at " << i << ": not a marker's code";
  }
  EXPECT_EQ(changed, codes);
  Markers expected = before;
  for (auto& m : expected)
    if (m.first == JPEG_APP0 + 13) m.first = JPEG_APP0 + 15;
  EXPECT_EQ(savedMarkers(*without), expected);
  const std::vector<unsigned char> pixels = decodedPixels(input);
  EXPECT_FALSE(pixels.empty());
  EXPECT_TRUE(decodedPixels(*without) == pixels) << "the new bytes decode to other pixels";
}

// `jpeg` with `inserted` put in at `at`.
Bytes insertedAt(const Bytes& jpeg, std::size_t at, const Bytes& inserted) {
  const auto cut = jpeg.begin() + std::ptrdiff_t(at);
  return joined({Bytes(jpeg.begin(), cut), inserted, Bytes(cut, jpeg.end())});
}

// Where the n-th marker `code` starts (from 1), 0 if there is none.
std::size_t nthMarker(const Bytes& jpeg, int code, int n) {
  int seen = 0;
  for (std::size_t i = 0; i + 1 < jpeg.size(); ++i)
    if (jpeg[i] == std::byte{0xFF} && std::to_integer<int>(jpeg[i + 1]) == code && ++seen == n)
      return i;
  return 0;
}

TEST(JpegIptcTest, EveryApp13LibjpegFindsBecomesApp15) {
  const Bytes plain = encode();
  ASSERT_FALSE(plain.empty());
  const std::size_t first = afterFirstSegment(plain);
  struct Case {
    const char* name;
    Bytes between;  // what stands between the first segment and the rest of the file
    int codes, saved;
  };
  const Case cases[] = {
      {"after the first segment", app13(), 1, 1},
      {"after stray bytes", joined({bytesOf({0x00, 0x00}), app13()}), 1, 1},
      // FF 00 is no marker: libjpeg goes on looking (the input fuzz_image found after 6fea093).
      {"after a false marker among stray bytes",
       joined({bytesOf({0x12, 0xFF, 0x00, 0x34}), app13()}), 1, 1},
      {"after fill bytes", joined({bytesOf({0xFF, 0xFF, 0xFF}), app13()}), 1, 1},
      // A length below 2 skips only the length, and saves nothing: the next marker is looked for
      // right after it. A length of 2 saves an APP13 without data.
      {"after one with a length of 0", joined({bytesOf({0xFF, 0xED, 0x00, 0x00}), app13()}), 2, 1},
      {"after one with a length of 1", joined({bytesOf({0xFF, 0xED, 0x00, 0x01}), app13()}), 2, 1},
      {"after one with a length of 2", joined({bytesOf({0xFF, 0xED, 0x00, 0x02}), app13()}), 2, 2},
      {"twice", joined({app13(), app13()}), 2, 2},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    expectIptcNeutralised(insertedAt(plain, first, c.between), c.codes, c.saved);
  }
  // An APP13 whose length runs past the end of the file: libjpeg reads it to its end-of-data
  // marker, then drops every saved marker with the header (jpeg_abort), so OIIO parses none; the
  // code is rewritten all the same.
  SCOPED_TRACE("cut off");
  Bytes cut(plain.begin(), plain.begin() + std::ptrdiff_t(first));
  const Bytes tail = bytesOf({0xFF, 0xED, 0xFF, 0xFF, 0x50});
  cut.insert(cut.end(), tail.begin(), tail.end());
  EXPECT_TRUE(savedMarkers(cut).empty());
  const Result<Bytes> without = jpeg::withoutIptc(cut);
  ASSERT_TRUE(without.ok()) << without.error().message;
  Bytes expected = cut;
  expected[first + 1] = std::byte{0xEF};
  EXPECT_TRUE(*without == expected);
}

// A multi-scan file's later scans are read when decompression starts, before OIIO parses the
// saved markers, so an APP13 between scans, in a scan's data (the entropy decoder ends the scan
// there) or beside a restart marker reaches it too; and CMYK, the files OIIO is still given.
TEST(JpegIptcTest, App13sInAndBetweenScansBecomeApp15) {
  const Bytes progressive = encode({.progressive = true});
  const std::size_t secondScan = nthMarker(progressive, 0xDA, 2);
  ASSERT_GT(secondScan, 0u);
  {
    SCOPED_TRACE("between progressive scans");
    expectIptcNeutralised(insertedAt(progressive, secondScan, app13()), 1, 1);
  }
  {
    SCOPED_TRACE("inside a progressive scan's data");
    const std::size_t firstScan = nthMarker(progressive, 0xDA, 1);
    ASSERT_GT(secondScan - firstScan, 60u);
    expectIptcNeutralised(insertedAt(progressive, firstScan + 40, app13()), 1, 1);
  }
  {
    SCOPED_TRACE("between arithmetic-coded progressive scans");
    const Bytes arithmetic = encode({.progressive = true, .arithmetic = true});
    const std::size_t at = nthMarker(arithmetic, 0xDA, 3);
    ASSERT_GT(at, 0u);
    expectIptcNeutralised(insertedAt(arithmetic, at, app13()), 1, 1);
  }
  {
    SCOPED_TRACE("before a restart marker");
    const Bytes restarts = encode({.progressive = true, .restartInterval = 1});
    const std::size_t at = nthMarker(restarts, 0xD2, 1);
    ASSERT_GT(at, 0u);
    expectIptcNeutralised(insertedAt(restarts, at, app13()), 1, 1);
  }
  {
    SCOPED_TRACE("CMYK");
    const Bytes cmyk = encode({.cmyk = true});
    expectIptcNeutralised(insertedAt(cmyk, afterFirstSegment(cmyk), app13()), 1, 1);
  }
}

// The whole path a user's file takes: a CMYK JPEG with Photoshop's IPTC record (what Photoshop
// writes), embedded in a scene, goes to OpenImageIO and reads as the same RGB picture as the file
// without its APP13.
TEST(JpegIptcTest, ACmykJpegWithIptcReadsFromMemoryAsWithout) {
  const Bytes cmyk = encode({.cmyk = true});
  const Bytes withIptc = insertedAt(cmyk, afterFirstSegment(cmyk), app13());
  const Result<ImageData> plain = readImageFromMemory(cmyk, "scene.glb: images[0]");
  ASSERT_TRUE(plain.ok()) << plain.error().message;
  const Result<ImageData> read = readImageFromMemory(withIptc, "scene.glb: images[0]");
  ASSERT_TRUE(read.ok()) << read.error().message;
  EXPECT_EQ(read->channels, 3);
  EXPECT_EQ(read->width, 48);
  EXPECT_TRUE(read->pixels == plain->pixels);
}

// A glTF image whose decoding waits for its texture (deferImageDecode, decodeInto: wrinkle
// render) gives the texels readImageFromMemory gives, widened to RGBA with alpha 255, at the row
// pitch asked for, in every way a colour JPEG is coded; the bytes between rows are left alone.
TEST(JpegDeferredDecodeTest, DecodesIntoRowsAsTheMemoryReadWidened) {
  const std::pair<const char*, Encoding> cases[] = {
      {"baseline 4:2:0", {}},
      {"4:4:4", {.subsampled = false}},
      {"progressive", {.progressive = true}},
      {"arithmetic", {.arithmetic = true}},
      {"restart markers", {.restartInterval = 2}},
      {"stored as RGB", {.storedAsRgb = true}},
  };
  for (const auto& [what, encoding] : cases) {
    SCOPED_TRACE(what);
    const Bytes bytes = encode(encoding);
    const Result<ImageData> read = readImageFromMemory(bytes, "scene.glb: images[0]");
    ASSERT_TRUE(read.ok()) << read.error().message;
    ASSERT_EQ(read->channels, 3);
    const Result<std::optional<ImageData>> deferred =
        deferImageDecode(bytes, "scene.glb: images[0]");
    ASSERT_TRUE(deferred.ok()) << deferred.error().message;
    ASSERT_TRUE(deferred->has_value());
    const ImageData& image = **deferred;
    EXPECT_TRUE(image.pixels.empty());
    ASSERT_TRUE(image.encoded);
    EXPECT_EQ(image.width, 48);
    EXPECT_EQ(image.height, 40);
    EXPECT_EQ(image.channels, 3);
    EXPECT_EQ(image.type, PixelType::U8);

    const std::size_t pitch = 48 * 4 + 12;
    std::vector<std::byte> rows(pitch * 40, std::byte{0x5a});
    const Status s = decodeInto(image, rows.data(), pitch);
    ASSERT_TRUE(s.ok()) << s.error().message;
    for (int y = 0; y < 40; ++y)
      for (int x = 0; x < 48; ++x)
        for (int c = 0; c < 4; ++c) {
          const std::byte expected =
              c < 3 ? read->pixels[std::size_t(y * 48 + x) * 3 + std::size_t(c)] : std::byte{0xff};
          ASSERT_EQ(rows[std::size_t(y) * pitch + std::size_t(x * 4 + c)], expected)
              << "texel " << x << "," << y << " channel " << c;
        }
    for (int y = 0; y < 40; ++y)
      for (std::size_t i = 48 * 4; i < pitch; ++i)
        ASSERT_EQ(rows[std::size_t(y) * pitch + i], std::byte{0x5a});

    const Result<ImageData> decoded = decodeImage(image);
    ASSERT_TRUE(decoded.ok()) << decoded.error().message;
    EXPECT_TRUE(decoded->pixels == read->pixels);
    EXPECT_FALSE(decoded->encoded);
  }
}

// Only 8-bit colour JPEG waits: grey, CMYK (OpenImageIO's) and PNG are decoded at once, and the
// header's claims are checked at once, as readImageFromMemory checks them.
TEST(JpegDeferredDecodeTest, OnlyColourJpegsWait) {
  for (const Encoding& e : {Encoding{.grey = true}, Encoding{.cmyk = true}}) {
    const Result<std::optional<ImageData>> deferred =
        deferImageDecode(encode(e), "scene.glb: images[0]");
    ASSERT_TRUE(deferred.ok()) << deferred.error().message;
    EXPECT_FALSE(deferred->has_value());
  }
  const Bytes png = bytesOf({0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'});
  const Result<std::optional<ImageData>> notJpeg = deferImageDecode(png, "scene.glb: images[0]");
  ASSERT_TRUE(notJpeg.ok());
  EXPECT_FALSE(notJpeg->has_value());
  EXPECT_TRUE(decodeCanBeDeferred(encode()));
  EXPECT_FALSE(decodeCanBeDeferred(encode({.grey = true})));
  // A frame header of 60000 x 60000 texels: refused now, not when its texture is made.
  Bytes huge = encode();
  const std::size_t sof = nthMarker(huge, 0xC0, 1);
  ASSERT_GT(sof, 0u);
  huge[sof + 5] = huge[sof + 7] = std::byte{0xEA};
  huge[sof + 6] = huge[sof + 8] = std::byte{0x60};
  const Result<std::optional<ImageData>> refused = deferImageDecode(huge, "scene.glb: images[3]");
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.error().message.find("scene.glb: images[3]"), std::string::npos)
      << refused.error().message;
}

// A deferred JPEG that does not decode is an Error naming the image where the texture is filled:
// cut short (not a picture completed in grey) or damaged in its scan data.
TEST(JpegDeferredDecodeTest, AJpegThatDoesNotDecodeIsAnErrorNamingTheImage) {
  Bytes cut = encode();
  cut.resize(cut.size() * 2 / 3);
  const Result<std::optional<ImageData>> deferred = deferImageDecode(cut, "scene.glb: images[1]");
  ASSERT_TRUE(deferred.ok() && deferred->has_value());
  std::vector<std::byte> rows(48 * 4 * 40);
  const Status s = decodeInto(**deferred, rows.data(), 48 * 4);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("scene.glb: images[1]: truncated JPEG"), std::string::npos)
      << s.error().message;
  const Result<ImageData> decoded = decodeImage(**deferred);
  ASSERT_FALSE(decoded.ok());
  EXPECT_NE(decoded.error().message.find("scene.glb: images[1]: truncated JPEG"),
            std::string::npos);

  // The scan names a component the frame does not have.
  Bytes damaged = encode();
  const std::size_t sos = nthMarker(damaged, 0xDA, 1);
  ASSERT_GT(sos, 0u);
  damaged[sos + 5] = std::byte{0x09};
  const Result<std::optional<ImageData>> bad = deferImageDecode(damaged, "scene.glb: images[2]");
  ASSERT_TRUE(bad.ok() && bad->has_value());
  const Status e = decodeInto(**bad, rows.data(), 48 * 4);
  ASSERT_FALSE(e.ok());
  EXPECT_NE(e.error().message.find("scene.glb: images[2]: cannot decode JPEG: "), std::string::npos)
      << e.error().message;
  EXPECT_FALSE(readImageFromMemory(damaged, "scene.glb: images[2]").ok());
  // Rows too short for RGBA texels.
  const Result<std::optional<ImageData>> good = deferImageDecode(encode(), "scene.glb: images[0]");
  ASSERT_TRUE(good.ok() && good->has_value());
  EXPECT_FALSE(decodeInto(**good, rows.data(), 48 * 4 - 1).ok());
}

TEST(JpegIptcTest, WithoutApp13TheBytesAreUsedAsTheyAre) {
  const Result<Bytes> without = jpeg::withoutIptc(encode());
  ASSERT_TRUE(without.ok());
  EXPECT_TRUE(without->empty());
}

// Every input that once crashed OIIO's IPTC parser (tests/fuzz/regressions/fuzz_image) leaves no
// APP13 for it, and reads as an Error or an image without crashing.
TEST(JpegIptcTest, TheFuzzRegressionsLeaveNoApp13) {
  const std::filesystem::path dir =
      std::filesystem::path(WRINKLE_FUZZ_REGRESSIONS_DIR) / "fuzz_image";
  int jpegs = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".jpg") continue;
    SCOPED_TRACE(entry.path().filename().string());
    std::ifstream in(entry.path(), std::ios::binary);
    Bytes bytes;
    for (std::istreambuf_iterator<char> it(in), end; it != end; ++it)
      bytes.push_back(std::byte(*it));
    ASSERT_GT(count(savedMarkers(bytes), JPEG_APP0 + 13), 0) << "the input still holds an APP13";
    const Result<Bytes> without = jpeg::withoutIptc(bytes);
    ASSERT_TRUE(without.ok()) << without.error().message;
    EXPECT_EQ(count(savedMarkers(*without), JPEG_APP0 + 13), 0);
    (void)readImageFromMemory(bytes, "regression", {.unassociatedAlpha = false});
    ++jpegs;
  }
  EXPECT_GE(jpegs, 2);
}

}  // namespace
}  // namespace wrinkle
