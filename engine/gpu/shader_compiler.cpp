#include "gpu/shader_compiler.h"

#include "core/enum_names.h"
#include "core/install_dirs.h"
#include "gpu/spirv_disk_cache.h"

#include <glslang/Public/ResourceLimits.h>
#include <glslang/Public/ShaderLang.h>
#include <glslang/SPIRV/GlslangToSpv.h>
#include <glslang/build_info.h>

#include <climits>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <mutex>
#include <optional>
#include <random>
#include <regex>
#include <set>
#include <sstream>
#include <type_traits>

#ifndef WRINKLE_SOURCE_SHADER_DIR
#define WRINKLE_SOURCE_SHADER_DIR ""  // no build-time folder: $WRINKLE_SHADER_DIR or an install
#endif

namespace wrinkle {
namespace {

namespace fs = std::filesystem;

constexpr std::uint32_t kSpirvMagic = 0x07230203;
constexpr std::size_t kSpirvHeaderWords = 5;
// Bump when the key recipe or the compile settings change, so stale disk caches miss.
constexpr std::string_view kCacheFormat = "wrinkle-spirv-cache-1";
// An include cycle shows up as ever deeper nesting; the cap turns it into an error, not a hang.
constexpr std::size_t kMaxIncludeDepth = 32;

static_assert(std::is_same_v<unsigned int, std::uint32_t>,
              "glslang emits std::vector<unsigned int>; we hand it out as uint32_t");

// FNV-1a, 64 bit. Every field is length-prefixed so ("ab","c") and ("a","bc") differ.
class Hasher {
 public:
  void bytes(const void* data, std::size_t size) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < size; ++i) {
      hash_ = (hash_ ^ p[i]) * 0x100000001b3ull;
    }
  }
  void number(std::uint64_t v) { bytes(&v, sizeof v); }
  void text(std::string_view s) {
    number(s.size());
    bytes(s.data(), s.size());
  }
  std::uint64_t value() const { return hash_; }

 private:
  std::uint64_t hash_ = 0xcbf29ce484222325ull;
};

std::optional<std::string> readText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) return std::nullopt;
  return std::move(s).str();
}

bool isRegularFile(const fs::path& p) {
  std::error_code ec;  // the error_code overload: a permission problem is "not found", not a throw
  return fs::is_regular_file(p, ec);
}

// The include search shared by the cache key (text level) and by glslang's includer, so both
// always agree on which file an `#include` means.
struct IncludeSearch {
  std::vector<fs::path> dirs;
  IncludeMap aliases;  // names served by given files, before any folder

  std::optional<fs::path> alias(std::string_view header) const {
    auto it = aliases.find(std::string(header));
    if (it == aliases.end()) return std::nullopt;
    return it->second.lexically_normal();
  }

  static fs::path localCandidate(std::string_view header, std::string_view includer) {
    return (fs::path(includer).parent_path() / header).lexically_normal();
  }
  std::optional<fs::path> findInDirs(std::string_view header) const {
    for (const fs::path& dir : dirs) {
      fs::path candidate = (dir / header).lexically_normal();
      if (isRegularFile(candidate)) return candidate;
    }
    return std::nullopt;
  }
  std::optional<fs::path> find(std::string_view header, std::string_view includer,
                               bool local) const {
    if (std::optional<fs::path> mapped = alias(header)) return mapped;
    if (local) {
      fs::path candidate = localCandidate(header, includer);
      if (isRegularFile(candidate)) return candidate;
    }
    return findInDirs(header);
  }
};

IncludeSearch makeSearch(const ShaderCompilerOptions& options, const IncludeMap& includes) {
  IncludeSearch search{.aliases = includes};
  for (const fs::path& dir : options.includeDirs) {
    if (!dir.empty()) search.dirs.push_back(dir);
  }
  // The project's shared include files live in shaders/include/ (beside wrinkle_shared.h, which C++
  // reads too); shaders/ itself comes first so a variant can include a sibling source.
  if (fs::path fallback = defaultShaderDir(); !fallback.empty()) {
    search.dirs.push_back(fallback);
    search.dirs.push_back(fallback / "include");
  }
  return search;
}

