// The on-disk SPIR-V cache stays within its bound, least recently used first, beside other
// processes that use the same folder (gpu/spirv_disk_cache.h).
#include "gpu/spirv_disk_cache.h"

#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "gpu/shader_compiler.h"
#include "temp_dir.h"

namespace wrinkle {
namespace {

namespace fs = std::filesystem;
using wrinkle::test::TempDir;
using Clock = fs::file_time_type::clock;

// A cache file of `bytes` bytes last used `age` ago (the pruning reads only sizes and mtimes).
void makeFile(const fs::path& path, std::size_t bytes, std::chrono::seconds age) {
  std::ofstream(path, std::ios::binary) << std::string(bytes, 'x');
  fs::last_write_time(path, Clock::now() - age);
}

// PREFIX + N + ".spv", appended piece by piece (GCC 12 warns, wrongly, on "literal" + string).
std::string spvName(std::string prefix, int n) {
  prefix += std::to_string(n);
  prefix += ".spv";
  return prefix;
}

std::set<std::string> namesIn(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
  return names;
}

std::uint64_t spvBytesIn(const fs::path& dir) {
  std::uint64_t bytes = 0;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".spv") bytes += e.file_size();
  return bytes;
}

std::string constantShader(int i) {
  return "#version 460\nlayout(location = 0) out vec4 o;\nvoid main() { o = vec4(" +
         std::to_string(i) + ".0); }\n";
}

TEST(SpirvDiskCache, PruneRemovesTheLeastRecentlyUsedFirst) {
  TempDir dir;
  for (int i = 0; i < 10; ++i)  // f0 the most recently used, f9 the least
    makeFile(dir.path() / spvName("f", i), 1000, std::chrono::seconds(10 + i));
  makeFile(dir.path() / "notes.txt", 50000, std::chrono::hours(100));  // not the cache's

  SpirvCachePrune within = pruneSpirvCache(dir.path(), 10000);
  EXPECT_EQ(within.filesRemoved, 0);  // at the bound: nothing to do
  EXPECT_EQ(namesIn(dir.path()).size(), 11u);

  // Down to 4500: the six used longest ago go, the other four take 4000.
  SpirvCachePrune over = pruneSpirvCache(dir.path(), 4500);
  EXPECT_EQ(over.bytesBefore, 10000u);
  EXPECT_EQ(over.bytesAfter, 4000u);
  EXPECT_EQ(over.filesRemoved, 6);
  EXPECT_EQ(namesIn(dir.path()),
            (std::set<std::string>{"f0.spv", "f1.spv", "f2.spv", "f3.spv", "notes.txt"}));
}

TEST(SpirvDiskCache, StaleTemporariesGoAndYoungOnesStay) {
  TempDir dir;
  makeFile(dir.path() / "a.spv.tmp-0123456789abcdef", 100,
           std::chrono::hours(2));  // a dead writer's
  makeFile(dir.path() / "b.spv.tmp-fedcba9876543210", 100,
           std::chrono::seconds(1));  // being written
  pruneSpirvCache(dir.path(), 1 << 20);
  EXPECT_EQ(namesIn(dir.path()), (std::set<std::string>{"b.spv.tmp-fedcba9876543210"}));
}

TEST(SpirvDiskCache, MissingFolderIsNoError) {
  TempDir dir;
  SpirvCachePrune r = pruneSpirvCache(dir.path() / "never-made", 1);
  EXPECT_EQ(r.bytesBefore, 0u);
  EXPECT_EQ(r.filesRemoved, 0);
}

// The compiler prunes when it starts: a folder left over the bound by earlier runs shrinks.
TEST(SpirvDiskCache, CompilerPrunesTheFolderWhenItStarts) {
  TempDir dir;
  for (int i = 0; i < 20; ++i)
    makeFile(dir.path() / spvName("old", i), 1000, std::chrono::seconds(60 + i));
  ShaderCompilerOptions options;
  options.diskCacheDir = dir.path();
  options.diskCacheBytes = 8000;  // pruned to 3/4 of it
  ShaderCompiler compiler(options);
  EXPECT_EQ(spvBytesIn(dir.path()), 6000u);
  EXPECT_EQ(compiler.stats().diskEvictions, 14);
  EXPECT_TRUE(fs::exists(dir.path() / "old0.spv"));  // the most recently used stay
  EXPECT_FALSE(fs::exists(dir.path() / "old19.spv"));
}

// A long session of edits (a new key each) never takes more than the bound, and a hit keeps
// its file: served from disk, it is the most recently used.
TEST(SpirvDiskCache, CompilerKeepsTheFolderWithinItsBoundAndKeepsWhatItUses) {
  TempDir dir;
  ShaderCompilerOptions options;
  options.diskCacheDir = dir.path();
  options.memoryCacheBytes = 0;  // every hit from disk
  {
    ShaderCompiler probe(options);
    ASSERT_TRUE(probe.compileSource(constantShader(0), "c.frag", ShaderStage::Fragment).ok());
  }
  const std::uint64_t one = spvBytesIn(dir.path());  // every variant has the same size
  ASSERT_GT(one, 0u);
  options.diskCacheBytes = 8 * one;
  ShaderCompiler compiler(options);
  for (int i = 1; i < 40; ++i) {
    // The first shader is used again before every new one, so it is never the oldest.
    auto again = compiler.compileSource(constantShader(0), "c.frag", ShaderStage::Fragment);
    ASSERT_TRUE(again.ok() && again->fromCache) << i;
    ASSERT_TRUE(compiler.compileSource(constantShader(i), "c.frag", ShaderStage::Fragment).ok());
    ASSERT_LE(spvBytesIn(dir.path()), options.diskCacheBytes) << "after " << i << " edits";
  }
  EXPECT_GT(compiler.stats().diskEvictions, 0);
  EXPECT_EQ(compiler.stats().diskHits, 39);
}

// Other processes prune and remove the same files at the same time: a file that vanishes is
// skipped by the pruning and is a plain miss (a recompile) for a reader.
TEST(SpirvDiskCache, FilesVanishingUnderItAreSkippedOrMissed) {
  TempDir dir;
  for (int round = 0; round < 5; ++round) {
    for (int i = 0; i < 400; ++i)
      makeFile(dir.path() / spvName(std::to_string(round) + "-", i), 100, std::chrono::seconds(i));
    std::vector<std::thread> others;
    for (int t = 0; t < 3; ++t)
      others.emplace_back([&, t] { pruneSpirvCache(dir.path(), 4000 - 1000 * t); });
    others.emplace_back([&] {
      for (int i = 0; i < 400; i += 2)
        fs::remove(dir.path() / spvName(std::to_string(round) + "-", i));
    });
    for (std::thread& t : others) t.join();
    EXPECT_LE(spvBytesIn(dir.path()), 2000u) << "round " << round;
  }

  ShaderCompilerOptions options;
  options.diskCacheDir = dir.path() / "shared";
  options.memoryCacheBytes = 0;
  ShaderCompiler first(options), second(options);
  auto compiled = first.compileSource(constantShader(7), "c.frag", ShaderStage::Fragment);
  ASSERT_TRUE(compiled.ok());
  for (const auto& e : fs::directory_iterator(options.diskCacheDir)) fs::remove(e.path());
  auto again = second.compileSource(constantShader(7), "c.frag", ShaderStage::Fragment);
  ASSERT_TRUE(again.ok()) << again.error().message;
  EXPECT_EQ(again->spirv, compiled->spirv);
  EXPECT_EQ(second.stats().diskHits, 0);
  EXPECT_EQ(second.stats().glslangCompiles, 1);
}

}  // namespace
}  // namespace wrinkle
