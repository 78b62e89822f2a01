// libFuzzer target: glTF import through wrinkle's own checks (JSON and GLB, data-URI buffers and
// images, EXT_meshopt_compression). Any input must give a Scene or an Error, never a crash, a leak
// or an allocation past the memory budget (set low here, so that a claim the checks miss shows as
// an out-of-memory report instead of passing unnoticed on a large machine).
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <string>

#include "core/memory_budget.h"
#include "gltf/import.h"

namespace {
std::string scratch;  // one file per process, rewritten for each input
}

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  wrinkle::setMemoryBudget(std::uint64_t{256} << 20);
  scratch = "/tmp/wrinkle-fuzz-gltf-" + std::to_string(::getpid());
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // The loader tells GLB from JSON by the magic, whatever the extension.
  const std::string path = scratch + (size >= 4 && std::string(reinterpret_cast<const char*>(data), 4) == "glTF" ? ".glb" : ".gltf");
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
  }
  wrinkle::GltfLoadReport report;
  (void)wrinkle::loadGltf(path, {}, &report);
  ::unlink(path.c_str());
  return 0;
}
