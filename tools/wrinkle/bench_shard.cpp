// wrinkle bench --shard K/N writes shard.json and its images; --merge reads them back
// (bench_report.h).
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "bench_report.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace wrinkle::cli {
namespace {

constexpr const char* kShardFormat = "wrinkle-bench-shard 1";

// Doubles as text at full precision: NaN and infinity survive the round trip.
std::string exact(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}
double number(const json& j) { return std::strtod(j.get<std::string>().c_str(), nullptr); }

json rowJson(const BenchRow& r, std::size_t number) {
  return {{"number", number},
          {"method", r.method},
          {"format", r.format},
          {"sampling", r.sampling},
          {"filter", r.filter},
          {"segments", r.segments},
          {"displacement", r.displacement},
          {"precision", r.precision},
          {"shape", r.shape},
          {"height", r.height},
          {"width", r.width},
          {"height_px", r.height_px},
          {"gpu_ms", exact(r.gpuMs)},
          {"wall_ms", exact(r.wallMs)},
          {"gpu_ms_with_aov", exact(r.gpuMsAov)},
          {"cpu_ms", exact(r.cpuMs)},
          {"err_pixels", r.normalError.pixels},
          {"err_mean", exact(r.normalError.mean)},
          {"err_p95", exact(r.normalError.p95)},
          {"err_max", exact(r.normalError.max)},
          {"psnr", exact(r.psnr)},
          {"ssim", exact(r.ssim)}};
}

BenchRow rowFrom(const json& j) {
  BenchRow r;
  r.method = j.at("method").get<std::string>();
  r.format = j.at("format").get<std::string>();
  r.sampling = j.at("sampling").get<std::string>();
  r.filter = j.at("filter").get<std::string>();
  r.segments = j.at("segments").get<std::string>();
  r.displacement = j.at("displacement").get<std::string>();
  r.precision = j.at("precision").get<std::string>();
  r.shape = j.at("shape").get<std::string>();
  r.height = j.at("height").get<std::string>();
  r.width = j.at("width").get<int>();
  r.height_px = j.at("height_px").get<int>();
  r.gpuMs = number(j.at("gpu_ms"));
  r.wallMs = number(j.at("wall_ms"));
  r.gpuMsAov = number(j.at("gpu_ms_with_aov"));
  r.cpuMs = number(j.at("cpu_ms"));
  r.normalError = {j.at("err_pixels").get<long>(), number(j.at("err_mean")),
                   number(j.at("err_p95")), number(j.at("err_max"))};
  r.psnr = number(j.at("psnr"));
  r.ssim = number(j.at("ssim"));
  return r;
}

struct LoadedShard {
  fs::path dir;
  BenchMeta meta;
  BenchShard shard;
  std::vector<BenchRow> rows;
  std::map<std::size_t, BenchImage> images;  // by row index
};

Result<LoadedShard> readShard(const fs::path& dir) {
  const std::string where = "--merge '" + dir.string() + "'";
  const std::string file = "--merge '" + (dir / "shard.json").string() + "'";
  if (!fs::is_directory(dir)) return Error{where + ": not a folder"};
  std::ifstream in(dir / "shard.json");
  if (!in)
    return Error{where +
                 ": no shard.json (not the --out-dir of a `wrinkle bench --shard K/N` run)"};
  LoadedShard out{.dir = dir};
  try {
    const json j = json::parse(in);
    if (j.at("format") != kShardFormat) return Error{file + ": not a " + kShardFormat + " file"};
    out.meta = {j.at("device").get<std::string>(), j.at("lp_num_threads").get<std::string>(),
                j.at("sweep").get<std::string>(), j.at("warmup_frames").get<int>(),
                j.at("timed_frames").get<int>()};
    out.shard = {j.at("sweep").get<std::string>(),
                 j.at("index").get<int>(),
                 j.at("count").get<int>(),
                 j.at("total_rows").get<std::size_t>(),
                 {},
                 {}};
    for (const json& r : j.at("rows")) {
      out.rows.push_back(rowFrom(r));
      out.shard.rowNumbers.push_back(r.at("number").get<std::size_t>());
    }
    for (const json& img : j.at("images")) {
      const auto row = img.at("row").get<std::size_t>();
      if (row >= out.rows.size())
        return Error{file + ": an image of row " + std::to_string(row) + ", which it lacks"};
      auto color = readImage(dir / img.at("color").get<std::string>());
      if (!color) return Error{where + ": " + color.error().message};
      auto heat = readImage(dir / img.at("heat").get<std::string>());
      if (!heat) return Error{where + ": " + heat.error().message};
      out.images[row] = {img.at("label").get<std::string>(), std::move(*color), std::move(*heat)};
    }
  } catch (const json::exception& e) {
    return Error{file + ": " + e.what()};
  }
  return out;
}

// The shards' rows in sweep order, each once; any gap or overlap is an error naming the shard.
Status checkCover(const std::vector<LoadedShard>& shards) {
  const LoadedShard& first = shards[0];
  std::set<int> indices;
  for (const LoadedShard& s : shards) {
    const std::string where = "--merge '" + s.dir.string() + "'";
    if (s.shard.sweep != first.shard.sweep)
      return Error{where + ": a shard of another sweep (`" + s.shard.sweep + "`, not `" +
                   first.shard.sweep + "`)"};
    if (s.shard.count != first.shard.count || s.shard.totalRows != first.shard.totalRows)
      return Error{where + ": shard " + std::to_string(s.shard.index) + "/" +
                   std::to_string(s.shard.count) + " of another split than '" + first.dir.string() +
                   "' (" + std::to_string(first.shard.index) + "/" +
                   std::to_string(first.shard.count) + ")"};
    if (!indices.insert(s.shard.index).second)
      return Error{where + ": shard " + std::to_string(s.shard.index) + "/" +
                   std::to_string(s.shard.count) + " given twice"};
  }
  for (int k = 1; k <= first.shard.count; ++k)
    if (!indices.count(k))
      return Error{"--merge: shard " + std::to_string(k) + "/" + std::to_string(first.shard.count) +
                   " is missing"};
  std::vector<int> seen(first.shard.totalRows, 0);
  for (const LoadedShard& s : shards)
    for (std::size_t n : s.shard.rowNumbers) {
      if (n >= seen.size() || seen[n]++)
        return Error{"--merge '" + s.dir.string() + "': row " + std::to_string(n) +
                     " is out of the sweep or twice"};
    }
  for (std::size_t n = 0; n < seen.size(); ++n)
    if (!seen[n])
      return Error{"--merge: row " + std::to_string(n) + " of the sweep is in no shard"};
  return {};
}

}  // namespace

