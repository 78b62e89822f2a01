// wrinkle bench: metrics and report writers (bench_report.h).
#include "bench_report.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <sstream>

#include "core/temporaries.h"

namespace fs = std::filesystem;

namespace wrinkle::cli {
namespace {

const std::uint8_t* rgba8(const ImageData& img, int x, int y) {
  return img.data<std::uint8_t>() + (std::size_t(y) * std::size_t(img.width) + std::size_t(x)) * 4;
}

std::vector<double> luma(const ImageData& img) {
  std::vector<double> out(std::size_t(img.width) * std::size_t(img.height));
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const std::uint8_t* p = rgba8(img, x, y);
      out[std::size_t(y) * std::size_t(img.width) + std::size_t(x)] = 0.299 * p[0] + 0.587 * p[1] + 0.114 * p[2];
    }
  return out;
}

// Separable Gaussian blur (11 taps, sigma 1.5), clamped at the borders.
std::vector<double> blur(const std::vector<double>& in, int w, int h) {
  std::array<double, 11> k{};
  double sum = 0;
  for (int i = 0; i < 11; ++i) sum += k[std::size_t(i)] = std::exp(-(i - 5) * (i - 5) / (2 * 1.5 * 1.5));
  for (double& v : k) v /= sum;
  std::vector<double> tmp(in.size()), out(in.size());
  auto at = [w](int x, int y) { return std::size_t(y) * std::size_t(w) + std::size_t(x); };
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      double s = 0;
      for (int i = 0; i < 11; ++i) s += k[std::size_t(i)] * in[at(std::clamp(x + i - 5, 0, w - 1), y)];
      tmp[at(x, y)] = s;
    }
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      double s = 0;
      for (int i = 0; i < 11; ++i) s += k[std::size_t(i)] * tmp[at(x, std::clamp(y + i - 5, 0, h - 1))];
      out[at(x, y)] = s;
    }
  return out;
}

// Numbers for CSV (empty when unknown) and JSON (null when not finite).
std::string fmt(double v, int precision = 3) {
  if (std::isnan(v)) return "";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", precision, v);
  return buf;
}
std::string json(double v, int precision = 4) { return std::isfinite(v) ? fmt(v, precision) : "null"; }
std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (static_cast<unsigned char>(c) >= 0x20) out += c;
  }
  return out + "\"";
}

std::string size(const BenchRow& r) { return std::to_string(r.width) + "x" + std::to_string(r.height_px); }
std::string label(const BenchRow& r) { return benchLabel(r); }


