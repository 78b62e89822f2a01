// Run-time GLSL 4.60 -> SPIR-V (Vulkan 1.3) with glslang.
//
// - `#include "x.glsl"` resolves relative to the including file, then against each include
//   folder in order (the caller's folders first, then shaders/ and shaders/include/).
// - Defines are injected per variant as `#define NAME VALUE` after the `#version` line.
// - Errors come back as values: "shaders/lighting.glsl:42: 'x' : undeclared identifier", with the
//   file name of the original (included) file and its line, never an abort.
// - SPIR-V is cached by a hash of the include-expanded source text, the defines, the stage and the
//   options, in memory and (when a folder is given) on disk. The key is computed without glslang,
//   so a warm cache never starts glslang at all. The memory cache holds at most
//   ShaderCompilerOptions::memoryCacheBytes of SPIR-V and forgets the least recently used first
//   (a long session that edits its shaders makes a new key per edit). The disk cache is kept within
//   ShaderCompilerOptions::diskCacheBytes the same way (gpu/spirv_disk_cache.h): pruned when the
//   compiler is made and after every quarter of that written, least recently used first.
#pragma once

#include <cstdint>
#include <filesystem>
#include <list>
#include <map>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "core/error.h"

namespace wrinkle {

enum class ShaderStage { Vertex, TessControl, TessEvaluation, Geometry, Fragment, Compute };

const char* shaderStageName(ShaderStage stage);

struct ShaderDefine {
  std::string name;
  std::string value;  // empty: `#define NAME`
};

/// Include names served by given files, per compile: `#include "NAME"` reads the file mapped to
/// NAME (before any folder is searched), and diagnostics inside it name that file. The engine
/// uses it for a height written as a GLSL function in a file of the user's
/// (HeightFunction::Shader: "wrinkle_height_shader.glsl").
using IncludeMap = std::map<std::string, std::filesystem::path>;

struct CompiledShader {
  std::vector<std::uint32_t> spirv;
  std::uint64_t key = 0;   // cache key (hash of expanded source + defines + stage + options)
  bool fromCache = false;  // true when served from memory or disk without calling glslang
};

struct ShaderCompilerOptions {
  std::vector<std::filesystem::path> includeDirs;  // searched in order after the including file's folder
  std::filesystem::path diskCacheDir;              // empty: memory cache only
  bool debugInfo = false;                          // emit OpLine/OpSource for debuggers
  // SPIR-V kept in memory, least recently used forgotten first (a forgotten entry is read from
  // disk again, or recompiled). The default is far above every variant of a batch.
  std::size_t memoryCacheBytes = std::size_t(64) << 20;
  // SPIR-V kept in diskCacheDir, by every process that uses it; the least recently used files
  // go first. One version of the playground's whole ladder takes ~150 KB, all the engine's
  // variants together far less than this.
  std::uint64_t diskCacheBytes = std::uint64_t(128) << 20;
};

struct ShaderCompilerStats {
  int glslangCompiles = 0;  // times glslang was actually run
  int memoryHits = 0;
  int diskHits = 0;
  int memoryEvictions = 0;  // entries forgotten to stay within memoryCacheBytes
  int diskEvictions = 0;    // files this compiler removed to keep diskCacheDir within diskCacheBytes
};

class ShaderCompiler {
 public:
  explicit ShaderCompiler(ShaderCompilerOptions options);
  ~ShaderCompiler();
  ShaderCompiler(const ShaderCompiler&) = delete;
  ShaderCompiler& operator=(const ShaderCompiler&) = delete;

  /// Compiles the file at `path`; diagnostics name `path` (as given) and included files.
  Result<CompiledShader> compileFile(const std::filesystem::path& path, ShaderStage stage,
                                     const std::vector<ShaderDefine>& defines = {},
                                     const IncludeMap& includes = {});

  /// Compiles `source`; `name` is the file name used in diagnostics and as the folder base for
  /// relative includes (its parent folder).
  Result<CompiledShader> compileSource(std::string_view source, const std::string& name,
                                       ShaderStage stage,
                                       const std::vector<ShaderDefine>& defines = {},
                                       const IncludeMap& includes = {});

  const ShaderCompilerStats& stats() const { return stats_; }
  const ShaderCompilerOptions& options() const { return options_; }
  /// Bytes of SPIR-V in the memory cache now (at most options().memoryCacheBytes).
  std::size_t memoryCacheBytes() const { return memoryBytes_; }

 private:
  struct MemoryEntry {
    std::vector<std::uint32_t> spirv;
    std::list<std::uint64_t>::iterator use;  // its place in uses_
  };
  const std::vector<std::uint32_t>* recall(std::uint64_t key);
  void remember(std::uint64_t key, const std::vector<std::uint32_t>& spirv);
  void pruneDiskCache();

  ShaderCompilerOptions options_;
  ShaderCompilerStats stats_;
  std::unordered_map<std::uint64_t, MemoryEntry> memoryCache_;
  std::list<std::uint64_t> uses_;  // keys of memoryCache_, most recently used first
  std::size_t memoryBytes_ = 0;
  std::uint64_t diskWrittenSincePrune_ = 0;  // bytes written to diskCacheDir since the last prune
};

/// The folder holding the project's GLSL sources: $WRINKLE_SHADER_DIR if set, else an installed
/// wrinkle's <prefix>/share/wrinkle/shaders (core/install_dirs.h), else the source tree's shaders/
/// compiled in at build time.
std::filesystem::path defaultShaderDir();

}  // namespace wrinkle
