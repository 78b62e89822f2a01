// wrinkle bench, the measuring half that needs no GPU: image metrics (normal angle error, PSNR,
// SSIM, an error heat map) and the writers of results.csv, results.json and report.html.
#pragma once

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "core/error.h"
#include "image/image_data.h"
#include "image/normal_error.h"

namespace wrinkle::cli {

// The angle between two RGBA32F normal AOVs: AngleStats and normalAngleError (image/normal_error.h).

/// PSNR in dB over the R, G and B of two RGBA8 images (infinite when they are equal).
double psnrRgb8(const ImageData& a, const ImageData& b);
/// Mean SSIM (Wang et al. 2004: 11x11 Gaussian window, sigma 1.5, K1 0.01, K2 0.03) of the
/// luminance (Rec. 601 weights on the 8-bit sRGB values) of two RGBA8 images.
double ssimLuma8(const ImageData& a, const ImageData& b);
/// |luminance difference| per pixel, false coloured (black, purple, red, yellow, white); the scale
/// saturates at kHeatFullScale levels of 255.
constexpr double kHeatFullScale = 64.0;
ImageData errorHeatMap(const ImageData& a, const ImageData& b);

/// `s` with HTML's special characters escaped.
std::string htmlEscape(const std::string& s);
/// Writes `content` to a temporary name beside `path`, then renames it into place.
Status writeAtomic(const std::filesystem::path& path, const std::string& content);

struct BenchRow {
  std::string method, shape, height;
  // The method's options; "-" where the method has no such option: the normal map's format, the
  // bump texture's sampling, blinn-height's filter, and the displaced geometry's segments and kind
  // (mesh: displaced on the CPU; tessellation: on the GPU).
  std::string format = "-", sampling = "-", filter = "-", segments = "-", displacement = "-";
  std::string precision = "fp32";
  int width = 0, height_px = 0;
  double gpuMs = 0, wallMs = 0;  // medians per frame; gpuMs NaN without timestamps
  double gpuMsAov = 0;           // the same with the normal AOV written (its cost), NaN without timestamps
  double cpuMs = 0;              // median process CPU time per frame (RenderResult::cpuMs)
  double xFlatCpu = 0;           // cpuMs over flat's
  double xFlat = 0;              // GPU (or wall) time over flat's (same scene, size and precision); NaN without flat
  AngleStats normalError;
  double psnr = 0, ssim = 0;
};

/// The time a row is compared by: GPU (timestamps), or wall time where the device has none.
inline double benchTime(const BenchRow& r) { return std::isnan(r.gpuMs) ? r.wallMs : r.gpuMs; }

/// The method with its options, e.g. "normal-map rg8 level0 fp16" (what the chart and images show).
std::string benchLabel(const BenchRow& r);

struct BenchMeta {
  std::string device, lpThreads, command;
  int warmupFrames = 0, timedFrames = 0;
};

/// One method's picture for the report: its render and its heat map against the displaced one.
struct BenchImage {
  std::string label;
  ImageData color, heat;
};

/// x flat for rows [begin, end), one scene: each time over flat's at the same precision (NaN where
/// the scene has no flat row).
void setFlatRatios(std::vector<BenchRow>& rows, std::size_t begin, std::size_t end);

/// Writes results.csv, results.json and report.html into `dir` (each to a temporary name first,
/// then renamed); the images go into the page as base64 PNG data URIs.
Status writeBenchOutputs(const std::filesystem::path& dir, const BenchMeta& meta,
                         const std::vector<BenchRow>& rows, const std::vector<BenchImage>& images);

/// A shard's part of a sweep (`wrinkle bench --shard K/N`): the rows it measured, numbered in the
/// whole sweep's order, so that `wrinkle bench --merge` can put the shards together again.
struct BenchShard {
  std::string sweep;  // the sweep's command line without --shard and --out-dir
  int index = 1, count = 1;
  std::size_t totalRows = 0;              // rows of the whole sweep
  std::vector<std::size_t> rowNumbers;    // per row
  std::vector<std::size_t> imageRows;     // per image: the index of its row
};

/// Writes `dir`/shard.json (every row's values at full precision) and the images as
/// `dir`/images/N.png and N-heat.png.
Status writeBenchShard(const std::filesystem::path& dir, const BenchMeta& meta, const BenchShard& shard,
                       const std::vector<BenchRow>& rows, const std::vector<BenchImage>& images);

/// The merge of the shards in `dirs` (each the --out-dir of a --shard run): the sweep's rows and
/// images in the order one unsharded run gives, with x flat taken again over the merged rows.
/// Errors, each naming the folder: no shard.json, a file that does not parse, shards of
/// different sweeps or counts, a shard given twice, a row missing.
struct MergedBench {
  BenchMeta meta;  // command: the sweep's, without --out-dir
  std::vector<BenchRow> rows;
  std::vector<BenchImage> images;
};
Result<MergedBench> mergeBenchShards(const std::vector<std::filesystem::path>& dirs);

}  // namespace wrinkle::cli
