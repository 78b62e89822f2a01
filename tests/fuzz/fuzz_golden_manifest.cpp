// libFuzzer target: wrinkle golden's manifest reader (tools/wrinkle/golden_manifest.cpp): any
// text must give a manifest or an Error naming the key.
#include <cstddef>
#include <cstdint>
#include <string>

#include "golden_manifest.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  auto manifest = wrinkle::cli::parseGoldenManifest(text, "fuzz/manifest.json");
  if (manifest) (void)wrinkle::cli::selectCases(*manifest, "a,b");
  (void)wrinkle::cli::parseShard(text.substr(0, 16));
  return 0;
}