Result<std::string> pngDataUri(const fs::path& dir, const ImageData& img) {
  const fs::path tmp = dir / ".bench-image.png";
  if (Status s = writeImage(tmp, img); !s) return s.error();
  std::ifstream in(tmp, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  in.close();
  std::error_code ec;
  fs::remove(tmp, ec);
  static const char* abc = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out = "data:image/png;base64,";
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    std::uint32_t v = std::uint32_t(static_cast<unsigned char>(bytes[i])) << 16;
    if (i + 1 < bytes.size()) v |= std::uint32_t(static_cast<unsigned char>(bytes[i + 1])) << 8;
    if (i + 2 < bytes.size()) v |= std::uint32_t(static_cast<unsigned char>(bytes[i + 2]));
    out += abc[(v >> 18) & 63];
    out += abc[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? abc[(v >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? abc[v & 63] : '=';
  }
  return out;
}

const char* kColumns =
    "method,format,sampling,filter,segments,displacement,precision,surface,height,width,height_px,gpu_ms,wall_ms,"
    "gpu_ms_with_aov,cpu_ms,x_flat,x_flat_cpu,normal_err_mean_deg,normal_err_p95_deg,normal_err_max_deg,psnr_db,ssim";

std::string csv(const std::vector<BenchRow>& rows) {
  std::string out = std::string(kColumns) + "\n";
  for (const BenchRow& r : rows)
    out += r.method + "," + r.format + "," + r.sampling + "," + r.filter + "," + r.segments + "," + r.displacement + "," + r.precision +
           "," + r.shape + "," + r.height + "," + std::to_string(r.width) + "," + std::to_string(r.height_px) + "," +
           fmt(r.gpuMs) + "," + fmt(r.wallMs) + "," + fmt(r.gpuMsAov) + "," + fmt(r.cpuMs) + "," + fmt(r.xFlat, 2) + "," + fmt(r.xFlatCpu, 2) + "," +
           fmt(r.normalError.mean) + "," + fmt(r.normalError.p95) + "," + fmt(r.normalError.max) + "," +
           fmt(r.psnr, 2) + "," + fmt(r.ssim, 4) + "\n";
  return out;
}

std::string jsonDoc(const BenchMeta& m, const std::vector<BenchRow>& rows) {
  std::string out = "{\n  \"device\": " + quoted(m.device) + ",\n  \"lp_num_threads\": " + quoted(m.lpThreads) +
                    ",\n  \"command\": " + quoted(m.command) + ",\n  \"warmup_frames\": " +
                    std::to_string(m.warmupFrames) + ",\n  \"timed_frames\": " + std::to_string(m.timedFrames) +
                    ",\n  \"cases\": [";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const BenchRow& r = rows[i];
    out += std::string(i ? "," : "") + "\n    {\"method\": " + quoted(r.method) + ", \"surface\": " + quoted(r.shape) +
           ", \"height\": " + quoted(r.height) + ", \"format\": " + quoted(r.format) +
           ", \"sampling\": " + quoted(r.sampling) + ", \"filter\": " + quoted(r.filter) +
           ", \"segments\": " + quoted(r.segments) + ", \"displacement\": " + quoted(r.displacement) +
           ", \"precision\": " + quoted(r.precision) +
           ", \"width\": " + std::to_string(r.width) + ", \"height_px\": " + std::to_string(r.height_px) +
           ", \"gpu_ms\": " + json(r.gpuMs) + ", \"wall_ms\": " + json(r.wallMs) +
           ", \"gpu_ms_with_aov\": " + json(r.gpuMsAov) + ", \"cpu_ms\": " + json(r.cpuMs) +
           ", \"x_flat\": " + json(r.xFlat) + ", \"x_flat_cpu\": " + json(r.xFlatCpu) +
           ", \"normal_error_deg\": {\"mean\": " + json(r.normalError.mean) + ", \"p95\": " +
           json(r.normalError.p95) + ", \"max\": " + json(r.normalError.max) +
           ", \"pixels\": " + std::to_string(r.normalError.pixels) + "}, \"psnr_db\": " + json(r.psnr) +
           ", \"ssim\": " + json(r.ssim) + "}";
  }
  return out + "\n  ]\n}\n";
}

// The chart's frame: size, margins, and the log axes' ranges (decades of 10^lx0 .. 10^lx1 ms
// across, 10^ly0 .. 10^ly1 degrees up).
struct ChartFrame {
  double W = 900, H = 480, L = 70, R = 180, T = 40, B = 50;
  double lx0 = 0, lx1 = 1, ly0 = 0, ly1 = 1;
  double X(double t) const { return L + (std::log10(std::max(t, 1e-3)) - lx0) / (lx1 - lx0) * (W - L - R); }
  double Y(double e) const { return H - B - (std::log10(std::max(e, 1e-4)) - ly0) / (ly1 - ly0) * (H - T - B); }
};

ChartFrame frameFor(const std::vector<const BenchRow*>& pts) {
  double tmin = 1e300, tmax = 0, emin = 1e300, emax = 0;
  for (auto* p : pts) {
    tmin = std::min(tmin, benchTime(*p));
    tmax = std::max(tmax, benchTime(*p));
    if (p->normalError.mean > 0) emin = std::min(emin, p->normalError.mean);
    emax = std::max(emax, p->normalError.mean);
  }
  ChartFrame f;
  f.lx0 = std::floor(std::log10(std::max(tmin, 1e-3)) * 4) / 4;
  f.lx1 = std::max(std::ceil(std::log10(std::max(tmax, 1e-3)) * 4) / 4, f.lx0 + 0.25);
  f.ly0 = std::floor(std::log10(std::max(std::min(emin, emax), 1e-4)));
  f.ly1 = std::max(std::ceil(std::log10(std::max(emax, 1e-4))), f.ly0 + 1);
  return f;
}

// Axes, grid lines every quarter decade of time and at 1, 2, 5 of each decade of error, titles.
void chartAxes(std::ostringstream& s, const ChartFrame& f, const std::string& title) {
  const double W = f.W, H = f.H, L = f.L, R = f.R, T = f.T, B = f.B;
  s << "<svg xmlns='http://www.w3.org/2000/svg' width='" << W << "' height='" << H
    << "' font-family='sans-serif' font-size='12'><rect width='100%' height='100%' fill='white'/>"
    << "<text x='" << L << "' y='20' font-size='14' font-weight='bold'>" << htmlEscape(title) << "</text>"
    << "<line x1='" << L << "' y1='" << H - B << "' x2='" << W - R << "' y2='" << H - B << "' stroke='black'/>"
    << "<line x1='" << L << "' y1='" << T << "' x2='" << L << "' y2='" << H - B << "' stroke='black'/>";
  for (double lt = std::ceil(f.lx0 * 4) / 4; lt <= f.lx1 + 1e-9; lt += 0.25) {
    const double x = f.X(std::pow(10.0, lt));
    s << "<line x1='" << x << "' y1='" << T << "' x2='" << x << "' y2='" << H - B << "' stroke='#ddd'/>"
      << "<text x='" << x << "' y='" << H - B + 16 << "' text-anchor='middle'>" << fmt(std::pow(10.0, lt), 1)
      << "</text>";
  }
  for (double d = f.ly0; d < f.ly1 + 1e-9; d += 1)
    for (double m : {1.0, 2.0, 5.0}) {
      const double e = m * std::pow(10.0, d);
      if (std::log10(e) > f.ly1 + 1e-9) break;
      const double y = f.Y(e);
      s << "<line x1='" << L << "' y1='" << y << "' x2='" << W - R << "' y2='" << y << "' stroke='#ddd'/>"
        << "<text x='" << L - 6 << "' y='" << y + 4 << "' text-anchor='end'>" << fmt(e, e < 0.1 ? 3 : e < 1 ? 2 : 1)
        << "</text>";
    }
  s << "<text x='" << (L + W - R) / 2 << "' y='" << H - 12 << "' text-anchor='middle'>time per frame, ms (log; GPU "
    << "timestamps)</text><text transform='translate(16," << (T + H - B) / 2
    << ") rotate(-90)' text-anchor='middle'>mean normal error, degrees (log)</text>";
}

void chartLegend(std::ostringstream& s, const ChartFrame& f) {
  const double lx = f.W - 150, T = f.T;
  s << "<rect x='" << lx - 12 << "' y='" << T - 4 << "' width='158' height='64' fill='white' stroke='#ccc'/>"
    << "<circle cx='" << lx << "' cy='" << T + 10 << "' r='5' fill='#d62728'/><text x='" << lx + 10 << "' y='"
    << T + 14 << "'>Pareto front</text><circle cx='" << lx << "' cy='" << T + 30
    << "' r='4' fill='#1f77b4'/><text x='" << lx + 10 << "' y='" << T + 34
    << "'>dominated</text><circle cx='" << lx << "' cy='" << T + 50
    << "' r='4' fill='white' stroke='#1f77b4' stroke-width='1.5'/><text x='" << lx + 10 << "' y='" << T + 54
    << "'>hollow: fp16 (hover)</text>";
}

// Of points sorted by time, those more accurate than every faster one.
std::vector<const BenchRow*> paretoFront(const std::vector<const BenchRow*>& sorted) {
  std::vector<const BenchRow*> front;
  double best = std::numeric_limits<double>::infinity();
  for (auto* p : sorted)
    if (p->normalError.mean < best) {
      best = p->normalError.mean;
      front.push_back(p);
    }
  return front;
}

// Time (x, log) against mean normal error (y, log) for one scene at one size. The Pareto front (no
// other point both faster and more accurate) is joined by a line and labelled; the dominated points
// carry their label as a tooltip (the table has them all). Hollow markers: fp16.
std::string chart(const std::string& title, std::vector<const BenchRow*> pts) {
  std::sort(pts.begin(), pts.end(), [](auto* a, auto* b) { return benchTime(*a) < benchTime(*b); });
  const ChartFrame f = frameFor(pts);
  std::ostringstream s;
  chartAxes(s, f, title);
  const std::vector<const BenchRow*> front = paretoFront(pts);
  s << "<polyline fill='none' stroke='#d62728' stroke-width='2' points='";
  for (auto* p : front) s << f.X(benchTime(*p)) << "," << f.Y(p->normalError.mean) << " ";
  s << "'/>";
  // Labels to the right of their points, placed greedily (the front's first), one line lower or
  // higher where they would overlap one already placed; a label with no room is left to the tooltip.
  struct Box {
    double x0, x1, y0, y1;
  };
  std::vector<Box> placed;
  auto place = [&](double x, double y, const std::string& text, const char* colour) {
    const double w = 6.6 * double(text.size());
    for (double ly : {y + 4, y + 17, y - 9}) {  // beside the point, or one line below or above
      const Box b{x + 8, x + 8 + w, ly - 11, ly + 2};
      const bool free = std::none_of(placed.begin(), placed.end(), [&](const Box& o) {
        return b.x0 < o.x1 && o.x0 < b.x1 && b.y0 < o.y1 && o.y0 < b.y1;
      });
      if (!free || b.y1 > f.H - f.B) continue;
      placed.push_back(b);
      s << "<text x='" << b.x0 << "' y='" << ly << "' fill='" << colour << "'>" << htmlEscape(text) << "</text>";
      return;
    }
  };
  const auto onFront = [&](const BenchRow* p) { return std::find(front.begin(), front.end(), p) != front.end(); };
  for (auto* p : pts) {
    if (onFront(p)) continue;
    const bool fp16 = p->precision == "fp16";
    s << "<circle cx='" << f.X(benchTime(*p)) << "' cy='" << f.Y(p->normalError.mean) << "' r='4' fill='"
      << (fp16 ? "white" : "#1f77b4") << "' stroke='#1f77b4' stroke-width='1.5'><title>" << htmlEscape(label(*p)) << ": "
      << fmt(benchTime(*p), 2) << " ms, " << fmt(p->normalError.mean) << " deg</title></circle>";
  }
  for (auto* p : front) {
    const bool fp16 = p->precision == "fp16";
    s << "<circle cx='" << f.X(benchTime(*p)) << "' cy='" << f.Y(p->normalError.mean) << "' r='5' fill='"
      << (fp16 ? "white" : "#d62728") << "' stroke='#d62728' stroke-width='2'><title>" << htmlEscape(label(*p))
      << "</title></circle>";
    place(f.X(benchTime(*p)), f.Y(p->normalError.mean), label(*p), "black");
  }
  for (auto* p : pts)  // then the dominated fp32 points, in grey, where there is room
    if (!onFront(p) && p->precision != "fp16") place(f.X(benchTime(*p)), f.Y(p->normalError.mean), label(*p), "#555");
  chartLegend(s, f);
  s << "</svg>";
  return s.str();
}

// One chart per scene (surface, height, size), in the order the rows first name them.
std::vector<std::pair<std::string, std::string>> charts(const std::vector<BenchRow>& rows) {
  std::map<std::string, std::vector<const BenchRow*>> groups;
  std::vector<std::string> order;
  for (const BenchRow& r : rows) {
    const std::string key = r.shape + ", " + r.height + ", " + size(r);
    if (!groups.count(key)) order.push_back(key);
    groups[key].push_back(&r);
  }
  std::vector<std::pair<std::string, std::string>> out;
  for (const std::string& key : order) out.emplace_back(key, chart(key, groups[key]));
  return out;
}

Result<std::string> htmlDoc(const fs::path& dir, const BenchMeta& m, const std::vector<BenchRow>& rows,
                            const std::vector<BenchImage>& images) {
  std::ostringstream h;
  h << "<!DOCTYPE html><html><head><meta charset='utf-8'><title>wrinkle bench</title><style>"
       "body{font-family:sans-serif;margin:20px}table{border-collapse:collapse;font-size:13px}"
       "td,th{border:1px solid #ccc;padding:3px 6px;text-align:right}td:nth-child(-n+2){text-align:left}"
       "th{background:#eee}figure{display:inline-block;margin:6px;text-align:center}"
       "figure img{width:256px;image-rendering:pixelated;border:1px solid #999}.pair{display:inline-block;margin-right:16px}</style></head><body>"
    << "<h1>wrinkle bench</h1><p>Device: <b>" << htmlEscape(m.device) << "</b>; LP_NUM_THREADS: <b>"
    << htmlEscape(m.lpThreads) << "</b>; " << m.warmupFrames << " warm-up + " << m.timedFrames
    << " timed frames per case, medians per frame. Precision: the shading arithmetic (fp16 = float16_t for the "
       "normal's construction and Phong; inputs stay fp32). With AOV: the same case also writing the RGBA32F "
       "normal output. CPU ms: the process's CPU time per frame, all threads (on lavapipe the raster work "
       "itself, steadier than timestamps when other work shares the cores). Normal error: angle to the exact normal of the displaced surface per "
       "covered pixel (for <i>displaced</i>: to the exact normal on the same dense mesh). PSNR / SSIM: the lit "
       "8-bit sRGB image against the <i>displaced</i> render (256 segments).</p><p><code>"
    << htmlEscape(m.command) << "</code></p><h2>Results</h2>"
    << "<p>Case: the method and its options, which <code>results.csv</code> has in columns (tess: GPU "
       "tessellation; seg: segments of the displaced mesh).</p>"
    << "<table><tr><th>case</th><th>scene</th><th>resolution</th><th>GPU ms</th><th>wall ms</th>"
    << "<th>GPU ms with AOV</th><th>CPU ms</th><th>x flat</th><th>x flat (CPU)</th><th>err mean&deg;</th>"
    << "<th>err p95&deg;</th><th>err max&deg;</th><th>PSNR dB</th><th>SSIM</th></tr>";
  for (const BenchRow& r : rows)
    h << "<tr><td>" << htmlEscape(label(r)) << "</td><td>" << htmlEscape(r.shape + " " + r.height)
      << "</td><td>" << size(r) << "</td><td>" << fmt(r.gpuMs, 2) << "</td><td>" << fmt(r.wallMs, 2)
      << "</td><td>" << fmt(r.gpuMsAov, 2) << "</td><td>" << fmt(r.cpuMs, 2) << "</td><td>"
      << fmt(r.xFlat, 2) << "</td><td>" << fmt(r.xFlatCpu, 2) << "</td><td>"
      << fmt(r.normalError.mean) << "</td><td>" << fmt(r.normalError.p95) << "</td><td>"
      << fmt(r.normalError.max) << "</td><td>" << fmt(r.psnr, 2) << "</td><td>" << fmt(r.ssim, 4)
      << "</td></tr>";
  h << "</table><h2>Time against normal error</h2>";
  for (const auto& [key, svg] : charts(rows)) h << "<div>" << svg << "</div>";
  h << "<h2>Images and error heat maps</h2><p>Heat map: |luminance difference| to the displaced render, "
       "black (0) through purple, red and yellow to white (" << kHeatFullScale << "/255 or more).</p>";
  for (const BenchImage& img : images) {
    auto color = pngDataUri(dir, img.color);
    if (!color) return color.error();
    auto heat = pngDataUri(dir, img.heat);
    if (!heat) return heat.error();
    h << "<div class='pair'><h3>" << htmlEscape(img.label) << "</h3><figure><img src='" << *color << "'><figcaption>image</figcaption>"
      << "</figure><figure><img src='" << *heat << "'><figcaption>error heat map</figcaption></figure></div>";
  }
  h << "</body></html>\n";
  return h.str();
}

}  // namespace

std::string htmlEscape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '&') out += "&amp;";
    else if (c == '"') out += "&quot;";
    else out += c;
  }
  return out;
}