// Recognises `#include "name"` (local = true) and `#include <name>` at the start of a line.
std::optional<std::pair<std::string, bool>> parseInclude(std::string_view line) {
  static const std::regex kInclude(R"(^\s*#\s*include\s*(?:"([^"]+)\"|<([^>]+)>))");
  std::match_results<std::string_view::const_iterator> m;
  if (!std::regex_search(line.begin(), line.end(), m, kInclude)) return std::nullopt;
  if (m[1].matched) return std::pair{m[1].str(), true};
  return std::pair{m[2].str(), false};
}

// Hashes `text` with its includes expanded in place, without glslang. Each resolved file is hashed
// once: its content and resolved path are then fully in the key, and an include cycle (or a file
// behind an include guard) cannot recurse forever. A missing include hashes as a marker; glslang
// reports it later, since errors are never cached.
void hashExpanded(Hasher& h, std::string_view text, const std::string& fileName,
                  const IncludeSearch& search, std::set<std::string>& visited) {
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(start, end - start);
    h.text(line);
    if (line.find("include") != std::string_view::npos) {
      if (auto inc = parseInclude(line)) {
        std::optional<fs::path> found = search.find(inc->first, fileName, inc->second);
        std::optional<std::string> content = found ? readText(*found) : std::nullopt;
        if (!content) {
          h.text("<missing>");
        } else if (std::string resolved = found->generic_string();
                   visited.insert(resolved).second) {
          h.text(resolved);
          hashExpanded(h, *content, resolved, search, visited);
        } else {
          h.text("<again> " + resolved);
        }
      }
    }
    start = end + 1;
  }
}

// Feeds glslang the files behind `#include`. glslang asks includeLocal first for "" includes, then
// includeSystem if that failed, and only includeSystem for <> includes; only the last failure's
// text reaches the info log, so includeSystem reports everything that was tried.
class FileIncluder : public glslang::TShader::Includer {
 public:
  explicit FileIncluder(const IncludeSearch& search) : search_(search) {}

  IncludeResult* includeLocal(const char* header, const char* includer, size_t depth) override {
    if (depth > kMaxIncludeDepth) return nullptr;  // includeSystem says why
    if (std::optional<fs::path> mapped = search_.alias(header)) return load(*mapped);
    fs::path candidate = IncludeSearch::localCandidate(header, includer);
    if (isRegularFile(candidate)) return load(candidate);
    localMiss_ = {header, candidate.generic_string()};
    return nullptr;
  }

  IncludeResult* includeSystem(const char* header, const char* /*includer*/,
                               size_t depth) override {
    if (depth > kMaxIncludeDepth) {
      return fail("include nesting deeper than " + std::to_string(kMaxIncludeDepth) +
                  " (an include cycle?)");
    }
    if (std::optional<fs::path> mapped = search_.alias(header)) return load(*mapped);
    if (std::optional<fs::path> found = search_.findInDirs(header)) return load(*found);
    std::string tried;
    if (localMiss_.first == header) tried = localMiss_.second;
    for (const fs::path& dir : search_.dirs) {
      tried += (tried.empty() ? "" : ", ") + (dir / header).lexically_normal().generic_string();
    }
    return fail("cannot find \"" + std::string(header) + "\" (tried " + tried + ")");
  }

  void releaseInclude(IncludeResult* result) override {
    if (result != nullptr) delete static_cast<Owned*>(result->userData);
  }

 private:
  // IncludeResult only points at its strings; this keeps them alive until glslang releases it.
  struct Owned {
    Owned(std::string n, std::string t)
        : name(std::move(n)), text(std::move(t)), result(name, text.data(), text.size(), this) {}
    std::string name;  // empty on failure, which is how glslang tells failure from success
    std::string text;  // the file's content, or the failure's explanation
    IncludeResult result;
  };

  IncludeResult* load(const fs::path& path) {
    std::optional<std::string> text = readText(path);
    if (!text) return fail("cannot read \"" + path.generic_string() + "\"");
    // The resolved path becomes the file name glslang puts in diagnostics for lines inside it
    // (via the `#line N "name"` it wraps around included text), and the next includer name.
    return &(new Owned(path.generic_string(), std::move(*text)))->result;
  }
  IncludeResult* fail(std::string why) { return &(new Owned("", std::move(why)))->result; }

  const IncludeSearch& search_;
  std::pair<std::string, std::string> localMiss_;  // header name, local path tried
};

// glslang writes "ERROR: file:line: 'token' : message" lines; keep them as "file:line: 'token' :
// message". Errors without a location (the linker's) get the main file's name in front.
std::string formatLog(const char* log, const std::string& mainName) {
  static const std::regex kLocated(R"(^.+:\d+: )");
  static const std::regex kSummary(R"(^\d+ compilation errors)");
  std::istringstream in(log != nullptr ? log : "");
  std::string out;
  bool inError = false;
  for (std::string line; std::getline(in, line);) {
    while (!line.empty() && (line.back() == ' ' || line.back() == '\r')) line.pop_back();
    // The linker puts what an error is about on the next, indented line ("No function definition
    // (body) found:" then "    height(vf2;"): it belongs to the error.
    if (inError && !line.empty() && (line[0] == ' ' || line[0] == '\t')) {
      out += ' ';
      out.append(line, line.find_first_not_of(" \t"), std::string::npos);
      continue;
    }
    inError = false;
    if (line.rfind("ERROR: ", 0) != 0) continue;  // warnings and blank lines
    line.erase(0, 7);
    if (std::regex_search(line, kSummary)) continue;  // "N compilation errors.  No code..."
    if (!std::regex_search(line, kLocated)) line = mainName + ": " + line;
    out += (out.empty() ? "" : "\n") + line;
    inError = true;
  }
  if (out.empty()) out = mainName + ": glslang failed without a message: " + (log ? log : "");
  return out;
}

bool looksLikeSpirv(const std::vector<std::uint32_t>& words) {
  return words.size() >= kSpirvHeaderWords && words[0] == kSpirvMagic;
}

EShLanguage toGlslang(ShaderStage stage) {
  switch (stage) {
    case ShaderStage::Vertex:
      return EShLangVertex;
    case ShaderStage::TessControl:
      return EShLangTessControl;
    case ShaderStage::TessEvaluation:
      return EShLangTessEvaluation;
    case ShaderStage::Geometry:
      return EShLangGeometry;
    case ShaderStage::Fragment:
      return EShLangFragment;
    case ShaderStage::Compute:
      return EShLangCompute;
  }
  return EShLangFragment;
}

// A define must stay one preprocessor line, or it would shift or break the user's code.
std::optional<std::string> checkDefines(const std::vector<ShaderDefine>& defines) {
  static const std::regex kIdentifier("^[A-Za-z_][A-Za-z0-9_]*$");
  for (const ShaderDefine& d : defines) {
    if (!std::regex_match(d.name, kIdentifier)) {
      return "define name \"" + d.name + "\" is not an identifier";
    }
    if (d.value.find_first_of("\r\n") != std::string::npos) {
      return "define " + d.name + " has a line break in its value";
    }
  }
  return std::nullopt;
}

// glslang start-up costs 130-190 ms and is process-global; pay it only when a compile is due.
// FinalizeProcess is never called: another ShaderCompiler may still be compiling.
void ensureGlslangProcess() {
  static std::once_flag once;
  std::call_once(once, [] { glslang::InitializeProcess(); });
}

Result<std::vector<std::uint32_t>> runGlslang(std::string_view source, const std::string& name,
                                              ShaderStage stage,
                                              const std::vector<ShaderDefine>& defines,
                                              const IncludeSearch& search, bool debugInfo) {
  if (source.size() > static_cast<std::size_t>(INT_MAX)) return Error{name + ": file too large"};
  ensureGlslangProcess();

  // The preamble is a separate string to glslang: the user's file keeps its own line numbers,
  // and `#version` may stay on the file's first line. Enabling the include extension here lets
  // shaders use #include without asking for it.
  std::string preamble = "#extension GL_GOOGLE_include_directive : require\n";
  for (const ShaderDefine& d : defines) {
    preamble += "#define " + d.name + (d.value.empty() ? "" : " " + d.value) + "\n";
  }

  const EShLanguage lang = toGlslang(stage);
  glslang::TShader shader(lang);  // declared before the program: the program must die first
  const char* text = source.data();
  const int length = static_cast<int>(source.size());
  const char* fileName = name.c_str();
  shader.setStringsWithLengthsAndNames(&text, &length, &fileName, 1);
  shader.setPreamble(preamble.c_str());
  shader.setEnvInput(glslang::EShSourceGlsl, lang, glslang::EShClientVulkan, 100);
  shader.setEnvClient(glslang::EShClientVulkan, glslang::EShTargetVulkan_1_3);
  shader.setEnvTarget(glslang::EShTargetSpv, glslang::EShTargetSpv_1_6);
  // Without EShMsgCascadingErrors glslang "stops" at the first error by ending only the current
  // input: inside an include, parsing resumes in the including file and reports bogus syntax
  // errors there. With it, glslang recovers (dummy symbols) and reports every real error.
  int messageBits = EShMsgSpvRules | EShMsgVulkanRules | EShMsgCascadingErrors;
  if (debugInfo) messageBits |= EShMsgDebugInfo;
  const auto messages = static_cast<EShMessages>(messageBits);
  if (debugInfo) shader.setDebugInfo(true);

  FileIncluder includer(search);
  if (!shader.parse(GetDefaultResources(), 460, false, messages, includer)) {
    return Error{formatLog(shader.getInfoLog(), name)};
  }
  glslang::TProgram program;
  program.addShader(&shader);
  if (!program.link(messages)) return Error{formatLog(program.getInfoLog(), name)};

  glslang::SpvOptions spvOptions;
  spvOptions.generateDebugInfo = debugInfo;
  spv::SpvBuildLogger logger;
  std::vector<std::uint32_t> spirv;
  glslang::GlslangToSpv(*program.getIntermediate(lang), spirv, &logger, &spvOptions);
  if (!looksLikeSpirv(spirv)) {
    return Error{name + ": glslang produced no valid SPIR-V. " + logger.getAllMessages()};
  }
  return spirv;
}

std::string hex16(std::uint64_t v) {
  static constexpr char kDigits[] = "0123456789abcdef";
  std::string s(16, '0');
  for (int i = 15; i >= 0; --i, v >>= 4) s[static_cast<std::size_t>(i)] = kDigits[v & 0xf];
  return s;
}

// A cache file that is short, truncated or not SPIR-V (a crash mid-write by an older build, a
// disk error) reads as a miss, and the recompile overwrites it.
std::optional<std::vector<std::uint32_t>> readCacheFile(const fs::path& path) {
  std::optional<std::string> bytes = readText(path);
  if (!bytes || bytes->size() % 4 != 0) return std::nullopt;
  std::vector<std::uint32_t> words(bytes->size() / 4);
  if (!words.empty()) std::memcpy(words.data(), bytes->data(), bytes->size());
  if (!looksLikeSpirv(words)) return std::nullopt;
  return words;
}

// Best effort: a cache that cannot be written only costs a recompile next time. The temp file
// plus rename means another process never reads a half-written file.
void writeCacheFile(const fs::path& dir, const fs::path& path,
                    const std::vector<std::uint32_t>& words) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  std::random_device random;
  fs::path temp = path;
  temp += ".tmp-" + hex16((std::uint64_t{random()} << 32) ^ random());
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(words.data()),
              static_cast<std::streamsize>(words.size() * sizeof(std::uint32_t)));
    if (!out) {
      out.close();
      fs::remove(temp, ec);
      return;
    }
  }
  fs::rename(temp, path, ec);
  if (ec) fs::remove(temp, ec);
}

}  // namespace

