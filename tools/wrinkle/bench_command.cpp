// wrinkle bench: sweeps bump methods x height functions x surfaces x resolutions x normal-map
// formats and measures each case (DESIGN.md, "What is measured, and how"): median GPU and wall
// time per frame, the normal error against the exact normal, and the image error against the
// displaced render. Writes results.csv, results.json and a self-contained report.html.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "bench_report.h"
#include "commands.h"
#include "text_values.h"
#include "context.h"
#include "procedural_scene.h"
#include "renderer.h"
#include "shader_compiler.h"

namespace fs = std::filesystem;

namespace wrinkle::cli {
namespace {

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

struct BenchArgs {
  std::string methods, shapes, heights, sizes, formats;  // empty: the default (or --quick's)
  int frames = 20;
  int warmup = 3;
  int displacedSegments = ProceduralSceneDesc{}.displacedSegments;
  bool quick = false;
  std::string outDir = "bench-out";
  std::string device;
  bool framesGiven = false, warmupGiven = false;
};

struct Size {
  std::uint32_t w = 0, h = 0;
};

std::vector<std::string> splitList(const std::string& text) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    out.push_back(text.substr(start, comma - start));
    start = comma + 1;
  }
  return out;
}

Result<Size> parseSize(const std::string& text) {
  auto s = parseImageSize("--sizes", text);
  if (!s) return s.error();
  return Size{s->first, s->second};
}

// Parses a comma-separated list with `parse`, naming the option in any error.
template <class T, class F>
Result<std::vector<T>> parseList(const std::string& option, const std::string& text, F parse) {
  std::vector<T> out;
  for (const std::string& item : splitList(text)) {
    auto v = parse(item);
    if (!v) return Error{option + ": " + v.error().message};
    out.push_back(*v);
  }
  return out;
}

Result<NormalMapFormat> parseFormat(const std::string& name) {
  if (name == "rgb8") return NormalMapFormat::Rgb8;
  if (name == "rgb16") return NormalMapFormat::Rgb16;
  return Error{"unknown normal-map format '" + name + "' (choose rgb8 or rgb16)"};
}
const char* formatName(NormalMapFormat f) { return f == NormalMapFormat::Rgb16 ? "rgb16" : "rgb8"; }
bool usesNormalMap(BumpMethod m) { return m == BumpMethod::NormalMap || m == BumpMethod::NormalMapCotangent; }

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct Sweep {
  std::vector<BumpMethod> methods;
  std::vector<ShapeKind> shapes;
  std::vector<HeightFunction> heights;
  std::vector<Size> sizes;
  std::vector<NormalMapFormat> formats;
};

// Everything the user typed, checked before Vulkan starts; nothing is written on bad input.
Result<Sweep> parseSweep(BenchArgs& a) {
  if (a.quick) {
    if (!a.framesGiven) a.frames = 5;
    if (!a.warmupGiven) a.warmup = 3;
  }
  const bool q = a.quick;
  const std::string methods = !a.methods.empty() ? a.methods
                              : "flat,blinn-analytic,blinn-height,normal-map,normal-map-cotangent,"
                                "surface-gradient,displaced";
  Sweep s;
  auto m = parseList<BumpMethod>("--methods", methods, parseBumpMethod);
  if (!m) return m.error();
  s.methods = *m;
  auto sh = parseList<ShapeKind>("--shapes", !a.shapes.empty() ? a.shapes : q ? "sphere" : "sphere,plane,torus",
                                 parseShape);
  if (!sh) return sh.error();
  s.shapes = *sh;
  auto he = parseList<HeightFunction>("--heights", !a.heights.empty() ? a.heights : q ? "bumps" : "bumps,sines,bricks",
                                      parseHeightFunction);
  if (!he) return he.error();
  s.heights = *he;
  auto si = parseList<Size>("--sizes", !a.sizes.empty() ? a.sizes : q ? "256x256" : "512x512,1024x1024,1920x1080",
                            parseSize);
  if (!si) return si.error();
  s.sizes = *si;
  auto fo = parseList<NormalMapFormat>("--formats", !a.formats.empty() ? a.formats : q ? "rgb8" : "rgb8,rgb16",
                                       parseFormat);
  if (!fo) return fo.error();
  s.formats = *fo;
  if (a.frames < 1 || a.frames > 100000) return Error{"--frames " + std::to_string(a.frames) + ": must be 1 to 100000"};
  if (a.warmup < 0 || a.warmup > 100000) return Error{"--warmup " + std::to_string(a.warmup) + ": must be 0 to 100000"};
  const fs::path dir = fs::path(a.outDir).lexically_normal();
  if (a.outDir.empty()) return Error{"--out-dir: must not be empty"};
  if (fs::exists(dir) && !fs::is_directory(dir)) return Error{"--out-dir '" + a.outDir + "': not a folder"};
  fs::path parent = dir.has_filename() ? dir.parent_path() : dir.parent_path().parent_path();
  if (!fs::exists(dir) && !parent.empty() && !fs::is_directory(parent))
    return Error{"--out-dir '" + a.outDir + "': folder '" + parent.string() + "' does not exist"};
  return s;
}

