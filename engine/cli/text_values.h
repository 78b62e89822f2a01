// The values users type in front ends (CLI and samples alike): an image size and a vector. Each
// parser checks everything before anything is allocated and names the option in its error.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>

#include <glm/glm.hpp>

#include "core/error.h"

namespace CLI {
class App;
}

namespace wrinkle {

/// "1024x768" -> (1024, 768): positive whole numbers within the render target limit.
Result<std::pair<std::uint32_t, std::uint32_t>> parseImageSize(const std::string& option,
                                                               const std::string& text);

/// "1,2,3" -> (1, 2, 3): three finite numbers.
Result<glm::vec3> parseVec3(const std::string& option, const std::string& text);

/// Registers --memory-budget (core/memory_budget.h) on `app`, writing the text into `value`.
void addMemoryBudgetOption(CLI::App& app, std::string& value);

/// Sets the process's memory budget from --memory-budget's text (nothing when empty); an Error
/// naming the option for a value that is no size.
Status applyMemoryBudget(const std::string& value);

/// Where the SPIR-V cache lives by default: $XDG_CACHE_HOME/wrinkle, else ~/.cache/wrinkle.
std::filesystem::path defaultSpirvCacheDir();

}  // namespace wrinkle
