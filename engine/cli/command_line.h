// Parsing a front end's command line (CLI11) the same way in every front end: one rule for what
// is refused, and one line that names the option for each refusal. CLI11's own messages ("Could
// not convert: --fov = abc", "--size: 1 required TEXT missing") are reworded here, and what CLI11
// accepts but no front end means is refused too: an option given twice (CLI11 would keep one of
// the values), an empty value (CLI11 reads `--fov ''` as 0), and a number that is not finite
// (`--fov nan`, `--amplitude inf`).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/error.h"

namespace CLI {
class App;
class ParseError;
}  // namespace CLI

namespace wrinkle {

/// Parses argv into `app`. Returns nullopt when the program goes on, else the exit code it must
/// return: 0 after --help (printed), 2 after a bad command line (reported by fail(), one line).
/// Sets the help pointer of fail() to the command parsed ("wrinkle render --help").
std::optional<int> parseCommandLine(CLI::App& app, int argc, const char* const* argv);

/// The same rules for arguments that come from elsewhere (a golden manifest's case): parses
/// `args` (no program name) into `app`; the Error is the one line parseCommandLine would print.
Status parseArguments(CLI::App& app, const std::vector<std::string>& args);

/// CLI11's error as one line naming the option ("--fov 'abc': not a number").
std::string describeParseError(const CLI::App& app, const CLI::ParseError& error);

/// Levenshtein distance, for suggesting what a typo meant.
std::size_t editDistance(const std::string& a, const std::string& b);

}  // namespace wrinkle
