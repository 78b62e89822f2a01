#include "panel.h"

#include <algorithm>

#include <imgui.h>
#include <imgui_internal.h>  // FindWindowByName: where the panel was last frame

namespace wrinkle::samples {
namespace {

constexpr float kMargin = 8.0f;       // the panel's first place, from the top-left corner
constexpr float kGrip = 40.0f;        // width of title bar that stays reachable at either side
constexpr float kMinDisplay = 64.0f;  // below this nothing is usable: leave ImGui's own clamp be

}  // namespace

void beginPanel(const char* name, float width) {
  ImGui::SetNextWindowPos(ImVec2(kMargin, kMargin), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(width, 0.0f), ImGuiCond_Always);  // height 0: fit the content
  const ImVec2 display = ImGui::GetIO().DisplaySize;
  if (const ImGuiWindow* window = ImGui::FindWindowByName(name);
      window != nullptr && display.x >= kMinDisplay && display.y >= kMinDisplay) {
    const ImVec2 pos = window->Pos;
    const ImVec2 onScreen(std::clamp(pos.x, kGrip - window->Size.x, display.x - kGrip),
                          std::clamp(pos.y, 0.0f, display.y - ImGui::GetFrameHeight()));
    if (onScreen.x != pos.x || onScreen.y != pos.y)
      ImGui::SetNextWindowPos(onScreen, ImGuiCond_Always);
  }
  ImGui::Begin(name);
}

}  // namespace wrinkle::samples