const char* shaderStageName(ShaderStage stage) {
  static constexpr std::pair<ShaderStage, const char*> kNames[] = {
      {ShaderStage::Vertex, "vertex"},     {ShaderStage::TessControl, "tess_control"},
      {ShaderStage::TessEvaluation, "tess_evaluation"}, {ShaderStage::Geometry, "geometry"},
      {ShaderStage::Fragment, "fragment"}, {ShaderStage::Compute, "compute"}};
  return enumName<ShaderStage>(kNames, stage);
}

std::filesystem::path defaultShaderDir() {
  if (const char* env = std::getenv("WRINKLE_SHADER_DIR"); env != nullptr && *env != '\0') {
    return env;
  }
  if (fs::path installed = installedShaderDir(); !installed.empty()) return installed;
  return WRINKLE_SOURCE_SHADER_DIR;
}

ShaderCompiler::ShaderCompiler(ShaderCompilerOptions options) : options_(std::move(options)) {
  if (!options_.diskCacheDir.empty()) pruneDiskCache();
}

void ShaderCompiler::pruneDiskCache() {
  // Down to 3/4 of the bound, and again after each quarter of it written: never above it.
  const std::uint64_t keep = options_.diskCacheBytes / 4 * 3;
  stats_.diskEvictions += pruneSpirvCache(options_.diskCacheDir, keep).filesRemoved;
  diskWrittenSincePrune_ = 0;
}
ShaderCompiler::~ShaderCompiler() = default;

