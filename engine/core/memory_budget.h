// How much memory one input may claim before it is refused unread: a glTF's buffers, an
// accessor without data (zeros the loader would allocate), an image's decoded pixels. A corrupt or
// hostile file (a byteLength of 4 GiB, a PNG header of 100000x100000) then gets a message naming
// the claim and the budget instead of an allocation that fails, or that succeeds and swaps.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "core/error.h"

namespace wrinkle {

/// The budget in bytes: what setMemoryBudget() set, else half the machine's physical memory.
std::uint64_t memoryBudget();

/// Sets the budget for this process (front ends: --memory-budget); 0 returns to the default.
void setMemoryBudget(std::uint64_t bytes);

/// `Error{what + ": " + claim + " is more than the memory budget of " + budget + ...}` when
/// `bytes` exceeds the budget, naming the option that raises it.
Status checkMemoryClaim(const std::string& what, std::uint64_t bytes);

/// "1.5 GiB", "48 MiB", "512 bytes".
std::string describeBytes(std::uint64_t bytes);

/// "4GiB", "512MiB", "64kB", "1000000" (bytes; k/M/G/T with or without i, powers of 1024), or
/// "25%" of the machine's physical memory. nullopt for anything else, zero, or past 2^62.
std::optional<std::uint64_t> parseByteSize(const std::string& text);

}  // namespace wrinkle
