#include "gpu/shader_compiler.h"

#include <gtest/gtest.h>

#include "temp_dir.h"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <string>

namespace wrinkle {
namespace {

namespace fs = std::filesystem;

constexpr std::uint32_t kSpirvMagic = 0x07230203;

fs::path shaderData(const std::string& name) {
  return fs::path(WRINKLE_TEST_DATA_DIR) / "shaders" / name;
}

void writeFile(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  ASSERT_TRUE(out.good()) << path;
}

using wrinkle::test::TempDir;

// Built field by field: GCC 12's -Wmissing-field-initializers flags designated initializers
// that leave members out, even ones with default member initializers.
ShaderCompilerOptions withDiskCache(const fs::path& dir) {
  ShaderCompilerOptions options;
  options.diskCacheDir = dir;
  return options;
}

std::vector<fs::path> spvFilesIn(const fs::path& dir) {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() == ".spv") files.push_back(entry.path());
  }
  return files;
}

TEST(ShaderCompiler, GoodVertexAndFragmentCompileToSpirv) {
  ShaderCompiler compiler({});
  for (auto [file, stage] : {std::pair{"good.vert", ShaderStage::Vertex},
                             std::pair{"good.frag", ShaderStage::Fragment}}) {
    Result<CompiledShader> shader = compiler.compileFile(shaderData(file), stage);
    ASSERT_TRUE(shader.ok()) << shader.error().message;
    ASSERT_GE(shader->spirv.size(), 5u) << file;
    EXPECT_EQ(shader->spirv[0], kSpirvMagic) << file;
    EXPECT_FALSE(shader->fromCache) << file;
  }
  EXPECT_EQ(compiler.stats().glslangCompiles, 2);
}

TEST(ShaderCompiler, BrokenShaderReportsFileLineAndMessage) {
  ShaderCompiler compiler({});
  Result<CompiledShader> shader =
      compiler.compileFile(shaderData("broken.frag"), ShaderStage::Fragment);
  ASSERT_FALSE(shader.ok());
  const std::string& msg = shader.error().message;
  EXPECT_NE(msg.find("broken.frag:7: 'notDeclaredAnywhere' : undeclared identifier"),
            std::string::npos)
      << msg;
  EXPECT_EQ(msg.find("ERROR:"), std::string::npos) << msg;              // glslang's prefix
  EXPECT_EQ(msg.find("compilation errors"), std::string::npos) << msg;  // glslang's summary
}

TEST(ShaderCompiler, LinkErrorNamesTheFunctionItIsAbout) {
  // glslang's linker puts the function on the line after the error; the message keeps it.
  ShaderCompiler compiler({});
  Result<CompiledShader> shader = compiler.compileSource(
      "#version 460\nfloat helper(vec2 uv);\nlayout(location = 0) out vec4 o;\n"
      "void main() { o = vec4(helper(vec2(0.5))); }\n",
      "prototype_only.frag", ShaderStage::Fragment);
  ASSERT_FALSE(shader.ok());
  const std::string& msg = shader.error().message;
  EXPECT_NE(msg.find("prototype_only.frag: Linking fragment stage: No function definition (body) "
                     "found: helper(vf2;"),
            std::string::npos)
      << msg;
  EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;  // one error, one line
}

TEST(ShaderCompiler, InjectedDefinesKeepOriginalLineNumbers) {
  ShaderCompiler compiler({});
  Result<CompiledShader> shader = compiler.compileFile(
      shaderData("broken.frag"), ShaderStage::Fragment, {{"ALPHA", "1"}, {"BETA", ""}});
  ASSERT_FALSE(shader.ok());
  EXPECT_NE(shader.error().message.find("broken.frag:7:"), std::string::npos)
      << shader.error().message;
}

TEST(ShaderCompiler, ErrorInsideIncludeNamesTheIncludedFile) {
  ShaderCompiler compiler({});
  Result<CompiledShader> shader =
      compiler.compileFile(shaderData("uses_broken_include.frag"), ShaderStage::Fragment);
  ASSERT_FALSE(shader.ok());
  const std::string& msg = shader.error().message;
  EXPECT_NE(msg.find("sub/broken_helper.glsl:4: 'undeclaredInHelper' : undeclared identifier"),
            std::string::npos)
      << msg;
  // glslang's stop-at-first-error mode resumes in the includer and invents syntax errors there.
  EXPECT_EQ(msg.find("uses_broken_include.frag"), std::string::npos) << msg;
}