Status writeAtomic(const fs::path& path, const std::string& content) {
  Temporary tmp(temporaryPath(path));  // removed on failure, and by SIGINT
  {
    std::ofstream out(tmp.path(), std::ios::binary);
    out << content;
    if (!out.flush()) return Error{"cannot write '" + path.string() + "'"};
  }
  std::error_code ec;
  fs::rename(tmp.path(), path, ec);
  if (ec) return Error{"cannot rename to '" + path.string() + "': " + ec.message()};
  tmp.release();
  return {};
}

std::string benchLabel(const BenchRow& r) {
  std::string out = r.method;
  for (const std::string* option : {&r.format, &r.sampling, &r.filter})
    if (*option != "-") out += " " + *option;
  if (r.displacement == "tessellation") out += " tess";
  if (r.segments != "-") out += " " + r.segments + " seg";
  if (r.precision != "fp32") out += " " + r.precision;
  return out;
}

double psnrRgb8(const ImageData& a, const ImageData& b) {
  double se = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x)
      for (int c = 0; c < 3; ++c) {
        const double d = double(rgba8(a, x, y)[c]) - double(rgba8(b, x, y)[c]);
        se += d * d;
      }
  const double mse = se / (3.0 * a.width * a.height);
  return mse == 0 ? std::numeric_limits<double>::infinity() : 10 * std::log10(255.0 * 255.0 / mse);
}

