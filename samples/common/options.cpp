#include "options.h"

#include <cmath>
#include <cstdlib>
#include <sstream>

#include "render/renderer.h"
#include "scene/scene.h"
#include "cli/text_values.h"

namespace wrinkle::samples {

Result<std::pair<std::uint32_t, std::uint32_t>> parseSize(const std::string& option,
                                                          const std::string& text) {
  return parseImageSize(option, text);
}

std::vector<std::string> availableBumpMethods() {
  // Every id of the ladder (docs/methods.md); the engine decides which of them exist yet.
  static const char* const kLadder[] = {"flat",       "blinn-analytic",       "blinn-height",
                                        "normal-map", "normal-map-cotangent", "surface-gradient",
                                        "displaced"};
  std::vector<std::string> names;
  for (const char* name : kLadder)
    if (parseBumpMethod(name)) names.emplace_back(name);
  return names;
}

std::filesystem::path defaultCacheDir() { return defaultSpirvCacheDir(); }

}  // namespace wrinkle::samples
