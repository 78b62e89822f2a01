#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string_view>

#include "options.h"
#include "playground.h"

namespace wrinkle::playground {
namespace fs = std::filesystem;

namespace {

const fs::path kPlaygroundDir = WRINKLE_PLAYGROUND_DIR;
constexpr const char* kMarker = "#include \"PLAYGROUND_USER_FILE\"";

std::string replaceAll(std::string text, const std::string& from, const std::string& to) {
  if (from.empty()) return text;
  for (std::size_t at = text.find(from); at != std::string::npos;
       at = text.find(from, at + to.size()))
    text.replace(at, from.size(), to);
  return text;
}

// playground.frag declares what the user's file must define; a definition missing from it is a
// link error on the wrapper ("No function definition (body) found: height(vf2;"). Said as what it
// is: the user's file lacks the function.
std::string explainMissing(const std::string& line, const std::string& userFile) {
  static constexpr std::string_view kNoBody = "No function definition (body) found: ";
  const std::size_t at = line.find(kNoBody);
  if (at == std::string::npos) return line;
  const std::string function = line.substr(at + kNoBody.size());
  if (function.rfind("height(", 0) == 0)
    return userFile +
           ": defines no `float height(vec2 uv)`: the playground needs it (the height in "
           "surface units at uv)";
  if (function.rfind("baseColor(", 0) == 0)
    return userFile +
           ": #defines PLAYGROUND_BASE_COLOR but defines no `vec3 baseColor(vec2 uv)` (linear "
           "rgb at uv)";
  return line;
}

}  // namespace

ShaderBuilder::ShaderBuilder(fs::path userFile)
    : userFile_(std::move(userFile)),
      compiler_(ShaderCompilerOptions{.diskCacheDir = samples::defaultCacheDir()}) {}

Status ShaderBuilder::build() {
  if (vertex_.empty()) {
    auto vs = compiler_.compileFile(defaultShaderDir() / "mesh.vert", ShaderStage::Vertex,
                                    {{"WRINKLE_UVS", ""}, {"WRINKLE_TANGENTS", ""}});
    if (!vs) return vs.error();
    vertex_ = vs->spirv;
  }
  std::ifstream in(kPlaygroundDir / "playground.frag");
  if (!in)
    return Error{(kPlaygroundDir / "playground.frag").string() +
                 ": cannot read the wrapper shader"};
  std::stringstream text;
  text << in.rdbuf();
  std::error_code ec;
  if (!fs::is_regular_file(userFile_, ec)) return Error{userFile_.string() + ": no such file"};
  // The user's file stays a real file behind an #include: glslang then reports its own path and
  // lines (the engine names included files by their resolved path), one line for one line.
  const std::string absolute = fs::absolute(userFile_).lexically_normal().string();
  std::string source = text.str();
  if (source.find(kMarker) == std::string::npos)
    return Error{"playground.frag lost its include marker"};
  source = replaceAll(source, kMarker, "#include \"" + absolute + "\"");
  auto frag = compiler_.compileSource(source, (kPlaygroundDir / "playground.frag").string(),
                                      ShaderStage::Fragment);
  if (!frag) {
    // Name the file as the user typed it, and mark every line as an error for the terminal.
    std::string message = replaceAll(frag.error().message, absolute, userFile_.string());
    std::istringstream lines(message);
    std::string out;
    for (std::string line; std::getline(lines, line);) {
      if (!out.empty()) out += '\n';
      out.append("error: ").append(explainMissing(line, userFile_.string()));
    }
    return Error{out};
  }
  fragment_ = frag->spirv;
  return {};
}

void report(const std::string& line) {
  std::fputs((line + "\n").c_str(), stdout);
  std::fflush(stdout);
}

Result<RenderRequest> makeRequest(const Args& a) {
  auto o = checkSceneOptions(a.scene);
  if (!o) return o.error();
  RenderRequest r;
  r.width = o->width;
  r.height = o->height;
  r.shape = std::uint32_t(o->procedural.shape);
  const float aspect = float(r.width) / float(r.height);
  const Camera camera = sceneCamera(*o, aspect, defaultCamera(o->procedural.shape, aspect));
  std::memcpy(r.view, &camera.view, sizeof(r.view));
  std::memcpy(r.projection, &camera.projection, sizeof(r.projection));
  const Light light = sceneLight(*o, Light{.position = {r.light[0], r.light[1], r.light[2]}});
  r.light[0] = light.position.x, r.light[1] = light.position.y, r.light[2] = light.position.z;
  r.lightDirectional = light.directional ? 1 : 0;
  r.blinnPhong = o->blinnPhong ? 1 : 0;
  if (a.deadlineMs < 10 || a.deadlineMs > 600000)
    return Error{"--deadline-ms must be 10 to 600000"};
  return r;
}

}  // namespace wrinkle::playground
