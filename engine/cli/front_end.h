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
/// A run stopped by SIGINT that wrote what it had finished (bench, golden): 128 + SIGINT, as a
/// shell reports a process that SIGINT ended.
constexpr int kExitInterrupted = 130;

/// Prints "<program>: error: <message>" on stderr (program: the executable's name) and returns
/// `code`, so `return fail(...)` ends a command. Bad input (code 2) ends with the help pointer,
/// when one is set: "... (see 'wrinkle render --help')".
int fail(const std::string& message, int code = kExitBadInput);

/// The command whose --help a bad-input error points to ("wrinkle render --help"); set by
/// parseCommandLine (cli/command_line.h).
void setHelpPointer(const std::string& command);

/// Prints "<program>: warning: <message>" on stderr.
void warn(const std::string& message);

}  // namespace wrinkle
