// Tangent generation: corner-by-corner agreement with the reference MikkTSpace (the npm package
// `mikktspace`, run through tests/oracle/mikktspace_oracle.js), the glTF sign convention of
// mesh_data.h, and finite frames on degenerate input.
//
// The reference is called with the uv unchanged (glTF's v down) and its w is negated for glTF, as
// the package's README says; tangent.xyz must be the reference's.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <unistd.h>
#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

#include "scene/shapes.h"
#include "geometry/tangents.h"

namespace wrinkle {
namespace {

namespace fs = std::filesystem;
constexpr double kPi = std::numbers::pi;
constexpr double kMaxAngleDegrees = 0.01;

// ---------------------------------------------------------------------------------------------
// The oracle

fs::path scratchDir() {
  const fs::path dir =
      fs::temp_directory_path() / ("wrinkle-tangents-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}

void writeFloats(const fs::path& path, const std::vector<float>& values) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(values.data()),
            static_cast<std::streamsize>(values.size() * sizeof(float)));
}

std::vector<float> readFloats(const fs::path& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) return {};
  const auto bytes = static_cast<std::size_t>(in.tellg());
  std::vector<float> values(bytes / sizeof(float));
  in.seekg(0);
  in.read(reinterpret_cast<char*>(values.data()), static_cast<std::streamsize>(bytes));
  return values;
}

std::string shellQuote(const std::string& s) { return "'" + s + "'"; }

const fs::path kOracleDir = WRINKLE_ORACLE_DIR;
const std::string kInstallHint =
    "The MikkTSpace oracle is not installed: run `npm ci --prefix tests/oracle` (Node 20) from the "
    "repository root.";

// Runs the reference on the unwelded triangles of `mesh`; fills xyzw per corner (w as MikkTSpace
// reports it) or returns why it could not. `timing`, if given, receives the script's JSON line.
testing::AssertionResult runOracle(const MeshData& mesh, std::vector<glm::vec4>& reference,
                                   std::string* timing = nullptr) {
  if (std::system("node --version > /dev/null 2>&1") != 0) {
    return testing::AssertionFailure() << "`node` is not on PATH. " << kInstallHint;
  }
  if (!fs::exists(kOracleDir / "node_modules" / "mikktspace" / "package.json")) {
    return testing::AssertionFailure() << kInstallHint;
  }
  std::vector<float> positions, normals, uvs;
  positions.reserve(mesh.indices.size() * 3);
  normals.reserve(mesh.indices.size() * 3);
  uvs.reserve(mesh.indices.size() * 2);
  for (std::uint32_t i : mesh.indices) {
    positions.insert(positions.end(),
                     {mesh.positions[i].x, mesh.positions[i].y, mesh.positions[i].z});
    normals.insert(normals.end(), {mesh.normals[i].x, mesh.normals[i].y, mesh.normals[i].z});
    uvs.insert(uvs.end(), {mesh.uvs[i].x, mesh.uvs[i].y});
  }
  const fs::path dir = scratchDir();
  writeFloats(dir / "positions.f32", positions);
  writeFloats(dir / "normals.f32", normals);
  writeFloats(dir / "uvs.f32", uvs);
  fs::remove(dir / "tangents.f32");
  const std::string command =
      "node " + shellQuote((kOracleDir / "mikktspace_oracle.js").string()) + " " +
      shellQuote((dir / "positions.f32").string()) + " " +
      shellQuote((dir / "normals.f32").string()) + " " + shellQuote((dir / "uvs.f32").string()) +
      " " + shellQuote((dir / "tangents.f32").string()) + (timing ? " --time" : "") + " > " +
      shellQuote((dir / "stdout.txt").string());
  if (std::system(command.c_str()) != 0) {
    return testing::AssertionFailure() << "the oracle failed: " << command;
  }
  if (timing) {
    std::ifstream in(dir / "stdout.txt");
    std::getline(in, *timing);
  }
  const std::vector<float> out = readFloats(dir / "tangents.f32");
  if (out.size() != mesh.indices.size() * 4) {
    return testing::AssertionFailure()
           << "the oracle wrote " << out.size() << " floats, expected " << mesh.indices.size() * 4;
  }
  reference.resize(mesh.indices.size());
  for (std::size_t c = 0; c < reference.size(); ++c) {
    reference[c] = {out[4 * c], out[4 * c + 1], out[4 * c + 2], out[4 * c + 3]};
  }
  return testing::AssertionSuccess();
}

double angleDegrees(glm::dvec3 a, glm::dvec3 b) {
  return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b)) * 180.0 / kPi;
}

