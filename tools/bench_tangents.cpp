// wrinkle-bench-tangents: tangent generation throughput against the reference MikkTSpace (npm),
// on the same 1M-triangle mesh in the same run. A benchmark that prints numbers, not a test.
//
//   build/bin/wrinkle-bench-tangents [--segments U V] [--runs N] [--keep]
//
// It writes a UV sphere as .gltf + .bin, times `wrinkle tangents` on it as a user runs it (process
// start, load, generate, write .glb), times generateTangents alone in process, and runs the npm
// reference (tests/oracle, `npm ci --prefix tests/oracle`) on the same unwelded triangles: module
// load + generate, as the reference's own timer reports.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "scene/shapes.h"
#include "geometry/tangents.h"

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

double msSince(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

template <class T>
void writeRaw(const fs::path& path, const std::vector<T>& v) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(v.data()), std::streamsize(v.size() * sizeof(T)));
}

// A minimal glTF 2.0 file: one primitive with POSITION, NORMAL, TEXCOORD_0 and u32 indices.
void writeGltf(const fs::path& gltf, const wrinkle::MeshData& m) {
  const fs::path bin = fs::path(gltf).replace_extension(".bin");
  std::ofstream b(bin, std::ios::binary);
  auto put = [&](const void* p, std::size_t n) { b.write(static_cast<const char*>(p), std::streamsize(n)); };
  const std::size_t n = m.vertexCount(), np = n * 12, nu = n * 8, ni = m.indices.size() * 4;
  put(m.positions.data(), np);
  put(m.normals.data(), np);
  put(m.uvs.data(), nu);
  put(m.indices.data(), ni);
  b.close();
  glm::vec3 lo(1e30f), hi(-1e30f);
  for (const auto& p : m.positions) lo = glm::min(lo, p), hi = glm::max(hi, p);
  char json[4096];
  std::snprintf(json, sizeof json, R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],
"nodes":[{"mesh":0}],"meshes":[{"primitives":[{"attributes":{"POSITION":0,"NORMAL":1,"TEXCOORD_0":2},"indices":3}]}],
"buffers":[{"uri":"%s","byteLength":%zu}],
"bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":%zu},{"buffer":0,"byteOffset":%zu,"byteLength":%zu},
{"buffer":0,"byteOffset":%zu,"byteLength":%zu},{"buffer":0,"byteOffset":%zu,"byteLength":%zu}],
"accessors":[{"bufferView":0,"componentType":5126,"count":%zu,"type":"VEC3","min":[%g,%g,%g],"max":[%g,%g,%g]},
{"bufferView":1,"componentType":5126,"count":%zu,"type":"VEC3"},{"bufferView":2,"componentType":5126,"count":%zu,"type":"VEC2"},
{"bufferView":3,"componentType":5125,"count":%zu,"type":"SCALAR"}]})",
                bin.filename().c_str(), np * 2 + nu + ni, np, np, np, 2 * np, nu, 2 * np + nu, ni, n, lo.x, lo.y,
                lo.z, hi.x, hi.y, hi.z, n, n, m.indices.size());
  std::ofstream(gltf) << json;
}

}  // namespace

int main(int argc, char** argv) {
  int segU = 1000, segV = 501, runs = 3;
  bool keep = false;  // leave the work folder (mesh.gltf, out.glb, ...) for profiling
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--segments" && i + 2 < argc) segU = std::atoi(argv[++i]), segV = std::atoi(argv[++i]);
    else if (a == "--runs" && i + 1 < argc) runs = std::atoi(argv[++i]);
    else if (a == "--keep") keep = true;
    else { std::fprintf(stderr, "usage: wrinkle-bench-tangents [--segments U V] [--runs N] [--keep]\n"); return 2; }
  }
  const fs::path self = fs::canonical("/proc/self/exe").parent_path();
  const fs::path oracle = fs::path(WRINKLE_SOURCE_DIR) / "tests" / "oracle";
  const fs::path work = fs::temp_directory_path() / ("wrinkle-bench-tangents-" + std::to_string(getpid()));
  fs::create_directories(work);

  const wrinkle::MeshData mesh = wrinkle::makeSphere({.radius = 1.0f, .segmentsU = segU, .segmentsV = segV}, false);
  const std::size_t tris = mesh.triangleCount();
  std::printf("mesh: UV sphere %dx%d, %zu triangles, %zu vertices\n", segU, segV, tris, mesh.vertexCount());

  double inProcess = 1e30;
  for (int r = 0; r < runs; ++r) {
    auto t0 = Clock::now();
    wrinkle::MeshData out = wrinkle::generateTangents(mesh);
    inProcess = std::min(inProcess, msSince(t0));
  }

  writeGltf(work / "mesh.gltf", mesh);
  double cli = 1e30;
  const std::string cmd = "'" + (self / "wrinkle").string() + "' tangents --quiet '" + (work / "mesh.gltf").string() +
                          "' '" + (work / "out.glb").string() + "'";
  for (int r = 0; r < runs; ++r) {
    auto t0 = Clock::now();
    if (std::system(cmd.c_str()) != 0) { std::fprintf(stderr, "failed: %s\n", cmd.c_str()); return 1; }
    cli = std::min(cli, msSince(t0));
  }

  // The reference works on unwelded triangles: one corner per index.
  std::vector<float> p, n, uv;
  for (std::uint32_t i : mesh.indices) {
    p.insert(p.end(), {mesh.positions[i].x, mesh.positions[i].y, mesh.positions[i].z});
    n.insert(n.end(), {mesh.normals[i].x, mesh.normals[i].y, mesh.normals[i].z});
    uv.insert(uv.end(), {mesh.uvs[i].x, mesh.uvs[i].y});
  }
  writeRaw(work / "p.f32", p);
  writeRaw(work / "n.f32", n);
  writeRaw(work / "uv.f32", uv);
  const std::string node = "node '" + (oracle / "mikktspace_oracle.js").string() + "' '" + (work / "p.f32").string() +
                           "' '" + (work / "n.f32").string() + "' '" + (work / "uv.f32").string() + "' '" +
                           (work / "t.f32").string() + "' --time > '" + (work / "npm.json").string() + "'";
  double npm = -1;
  if (std::system(node.c_str()) == 0) {
    std::ifstream in(work / "npm.json");
    std::string s((std::istreambuf_iterator<char>(in)), {});
    auto k = s.find("\"loadAndGenerateMs\":");
    if (k != std::string::npos) npm = std::atof(s.c_str() + k + 20);
  } else {
    std::fprintf(stderr, "npm reference failed: run npm ci --prefix tests/oracle\n");
  }
  if (keep) std::printf("kept %s\n", work.c_str());
  else fs::remove_all(work);

  auto rate = [&](double ms) { return double(tris) / (ms / 1000.0) / 1e6; };
  std::printf("generateTangents in process (best of %d): %8.1f ms  %6.2f M triangles/s\n", runs, inProcess, rate(inProcess));
  std::printf("wrinkle tangents, process (best of %d):   %8.1f ms  %6.2f M triangles/s\n", runs, cli, rate(cli));
  if (npm > 0) {
    std::printf("npm mikktspace load + generate:          %8.1f ms  %6.2f M triangles/s\n", npm, rate(npm));
    std::printf("wrinkle tangents vs npm: %.1fx (target 13x)\n", npm / cli);
  }
  return 0;
}