// One line on stderr, redrawn with \r: a bar, case i/N, the method, elapsed and remaining time.
void progress(int done, int total, const std::string& what, double elapsed) {
  const int width = 24, filled = total ? done * width / total : width;
  const double eta = done ? elapsed / done * (total - done) : 0;
  std::fprintf(stderr, "\r[%s%s] %3d/%d %-34.34s elapsed %6.1fs  eta %6.1fs ", std::string(std::size_t(filled), '#').c_str(),
               std::string(std::size_t(width - filled), '.').c_str(), done, total, what.c_str(), elapsed,
               done ? eta : 0.0);
  std::fflush(stderr);
}

struct Renderer {
  Context& ctx;
  ShaderCompiler& compiler;
  Result<RenderResult> operator()(const ProceduralSceneDesc& desc, Size size, bool aov, int warmup = 0,
                                  int timed = 0) {
    auto scene = makeProceduralScene(desc);
    if (!scene) return scene.error();
    return renderOffscreen(ctx, compiler, *scene,
                           {.width = size.w, .height = size.h, .normalAov = aov, .warmupFrames = warmup,
                            .timedFrames = timed});
  }
};

std::string commandLine(const BenchArgs& a, const Sweep& s) {
  auto join = [](const auto& v, auto name) {
    std::string out;
    for (const auto& x : v) out += (out.empty() ? "" : ",") + std::string(name(x));
    return out;
  };
  return "wrinkle bench --methods " + join(s.methods, bumpMethodName) + " --shapes " + join(s.shapes, shapeName) +
         " --heights " + join(s.heights, heightFunctionName) + " --sizes " +
         join(s.sizes, [](Size z) { return std::to_string(z.w) + "x" + std::to_string(z.h); }) + " --formats " +
         join(s.formats, formatName) + " --warmup " + std::to_string(a.warmup) + " --frames " +
         std::to_string(a.frames) + " --out-dir " + a.outDir;
}

