// The viewer's Dear ImGui panel: scene, bump method, height function and normal-map format on
// the left; device, present mode and times below. Edits go into SceneSettings; the viewer
// rebuilds the GpuScene when they differ from what it built.
#include <cmath>
#include <cstdio>

#include <imgui.h>

#include "panel.h"
#include "viewer.h"

namespace wrinkle::samples {
namespace {

// The colour ImGui draws (into the sRGB swapchain, which encodes it) as the sRGB codes `code`.
ImU32 shownAsCode(glm::u8vec3 code) {
  const glm::vec3 c = glm::vec3(code) / 255.0f;
  auto linear = [](float v) { return v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f); };
  return ImGui::ColorConvertFloat4ToU32(ImVec4(linear(c.r), linear(c.g), linear(c.b), 1.0f));
}

// The angle-error view's scale (its heat map from 0 to the full scale) and the frame's numbers.
void drawAngleLegend(float fullScale, const std::optional<AngleStats>& stats) {
  const ImVec2 at = ImGui::GetCursorScreenPos();
  const float width = ImGui::GetContentRegionAvail().x, height = 12.0f;
  ImDrawList* draw = ImGui::GetWindowDrawList();
  for (int i = 0; i < 4; ++i) {
    const float x0 = at.x + width * float(i) / 4, x1 = at.x + width * float(i + 1) / 4;
    const ImU32 a = shownAsCode(heatColor(i / 4.0)), b = shownAsCode(heatColor((i + 1) / 4.0));
    draw->AddRectFilledMultiColor(ImVec2(x0, at.y), ImVec2(x1, at.y + height), a, b, b, a);
  }
  ImGui::Dummy(ImVec2(width, height));
  ImGui::Text("0");
  ImGui::SameLine(width * 0.5f);
  ImGui::Text("%.3g", fullScale * 0.5);
  ImGui::SameLine(std::max(width - 60.0f, width * 0.5f + 40.0f));
  ImGui::Text("%.3g deg", double(fullScale));
  if (stats)
    ImGui::Text("frame: mean %.3f, p95 %.3f, max %.3f deg", stats->mean, stats->p95, stats->max);
}

// Which value the frame shows instead of the lit colour.
void drawDebugView(SceneSettings& s, const PanelInfo& info) {
  if (ImGui::BeginCombo("debug view", debugViewName(s.debugView))) {
    for (DebugView v : allDebugViews())
      if (ImGui::Selectable(debugViewName(v), v == s.debugView)) s.debugView = v;
    ImGui::EndCombo();
  }
  if (s.debugView != DebugView::AngleError) return;
  ImGui::SliderFloat("full scale", &s.debugScale, 0.1f, 45.0f, "%.2f deg", ImGuiSliderFlags_Logarithmic);
  drawAngleLegend(s.debugScale, info.angleError);
}

// A combo over an engine enum: `names` in the enum's order, the first one value 0.
template <class E>
bool enumCombo(const char* label, E& value, std::initializer_list<E> values, const char* (*name)(E)) {
  bool changed = false;
  if (ImGui::BeginCombo(label, name(value))) {
    for (E v : values)
      if (ImGui::Selectable(name(v), v == value)) {
        changed = v != value;
        value = v;
      }
    ImGui::EndCombo();
  }
  return changed;
}

// A method combo: `none` (when not null) for the file's own materials, then `methods`.
void methodCombo(const char* label, std::string& method, const std::vector<std::string>& methods,
                 bool* set = nullptr) {
  const char* shown = set && !*set ? "the file's own" : method.c_str();
  if (!ImGui::BeginCombo(label, shown)) return;
  if (set && ImGui::Selectable("the file's own", !*set)) *set = false;
  for (const std::string& m : methods)
    if (ImGui::Selectable(m.c_str(), (!set || *set) && m == method)) {
      method = m;
      if (set) *set = true;
    }
  ImGui::EndCombo();
}

bool readsNormalMap(const std::string& m) { return m == "normal-map" || m == "normal-map-cotangent"; }
bool readsBumpTexture(const std::string& m) {
  return readsNormalMap(m) || m == "blinn-height" || m == "surface-gradient";
}

// The bump method's options, as `wrinkle render` takes them, where they apply to `method`.
void drawMethodOptions(SceneSettings& s, const std::string& method) {
  if (readsBumpTexture(method) || s.showGltf) {
    // glTF: unset is the file's own samplers (no --sampling).
    const char* samplings[] = {"the file's own", "trilinear", "level0", "nearest"};
    // Entries: (the file's own,) then TextureSampling's order.
    const int first = s.showGltf ? 1 : 0;
    int entry = s.sampling ? int(*s.sampling) + first : 0;
    if (ImGui::Combo("sampling", &entry, samplings + 1 - first, 3 + first))
      s.sampling = entry < first ? std::nullopt : std::optional(TextureSampling(entry - first));
  }
  enumCombo("precision", s.precision, {ShadingPrecision::Fp32, ShadingPrecision::Fp16}, shadingPrecisionName);
  if (readsNormalMap(method) || s.showGltf) {
    float scale = s.normalScale.value_or(1.0f);
    if (ImGui::SliderFloat("normal scale", &scale, 0.0f, 4.0f, "%.3f")) s.normalScale = scale;
    if (s.showGltf && s.normalScale && ImGui::SmallButton("the file's scale")) s.normalScale.reset();
  }
  if (s.showGltf) return;
  if (readsNormalMap(method)) {
    int format = static_cast<int>(s.normalMapFormat);
    const char* formats[] = {"rgb8", "rgb16", "rg8"};  // NormalMapFormat's order
    if (ImGui::Combo("normal map", &format, formats, 3)) s.normalMapFormat = static_cast<NormalMapFormat>(format);
  }
  if (readsBumpTexture(method)) ImGui::SliderInt("map size", &s.normalMapSize, 16, 4096, "%d", ImGuiSliderFlags_Logarithmic);
  if (method == "blinn-height")
    enumCombo("filter", s.heightFilter,
              {HeightFilter::Forward, HeightFilter::Central, HeightFilter::Sobel, HeightFilter::Gather},
              heightFilterName);
  if (method == "displaced") {
    enumCombo("displacement", s.displacement, {Displacement::Mesh, Displacement::Tessellation}, displacementName);
    ImGui::SliderInt("segments", &s.displacedSegments, 8, 1024, "%d", ImGuiSliderFlags_Logarithmic);
  }
}

// Two methods side by side: the right side's method and the divider.
void drawSplit(SceneSettings& s, float& splitAt, const PanelInfo& info) {
  bool split = !s.splitMethod.empty();
  if (ImGui::Checkbox("split view", &split)) s.splitMethod = split ? (s.showGltf ? "flat" : "exact") : "";
  if (!split) return;
  static const std::vector<std::string> meshMethods = {"flat", "normal-map", "normal-map-cotangent"};
  methodCombo("right side", s.splitMethod, s.showGltf ? meshMethods : info.methods);
  ImGui::SliderFloat("divider", &splitAt, 0.0f, 1.0f, "%.3f");
}

}  // namespace

