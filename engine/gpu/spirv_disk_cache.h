// The upkeep of ShaderCompiler's on-disk SPIR-V cache (a folder of KEY.spv files): every edit of
// a shader makes new keys, so without a bound the folder grew by each version's SPIR-V for as long
// as anyone used it. Least recently used goes first: a cache hit refreshes the file's mtime
// (touchSpirvCacheFile), and pruning removes the oldest mtimes.
//
// Other processes may read, write and prune the same folder at the same time: every step is best
// effort, a file that vanishes between the listing and its removal is skipped, and a reader that
// finds its file gone just misses (and recompiles). Writers rename a finished temporary into
// place, so pruning never sees half a file; a temporary is removed only once it is an hour old
// (left behind by a process that died mid-write).
#pragma once

#include <cstdint>
#include <filesystem>

namespace wrinkle {

struct SpirvCachePrune {
  std::uint64_t bytesBefore = 0, bytesAfter = 0;  // of the .spv files found
  int filesRemoved = 0;                           // .spv files this call removed
};

/// Removes the least recently used .spv files of `dir` until the rest take at most `keepBytes`.
/// A missing or unreadable folder is no error.
SpirvCachePrune pruneSpirvCache(const std::filesystem::path& dir, std::uint64_t keepBytes);

/// Marks a cache file as just used (its mtime: atime is not kept on most mounts); nothing if it
/// is gone.
void touchSpirvCacheFile(const std::filesystem::path& path);

}  // namespace wrinkle
