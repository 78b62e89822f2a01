// Prints the CPU time (all threads) and wall time of writeMipChain for 2048^2 8-bit maps on warm
// memory (the output buffer is written once before timing), alternating runs of the current code
// and of the frozen pre-fast-path copy (tests/gpu/mip_chain_reference.cpp), and checks that both
// write the same bytes; then, where a render makes them so (lavapipe), the levels below 0 alone
// from an RGB level 0 decoded into the texture ("below0"). Usage:
// wrinkle-bench-mip-chain [runs] [side] [case]
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <vector>

#include "gpu/texture.h"
#include "mip_chain_reference.h"

namespace {

using namespace wrinkle;

double now(clockid_t clock) {
  timespec t{};
  clock_gettime(clock, &t);
  return double(t.tv_sec) * 1e3 + double(t.tv_nsec) * 1e-6;
}

ImageData makeMap(int side, int channels, bool normal) {
  ImageData image = ImageData::make(side, side, channels, PixelType::U8);
  std::uint8_t* p = image.data<std::uint8_t>();
  std::uint32_t seed = 12345u;
  for (std::size_t i = 0; i < std::size_t(side) * side; ++i) {
    for (int c = 0; c < channels; ++c) {
      seed = seed * 1664525u + 1013904223u;
      p[i * channels + c] = std::uint8_t(seed >> 24);
    }
    if (normal) {  // a unit vector with z > 0
      const double x = p[i * channels] / 255.0 - 0.5, y = p[i * channels + 1] / 255.0 - 0.5;
      p[i * channels + 2] =
          std::uint8_t(std::lround(255 * (0.5 * std::sqrt(1 - x * x - y * y) + 0.5)));
    }
  }
  return image;
}

struct Case {
  const char* name;
  ImageData image;
  TextureDesc desc;
};

}  // namespace

int main(int argc, char** argv) {
  const int runs = argc > 1 ? std::atoi(argv[1]) : 10;
  const int side = argc > 2 ? std::atoi(argv[2]) : 2048;
  std::vector<Case> cases;
  cases.push_back({"srgb-rgb8", makeMap(side, 3, false), {.format = VK_FORMAT_R8G8B8A8_SRGB}});
  cases.push_back({"srgb-rgba8", makeMap(side, 4, false), {.format = VK_FORMAT_R8G8B8A8_SRGB}});
  cases.push_back({"unorm-rgb8", makeMap(side, 3, false), {.format = VK_FORMAT_R8G8B8A8_UNORM}});
  cases.push_back({"normal-rgb8",
                   makeMap(side, 3, true),
                   {.format = VK_FORMAT_R8G8B8A8_UNORM, .mipFilter = MipFilter::NormalMap}});
  for (Case& c : cases) {
    if (argc > 3 && std::strcmp(argv[3], c.name) != 0) continue;
    const MipChainLayout layout = mipChainLayout(side, side, c.desc.format, true);
    std::vector<std::byte> before(layout.size), after(layout.size);
    reference::referenceWriteMipChain(c.image, c.desc, layout, before);  // warms both buffers
    writeMipChain(c.image, c.desc, layout, after);
    const bool same = before == after;
    std::vector<double> cpu[2], wall[2];
    for (int r = 0; r < runs; ++r)
      for (int which = 0; which < 2; ++which) {
        const double c0 = now(CLOCK_PROCESS_CPUTIME_ID), w0 = now(CLOCK_MONOTONIC);
        if (which == 0)
          reference::referenceWriteMipChain(c.image, c.desc, layout, before);
        else
          writeMipChain(c.image, c.desc, layout, after);
        cpu[which].push_back(now(CLOCK_PROCESS_CPUTIME_ID) - c0);
        wall[which].push_back(now(CLOCK_MONOTONIC) - w0);
      }
    for (int which = 0; which < 2; ++which) {
      std::sort(cpu[which].begin(), cpu[which].end());
      std::sort(wall[which].begin(), wall[which].end());
      std::printf(
          "%-12s %-6s cpu ms min %.1f median %.1f max %.1f | wall ms min %.1f median %.1f%s\n",
          c.name, which == 0 ? "before" : "after", cpu[which].front(),
          cpu[which][cpu[which].size() / 2], cpu[which].back(), wall[which].front(),
          wall[which][wall[which].size() / 2],
          which == 1 ? (same ? "  (bytes identical)" : "  (BYTES DIFFER)") : "");
    }
    if (!same) return 1;
    // The render's path on lavapipe: level 0 already decoded into the texture (RGB widened to
    // RGBA8), the levels below made from it where it lies; the same bytes as writeMipChain's.
    if (c.image.channels == 3 && mipLevelsFromWidenedLevel0(c.desc, layout)) {
      std::vector<std::byte> inPlace(layout.size);
      std::byte* level0 = inPlace.data() + layout.regions[0].offset;
      for (std::size_t i = 0; i < std::size_t(side) * side; ++i) {
        std::memcpy(level0 + 4 * i, c.image.pixels.data() + 3 * i, 3);
        level0[4 * i + 3] = std::byte(0xff);
      }
      writeMipLevelsFromWidenedLevel0(c.desc, layout, inPlace);  // warms the buffer
      std::vector<double> inPlaceCpu, inPlaceWall;
      for (int r = 0; r < runs; ++r) {
        const double c0 = now(CLOCK_PROCESS_CPUTIME_ID), w0 = now(CLOCK_MONOTONIC);
        writeMipLevelsFromWidenedLevel0(c.desc, layout, inPlace);
        inPlaceCpu.push_back(now(CLOCK_PROCESS_CPUTIME_ID) - c0);
        inPlaceWall.push_back(now(CLOCK_MONOTONIC) - w0);
      }
      std::sort(inPlaceCpu.begin(), inPlaceCpu.end());
      std::sort(inPlaceWall.begin(), inPlaceWall.end());
      const bool sameInPlace = inPlace == after;
      std::printf(
          "%-12s %-6s cpu ms min %.1f median %.1f max %.1f | wall ms min %.1f median %.1f%s\n",
          c.name, "below0", inPlaceCpu.front(), inPlaceCpu[inPlaceCpu.size() / 2],
          inPlaceCpu.back(), inPlaceWall.front(), inPlaceWall[inPlaceWall.size() / 2],
          sameInPlace ? "  (the levels below 0 from level 0 in place; bytes identical)"
                      : "  (the levels below 0 from level 0 in place; BYTES DIFFER)");
      if (!sameInPlace) return 1;
    }
  }
  return 0;
}
