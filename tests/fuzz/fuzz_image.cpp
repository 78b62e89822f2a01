// libFuzzer target: the engine's image decode entry point for embedded images (readImageFromMemory:
// PNG and JPEG through libpng and libjpeg, the JPEGs libjpeg is not given through OpenImageIO, any
// other bytes refused) and the header reader `wrinkle info` uses. An input must give pixels or an
// Error; a header claiming more than the budget is refused unread.
#include <cstddef>
#include <cstdint>
#include <span>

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
  return 0;
}
