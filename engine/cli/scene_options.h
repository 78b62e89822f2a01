// The scene options every front end takes: what to draw (a procedural shape or a glTF file), the
// bump method and its options, the height, the camera, the light, the image size and the Vulkan
// device. They are registered, checked and turned into a Scene here, once, so `wrinkle render`,
// `wrinkle bench`, the viewer and the playground spell, document and check them alike.
#pragma once

#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "core/error.h"
#include "gpu/context.h"
#include "scene/procedural_scene.h"
#include "gltf/import.h"
#include "scene/scene.h"

namespace CLI {
class App;
}

namespace wrinkle {

/// The options as typed: strings where the engine's parsers (enum_names.h) read them.
struct SceneOptionValues {
  std::string shape = "sphere";
  std::string scene;  // a glTF file instead of the procedural shape
  std::string method = "normal-map";
  std::string normalMapFile;
  int normalMapSize = ProceduralSceneDesc{}.normalMapSize;
  std::string normalMapFormat = "rgb8";
  std::string heightFilter = "central";
  std::string sampling = "trilinear";
  std::string precision = "fp32";
  int displacedSegments = ProceduralSceneDesc{}.displacedSegments;
  std::string displacement = "mesh";
  std::string height = "bumps";
  float amplitude = ProceduralSceneDesc{}.height.amplitude;
  float frequency = ProceduralSceneDesc{}.height.frequency;
  std::string eye, target;
  float fov = 40.0f;
  float ortho = 0.0f;
  std::string light, lightDir;
  bool blinnPhong = false;
  std::string size = "1024x1024";
  std::string device;
  bool validation = false;
  bool noValidation = false;
  std::string memoryBudget;
  float normalScale = 1.0f;
  std::string debugView = "none";
  float debugScale = Material{}.debugScaleDeg;
  bool methodGiven = false;  // --method was on the command line (it then overrides glTF materials)
  std::set<std::string> given;  // every option on the command line, by its long name ("--ortho")
};

/// Groups of options; a front end registers the groups it honours.
enum SceneOptionGroup : unsigned {
  kShapeOptions = 1u << 0,   // --shape
  kSceneFile = 1u << 1,      // --scene FILE.gltf|.glb
  kMethodOptions = 1u << 2,  // --method and its options (normal map, filter, sampling, ...)
  kHeightOptions = 1u << 3,  // --height, --amplitude, --frequency
  kCameraOptions = 1u << 4,  // --eye, --target, --fov (perspective)
  kLightOptions = 1u << 5,   // --light, --light-dir, --blinn-phong
  kSizeOption = 1u << 6,     // --size
  kDeviceOptions = 1u << 7,  // --device
  kValidationOptions = 1u << 8,  // --validation, --no-validation
  kOrthoOption = 1u << 9,    // --ortho
  kMemoryBudgetOption = 1u << 10,  // --memory-budget (cli/text_values.h)
  kDebugViewOptions = 1u << 11,    // --debug-view, --debug-scale
  kAllSceneOptions = 0xfffu,
};

/// Registers the groups' options on `app`, writing into `values` (which must outlive parsing).
/// `sizeHelp` describes --size for this front end (an image, a window).
void addSceneOptions(CLI::App& app, SceneOptionValues& values, unsigned groups,
                     const std::string& sizeHelp = "Image size WIDTHxHEIGHT (at most 16384 per side)");

/// The options checked and parsed: what a front end builds its scene, camera and device from.
struct SceneOptions {
  std::string gltfPath;            // empty: the procedural scene `procedural` describes
  ProceduralSceneDesc procedural;  // shape, method, its options and the height (aspect set from size)
  bool methodGiven = false;
  std::optional<glm::vec3> eye, target;
  float fov = 40.0f;
  float ortho = 0.0f;  // > 0: orthographic with this half-height
  std::optional<glm::vec3> light, lightDir;
  bool blinnPhong = false;
  std::uint32_t width = 1024, height = 1024;
  ContextOptions context;
  bool samplingGiven = false;  // --sampling was on the command line (it then replaces a file's samplers)
  float normalScale = 1.0f;
  bool normalScaleGiven = false;  // --normal-scale was given (it then replaces a file's normalTexture.scale)
  /// Not an option: a front end that reads a glTF scene's images only through textures sets it
  /// (GltfLoadOptions::decodeImagesAtUpload).
  bool decodeImagesAtUpload = false;
  /// Options that change nothing in this run, and combinations that work badly: for the front end
  /// to print (buildScene adds them to its warnings).
  std::vector<std::string> warnings;
};

/// Checks every value before anything is allocated; an Error names the option and what it takes.
/// A --memory-budget given is set for the process here (before any file is read).
Result<SceneOptions> checkSceneOptions(const SceneOptionValues& values);

/// The scene the options describe: the procedural one, or the glTF file (its warnings are added to
/// `warnings`) with the material options applied to its materials; light and camera are the
/// options' where they name one (sceneCamera, sceneLight). On a file's materials an explicit
/// --method follows overrideMethod() (scene.h): refused for what needs a procedural surface,
/// replaced by flat with a warning where a material has no normal map; an explicit --sampling
/// replaces the file's samplers, with a note naming what the file asked for. With `gltfReport`, a
/// glTF load's report (tangents, image decode times) is copied there. With `bakes`, a procedural
/// scene's height and normal maps come from that batch's cache (procedural_scene.h).
Result<Scene> buildScene(const SceneOptions& options, std::vector<std::string>* warnings = nullptr,
                         GltfLoadReport* gltfReport = nullptr, ProceduralBakeCache* bakes = nullptr);

/// The camera the options ask for at this aspect, or `fallback` when they name none.
Camera sceneCamera(const SceneOptions& options, float aspect, const Camera& fallback);

/// The light the options ask for, or `fallback` when they name none.
Light sceneLight(const SceneOptions& options, const Light& fallback);

}  // namespace wrinkle
