#include "cli/front_end.h"

#include <cerrno>
#include <cstdio>

namespace wrinkle {

int fail(const std::string& message, int code) {
  // program_invocation_short_name (glibc): the executable's file name, as the user typed it.
  std::fprintf(stderr, "%s: error: %s\n", program_invocation_short_name, message.c_str());
  return code;
}

void warn(const std::string& message) {
  std::fprintf(stderr, "%s: warning: %s\n", program_invocation_short_name, message.c_str());
}

}  // namespace wrinkle
