// wrinkle golden MANIFEST.json: render every case of a manifest in one process (one instance,
// device and shader compiler) and compare each with its goldens; or, with --bless, write them.
// Exit codes: 0 all pass, 1 any fails (or a render fails), 2 the manifest or a case is bad.
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <future>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "bench_report.h"
#include "core/heap.h"
#include "cli/command_line.h"
#include "cli/outputs.h"
#include "cli/scene_options.h"
#include "cli/text_values.h"
#include "commands.h"
#include "core/temporaries.h"
#include "golden_manifest.h"
#include "gpu/context.h"
#include "gpu/live_objects.h"
#include "gpu/shader_compiler.h"
#include "image/image_data.h"
#include "render/renderer.h"

namespace fs = std::filesystem;

namespace wrinkle::cli {
namespace {

struct GoldenArgs {
  std::string manifest;
  std::string outDir;
  std::string junit;
  std::string cases;
  std::string shard;
  bool bless = false;
  bool quiet = false;
  bool noReuse = false;
  bool stats = false;
  SceneOptionValues device;  // --device, --validation and --memory-budget only
};

// The bound a blessed procedural case's mean normal error (against the `exact` method, same
// scene) must stay within: the error class the README's ladder table states for each method at
// 256² or less, with room for the views a manifest may choose. `flat` states none (its error is
// the whole bump), nor does `exact` need one (it is the reference).
std::optional<double> blessBoundDeg(BumpMethod method) {
  switch (method) {
    case BumpMethod::BlinnAnalytic:
      return 0.25;  // second order in phi times curvature: <= 0.09 deg on the sphere at 0.04
    case BumpMethod::BlinnHeight:
    case BumpMethod::NormalMap:
    case BumpMethod::SurfaceGradient:
      return 1.0;  // texel and quantisation error: 0.03-0.4 deg measured
    case BumpMethod::NormalMapCotangent:
      return 2.0;  // the per-pixel frame's derivative noise: 0.6-0.8 deg measured
    case BumpMethod::Displaced:
      return 3.0;  // tessellation error: 2.2 deg at 16 segments, 0.07 at 128
    case BumpMethod::Flat:
    case BumpMethod::Exact:
      return std::nullopt;
  }
  return std::nullopt;
}

// One case, ready to render: its checked options and the scene they describe.
struct PreparedCase {
  const GoldenCase* c = nullptr;
  SceneOptions options;
};

// The case's render object through the same parser as `wrinkle render`'s command line, so a
// manifest takes exactly the options the CLI does, with the CLI's checks and messages.
Result<SceneOptions> caseOptions(const GoldenCase& c, const fs::path& manifest) {
  const std::string where = manifest.string() + ": case '" + c.name + "'";
  SceneOptionValues values;
  CLI::App app{"golden case"};
  addSceneOptions(app, values, kAllSceneOptions & ~(kDeviceOptions | kValidationOptions | kMemoryBudgetOption));
  std::vector<std::string> argv;
  for (const GoldenCase::Option& o : c.render) {
    if (!app.get_option_no_throw("--" + o.key))
      return Error{where + ".render." + o.key + ": not an option this runner takes (a `wrinkle render` scene option; "
                   "the runner writes the outputs and picks the device)"};
    argv.push_back("--" + o.key);
    if (o.value) argv.push_back(*o.value);
  }
  if (Status s = parseArguments(app, argv); !s) return Error{where + ".render: " + s.error().message};
  auto options = checkSceneOptions(values);
  if (!options) return Error{where + ".render: " + options.error().message};
  options->decodeImagesAtUpload = true;  // as `wrinkle render`: a case reads its images through textures only
  return options;
}

struct CaseResult {
  std::string name;
  bool passed = false;
  std::string message;  // why it failed, or what bless did
  double seconds = 0;
  std::optional<ImageComparison> colour;
  std::optional<AngleStats> normals;
  std::string actual, diff, normalsHeat;  // files in --out-dir, relative to it
  fs::path golden;
};

// Angle between two normal AOVs per covered pixel, false coloured: black 0, white at 2 degrees.
ImageData angleHeatMap(const ImageData& a, const ImageData& b) {
  ImageData out = ImageData::make(a.width, a.height, 3, PixelType::U8);
  const float* pa = a.data<float>();
  const float* pb = b.data<float>();
  for (std::size_t i = 0; i < std::size_t(a.width) * a.height; ++i) {
    if (pa[4 * i + 3] < 0.5f || pb[4 * i + 3] < 0.5f) continue;
    double d = 0;
    for (int k = 0; k < 3; ++k) d += double(pa[4 * i + k]) * pb[4 * i + k];
    const double deg = std::acos(std::clamp(d, -1.0, 1.0)) * 180.0 / M_PI;
    const double t = std::min(deg / 2.0, 1.0);
    auto* px = out.data<std::uint8_t>() + 3 * i;
    px[0] = std::uint8_t(255 * std::min(1.0, 2 * t));
    px[1] = std::uint8_t(255 * std::max(0.0, 2 * t - 1));
    px[2] = std::uint8_t(255 * (t > 0 ? 0.3 * (1 - t) : 0));
  }
  return out;
}

// Wall time of each stage over all cases (--stats), in milliseconds.
struct GoldenStageTimes {
  double readGolden = 0, scene = 0, compare = 0;
  StageTimes render;  // summed over the renders
  void add(const StageTimes& t) {
    render.pipelineMs += t.pipelineMs, render.uploadMs += t.uploadMs;
    render.drawMs += t.drawMs, render.readbackMs += t.readbackMs;
  }
};

class GoldenRun {
 public:
  GoldenRun(const GoldenArgs& a, Context& ctx, ShaderCompiler& compiler) : a_(a), ctx_(ctx), compiler_(compiler) {}

