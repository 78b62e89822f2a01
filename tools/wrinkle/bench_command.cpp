// wrinkle bench: sweeps bump methods (with their options: normal-map format, bump texture sampling,
// blinn-height filter, displaced segments) x precision x height functions x surfaces x resolutions
// and measures each case (docs/methods.md, "What is measured, and how"): median GPU and wall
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
#include "cli/outputs.h"
#include "cli/scene_options.h"
#include "cli/text_values.h"
#include "gpu/context.h"
#include "scene/procedural_scene.h"
#include "render/renderer.h"
#include "gpu/shader_compiler.h"

namespace fs = std::filesystem;

namespace wrinkle::cli {
namespace {

double secondsSince(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

struct BenchArgs {
  // Comma-separated lists; empty: the default (or --quick's).
  std::string methods, shapes, heights, sizes, formats, samplings, filters, segments, displacements, precisions;
  int frames = 20;
  int warmup = 3;
  int rounds = 1;
  bool quick = false;
  std::string outDir = "bench-out";
  SceneOptionValues scene;  // only --device: a sweep names its scenes with the list options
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
  auto s = parseImageSize("size", text);  // parseList names the option: not twice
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

bool usesNormalMap(BumpMethod m) { return m == BumpMethod::NormalMap || m == BumpMethod::NormalMapCotangent; }
bool usesBumpTexture(BumpMethod m) {
  return usesNormalMap(m) || m == BumpMethod::BlinnHeight || m == BumpMethod::SurfaceGradient;
}
Result<int> parseSegments(const std::string& text) {
  char* end = nullptr;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || v < 1 || v > 4096) return Error{"'" + text + "': segments must be 1 to 4096"};
  return int(v);
}

double median(std::vector<double> v) {
  std::erase_if(v, [](double x) { return std::isnan(x); });  // no timestamps: NaN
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
  std::vector<TextureSampling> samplings;
  std::vector<HeightFilter> filters;
  std::vector<int> segments;
  std::vector<Displacement> displacements;
  std::vector<ShadingPrecision> precisions;
};

// One measured case of a scene: a method with its options.
struct Case {
  BumpMethod method;
  NormalMapFormat format;
  TextureSampling sampling;
  HeightFilter filter;
  int segments;
  Displacement displacement;
  ShadingPrecision precision;
};

// The scene of one case: the scene's base with the case's method and options.
ProceduralSceneDesc sceneOf(ProceduralSceneDesc d, const Case& c) {
  d.method = c.method;
  d.normalMapFormat = c.format;
  d.bumpSampling = c.sampling;
  d.heightFilter = c.filter;
  d.displacedSegments = c.segments;
  d.displacement = c.displacement;
  d.precision = c.precision;
  return d;
}

// The row of one case in one scene, before anything is measured: what the case is, by name.
BenchRow rowOf(const Case& c, ShapeKind shape, HeightFunction height, Size size) {
  BenchRow r;
  r.method = bumpMethodName(c.method);
  if (usesNormalMap(c.method)) r.format = normalMapFormatName(c.format);
  if (usesBumpTexture(c.method) && !(c.method == BumpMethod::BlinnHeight && c.filter == HeightFilter::Gather))
    r.sampling = textureSamplingName(c.sampling);
  if (c.method == BumpMethod::BlinnHeight) r.filter = heightFilterName(c.filter);
  if (c.method == BumpMethod::Displaced) {
    // Tessellation builds base x level segments, which rounds a count the levels do not divide.
    r.segments = std::to_string(c.displacement == Displacement::Tessellation
                                    ? tessellationBaseFor(c.segments) * tessellationLevelFor(c.segments)
                                    : c.segments);
    r.displacement = displacementName(c.displacement);
  }
  r.precision = shadingPrecisionName(c.precision);
  r.shape = shapeName(shape);
  r.height = heightFunctionName(height);
  r.width = int(size.w);
  r.height_px = int(size.h);
  return r;
}

// Each method crossed with the options it has (and only those), then with the precisions.
std::vector<Case> casesOf(const Sweep& s) {
  std::vector<Case> out;
  for (ShadingPrecision precision : s.precisions)
    for (BumpMethod m : s.methods)
      for (NormalMapFormat format : usesNormalMap(m) ? s.formats : std::vector{s.formats[0]})
        for (TextureSampling sampling : usesBumpTexture(m) ? s.samplings : std::vector{s.samplings[0]})
          for (HeightFilter filter : m == BumpMethod::BlinnHeight ? s.filters : std::vector{s.filters[0]})
            for (Displacement disp : m == BumpMethod::Displaced ? s.displacements : std::vector{s.displacements[0]})
              for (int segments : m == BumpMethod::Displaced ? s.segments : std::vector{s.segments[0]}) {
                // A gather reads the top level with no filtering: the sampling does not change it.
                if (m == BumpMethod::BlinnHeight && filter == HeightFilter::Gather && sampling != s.samplings[0])
                  continue;
                out.push_back({m, format, sampling, filter, segments, disp, precision});
              }
  return out;
}

// Everything the user typed, checked before Vulkan starts; nothing is written on bad input.
Result<Sweep> parseSweep(BenchArgs& a) {
  if (a.quick) {
    if (!a.framesGiven) a.frames = 5;
    if (!a.warmupGiven) a.warmup = 3;
  }
  const bool q = a.quick;
  auto pick = [q](const std::string& given, const char* quick, const char* full) {
    return !given.empty() ? given : q ? quick : full;
  };
  const char* allMethods = "flat,blinn-analytic,blinn-height,normal-map,normal-map-cotangent,surface-gradient,displaced";
  Sweep s;
  auto m = parseList<BumpMethod>("--methods", pick(a.methods, allMethods, allMethods), parseBumpMethod);
  if (!m) return m.error();
  s.methods = *m;
  auto sh = parseList<ShapeKind>("--shapes", pick(a.shapes, "sphere", "sphere,plane,torus"), parseShape);
  if (!sh) return sh.error();
  s.shapes = *sh;
  auto he = parseList<HeightFunction>("--heights", pick(a.heights, "bumps", "bumps,sines,bricks"), parseHeightFunction);
  if (!he) return he.error();
  s.heights = *he;
  auto si = parseList<Size>("--sizes", pick(a.sizes, "256x256", "512x512,1024x1024,1920x1080"), parseSize);
  if (!si) return si.error();
  s.sizes = *si;
  auto fo = parseList<NormalMapFormat>("--formats", pick(a.formats, "rgb8", "rgb8,rg8,rgb16"), parseNormalMapFormat);
  if (!fo) return fo.error();
  s.formats = *fo;
  auto sa = parseList<TextureSampling>("--samplings", pick(a.samplings, "trilinear", "trilinear"),
                                       parseTextureSampling);
  if (!sa) return sa.error();
  s.samplings = *sa;
  auto fi = parseList<HeightFilter>("--height-filters", pick(a.filters, "central", "central"), parseHeightFilter);
  if (!fi) return fi.error();
  s.filters = *fi;
  auto se = parseList<int>("--displaced-segments", pick(a.segments, "64", "32,64,128,256"), parseSegments);
  if (!se) return se.error();
  s.segments = *se;
  auto di = parseList<Displacement>("--displacements", pick(a.displacements, "mesh,tessellation", "mesh,tessellation"),
                                    parseDisplacement);
  if (!di) return di.error();
  s.displacements = *di;
  auto pr = parseList<ShadingPrecision>("--precisions", pick(a.precisions, "fp32,fp16", "fp32,fp16"),
                                        parseShadingPrecision);
  if (!pr) return pr.error();
  s.precisions = *pr;
  if (a.rounds < 1 || a.rounds > 100) return Error{"--rounds " + std::to_string(a.rounds) + ": must be 1 to 100"};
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
         join(s.formats, normalMapFormatName) + " --samplings " + join(s.samplings, textureSamplingName) +
         " --height-filters " + join(s.filters, heightFilterName) + " --displaced-segments " +
         join(s.segments, [](int n) { return std::to_string(n); }) + " --displacements " +
         join(s.displacements, displacementName) + " --precisions " +
         join(s.precisions, shadingPrecisionName) + " --warmup " + std::to_string(a.warmup) + " --frames " +
         std::to_string(a.frames) + " --rounds " + std::to_string(a.rounds) + " --out-dir " + a.outDir;
}

// The device, with the axes it cannot run dropped before anything is measured (a warning each);
// a sweep left with nothing of an axis is refused.
Result<std::unique_ptr<Context>> openDevice(const BenchArgs& a, Sweep& s, int& failCode) {
  ContextOptions ctxOptions;  // no validation: it would be in the times
  ctxOptions.device = a.scene.device;
  failCode = ctxOptions.device.empty() ? kExitFailure : kExitBadInput;
  auto ctx = Context::create(ctxOptions);
  if (!ctx) return ctx;
  failCode = kExitBadInput;
  const Capabilities& caps = (*ctx)->capabilities();
  auto drop = [](auto& axis, auto value, const char* what) {
    const auto before = axis.size();
    std::erase(axis, value);
    if (axis.size() != before) warn(what);
  };
  if (!caps.shaderFloat16) drop(s.precisions, ShadingPrecision::Fp16, "the device lacks shaderFloat16: fp16 is not swept");
  if (!caps.tessellationShader)
    drop(s.displacements, Displacement::Tessellation, "the device lacks tessellationShader: tessellation is not swept");
  if (s.precisions.empty() || s.displacements.empty())
    return Error{"the device '" + (*ctx)->deviceSummary().name + "' can run none of the requested " +
                 (s.precisions.empty() ? "precisions" : "displacements")};
  return ctx;
}

// The references of one scene: the exact normal (on the base mesh and on each displaced one) and
// the displaced image (256 segments).
struct SceneReferences {
  RenderResult exact;
  std::map<std::pair<Displacement, int>, RenderResult> exactDisplaced;  // by geometry
  RenderResult displaced;
};

// One sweep in progress: what every scene of it shares.
struct BenchRun {
  const BenchArgs& a;
  const Sweep& s;
  Renderer render;
  std::vector<Case> cases;
  ShapeKind repShape;
  Clock::time_point start = Clock::now();
  int done = 0, total = 0;
  std::vector<BenchRow> rows;
  std::vector<BenchImage> images;

  Result<SceneReferences> references(const ProceduralSceneDesc& base, Size size) {
    SceneReferences refs;
    ProceduralSceneDesc d = base;
    d.method = BumpMethod::Exact;
    auto exact = render(d, size, true);
    if (!exact) return Error{"exact reference: " + exact.error().message};
    refs.exact = std::move(*exact);
    d.displaceMesh = true;
    if (std::find(s.methods.begin(), s.methods.end(), BumpMethod::Displaced) != s.methods.end())
      for (Displacement disp : s.displacements)
        for (int segments : s.segments) {
          d.displacement = disp;
          d.displacedSegments = segments;
          auto r = render(d, size, true);
          if (!r) return Error{"exact reference on the displaced geometry: " + r.error().message};
          refs.exactDisplaced.emplace(std::pair{disp, segments}, std::move(*r));
        }
    d = base;
    d.method = BumpMethod::Displaced;
    d.displacedSegments = 256;
    auto displaced = render(d, size, false);
    if (!displaced) return Error{"displaced reference: " + displaced.error().message};
    refs.displaced = std::move(*displaced);
    return refs;
  }

  // One picture per case, of the representative scene (the first height and size).
  bool pictured(const Case&, ShapeKind shape, HeightFunction height, Size size) const {
    return shape == repShape && height == s.heights[0] && size.w == s.sizes[0].w && size.h == s.sizes[0].h;
  }

  // Every case of the scene is timed once per round, the rounds interleaved, so that a slow spell
  // of the machine spreads over all cases instead of landing on one; each time is the median of
  // the rounds' medians. The first round also measures the errors.
  Status measureScene(ShapeKind shape, HeightFunction height, Size size) {
    ProceduralSceneDesc base;
    base.shape = shape;
    base.height.function = height;
    base.aspect = float(size.w) / float(size.h);
    const std::string where = std::string(shapeName(shape)) + " " + heightFunctionName(height) + " " +
                              std::to_string(size.w) + "x" + std::to_string(size.h);
    progress(done, total, "references, " + where, secondsSince(start));
    auto refs = references(base, size);
    if (!refs) return refs.error();

    const std::size_t groupStart = rows.size();
    for (const Case& c : cases) rows.push_back(rowOf(c, shape, height, size));
    struct Times {
      std::vector<double> gpu, wall, cpu, gpuAov;
    };
    std::vector<Times> times(cases.size());
    for (int round = 0; round < a.rounds; ++round)
      for (std::size_t i = 0; i < cases.size(); ++i) {
        const Case& c = cases[i];
        BenchRow& r = rows[groupStart + i];
        progress(done, total, benchLabel(r) + ", " + where + (round ? ", round " + std::to_string(round + 1) : ""),
                 secondsSince(start));
        const ProceduralSceneDesc d = sceneOf(base, c);
        auto timed = render(d, size, false, a.warmup, a.frames);  // no AOV: its cost is timed apart
        if (!timed) return Error{benchLabel(r) + ": " + timed.error().message};
        auto withAov = render(d, size, true, a.warmup, a.frames);
        if (!withAov) return Error{benchLabel(r) + ": " + withAov.error().message};
        times[i].gpu.push_back(median(timed->gpuMs));
        times[i].wall.push_back(median(timed->wallMs));
        times[i].cpu.push_back(median(timed->cpuMs));
        times[i].gpuAov.push_back(median(withAov->gpuMs));
        ++done;
        if (round > 0) continue;
        const RenderResult& truth =
            c.method == BumpMethod::Displaced ? refs->exactDisplaced.at({c.displacement, c.segments}) : refs->exact;
        r.normalError = normalAngleError(withAov->normals, truth.normals);
        r.psnr = psnrRgb8(timed->color, refs->displaced.color);
        r.ssim = ssimLuma8(timed->color, refs->displaced.color);
        if (pictured(c, shape, height, size))
          images.push_back({benchLabel(r) + ": " + where, timed->color, errorHeatMap(timed->color, refs->displaced.color)});
      }
    for (std::size_t i = 0; i < cases.size(); ++i) {
      BenchRow& r = rows[groupStart + i];
      r.gpuMs = median(times[i].gpu);
      r.wallMs = median(times[i].wall);
      r.cpuMs = median(times[i].cpu);
      r.gpuMsAov = median(times[i].gpuAov);
    }
    setFlatRatios(groupStart);
    return {};
  }

  // x flat: each time over flat's in the same scene at the same size and precision.
  void setFlatRatios(std::size_t groupStart) {
    std::map<std::string, const BenchRow*> flat;
    for (std::size_t i = groupStart; i < rows.size(); ++i)
      if (rows[i].method == "flat") flat[rows[i].precision] = &rows[i];
    for (std::size_t i = groupStart; i < rows.size(); ++i) {
      const BenchRow* f = flat.count(rows[i].precision) ? flat[rows[i].precision] : nullptr;
      rows[i].xFlat = f ? benchTime(rows[i]) / benchTime(*f) : NAN;
      rows[i].xFlatCpu = f ? rows[i].cpuMs / f->cpuMs : NAN;
    }
  }
};

void printRows(const BenchMeta& meta, const BenchArgs& a, const std::vector<BenchRow>& rows) {
  std::printf("wrinkle bench on %s (LP_NUM_THREADS %s), %d+%d frames\n", meta.device.c_str(), meta.lpThreads.c_str(),
              a.warmup, a.frames);
  std::printf("%-41s %-6s %-7s %-9s %8s %8s %8s %8s %6s %6s %8s %8s %8s %7s %6s\n", "case", "shape", "height",
              "size", "gpu_ms", "wall_ms", "aov_ms", "cpu_ms", "xflat", "xfcpu", "err_mean", "err_p95", "err_max",
              "psnr", "ssim");
  // A ratio to flat without a flat case in the sweep (--methods exact) is "-", not "nan".
  auto ratio = [](double v) {
    char text[16];
    if (std::isnan(v)) return std::string("-");
    std::snprintf(text, sizeof text, "%.2f", v);
    return std::string(text);
  };
  for (const BenchRow& r : rows)
    std::printf("%-41s %-6s %-7s %4dx%-4d %8.2f %8.2f %8.2f %8.2f %6s %6s %8.3f %8.3f %8.3f %7.2f %6.4f\n",
                benchLabel(r).c_str(), r.shape.c_str(), r.height.c_str(), r.width, r.height_px, r.gpuMs, r.wallMs,
                r.gpuMsAov, r.cpuMs, ratio(r.xFlat).c_str(), ratio(r.xFlatCpu).c_str(), r.normalError.mean,
                r.normalError.p95, r.normalError.max, r.psnr, r.ssim);
}

int runBench(BenchArgs a) {
  auto sweep = parseSweep(a);
  if (!sweep) return fail(sweep.error().message);
  Sweep& s = *sweep;
  // The output folder before any work: a sweep takes minutes.
  if (Status st = checkOutputFolder("--out-dir", a.outDir); !st) return fail(st.error().message);
  int failCode = kExitFailure;
  auto ctx = openDevice(a, s, failCode);
  if (!ctx) return fail(ctx.error().message, failCode);
  preloadImageIo();
  ShaderCompiler compiler({});

  const fs::path dir = fs::path(a.outDir).lexically_normal();
  const bool madeDir = !fs::exists(dir);
  std::error_code ec;
  if (madeDir && !fs::create_directory(dir, ec)) return fail("--out-dir '" + a.outDir + "': " + ec.message(), kExitFailure);
  auto failRun = [&](const std::string& message) {
    std::fprintf(stderr, "\n");
    if (madeDir) fs::remove_all(dir, ec);
    return fail(message, kExitFailure);
  };

  BenchRun run{.a = a, .s = s, .render = {**ctx, compiler}, .cases = casesOf(s), .repShape = s.shapes[0]};
  if (std::find(s.shapes.begin(), s.shapes.end(), ShapeKind::Sphere) != s.shapes.end()) run.repShape = ShapeKind::Sphere;
  run.total = int(run.cases.size() * s.shapes.size() * s.heights.size() * s.sizes.size()) * a.rounds;
  for (ShapeKind shape : s.shapes)
    for (HeightFunction height : s.heights)
      for (Size size : s.sizes)
        if (Status st = run.measureScene(shape, height, size); !st) return failRun(st.error().message);
  progress(run.done, run.total, "writing the report", secondsSince(run.start));
  std::fprintf(stderr, "\n");

  const char* lp = std::getenv("LP_NUM_THREADS");
  const BenchMeta meta{.device = (*ctx)->deviceSummary().name,
                       .lpThreads = lp && *lp ? lp : "default",
                       .command = commandLine(a, s),
                       .warmupFrames = a.warmup,
                       .timedFrames = a.frames};
  if (Status st = writeBenchOutputs(dir, meta, run.rows, run.images); !st) return failRun(st.error().message);
  printRows(meta, a, run.rows);
  std::printf("wrote %s (results.csv, results.json, report.html) in %.1f s\n", fs::absolute(dir).c_str(),
              secondsSince(run.start));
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
      "  wrinkle bench --methods normal-map,blinn-height --samplings trilinear,level0,nearest \\\n"
      "                --height-filters central,gather --sizes 1920x1080\n"
      "Each method is crossed with the options it has: --formats for the normal-map methods, --samplings\n"
      "for those with a bump texture, --height-filters for blinn-height, --displaced-segments and\n"
      "--displacements for displaced.");
  cmd->add_option("--methods", a->methods, "Comma-separated bump methods (default: all but exact)");
  cmd->add_option("--shapes", a->shapes,
                  "Comma-separated surfaces: plane, sphere, torus, cone (default: plane, sphere, torus)");
  cmd->add_option("--heights", a->heights, "Comma-separated height functions: bumps, sines, bricks (default: all)");
  cmd->add_option("--sizes", a->sizes, "Comma-separated resolutions (default 512x512,1024x1024,1920x1080)");
  cmd->add_option("--formats", a->formats, "Normal-map formats: rgb8, rg8, rgb16 (default: all)");
  cmd->add_option("--samplings", a->samplings, "Bump texture sampling: trilinear, level0, nearest (default trilinear)");
  cmd->add_option("--height-filters", a->filters, "blinn-height filters: forward, central, sobel, gather (default central)");
  cmd->add_option("--displaced-segments", a->segments,
                  "Segments of the displaced method's mesh (default 32,64,128,256; the image reference uses 256)");
  cmd->add_option("--displacements", a->displacements,
                  "displaced: mesh (CPU), tessellation (GPU; coarse mesh x level <= 8) (default both)");
  cmd->add_option("--precisions", a->precisions, "Shading precision: fp32, fp16 (default both)");
  CLI::Option* frames = cmd->add_option("--frames", a->frames, "Timed frames per case (median)")->capture_default_str();
  cmd->add_option("--rounds", a->rounds, "Time every case of a scene this many times, interleaved (median)")
      ->capture_default_str();
  CLI::Option* warmup = cmd->add_option("--warmup", a->warmup, "Warm-up frames per case")->capture_default_str();
  cmd->add_flag("--quick", a->quick, "Tiny sweep for CI: each method in fp32 and fp16, sphere, bumps, 256x256, 64 segments, 3+5 frames");
  cmd->add_option("--out-dir", a->outDir, "Output folder (created; its parent must exist)")->capture_default_str();
  addSceneOptions(*cmd, a->scene, kDeviceOptions);
  return {cmd, [a, frames, warmup] {
            a->framesGiven = frames->count() > 0;
            a->warmupGiven = warmup->count() > 0;
            return runBench(*a);
          }};
}

}  // namespace wrinkle::cli