double ssimLuma8(const ImageData& a, const ImageData& b) {
  const int w = a.width, h = a.height;
  const std::vector<double> x = luma(a), y = luma(b);
  std::vector<double> xx(x.size()), yy(x.size()), xy(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    xx[i] = x[i] * x[i];
    yy[i] = y[i] * y[i];
    xy[i] = x[i] * y[i];
  }
  const auto mx = blur(x, w, h), my = blur(y, w, h), sxx = blur(xx, w, h), syy = blur(yy, w, h), sxy = blur(xy, w, h);
  const double c1 = (0.01 * 255) * (0.01 * 255), c2 = (0.03 * 255) * (0.03 * 255);
  double sum = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double vx = sxx[i] - mx[i] * mx[i], vy = syy[i] - my[i] * my[i], cxy = sxy[i] - mx[i] * my[i];
    sum += (2 * mx[i] * my[i] + c1) * (2 * cxy + c2) /
           ((mx[i] * mx[i] + my[i] * my[i] + c1) * (vx + vy + c2));
  }
  return sum / double(x.size());
}

ImageData errorHeatMap(const ImageData& a, const ImageData& b) {
  ImageData out = ImageData::make(a.width, a.height, 4, PixelType::U8);
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      const std::uint8_t *p = rgba8(a, x, y), *q = rgba8(b, x, y);
      const double d = std::abs((0.299 * p[0] + 0.587 * p[1] + 0.114 * p[2]) - (0.299 * q[0] + 0.587 * q[1] + 0.114 * q[2]));
      const glm::u8vec3 c = heatColor(d / kHeatFullScale);
      std::uint8_t* o = out.data<std::uint8_t>() + (std::size_t(y) * std::size_t(a.width) + std::size_t(x)) * 4;
      o[0] = c.r, o[1] = c.g, o[2] = c.b, o[3] = 255;
    }
  return out;
}

