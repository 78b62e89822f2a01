// libjpeg reports errors through error_exit, which must not return: it longjmp()s back to the
// step that called libjpeg (libjpeg.txt, "Error handling"). As in png_io.cpp, each step is a small
// function whose frame holds no object with a destructor; the pixels live in the caller.
#include "image/jpeg_io.h"

#include <csetjmp>
#include <cstdint>
#include <cstdio>
#include <new>
#include <optional>
#include <string>
#include <utility>
#include <vector>

// jpeglib.h needs size_t and FILE declared first, jerror.h jpeglib.h.
#include <jpeglib.h>

#include <jerror.h>

#include "image/huge_image.h"
#include "image/image_header.h"

namespace wrinkle::jpeg {
namespace {

// libjpeg's error manager with what the steps need; `base` first, as libjpeg hands back &base.
struct Errors {
  jpeg_error_mgr base;
  std::jmp_buf jump;
  bool endedEarly = false;
  char message[JMSG_LENGTH_MAX] = {};
};

[[noreturn]] void onError(j_common_ptr info) {
  Errors& e = *reinterpret_cast<Errors*>(info->err);
  info->err->format_message(info, e.message);
  std::longjmp(e.jump, 1);
}

// Warnings (level -1) and traces are not printed. A premature end is remembered: libjpeg then
// makes up the missing rows, a picture nobody drew.
void onMessage(j_common_ptr info, int level) {
  if (level < 0 && info->err->msg_code == JWRN_JPEG_EOF)
    reinterpret_cast<Errors*>(info->err)->endedEarly = true;
}

// The header, read from the bytes (before the output is chosen: decodeRgba asks for RGBA).
bool readHeader(jpeg_decompress_struct* info, Errors* errors, std::span<const std::byte> bytes) {
  if (setjmp(errors->jump)) return false;
  jpeg_create_decompress(info);
  jpeg_mem_src(info, reinterpret_cast<const unsigned char*>(bytes.data()),
               static_cast<unsigned long>(bytes.size()));
  jpeg_read_header(info, TRUE);
  return true;
}

bool startDecompress(jpeg_decompress_struct* info, Errors* errors) {
  if (setjmp(errors->jump)) return false;
  jpeg_start_decompress(info);
  return true;
}

// The header and the decompressor's start, with libjpeg's default output (grey or RGB).
bool start(jpeg_decompress_struct* info, Errors* errors, std::span<const std::byte> bytes) {
  return readHeader(info, errors, bytes) && startDecompress(info, errors);
}

// Every row of the output into `rows`, row y at y * pitch.
bool readRows(jpeg_decompress_struct* info, Errors* errors, std::byte* rows, std::size_t pitch) {
  if (setjmp(errors->jump)) return false;
  while (info->output_scanline < info->output_height) {
    JSAMPROW row = reinterpret_cast<JSAMPROW>(rows + std::size_t(info->output_scanline) * pitch);
    jpeg_read_scanlines(info, &row, 1);
  }
  jpeg_finish_decompress(info);
  return true;
}

// What withoutIptc's marker processor needs: where the bytes lie, and what it found.
struct MarkerScan {
  Errors errors;
  std::span<const std::byte> bytes;
  std::vector<std::size_t> codes;  // offsets of the APP13 marker codes libjpeg read
  bool lost = false;               // an APP13 whose code is not where the source says
};

bool nextByte(j_decompress_ptr info, unsigned* out) {
  jpeg_source_mgr* src = info->src;
  if (src->bytes_in_buffer == 0 && !src->fill_input_buffer(info)) return false;
  --src->bytes_in_buffer;
  *out = *src->next_input_byte++;
  return true;
}

// libjpeg's processor for APP13, called right after it read the marker's code: notes where the
// code lies and skips the segment as libjpeg's own reader of a saved marker does (a length below
// 2 skips only the length itself). The source is the bytes themselves (jpeg_mem_src) until they
// run out, then libjpeg's two-byte end marker, which never holds an APP13 code.
boolean skipApp13(j_decompress_ptr info) {
  MarkerScan& scan = *static_cast<MarkerScan*>(info->client_data);
  const auto begin = reinterpret_cast<std::uintptr_t>(scan.bytes.data());
  const auto at = reinterpret_cast<std::uintptr_t>(info->src->next_input_byte);
  scan.lost |= !(at >= begin + 2 && at <= begin + scan.bytes.size() &&
                 std::to_integer<unsigned>(scan.bytes[at - begin - 1]) == JPEG_APP0 + 13);
  if (!scan.lost) {
    try {  // no exception may cross libjpeg's C frames
      scan.codes.push_back(at - begin - 1);
    } catch (const std::bad_alloc&) {
      scan.lost = true;
    }
  }
  unsigned high = 0, low = 0;
  if (!nextByte(info, &high) || !nextByte(info, &low)) return FALSE;
  const long length = long(high << 8 | low) - 2;
  if (length > 0) info->src->skip_input_data(info, length);
  return TRUE;
}

// The steps OpenImageIO 2.4's JPEG reader takes before it parses the saved markers (the header,
// CMYK asked for as CMYK, the decompressor started, which reads every scan of a multi-scan file),
// with APP13 going to skipApp13. Warnings stop neither (both fuzz regressions warn before their
// APP13), so it reads exactly as far as OIIO does.
void scanMarkers(jpeg_decompress_struct* info, MarkerScan* scan) {
  if (setjmp(scan->errors.jump)) return;
  jpeg_create_decompress(info);
  jpeg_mem_src(info, reinterpret_cast<const unsigned char*>(scan->bytes.data()),
               static_cast<unsigned long>(scan->bytes.size()));
  jpeg_set_marker_processor(info, JPEG_APP0 + 13, skipApp13);
  if (jpeg_read_header(info, FALSE) != JPEG_HEADER_OK) return;
  if (info->jpeg_color_space == JCS_CMYK || info->jpeg_color_space == JCS_YCCK)
    info->out_color_space = JCS_CMYK;
  jpeg_start_decompress(info);
}

}  // namespace

Result<std::vector<std::byte>> withoutIptc(std::span<const std::byte> bytes) {
  // An APP13 code is an 0xED right after an 0xFF (fill bytes included): without that pair there is
  // none, and no pass of libjpeg (which decodes every scan of a progressive file) is needed.
  bool pair = false;
  for (std::size_t i = 1; i < bytes.size() && !pair; ++i)
    pair = bytes[i] == std::byte{0xED} && bytes[i - 1] == std::byte{0xFF};
  if (!pair) return std::vector<std::byte>{};
  jpeg_decompress_struct info{};
  MarkerScan scan;
  scan.bytes = bytes;
  info.err = jpeg_std_error(&scan.errors.base);
  scan.errors.base.error_exit = onError;
  scan.errors.base.emit_message = onMessage;
  info.client_data = &scan;
  scanMarkers(&info, &scan);
  jpeg_destroy_decompress(&info);
  if (scan.lost) return Error{"a JPEG APP13 segment could not be located to remove"};
  std::vector<std::byte> out;
  if (scan.codes.empty()) return out;
  out.assign(bytes.begin(), bytes.end());
  for (std::size_t code : scan.codes) out[code] = std::byte{JPEG_APP0 + 15};
  return out;
}

bool decodable(std::span<const std::byte> bytes) {
  const std::optional<ImageHeader> h = readImageHeader(bytes);
  return h && h->format == ImageFormat::Jpeg && h->bits == 8 &&
         (h->channels == 1 || h->channels == 3);
}

Result<ImageData> decode(std::span<const std::byte> bytes) {
  jpeg_decompress_struct info{};
  Errors errors;
  info.err = jpeg_std_error(&errors.base);
  errors.base.error_exit = onError;
  errors.base.emit_message = onMessage;
  Result<ImageData> out = Error{};
  if (!start(&info, &errors, bytes)) {
    out = Error{std::string("cannot decode JPEG: ") + errors.message};
  } else if (info.output_components != 1 && info.output_components != 3) {
    out = Error{"JPEG decodes to " + std::to_string(info.output_components) + " components"};
  } else {
    ImageData image = makeImageOnHugePages(int(info.output_width), int(info.output_height),
                                           info.output_components, PixelType::U8);
    if (!readRows(&info, &errors, image.pixels.data(), image.rowBytes())) {
      out = Error{std::string("cannot decode JPEG: ") + errors.message};
    } else if (errors.endedEarly) {
      out =
          Error{"truncated JPEG (the data ends after " + std::to_string(bytes.size()) + " bytes)"};
    } else {
      out = std::move(image);
    }
  }
  jpeg_destroy_decompress(&info);
  return out;
}

Status decodeRgba(std::span<const std::byte> bytes, int width, int height, std::byte* rows,
                  std::size_t pitch) {
  jpeg_decompress_struct info{};
  Errors errors;
  info.err = jpeg_std_error(&errors.base);
  errors.base.error_exit = onError;
  errors.base.emit_message = onMessage;
  Status out;
  if (!readHeader(&info, &errors, bytes)) {
    out = Error{std::string("cannot decode JPEG: ") + errors.message};
  } else if (info.num_components != 3 || int(info.image_width) != width ||
             int(info.image_height) != height) {
    out = Error{"the JPEG is not the " + std::to_string(width) + "x" + std::to_string(height) +
                " colour image its header was read as"};
  } else if (info.jpeg_color_space != JCS_YCbCr && info.jpeg_color_space != JCS_RGB) {
    // libjpeg takes every 3-component file for one of the two (jdapimin.c); a guard.
    out = Error{"the JPEG's colour space is neither YCbCr nor RGB"};
  } else {
    info.out_color_space = JCS_EXT_RGBA;  // JCS_RGB's conversion, with alpha 255 after each texel
    if (!startDecompress(&info, &errors) || !readRows(&info, &errors, rows, pitch)) {
      out = Error{std::string("cannot decode JPEG: ") + errors.message};
    } else if (errors.endedEarly) {
      out =
          Error{"truncated JPEG (the data ends after " + std::to_string(bytes.size()) + " bytes)"};
    }
  }
  jpeg_destroy_decompress(&info);
  return out;
}

}  // namespace wrinkle::jpeg
