#include "options.h"

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <sstream>

#include "cli/text_values.h"
#include "render/renderer.h"
#include "scene/scene.h"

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

Status checkPngOutput(const std::string& option, const std::string& file) {
  const std::filesystem::path path(file);
  if (path.extension() != ".png")
    return Error{option + " '" + file + "': the file name must end in .png"};
  const std::filesystem::path dir = path.parent_path().empty() ? "." : path.parent_path();
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec))
    return Error{option + " '" + file + "': folder '" + dir.string() + "' does not exist"};
  if (::access(dir.c_str(), W_OK) != 0)
    return Error{option + " '" + file + "': folder '" + dir.string() + "' is not writable"};
  return {};
}

}  // namespace wrinkle::samples
