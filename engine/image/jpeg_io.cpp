// libjpeg reports errors through error_exit, which must not return: it longjmp()s back to the
// step that called libjpeg (libjpeg.txt, "Error handling"). As in png_io.cpp, each step is a small
// function whose frame holds no object with a destructor; the pixels live in the caller.
#include "image/jpeg_io.h"

#include <csetjmp>
#include <cstdio>
#include <optional>
#include <string>
#include <utility>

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

bool start(jpeg_decompress_struct* info, Errors* errors, std::span<const std::byte> bytes) {
  if (setjmp(errors->jump)) return false;
  jpeg_create_decompress(info);
  jpeg_mem_src(info, reinterpret_cast<const unsigned char*>(bytes.data()),
               static_cast<unsigned long>(bytes.size()));
  jpeg_read_header(info, TRUE);
  jpeg_start_decompress(info);
  return true;
}

bool readRows(jpeg_decompress_struct* info, Errors* errors, ImageData* image) {
  if (setjmp(errors->jump)) return false;
  while (info->output_scanline < info->output_height) {
    JSAMPROW row = reinterpret_cast<JSAMPROW>(
        image->pixels.data() + std::size_t(info->output_scanline) * image->rowBytes());
    jpeg_read_scanlines(info, &row, 1);
  }
  jpeg_finish_decompress(info);
  return true;
}

}  // namespace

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
    if (!readRows(&info, &errors, &image)) {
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

}  // namespace wrinkle::jpeg