  /// Runs case i of `cases`. Comparing, it also starts reading case i + 1's golden and building
  /// its scene on a thread, beside this case's render and comparison.
  CaseResult run(const std::vector<PreparedCase>& cases, std::size_t i) {
    const PreparedCase& p = cases[i];
    CaseResult r{.name = p.c->name, .golden = p.c->golden};
    const auto start = Clock::now();
    Status s;
    if (a_.bless) {
      s = bless(p, r);
    } else {
      Inputs in = next_.valid() && nextIndex_ == i ? next_.get() : load(p);
      if (i + 1 < cases.size()) {
        nextIndex_ = i + 1;
        next_ = std::async(std::launch::async, [this, &next = cases[i + 1]] { return load(next); });
      }
      s = check(p, in, r);
    }
    if (!s) {
      r.passed = false;
      r.message = s.error().message;
    }
    r.seconds = msSince(start) / 1000.0;
    return r;
  }

  /// --bless writes all or none: each case's files are staged beside their goldens, and renamed
  /// into place only here, once every case passed; otherwise the destructor removes them.
  OutputBatch& blessed() { return blessed_; }
  const RenderCacheStats& reuse() const { return cache_.stats(); }
  const ProceduralBakeCache& bakes() const { return bakes_; }
  const GoldenStageTimes& times() const { return times_; }

 private:
  // A case's golden and scene (built only when the golden was read, as errors come in that order).
  struct Inputs {
    Result<ImageData> golden = Error{};
    Result<Scene> scene = Error{};
  };

  // On the case thread: only it uses bakes_ and these two times while a render runs.
  Inputs load(const PreparedCase& p) {
    Inputs in;
    auto start = Clock::now();
    in.golden = readImage(p.c->golden);
    times_.readGolden += msSince(start);
    if (in.golden) in.scene = buildScene(p.options);
    return in;
  }

  Result<Scene> buildScene(const SceneOptions& o) {
    const auto start = Clock::now();
    auto scene = wrinkle::buildScene(o, nullptr, nullptr, a_.noReuse ? nullptr : &bakes_);
    times_.scene += msSince(start);
    return scene;
  }

