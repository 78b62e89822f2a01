// Option parsing and small helpers both windowed front ends share with the `wrinkle` CLI's
// conventions (same spellings, same messages), so a command line moves between them unchanged.
#pragma once

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <glm/glm.hpp>

#include "cli/text_values.h"
#include "core/clock.h"
#include "core/error.h"

namespace wrinkle::samples {

/// "1024x768" -> (1024, 768), checked against the engine's target size limit.
Result<std::pair<std::uint32_t, std::uint32_t>> parseSize(const std::string& option,
                                                          const std::string& text);
/// "1,2,3" -> (1, 2, 3); finite numbers only.
using wrinkle::parseVec3;

/// The bump method names parseBumpMethod() accepts today, in the ladder's order (docs/methods.md):
/// the panel lists exactly these, so methods that land in the engine appear without a change here.
std::vector<std::string> availableBumpMethods();

/// The on-disk SPIR-V cache folder `wrinkle render` uses (~/.cache/wrinkle or $XDG_CACHE_HOME).
std::filesystem::path defaultCacheDir();

using wrinkle::msSince;

/// An image the user names for output (--screenshot, --out, --watch-out): PNG only, as
/// `wrinkle render --out` takes, with its message; the folder must exist and be writable. Checked
/// before any work, so a run that cannot save fails at once (bad input, exit 2) and writes nothing.
Status checkPngOutput(const std::string& option, const std::string& file);

}  // namespace wrinkle::samples
