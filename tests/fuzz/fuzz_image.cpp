// libFuzzer target: the engine's image decode entry point for embedded images (readImageFromMemory:
// PNG and JPEG through libpng and libjpeg, the JPEGs libjpeg is not given through OpenImageIO, any
// other bytes refused), the header reader `wrinkle info` uses, and the deferred decode `wrinkle
// render` takes for an 8-bit colour JPEG (deferImageDecode at load, decodeInto the texture's rows
// at the upload, or decodeImage). An input must give pixels or an Error; a header claiming more
// than the budget is refused unread.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "core/memory_budget.h"
#include "image/image_data.h"
#include "image/image_header.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  wrinkle::setMemoryBudget(std::uint64_t{256} << 20);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::byte> bytes(reinterpret_cast<const std::byte*>(data), size);
  (void)wrinkle::readImageHeader(bytes);
  auto image = wrinkle::readImageFromMemory(bytes, "fuzz");
  if (image && image->pixels.size() != image->byteSize()) __builtin_trap();  // the decoder's promise
  auto deferred = wrinkle::deferImageDecode(bytes, "fuzz", "materials[0].normalTexture");
  if (!deferred || !*deferred) return 0;
  const wrinkle::ImageData& encoded = **deferred;
  // Into rows as a texture lays them out (a pitch past the row, as lavapipe pads narrow ones), for
  // the sizes a fuzzed header can claim cheaply: a header's size alone is checked above.
  const std::size_t pitch = std::size_t(encoded.width) * 4 + 64;
  if (pitch * std::size_t(encoded.height) > (std::size_t{64} << 20)) return 0;
  std::vector<std::byte> rows(pitch * std::size_t(encoded.height));
  const wrinkle::Status into = wrinkle::decodeInto(encoded, rows.data(), pitch);
  auto decoded = wrinkle::decodeImage(encoded);
  // Deferred or not, the same bytes decode to the same texels, or fail each way.
  if (bool(image) != bool(decoded) || bool(into) != bool(decoded)) __builtin_trap();
  if (!decoded) return 0;
  if (decoded->pixels != image->pixels || decoded->channels != 3 ||
      decoded->width != encoded.width || decoded->height != encoded.height)
    __builtin_trap();
  const auto* rgb = decoded->data<std::uint8_t>();
  for (int y = 0; y < decoded->height; ++y)
    for (int x = 0; x < decoded->width; ++x) {
      const std::byte* texel = rows.data() + std::size_t(y) * pitch + std::size_t(x) * 4;
      const std::uint8_t* want = rgb + (std::size_t(y) * decoded->width + x) * 3;
      for (int c = 0; c < 3; ++c)
        if (std::uint8_t(texel[c]) != want[c]) __builtin_trap();
      if (std::uint8_t(texel[3]) != 255) __builtin_trap();
    }
  return 0;
}
