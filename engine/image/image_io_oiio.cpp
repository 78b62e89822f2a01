// The OpenImageIO 2.4 side of image_data.h, built as a module (build/lib/libwrinkle-oiio.so) that
// image_data.cpp loads on first use: linking OIIO into every executable costs ~0.4 s of start-up
// (the dynamic loader resolving ~250 libraries), also for commands that never touch an image.
// Only the calls into OIIO live here; argument checks, temporary names and renames stay in
// image_data.cpp. Needs no symbol from the executable (ImageData's helpers are inline).
#include <algorithm>
#include <memory>
#include <string>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>
#include <OpenImageIO/strutil.h>

#include "image/image_io_module.h"

namespace {

using wrinkle::ImageData;
using wrinkle::PixelType;

OIIO::TypeDesc toTypeDesc(PixelType type) {
  switch (type) {
    case PixelType::U8:
      return OIIO::TypeDesc::UINT8;
    case PixelType::U16:
      return OIIO::TypeDesc::UINT16;
    case PixelType::F32:
      return OIIO::TypeDesc::FLOAT;
  }
  return OIIO::TypeDesc::UNKNOWN;
}

// OIIO keeps the reason of a failed open/create in a global, per-thread message.
std::string oiioError(const std::string& local) {
  std::string message = local.empty() ? OIIO::geterror() : local;
  return message.empty() ? "unknown OpenImageIO error" : message;
}

// Reads all pixels of an opened image.
bool readOpened(OIIO::ImageInput& in, ImageData* out, std::string* error) {
  const OIIO::ImageSpec& spec = in.spec();
  if (spec.width <= 0 || spec.height <= 0 || spec.depth > 1 || spec.nchannels <= 0) {
    *error = "unsupported image layout (" + std::to_string(spec.width) + "x" +
             std::to_string(spec.height) + "x" + std::to_string(spec.depth) + ", " +
             std::to_string(spec.nchannels) + " channels)";
    return false;
  }
  PixelType type = PixelType::F32;
  if (spec.format.basetype == OIIO::TypeDesc::UINT8) type = PixelType::U8;
  if (spec.format.basetype == OIIO::TypeDesc::UINT16) type = PixelType::U16;

  ImageData image = ImageData::make(spec.width, spec.height, spec.nchannels, type);
  if (!in.read_image(0, 0, 0, spec.nchannels, toTypeDesc(type), image.pixels.data())) {
    *error = "cannot read pixels: " + oiioError(in.geterror());
    return false;
  }
  if (!in.close()) {
    *error = "cannot read image: " + oiioError(in.geterror());
    return false;
  }
  *out = std::move(image);
  return true;
}

}  // namespace

