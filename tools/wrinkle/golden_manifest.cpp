#include "golden_manifest.h"

#include <fstream>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli/inputs.h"

namespace fs = std::filesystem;
using Json = nlohmann::json;

namespace wrinkle::cli {
namespace {

// A case name becomes file names (<name>.actual.png): letters, digits, '-', '_' and '.' only.
bool fileSafe(const std::string& name) {
  if (name.empty() || name.size() > 128 || name[0] == '.') return false;
  for (char c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.')) return false;
  return true;
}

// A render option's value as the command line would take it.
Result<std::string> optionValue(const Json& v, const std::string& where) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number_integer()) return std::to_string(v.get<long long>());
  if (v.is_number()) {
    std::ostringstream out;
    out.precision(9);
    out << v.get<double>();
    return out.str();
  }
  if (v.is_array() && !v.empty()) {
    std::string joined;
    for (const Json& x : v) {
      if (!x.is_number()) return Error{where + ": an array must hold numbers only (e.g. [0, 1, 2] for x,y,z)"};
      std::ostringstream out;
      out.precision(9);
      out << x.get<double>();
      if (!joined.empty()) joined += ',';
      joined += out.str();
    }
    return joined;
  }
  return Error{where + ": must be a string, a number, a boolean or an array of numbers, not " + std::string(v.type_name())};
}

Result<double> number(const Json& obj, const char* key, double fallback, double lo, double hi, const std::string& where) {
  if (!obj.contains(key)) return fallback;
  const Json& v = obj.at(key);
  if (!v.is_number()) return Error{where + "." + key + ": must be a number"};
  const double x = v.get<double>();
  if (!(x >= lo && x <= hi)) return Error{where + "." + key + ": must be " + std::to_string(lo) + " to " + std::to_string(hi)};
  return x;
}

Result<GoldenTolerance> readTolerance(const Json& c, const std::string& where) {
  GoldenTolerance t;
  if (!c.contains("tolerance")) return t;
  const Json& obj = c.at("tolerance");
  const std::string at = where + ".tolerance";
  if (!obj.is_object()) return Error{at + ": must be an object"};
  static const std::set<std::string> known = {"max_codes", "max_fraction", "normal_mean_deg", "normal_max_deg"};
  for (const auto& [key, value] : obj.items())
    if (!known.count(key)) return Error{at + "." + key + ": unknown key (max_codes, max_fraction, normal_mean_deg, normal_max_deg)"};
  auto codes = number(obj, "max_codes", t.maxCodes, 0, 255, at);
  auto fraction = number(obj, "max_fraction", t.maxFraction, 0, 1, at);
  auto mean = number(obj, "normal_mean_deg", t.normalMeanDeg, 0, 180, at);
  auto max = number(obj, "normal_max_deg", t.normalMaxDeg, 0, 180, at);
  for (const auto* r : {&codes, &fraction, &mean, &max})
    if (!*r) return r->error();
  if (*codes != double(int(*codes))) return Error{at + ".max_codes: must be a whole number"};
  t.maxCodes = int(*codes);
  t.maxFraction = *fraction;
  t.normalMeanDeg = *mean;
  t.normalMaxDeg = *max;
  return t;
}

Result<fs::path> imagePath(const Json& c, const char* key, const char* ext, const fs::path& dir, const std::string& where) {
  const Json& v = c.at(key);
  if (!v.is_string() || v.get<std::string>().empty()) return Error{where + "." + key + ": must be a file name"};
  fs::path p = v.get<std::string>();
  if (p.extension() != ext) return Error{where + "." + key + ": '" + p.string() + "' must end in " + ext};
  return p.is_absolute() ? p : dir / p;
}

Result<GoldenCase> readCase(const Json& c, std::size_t index, const fs::path& dir, const std::string& file) {
  std::string where = file + ": cases[" + std::to_string(index) + "]";
  if (!c.is_object()) return Error{where + ": must be an object"};
  static const std::set<std::string> known = {"name", "render", "golden", "normals_golden", "tolerance"};
  for (const auto& [key, value] : c.items())
    if (!known.count(key)) return Error{where + "." + key + ": unknown key (name, render, golden, normals_golden, tolerance)"};
  GoldenCase gc;
  if (!c.contains("name") || !c.at("name").is_string()) return Error{where + ".name: missing, or not a string"};
  gc.name = c.at("name").get<std::string>();
  if (!fileSafe(gc.name))
    return Error{where + ".name '" + gc.name + "': use letters, digits, '-', '_' and '.' (it names the case's files)"};
  where = file + ": case '" + gc.name + "'";
  if (!c.contains("render") || !c.at("render").is_object()) return Error{where + ".render: missing, or not an object"};
  for (const auto& [key, value] : c.at("render").items()) {
    if (value.is_boolean()) {  // a flag: given when true, as if absent when false
      if (value.get<bool>()) gc.render.push_back({key, std::nullopt});
      continue;
    }
    auto v = optionValue(value, where + ".render." + key);
    if (!v) return v.error();
    GoldenCase::Option o{key, *v};
    if ((key == "scene" || key == "normal-map") && o.value && !fs::path(*o.value).is_absolute())
      o.value = (dir / *o.value).lexically_normal().string();
    if (key == "scene") gc.procedural = false;
    gc.render.push_back(std::move(o));
  }
  if (!c.contains("golden")) return Error{where + ".golden: missing (the PNG this case must match)"};
  auto golden = imagePath(c, "golden", ".png", dir, where);
  if (!golden) return golden.error();
  gc.golden = *golden;
  if (c.contains("normals_golden")) {
    auto normals = imagePath(c, "normals_golden", ".exr", dir, where);
    if (!normals) return normals.error();
    gc.normalsGolden = *normals;
  }
  auto tolerance = readTolerance(c, where);
  if (!tolerance) return tolerance.error();
  gc.tolerance = *tolerance;
  return gc;
}

}  // namespace

