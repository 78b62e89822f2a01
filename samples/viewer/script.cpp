// --script: test steps at given frames. Items are comma-separated; a comma inside a value (a
// vector) does not start a new item, since an item starts with FRAME followed by ':'.
#include <cctype>

#include "image/normal_map.h"
#include "options.h"
#include "scene/height.h"
#include "scene/procedural_scene.h"
#include "scene/scene.h"
#include "viewer.h"

namespace wrinkle::samples {
namespace {

// Splits at the commas that are followed by digits and a colon.
std::vector<std::string> splitItems(const std::string& text) {
  std::vector<std::string> items;
  std::size_t start = 0;
  for (std::size_t i = 0; i <= text.size(); ++i) {
    bool split = i == text.size();
    if (!split && text[i] == ',') {
      std::size_t j = i + 1;
      while (j < text.size() && std::isdigit(static_cast<unsigned char>(text[j]))) ++j;
      split = j > i + 1 && j < text.size() && text[j] == ':';
    }
    if (!split) continue;
    items.push_back(text.substr(start, i - start));
    start = i + 1;
  }
  return items;
}

// KEY=VALUE: the value checked here, so that a bad script fails before the window opens.
Status checkSetting(const std::string& key, const std::string& value) {
  auto check = [](auto result) -> Status {
    if (!result) return result.error();
    return {};
  };
  if (key == "shape") return check(parseShape(value));
  if (key == "method") return check(parseBumpMethod(value));
  if (key == "height") return check(parseHeightFunction(value));
  if (key == "normal-map-format") return check(parseNormalMapFormat(value));
  if (key == "debug-view") return check(parseDebugView(value));
  if (key == "sampling") return check(parseTextureSampling(value));
  if (key == "precision") return check(parseShadingPrecision(value));
  if (key == "height-filter") return check(parseHeightFilter(value));
  if (key == "displacement") return check(parseDisplacement(value));
  if (key == "split") return value == "off" ? Status{} : check(parseBumpMethod(value));
  if (key == "displaced-segments" || key == "normal-map-size") {
    try {
      std::size_t used = 0;
      const int n = std::stoi(value, &used);
      if (used == value.size() && n >= 1 && n <= (key == "normal-map-size" ? 8192 : 4096)) return {};
    } catch (const std::exception&) {
    }
    return Error{key + " takes a whole number (1 to " + (key == "normal-map-size" ? "8192" : "4096") + "), not '" +
                 value + "'"};
  }
  if (key == "amplitude" || key == "frequency" || key == "zoom" || key == "debug-scale" ||
      key == "normal-scale" || key == "split-at") {
    try {
      std::size_t used = 0;
      (void)std::stof(value, &used);
      if (used == value.size()) return {};
    } catch (const std::exception&) {
    }
    return Error{key + " takes a number, not '" + value + "'"};
  }
  if (key == "light") return check(parseVec3("light", value));
  if (key == "orbit") return check(parseVec3("orbit", value + ",0"));
  return Error{"unknown setting '" + key +
               "' (shape, method, height, amplitude, frequency, normal-map-format, debug-view, "
               "debug-scale, sampling, precision, normal-scale, height-filter, displacement, "
               "displaced-segments, normal-map-size, split, split-at, light, orbit, zoom)"};
}

Result<ScriptStep> parseItem(const std::string& item) {
  const Error bad{"--script '" + item +
                  "': expected FRAME:WxH, FRAME:iconify, FRAME:restore or FRAME:KEY=VALUE"};
  const auto colon = item.find(':');
  if (colon == std::string::npos || colon == 0) return bad;
  ScriptStep step;
  try {
    std::size_t used = 0;
    step.frame = std::stoi(item.substr(0, colon), &used);
    if (used != colon || step.frame < 0) return bad;
  } catch (const std::exception&) {
    return bad;
  }
  const std::string what = item.substr(colon + 1);
  if (what == "iconify") {
    step.action = ScriptStep::Action::Iconify;
  } else if (what == "restore") {
    step.action = ScriptStep::Action::Restore;
  } else if (const auto eq = what.find('='); eq != std::string::npos) {
    step.action = ScriptStep::Action::Set;
    step.key = what.substr(0, eq);
    step.value = what.substr(eq + 1);
    if (Status s = checkSetting(step.key, step.value); !s)
      return Error{"--script '" + item + "': " + s.error().message};
  } else {
    auto size = parseSize("--script", what);
    if (!size) return size.error();
    step.width = int(size->first);
    step.height = int(size->second);
  }
  return step;
}

}  // namespace

Result<std::vector<ScriptStep>> parseScript(const std::string& text) {
  std::vector<ScriptStep> steps;
  for (const std::string& item : splitItems(text)) {
    auto step = parseItem(item);
    if (!step) return step.error();
    steps.push_back(*step);
  }
  return steps;
}

}  // namespace wrinkle::samples