// Zero area in position or uv, or coincident corners: the reference's frame there is its fallback
// or borrowed from a neighbour, not a property of the triangle.
bool degenerateTriangle(const MeshData& mesh, std::size_t t) {
  const std::uint32_t* c = &mesh.indices[3 * t];
  const glm::dvec3 p0 = mesh.positions[c[0]], p1 = mesh.positions[c[1]], p2 = mesh.positions[c[2]];
  const glm::dvec2 t0 = mesh.uvs[c[0]], t1 = mesh.uvs[c[1]], t2 = mesh.uvs[c[2]];
  const double areaP = glm::length(glm::cross(p1 - p0, p2 - p0));
  const double scaleP = glm::dot(p1 - p0, p1 - p0) + glm::dot(p2 - p0, p2 - p0);
  const glm::dvec2 a = t1 - t0, b = t2 - t0;
  const double areaUv = std::fabs(a.x * b.y - a.y * b.x);
  const double scaleUv = glm::dot(a, a) + glm::dot(b, b);
  return !(areaP > 1e-6 * scaleP) || !(areaUv > 1e-6 * scaleUv);
}

struct Comparison {
  std::size_t compared = 0, excluded = 0, signMismatches = 0;
  double maxAngle = 0.0, meanAngle = 0.0;
};

// Per corner: angle between our tangent and the reference's, where the reference frame is well
// defined: a unit reference tangent perpendicular to the (unit) normal, on a triangle that is not
// degenerate in position or uv. Handedness: ours.w == -reference.w (glTF vs MikkTSpace's v up).
Comparison compareWithReference(const MeshData& in, const MeshData& out,
                                const std::vector<glm::vec4>& reference, const char* name) {
  Comparison result;
  EXPECT_EQ(out.indices.size(), in.indices.size());
  if (out.indices.size() != in.indices.size()) return result;
  for (std::size_t c = 0; c < in.indices.size(); ++c) {
    const glm::dvec3 n = in.normals[in.indices[c]];
    const glm::dvec3 ref = glm::vec3(reference[c]);
    const glm::vec4 ours = out.tangents[out.indices[c]];
    const bool defined = std::fabs(glm::length(ref) - 1.0) < 1e-4 &&
                         std::fabs(glm::dot(ref, n)) < 1e-3 * glm::length(n) &&
                         !degenerateTriangle(in, c / 3);
    if (!defined) {
      ++result.excluded;
      continue;
    }
    const double angle = angleDegrees(glm::vec3(ours), ref);
    result.maxAngle = std::max(result.maxAngle, angle);
    result.meanAngle += angle;
    ++result.compared;
    EXPECT_LE(angle, kMaxAngleDegrees)
        << name << " corner " << c << ": ours (" << ours.x << ", " << ours.y << ", " << ours.z
        << ") vs reference (" << ref.x << ", " << ref.y << ", " << ref.z << ")";
    if (ours.w != -reference[c].w) {
      ++result.signMismatches;
      ADD_FAILURE() << name << " corner " << c << ": w = " << ours.w
                    << ", reference (MikkTSpace sign) " << reference[c].w;
    }
  }
  if (result.compared) result.meanAngle /= static_cast<double>(result.compared);
  std::printf("[ oracle   ] %s: %zu corners compared, %zu excluded, max %.2e deg, mean %.2e deg\n",
              name, result.compared, result.excluded, result.maxAngle, result.meanAngle);
  return result;
}

