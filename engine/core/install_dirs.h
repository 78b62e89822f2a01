// Where an installed wrinkle keeps the files it reads at run time, so that a program finds them
// without the source or build tree: the GLSL it compiles (<prefix>/share/wrinkle/shaders) and the
// OpenImageIO module it loads (<prefix>/<libdir>/libwrinkle-oiio.so).
#pragma once

#include <filesystem>

namespace wrinkle {

/// The installation prefix this process runs from, or empty if it knows none (a build tree):
///  1. the prefix of the installed wrinkle package the program was built against
///     (find_package(wrinkle) compiles a file naming it into every target that links
///     wrinkle::engine);
///  2. else the folder above the executable's, when it holds share/wrinkle/shaders (the
///     installed `wrinkle` CLI in <prefix>/bin).
std::filesystem::path installPrefix();

/// installPrefix()/share/wrinkle/shaders, or empty without a prefix.
std::filesystem::path installedShaderDir();

/// installPrefix()/<libdir> (where libwrinkle-oiio.so is installed), or empty without a prefix.
std::filesystem::path installedLibDir();

}  // namespace wrinkle
