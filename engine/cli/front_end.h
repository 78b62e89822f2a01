// What every front end (the wrinkle CLI, the viewer, the playground) does the same way: exit
// codes, the one-line error report, and the clock of its stage tables.
#pragma once

#include <string>

#include "core/clock.h"  // msSince, for the stage tables

namespace wrinkle {

/// Exit codes of every wrinkle program: 0 success, 1 a failure of the run itself (the GPU, a
/// validation message, a timeout), 2 bad input (options, files, shaders that do not compile).
constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;
constexpr int kExitBadInput = 2;

/// Prints "<program>: error: <message>" on stderr (program: the executable's name) and returns
/// `code`, so `return fail(...)` ends a command.
int fail(const std::string& message, int code = kExitBadInput);

/// Prints "<program>: warning: <message>" on stderr.
void warn(const std::string& message);

}  // namespace wrinkle
