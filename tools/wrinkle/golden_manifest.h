// wrinkle golden's manifest: a JSON file of named cases, each a `wrinkle render` command (its
// options by their long names, without dashes) with the golden images it must match and how
// closely. Reading checks everything a run needs before anything renders; every Error names the
// manifest, the case and the key.
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/error.h"

namespace wrinkle::cli {

/// How close a render must be to its goldens. The colour defaults are Filament's renderdiff
/// presubmit bar: no channel more than 5 codes off on more than 0.1% of the pixels.
struct GoldenTolerance {
  int maxCodes = 5;
  double maxFraction = 0.001;
  double normalMeanDeg = 0.05;  // the normal AOV against normals_golden, in degrees
  double normalMaxDeg = 1.0;
};

struct GoldenCase {
  std::string name;
  // The render object's options in manifest order: key (the long name without dashes) and value
  // as the command line takes it; no value for a flag. The "scene" and "normal-map" paths are
  // resolved against the manifest's folder.
  struct Option {
    std::string key;
    std::optional<std::string> value;
  };
  std::vector<Option> render;
  bool procedural = true;  // false: a glTF scene ("scene" key)
  std::filesystem::path golden;        // PNG
  std::filesystem::path normalsGolden; // EXR, optional
  GoldenTolerance tolerance;
};

struct GoldenManifest {
  std::filesystem::path path;
  std::vector<GoldenCase> cases;
};

/// At most this many cases: a larger manifest is refused before anything is read further.
constexpr std::size_t kMaxGoldenCases = 100000;

/// Parses and checks the manifest's structure (names unique and file-safe, known keys, value types);
/// the render options themselves are checked by the scene options' parser (golden_command.cpp).
Result<GoldenManifest> readGoldenManifest(const std::filesystem::path& path);
Result<GoldenManifest> parseGoldenManifest(const std::string& json, const std::filesystem::path& path);

/// The cases of `manifest` named in `names` (comma-separated; empty: all), in manifest order.
Result<std::vector<const GoldenCase*>> selectCases(const GoldenManifest& manifest, const std::string& names);

/// "K/N": the K-th (1-based) of N disjoint slices, by case index modulo N.
struct Shard {
  int index = 1, count = 1;
};
Result<Shard> parseShard(const std::string& text);
bool inShard(std::size_t caseIndex, Shard shard);

}  // namespace wrinkle::cli
