// The viewer's Dear ImGui panel: scene, bump method, height function and normal-map format on
// the left; device, present mode and times below. Edits go into SceneSettings; the viewer
// rebuilds the GpuScene when they differ from what it built.
#include <cstdio>

#include <imgui.h>

#include "panel.h"
#include "viewer.h"

namespace wrinkle::samples {

bool drawPanel(SceneSettings& s, glm::vec3& light, const PanelInfo& info) {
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

  if (!s.showGltf) {
    if (ImGui::BeginCombo("method", s.method.c_str())) {
      for (const std::string& m : info.methods)
        if (ImGui::Selectable(m.c_str(), m == s.method)) s.method = m;
      ImGui::EndCombo();
    }
    int height = static_cast<int>(s.height);
    const char* heights[] = {"sines", "bumps", "bricks"};
    if (ImGui::Combo("height", &height, heights, 3)) s.height = static_cast<HeightFunction>(height);
    ImGui::SliderFloat("amplitude", &s.amplitude, 0.0f, 0.1f, "%.4f");
    ImGui::SliderFloat("frequency", &s.frequency, 1.0f, 32.0f, "%.1f");
    int format = static_cast<int>(s.normalMapFormat);
    const char* formats[] = {"rgb8", "rgb16", "rg8"};  // NormalMapFormat's order
    if (ImGui::Combo("normal map", &format, formats, 3))
      s.normalMapFormat = static_cast<NormalMapFormat>(format);
  }
  ImGui::DragFloat3("light", &light.x, 0.05f);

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
  ImGui::TextDisabled("drag: orbit, wheel: zoom, right-drag/arrows: light");
  ImGui::TextDisabled("H: hide panel, P/F12: screenshot, Esc: quit");
  ImGui::End();
  return !(s == before);
}

}  // namespace wrinkle::samples