// Generates tangents, checks the output keeps the triangles and gives unit frames, and compares
// with the reference. `minCompared` guards against a test that excludes everything.
void expectMatchesReference(const MeshData& mesh, const char* name, double minComparedFraction) {
  std::vector<glm::vec4> reference;
  ASSERT_TRUE(runOracle(mesh, reference));
  const MeshData out = generateTangents(mesh);
  const Comparison result = compareWithReference(mesh, out, reference, name);
  EXPECT_GE(static_cast<double>(result.compared),
            minComparedFraction * static_cast<double>(mesh.indices.size()))
      << name << ": too few corners have a well-defined reference frame";
}

// ---------------------------------------------------------------------------------------------
// Meshes

// Torus around +Y: u around the ring, v around the tube; the seams duplicate their vertices.
MeshData makeTorus(int segmentsU, int segmentsV, float major = 1.0f, float minor = 0.35f) {
  MeshData mesh;
  for (int j = 0; j <= segmentsV; ++j) {
    for (int i = 0; i <= segmentsU; ++i) {
      const double u = double(i) / segmentsU, v = double(j) / segmentsV;
      const double phi = 2 * kPi * u, theta = 2 * kPi * v;
      const glm::dvec3 n(std::cos(theta) * std::sin(phi), std::sin(theta),
                         std::cos(theta) * std::cos(phi));
      const glm::dvec3 centre(major * std::sin(phi), 0.0, major * std::cos(phi));
      mesh.positions.push_back(glm::vec3(centre + double(minor) * n));
      mesh.normals.push_back(glm::vec3(n));
      mesh.uvs.push_back(glm::vec2(u, v));
    }
  }
  const auto index = [segmentsU](int i, int j) {
    return static_cast<std::uint32_t>(j * (segmentsU + 1) + i);
  };
  for (int j = 0; j < segmentsV; ++j) {
    for (int i = 0; i < segmentsU; ++i) {
      const std::uint32_t quad[2][3] = {{index(i, j), index(i, j + 1), index(i + 1, j + 1)},
                                        {index(i, j), index(i + 1, j + 1), index(i + 1, j)}};
      for (const auto& tri : quad) {
        // Front faces counter-clockwise seen from the normal's side (mesh_data.h).
        const glm::vec3 g = glm::cross(mesh.positions[tri[1]] - mesh.positions[tri[0]],
                                       mesh.positions[tri[2]] - mesh.positions[tri[0]]);
        const bool flip = glm::dot(g, mesh.normals[tri[0]]) < 0.0f;
        mesh.indices.insert(mesh.indices.end(),
                            {tri[0], flip ? tri[2] : tri[1], flip ? tri[1] : tri[2]});
      }
    }
  }
  return mesh;
}

// A wavy height field z = h(x, y) over [-1,1]^2 whose right half mirrors the texture: u runs 0 -> 1
// on the left half and back 1 -> 0 on the right, the seam column shared by both halves.
MeshData makeMirroredWavyPlane(int segmentsU, int segmentsV) {
  MeshData mesh;
  for (int j = 0; j <= segmentsV; ++j) {
    for (int i = 0; i <= segmentsU; ++i) {
      const double s = double(i) / segmentsU, t = double(j) / segmentsV;
      const double x = 2 * s - 1, y = 1 - 2 * t;
      const double z = 0.15 * std::sin(3 * x) * std::cos(2 * y);
      const glm::dvec3 n = glm::normalize(glm::dvec3(-0.45 * std::cos(3 * x) * std::cos(2 * y),
                                                     0.3 * std::sin(3 * x) * std::sin(2 * y), 1));
      mesh.positions.push_back(glm::vec3(x, y, z));
      mesh.normals.push_back(glm::vec3(n));
      mesh.uvs.push_back(glm::vec2(s <= 0.5 ? 2 * s : 2 - 2 * s, t));
    }
  }
  const auto index = [segmentsU](int i, int j) {
    return static_cast<std::uint32_t>(j * (segmentsU + 1) + i);
  };
  for (int j = 0; j < segmentsV; ++j) {
    for (int i = 0; i < segmentsU; ++i) {
      const std::uint32_t a = index(i, j), b = index(i + 1, j), c = index(i, j + 1),
                          d = index(i + 1, j + 1);
      mesh.indices.insert(mesh.indices.end(), {a, c, d, a, d, b});
    }
  }
  return mesh;
}

