#include "options.h"

#include <cmath>
#include <cstdlib>
#include <sstream>

#include "renderer.h"
#include "scene.h"

namespace wrinkle::samples {

Result<std::pair<std::uint32_t, std::uint32_t>> parseSize(const std::string& option,
                                                          const std::string& text) {
  const Error bad{option + " '" + text +
                  "': expected WIDTHxHEIGHT with positive whole numbers, e.g. 1024x768"};
  const auto x = text.find('x');
  if (x == std::string::npos || x == 0 || x + 1 >= text.size()) return bad;
  const std::string w = text.substr(0, x), h = text.substr(x + 1);
  auto digits = [](const std::string& s) {
    return s.size() <= 9 && s.find_first_not_of("0123456789") == std::string::npos;
  };
  if (!digits(w) || !digits(h)) return bad;
  const auto wv = static_cast<std::uint32_t>(std::stoul(w));
  const auto hv = static_cast<std::uint32_t>(std::stoul(h));
  if (Status s = checkTargetSize(wv, hv); !s)
    return Error{option + " '" + text + "': " + s.error().message};
  return std::pair{wv, hv};
}

Result<glm::vec3> parseVec3(const std::string& option, const std::string& text) {
  glm::vec3 v;
  char c1 = 0, c2 = 0;
  std::istringstream in(text);
  if (!(in >> v.x >> c1 >> v.y >> c2 >> v.z) || c1 != ',' || c2 != ',' || !in.eof() ||
      !std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z))
    return Error{option + " '" + text +
                 "': expected three numbers separated by commas, e.g. 1,2,3"};
  return v;
}

std::vector<std::string> availableBumpMethods() {
  // Every id of DESIGN.md's ladder; the engine decides which of them exist yet.
  static const char* const kLadder[] = {"flat",       "blinn-analytic",       "blinn-height",
                                        "normal-map", "normal-map-cotangent", "surface-gradient",
                                        "displaced"};
  std::vector<std::string> names;
  for (const char* name : kLadder)
    if (parseBumpMethod(name)) names.emplace_back(name);
  return names;
}

std::filesystem::path defaultCacheDir() {
  if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x)
    return std::filesystem::path(x) / "wrinkle";
  if (const char* h = std::getenv("HOME"); h && *h)
    return std::filesystem::path(h) / ".cache" / "wrinkle";
  return {};
}

double msSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

}  // namespace wrinkle::samples