Result<GoldenManifest> parseGoldenManifest(const std::string& text, const fs::path& path) {
  const std::string file = path.string();
  Json root;
  try {
    root = Json::parse(text);
  } catch (const Json::exception& e) {  // its message names the byte
    return Error{file + ": not valid JSON: " + e.what()};
  }
  if (!root.is_object()) return Error{file + ": the manifest must be a JSON object with \"cases\""};
  for (const auto& [key, value] : root.items())
    if (key != "cases" && key != "comment") return Error{file + ": " + key + ": unknown key (cases, comment)"};
  if (!root.contains("cases") || !root.at("cases").is_array()) return Error{file + ": cases: missing, or not an array"};
  const Json& cases = root.at("cases");
  if (cases.empty()) return Error{file + ": cases: the manifest has no case"};
  if (cases.size() > kMaxGoldenCases)
    return Error{file + ": cases: " + std::to_string(cases.size()) + " cases, more than the limit of " +
                 std::to_string(kMaxGoldenCases)};
  GoldenManifest m{.path = path};
  const fs::path dir = path.parent_path().empty() ? fs::path(".") : path.parent_path();
  std::set<std::string> names;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    auto c = readCase(cases[i], i, dir, file);
    if (!c) return c.error();
    if (!names.insert(c->name).second) return Error{file + ": cases[" + std::to_string(i) + "].name '" + c->name + "': used twice"};
    m.cases.push_back(std::move(*c));
  }
  return m;
}

Result<GoldenManifest> readGoldenManifest(const fs::path& path) {
  if (Status s = checkInputFile("MANIFEST", path); !s) return s.error();
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error{path.string() + ": no such file, or not readable"};
  std::ostringstream text;
  text << in.rdbuf();
  return parseGoldenManifest(text.str(), path);
}

Result<std::vector<const GoldenCase*>> selectCases(const GoldenManifest& m, const std::string& names) {
  std::vector<const GoldenCase*> out;
  if (names.empty()) {
    for (const GoldenCase& c : m.cases) out.push_back(&c);
    return out;
  }
  std::set<std::string> wanted;
  std::stringstream list(names);
  for (std::string name; std::getline(list, name, ',');) {
    if (name.empty()) continue;
    bool found = false;
    for (const GoldenCase& c : m.cases) found = found || c.name == name;
    if (!found) return Error{"--cases: no case named '" + name + "' in " + m.path.string()};
    wanted.insert(name);
  }
  for (const GoldenCase& c : m.cases)
    if (wanted.count(c.name)) out.push_back(&c);
  if (out.empty()) return Error{"--cases: names no case"};
  return out;
}

Result<Shard> parseShard(const std::string& text) {
  Shard s;
  char slash = 0, extra = 0;
  std::istringstream in(text);
  if (!(in >> s.index >> slash >> s.count) || slash != '/' || (in >> extra) || s.count < 1 || s.index < 1 ||
      s.index > s.count || s.count > 10000)
    return Error{"--shard '" + text + "': give K/N with 1 <= K <= N <= 10000 (e.g. 2/4)"};
  return s;
}

bool inShard(std::size_t caseIndex, Shard shard) {
  return caseIndex % std::size_t(shard.count) == std::size_t(shard.index - 1);
}

}  // namespace wrinkle::cli
