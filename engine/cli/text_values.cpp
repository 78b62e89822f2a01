#include "cli/text_values.h"

#include <cmath>
#include <cstdlib>
#include <sstream>

#include <CLI/CLI.hpp>

#include "core/memory_budget.h"
#include "gpu/offscreen.h"
#include "render/renderer.h"

namespace wrinkle {

Result<std::pair<std::uint32_t, std::uint32_t>> parseImageSize(const std::string& option,
                                                               const std::string& text) {
  const Error bad{option + " '" + text +
                  "': expected WIDTHxHEIGHT with positive whole numbers, e.g. 1024x1024"};
  const auto x = text.find('x');
  if (x == std::string::npos || x == 0 || x + 1 >= text.size()) return bad;
  const std::string w = text.substr(0, x), h = text.substr(x + 1);
  auto allDigits = [](const std::string& s) { return s.find_first_not_of("0123456789") == std::string::npos; };
  if (!allDigits(w) || !allDigits(h)) return bad;
  // More than 9 digits cannot be converted safely, and is far past the limit anyway.
  if (w.size() > 9 || h.size() > 9)
    return Error{option + " '" + text + "' exceeds the limit of " + std::to_string(kMaxTargetSize) +
                 " pixels per side"};
  const auto wv = static_cast<std::uint32_t>(std::stoul(w)), hv = static_cast<std::uint32_t>(std::stoul(h));
  if (Status s = checkTargetSize(wv, hv); !s) return Error{option + " '" + text + "': " + s.error().message};
  return std::pair{wv, hv};
}

Result<glm::vec3> parseVec3(const std::string& option, const std::string& text) {
  glm::vec3 v;
  char c1 = 0, c2 = 0;
  std::istringstream in(text);
  if (!(in >> v.x >> c1 >> v.y >> c2 >> v.z) || c1 != ',' || c2 != ',' || !in.eof() ||
      !std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z))
    return Error{option + " '" + text + "': expected three numbers separated by commas, e.g. 1,2,3"};
  return v;
}

void addMemoryBudgetOption(CLI::App& app, std::string& value) {
  app.add_option("--memory-budget", value,
                 "Refuse inputs that claim more memory than this (a glTF's buffers, an image's decoded "
                 "pixels) before reading them: e.g. 512MiB, 8GiB, 25% (default: half the machine's memory, " +
                     describeBytes(memoryBudget()) + ")");
}

Status applyMemoryBudget(const std::string& value) {
  if (value.empty()) return {};
  const std::optional<std::uint64_t> bytes = parseByteSize(value);
  if (!bytes)
    return Error{"--memory-budget '" + value + "': expected a size such as 512MiB, 8GiB or 25% (of the memory)"};
  setMemoryBudget(*bytes);
  return {};
}

std::filesystem::path defaultSpirvCacheDir() {
  if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x) return std::filesystem::path(x) / "wrinkle";
  if (const char* h = std::getenv("HOME"); h && *h) return std::filesystem::path(h) / ".cache" / "wrinkle";
  return {};
}

}  // namespace wrinkle
