// libpng 1.6 with its error callback: libpng reports an error by longjmp()ing back to a setjmp()
// (libpng manual, "Setjmp/longjmp issues"). So each step that may fail is a small function whose
// frame, and every frame libpng calls from it, holds no object with a destructor; the C++ objects
// (pixels, row pointers, messages) live in the callers, which run no libpng call of their own.
// Nothing is printed: warnings are dropped, the first error is kept as the one-line message.
#include "image/png_io.h"

#include "image/huge_image.h"

#include <png.h>
#include <zlib.h>

#include <cerrno>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

namespace wrinkle::png {
namespace {

namespace fs = std::filesystem;

// What libpng's callbacks share with the steps. Plain data only (see above).
struct Io {
  const std::byte* data = nullptr;  // reading: the encoded bytes
  std::size_t size = 0;
  std::size_t at = 0;
  char message[256] = {};     // the first error
  char pending[128] = {};     // an error our own callbacks raise, until onError copies it
};

Io& ioOf(png_structp png, bool errors) {
  return *static_cast<Io*>(errors ? png_get_error_ptr(png) : png_get_io_ptr(png));
}

[[noreturn]] void onError(png_structp png, png_const_charp message) {
  Io& io = ioOf(png, true);
  if (io.message[0] == '\0') std::snprintf(io.message, sizeof io.message, "%s", message);
  png_longjmp(png, 1);
}

// A file that decodes is fine; libpng's warnings (an unknown iCCP profile, a bad tIME) would only
// be noise on the terminal of a user who cannot act on them.
void onWarning(png_structp, png_const_charp) {}

void readBytes(png_structp png, png_bytep out, png_size_t n) {
  Io& io = ioOf(png, false);
  if (n > io.size - io.at) {
    std::snprintf(io.pending, sizeof io.pending, "truncated PNG (the data ends after %zu bytes)",
                  io.size);
    png_error(png, io.pending);
  }
  std::memcpy(out, io.data + io.at, n);
  io.at += n;
}

struct Layout {
  png_uint_32 width = 0, height = 0;
  int channels = 0, bits = 0;
};

// Header and transforms (as OIIO 2.4's PNG reader sets them: see png_io.h).
bool readLayout(png_structp png, png_infop info, Layout* out) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_read_info(png, info);
  const int colorType = png_get_color_type(png, info);
  const int bits = png_get_bit_depth(png, info);
  if (colorType == PNG_COLOR_TYPE_PALETTE || bits < 8 || png_get_valid(png, info, PNG_INFO_tRNS))
    png_set_expand(png);
  if (bits == 16) png_set_swap(png);  // PNG is big-endian; U16 pixels are native (little) endian
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  out->width = png_get_image_width(png, info);
  out->height = png_get_image_height(png, info);
  out->channels = png_get_channels(png, info);
  out->bits = png_get_bit_depth(png, info);
  return true;
}

bool readRows(png_structp png, png_infop info, png_bytepp rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_read_image(png, rows);
  png_read_end(png, info);  // the rest of the file: a cut-off end is an error, not a success
  return true;
}

// Owns the libpng structures of one read (PNGs are written by png_write.cpp, without libpng).
class PngHandle {
 public:
  explicit PngHandle(Io* io) {
    png_ = png_create_read_struct(PNG_LIBPNG_VER_STRING, io, onError, onWarning);
    if (png_) info_ = png_create_info_struct(png_);
  }
  PngHandle(const PngHandle&) = delete;
  PngHandle& operator=(const PngHandle&) = delete;
  ~PngHandle() { png_destroy_read_struct(&png_, info_ ? &info_ : nullptr, nullptr); }
  bool ok() const { return png_ && info_; }
  png_structp png() const { return png_; }
  png_infop info() const { return info_; }

 private:
  png_structp png_ = nullptr;
  png_infop info_ = nullptr;
};

std::vector<png_bytep> rowPointers(const ImageData& image) {
  std::vector<png_bytep> rows(std::size_t(image.height));
  auto* base = const_cast<std::byte*>(image.pixels.data());  // libpng's API is not const
  for (std::size_t y = 0; y < rows.size(); ++y)
    rows[y] = reinterpret_cast<png_bytep>(base + y * image.rowBytes());
  return rows;
}

// libpng's own limit is 10^6 per side; the pixels must also fit in memory. 4 GiB is 16384^2 RGBA
// at 16 bits, the largest image wrinkle writes.
constexpr std::size_t kMaxPixelBytes = std::size_t(1) << 32;

}  // namespace

Result<ImageData> decode(std::span<const std::byte> bytes) {
  if (bytes.size() < 8 || png_sig_cmp(reinterpret_cast<png_const_bytep>(bytes.data()), 0, 8) != 0)
    return Error{"not a PNG file (no PNG signature)"};
  Io io{.data = bytes.data(), .size = bytes.size()};
  PngHandle h(&io);
  if (!h.ok()) return Error{"out of memory for the PNG decoder"};
  png_set_read_fn(h.png(), &io, readBytes);
  Layout layout;
  if (!readLayout(h.png(), h.info(), &layout)) return Error{io.message};
  const PixelType type = layout.bits == 16 ? PixelType::U16 : PixelType::U8;
  const double bytesNeeded =
      double(layout.width) * double(layout.height) * layout.channels * (layout.bits / 8);
  if (bytesNeeded > double(kMaxPixelBytes))
    return Error{"PNG too large (" + std::to_string(layout.width) + "x" +
                 std::to_string(layout.height) + ", more than 4 GiB of pixels)"};
  ImageData image =
      makeImageOnHugePages(int(layout.width), int(layout.height), layout.channels, type);
  std::vector<png_bytep> rows = rowPointers(image);
  if (!readRows(h.png(), h.info(), rows.data())) return Error{io.message};
  return image;
}

}  // namespace wrinkle::png