void setFlatRatios(std::vector<BenchRow>& rows, std::size_t begin, std::size_t end) {
  std::map<std::string, const BenchRow*> flat;
  for (std::size_t i = begin; i < end; ++i)
    if (rows[i].method == "flat") flat[rows[i].precision] = &rows[i];
  for (std::size_t i = begin; i < end; ++i) {
    const BenchRow* f = flat.count(rows[i].precision) ? flat[rows[i].precision] : nullptr;
    rows[i].xFlat = f ? benchTime(rows[i]) / benchTime(*f) : NAN;
    rows[i].xFlatCpu = f ? rows[i].cpuMs / f->cpuMs : NAN;
  }
}

Status writeBenchOutputs(const fs::path& dir, const BenchMeta& meta, const std::vector<BenchRow>& rows,
                         const std::vector<BenchImage>& images) {
  auto page = htmlDoc(dir, meta, rows, images);
  if (!page) return page.error();
  if (Status s = writeAtomic(dir / "results.csv", csv(rows)); !s) return s;
  if (Status s = writeAtomic(dir / "results.json", jsonDoc(meta, rows)); !s) return s;
  // Each chart also as a standalone SVG (chart-sphere-bumps-1920x1080.svg), for the README.
  for (const auto& [key, svg] : charts(rows)) {
    std::string name = "chart-";
    for (char c : key) name += (c == ',' ? '-' : c == ' ' ? '\0' : c);
    name.erase(std::remove(name.begin(), name.end(), '\0'), name.end());
    if (Status s = writeAtomic(dir / (name + ".svg"), svg); !s) return s;
  }
  return writeAtomic(dir / "report.html", *page);
}

}  // namespace wrinkle::cli
