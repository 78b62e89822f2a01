// Image files: PNG through libpng (png_io.cpp), 8-bit grey or colour JPEG through libjpeg
// (jpeg_io.cpp), everything else through OpenImageIO 2.4, loaded on first use: the calls into OIIO
// live in a module (image_io_oiio.cpp, build/lib/libwrinkle-oiio.so) that this file dlopens only
// when a file needs it, so that a render, which reads and writes PNG and JPEG only, never pays
// OIIO's ~0.4 s of dynamic linking. The checks of arguments, temporary names and renames stay here.
#include "image/image_data.h"

#include "core/enum_names.h"

#include <dlfcn.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <atomic>
#include <cctype>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <initializer_list>
#include <fstream>
#include <memory>
#include <optional>
#include <mutex>
#include <string>
#include <system_error>
#include <thread>
#include <utility>
#include <vector>

#include "core/install_dirs.h"
#include "core/temporaries.h"
#include "image/image_compare.h"
#include "image/image_header.h"
#include "image/image_io_module.h"
#include "image/jpeg_io.h"
#include "image/png_io.h"

namespace wrinkle {
namespace {

namespace fs = std::filesystem;

std::string lowerExtension(const fs::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

// Whether a format holds the pixel type as it is. OIIO would convert silently instead (16-bit to
// 8 for JPEG, anything to half or float for EXR); other extensions are left to OIIO.
bool formatHolds(const std::string& ext, PixelType type) {
  if (ext == ".png") return type == PixelType::U8 || type == PixelType::U16;
  if (ext == ".exr") return type == PixelType::F32;
  if (ext == ".jpg" || ext == ".jpeg") return type == PixelType::U8;
  return true;
}

}  // namespace

const char* pixelTypeName(PixelType type) {
  static constexpr std::pair<PixelType, const char*> kNames[] = {
      {PixelType::U8, "8-bit"}, {PixelType::U16, "16-bit"}, {PixelType::F32, "32-bit float"}};
  return enumName<PixelType>(kNames, type);
}

float ImageData::at(int x, int y, int c) const {
  const std::size_t i =
      (std::size_t(y) * std::size_t(width) + std::size_t(x)) * std::size_t(channels) +
      std::size_t(c);
  switch (type) {
    case PixelType::U8:
      return static_cast<float>(data<std::uint8_t>()[i]) / 255.0f;
    case PixelType::U16:
      return static_cast<float>(data<std::uint16_t>()[i]) / 65535.0f;
    case PixelType::F32:
      return data<float>()[i];
  }
  return 0.0f;
}

namespace {

// The module, loaded once. Leaked on purpose: a preload thread may still be loading it when the
// process exits, and must not find it destroyed.
struct Module {
  WrinkleOiioReadFn* read = nullptr;
  WrinkleOiioWriteFn* write = nullptr;
  WrinkleOiioCompareFn* compare = nullptr;
  std::string error;  // why it could not be loaded, when read == nullptr
  std::string path;   // the file loaded, when read != nullptr
};

Module& moduleState() {
  static Module* const state = new Module;
  return *state;
}

std::once_flag& loadOnce() {
  static std::once_flag flag;
  return flag;
}

// Where the module may be: $WRINKLE_OIIO_MODULE alone when set; else the installed one when this
// program runs from an install (core/install_dirs.h), <exe dir>/../lib (the build tree's layout:
// bin/ beside lib/), then the path it was built at.
std::vector<std::string> moduleCandidates() {
  if (const char* env = std::getenv("WRINKLE_OIIO_MODULE"); env && *env) return {env};
  std::vector<std::string> out;
  if (const fs::path lib = installedLibDir(); !lib.empty()) {
    out.push_back((lib / WRINKLE_OIIO_MODULE_NAME).string());
  }
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    out.push_back((exe.parent_path().parent_path() / "lib" / WRINKLE_OIIO_MODULE_NAME).string());
  }
#ifdef WRINKLE_OIIO_MODULE_BUILD_PATH
  if (std::find(out.begin(), out.end(), WRINKLE_OIIO_MODULE_BUILD_PATH) == out.end()) {
    out.push_back(WRINKLE_OIIO_MODULE_BUILD_PATH);
  }
#endif
  return out;
}

void loadModule(Module& m) {
  std::string tried;
  for (const std::string& path : moduleCandidates()) {
    if (!tried.empty()) tried += "; ";
    tried += "'" + path + "': ";
    // Never closed: OIIO keeps threads and global state.
    void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
      const char* why = ::dlerror();
      tried += why ? why : "dlopen failed";
      continue;
    }
    auto* abi = reinterpret_cast<WrinkleOiioAbiFn*>(::dlsym(handle, "wrinkle_oiio_abi"));
    auto* read = reinterpret_cast<WrinkleOiioReadFn*>(::dlsym(handle, "wrinkle_oiio_read"));
    auto* write = reinterpret_cast<WrinkleOiioWriteFn*>(::dlsym(handle, "wrinkle_oiio_write"));
    auto* compare = reinterpret_cast<WrinkleOiioCompareFn*>(::dlsym(handle, "wrinkle_oiio_compare"));
    if (!abi || !read || !write || !compare) {
      const char* why = ::dlerror();
      tried += std::string("not a wrinkle OpenImageIO module: ") + (why ? why : "missing symbols");
      continue;
    }
    if (abi() != kWrinkleOiioAbi) {
      tried += "built from another version of wrinkle (rebuild the target wrinkle_oiio)";
      continue;
    }
    m.read = read;
    m.write = write;
    m.compare = compare;
    m.path = path;
    return;
  }
  m.error = "cannot load the OpenImageIO module " WRINKLE_OIIO_MODULE_NAME " (" + tried +
            "); set WRINKLE_OIIO_MODULE to its path";
}

const Module& module() {
  Module& m = moduleState();
  std::call_once(loadOnce(), [&m] { loadModule(m); });
  return m;
}

// The decoder of its own for these bytes: libpng for PNG, libjpeg for 8-bit grey or colour JPEG;
// nullptr leaves them to OpenImageIO. Asked for premultiplied colour, only OIIO's reader gives it
// (with its own rounding and gamma rules, kept rather than imitated).
using Decoder = Result<ImageData> (*)(std::span<const std::byte>);
Decoder nativeDecoder(std::span<const std::byte> bytes, const ImageReadOptions& options) {
  const std::optional<ImageFormat> format = sniffImageFormat(bytes);
  if (!options.unassociatedAlpha || !format) return nullptr;
  if (*format == ImageFormat::Png) return png::decode;
  return jpeg::decodable(bytes) ? jpeg::decode : nullptr;
}

// A whole file, read without zero-filling the buffer first.
struct FileBytes {
  std::unique_ptr<std::byte[]> data;
  std::size_t size = 0;
  std::span<const std::byte> span() const { return {data.get(), size}; }
};

Result<FileBytes> readFileBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  const std::streamoff size = in ? std::streamoff(in.tellg()) : -1;
  FileBytes bytes;
  if (size >= 0) {
    bytes.size = std::size_t(size);
    bytes.data = std::make_unique_for_overwrite<std::byte[]>(bytes.size);
    in.seekg(0);
  }
  if (size < 0 || !in.read(reinterpret_cast<char*>(bytes.data.get()), size))
    return Error{std::string("cannot read the file: ") + std::strerror(errno)};
  return bytes;
}