void drawSplitLabels(float dividerX, const SplitSide& left, const SplitSide& right) {
  ImDrawList* draw = ImGui::GetForegroundDrawList();
  const ImVec2 display = ImGui::GetIO().DisplaySize;
  draw->AddLine(ImVec2(dividerX, 0), ImVec2(dividerX, display.y), IM_COL32(255, 255, 255, 200), 2.0f);
  const float lineHeight = ImGui::GetTextLineHeightWithSpacing();
  for (int i = 0; i < 2; ++i) {
    const SplitSide& side = i == 0 ? left : right;
    char time[64] = "GPU time: no timestamps", error[96] = "no exact normal";
    if (side.gpuMs >= 0) std::snprintf(time, sizeof time, "GPU %.2f ms a frame", side.gpuMs);
    if (side.error)
      std::snprintf(error, sizeof error, "error mean %.3f, p95 %.3f deg (its side)", side.error->mean, side.error->p95);
    const std::string lines[3] = {side.method, time, error};
    float width = 0;
    for (const std::string& l : lines) width = std::max(width, ImGui::CalcTextSize(l.c_str()).x);
    const float x = i == 0 ? dividerX - width - 10.0f : dividerX + 10.0f;
    const float y = display.y - 3 * lineHeight - 10.0f;
    draw->AddRectFilled(ImVec2(x - 4, y - 4), ImVec2(x + width + 4, y + 3 * lineHeight), IM_COL32(0, 0, 0, 160));
    for (int l = 0; l < 3; ++l)
      draw->AddText(ImVec2(x, y + float(l) * lineHeight), IM_COL32(255, 255, 255, 255), lines[l].c_str());
  }
}