extern "C" {

__attribute__((visibility("default"))) std::size_t wrinkle_oiio_abi() { return kWrinkleOiioAbi; }

__attribute__((visibility("default"))) bool wrinkle_oiio_read(const char* name, const void* bytes,
                                                              std::size_t size,
                                                              int unassociatedAlpha,
                                                              ImageData* out, std::string* error) {
  OIIO::ImageSpec config;
  // Without this hint OIIO multiplies colour by alpha on read (docs/platform.md, OpenImageIO).
  if (unassociatedAlpha) config.attribute("oiio:UnassociatedAlpha", 1);
  std::unique_ptr<OIIO::ImageInput> in;
  if (bytes) {
    // OIIO reads from memory through an IOProxy but picks the reader by the name's extension.
    // OIIO 2.4's open(name, &config, &proxy) drops the proxy whenever config is non-null (it
    // then looks for a file called `name`: docs/platform.md, OpenImageIO 2.4); the proxy
    // passed as the config attribute "oiio:ioproxy" (a pointer to the proxy pointer) reaches the
    // reader together with the other options.
    OIIO::Filesystem::IOMemReader proxy(const_cast<void*>(bytes), size);
    void* proxyPointer = &proxy;
    config.attribute("oiio:ioproxy", OIIO::TypeDesc::PTR, &proxyPointer);
    in = OIIO::ImageInput::open(name, &config);
    if (!in) {
      *error = "cannot decode image: " + oiioError({});
      return false;
    }
    return readOpened(*in, out, error);
  }
  in = OIIO::ImageInput::open(name, &config);
  if (!in) {
    *error = "cannot open image: " + oiioError({});
    return false;
  }
  return readOpened(*in, out, error);
}

__attribute__((visibility("default"))) bool wrinkle_oiio_write(const char* realName,
                                                               const char* tempPath,
                                                               const ImageData* image,
                                                               std::string* error) {
  // The writer comes from the real name, so its errors name that; only open() sees the temporary.
  std::unique_ptr<OIIO::ImageOutput> out = OIIO::ImageOutput::create(realName);
  if (!out) {
    const std::string ext = OIIO::Strutil::lower(OIIO::Filesystem::extension(realName));
    *error = "no writer for '" + ext + "': " + oiioError({});
    return false;
  }
  const OIIO::TypeDesc type = toTypeDesc(image->type);
  // The file's pixel type is the buffer's: F32 goes to EXR as FLOAT, never as half (which would
  // silently round normals and error images to 11 bits).
  OIIO::ImageSpec spec(image->width, image->height, image->channels, type);
  // ImageData holds values as stored. Without this, OIIO assumes premultiplied input and divides
  // colour by alpha before writing an (always unassociated) PNG.
  spec.attribute("oiio:UnassociatedAlpha", 1);
  // zlib level 6 (the default) spends 2-3x the time of level 3 on renders for ~20% smaller files;
  // renders are written far more often than they are archived.
  spec.attribute("png:compressionLevel", 3);
  if (!out->open(tempPath, spec)) {
    *error = "cannot create file: " + oiioError(out->geterror());
    return false;
  }
  const bool written = out->write_image(type, image->pixels.data());
  const bool closed = out->close();
  if (!written || !closed) {
    *error = "cannot write: " + oiioError(out->geterror());
    return false;
  }
  return true;
}

__attribute__((visibility("default"))) bool wrinkle_oiio_compare(const ImageData* a, const ImageData* b,
                                                                 double failThreshold, ImageData* diff,
                                                                 float diffGain,
                                                                 wrinkle::ImageComparison* out,
                                                                 std::string* error) {
  // Both buffers are wrapped, not copied; ImageBuf only reads them here.
  const OIIO::ImageSpec spec(a->width, a->height, a->channels, toTypeDesc(a->type));
  const OIIO::ImageBuf A(spec, const_cast<std::byte*>(a->pixels.data()));
  const OIIO::ImageBuf B(spec, const_cast<std::byte*>(b->pixels.data()));
  const auto r = OIIO::ImageBufAlgo::compare(A, B, float(failThreshold), float(failThreshold));
  // OIIO 2.4 also sets r.error when pixels fail the threshold; only a message means it failed.
  if (const std::string message = OIIO::geterror(); r.error && !message.empty()) {
    *error = "cannot compare the images: " + message;
    return false;
  }
  out->meanError = r.meanerror;
  out->rmsError = r.rms_error;
  out->psnr = r.PSNR;
  out->maxError = r.maxerror;
  out->failPixels = r.nfail;
  out->pixels = std::size_t(a->width) * std::size_t(a->height);
  out->maxX = r.maxx;
  out->maxY = r.maxy;
  out->maxChannel = r.maxc;
  if (!diff) return true;
  OIIO::ROI colour = A.roi();
  colour.chend = std::min(a->channels, 3);
  OIIO::ImageBuf d = OIIO::ImageBufAlgo::absdiff(A, B, colour);
  d = OIIO::ImageBufAlgo::mul(d, diffGain);
  if (colour.chend < 3) d = OIIO::ImageBufAlgo::channels(d, 3, {0, 0, 0});  // grey to RGB
  *diff = ImageData::make(a->width, a->height, 3, PixelType::U8);
  OIIO::ROI rgb = d.roi();  // exactly three channels, whatever absdiff kept
  rgb.chbegin = 0;
  rgb.chend = 3;
  if (d.has_error() || d.nchannels() < 3 || !d.get_pixels(rgb, OIIO::TypeDesc::UINT8, diff->pixels.data())) {
    *error = "cannot build the difference image: " + d.geterror();
    return false;
  }
  return true;
}

}  // extern "C"
