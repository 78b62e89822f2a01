// Where the windowed samples put their Dear ImGui panel, and how big it is.
#pragma once

namespace wrinkle::samples {

/// ImGui::Begin(name) for a program's panel (End() as usual): `width` wide, as tall as what it
/// shows this frame (a new line, such as "saved ..." or a long compile error, grows the panel
/// instead of hiding its last lines behind a scrollbar), and with its title bar kept on screen.
/// ImGui moves a window off the top-left while the display is smaller than its padding (a window
/// resized to 1x1) and leaves it there when the display grows back.
void beginPanel(const char* name, float width);

}  // namespace wrinkle::samples