// Minimal glTF reader for one primitive: float VEC2/VEC3 attributes and unsigned indices.
MeshData loadGltfPrimitive(const fs::path& gltfPath) {
  std::ifstream file(gltfPath);
  const nlohmann::json gltf = nlohmann::json::parse(file);
  std::ifstream binFile(gltfPath.parent_path() / gltf["buffers"][0]["uri"].get<std::string>(),
                        std::ios::binary);
  const std::vector<char> bin((std::istreambuf_iterator<char>(binFile)),
                              std::istreambuf_iterator<char>());
  const auto read = [&](int accessorIndex, int components, auto&& store) {
    const auto& accessor = gltf["accessors"][accessorIndex];
    const auto& view = gltf["bufferViews"][accessor["bufferView"].get<int>()];
    const int type = accessor["componentType"];
    const std::size_t size = type == 5126 || type == 5125 ? 4 : type == 5123 ? 2 : 1;
    const std::size_t stride = view.value("byteStride", size * components);
    const std::size_t base =
        view.value("byteOffset", std::size_t{0}) + accessor.value("byteOffset", std::size_t{0});
    for (std::size_t i = 0; i < accessor["count"].get<std::size_t>(); ++i) {
      for (int k = 0; k < components; ++k) {
        const char* p = bin.data() + base + i * stride + k * size;
        double value = 0;
        if (type == 5126) {
          float f;
          std::memcpy(&f, p, 4);
          value = f;
        }
        if (type == 5125) {
          std::uint32_t u;
          std::memcpy(&u, p, 4);
          value = u;
        }
        if (type == 5123) {
          std::uint16_t u;
          std::memcpy(&u, p, 2);
          value = u;
        }
        if (type == 5121) {
          value = static_cast<unsigned char>(*p);
        }
        store(i, k, value);
      }
    }
  };
  const auto& primitive = gltf["meshes"][0]["primitives"][0];
  const auto& attributes = primitive["attributes"];
  MeshData mesh;
  const std::size_t count = gltf["accessors"][attributes["POSITION"].get<int>()]["count"];
  mesh.positions.resize(count);
  mesh.normals.resize(count);
  mesh.uvs.resize(count);
  read(attributes["POSITION"], 3,
       [&](std::size_t i, int k, double v) { mesh.positions[i][k] = static_cast<float>(v); });
  read(attributes["NORMAL"], 3,
       [&](std::size_t i, int k, double v) { mesh.normals[i][k] = static_cast<float>(v); });
  read(attributes["TEXCOORD_0"], 2,
       [&](std::size_t i, int k, double v) { mesh.uvs[i][k] = static_cast<float>(v); });
  read(primitive["indices"], 1,
       [&](std::size_t, int, double v) { mesh.indices.push_back(static_cast<std::uint32_t>(v)); });
  return mesh;
}

// Triangles that MikkTSpace must survive, next to healthy ones sharing their vertices: coincident
// corners, collinear corners, zero uv area, and an isolated degenerate triangle.
MeshData makeMeshWithDegenerateTriangles() {
  MeshData mesh = makePlane({.segmentsU = 4, .segmentsV = 4}, false);
  const glm::vec3 n(0, 0, 1);
  const auto add = [&](glm::vec3 p, glm::vec2 uv) {
    mesh.positions.push_back(p);
    mesh.normals.push_back(n);
    mesh.uvs.push_back(uv);
    return static_cast<std::uint32_t>(mesh.positions.size() - 1);
  };
  const auto tri = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    mesh.indices.insert(mesh.indices.end(), {a, b, c});
  };
  tri(0, 0, 6);  // coincident, on shared vertices
  tri(0, 1, 2);  // collinear (top row of the grid)
  const std::uint32_t z = add({5, 5, 0}, {0.3f, 0.3f});
  tri(z, add({6, 5, 0}, {0.3f, 0.3f}), add({5, 6, 0}, {0.3f, 0.3f}));  // zero uv area, isolated
  tri(6, 7, add({0.1f, 0.2f, 0}, mesh.uvs[7]));  // zero uv area next to healthy triangles
  tri(z, z, z);                                  // a point
  const std::uint32_t far = add({9, 9, 9}, {0.1f, 0.9f});
  tri(far, add({9, 9, 9}, {0.2f, 0.9f}), add({10, 9, 9}, {0.3f, 0.8f}));  // isolated coincident
  return mesh;
}

