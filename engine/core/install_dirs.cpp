// The installed layout (CMake's GNUInstallDirs, relative to the prefix) comes from the build as
// WRINKLE_INSTALL_DATADIR / WRINKLE_INSTALL_LIBDIR; the prefix itself is known only at run time,
// because `cmake --install --prefix` may choose it after the engine was compiled.
#include "core/install_dirs.h"

#include <system_error>

#ifndef WRINKLE_INSTALL_DATADIR
#define WRINKLE_INSTALL_DATADIR "share"
#endif
#ifndef WRINKLE_INSTALL_LIBDIR
#define WRINKLE_INSTALL_LIBDIR "lib"
#endif

// Defined by the file that the installed CMake package adds to its consumers
// (wrinkle_package_prefix.cpp); absent, so null, in programs built in wrinkle's own tree. Weak, so
// that its absence is not a link error.
extern "C" const char* wrinkle_package_prefix() __attribute__((weak));

namespace wrinkle {
namespace {

namespace fs = std::filesystem;

const fs::path kShaderSubdir = fs::path(WRINKLE_INSTALL_DATADIR) / "wrinkle" / "shaders";

}  // namespace

fs::path installPrefix() {
  if (wrinkle_package_prefix != nullptr) {
    if (const char* prefix = wrinkle_package_prefix(); prefix != nullptr && *prefix != '\0') {
      return prefix;
    }
  }
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return {};
  const fs::path prefix = exe.parent_path().parent_path();
  return fs::is_directory(prefix / kShaderSubdir, ec) ? prefix : fs::path();
}

fs::path installedShaderDir() {
  const fs::path prefix = installPrefix();
  return prefix.empty() ? prefix : prefix / kShaderSubdir;
}

fs::path installedLibDir() {
  const fs::path prefix = installPrefix();
  return prefix.empty() ? prefix : prefix / WRINKLE_INSTALL_LIBDIR;
}

}  // namespace wrinkle
