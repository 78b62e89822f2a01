// MikkTSpace tangent frames (Mikkelsen 2008, "Simulation of Wrinkled Surfaces Revisited", and the
// reference implementation's documented behaviour), written from the algorithm's description and
// checked corner by corner against the reference (tests/oracle, npm `mikktspace`).
//
// The steps, as the reference does them:
//  1. Weld corners with bit-identical position, normal and uv (the reference does this on its
//     unindexed input; we weld the indexed input's vertices, which gives the same classes).
//  2. Mark triangles with two coincident positions as degenerate; they take no part in steps 3-6.
//  3. Per triangle: unit dP/du, dP/dv and the uv orientation (sign of the uv area). Triangles with
//     zero uv area (or a zero derivative) may join a group of either orientation ("group with
//     any").
//  4. Link triangles across shared edges of opposite winding.
//  5. Around each welded vertex, grow groups of edge-connected triangles of one orientation: a
//     mirror seam (or a hard edge: different normals) splits a vertex into several groups.
//  6. Per group: the angle-weighted sum of the triangles' dP/du, each projected onto the plane of
//     the vertex normal and normalized, then normalized. The handedness is the group's orientation.
//  7. Degenerate triangles copy the frame of the first healthy corner at the same welded vertex.
//
// Convention (glTF, mesh_data.h): we pass the uv unchanged, as the reference is called on glTF
// data. dP/du does not depend on the direction of v, so tangent.xyz equals the reference's; the uv
// orientation does, and with v down an unmirrored layout has negative uv area, which the reference
// reports as w = -1. glTF wants +1 there (the npm package's README and glTF-Sample-Models issue 174
// say the same), so w = orientation-preserving ? -1 : +1.
#include "geometry/tangents.h"

#include "core/huge_pages.h"
#include "core/workers.h"
#include "geometry/tangents_internal.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