  // Every case's pipelines, textures and target from one cache (unless --no-reuse).
  Result<RenderResult> render(const Scene& scene, const SceneOptions& o, bool aov) {
    auto result = renderOffscreen(ctx_, compiler_, scene,
                                  {.width = o.width, .height = o.height, .normalAov = aov,
                                   .cache = a_.noReuse ? nullptr : &cache_});
    if (result) times_.add(result->times);
    return result;
  }

  Result<RenderResult> render(const SceneOptions& o, bool aov) {
    auto scene = buildScene(o);
    if (!scene) return scene.error();
    return render(*scene, o, aov);
  }

  Status check(const PreparedCase& p, Inputs& in, CaseResult& r) {
    const GoldenCase& c = *p.c;
    auto& golden = in.golden;
    if (!golden) return Error{golden.error().message + " (write it with --bless)"};
    if (!in.scene) return Error{"render failed: " + in.scene.error().message};
    auto result = render(*in.scene, p.options, !c.normalsGolden.empty());
    if (!result) return Error{"render failed: " + result.error().message};
    if (golden->width != int(p.options.width) || golden->height != int(p.options.height) || golden->channels != 4 ||
        golden->type != PixelType::U8)
      return Error{c.golden.string() + ": " + std::to_string(golden->width) + "x" + std::to_string(golden->height) +
                   " " + pixelTypeName(golden->type) + ", the render is " + std::to_string(p.options.width) + "x" +
                   std::to_string(p.options.height) + " 8-bit RGBA"};
    // OIIO compares in [0, 1]; half a code of slack keeps "at most N codes" exact under rounding.
    const double threshold = (c.tolerance.maxCodes + 0.5) / 255.0;
    const auto start = Clock::now();
    auto cmp = compareImages(result->color, *golden, threshold);
    times_.compare += msSince(start);
    if (!cmp) return cmp.error();
    r.colour = *cmp;
    const double fraction = double(cmp->failPixels) / double(cmp->pixels);
    std::ostringstream why;
    if (fraction > c.tolerance.maxFraction)
      why << cmp->failPixels << " pixels (" << 100.0 * fraction << "%) differ by more than " << c.tolerance.maxCodes
          << " codes (allowed " << 100.0 * c.tolerance.maxFraction << "%); largest " << std::lround(cmp->maxError * 255)
          << " codes at (" << cmp->maxX << ", " << cmp->maxY << ")";
    std::optional<ImageData> normalsHeat;
    if (!c.normalsGolden.empty()) {
      auto ng = readImage(c.normalsGolden);
      if (!ng) return Error{ng.error().message + " (write it with --bless)"};
      if (ng->width != result->normals.width || ng->height != result->normals.height || ng->channels != 4 ||
          ng->type != PixelType::F32)
        return Error{c.normalsGolden.string() + ": not a " + std::to_string(result->normals.width) + "x" +
                     std::to_string(result->normals.height) + " RGBA float normal AOV"};
      const AngleStats angles = normalAngleError(result->normals, *ng);
      r.normals = angles;
      if (angles.mean > c.tolerance.normalMeanDeg || angles.max > c.tolerance.normalMaxDeg) {
        why << (why.tellp() > 0 ? "; " : "") << "normals " << angles.mean << " deg mean, " << angles.max
            << " deg max (allowed " << c.tolerance.normalMeanDeg << " / " << c.tolerance.normalMaxDeg << ")";
        normalsHeat = angleHeatMap(result->normals, *ng);
      }
    }
    r.passed = why.tellp() == 0;
    r.message = why.str();
    if (!r.passed && !a_.outDir.empty()) {
      ImageData diff;  // only a failure's report shows it
      if (auto again = compareImages(result->color, *golden, threshold, &diff); !again) return again.error();
      return writeFailure(c, *result, diff, normalsHeat, r);
    }
    return {};
  }

