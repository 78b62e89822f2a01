// libFuzzer target: the playground's compilation of a user's GLSL into the engine's shaders
// (ShaderBuilder, blinn-height and its exact reference):
// any file must compile or give an Error naming the user's file. glslang's own time is bounded by
// the input size (at most kMaxInput bytes) and libFuzzer's -timeout.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <string>

#include "playground.h"

namespace {
constexpr std::size_t kMaxInput = 4096;
std::string scratch;
}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  // No on-disk SPIR-V cache (text_values.h: none without HOME and XDG_CACHE_HOME): every input
  // would add a file to it.
  ::unsetenv("XDG_CACHE_HOME");
  ::unsetenv("HOME");
  scratch = "/tmp/wrinkle-fuzz-playground-" + std::to_string(::getpid()) + ".glsl";
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > kMaxInput) return -1;  // not added to the corpus
  {
    std::ofstream out(scratch, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
  }
  wrinkle::playground::ShaderBuilder builder(scratch);
  (void)builder.build(wrinkle::playground::RenderRequest{}, {wrinkle::BumpMethod::BlinnHeight});
  ::unlink(scratch.c_str());
  return 0;
}
