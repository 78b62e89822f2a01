// The windowed samples' panels, drawn by Dear ImGui without a window or a GPU (ImGui lays out
// and clamps windows on the CPU; nothing is rasterized): where the panel is after the display
// changes size, and whether a new line of text gets a scrollbar that hides the panel's last lines.
#include <gtest/gtest.h>

#include <functional>
#include <string>

#include <imgui.h>
#include <imgui_internal.h>

#include "playground.h"
#include "viewer.h"

namespace wrinkle {
namespace {

class Panels : public ::testing::Test {
 protected:
  void SetUp() override {
    context_ = ImGui::CreateContext();
    ImGuiIO& io = ImGui::GetIO();
    io.IniFilename = nullptr;  // no imgui.ini: every run starts from the defaults
    unsigned char* pixels = nullptr;
    int width = 0, height = 0;
    io.Fonts->GetTexDataAsRGBA32(&pixels, &width, &height);  // builds the default font
  }
  void TearDown() override { ImGui::DestroyContext(context_); }

  // `count` frames at display size (width, height), each drawing what `draw` draws.
  static void frames(int count, float width, float height, const std::function<void()>& draw) {
    ImGuiIO& io = ImGui::GetIO();
    io.DisplaySize = ImVec2(width, height);
    io.DeltaTime = 1.0f / 60.0f;
    for (int i = 0; i < count; ++i) {
      ImGui::NewFrame();
      draw();
      ImGui::Render();
    }
  }

  static const ImGuiWindow& window(const char* name) {
    const ImGuiWindow* w = ImGui::FindWindowByName(name);
    EXPECT_NE(w, nullptr) << name;
    return *w;
  }

  ImGuiContext* context_ = nullptr;
};

struct ViewerPanel {
  samples::SceneSettings settings;
  glm::vec3 light{1.0f, 2.0f, 3.0f};
  samples::PanelInfo info{.deviceName = "llvmpipe (LLVM 15.0.6, 256 bits)",
                          .presentMode = "FIFO",
                          .methods = {"flat", "normal-map"}};
  float splitAt = 0.5f;
  void operator()() { samples::drawPanel(settings, light, splitAt, info); }
};

TEST_F(Panels, ViewerTitleBarIsBackOnScreenAfterTheWindowWasTiny) {
  ViewerPanel panel;
  frames(3, 640, 480, std::ref(panel));
  const ImVec2 before = window("wrinkle").Pos;
  frames(3, 1, 1, std::ref(panel));  // the window resized to 1x1
  frames(3, 640, 480, std::ref(panel));
  const ImGuiWindow& w = window("wrinkle");
  EXPECT_GE(w.Pos.y, 0.0f) << "the title bar is above the top of the window";
  EXPECT_GE(w.Pos.x + w.Size.x, 40.0f) << "the panel is off the left side";
  EXPECT_EQ(before.x, 8.0f);
  EXPECT_EQ(before.y, 8.0f);
}

TEST_F(Panels, ViewerSavedLineGrowsThePanelInsteadOfAScrollbar) {
  ViewerPanel panel;
  frames(3, 1024, 768, std::ref(panel));
  EXPECT_FALSE(window("wrinkle").ScrollbarY);
  panel.info.message = "saved wrinkle-viewer-000.png";
  frames(3, 1024, 768, std::ref(panel));
  const ImGuiWindow& w = window("wrinkle");
  EXPECT_FALSE(w.ScrollbarY) << "a scrollbar covers the panel's last lines";
  EXPECT_EQ(w.ScrollMax.y, 0.0f) << "the help line is scrolled out of the panel";
}

TEST_F(Panels, PlaygroundShowsTheWholeCompileError) {
  playground::Args args;
  args.file = "examples/user.glsl";
  playground::PanelState state{.status = "rendered", .renders = 1, .renderMs = 18.0};
  auto draw = [&] { playground::drawPanel(args, state, 1234); };
  frames(3, 512, 512, draw);
  state.status = "compile error";
  state.error =
      "error: examples/user.glsl:4: 'heigth' : undeclared identifier\n"
      "error: examples/user.glsl:4: '' : compilation terminated\n"
      "error: examples/user.glsl:7: 'baseColour' : no matching overloaded function found, a "
      "line long enough to wrap twice in a panel 380 pixels wide, as glslang's can be";
  frames(3, 512, 512, draw);
  const ImGuiWindow& w = window("wrinkle-playground");
  EXPECT_FALSE(w.ScrollbarY) << "the error is cut off behind a scrollbar";
  EXPECT_EQ(w.ScrollMax.y, 0.0f) << "part of the error is outside the panel";
}

}  // namespace
}  // namespace wrinkle
