// The playground's Dear ImGui panel: the watched file, the shape and size, the method shown (a
// choice of the ladder), its angle to the exact normal and GPU time, a table of every method
// measured on this version of the file, the worker and its deadline, the status and the last
// error, whole (the panel grows to fit it).
#include <cmath>
#include <iterator>

#include <imgui.h>

#include "panel.h"
#include "playground.h"

namespace wrinkle::playground {
namespace {

void drawNumbers(const PanelState& s) {
  if (!ImGui::BeginTable("methods", 5, ImGuiTableFlags_SizingFixedFit)) return;
  for (const char* heading : {"method", "mean", "p95", "max deg", "gpu ms"})
    ImGui::TableSetupColumn(heading);
  ImGui::TableHeadersRow();
  for (std::size_t i = 0; i < std::size(kLadder); ++i) {
    const MethodNumbers& n = s.numbers[i];
    if (!n.measured) continue;
    ImGui::TableNextRow();
    ImGui::TableNextColumn();
    ImGui::TextUnformatted(bumpMethodName(kLadder[i]));
    for (double v : {n.error.mean, n.error.p95, n.error.max}) {
      ImGui::TableNextColumn();
      ImGui::Text("%.4f", v);
    }
    ImGui::TableNextColumn();
    if (std::isnan(n.gpuMs))
      ImGui::TextUnformatted("-");
    else
      ImGui::Text("%.2f", n.gpuMs);
  }
  ImGui::EndTable();
}

}  // namespace

bool drawPanel(const Args& a, PanelState& s, pid_t workerPid) {
  samples::beginPanel("wrinkle-playground", 380.0f);
  ImGui::TextWrapped("%s", a.file.c_str());
  ImGui::Text("%s, %s; renders: %d (last %.1f ms)", a.scene.shape.c_str(), a.scene.size.c_str(),
              s.renders, s.renderMs);
  bool changed = false;
  const char* current = bumpMethodName(kLadder[s.method]);
  if (ImGui::BeginCombo("method", current)) {
    for (std::size_t i = 0; i < std::size(kLadder); ++i)
      if (ImGui::Selectable(bumpMethodName(kLadder[i]), int(i) == s.method) && int(i) != s.method) {
        s.method = int(i);
        changed = true;
      }
    ImGui::EndCombo();
  }
  ImGui::Checkbox("error view", &s.errorView);
  ImGui::SameLine();
  ImGui::TextDisabled("(white: %.3g deg to the exact normal)", double(s.errorScale));
  drawNumbers(s);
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
  return changed;
}

}  // namespace wrinkle::playground