// The first bytes of a file, enough for a signature.
std::array<std::byte, 8> fileSignature(const fs::path& path) {
  std::array<std::byte, 8> head{};
  std::ifstream in(path, std::ios::binary);
  in.read(reinterpret_cast<char*>(head.data()), head.size());
  return head;
}

// The first bytes of a file, enough for a PNG's IHDR or a JPEG's frame header after its metadata.
std::vector<std::byte> fileHead(const fs::path& path) {
  std::vector<std::byte> head(std::size_t{256} << 10);
  std::ifstream in(path, std::ios::binary);
  in.read(reinterpret_cast<char*>(head.data()), std::streamsize(head.size()));
  head.resize(std::size_t(std::max<std::streamsize>(in.gcount(), 0)));
  return head;
}

}  // namespace

void preloadImageIo() {
  static std::once_flag started;
  // Detached: image calls wait on the load through loadOnce(), not on the thread.
  std::call_once(started, [] { std::thread([] { (void)module(); }).detach(); });
}

bool decodingNeedsImageIo(std::span<const std::byte> head) {
  return nativeDecoder(head, {}) == nullptr;
}

Status loadImageIo() {
  const Module& m = module();
  if (!m.read) return Error{m.error};
  return {};
}

Result<fs::path> imageIoModulePath() {
  const Module& m = module();
  if (!m.read) return Error{m.error};
  return fs::path(m.path);
}