namespace wrinkle {
namespace {

constexpr std::uint32_t kNone = UINT32_MAX;

enum TriangleFlag : std::uint8_t {
  kDegenerate = 1,        // two coincident positions: excluded from grouping (MikkTSpace step 2)
  kOrientPreserving = 2,  // uv area > 0 (counter-clockwise in uv with v up, as MikkTSpace sees it)
  kGroupWithAny = 4,      // zero uv area or zero derivative: adopts the orientation of its group
  kZeroArea = 8,          // for the stats only: zero area in position or in uv
};

// The reference's tests for zero: anything at or below the smallest normal float counts.
bool notZero(float x) { return std::fabs(x) > FLT_MIN; }
bool notZero(glm::vec3 v) { return notZero(v.x) || notZero(v.y) || notZero(v.z); }
glm::vec3 normalizeIfNotZero(glm::vec3 v) {
  return notZero(v) ? v * (1.0f / std::sqrt(glm::dot(v, v))) : v;
}
glm::vec3 projectOntoPlane(glm::vec3 v, glm::vec3 n) { return v - glm::dot(n, v) * n; }

std::uint32_t floatBits(float x) {
  x += 0.0f;  // -0 == +0 for the reference's welding, which compares with ==
  std::uint32_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  return bits;
}

// Step 1: canonical[v] = the first input vertex whose position, normal and uv compare equal to v's.
// An open-addressing hash table: welding is a linear pass, not a sort.
HugeVector<std::uint32_t> weldVertices(const MeshData& mesh) {
  const std::size_t count = mesh.vertexCount();
  std::size_t capacity = 16;
  while (capacity < 2 * count) capacity *= 2;
  HugeVector<std::uint32_t> table(capacity, kNone);
  HugeVector<std::uint32_t> canonical(count);
  const auto same = [&mesh](std::uint32_t a, std::uint32_t b) {
    return mesh.positions[a] == mesh.positions[b] && mesh.normals[a] == mesh.normals[b] &&
           mesh.uvs[a] == mesh.uvs[b];
  };
  for (std::uint32_t v = 0; v < count; ++v) {
    const float values[8] = {mesh.positions[v].x, mesh.positions[v].y, mesh.positions[v].z,
                             mesh.normals[v].x,   mesh.normals[v].y,   mesh.normals[v].z,
                             mesh.uvs[v].x,       mesh.uvs[v].y};
    std::uint64_t hash = 0x243F6A8885A308D3ull;
    for (float value : values) hash = (hash ^ floatBits(value)) * 0x9E3779B97F4A7C15ull;
    std::size_t slot = (hash ^ (hash >> 29)) & (capacity - 1);
    canonical[v] = v;
    while (table[slot] != kNone) {
      if (same(table[slot], v)) {
        canonical[v] = table[slot];
        break;
      }
      slot = (slot + 1) & (capacity - 1);
    }
    if (canonical[v] == v) table[slot] = v;
  }
  return canonical;
}

// Computed once per triangle and stored (on huge pages: 28 MB for 1M triangles cost less than
// recomputing it at each of the triangle's corners).
struct Triangle {
  glm::vec3 dPdu{0.0f};  // unit, or zero (MikkTSpace's vOs)
  glm::vec3 dPdv{0.0f};  // unit, or zero (vOt; MikkTSpace's v up, so -dP/dv for glTF's v)
  std::uint8_t flags = 0;
};

// Step 3 (and the degenerate test of step 2), in float as the reference computes it.
Triangle analyzeTriangle(const MeshData& mesh, const std::uint32_t* corner) {
  Triangle tri;
  const glm::vec3 p0 = mesh.positions[corner[0]], p1 = mesh.positions[corner[1]],
                  p2 = mesh.positions[corner[2]];
  if (p0 == p1 || p0 == p2 || p1 == p2) {
    tri.flags = kDegenerate | kGroupWithAny | kZeroArea;
    return tri;
  }
  const glm::vec2 t0 = mesh.uvs[corner[0]], t1 = mesh.uvs[corner[1]], t2 = mesh.uvs[corner[2]];
  const float t21x = t1.x - t0.x, t21y = t1.y - t0.y, t31x = t2.x - t0.x, t31y = t2.y - t0.y;
  const glm::vec3 d1 = p1 - p0, d2 = p2 - p0;
  const float signedAreaUv = t21x * t31y - t21y * t31x;
  const glm::vec3 os = t31y * d1 - t21y * d2;   // 2 * area * dP/du
  const glm::vec3 ot = -t31x * d1 + t21x * d2;  // 2 * area * dP/dv
  tri.flags = kGroupWithAny | (signedAreaUv > 0.0f ? kOrientPreserving : 0);
  if (!notZero(glm::cross(d1, d2))) tri.flags |= kZeroArea;
  if (!notZero(signedAreaUv)) {
    tri.flags |= kZeroArea;
    return tri;
  }
  const float absArea = std::fabs(signedAreaUv);
  const float lengthOs = glm::length(os), lengthOt = glm::length(ot);
  const float sign = signedAreaUv > 0.0f ? 1.0f : -1.0f;  // undo the area's sign: true dP/du
  if (notZero(lengthOs)) tri.dPdu = (sign / lengthOs) * os;
  if (notZero(lengthOt)) tri.dPdv = (sign / lengthOt) * ot;
  if (notZero(lengthOs / absArea) && notZero(lengthOt / absArea)) tri.flags &= ~kGroupWithAny;
  return tri;
}

// Runs `first` and `second` at once, on this thread and a worker (core/workers.h; the machine has
// two cores; the halves are independent, so the result does not depend on the timing), or one
// after the other here where no worker is free. An exception from either comes out of this call.
template <class First, class Second>
void inParallel(First&& first, Second&& second) {
  forEachInParallel(2, [&](std::size_t half) {
    if (half == 0) {
      first();
    } else {
      second();
    }
  });
}

int cornerOf(const std::uint32_t* corners, std::uint32_t vertex) {
  return corners[0] == vertex ? 0 : corners[1] == vertex ? 1 : 2;
}

class TangentGenerator {
 public:
  explicit TangentGenerator(const MeshData& mesh) : mesh_(mesh) {}
  TangentFrames run(TangentStats* stats);

