#include "command_line.h"

#include <cstdio>
#include <cstdlib>
#include <set>
#include <utility>
#include <vector>

#include "image/normal_map.h"
#include "scene/height.h"
#include "scene/procedural_scene.h"
#include "viewer.h"

namespace wrinkle::samples {
namespace {

// A word the shell reads back as it is.
std::string quoted(const std::string& word) {
  if (!word.empty() && word.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                              "0123456789,._-+/=:") == std::string::npos)
    return word;
  std::string q = "'";
  for (char c : word) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// The shortest %g that reads back to the same float (9 digits always do).
std::string number(float value) {
  char text[32];
  for (int digits = 6; digits <= 9; ++digits) {
    std::snprintf(text, sizeof text, "%.*g", digits, double(value));
    if (std::strtof(text, nullptr) == value) break;
  }
  return text;
}

std::string vec3(glm::vec3 v) { return number(v.x) + "," + number(v.y) + "," + number(v.z); }

// The options given on the viewer's command line that the panel does not edit, with their values.
std::vector<std::pair<std::string, std::string>> passedThrough(const SceneOptionValues& v) {
  const std::vector<std::pair<std::string, std::string>> all = {
      {"--normal-map", v.normalMapFile}, {"--blinn-phong", ""},  {"--device", v.device},
      {"--validation", ""},              {"--no-validation", ""}};
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& [name, value] : all)
    if (v.given.count(name)) out.emplace_back(name, value);
  return out;
}

// The method's options the panel edits: each where it was given or differs from its default.
std::vector<std::pair<std::string, std::string>> methodOptions(const SceneOptionValues& given,
                                                               const SceneSettings& s) {
  const ProceduralSceneDesc d;
  std::vector<std::pair<std::string, std::string>> out;
  auto option = [&](const char* name, const std::string& value, bool isDefault) {
    if (given.given.count(name) || !isDefault) out.emplace_back(name, value);
  };
  if (s.sampling) out.emplace_back("--sampling", textureSamplingName(*s.sampling));
  if (s.normalScale) out.emplace_back("--normal-scale", number(*s.normalScale));
  option("--precision", shadingPrecisionName(s.precision), s.precision == d.precision);
  if (s.showGltf) return out;
  option("--normal-map-size", std::to_string(s.normalMapSize), s.normalMapSize == d.normalMapSize);
  option("--height-filter", heightFilterName(s.heightFilter), s.heightFilter == d.heightFilter);
  option("--displacement", displacementName(s.displacement), s.displacement == d.displacement);
  option("--displaced-segments", std::to_string(s.displacedSegments), s.displacedSegments == d.displacedSegments);
  return out;
}

}  // namespace

std::string renderCommandLine(const SceneOptionValues& given, const SceneSettings& s,
                              const ViewState& view, const std::string& out) {
  std::string cmd = "wrinkle render";
  auto add = [&cmd](const std::string& option, const std::string& value) {
    cmd.append(" ").append(option);
    if (!value.empty()) cmd.append(" ").append(quoted(value));
  };
  if (s.showGltf) {
    add("--scene", s.gltfPath);
    if (s.methodSet) add("--method", s.method);
  } else {
    add("--shape", shapeName(s.shape));
    add("--method", s.method);
    add("--height", heightFunctionName(s.height));
    add("--amplitude", number(s.amplitude));
    add("--frequency", number(s.frequency));
    add("--normal-map-format", normalMapFormatName(s.normalMapFormat));
  }
  for (const auto& [option, value] : methodOptions(given, s)) add(option, value);
  for (const auto& [option, value] : passedThrough(given)) add(option, value);
  if (s.debugView != DebugView::None) add("--debug-view", debugViewName(s.debugView));
  if (s.debugView == DebugView::AngleError) add("--debug-scale", number(s.debugScale));
  add("--size", std::to_string(view.width) + "x" + std::to_string(view.height));
  if (view.eye) {
    add("--eye", vec3(*view.eye));
    add("--target", vec3(view.target.value_or(glm::vec3(0.0f))));
    add("--fov", number(view.fov));
  }
  if (view.light) add(view.directionalLight ? "--light-dir" : "--light", vec3(*view.light));
  add("--out", out);
  return cmd;
}

}  // namespace wrinkle::samples