const std::vector<std::uint32_t>* ShaderCompiler::recall(std::uint64_t key) {
  auto it = memoryCache_.find(key);
  if (it == memoryCache_.end()) return nullptr;
  uses_.splice(uses_.begin(), uses_, it->second.use);
  return &it->second.spirv;
}

void ShaderCompiler::remember(std::uint64_t key, const std::vector<std::uint32_t>& spirv) {
  const std::size_t bytes = spirv.size() * sizeof(std::uint32_t);
  if (bytes > options_.memoryCacheBytes || memoryCache_.count(key) != 0) return;
  while (memoryBytes_ + bytes > options_.memoryCacheBytes) {
    auto oldest = memoryCache_.find(uses_.back());
    memoryBytes_ -= oldest->second.spirv.size() * sizeof(std::uint32_t);
    memoryCache_.erase(oldest);
    uses_.pop_back();
    ++stats_.memoryEvictions;
  }
  uses_.push_front(key);
  memoryCache_.emplace(key, MemoryEntry{spirv, uses_.begin()});
  memoryBytes_ += bytes;
}

Result<CompiledShader> ShaderCompiler::compileFile(const std::filesystem::path& path,
                                                   ShaderStage stage,
                                                   const std::vector<ShaderDefine>& defines,
                                                   const IncludeMap& includes) {
  std::optional<std::string> source = readText(path);
  if (!source) {
    return Error{path.string() + ": cannot open shader file (missing or unreadable)"};
  }
  return compileSource(*source, path.string(), stage, defines, includes);
}