int runBench(BenchArgs a) {
  auto sweep = parseSweep(a);
  if (!sweep) return fail(sweep.error().message);
  const Sweep& s = *sweep;

  ContextOptions ctxOptions;  // no validation: it would be in the times
  ctxOptions.device = a.device;
  auto ctx = Context::create(ctxOptions);
  if (!ctx) return fail(ctx.error().message, a.device.empty() ? kExitFailure : kExitBadInput);
  preloadImageIo();
  ShaderCompiler compiler({});
  Renderer render{**ctx, compiler};

  const fs::path dir = fs::path(a.outDir).lexically_normal();
  const bool madeDir = !fs::exists(dir);
  std::error_code ec;
  if (madeDir && !fs::create_directory(dir, ec)) return fail("--out-dir '" + a.outDir + "': " + ec.message(), kExitFailure);
  auto failRun = [&](const std::string& message) {
    std::fprintf(stderr, "\n");
    if (madeDir) fs::remove_all(dir, ec);
    return fail(message, kExitFailure);
  };

  int total = 0;
  for (BumpMethod m : s.methods) total += usesNormalMap(m) ? int(s.formats.size()) : 1;
  total *= int(s.shapes.size() * s.heights.size() * s.sizes.size());

  const ShapeKind repShape =
      std::find(s.shapes.begin(), s.shapes.end(), ShapeKind::Sphere) != s.shapes.end() ? ShapeKind::Sphere : s.shapes[0];
  std::vector<BenchRow> rows;
  std::vector<BenchImage> images;
  const auto start = Clock::now();
  int done = 0;
  for (ShapeKind shape : s.shapes)
    for (HeightFunction height : s.heights)
      for (Size size : s.sizes) {
        ProceduralSceneDesc base;
        base.shape = shape;
        base.height.function = height;
        base.aspect = float(size.w) / float(size.h);
        base.displacedSegments = a.displacedSegments;  // the displaced method's mesh (not the image reference's)
        // The references of this scene: the exact normal (on the base mesh and on the displaced
        // one) and the displaced image.
        const std::string where = std::string(shapeName(shape)) + " " + heightFunctionName(height) + " " +
                                  std::to_string(size.w) + "x" + std::to_string(size.h);
        progress(done, total, "references, " + where, secondsSince(start));
        ProceduralSceneDesc d = base;
        d.method = BumpMethod::Exact;
        auto exact = render(d, size, true);
        if (!exact) return failRun("exact reference: " + exact.error().message);
        d.displaceMesh = true;
        auto exactDisplaced = render(d, size, true);
        if (!exactDisplaced) return failRun("exact reference on the displaced mesh: " + exactDisplaced.error().message);
        d = base;
        d.method = BumpMethod::Displaced;
        d.displacedSegments = 256;
        auto displaced = render(d, size, false);
        if (!displaced) return failRun("displaced reference: " + displaced.error().message);

        const std::size_t groupStart = rows.size();
        for (BumpMethod method : s.methods) {
          std::vector<NormalMapFormat> formats = s.formats;
          if (!usesNormalMap(method)) formats.resize(1);
          for (NormalMapFormat format : formats) {
            progress(done, total, std::string(bumpMethodName(method)) + ", " + where, secondsSince(start));
            d = base;
            d.method = method;
            d.normalMapFormat = format;
            auto timed = render(d, size, false, a.warmup, a.frames);  // no AOV: its cost is not timed
            if (!timed) return failRun(std::string(bumpMethodName(method)) + ": " + timed.error().message);
            auto withAov = render(d, size, true);
            if (!withAov) return failRun(std::string(bumpMethodName(method)) + ": " + withAov.error().message);
            const RenderResult& truth = method == BumpMethod::Displaced ? *exactDisplaced : *exact;
            BenchRow r;
            r.method = bumpMethodName(method);
            r.shape = shapeName(shape);
            r.height = heightFunctionName(height);
            r.format = usesNormalMap(method) ? formatName(format) : "-";
            r.width = int(size.w);
            r.height_px = int(size.h);
            r.gpuMs = median(timed->gpuMs);
            r.wallMs = median(timed->wallMs);
            r.normalError = normalAngleError(withAov->normals, truth.normals);
            r.psnr = psnrRgb8(timed->color, displaced->color);
            r.ssim = ssimLuma8(timed->color, displaced->color);
            if (shape == repShape && height == s.heights[0] && size.w == s.sizes[0].w && size.h == s.sizes[0].h &&
                format == formats[0])
              images.push_back({r.method + ": " + where, timed->color, errorHeatMap(timed->color, displaced->color)});
            rows.push_back(std::move(r));
            ++done;
          }
        }
        // x flat: each time over flat's in the same scene at the same size.
        double flat = NAN;
        for (std::size_t i = groupStart; i < rows.size(); ++i)
          if (rows[i].method == "flat") flat = std::isnan(rows[i].gpuMs) ? rows[i].wallMs : rows[i].gpuMs;
        for (std::size_t i = groupStart; i < rows.size(); ++i)
          rows[i].xFlat = (std::isnan(rows[i].gpuMs) ? rows[i].wallMs : rows[i].gpuMs) / flat;
      }
  progress(done, total, "writing the report", secondsSince(start));
  std::fprintf(stderr, "\n");

  const char* lp = std::getenv("LP_NUM_THREADS");
  const BenchMeta meta{.device = (*ctx)->deviceSummary().name,
                       .lpThreads = lp && *lp ? lp : "default",
                       .command = commandLine(a, s),
                       .warmupFrames = a.warmup,
                       .timedFrames = a.frames};
  if (Status st = writeBenchOutputs(dir, meta, rows, images); !st) return failRun(st.error().message);

  std::printf("wrinkle bench on %s (LP_NUM_THREADS %s), %d+%d frames, fp32 only (fp16 not implemented)\n",
              meta.device.c_str(), meta.lpThreads.c_str(), a.warmup, a.frames);
  std::printf("%-21s %-6s %-7s %-5s %-9s %8s %8s %6s %8s %8s %8s %7s %6s\n", "method", "shape", "height", "fmt",
              "size", "gpu_ms", "wall_ms", "xflat", "err_mean", "err_p95", "err_max", "psnr", "ssim");
  for (const BenchRow& r : rows)
    std::printf("%-21s %-6s %-7s %-5s %4dx%-4d %8.2f %8.2f %6.2f %8.3f %8.3f %8.3f %7.2f %6.4f\n", r.method.c_str(),
                r.shape.c_str(), r.height.c_str(), r.format.c_str(), r.width, r.height_px, r.gpuMs, r.wallMs, r.xFlat,
                r.normalError.mean, r.normalError.p95, r.normalError.max, r.psnr, r.ssim);
  std::printf("wrote %s (results.csv, results.json, report.html) in %.1f s\n", fs::absolute(dir).c_str(),
              secondsSince(start));
  return kExitOk;
}

}  // namespace