  Status writeFailure(const GoldenCase& c, const RenderResult& result, const ImageData& diff,
                      const std::optional<ImageData>& normalsHeat, CaseResult& r) {
    const fs::path dir = a_.outDir;
    r.actual = c.name + ".actual.png";
    r.diff = c.name + ".diff.png";
    if (Status s = writeImage(dir / r.actual, result.color); !s) return s;
    if (Status s = writeImage(dir / r.diff, diff); !s) return s;
    if (normalsHeat) {
      r.normalsHeat = c.name + ".normals-diff.png";
      if (Status s = writeImage(dir / r.normalsHeat, *normalsHeat); !s) return s;
    }
    return {};
  }

  // Writes the goldens. A procedural case is checked first against the exact normal of its scene:
  // a golden must not record a method beyond the error it states.
  Status bless(const PreparedCase& p, CaseResult& r) {
    const GoldenCase& c = *p.c;
    const BumpMethod method = p.options.procedural.method;
    const bool checkable = p.c->procedural && blessBoundDeg(method).has_value();
    auto result = render(p.options, checkable || !c.normalsGolden.empty());
    if (!result) return Error{"render failed: " + result.error().message};
    std::string figure;
    if (checkable) {
      SceneOptions exact = p.options;
      exact.procedural.method = BumpMethod::Exact;
      exact.procedural.displaceMesh = method == BumpMethod::Displaced;  // the exact normal of that geometry
      auto truth = render(exact, true);
      if (!truth) return Error{"exact reference: " + truth.error().message};
      const AngleStats e = normalAngleError(result->normals, truth->normals);
      r.normals = e;
      std::ostringstream f;
      f << "{\"method\": \"" << bumpMethodName(method) << "\", \"normal_mean_deg\": " << e.mean
        << ", \"normal_p95_deg\": " << e.p95 << ", \"normal_max_deg\": " << e.max
        << ", \"bound_mean_deg\": " << *blessBoundDeg(method) << "}\n";
      figure = f.str();
      if (e.mean > *blessBoundDeg(method)) {
        std::ostringstream why;
        why << "refused: " << e.mean << " deg mean off the exact normal, beyond " << bumpMethodName(method)
            << "'s bound of " << *blessBoundDeg(method) << " deg";
        return Error{why.str()};
      }
    }
    if (Status s = blessed_.writeImage(c.golden, result->color); !s) return s;
    if (!c.normalsGolden.empty())
      if (Status s = blessed_.writeImage(c.normalsGolden, result->normals); !s) return s;
    fs::path figurePath = c.golden;
    figurePath.replace_extension(".error.json");
    if (!figure.empty())
      if (Status s = blessed_.writeText(figurePath, figure); !s) return s;
    r.passed = true;
    r.message = !p.c->procedural ? "blessed as rendered (a glTF scene has no exact reference)"
                : checkable      ? "blessed; " + figure.substr(0, figure.size() - 1)
                                 : "blessed as rendered (" + std::string(bumpMethodName(method)) + " states no bound)";
    return {};
  }