TEST(ShaderCompiler, AllErrorsAreReportedOnePerLine) {
  ShaderCompiler compiler({});
  Result<CompiledShader> shader =
      compiler.compileFile(shaderData("two_errors.frag"), ShaderStage::Fragment);
  ASSERT_FALSE(shader.ok());
  const std::string& msg = shader.error().message;
  const std::size_t first =
      msg.find("two_errors.frag:6: 'firstUndeclared' : undeclared identifier");
  const std::size_t second =
      msg.find(shaderData("two_errors.frag").string() + ":8: 'secondUndeclared'");
  ASSERT_NE(first, std::string::npos) << msg;
  ASSERT_NE(second, std::string::npos) << msg;
  EXPECT_LT(first, second) << msg;
  EXPECT_EQ(msg[second - 1], '\n') << msg;  // each error starts its own line
}

TEST(ShaderCompiler, IncludeFromSubfolderResolvesRelativeToIncludingFile) {
  ShaderCompiler compiler({});
  Result<CompiledShader> shader =
      compiler.compileFile(shaderData("uses_sub.frag"), ShaderStage::Fragment);
  ASSERT_TRUE(shader.ok()) << shader.error().message;
  EXPECT_EQ(shader->spirv[0], kSpirvMagic);
}

TEST(ShaderCompiler, IncludeFoundThroughIncludeDirs) {
  const fs::path main = shaderData("uses_dir_include.frag");
  ShaderCompiler without({});
  EXPECT_FALSE(without.compileFile(main, ShaderStage::Fragment).ok());

  ShaderCompilerOptions options;
  options.includeDirs = {shaderData("no_such_dir"), shaderData("sub")};
  ShaderCompiler with(options);
  Result<CompiledShader> shader = with.compileFile(main, ShaderStage::Fragment);
  EXPECT_TRUE(shader.ok()) << shader.error().message;
}

