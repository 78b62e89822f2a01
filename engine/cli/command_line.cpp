#include "cli/command_line.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <sstream>

#include <CLI/CLI.hpp>

#include "cli/front_end.h"

namespace wrinkle {
namespace {

// The options of `app` and of every subcommand below it, for finding one by name.
const CLI::Option* findOption(CLI::App& app, const std::string& name) {
  if (const CLI::Option* o = app.get_option_no_throw(name)) return o;
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; }))
    if (const CLI::Option* o = findOption(*sub, name)) return o;
  return nullptr;
}

// The command the user ran: the deepest subcommand on the command line.
CLI::App& parsedCommand(CLI::App& app) {
  for (CLI::App* sub : app.get_subcommands()) return parsedCommand(*sub);
  return app;
}

std::string helpPointer(CLI::App& app) {
  std::string words;
  for (CLI::App* at = &parsedCommand(app); at && at->get_parent(); at = at->get_parent())
    words = at->get_name() + " " + words;
  return std::string(program_invocation_short_name) + " " + words + "--help";
}

bool isFlag(const CLI::Option& o) { return o.get_expected_max() == 0; }
bool isNumber(const std::string& type) { return type == "FLOAT" || type == "INT" || type == "UINT"; }

// A text CLI11 would read as a number, when it reads as one that is not finite ("nan", "inf",
// "1e400" for a float).
bool notFinite(const std::string& text) {
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  const bool whole = end && *end == '\0';
  return whole && (!std::isfinite(v) || (errno == ERANGE && std::abs(v) > 1.0));
}

// What CLI11 accepts and no front end means: an option twice, an empty value, a number that is
// not finite. Checked over the command that was parsed and the ones above it.
Status checkParsed(CLI::App& app) {
  for (CLI::App* at = &parsedCommand(app); at; at = at->get_parent()) {
    for (const CLI::Option* o : at->get_options()) {
      const std::string name = o->get_name();
      // An option that takes several values (`--merge DIR...`) counts values, not occurrences.
      if (o->count() > 1 && o->get_items_expected_max() <= 1)
        return Error{name + " given " + std::to_string(o->count()) + " times; give it once"};
      if (o->count() == 0 || isFlag(*o)) continue;
      for (const std::string& value : o->results()) {
        if (value.empty()) return Error{name + ": the value is empty"};
        if (isNumber(o->get_type_name()) && notFinite(value))
          return Error{name + " '" + value + "': not a finite number"};
      }
    }
  }
  return {};
}

// "a b c" after `marker` in CLI11's message, as words.
std::vector<std::string> wordsAfter(const std::string& text, const std::string& marker) {
  std::vector<std::string> words;
  const std::size_t at = text.find(marker);
  if (at == std::string::npos) return words;
  std::istringstream in(text.substr(at + marker.size()));
  for (std::string w; in >> w;) words.push_back(w);
  return words;
}

// The option of `command` nearest to a mistyped one, when it is near enough to be meant.
std::string nearestOption(CLI::App& command, const std::string& typed) {
  std::string best;
  std::size_t bestDistance = 3;
  for (const CLI::Option* o : command.get_options()) {
    for (const std::string& n : o->get_lnames()) {
      const std::size_t d = editDistance(typed, "--" + n);
      if (d < bestDistance) bestDistance = d, best = "--" + n;
    }
  }
  return best;
}

std::string describeExtra(CLI::App& app, const std::string& what) {
  std::vector<std::string> extra = wordsAfter(what, "not expected: ");
  if (extra.empty()) return what;
  // CLI11 lists them last first: an unknown option is the likelier mistake, said before a stray word.
  auto option = std::find_if(extra.begin(), extra.end(), [](const std::string& w) { return w.size() > 1 && w[0] == '-'; });
  const std::string& first = option != extra.end() ? *option : extra.back();
  if (first.size() < 2 || first[0] != '-') return "unexpected argument '" + first + "'";
  const std::string typed = first.substr(0, first.find('='));
  std::string message = "unknown option '" + typed + "'";
  if (std::string near = nearestOption(parsedCommand(app), typed); !near.empty())
    message += "; did you mean '" + near + "'?";
  return message;
}

std::string describeConversion(CLI::App& app, const std::string& what) {
  // "Could not convert: NAME = VALUE"
  const std::string marker = "Could not convert: ";
  const std::size_t at = what.find(marker), eq = what.find(" = ");
  if (at == std::string::npos || eq == std::string::npos || eq < at) return what;
  const std::string name = what.substr(at + marker.size(), eq - at - marker.size());
  const std::string value = what.substr(eq + 3);
  const CLI::Option* o = findOption(app, name);
  const std::string type = o ? o->get_type_name() : "";
  if (type == "INT" || type == "UINT") return name + " '" + value + "': not a whole number (or out of range)";
  if (type == "FLOAT") return name + " '" + value + "': not a number";
  return name + " '" + value + "': not a valid value";
}

std::string describeMismatch(const std::string& what) {
  // "NAME: At Most 1 required but received N" (given twice) or "NAME: 1 required TYPE missing".
  const std::size_t colon = what.find(": ");
  if (colon == std::string::npos) return what;
  const std::string name = what.substr(0, colon);
  if (what.find("At Most") != std::string::npos) {
    const std::vector<std::string> n = wordsAfter(what, "received ");
    return name + " given " + (n.empty() ? "more than once" : n[0] + " times") + "; give it once";
  }
  if (what.find("missing") != std::string::npos) return name + " needs a value";
  return what;
}

}  // namespace

std::size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

std::string describeParseError(const CLI::App& constApp, const CLI::ParseError& e) {
  auto& app = const_cast<CLI::App&>(constApp);  // CLI11's lookups are not const
  const std::string what = e.what();
  // By type: get_name() is the command's name for some errors (ExtrasError), not the error's.
  if (dynamic_cast<const CLI::ConversionError*>(&e)) return describeConversion(app, what);
  if (dynamic_cast<const CLI::ArgumentMismatch*>(&e)) return describeMismatch(what);
  if (dynamic_cast<const CLI::ExtrasError*>(&e)) return describeExtra(app, what);
  return what;
}

std::optional<int> parseCommandLine(CLI::App& app, int argc, const char* const* argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    setHelpPointer(helpPointer(app));
    return fail(describeParseError(app, e));
  }
  setHelpPointer(helpPointer(app));
  if (Status s = checkParsed(app); !s) return fail(s.error().message);
  return std::nullopt;
}

Status parseArguments(CLI::App& app, const std::vector<std::string>& args) {
  try {
    std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 parses a reversed vector
    app.parse(reversed);
  } catch (const CLI::ParseError& e) {
    return Error{describeParseError(app, e)};
  }
  return checkParsed(app);
}

}  // namespace wrinkle