  const GoldenArgs& a_;
  Context& ctx_;
  ShaderCompiler& compiler_;
  RenderCache cache_;
  ProceduralBakeCache bakes_;  // the height and normal maps of the procedural cases
  OutputBatch blessed_;
  GoldenStageTimes times_;
  std::future<Inputs> next_;  // the next case's, being loaded
  std::size_t nextIndex_ = 0;
};

std::string xml(const std::string& s) { return htmlEscape(s); }

std::string junitXml(const std::vector<CaseResult>& results, const fs::path& manifest) {
  int failures = 0;
  double seconds = 0;
  for (const CaseResult& r : results) failures += r.passed ? 0 : 1, seconds += r.seconds;
  std::ostringstream x;
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites>\n<testsuite name=\"wrinkle golden "
    << xml(manifest.string()) << "\" tests=\"" << results.size() << "\" failures=\"" << failures << "\" time=\""
    << seconds << "\">\n";
  for (const CaseResult& r : results) {
    x << "  <testcase classname=\"golden\" name=\"" << xml(r.name) << "\" time=\"" << r.seconds << "\"";
    if (r.passed) {
      x << "/>\n";
    } else {
      x << ">\n    <failure message=\"" << xml(r.message) << "\"/>\n  </testcase>\n";
    }
  }
  x << "</testsuite>\n</testsuites>\n";
  return x.str();
}

std::string reportHtml(const std::vector<CaseResult>& results, const GoldenArgs& a) {
  std::ostringstream h;
  const fs::path outDir = fs::absolute(a.outDir);
  h << "<!doctype html><meta charset='utf-8'><title>wrinkle golden</title><style>body{font-family:sans-serif;"
       "max-width:100%}table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:2px 6px}"
       ".fail{color:#b00}img{max-width:30vw;image-rendering:pixelated}figure{display:inline-block;margin:4px}"
       "</style><h1>wrinkle golden</h1><p>"
    << htmlEscape(a.manifest) << (a.bless ? " (bless)" : "") << "</p><table><tr><th>case</th><th>result</th>"
    << "<th>max codes</th><th>pixels over</th><th>normals mean / max (deg)</th><th>note</th></tr>";
  for (const CaseResult& r : results) {
    h << "<tr><td>" << htmlEscape(r.name) << "</td><td class='" << (r.passed ? "" : "fail") << "'>"
      << (r.passed ? "pass" : "FAIL") << "</td><td>"
      << (r.colour ? std::to_string(std::lround(r.colour->maxError * 255)) : "") << "</td><td>"
      << (r.colour ? std::to_string(r.colour->failPixels) : "") << "</td><td>";
    if (r.normals) h << r.normals->mean << " / " << r.normals->max;
    h << "</td><td>" << htmlEscape(r.message) << "</td></tr>";
  }
  h << "</table>";
  for (const CaseResult& r : results) {
    if (r.actual.empty()) continue;
    const std::string golden = fs::relative(fs::absolute(r.golden), outDir).string();
    h << "<h2>" << htmlEscape(r.name) << "</h2><figure><img src='" << htmlEscape(golden)
      << "'><figcaption>golden</figcaption></figure><figure><img src='" << htmlEscape(r.actual)
      << "'><figcaption>actual</figcaption></figure><figure><img src='" << htmlEscape(r.diff)
      << "'><figcaption>|actual - golden| x 8</figcaption></figure>";
    if (!r.normalsHeat.empty())
      h << "<figure><img src='" << htmlEscape(r.normalsHeat)
        << "'><figcaption>normal angle, white at 2 deg</figcaption></figure>";
  }
  return h.str();
}

// Every selected case is checked before anything renders: a bad one stops the run with exit 2.
Result<std::vector<PreparedCase>> prepare(const GoldenArgs& a, const GoldenManifest& m) {
  auto selected = selectCases(m, a.cases);
  if (!selected) return selected.error();
  Shard shard;
  if (!a.shard.empty()) {
    auto s = parseShard(a.shard);
    if (!s) return s.error();
    shard = *s;
  }
  std::vector<PreparedCase> out;
  for (std::size_t i = 0; i < selected->size(); ++i) {
    if (!inShard(i, shard)) continue;
    auto options = caseOptions(*(*selected)[i], m.path);
    if (!options) return options.error();
    out.push_back({(*selected)[i], std::move(*options)});
  }
  return out;
}

// With --bless, also every golden of the selected cases: a folder they cannot be written to stops
// the run before anything renders.
Status checkOutputs(const GoldenArgs& a, const std::vector<PreparedCase>& cases) {
  if (a.bless)
    for (const PreparedCase& p : cases)
      for (const fs::path* golden : {&p.c->golden, &p.c->normalsGolden})
        if (!golden->empty())
          if (Status s = checkOutputPath("case '" + p.c->name + "': golden", *golden, {}); !s) return s;
  if (!a.outDir.empty()) {
    if (Status s = checkOutputFolder("--out-dir", a.outDir); !s) return s;
    std::error_code ec;
    fs::create_directories(a.outDir, ec);
    if (ec) return Error{"--out-dir '" + a.outDir + "': " + ec.message()};
  }
  if (!a.junit.empty()) return checkOutputPath("--junit", a.junit, {});  // any name
  return {};
}

// Whether a golden is in a format only OpenImageIO reads or writes (an EXR normal AOV): then its
// ~0.4 s load starts now, beside the first renders. PNG goldens never load it: libpng reads them
// and compareImages compares without it.
bool needsImageIo(const std::vector<PreparedCase>& cases) {
  for (const PreparedCase& p : cases)
    for (const fs::path* golden : {&p.c->golden, &p.c->normalsGolden})
      if (!golden->empty()) {
        std::string ext = golden->extension().string();
        std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char ch) { return char(std::tolower(ch)); });
        if (ext != ".png") return true;
      }
  return false;
}

