// wrinkle bake: a height map (any image OpenImageIO reads) or a procedural height to a
// tangent-space normal map, rgb = 0.5 n + 0.5 (the lecture; glTF normal textures), optionally with
// a mip chain.
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cli/front_end.h"
#include "cli/inputs.h"
#include "cli/outputs.h"
#include "cli/text_values.h"
#include "commands.h"
#include "geometry/bake.h"
#include "commands.h"
#include "scene/height.h"

namespace fs = std::filesystem;

namespace wrinkle::cli {
namespace {

struct BakeArgs {
  std::string in;
  std::string height;
  std::string size = "512";
  std::string amplitude = "0.02";
  std::string frequency = "4";
  std::string strength;
  std::string filter = "central";
  std::string convention = "opengl";
  std::string format = "rgb8";
  std::string mipLevels = "0";
  std::string out;
  bool force = false;
  bool quiet = false;
  std::string memoryBudget;
  std::vector<std::string> proceduralGiven;  // --size, --amplitude, --frequency as typed
};

// Numbers are parsed here rather than by CLI11 so that a bad value gives the same one-line
// "wrinkle: error: ..." as every other bad input.
std::optional<double> parseNumber(const std::string& text) {
  if (text.empty()) return std::nullopt;
  errno = 0;
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (errno != 0 || end != text.c_str() + text.size() || !std::isfinite(value)) return std::nullopt;
  return value;
}

std::optional<int> parseInt(const std::string& text) {
  const std::optional<double> value = parseNumber(text);
  if (!value || *value != std::floor(*value) || std::abs(*value) > 1e9) return std::nullopt;
  return static_cast<int>(*value);
}

// The procedural height the options name, sampled on a size x size patch; `strength` becomes the
// one that reproduces tangentSpaceNormal on it.
Result<HeightField> proceduralHeights(const BakeArgs& a, double& strength) {
  Result<HeightFunction> function = parseHeightFunction(a.height);
  if (!function) return Error{"--height: " + function.error().message};
  const std::optional<int> size = parseInt(a.size);
  if (!size || *size < 1 || *size > kMaxBakeSize)
    return Error{"--size: '" + a.size + "' is not a whole number in 1 .. " + std::to_string(kMaxBakeSize)};
  const std::optional<double> amplitude = parseNumber(a.amplitude);
  if (!amplitude) return Error{"--amplitude: '" + a.amplitude + "' is not a finite number"};
  const std::optional<double> frequency = parseNumber(a.frequency);
  if (!frequency || *frequency <= 0.0) return Error{"--frequency: '" + a.frequency + "' is not a positive number"};
  const HeightDesc desc{.function = *function,
                        .amplitude = static_cast<float>(*amplitude),
                        .frequency = static_cast<float>(*frequency)};
  // The procedural height is in surface units over a unit patch, whose texels are 1/size wide:
  // slope = size * (difference per texel), which reproduces tangentSpaceNormal(phi, 1, 1).
  strength = *size;
  return sampleHeightField(desc, *size);
}

int runBake(const BakeArgs& a) {
  const auto t0 = std::chrono::steady_clock::now();
  // Everything that can be checked before reading or baking is, so a bad call writes nothing.
  if (a.in.empty() == a.height.empty()) {
    return fail("give either a height map IN or --height sines|bumps|bricks, not " +
                std::string(a.in.empty() ? "neither" : "both"));
  }
  Result<BakeFilter> filter = parseBakeFilter(a.filter);
  if (!filter) return fail("--filter: " + filter.error().message);
  Result<NormalConvention> convention = parseNormalConvention(a.convention);
  if (!convention) return fail("--convention: " + convention.error().message);
  Result<NormalMapFormat> format = parseNormalMapFormat(a.format);
  if (!format) return fail("--format: " + format.error().message);
  const std::optional<int> mipLevels = parseInt(a.mipLevels);
  if (!mipLevels || *mipLevels < 0) {
    return fail("--mip-levels: '" + a.mipLevels + "' is not a whole number >= 0");
  }
  std::optional<double> strength;
  if (!a.strength.empty()) {
    strength = parseNumber(a.strength);
    if (!strength || std::abs(*strength) > 1e6) {
      return fail("--strength: '" + a.strength + "' is not a finite number of magnitude <= 1e6");
    }
  }

  if (!a.in.empty())
    if (Status s = checkInputFile("IN", a.in); !s) return fail(s.error().message);
  if (Status s = applyMemoryBudget(a.memoryBudget); !s) return fail(s.error().message);
  const fs::path out(a.out);
  if (Status s = checkOutputPath("--out", out, {".png"}); !s) return fail(s.error().message);
  if (Status s = checkNotInput("--out", out, "IN", a.in, a.force); !s) return fail(s.error().message);

  // The procedural options change nothing when the heights come from IN: said, not ignored.
  if (!a.in.empty())
    for (const std::string& option : a.proceduralGiven)
      warn(option + " has no effect: IN '" + a.in + "' gives the heights (and their size); it applies to --height");
  HeightField heights;
  double defaultStrength = 1.0;
  if (!a.in.empty()) {
    Result<HeightField> read = readHeightField(a.in);
    if (!read) return fail(read.error().message);
    heights = std::move(*read);
  } else {
    Result<HeightField> sampled = proceduralHeights(a, defaultStrength);
    if (!sampled) return fail(sampled.error().message);
    heights = std::move(*sampled);
  }

  if (*mipLevels > maxMipLevels(heights.width, heights.height)) {
    return fail("--mip-levels: a " + std::to_string(heights.width) + "x" +
                std::to_string(heights.height) + " map has only " +
                std::to_string(maxMipLevels(heights.width, heights.height)) +
                " levels below the base");
  }
  const BakeOptions options{.strength = static_cast<float>(strength.value_or(defaultStrength)),
                            .filter = *filter};
  const NormalField normals = bakeNormals(heights, options);
  Result<std::vector<fs::path>> written =
      writeNormalMaps(out, normals, *mipLevels, *format, *convention);
  if (!written)
    return fail(written.error().message, kExitFailure);  // the path was checked: a failed run
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  if (!a.quiet) {
    std::printf("wrote %s (%dx%d %s, %s, %s, strength %g)", fs::absolute(out).c_str(),
                heights.width, heights.height, a.format.c_str(), a.convention.c_str(),
                a.filter.c_str(), static_cast<double>(options.strength));
    if (*mipLevels > 0) std::printf(" and %d mip levels", *mipLevels);
    std::printf(" in %.1f ms\n", ms);
  }
  return kExitOk;
}

}  // namespace

Command addBakeCommand(CLI::App& app) {
  auto a = std::make_shared<BakeArgs>();
  CLI::App* cmd = app.add_subcommand(
      "bake", "Bake a height map or a procedural height into a tangent-space normal map");
  cmd->footer(
      "\nn = normalize(-s dh/dx, -s dh/dy, 1), x = column (+u), y = image-up (-v), as in\n"
      "tangentSpaceNormal; stored as rgb = 0.5 n + 0.5. Heights from 8/16-bit images are in\n"
      "[0, 1]; colour images are read as their luminance. Differences wrap around (tiling maps).\n"
      "\nExamples:\n"
      "  wrinkle bake crate_height.png --strength 4 --out crate_normal.png\n"
      "  wrinkle bake --height bricks --size 512 --amplitude 0.01 --frequency 4 --out b.png\n"
      "  wrinkle bake terrain.png --filter sobel --format rgb16 --mip-levels 3 --out t.png");
  cmd->add_option("IN", a->in, "Height map (any format OpenImageIO reads; 1 channel or luminance)");
  cmd->add_option("--height", a->height, "Procedural height instead of IN: sines, bumps, bricks");
  cmd->add_option("--size", a->size, "Procedural: texels per side (1..16384)")
      ->capture_default_str();
  cmd->add_option("--amplitude", a->amplitude,
                  "Procedural: height in surface units of a unit patch")
      ->capture_default_str();
  cmd->add_option("--frequency", a->frequency, "Procedural: features (bricks) per unit u")
      ->capture_default_str();
  cmd->add_option("--strength", a->strength,
                  "s: slope per unit of height difference between neighbouring texels "
                  "(height units per texel; default 1 for images, --size for --height)");
  cmd->add_option("--filter", a->filter, "Finite differences: central (4 taps) or sobel (3x3)")
      ->capture_default_str();
  cmd->add_option("--convention", a->convention, "opengl (+Y up, glTF) or directx (green flipped)")
      ->capture_default_str();
  cmd->add_option("--format", a->format, "rgb8, rg8 (z rebuilt as sqrt(1-x^2-y^2)) or rgb16")
      ->capture_default_str();
  cmd->add_option("--mip-levels", a->mipLevels,
                  "Also write N levels OUT-mip1.png .. OUT-mipN.png (renormalized 2x2 means)")
      ->capture_default_str();
  cmd->add_option("--out", a->out, "Output .png")->required();
  addMemoryBudgetOption(*cmd, a->memoryBudget);
  cmd->add_flag("--force", a->force, "Allow --out to be IN (replaced once the new map is complete)");
  cmd->add_flag("--quiet", a->quiet, "Print nothing on success");
  return {cmd, [a, cmd] {
            for (const char* option : {"--size", "--amplitude", "--frequency"})
              if (cmd->get_option(option)->count() > 0) a->proceduralGiven.push_back(option);
            return runBake(*a);
          }};
}

}  // namespace wrinkle::cli