Result<ImageData> readImage(const fs::path& path, ImageReadOptions options) {
  const std::string name = path.string();
  std::error_code ec;
  if (!fs::exists(path, ec)) return Error{name + ": no such file"};
  if (Status s = checkImageClaim(fileHead(path), name); !s) return s.error();
  const std::array<std::byte, 8> head = fileSignature(path);
  if (options.unassociatedAlpha && sniffImageFormat(head)) {
    Result<FileBytes> bytes = readFileBytes(path);
    if (!bytes) return Error{name + ": " + bytes.error().message};
    if (Decoder decode = nativeDecoder(bytes->span(), options)) {
      Result<ImageData> image = decode(bytes->span());
      if (!image) return Error{name + ": " + image.error().message};
      return image;
    }
  }
  if (sniffImageFormat(head) == ImageFormat::Jpeg) {  // through memory, without IPTC (withoutIptc)
    Result<FileBytes> bytes = readFileBytes(path);
    if (!bytes) return Error{name + ": " + bytes.error().message};
    return readImageFromMemory(bytes->span(), name, options);
  }
  const Module& m = module();
  if (!m.read) return Error{name + ": " + m.error};
  ImageData image;
  std::string error;
  if (!m.read(name.c_str(), nullptr, 0, options.unassociatedAlpha ? 1 : 0, &image, &error)) {
    return Error{name + ": " + error};
  }
  return image;
}

Result<ImageData> readImageFromMemory(std::span<const std::byte> bytes,
                                      const std::string& nameForErrors,
                                      ImageReadOptions options) {
  if (bytes.empty()) return Error{nameForErrors + ": no image data (0 bytes)"};
  const std::optional<ImageFormat> format = sniffImageFormat(bytes);
  if (!format) {  // glTF's two formats; OIIO would otherwise try every reader it has on them
    return Error{nameForErrors + ": the bytes are neither PNG nor JPEG (the formats an image held "
                                 "in memory may have)"};
  }
  if (Status s = checkImageClaim(bytes, nameForErrors); !s) return s.error();
  if (Decoder decode = nativeDecoder(bytes, options)) {
    Result<ImageData> image = decode(bytes);
    if (!image) return Error{nameForErrors + ": " + image.error().message};
    return image;
  }
  const Module& m = module();
  if (!m.read) return Error{nameForErrors + ": " + m.error};
  // OIIO reads from memory through an IOProxy but picks the reader by the name's extension.
  const bool png = *format == ImageFormat::Png;
  std::vector<std::byte> stripped;
  if (!png) {
    Result<std::vector<std::byte>> without = jpeg::withoutIptc(bytes);
    if (!without) return Error{nameForErrors + ": " + without.error().message};
    stripped = std::move(*without);
  }
  const std::span<const std::byte> read = stripped.empty() ? bytes : std::span<const std::byte>(stripped);
  ImageData image;
  std::string error;
  if (!m.read(png ? "memory.png" : "memory.jpg", read.data(), read.size(),
              options.unassociatedAlpha ? 1 : 0, &image, &error)) {
    return Error{nameForErrors + ": " + error};
  }
  return image;
}

namespace {

std::string usedBySuffix(const EncodedImage& e) {
  return e.usedBy.empty() ? std::string() : " (used by " + e.usedBy + ")";
}

// An 8-bit RGB JPEG: one of jpeg::decodable's (libjpeg's path), and one that decodeInto widens.
bool deferrable(const std::optional<ImageHeader>& h) {
  return h && h->format == ImageFormat::Jpeg && h->bits == 8 && h->channels == 3;
}

}  // namespace

bool decodeCanBeDeferred(std::span<const std::byte> head) { return deferrable(readImageHeader(head)); }