void printProgress(bool terminal, bool quiet, std::size_t i, std::size_t n, const CaseResult& r) {
  if (terminal && !quiet) {
    std::fprintf(stderr, "\r[%zu/%zu] %-40.40s %s", i + 1, n, r.name.c_str(), r.passed ? "pass" : "FAIL");
    if (!r.passed) std::fprintf(stderr, "\n  %s\n", r.message.c_str());
    std::fflush(stderr);
  } else if (!quiet || !r.passed) {
    std::printf("%s %s%s%s\n", r.passed ? "pass" : "FAIL", r.name.c_str(), r.message.empty() ? "" : ": ",
                r.message.c_str());
    std::fflush(stdout);  // a line per case as it finishes, also into a pipe or a CI log
  }
}

int runGolden(const GoldenArgs& a) {
  const auto commandStart = Clock::now();
  auto manifest = readGoldenManifest(a.manifest);
  if (!manifest) return fail(manifest.error().message);
  auto cases = prepare(a, *manifest);
  if (!cases) return fail(cases.error().message);
  // A batch touches much more fresh memory than one render (the 20-case bench: 175 MB peak
  // resident against 83 MB for one case), each fresh 4 KiB page a fault (~20-25 us on this
  // project's VM): one heap for every thread, grown on huge pages, as `wrinkle render` has it
  // (core/heap.h), by 32 MB and 4 MB per case, up to 128 MB (the bench's 20 cases touch ~90 MB
  // more than one). Before any thread starts.
  preferHugePageHeap(std::min<std::size_t>(32 + 4 * cases->size(), 128) << 20);
  if (Status s = checkOutputs(a, *cases); !s) return fail(s.error().message);
  auto device = checkSceneOptions(a.device);
  if (!device) return fail(device.error().message);
  auto ctx = Context::create(device->context);
  if (!ctx) return fail(ctx.error().message, a.device.device.empty() ? kExitFailure : kExitBadInput);
  if (needsImageIo(*cases)) preloadImageIo();
  ShaderCompiler compiler({.diskCacheDir = defaultSpirvCacheDir()});
  GoldenRun run(a, **ctx, compiler);

  const bool terminal = ::isatty(STDERR_FILENO) != 0;
  std::vector<CaseResult> results;
  int failed = 0;
  installInterruptHandler(/*defer=*/true);  // SIGINT: stop after this case, report the finished ones
  for (std::size_t i = 0; i < cases->size() && !interruptRequested(); ++i) {
    results.push_back(run.run(*cases, i));
    failed += results.back().passed ? 0 : 1;
    printProgress(terminal, a.quiet, i, cases->size(), results.back());
    if (a.stats) std::printf("stats: case %zu, live Vulkan objects %s\n", i + 1, liveVulkanObjectsSummary().c_str());
  }
  if (terminal && !a.quiet) std::fprintf(stderr, "\n");
  if (!a.outDir.empty())
    if (Status s = writeAtomic(fs::path(a.outDir) / "report.html", reportHtml(results, a)); !s)
      return fail(s.error().message, kExitFailure);
  if (!a.junit.empty())
    if (Status s = writeAtomic(a.junit, junitXml(results, manifest->path)); !s) return fail(s.error().message, kExitFailure);
  std::printf("golden: %zu passed, %d failed%s\n", results.size() - std::size_t(failed), failed,
              a.bless ? " (bless)" : "");
  if (!a.noReuse && !a.quiet) {
    const RenderCacheStats& r = run.reuse();
    std::printf("golden: %zu cases, %d renders: created %d pipelines, %d textures, %d targets; reused %d, %d, %d; "
                "baked %d height or normal maps, reused %d\n",
                results.size(), r.targetsCreated + r.targetsReused, r.pipelinesCreated, r.texturesCreated,
                r.targetsCreated, r.pipelinesReused, r.texturesReused, r.targetsReused, run.bakes().baked(),
                run.bakes().reused());
  }
  if (a.stats) {
    const GoldenStageTimes& t = run.times();
    std::printf("stats: stages over %zu cases: read goldens %.1f ms, scenes %.1f ms (beside the renders when comparing), pipelines %.1f ms, upload %.1f ms, "
                "draw %.1f ms, readback %.1f ms, compare %.1f ms; the command %.0f ms so far\n",
                results.size(), t.readGolden, t.scene, t.render.pipelineMs, t.render.uploadMs, t.render.drawMs,
                t.render.readbackMs, t.compare, msSince(commandStart));
  }
  const std::string unblessed = a.bless ? "; no golden was written" : "";
  if (interruptRequested())
    return fail("interrupted after " + std::to_string(results.size()) + " of " + std::to_string(cases->size()) +
                    " cases (the reports hold those" + unblessed + ")",
                kExitInterrupted);
  if (const std::size_t messages = (*ctx)->validationMessageCount(); messages > 0)
    return fail(std::to_string(messages) + " validation messages (see above)" + unblessed, kExitFailure);
  if (a.bless && failed) return fail(std::to_string(failed) + (failed == 1 ? " case" : " cases") + " failed" + unblessed, kExitFailure);
  if (a.bless)
    if (Status s = run.blessed().commit(); !s) return fail(s.error().message, kExitFailure);
  return failed ? kExitFailure : kExitOk;
}

}  // namespace