// ---------------------------------------------------------------------------------------------
// Tests

TEST(Tangents, PlaneHasAnalyticFrameWithGltfSign) {
  // The convention test that needs no oracle: u right, v down, seen from the front: w = +1.
  const MeshData plane = makePlane({.segmentsU = 3, .segmentsV = 2}, true);
  const MeshData out = generateTangents(plane);
  ASSERT_EQ(out.tangents.size(), out.vertexCount());
  for (std::size_t c = 0; c < plane.indices.size(); ++c) {
    const glm::vec4 t = out.tangents[out.indices[c]];
    EXPECT_NEAR(glm::length(glm::vec3(t) - glm::vec3(1, 0, 0)), 0.0f, 1e-6f) << "corner " << c;
    EXPECT_EQ(t.w, 1.0f) << "corner " << c;
  }
}

TEST(Tangents, SphereFollowsAnalyticFrame) {
  // Away from the poles, the generated frame is close to the analytic one, w = +1 everywhere.
  const SphereDesc desc{.radius = 1.0f, .segmentsU = 64, .segmentsV = 32};
  const MeshData sphere = makeSphere(desc, true);
  const MeshData out = generateTangents(sphere);
  for (std::size_t c = 0; c < sphere.indices.size(); ++c) {
    const glm::vec4 t = out.tangents[out.indices[c]];
    const glm::vec4 expected = sphere.tangents[sphere.indices[c]];
    EXPECT_LE(angleDegrees(glm::vec3(t), glm::vec3(expected)), 3.0) << "corner " << c;
    EXPECT_EQ(t.w, 1.0f) << "corner " << c;
  }
}

TEST(TangentsOracle, Sphere) {
  expectMatchesReference(makeSphere({.radius = 1.0f, .segmentsU = 64, .segmentsV = 32}, false),
                         "sphere 64x32", 0.99);
}

TEST(TangentsOracle, Torus) { expectMatchesReference(makeTorus(40, 24), "torus 40x24", 0.99); }

TEST(TangentsOracle, MirroredPlane) {
  expectMatchesReference(makeMirroredWavyPlane(16, 8), "mirrored wavy plane 16x8", 0.99);
}

TEST(TangentsOracle, NormalTangentTest) {
  const fs::path path =
      fs::path(WRINKLE_ASSETS_DIR) / "gltf/NormalTangentTest/glTF" / "NormalTangentTest.gltf";
  ASSERT_TRUE(fs::exists(path)) << path;
  const MeshData mesh = loadGltfPrimitive(path);
  ASSERT_EQ(mesh.indices.size(), 23322u);
  expectMatchesReference(mesh, "NormalTangentTest", 0.95);
}

TEST(TangentsOracle, DegenerateTrianglesNextToHealthyOnes) {
  expectMatchesReference(makeMeshWithDegenerateTriangles(), "degenerate mix", 0.7);
}

