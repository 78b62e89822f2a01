#include "cli/front_end.h"

#include <cerrno>
#include <cstdio>
#include <string>

namespace wrinkle {
namespace {
std::string& helpPointer() {
  static std::string pointer;
  return pointer;
}
}  // namespace

void setHelpPointer(const std::string& command) { helpPointer() = command; }

int fail(const std::string& message, int code) {
  // program_invocation_short_name (glibc): the executable's file name, as the user typed it.
  const std::string see = code == kExitBadInput && !helpPointer().empty() ? " (see '" + helpPointer() + "')" : "";
  std::fprintf(stderr, "%s: error: %s%s\n", program_invocation_short_name, message.c_str(), see.c_str());
  return code;
}

void warn(const std::string& message) {
  std::fprintf(stderr, "%s: warning: %s\n", program_invocation_short_name, message.c_str());
}

}  // namespace wrinkle