TEST(ShaderCompiler, MissingIncludeNamesIncludingFileLineAndMissingFile) {
  ShaderCompiler compiler({});
  Result<CompiledShader> shader =
      compiler.compileFile(shaderData("missing_include.frag"), ShaderStage::Fragment);
  ASSERT_FALSE(shader.ok());
  const std::string& msg = shader.error().message;
  EXPECT_NE(msg.find("missing_include.frag:3:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("does_not_exist.glsl"), std::string::npos) << msg;
}

TEST(ShaderCompiler, NonexistentFileIsAnErrorNamingIt) {
  ShaderCompiler compiler({});
  Result<CompiledShader> shader =
      compiler.compileFile(shaderData("nope_not_here.frag"), ShaderStage::Fragment);
  ASSERT_FALSE(shader.ok());
  EXPECT_NE(shader.error().message.find("nope_not_here.frag"), std::string::npos)
      << shader.error().message;
  EXPECT_EQ(compiler.stats().glslangCompiles, 0);
}

TEST(ShaderCompiler, PreprocessorErrorWithoutGlslangSummaryLines) {
  ShaderCompiler compiler({});
  Result<CompiledShader> shader =
      compiler.compileSource("#version 460\n\n#if\n", "pp.frag", ShaderStage::Fragment);
  ASSERT_FALSE(shader.ok());
  const std::string& msg = shader.error().message;
  // (glslang puts this one on the line after the `#if`: where it met the end of input.)
  EXPECT_NE(msg.find("pp.frag:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("bad expression"), std::string::npos) << msg;
  EXPECT_EQ(msg.find("compilation terminated"), std::string::npos) << msg;
  EXPECT_EQ(msg.find("compilation errors"), std::string::npos) << msg;
}

TEST(ShaderCompiler, LinkErrorsComeBackAsErrors) {
  ShaderCompiler compiler({});
  Result<CompiledShader> shader =
      compiler.compileFile(shaderData("no_main.frag"), ShaderStage::Fragment);
  ASSERT_FALSE(shader.ok());
  const std::string& msg = shader.error().message;
  EXPECT_NE(msg.find("no_main.frag: "), std::string::npos) << msg;
  EXPECT_NE(msg.find("Missing entry point"), std::string::npos) << msg;
}

TEST(ShaderCompiler, DefinesChangeKeyAndOutput) {
  ShaderCompiler compiler({});
  const fs::path file = shaderData("needs_define.frag");
  Result<CompiledShader> bare = compiler.compileFile(file, ShaderStage::Fragment);
  ASSERT_FALSE(bare.ok());
  EXPECT_NE(bare.error().message.find("needs_define.frag:9: 'TINT'"), std::string::npos)
      << bare.error().message;

  Result<CompiledShader> grey =
      compiler.compileFile(file, ShaderStage::Fragment, {{"TINT", "0.5"}});
  Result<CompiledShader> red =
      compiler.compileFile(file, ShaderStage::Fragment, {{"TINT", "0.5"}, {"USE_RED", ""}});
  ASSERT_TRUE(grey.ok()) << grey.error().message;
  ASSERT_TRUE(red.ok()) << red.error().message;
  EXPECT_NE(grey->key, red->key);
  EXPECT_NE(grey->spirv, red->spirv);
  EXPECT_FALSE(red->fromCache);

  // Only the value differs: still another variant, not a cache hit.
  Result<CompiledShader> dark =
      compiler.compileFile(file, ShaderStage::Fragment, {{"TINT", "0.25"}});
  ASSERT_TRUE(dark.ok()) << dark.error().message;
  EXPECT_NE(dark->key, grey->key);
  EXPECT_NE(dark->spirv, grey->spirv);
  EXPECT_FALSE(dark->fromCache);
}

TEST(ShaderCompiler, InvalidDefineNameIsAnError) {
  ShaderCompiler compiler({});
  Result<CompiledShader> shader =
      compiler.compileFile(shaderData("good.frag"), ShaderStage::Fragment, {{"1BAD", ""}});
  ASSERT_FALSE(shader.ok());
  EXPECT_NE(shader.error().message.find("1BAD"), std::string::npos) << shader.error().message;
}

TEST(ShaderCompiler, StageChangesTheKey) {
  ShaderCompiler compiler({});
  const std::string source = "#version 460\nlayout(local_size_x = 1) in;\nvoid main() {}\n";
  Result<CompiledShader> compute = compiler.compileSource(source, "k.comp", ShaderStage::Compute);
  Result<CompiledShader> vertex = compiler.compileSource(
      "#version 460\nvoid main() { gl_Position = vec4(0); }\n", "k.vert", ShaderStage::Vertex);
  ASSERT_TRUE(compute.ok()) << compute.error().message;
  ASSERT_TRUE(vertex.ok()) << vertex.error().message;
  EXPECT_NE(compute->key, vertex->key);
}

TEST(ShaderCompiler, SecondCompileIsServedFromMemory) {
  ShaderCompiler compiler({});
  Result<CompiledShader> first =
      compiler.compileFile(shaderData("uses_sub.frag"), ShaderStage::Fragment);
  ASSERT_TRUE(first.ok()) << first.error().message;
  EXPECT_FALSE(first->fromCache);
  EXPECT_EQ(compiler.stats().glslangCompiles, 1);
  EXPECT_EQ(compiler.stats().memoryHits, 0);

  Result<CompiledShader> second =
      compiler.compileFile(shaderData("uses_sub.frag"), ShaderStage::Fragment);
  ASSERT_TRUE(second.ok()) << second.error().message;
  EXPECT_TRUE(second->fromCache);
  EXPECT_EQ(second->key, first->key);
  EXPECT_EQ(second->spirv, first->spirv);
  EXPECT_EQ(compiler.stats().glslangCompiles, 1);
  EXPECT_EQ(compiler.stats().memoryHits, 1);
}

// A fragment shader whose SPIR-V differs by the constant only.
std::string constantShader(const char* value) {
  return std::string("#version 460\nlayout(location = 0) out vec4 o;\nvoid main() { o = vec4(") +
         value + "); }\n";
}

TEST(ShaderCompiler, MemoryCacheForgetsTheLeastRecentlyUsedBeyondItsBound) {
  const char* values[] = {"0.25", "0.5", "0.75"};
  std::size_t bytes[3] = {};
  for (int i = 0; i < 3; ++i) {
    Result<CompiledShader> c =
        ShaderCompiler({}).compileSource(constantShader(values[i]), "c.frag", ShaderStage::Fragment);
    ASSERT_TRUE(c.ok()) << c.error().message;
    bytes[i] = c->spirv.size() * sizeof(std::uint32_t);
  }
  // Room for any two of the three, not for all three.
  ShaderCompiler compiler({.memoryCacheBytes = bytes[0] + bytes[1] + bytes[2] - 1});
  auto compile = [&](int i) {
    return compiler.compileSource(constantShader(values[i]), "c.frag", ShaderStage::Fragment).ok();
  };
  ASSERT_TRUE(compile(0) && compile(1) && compile(0));  // 0 is now the most recently used
  EXPECT_EQ(compiler.stats().memoryHits, 1);
  ASSERT_TRUE(compile(2));  // forgets 1, the least recently used
  EXPECT_EQ(compiler.stats().memoryEvictions, 1);
  EXPECT_EQ(compiler.memoryCacheBytes(), bytes[0] + bytes[2]);
  ASSERT_TRUE(compile(0));
  EXPECT_EQ(compiler.stats().memoryHits, 2);
  EXPECT_EQ(compiler.stats().glslangCompiles, 3);
  ASSERT_TRUE(compile(1));  // forgotten: glslang again, and 2 goes
  EXPECT_EQ(compiler.stats().glslangCompiles, 4);
  EXPECT_EQ(compiler.stats().memoryEvictions, 2);
  EXPECT_EQ(compiler.memoryCacheBytes(), bytes[0] + bytes[1]);
}

TEST(ShaderCompiler, ShaderLargerThanTheMemoryBoundIsNotKept) {
  ShaderCompiler compiler({.memoryCacheBytes = 16});
  for (int i = 0; i < 2; ++i)
    ASSERT_TRUE(compiler.compileSource(constantShader("1.0"), "c.frag", ShaderStage::Fragment).ok());
  EXPECT_EQ(compiler.stats().glslangCompiles, 2);
  EXPECT_EQ(compiler.stats().memoryHits, 0);
  EXPECT_EQ(compiler.memoryCacheBytes(), 0u);
}

TEST(ShaderCompiler, ErrorsAreNotCached) {
  ShaderCompiler compiler({});
  EXPECT_FALSE(compiler.compileFile(shaderData("broken.frag"), ShaderStage::Fragment).ok());
  EXPECT_FALSE(compiler.compileFile(shaderData("broken.frag"), ShaderStage::Fragment).ok());
  EXPECT_EQ(compiler.stats().glslangCompiles, 2);
  EXPECT_EQ(compiler.stats().memoryHits, 0);
}

TEST(ShaderCompiler, DiskCacheServesANewCompilerWithoutGlslang) {
  TempDir temp;
  const fs::path cacheDir = temp.path() / "cache" / "nested";  // created on demand
  Result<CompiledShader> first =
      ShaderCompiler(withDiskCache(cacheDir))
          .compileFile(shaderData("uses_sub.frag"), ShaderStage::Fragment);
  ASSERT_TRUE(first.ok()) << first.error().message;

  std::vector<fs::path> files = spvFilesIn(cacheDir);
  ASSERT_EQ(files.size(), 1u);
  char expectedName[32];
  std::snprintf(expectedName, sizeof expectedName, "%016llx.spv",
                static_cast<unsigned long long>(first->key));
  EXPECT_EQ(files[0].filename().string(), expectedName);

  ShaderCompiler second(withDiskCache(cacheDir));
  Result<CompiledShader> cached =
      second.compileFile(shaderData("uses_sub.frag"), ShaderStage::Fragment);
  ASSERT_TRUE(cached.ok()) << cached.error().message;
  EXPECT_TRUE(cached->fromCache);
  EXPECT_EQ(cached->spirv, first->spirv);
  EXPECT_EQ(second.stats().glslangCompiles, 0);
  EXPECT_EQ(second.stats().diskHits, 1);

  // The disk hit also warms the memory cache.
  ASSERT_TRUE(second.compileFile(shaderData("uses_sub.frag"), ShaderStage::Fragment).ok());
  EXPECT_EQ(second.stats().memoryHits, 1);
  EXPECT_EQ(second.stats().diskHits, 1);
}

TEST(ShaderCompiler, ChangingAnIncludedFileChangesTheKey) {
  TempDir temp;
  const fs::path cacheDir = temp.path() / "cache";
  fs::create_directories(temp.path() / "lib");
  writeFile(temp.path() / "main.frag",
            "#version 460\n#include \"lib/value.glsl\"\n"
            "layout(location = 0) out vec4 o;\nvoid main() { o = vec4(kValue); }\n");
  writeFile(temp.path() / "lib" / "value.glsl", "const float kValue = 0.25;\n");

  ShaderCompiler compiler(withDiskCache(cacheDir));
  Result<CompiledShader> before =
      compiler.compileFile(temp.path() / "main.frag", ShaderStage::Fragment);
  ASSERT_TRUE(before.ok()) << before.error().message;

  writeFile(temp.path() / "lib" / "value.glsl", "const float kValue = 0.75;\n");
  Result<CompiledShader> after =
      compiler.compileFile(temp.path() / "main.frag", ShaderStage::Fragment);
  ASSERT_TRUE(after.ok()) << after.error().message;
  EXPECT_NE(before->key, after->key);
  EXPECT_NE(before->spirv, after->spirv);
  EXPECT_FALSE(after->fromCache);
  EXPECT_EQ(compiler.stats().glslangCompiles, 2);

  // A fresh compiler sees the new content too, not the old disk entry.
  ShaderCompiler fresh(withDiskCache(cacheDir));
  Result<CompiledShader> again =
      fresh.compileFile(temp.path() / "main.frag", ShaderStage::Fragment);
  ASSERT_TRUE(again.ok()) << again.error().message;
  EXPECT_EQ(again->spirv, after->spirv);
  EXPECT_EQ(fresh.stats().diskHits, 1);
}

TEST(ShaderCompiler, CorruptDiskCacheFileIsIgnoredAndRecompiled) {
  TempDir temp;
  const fs::path file = shaderData("good.frag");
  Result<CompiledShader> original =
      ShaderCompiler(withDiskCache(temp.path())).compileFile(file, ShaderStage::Fragment);
  ASSERT_TRUE(original.ok()) << original.error().message;
  std::vector<fs::path> files = spvFilesIn(temp.path());
  ASSERT_EQ(files.size(), 1u);

  // Bad magic, a size that is not a multiple of 4, an empty file: each must read as a miss.
  for (const std::string& junk :
       {std::string(32, '\x55'), std::string("\x03\x02\x23\x07\x01", 5), std::string()}) {
    writeFile(files[0], junk);
    ShaderCompiler compiler(withDiskCache(temp.path()));
    Result<CompiledShader> shader = compiler.compileFile(file, ShaderStage::Fragment);
    ASSERT_TRUE(shader.ok()) << shader.error().message;
    EXPECT_FALSE(shader->fromCache);
    EXPECT_EQ(shader->spirv, original->spirv);
    EXPECT_EQ(compiler.stats().glslangCompiles, 1);
    EXPECT_EQ(compiler.stats().diskHits, 0);
    EXPECT_EQ(fs::file_size(files[0]), original->spirv.size() * 4);  // rewritten
  }
}

TEST(ShaderCompiler, DebugInfoIsPartOfTheKey) {
  const fs::path file = shaderData("good.frag");
  Result<CompiledShader> plain = ShaderCompiler({}).compileFile(file, ShaderStage::Fragment);
  ShaderCompilerOptions options;
  options.debugInfo = true;
  Result<CompiledShader> debug = ShaderCompiler(options).compileFile(file, ShaderStage::Fragment);
  ASSERT_TRUE(plain.ok()) << plain.error().message;
  ASSERT_TRUE(debug.ok()) << debug.error().message;
  EXPECT_NE(plain->key, debug->key);
  EXPECT_GT(debug->spirv.size(), plain->spirv.size());
}

TEST(ShaderCompiler, IncludeCycleIsAnErrorNotAHang) {
  TempDir temp;
  writeFile(temp.path() / "a.glsl", "#include \"b.glsl\"\n");
  writeFile(temp.path() / "b.glsl", "#include \"a.glsl\"\n");
  writeFile(temp.path() / "main.frag", "#version 460\n#include \"a.glsl\"\nvoid main() {}\n");
  ShaderCompiler compiler({});
  Result<CompiledShader> shader =
      compiler.compileFile(temp.path() / "main.frag", ShaderStage::Fragment);
  ASSERT_FALSE(shader.ok());
  EXPECT_NE(shader.error().message.find("include"), std::string::npos) << shader.error().message;
}

TEST(ShaderCompiler, StageNames) {
  EXPECT_STREQ(shaderStageName(ShaderStage::Vertex), "vertex");
  EXPECT_STREQ(shaderStageName(ShaderStage::Fragment), "fragment");
  EXPECT_STREQ(shaderStageName(ShaderStage::Compute), "compute");
  EXPECT_STREQ(shaderStageName(ShaderStage::TessControl), "tess_control");
}

TEST(ShaderCompiler, DefaultShaderDirHonoursEnvironment) {
  const char* saved = std::getenv("WRINKLE_SHADER_DIR");
  const std::string savedValue = saved != nullptr ? saved : "";
  ::setenv("WRINKLE_SHADER_DIR", "/some/where", 1);
  EXPECT_EQ(defaultShaderDir(), fs::path("/some/where"));
  ::unsetenv("WRINKLE_SHADER_DIR");
  EXPECT_FALSE(defaultShaderDir().empty());
  if (saved != nullptr) ::setenv("WRINKLE_SHADER_DIR", savedValue.c_str(), 1);
}

}  // namespace
}  // namespace wrinkle