Command addBenchCommand(CLI::App& app) {
  auto a = std::make_shared<BenchArgs>();
  CLI::App* cmd = app.add_subcommand("bench", "Sweep the bump methods: time, normal error and image error, to CSV/JSON/HTML");
  cmd->footer(
      "\nExamples:\n"
      "  wrinkle bench --quick --out-dir /tmp/bench\n"
      "  wrinkle bench --shapes sphere --heights bumps --sizes 1920x1080 --frames 20\n"
      "Precision: fp32 only; fp16 shading is not implemented in the engine.");
  cmd->add_option("--methods", a->methods, "Comma-separated bump methods (default: all but exact)");
  cmd->add_option("--shapes", a->shapes, "Comma-separated surfaces: plane, sphere, torus (default: all)");
  cmd->add_option("--heights", a->heights, "Comma-separated height functions: bumps, sines, bricks (default: all)");
  cmd->add_option("--sizes", a->sizes, "Comma-separated resolutions (default 512x512,1024x1024,1920x1080)");
  cmd->add_option("--formats", a->formats, "Normal-map formats for the normal-map methods (default rgb8,rgb16)");
  CLI::Option* frames = cmd->add_option("--frames", a->frames, "Timed frames per case (median)")->capture_default_str();
  cmd->add_option("--displaced-segments", a->displacedSegments,
                  "Segments of the displaced method's mesh (the image reference always uses 256)")
      ->capture_default_str()
      ->check(CLI::Range(1, 4096));
  CLI::Option* warmup = cmd->add_option("--warmup", a->warmup, "Warm-up frames per case")->capture_default_str();
  cmd->add_flag("--quick", a->quick, "Tiny sweep for CI: each method once, sphere, bumps, 256x256, 3+5 frames");
  cmd->add_option("--out-dir", a->outDir, "Output folder (created; its parent must exist)")->capture_default_str();
  cmd->add_option("--device", a->device, "Vulkan device by index or part of its name (default: lavapipe)");
  return {cmd, [a, frames, warmup] {
            a->framesGiven = frames->count() > 0;
            a->warmupGiven = warmup->count() > 0;
            return runBench(*a);
          }};
}

}  // namespace wrinkle::cli