bool drawPanel(SceneSettings& s, glm::vec3& light, float& splitAt, const PanelInfo& info) {
  const SceneSettings before = s;
  beginPanel("wrinkle", 390.0f);

  // Entries 0-3 are the procedural shapes in ShapeKind's order, the last one the glTF file.
  static_assert(static_cast<int>(ShapeKind::Cone) == 3, "one entry per ShapeKind, in its order");
  const char* sources[] = {"plane", "sphere", "torus", "cone", "glTF file"};
  const int gltfEntry = 4;
  int source = s.showGltf ? gltfEntry : static_cast<int>(s.shape);
  if (ImGui::Combo("scene", &source, sources, s.gltfPath.empty() ? gltfEntry : gltfEntry + 1)) {
    s.showGltf = source == gltfEntry;
    if (!s.showGltf) s.shape = static_cast<ShapeKind>(source);
  }
  if (s.showGltf) {
    ImGui::TextWrapped("%s", s.gltfPath.c_str());
  } else if (s.gltfPath.empty()) {
    ImGui::TextDisabled("drop a .gltf/.glb on the window");
  }

  if (s.showGltf) {
    // The methods that apply to a file's meshes (overrideMethod, scene.h).
    static const std::vector<std::string> meshMethods = {"flat", "normal-map", "normal-map-cotangent"};
    methodCombo("method", s.method, meshMethods, &s.methodSet);
  } else {
    methodCombo("method", s.method, info.methods);
    int height = static_cast<int>(s.height);
    const char* heights[] = {"sines", "bumps", "bricks"};
    if (ImGui::Combo("height", &height, heights, 3)) s.height = static_cast<HeightFunction>(height);
    ImGui::SliderFloat("amplitude", &s.amplitude, 0.0f, 0.1f, "%.4f");
    ImGui::SliderFloat("frequency", &s.frequency, 1.0f, 32.0f, "%.1f");
  }
  drawMethodOptions(s, s.showGltf && !s.methodSet ? std::string() : s.method);
  drawSplit(s, splitAt, info);
  ImGui::DragFloat3("light", &light.x, 0.05f);
  drawDebugView(s, info);

  ImGui::Separator();
  ImGui::Text("%s", info.deviceName.c_str());
  ImGui::Text("present: %s", info.presentMode.c_str());
  ImGui::Text("frame %.2f ms, offscreen render %.2f ms", info.frameMs, info.renderMs);
  if (info.validationMessages > 0)
    ImGui::TextColored(ImVec4(1, 0.4f, 0.3f, 1), "%zu validation messages",
                       info.validationMessages);
  if (!info.message.empty()) ImGui::TextWrapped("%s", info.message.c_str());
  ImGui::Separator();
  ImGui::TextDisabled("the same frame offscreen:");
  ImGui::TextWrapped("%s", info.command.c_str());
  if (ImGui::SmallButton("copy command")) ImGui::SetClipboardText(info.command.c_str());
  if (!info.rightCommand.empty()) {
    ImGui::TextDisabled("the right side (from the divider) offscreen:");
    ImGui::TextWrapped("%s", info.rightCommand.c_str());
  }
  ImGui::TextDisabled("drag: orbit, wheel: zoom, right-drag/arrows: light");
  ImGui::TextDisabled("H: hide panel, P/F12: screenshot, Esc: quit");
  ImGui::End();
  return !(s == before);
}

}  // namespace wrinkle::samples