Status writeBenchShard(const fs::path& dir, const BenchMeta& meta, const BenchShard& shard,
                       const std::vector<BenchRow>& rows, const std::vector<BenchImage>& images) {
  json j = {{"format", kShardFormat},
            {"sweep", shard.sweep},
            {"index", shard.index},
            {"count", shard.count},
            {"total_rows", shard.totalRows},
            {"device", meta.device},
            {"lp_num_threads", meta.lpThreads},
            {"warmup_frames", meta.warmupFrames},
            {"timed_frames", meta.timedFrames},
            {"rows", json::array()},
            {"images", json::array()}};
  for (std::size_t i = 0; i < rows.size(); ++i)
    j["rows"].push_back(rowJson(rows[i], shard.rowNumbers[i]));
  std::error_code ec;
  fs::create_directories(dir / "images", ec);
  if (ec) return Error{"cannot create '" + (dir / "images").string() + "': " + ec.message()};
  for (std::size_t i = 0; i < images.size(); ++i) {
    const std::string color = "images/" + std::to_string(i) + ".png",
                      heat = "images/" + std::to_string(i) + "-heat.png";
    if (Status s = writeImage(dir / color, images[i].color); !s) return s;
    if (Status s = writeImage(dir / heat, images[i].heat); !s) return s;
    j["images"].push_back({{"row", shard.imageRows[i]},
                           {"label", images[i].label},
                           {"color", color},
                           {"heat", heat}});
  }
  return writeAtomic(dir / "shard.json", j.dump(1) + "\n");
}

Result<MergedBench> mergeBenchShards(const std::vector<fs::path>& dirs) {
  std::vector<LoadedShard> shards;
  for (const fs::path& d : dirs) {
    auto s = readShard(d);
    if (!s) return s.error();
    shards.push_back(std::move(*s));
  }
  if (Status s = checkCover(shards); !s) return s.error();
  // Rows and images by their number in the sweep.
  std::map<std::size_t, std::pair<const LoadedShard*, std::size_t>> order;
  std::set<std::string> devices;
  for (const LoadedShard& s : shards) {
    for (std::size_t i = 0; i < s.rows.size(); ++i) order[s.shard.rowNumbers[i]] = {&s, i};
    devices.insert(s.meta.device);
  }
  MergedBench m{.meta = shards[0].meta};
  m.meta.device.clear();
  for (const std::string& d : devices) m.meta.device += (m.meta.device.empty() ? "" : " + ") + d;
  for (const auto& [number, at] : order) {
    m.rows.push_back(at.first->rows[at.second]);
    if (auto img = at.first->images.find(at.second); img != at.first->images.end())
      m.images.push_back(img->second);
  }
  // x flat again, scene by scene: a shard may have held a scene's flat row and not the others.
  std::size_t begin = 0;
  for (std::size_t i = 1; i <= m.rows.size(); ++i) {
    const auto scene = [&](std::size_t k) {
      const BenchRow& r = m.rows[k];
      return r.shape + "/" + r.height + "/" + std::to_string(r.width) + "x" +
             std::to_string(r.height_px);
    };
    if (i == m.rows.size() || scene(i) != scene(begin)) {
      setFlatRatios(m.rows, begin, i);
      begin = i;
    }
  }
  return m;
}

}  // namespace wrinkle::cli