Result<CompiledShader> ShaderCompiler::compileSource(std::string_view source,
                                                     const std::string& name, ShaderStage stage,
                                                     const std::vector<ShaderDefine>& defines,
                                                     const IncludeMap& includes) {
  const std::string fileName = name.empty() ? "<source>" : name;
  if (std::optional<std::string> bad = checkDefines(defines)) return Error{fileName + ": " + *bad};
  const IncludeSearch search = makeSearch(options_, includes);

  Hasher h;
  h.text(kCacheFormat);
  h.number(GLSLANG_VERSION_MAJOR * 10000 + GLSLANG_VERSION_MINOR * 100 + GLSLANG_VERSION_PATCH);
  h.number(static_cast<std::uint64_t>(stage));
  h.number(options_.debugInfo ? 1 : 0);
  // The file name reaches the SPIR-V only as debug info (OpSource); else the same text under
  // another name may share the entry.
  if (options_.debugInfo) h.text(fileName);
  h.number(defines.size());
  for (const ShaderDefine& d : defines) {
    h.text(d.name);
    h.text(d.value);
  }
  std::set<std::string> visited;
  hashExpanded(h, source, fileName, search, visited);
  const std::uint64_t key = h.value();

  if (const std::vector<std::uint32_t>* spirv = recall(key)) {
    ++stats_.memoryHits;
    return CompiledShader{.spirv = *spirv, .key = key, .fromCache = true};
  }
  const fs::path cacheFile =
      options_.diskCacheDir.empty() ? fs::path() : options_.diskCacheDir / (hex16(key) + ".spv");
  if (!cacheFile.empty()) {
    if (std::optional<std::vector<std::uint32_t>> words = readCacheFile(cacheFile)) {
      ++stats_.diskHits;
      touchSpirvCacheFile(cacheFile);  // recently used: pruned last
      remember(key, *words);
      return CompiledShader{.spirv = std::move(*words), .key = key, .fromCache = true};
    }
  }

  ++stats_.glslangCompiles;  // counted whether or not it succeeds: it says glslang ran
  Result<std::vector<std::uint32_t>> spirv =
      runGlslang(source, fileName, stage, defines, search, options_.debugInfo);
  if (!spirv) return spirv.error();  // errors are not cached: the fix is usually seconds away
  remember(key, spirv.value());
  if (!cacheFile.empty()) {
    writeCacheFile(options_.diskCacheDir, cacheFile, spirv.value());
    diskWrittenSincePrune_ += spirv->size() * sizeof(std::uint32_t);
    if (diskWrittenSincePrune_ >= options_.diskCacheBytes / 4) pruneDiskCache();
  }
  return CompiledShader{.spirv = std::move(spirv).value(), .key = key, .fromCache = false};
}

}  // namespace wrinkle
