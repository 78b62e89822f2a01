// The playground's Dear ImGui panel: the watched file, the shape and size, the worker and its
// deadline, the status and the last error, whole (the panel grows to fit it).
#include <imgui.h>

#include "panel.h"
#include "playground.h"

namespace wrinkle::playground {

void drawPanel(const Args& a, const PanelState& s, pid_t workerPid) {
  samples::beginPanel("wrinkle-playground", 380.0f);
  ImGui::TextWrapped("%s", a.file.c_str());
  ImGui::Text("%s, %s; renders: %d (last %.1f ms)", a.scene.shape.c_str(), a.scene.size.c_str(),
              s.renders, s.renderMs);
  ImGui::Text("worker pid %d, deadline %d ms", int(workerPid), a.deadlineMs);
  ImGui::TextWrapped("%s", s.status.c_str());
  if (!s.error.empty()) {
    ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1.0f, 0.45f, 0.35f, 1.0f));
    ImGui::TextWrapped("%s", s.error.c_str());
    ImGui::PopStyleColor();
    ImGui::TextDisabled("showing the last good image");
  }
  ImGui::TextDisabled("H: hide panel, Esc: quit");
  ImGui::End();
}

}  // namespace wrinkle::playground