Command addGoldenCommand(CLI::App& app) {
  auto a = std::make_shared<GoldenArgs>();
  CLI::App* cmd = app.add_subcommand("golden", "Render the cases of a manifest and compare them with their golden images");
  cmd->footer(
      "\nA manifest: {\"cases\": [{\"name\": \"sphere-nm\", \"render\": {\"shape\": \"sphere\", \"size\": \"128x128\"},\n"
      "  \"golden\": \"sphere-nm.png\", \"normals_golden\": \"sphere-nm.exr\",\n"
      "  \"tolerance\": {\"max_codes\": 5, \"max_fraction\": 0.001, \"normal_mean_deg\": 0.05, \"normal_max_deg\": 1}}]}\n"
      "render takes `wrinkle render`'s scene options by their long names; paths are relative to the manifest.\n"
      "Exit codes: 0 all pass, 1 any fails, 2 a bad manifest or case.");
  cmd->add_option("MANIFEST", a->manifest, "The manifest (.json)")->required();
  cmd->add_option("--out-dir", a->outDir, "For each failing case: NAME.actual.png, NAME.diff.png; and report.html");
  cmd->add_option("--junit", a->junit, "Write JUnit XML, one testcase per case");
  cmd->add_option("--cases", a->cases, "Only these cases (comma-separated names)");
  cmd->add_option("--shard", a->shard, "K/N: only the K-th of N disjoint slices of the cases");
  cmd->add_flag("--bless", a->bless, "Write the goldens of the selected cases instead of comparing: all or none (none when a case fails or the run is interrupted)");
  cmd->add_flag("--quiet", a->quiet, "Print only failures and the summary");
  cmd->add_flag("--stats", a->stats, "After each case, print the live Vulkan objects (a soak's figure); at the end, the time of each stage");
  cmd->add_flag("--no-reuse", a->noReuse,
                "Create every case's pipelines, textures and target anew (the images are the same; for checking that)");
  addSceneOptions(*cmd, a->device, kDeviceOptions | kValidationOptions | kMemoryBudgetOption);
  return {cmd, [a] { return runGolden(*a); }};
}

}  // namespace wrinkle::cli
