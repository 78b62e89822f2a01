# The windowed front ends: the viewer and the shader playground. Both are thin: all rendering is
# the engine's; these own the window, the swapchain and the Dear ImGui panel.
find_package(glfw3 REQUIRED)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)

# Debian's libimgui-dev ships the core as a library but the GLFW and Vulkan backends only as
# example sources; they are compiled from the package's files (not copied into the repository)
# and without the project's warnings, which they were not written for.
set(WRINKLE_IMGUI_BACKENDS_DIR "/usr/share/doc/libimgui-dev/examples/backends" CACHE PATH
    "Folder holding imgui_impl_glfw.cpp and imgui_impl_vulkan.cpp")
add_library(wrinkle_imgui_backends STATIC
  ${WRINKLE_IMGUI_BACKENDS_DIR}/imgui_impl_glfw.cpp
  ${WRINKLE_IMGUI_BACKENDS_DIR}/imgui_impl_vulkan.cpp)
target_include_directories(wrinkle_imgui_backends SYSTEM PUBLIC /usr/include/imgui/backends)
target_compile_options(wrinkle_imgui_backends PRIVATE -w)
target_link_libraries(wrinkle_imgui_backends PUBLIC PkgConfig::IMGUI glfw Vulkan::Vulkan)

# What both windows share: the swapchain, the presenter (CPU pixels -> blit -> UI -> present),
# ImGui set-up and the option parsers.
add_library(wrinkle_window_common STATIC
  common/options.cpp
  common/panel.cpp
  common/panel_layer.cpp
  common/swapchain.cpp
  common/presenter.cpp
  common/window.cpp
  common/x11_shm.cpp)
target_include_directories(wrinkle_window_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/common)
# MIT-SHM presents (common/x11_shm.cpp) go through a connection of their own.
pkg_check_modules(XCB_SHM REQUIRED IMPORTED_TARGET xcb xcb-shm)
target_link_libraries(wrinkle_window_common PUBLIC wrinkle::cli wrinkle_imgui_backends glfw
                      PRIVATE PkgConfig::XCB_SHM)

add_executable(wrinkle-viewer viewer/main.cpp viewer/viewer.cpp viewer/ui.cpp viewer/script.cpp
               viewer/command_line.cpp)
target_link_libraries(wrinkle-viewer PRIVATE wrinkle_window_common CLI11::CLI11)

add_executable(wrinkle-playground
  playground/main.cpp playground/shader_builder.cpp playground/worker.cpp
  playground/worker_client.cpp playground/window.cpp playground/panel.cpp playground/ladder.cpp)
target_link_libraries(wrinkle-playground PRIVATE wrinkle_window_common CLI11::CLI11)
