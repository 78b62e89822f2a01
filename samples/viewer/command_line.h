// The `wrinkle render` command line that writes what the viewer shows: the options the viewer was
// started with, the panel's edits over them, the camera and the light as they are now and the
// window's size. The panel shows it and the viewer prints it at exit, so a view found by clicking
// (or set by --script) is reproduced offscreen, and tests check that it is the same picture.
#pragma once

#include <optional>
#include <string>

#include <glm/glm.hpp>

#include "cli/scene_options.h"

namespace wrinkle::samples {

struct SceneSettings;

struct ViewState {
  std::optional<glm::vec3> eye, target;  // set when the camera is not the scene's own
  float fov = 40.0f;
  std::optional<glm::vec3> light;  // set when the light is not the scene's own
  bool directionalLight = false;
  std::uint32_t width = 0, height = 0;
};

/// `wrinkle render ... --out OUT`; every value printed so that it reads back exactly.
std::string renderCommandLine(const SceneOptionValues& given, const SceneSettings& settings,
                              const ViewState& view, const std::string& out);

}  // namespace wrinkle::samples
