// PNG writing without libpng: the rows are filtered (Average) and deflated in two bands on two
// threads, each band a raw DEFLATE stream of its own (the first ends on a byte boundary with
// Z_SYNC_FLUSH, the last with Z_FINISH), joined into one zlib stream whose Adler-32 is combined
// from the bands'. The second band starts without the first's window, so its first matches are
// lost: ~0.1% more bytes. The chunks are those libpng wrote (IHDR, IDAT, IEND; no colour chunk).
#include "image/png_io.h"

#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <future>
#include <string>
#include <utility>
#include <vector>

namespace wrinkle::png {
namespace {

namespace fs = std::filesystem;

struct Band {
  std::vector<unsigned char> deflated;
  uLong adler = 1;  // of the filtered bytes
  std::size_t filteredBytes = 0;
  bool ok = false;
};

// Row y as PNG stores it: 16-bit samples big-endian.
void storedRow(const ImageData& image, int y, std::vector<unsigned char>& out) {
  const auto* in = reinterpret_cast<const unsigned char*>(image.pixels.data()) + std::size_t(y) * image.rowBytes();
  std::memcpy(out.data(), in, out.size());
  if (image.type == PixelType::U16)
    for (std::size_t i = 0; i + 1 < out.size(); i += 2) std::swap(out[i], out[i + 1]);
}

// Rows [y0, y1), each with filter byte 3 (Average: the byte less the floor of the mean of the one
// a pixel to the left and the one above; zeros before the first pixel and above row 0), deflated
// at level 1 with zlib's run-length strategy.
Band deflateBand(const ImageData& image, int y0, int y1, bool last) {
  Band band;
  const std::size_t rowBytes = image.rowBytes(), bpp = std::size_t(image.channels) * pixelTypeSize(image.type);
  band.filteredBytes = (rowBytes + 1) * std::size_t(y1 - y0);
  z_stream z{};
  if (deflateInit2(&z, 1, Z_DEFLATED, -15, 8, Z_RLE) != Z_OK) return band;
  band.deflated.resize(deflateBound(&z, uLong(band.filteredBytes)) + 64);
  z.next_out = band.deflated.data();
  z.avail_out = uInt(band.deflated.size());
  std::vector<unsigned char> above(rowBytes, 0), row(rowBytes), filtered(rowBytes + 1);
  if (y0 > 0) storedRow(image, y0 - 1, above);
  int status = Z_OK;
  for (int y = y0; y < y1 && status != Z_STREAM_ERROR; ++y) {
    storedRow(image, y, row);
    filtered[0] = 3;
    for (std::size_t x = 0; x < rowBytes; ++x) {
      const unsigned left = x >= bpp ? row[x - bpp] : 0u;
      filtered[1 + x] = static_cast<unsigned char>(row[x] - ((left + above[x]) >> 1));
    }
    band.adler = adler32(band.adler, filtered.data(), uInt(filtered.size()));
    z.next_in = filtered.data();
    z.avail_in = uInt(filtered.size());
    status = deflate(&z, y + 1 < y1 ? Z_NO_FLUSH : (last ? Z_FINISH : Z_SYNC_FLUSH));
    above.swap(row);
  }
  band.ok = z.avail_in == 0 && (last ? status == Z_STREAM_END : status == Z_OK);
  band.deflated.resize(z.total_out);
  deflateEnd(&z);
  return band;
}

void put32(unsigned char* at, std::uint32_t v) {
  at[0] = static_cast<unsigned char>(v >> 24);
  at[1] = static_cast<unsigned char>(v >> 16);
  at[2] = static_cast<unsigned char>(v >> 8);
  at[3] = static_cast<unsigned char>(v);
}

// Writes chunks to a file; the first failure is kept, with its errno.
struct ChunkWriter {
  std::FILE* file;
  int error = 0;

  void bytes(const void* p, std::size_t n) {
    if (error == 0 && std::fwrite(p, 1, n, file) != n) error = errno != 0 ? errno : EIO;
  }
  // One chunk whose data is the pieces one after another.
  void chunk(const char* type, const std::vector<std::pair<const unsigned char*, std::size_t>>& pieces) {
    std::size_t length = 0;
    for (const auto& [p, n] : pieces) length += n;
    unsigned char head[8];
    put32(head, std::uint32_t(length));
    std::memcpy(head + 4, type, 4);
    bytes(head, 8);
    uLong crc = crc32(0, head + 4, 4);
    for (const auto& [p, n] : pieces) {
      if (n == 0) continue;  // crc32_z of a null pointer is the initial value, not crc
      bytes(p, n);
      crc = crc32_z(crc, p, n);
    }
    unsigned char tail[4];
    put32(tail, std::uint32_t(crc));
    bytes(tail, 4);
  }
};

}  // namespace

Status writeFile(const fs::path& path, const ImageData& image) {
  // Two bands from 1 MiB of pixels, split at a row: the second on a thread of its own.
  const int split = image.byteSize() >= (std::size_t{1} << 20) && image.height >= 2 ? image.height / 2 : image.height;
  auto second = std::async(split < image.height ? std::launch::async : std::launch::deferred,
                           [&] { return deflateBand(image, split, image.height, true); });
  Band first = deflateBand(image, 0, split, split == image.height);
  Band rest = split < image.height ? second.get() : Band{.ok = true};
  if (!first.ok || !rest.ok) return Error{"cannot compress the image (zlib)"};
  const uLong adler = split < image.height ? adler32_combine(first.adler, rest.adler, z_off_t(rest.filteredBytes)) : first.adler;

  std::FILE* file = std::fopen(path.c_str(), "wb");
  if (!file) return Error{"cannot create file: " + std::string(std::strerror(errno))};
  ChunkWriter out{file};
  static constexpr unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  static constexpr unsigned char kColorTypes[] = {0, 4, 2, 6};  // grey, grey + alpha, RGB, RGBA
  out.bytes(kSignature, 8);
  unsigned char ihdr[13] = {};
  put32(ihdr, std::uint32_t(image.width));
  put32(ihdr + 4, std::uint32_t(image.height));
  ihdr[8] = image.type == PixelType::U16 ? 16 : 8;
  ihdr[9] = kColorTypes[image.channels - 1];  // compression, filter method, interlace: 0
  out.chunk("IHDR", {{ihdr, 13}});
  static constexpr unsigned char kZlibHeader[2] = {0x78, 0x01};  // deflate, 32 KiB window, fastest
  unsigned char trailer[4];
  put32(trailer, std::uint32_t(adler));
  const std::vector<std::pair<const unsigned char*, std::size_t>> stream = {
      {kZlibHeader, 2}, {first.deflated.data(), first.deflated.size()}, {rest.deflated.data(), rest.deflated.size()},
      {trailer, 4}};
  constexpr std::size_t kMaxChunk = std::size_t{1} << 30;  // a chunk's length is below 2^31
  if (first.deflated.size() + rest.deflated.size() + 6 <= kMaxChunk) {
    out.chunk("IDAT", stream);
  } else {  // consecutive IDAT chunks hold one stream, split anywhere
    for (const auto& [p, n] : stream)
      for (std::size_t at = 0; at < n; at += kMaxChunk) out.chunk("IDAT", {{p + at, std::min(n - at, kMaxChunk)}});
  }
  out.chunk("IEND", {});
  const bool closed = std::fclose(file) == 0;
  if (out.error != 0) return Error{"cannot write: " + std::string(std::strerror(out.error))};
  if (!closed) return Error{"cannot write: " + std::string(std::strerror(errno))};
  return {};
}

}  // namespace wrinkle::png
