#include <cstdio>
#include <memory>

#include "gpu_test.h"

namespace wrinkle::test {
namespace {
std::unique_ptr<Context> gContext;
std::unique_ptr<ShaderCompiler> gCompiler;
}  // namespace

Context& gpu() { return *gContext; }
ShaderCompiler& compiler() { return *gCompiler; }

}  // namespace wrinkle::test

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  // The device under test: lavapipe unless WRINKLE_TEST_DEVICE names another (the NVIDIA check).
  wrinkle::ContextOptions options{.validation = true};
  if (const char* d = std::getenv("WRINKLE_TEST_DEVICE")) options.device = d;
  auto ctx = wrinkle::Context::create(options);
  if (!ctx) {
    std::fprintf(stderr, "cannot create the test device: %s\n", ctx.error().message.c_str());
    return 1;
  }
  wrinkle::test::gContext = std::move(*ctx);
  std::printf("GPU tests on %s, validation on\n", wrinkle::test::gContext->deviceSummary().name.c_str());
  // Memory cache only: every process compiles its shaders once, so the tests exercise glslang.
  wrinkle::test::gCompiler = std::make_unique<wrinkle::ShaderCompiler>(
      wrinkle::ShaderCompilerOptions{.includeDirs = {WRINKLE_TEST_DATA_DIR "/shaders"}});
  int result = RUN_ALL_TESTS();
  wrinkle::test::gCompiler.reset();
  wrinkle::test::gContext.reset();
  return result;
}
