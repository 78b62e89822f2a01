// Image files through OpenImageIO 2.4.
#include "image_data.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <initializer_list>
#include <memory>
#include <string>
#include <system_error>
#include <utility>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

namespace wrinkle {
namespace {

namespace fs = std::filesystem;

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

const char* pixelTypeName(PixelType type) {
  switch (type) {
    case PixelType::U8:
      return "8-bit";
    case PixelType::U16:
      return "16-bit";
    case PixelType::F32:
      return "32-bit float";
  }
  return "unknown";
}

// OIIO keeps the reason of a failed open/create in a global, per-thread message.
std::string oiioError(const std::string& local) {
  std::string message = local.empty() ? OIIO::geterror() : local;
  return message.empty() ? "unknown OpenImageIO error" : message;
}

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

// Removes the temporary file unless the write got as far as renaming it.
class TempFile {
 public:
  explicit TempFile(fs::path path) : path_(std::move(path)) {}
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  ~TempFile() {
    if (!path_.empty()) {
      std::error_code ignored;
      fs::remove(path_, ignored);
    }
  }
  const fs::path& path() const { return path_; }
  void release() { path_.clear(); }

 private:
  fs::path path_;
};

// "<dir>/.<stem>.tmp<pid>-<n><ext>": the same folder, so rename() is atomic; hidden; unique per
// process and call, so parallel writers of one file do not collide; the real extension is kept
// because OIIO picks formats by extension wherever it is handed a name.
fs::path temporaryName(const fs::path& path) {
  static std::atomic<unsigned> counter{0};
  std::string name = path.stem().string();
  name.insert(0, 1, '.');  // (not "." + string: GCC 12 -O3 gives a false -Wrestrict there)
  name += ".tmp" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
  name += path.extension().string();
  return path.parent_path() / name;
}

}  // namespace

std::size_t pixelTypeSize(PixelType type) {
  switch (type) {
    case PixelType::U8:
      return 1;
    case PixelType::U16:
      return 2;
    case PixelType::F32:
      return 4;
  }
  return 0;
}

ImageData ImageData::make(int width, int height, int channels, PixelType type) {
  ImageData image;
  image.width = width;
  image.height = height;
  image.channels = channels;
  image.type = type;
  image.pixels.assign(image.byteSize(), std::byte{0});
  return image;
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

// Reads all pixels of an opened image; `name` is what errors call it.
Result<ImageData> readOpened(OIIO::ImageInput& in, const std::string& name) {
  const OIIO::ImageSpec& spec = in.spec();
  if (spec.width <= 0 || spec.height <= 0 || spec.depth > 1 || spec.nchannels <= 0) {
    return Error{name + ": unsupported image layout (" + std::to_string(spec.width) + "x" +
                 std::to_string(spec.height) + "x" + std::to_string(spec.depth) + ", " +
                 std::to_string(spec.nchannels) + " channels)"};
  }
  PixelType type = PixelType::F32;
  if (spec.format.basetype == OIIO::TypeDesc::UINT8) type = PixelType::U8;
  if (spec.format.basetype == OIIO::TypeDesc::UINT16) type = PixelType::U16;

  ImageData image = ImageData::make(spec.width, spec.height, spec.nchannels, type);
  if (!in.read_image(0, 0, 0, spec.nchannels, toTypeDesc(type), image.pixels.data())) {
    return Error{name + ": cannot read pixels: " + oiioError(in.geterror())};
  }
  if (!in.close()) return Error{name + ": cannot read image: " + oiioError(in.geterror())};
  return image;
}

// A file name whose extension matches the bytes' signature; "memory" (no extension) otherwise.
std::string signatureName(std::span<const std::byte> bytes) {
  auto starts = [&](std::initializer_list<unsigned char> magic) {
    if (bytes.size() < magic.size()) return false;
    std::size_t i = 0;
    for (unsigned char m : magic) {
      if (std::to_integer<unsigned char>(bytes[i++]) != m) return false;
    }
    return true;
  };
  if (starts({0x89, 'P', 'N', 'G'})) return "memory.png";
  if (starts({0xFF, 0xD8, 0xFF})) return "memory.jpg";
  if (starts({'B', 'M'})) return "memory.bmp";
  if (starts({'G', 'I', 'F'})) return "memory.gif";
  return "memory";
}

}  // namespace

Result<ImageData> readImage(const fs::path& path, ImageReadOptions options) {
  const std::string name = path.string();
  std::error_code ec;
  if (!fs::exists(path, ec)) return Error{name + ": no such file"};

  OIIO::ImageSpec config;
  // Without this hint OIIO multiplies colour by alpha on read (NOTES-debian12.md, Images).
  if (options.unassociatedAlpha) config.attribute("oiio:UnassociatedAlpha", 1);
  std::unique_ptr<OIIO::ImageInput> in = OIIO::ImageInput::open(name, &config);
  if (!in) return Error{name + ": cannot open image: " + oiioError({})};
  return readOpened(*in, name);
}

Result<ImageData> readImageFromMemory(std::span<const std::byte> bytes,
                                      const std::string& nameForErrors,
                                      ImageReadOptions options) {
  if (bytes.empty()) return Error{nameForErrors + ": no image data (0 bytes)"};
  OIIO::ImageSpec config;
  if (options.unassociatedAlpha) config.attribute("oiio:UnassociatedAlpha", 1);
  // OIIO reads from memory through an IOProxy but picks the reader by the name's extension, so
  // the name handed to it is made from the file signature (glTF allows PNG and JPEG).
  OIIO::Filesystem::IOMemReader proxy(bytes.data(), bytes.size());
  std::unique_ptr<OIIO::ImageInput> in =
      OIIO::ImageInput::open(signatureName(bytes), &config, &proxy);
  if (!in) return Error{nameForErrors + ": cannot decode image: " + oiioError({})};
  return readOpened(*in, nameForErrors);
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

  TempFile temp(temporaryName(path));
  // The writer comes from the real name, so its errors name that; only open() sees the temporary.
  std::unique_ptr<OIIO::ImageOutput> out = OIIO::ImageOutput::create(name);
  if (!out) return Error{name + ": no writer for '" + ext + "': " + oiioError({})};

  const OIIO::TypeDesc type = toTypeDesc(image.type);
  // The file's pixel type is the buffer's: F32 goes to EXR as FLOAT, never as half (which would
  // silently round normals and error images to 11 bits).
  OIIO::ImageSpec spec(image.width, image.height, image.channels, type);
  // ImageData holds values as stored. Without this, OIIO assumes premultiplied input and divides
  // colour by alpha before writing an (always unassociated) PNG.
  spec.attribute("oiio:UnassociatedAlpha", 1);
  // zlib level 6 (the default) spends 2-3x the time of level 3 on renders for ~20% smaller files;
  // renders are written far more often than they are archived.
  spec.attribute("png:compressionLevel", 3);
  if (!out->open(temp.path().string(), spec)) {
    return Error{name + ": cannot create file: " + oiioError(out->geterror())};
  }
  const bool written = out->write_image(type, image.pixels.data());
  const bool closed = out->close();
  if (!written || !closed) return Error{name + ": cannot write: " + oiioError(out->geterror())};
  out.reset();

  fs::rename(temp.path(), path, ec);
  if (ec) return Error{name + ": cannot rename the temporary file into place: " + ec.message()};
  temp.release();
  return {};
}

}  // namespace wrinkle