TEST(Tangents, DegenerateTrianglesGetFiniteUnitFrames) {
  const MeshData mesh = makeMeshWithDegenerateTriangles();
  TangentStats stats;
  const MeshData out = generateTangents(mesh, &stats);
  EXPECT_EQ(stats.degenerateTriangles, 6u);
  for (std::size_t c = 0; c < mesh.indices.size(); ++c) {
    const glm::vec4 t = out.tangents[out.indices[c]];
    const glm::vec3 n = out.normals[out.indices[c]];
    ASSERT_TRUE(std::isfinite(t.x) && std::isfinite(t.y) && std::isfinite(t.z)) << "corner " << c;
    EXPECT_NEAR(glm::length(glm::vec3(t)), 1.0f, 1e-5f) << "corner " << c;
    EXPECT_NEAR(glm::dot(glm::vec3(t), n), 0.0f, 1e-5f) << "corner " << c;
    EXPECT_TRUE(t.w == 1.0f || t.w == -1.0f) << "corner " << c << ": w = " << t.w;
  }
  // Only degenerate triangles, where the reference itself has no frame at all.
  MeshData only;
  only.positions = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 1, 0}};
  only.normals.assign(4, glm::normalize(glm::vec3(1, 0, 1)));
  only.uvs = {{0, 0}, {0, 0}, {0, 0}, {1, 1}};
  only.indices = {0, 1, 2, 0, 0, 3, 1, 3, 0};
  const MeshData onlyOut = generateTangents(only);
  for (std::uint32_t i : onlyOut.indices) {
    const glm::vec4 t = onlyOut.tangents[i];
    EXPECT_NEAR(glm::length(glm::vec3(t)), 1.0f, 1e-5f);
    EXPECT_NEAR(glm::dot(glm::vec3(t), onlyOut.normals[i]), 0.0f, 1e-5f);
    EXPECT_EQ(t.w, 1.0f);
  }
}

TEST(Tangents, ReindexKeepsTrianglesAndSplitsMirrorSeam) {
  const int segmentsU = 16, segmentsV = 8;
  const MeshData mesh = makeMirroredWavyPlane(segmentsU, segmentsV);
  TangentStats stats;
  const MeshData out = generateTangents(mesh, &stats);
  EXPECT_EQ(stats.triangles, mesh.triangleCount());
  EXPECT_EQ(stats.degenerateTriangles, 0u);
  EXPECT_EQ(stats.verticesIn, mesh.vertexCount());
  EXPECT_EQ(stats.verticesOut, out.vertexCount());
  ASSERT_EQ(out.indices.size(), mesh.indices.size());
  EXPECT_LE(out.vertexCount(), mesh.indices.size());
  ASSERT_EQ(out.normals.size(), out.vertexCount());
  ASSERT_EQ(out.uvs.size(), out.vertexCount());
  ASSERT_EQ(out.tangents.size(), out.vertexCount());
  for (std::size_t c = 0; c < mesh.indices.size(); ++c) {
    ASSERT_LT(out.indices[c], out.vertexCount());
    EXPECT_EQ(out.positions[out.indices[c]], mesh.positions[mesh.indices[c]]) << "corner " << c;
    EXPECT_EQ(out.normals[out.indices[c]], mesh.normals[mesh.indices[c]]) << "corner " << c;
    EXPECT_EQ(out.uvs[out.indices[c]], mesh.uvs[mesh.indices[c]]) << "corner " << c;
  }
  // Each seam vertex becomes two, one per handedness; nothing else is split.
  EXPECT_EQ(out.vertexCount(), mesh.vertexCount() + segmentsV + 1);
  for (std::size_t c = 0; c < mesh.indices.size(); ++c) {
    const glm::vec3 centroid =
        (mesh.positions[mesh.indices[c - c % 3]] + mesh.positions[mesh.indices[c - c % 3 + 1]] +
         mesh.positions[mesh.indices[c - c % 3 + 2]]) /
        3.0f;
    EXPECT_EQ(out.tangents[out.indices[c]].w, centroid.x < 0 ? 1.0f : -1.0f) << "corner " << c;
  }
  // Duplicated input vertices with identical attributes are merged.
  MeshData doubled = mesh;
  const auto offset = static_cast<std::uint32_t>(mesh.vertexCount());
  doubled.positions.insert(doubled.positions.end(), mesh.positions.begin(), mesh.positions.end());
  doubled.normals.insert(doubled.normals.end(), mesh.normals.begin(), mesh.normals.end());
  doubled.uvs.insert(doubled.uvs.end(), mesh.uvs.begin(), mesh.uvs.end());
  for (std::size_t c = 0; c < doubled.indices.size(); c += 2) doubled.indices[c] += offset;
  EXPECT_EQ(generateTangents(doubled).vertexCount(), out.vertexCount());
}

}  // namespace
}  // namespace wrinkle