 private:
  void weld();
  void buildVertexTriangles();
  void linkNeighbours();
  void growGroup(std::uint32_t group, std::uint32_t vertex, bool orientPreserving,
                 std::uint32_t left, std::uint32_t right);
  void buildGroups();
  struct Member {
    glm::vec3 os, ot;
    float angle;
    bool any;
  };
  struct Split {  // a corner of a group that gets a frame of its own
    std::uint32_t corner;
    glm::vec4 frame;
  };
  void evaluateGroups(std::uint32_t first, std::uint32_t last, std::vector<Split>& splits);
  glm::vec4 evaluateGroup(std::uint32_t group, HugeVector<Member>& members,
                          std::vector<Split>& splits) const;
  void copyToDegenerateCorners();
  TangentFrames reindex();

  const MeshData& mesh_;
  const std::uint32_t* welded_ = nullptr;     // per corner: canonical vertex
  HugeVector<std::uint32_t> weldedStorage_;  // empty when the input has no duplicate vertices
  std::size_t corners_ = 0;
  HugeVector<std::uint8_t> flags_;         // per triangle
  HugeVector<glm::vec3> dPdu_, dPdv_;       // per triangle: Triangle::dPdu, dPdv
  HugeVector<std::uint32_t> vertexFirst_;  // CSR: healthy triangles around each welded vertex,
  HugeVector<std::uint32_t> vertexTris_;   // in increasing triangle order
  HugeVector<std::uint32_t> neighbour_;    // per corner i: triangle across edge (i, i + 1)
  HugeVector<std::uint32_t> cornerGroup_;  // per corner: index into groupFrame_, or kNone
  HugeVector<glm::vec4> groupFrame_;       // final glTF frame of each group
  HugeVector<std::uint32_t> groupFaces_;   // CSR: the faces of each group, in the order found,
  HugeVector<std::uint32_t> groupFirst_;   // groupFaces_[groupFirst_[g] .. groupFirst_[g + 1])
  HugeVector<std::uint32_t> groupVertex_;  // per group: its welded vertex; bit 31: orientation
  HugeVector<std::uint32_t> stack_;
};

// Step 1 on the indexed input; the corners then refer to canonical vertices only.
void TangentGenerator::weld() {
  const HugeVector<std::uint32_t> canonical = weldVertices(mesh_);
  bool identity = true;
  for (std::size_t v = 0; v < canonical.size() && identity; ++v) identity = canonical[v] == v;
  if (identity) {
    welded_ = mesh_.indices.data();
    return;
  }
  weldedStorage_.resize(corners_);
  for (std::size_t c = 0; c < corners_; ++c) weldedStorage_[c] = canonical[mesh_.indices[c]];
  welded_ = weldedStorage_.data();
}

void TangentGenerator::buildVertexTriangles() {
  const std::size_t vertices = mesh_.vertexCount(), tris = flags_.size();
  vertexFirst_.assign(vertices + 1, 0);
  for (std::size_t f = 0; f < tris; ++f) {
    if (flags_[f] & kDegenerate) continue;
    for (int i = 0; i < 3; ++i) ++vertexFirst_[welded_[3 * f + i] + 1];
  }
  for (std::size_t v = 0; v < vertices; ++v) vertexFirst_[v + 1] += vertexFirst_[v];
  vertexTris_.resize(vertexFirst_[vertices]);
  HugeVector<std::uint32_t> fill(vertexFirst_.begin(), vertexFirst_.end() - 1);
  for (std::uint32_t f = 0; f < tris; ++f) {
    if (flags_[f] & kDegenerate) continue;
    for (int i = 0; i < 3; ++i) vertexTris_[fill[welded_[3 * f + i]]++] = f;
  }
}

// Step 4. The reference sorts edges by (vertices, triangle) and lets each unmatched edge take the
// first later unmatched edge of opposite direction; scanning the fan of one end vertex in triangle
// order gives the same pairs, also on non-manifold edges, without a sort.
void TangentGenerator::linkNeighbours() {
  neighbour_.assign(corners_, kNone);
  for (std::uint32_t f = 0; f < flags_.size(); ++f) {
    if (flags_[f] & kDegenerate) continue;
    for (int e = 0; e < 3; ++e) {
      if (neighbour_[3 * f + e] != kNone) continue;
      const std::uint32_t a = welded_[3 * f + e], b = welded_[3 * f + (e + 1) % 3];
      for (std::uint32_t k = vertexFirst_[a]; k < vertexFirst_[a + 1]; ++k) {
        const std::uint32_t t = vertexTris_[k];
        if (t <= f) continue;
        const int j = cornerOf(&welded_[3 * t], b);
        if (welded_[3 * t + j] != b || welded_[3 * t + (j + 1) % 3] != a) continue;
        if (neighbour_[3 * t + j] != kNone) continue;
        neighbour_[3 * f + e] = t;
        neighbour_[3 * t + j] = f;
        break;
      }
    }
  }
}

// Step 5: depth first through the fan, left (edge i) before right (edge i - 1), as the reference's
// recursion does; the order decides which group a group-with-any triangle joins first.
void TangentGenerator::growGroup(std::uint32_t group, std::uint32_t vertex, bool orientPreserving,
                                 std::uint32_t left, std::uint32_t right) {
  stack_.clear();
  stack_.push_back(right);
  stack_.push_back(left);
  while (!stack_.empty()) {
    const std::uint32_t t = stack_.back();
    stack_.pop_back();
    if (t == kNone) continue;
    const int i = cornerOf(&welded_[3 * t], vertex);
    std::uint32_t* assigned = &cornerGroup_[3 * t];
    if (assigned[i] != kNone) continue;  // already in this group, or in another one
    std::uint8_t& flags = flags_[t];
    if ((flags & kGroupWithAny) && assigned[0] == kNone && assigned[1] == kNone &&
        assigned[2] == kNone) {
      // The first group to reach it decides its orientation (MikkTSpace's AssignRecur).
      flags = (flags & ~kOrientPreserving) | (orientPreserving ? kOrientPreserving : 0);
    }
    if (((flags & kOrientPreserving) != 0) != orientPreserving) continue;
    assigned[i] = group;
    groupFaces_.push_back(t);
    stack_.push_back(neighbour_[3 * t + (i + 2) % 3]);
    stack_.push_back(neighbour_[3 * t + i]);
  }
}

// Steps 5 and 6. The groups are found first, in triangle order (the order decides which group a
// group-with-any triangle joins); then each group's frame, which depends only on its own
// triangles, so that the groups can be evaluated on two threads with the same result.
void TangentGenerator::buildGroups() {
  cornerGroup_.assign(corners_, kNone);
  const std::size_t expected = mesh_.vertexCount() + mesh_.vertexCount() / 8 + 1;
  groupFirst_.reserve(expected);
  groupVertex_.reserve(expected);
  groupFaces_.reserve(corners_);
  for (std::uint32_t f = 0; f < flags_.size(); ++f) {
    // Group-with-any and degenerate triangles never seed a group; they only join one.
    if (flags_[f] & (kGroupWithAny | kDegenerate)) continue;
    for (int i = 0; i < 3; ++i) {
      if (cornerGroup_[3 * f + i] != kNone) continue;
      const auto group = static_cast<std::uint32_t>(groupVertex_.size());
      const std::uint32_t vertex = welded_[3 * f + i];
      const bool orientPreserving = (flags_[f] & kOrientPreserving) != 0;
      groupVertex_.push_back(vertex | (orientPreserving ? 0x80000000u : 0u));
      groupFirst_.push_back(static_cast<std::uint32_t>(groupFaces_.size()));
      cornerGroup_[3 * f + i] = group;
      groupFaces_.push_back(f);
      growGroup(group, vertex, orientPreserving, neighbour_[3 * f + i],
                neighbour_[3 * f + (i + 2) % 3]);
    }
  }
  const auto groups = static_cast<std::uint32_t>(groupVertex_.size());
  groupFirst_.push_back(static_cast<std::uint32_t>(groupFaces_.size()));
  groupFrame_.resize(groups);

  // Two halves of about equal work; the second on its own thread when there is enough of it.
  std::vector<Split> splits, splitsSecond;
  const auto half = static_cast<std::uint32_t>(groupFaces_.size() / 2);
  const auto middle = static_cast<std::uint32_t>(
      std::upper_bound(groupFirst_.begin(), groupFirst_.begin() + groups, half) -
      groupFirst_.begin());
  if (groupFaces_.size() >= 60000 && middle > 0 && middle < groups) {
    inParallel([&] { evaluateGroups(0, middle, splits); },
               [&] { evaluateGroups(middle, groups, splitsSecond); });
  } else {
    evaluateGroups(0, groups, splits);
  }
  // In group order, as if evaluated one after the other: the new frames go after the groups'.
  splits.insert(splits.end(), splitsSecond.begin(), splitsSecond.end());
  for (const Split& split : splits) {
    cornerGroup_[split.corner] = static_cast<std::uint32_t>(groupFrame_.size());
    groupFrame_.push_back(split.frame);
  }
}

// Each thread writes only the frames of its own groups.
void TangentGenerator::evaluateGroups(std::uint32_t first, std::uint32_t last,
                                      std::vector<Split>& splits) {
  HugeVector<Member> members;
  for (std::uint32_t g = first; g < last; ++g) groupFrame_[g] = evaluateGroup(g, members, splits);
}

// Where the reference has no frame (an isolated degenerate or zero-uv-area triangle, or a corner
// whose triangles all have zero angle there) it returns (1,0,0) or (0,0,0); we return a unit vector
// perpendicular to N instead, as tangents.h promises, with w = +1.
glm::vec4 fallbackFrame(glm::vec3 normal) {
  const float length = glm::length(normal);
  if (!(length > FLT_MIN) || !std::isfinite(length)) return {1.0f, 0.0f, 0.0f, 1.0f};
  const glm::vec3 n = normal / length;
  const glm::vec3 axis = std::fabs(n.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
  return glm::vec4(glm::normalize(projectOntoPlane(axis, n)), 1.0f);
}

glm::vec4 finalFrame(glm::vec3 tangent, bool orientPreserving, glm::vec3 normal) {
  const bool finite =
      std::isfinite(tangent.x) && std::isfinite(tangent.y) && std::isfinite(tangent.z);
  if (!finite || !(glm::dot(tangent, tangent) > 0.5f)) return fallbackFrame(normal);
  return glm::vec4(tangent, orientPreserving ? -1.0f : 1.0f);  // glTF w = -MikkTSpace's sign
}

// Step 6. The reference evaluates, for each corner of the group, the subset of the group's
// triangles whose projected dP/du and dP/dv are not exactly opposite to that corner's (its
// default angular threshold is 180 degrees). That is the whole group unless two triangles are
// antiparallel; when every direction lies well inside one half-space none can be, and one sum
// serves the whole group.
glm::vec4 TangentGenerator::evaluateGroup(std::uint32_t group, HugeVector<Member>& members,
                                          std::vector<Split>& splits) const {
  const std::uint32_t vertex = groupVertex_[group] & 0x7FFFFFFFu;
  const bool orientPreserving = (groupVertex_[group] & 0x80000000u) != 0;
  const std::uint32_t* faces = &groupFaces_[groupFirst_[group]];
  const std::uint32_t faceCount = groupFirst_[group + 1] - groupFirst_[group];
  const glm::vec3 n = mesh_.normals[vertex];  // the reference projects with it as given
  members.clear();
  glm::vec3 sumS(0.0f), sumT(0.0f);
  for (std::uint32_t k = 0; k < faceCount; ++k) {
    const std::uint32_t f = faces[k];
    Member m{glm::vec3(0.0f), glm::vec3(0.0f), 0.0f, (flags_[f] & kGroupWithAny) != 0};
    if (!m.any) {
      const std::uint32_t* c = &welded_[3 * f];
      const int i = cornerOf(c, vertex);
      m.os = normalizeIfNotZero(projectOntoPlane(dPdu_[f], n));
      m.ot = normalizeIfNotZero(projectOntoPlane(dPdv_[f], n));
      // Angle of the triangle at this corner, measured in the tangent plane.
      const glm::vec3 p1 = mesh_.positions[vertex];
      const glm::vec3 e0 =
          normalizeIfNotZero(projectOntoPlane(mesh_.positions[c[(i + 2) % 3]] - p1, n));
      const glm::vec3 e1 =
          normalizeIfNotZero(projectOntoPlane(mesh_.positions[c[(i + 1) % 3]] - p1, n));
      m.angle = std::acos(std::clamp(glm::dot(e0, e1), -1.0f, 1.0f));
      sumS += m.os;
      sumT += m.ot;
    }
    members.push_back(m);
  }
  const float marginS = 0.01f * glm::length(sumS), marginT = 0.01f * glm::length(sumT);
  bool oneSubgroup = true;
  for (const Member& m : members) {
    if (!m.any && (glm::dot(m.os, sumS) <= marginS || glm::dot(m.ot, sumT) <= marginT)) {
      oneSubgroup = false;
      break;
    }
  }
  if (oneSubgroup) {
    glm::vec3 tangent(0.0f);
    for (const Member& m : members) tangent += m.angle * m.os;
    return finalFrame(normalizeIfNotZero(tangent), orientPreserving, n);
  }
  // Rare: a corner whose subset differs from the first corner's gets a frame of its own.
  glm::vec4 groupFrame(0.0f);
  for (std::size_t k = 0; k < members.size(); ++k) {
    const Member& self = members[k];
    glm::vec3 tangent(0.0f);
    for (std::size_t j = 0; j < members.size(); ++j) {
      const Member& m = members[j];
      const bool together = j == k || self.any || m.any ||
                            (glm::dot(self.os, m.os) > -1.0f && glm::dot(self.ot, m.ot) > -1.0f);
      if (together) tangent += m.angle * m.os;  // group-with-any members add nothing
    }
    const glm::vec4 frame = finalFrame(normalizeIfNotZero(tangent), orientPreserving, n);
    const std::uint32_t f = faces[k];
    if (k == 0) {
      groupFrame = frame;
    } else if (frame != groupFrame) {
      splits.push_back({3 * f + std::uint32_t(cornerOf(&welded_[3 * f], vertex)), frame});
    }
  }
  return groupFrame;
}

// Step 7: the first healthy corner at the same welded vertex, in triangle order, lends its frame.
void TangentGenerator::copyToDegenerateCorners() {
  for (std::uint32_t f = 0; f < flags_.size(); ++f) {
    if (!(flags_[f] & kDegenerate)) continue;
    for (int i = 0; i < 3; ++i) {
      const std::uint32_t v = welded_[3 * f + i];
      if (vertexFirst_[v] == vertexFirst_[v + 1]) continue;
      const std::uint32_t t = vertexTris_[vertexFirst_[v]];
      cornerGroup_[3 * f + i] = cornerGroup_[3 * t + cornerOf(&welded_[3 * t], v)];
    }
  }
}

// Corners with the same welded vertex and the same frame share an output vertex; a vertex on a
// mirror seam or with several groups is split. Each welded vertex keeps a short list of its copies.
TangentFrames TangentGenerator::reindex() {
  TangentFrames out;
  out.indices.resize(corners_);
  out.tangents.reserve(groupFrame_.size());
  out.source.reserve(groupFrame_.size());
  HugeVector<std::uint32_t> next, head(mesh_.vertexCount(), kNone);
  HugeVector<std::uint32_t> groupOut(groupFrame_.size(), kNone);
  next.reserve(groupFrame_.size());
  for (std::size_t c = 0; c < corners_; ++c) {
    const std::uint32_t group = cornerGroup_[c], v = welded_[c];
    if (group != kNone && groupOut[group] != kNone) {
      out.indices[c] = groupOut[group];
      continue;
    }
    const glm::vec4 frame = group != kNone ? groupFrame_[group] : fallbackFrame(mesh_.normals[v]);
    std::uint32_t o = head[v];
    while (o != kNone && out.tangents[o] != frame) o = next[o];
    if (o == kNone) {
      o = static_cast<std::uint32_t>(out.tangents.size());
      out.tangents.push_back(frame);
      out.source.push_back(v);
      next.push_back(head[v]);
      head[v] = o;
    }
    if (group != kNone) groupOut[group] = o;
    out.indices[c] = o;
  }
  return out;
}

TangentFrames TangentGenerator::run(TangentStats* stats) {
  const std::size_t vertices = mesh_.vertexCount();
  if (mesh_.normals.size() != vertices || mesh_.uvs.size() != vertices ||
      mesh_.indices.size() % 3 != 0 || vertices >= kNone || mesh_.indices.size() >= kNone) {
    throw std::invalid_argument(
        "generateTangents: needs one normal and one uv per position and a "
        "triangle list (" +
        std::to_string(vertices) + " positions, " + std::to_string(mesh_.normals.size()) +
        " normals, " + std::to_string(mesh_.uvs.size()) + " uvs, " +
        std::to_string(mesh_.indices.size()) + " indices)");
  }
  for (std::uint32_t index : mesh_.indices) {
    if (index >= vertices) {
      throw std::invalid_argument("generateTangents: index " + std::to_string(index) +
                                  " out of range (" + std::to_string(vertices) + " vertices)");
    }
  }
  corners_ = mesh_.indices.size();
  weld();
  flags_.resize(mesh_.triangleCount());
  dPdu_.resize(flags_.size());
  dPdv_.resize(flags_.size());
  // Independent per triangle: two halves, the second on its own thread when there is enough work.
  const auto analyze = [this](std::size_t first, std::size_t last) {
    std::size_t zero = 0;
    for (std::size_t f = first; f < last; ++f) {
      const Triangle tri = analyzeTriangle(mesh_, &welded_[3 * f]);
      flags_[f] = tri.flags;
      dPdu_[f] = tri.dPdu;
      dPdv_[f] = tri.dPdv;
      if (tri.flags & kZeroArea) ++zero;
    }
    return zero;
  };
  const std::size_t tris = flags_.size(), middle = tris / 2;
  std::size_t zeroArea = 0;
  if (tris >= 20000) {
    std::size_t zeroSecond = 0;
    inParallel([&] { zeroArea = analyze(0, middle); },
               [&] { zeroSecond = analyze(middle, tris); });
    zeroArea += zeroSecond;
  } else {
    zeroArea = analyze(0, tris);
  }
  buildVertexTriangles();
  linkNeighbours();
  buildGroups();
  copyToDegenerateCorners();
  TangentFrames out = reindex();
  if (stats) {
    stats->triangles = flags_.size();
    stats->degenerateTriangles = zeroArea;
    stats->verticesIn = vertices;
    stats->verticesOut = out.source.size();
  }
  return out;
}

}  // namespace

TangentFrames generateTangentFrames(const MeshData& mesh, TangentStats* stats) {
  return TangentGenerator(mesh).run(stats);
}

MeshData generateTangents(const MeshData& mesh, TangentStats* stats) {
  const TangentFrames frames = generateTangentFrames(mesh, stats);
  const std::size_t n = frames.source.size();
  MeshData out;  // std::vectors (MeshData's), so their pages are advised by hand
  reserveHuge(out.positions, n);
  reserveHuge(out.normals, n);
  reserveHuge(out.uvs, n);
  reserveHuge(out.tangents, n);
  reserveHuge(out.indices, frames.indices.size());
  out.positions.resize(n);
  out.normals.resize(n);
  out.uvs.resize(n);
  for (std::size_t o = 0; o < n; ++o) {
    out.positions[o] = mesh.positions[frames.source[o]];
    out.normals[o] = mesh.normals[frames.source[o]];
    out.uvs[o] = mesh.uvs[frames.source[o]];
  }
  out.tangents.assign(frames.tangents.begin(), frames.tangents.end());
  out.indices.assign(frames.indices.begin(), frames.indices.end());
  return out;
}

}  // namespace wrinkle