Result<std::optional<ImageData>> deferImageDecode(std::span<const std::byte> bytes,
                                                  const std::string& nameForErrors,
                                                  const std::string& usedBy) {
  const std::optional<ImageHeader> h = readImageHeader(bytes);
  if (!deferrable(h)) return std::optional<ImageData>{};
  if (Status s = checkImageClaim(bytes, nameForErrors); !s) return s.error();
  ImageData image;
  image.width = h->width;
  image.height = h->height;
  image.channels = 3;
  image.type = PixelType::U8;
  image.encoded = std::make_shared<const EncodedImage>(
      EncodedImage{{bytes.begin(), bytes.end()}, nameForErrors, usedBy});
  return std::optional<ImageData>(std::move(image));
}

Status decodeInto(const ImageData& image, std::byte* rows, std::size_t pitch) {
  if (!image.encoded) return Error{"decodeInto: the image is decoded already"};
  const EncodedImage& e = *image.encoded;
  if (pitch < std::size_t(image.width) * 4)
    return Error{e.nameForErrors + ": rows of " + std::to_string(pitch) + " bytes cannot hold " +
                 std::to_string(image.width) + " RGBA texels"};
  if (Status s = jpeg::decodeRgba(e.bytes, image.width, image.height, rows, pitch); !s)
    return Error{e.nameForErrors + ": " + s.error().message + usedBySuffix(e)};
  return {};
}

Result<ImageData> decodeImage(const ImageData& image) {
  if (!image.encoded) return image;
  Result<ImageData> decoded =
      readImageFromMemory(image.encoded->bytes, image.encoded->nameForErrors);
  if (!decoded) return Error{decoded.error().message + usedBySuffix(*image.encoded)};
  if (decoded->width != image.width || decoded->height != image.height ||
      decoded->channels != image.channels || decoded->type != image.type)
    return Error{image.encoded->nameForErrors + ": the image does not decode to the " +
                 std::to_string(image.width) + "x" + std::to_string(image.height) +
                 " RGB its header describes" + usedBySuffix(*image.encoded)};
  return decoded;
}

Status writeImage(const fs::path& path, const ImageData& image) {
  const std::string name = path.string();
  const fs::path dir = path.parent_path().empty() ? fs::path(".") : path.parent_path();
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    return Error{name + ": folder '" + dir.string() + "' does not exist"};
  }
  if (image.width <= 0 || image.height <= 0 || image.channels <= 0 ||
      image.pixels.size() != image.byteSize()) {
    return Error{name + ": invalid image (" + std::to_string(image.width) + "x" +
                 std::to_string(image.height) + ", " + std::to_string(image.channels) +
                 " channels, " + std::to_string(image.pixels.size()) + " bytes)"};
  }
  const std::string ext = lowerExtension(path);
  if (!formatHolds(ext, image.type)) {
    return Error{name + ": a " + ext + " file cannot hold " + pixelTypeName(image.type) +
                 " pixels (use .png for 8/16-bit, .exr for float)"};
  }
  if (ext == ".png" && image.channels > 4) {
    return Error{name + ": PNG holds at most 4 channels, not " + std::to_string(image.channels)};
  }

  Temporary temp(temporaryPath(path));  // removed on failure, and by SIGINT (core/temporaries.h)
  if (ext == ".png") {
    if (Status s = png::writeFile(temp.path(), image); !s) return Error{name + ": " + s.error().message};
  } else {
    const Module& m = module();
    if (!m.write) return Error{name + ": " + m.error};
    std::string error;
    if (!m.write(name.c_str(), temp.path().c_str(), &image, &error)) return Error{name + ": " + error};
  }

  fs::rename(temp.path(), path, ec);
  if (ec) return Error{name + ": cannot rename the temporary file into place: " + ec.message()};
  temp.release();
  return {};
}

Result<ImageComparison> compareImagesWithImageIo(const ImageData& a, const ImageData& b, double failThreshold,
                                                 ImageData* diff, float diffGain) {
  if (Status s = checkComparable(a, b); !s) return s.error();
  const Module& m = module();
  if (!m.compare) return Error{m.error};
  ImageComparison out;
  std::string error;
  if (!m.compare(&a, &b, failThreshold, diff, diffGain, &out, &error)) return Error{error};
  return out;
}

}  // namespace wrinkle
