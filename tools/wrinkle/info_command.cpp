// wrinkle info FILE [--json]: what a glTF file holds, before rendering it (gltf/summary.h).
// Nothing is decoded and no Vulkan device is created, so it answers in the time it takes to parse.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "cli/inputs.h"
#include "commands.h"
#include "gltf/summary.h"

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

namespace wrinkle::cli {
namespace {

struct InfoArgs {
  std::string file;
  bool json = false;
};

std::string quoted(const std::string& name) { return name.empty() ? "" : " \"" + name + "\""; }

std::string imageShape(const GltfImageSummary& im) {
  if (!im.format) return "neither PNG nor JPEG";
  return *im.format + " " + std::to_string(im.width) + "x" + std::to_string(im.height) + ", " +
         std::to_string(im.channels) + " channels, " + std::to_string(im.bits) + "-bit";
}

void printText(const GltfSummary& s) {
  std::printf("%s: glTF %s%s (%s)%s\n", s.file.c_str(), s.version.c_str(),
              s.minVersion.empty() ? "" : (", minVersion " + s.minVersion).c_str(),
              s.binary ? "GLB" : "JSON",
              s.generator.empty() ? "" : (", generator \"" + s.generator + "\"").c_str());
  std::printf("%zu scenes (a render draws scene %d), %zu nodes\n", s.scenes, s.scene, s.nodes);

  std::printf("\nmeshes: %zu\n", s.meshes.size());
  for (std::size_t m = 0; m < s.meshes.size(); ++m) {
    std::printf("  meshes[%zu]%s\n", m, quoted(s.meshes[m].name).c_str());
    for (const GltfPrimitiveSummary& p : s.meshes[m].primitives) {
      std::printf(
          "    primitives[%d]: %s, %zu vertices, %zu indices, %zu triangles, material %s, "
          "tangents %s%s\n",
          p.primitive, p.mode.c_str(), p.vertices, p.indices, p.triangles,
          p.material >= 0 ? std::to_string(p.material).c_str() : "default",
          tangentSourceName(p.tangents), p.drawn ? "" : " (not in the drawn scene)");
      for (const GltfAttributeSummary& a : p.attributes) {
        std::printf("      %-12s %-6s %s%s\n", a.name.c_str(), a.type.c_str(),
                    a.componentType.c_str(), a.normalized ? " normalized" : "");
      }
    }
  }
  std::printf("\nmaterials: %zu\n", s.materials.size());
  for (std::size_t m = 0; m < s.materials.size(); ++m) {
    const GltfMaterialSummary& mat = s.materials[m];
    std::printf("  materials[%zu]%s%s\n", m, quoted(mat.name).c_str(),
                mat.doubleSided ? " double-sided" : "");
    for (const GltfTextureUse& t : mat.textures) {
      std::printf("    %-45s textures[%d] -> images[%d], TEXCOORD_%d%s\n", t.slot.c_str(),
                  t.texture, t.image, t.texCoord, t.decoded ? "" : " (not used by wrinkle)");
    }
  }
  std::printf("\nimages: %zu\n", s.images.size());
  for (std::size_t i = 0; i < s.images.size(); ++i) {
    const GltfImageSummary& im = s.images[i];
    std::printf("  images[%zu]%s: %s, %s, %zu bytes%s\n", i, quoted(im.name).c_str(),
                im.storage.c_str(), imageShape(im).c_str(), im.bytes,
                im.decodedByRender ? ", decoded by a render" : ", not decoded");
  }
  std::printf("\ncameras: %zu\n", s.cameras.size());
  for (std::size_t c = 0; c < s.cameras.size(); ++c) {
    const GltfCameraSummary& cam = s.cameras[c];
    if (cam.type == "orthographic") {
      std::printf("  cameras[%zu]%s: orthographic, xmag %g, ymag %g, znear %g, zfar %g\n", c,
                  quoted(cam.name).c_str(), cam.xmag, cam.ymag, cam.znear, cam.zfar);
    } else {
      std::printf("  cameras[%zu]%s: perspective, yfov %g rad, aspect %g, znear %g, zfar %g\n", c,
                  quoted(cam.name).c_str(), cam.yfov, cam.aspectRatio, cam.znear, cam.zfar);
    }
  }
  std::printf("\nextensions: %zu\n", s.extensions.size());
  for (const GltfExtensionSummary& e : s.extensions) {
    std::printf("  %s%s: %s (%s)\n", e.name.c_str(), e.required ? " (required)" : "",
                e.support.c_str(), e.note.c_str());
  }
  for (const std::string& w : s.warnings) std::printf("warning: %s\n", w.c_str());
}

Json toJson(const GltfSummary& s) {
  Json j = {{"file", s.file},           {"container", s.binary ? "glb" : "gltf"},
            {"version", s.version},     {"minVersion", s.minVersion},
            {"generator", s.generator}, {"scenes", s.scenes},
            {"scene", s.scene},         {"nodes", s.nodes}};
  Json meshes = Json::array();
  for (const GltfMeshSummary& m : s.meshes) {
    Json prims = Json::array();
    for (const GltfPrimitiveSummary& p : m.primitives) {
      Json attrs = Json::object();
      for (const GltfAttributeSummary& a : p.attributes) {
        attrs[a.name] = {
            {"type", a.type}, {"componentType", a.componentType}, {"normalized", a.normalized}};
      }
      prims.push_back({{"mode", p.mode},
                       {"vertices", p.vertices},
                       {"indices", p.indices},
                       {"triangles", p.triangles},
                       {"material", p.material},
                       {"tangents", tangentSourceName(p.tangents)},
                       {"drawn", p.drawn},
                       {"attributes", attrs}});
    }
    meshes.push_back({{"name", m.name}, {"primitives", prims}});
  }
  j["meshes"] = meshes;
  Json materials = Json::array();
  for (const GltfMaterialSummary& m : s.materials) {
    Json textures = Json::array();
    for (const GltfTextureUse& t : m.textures) {
      textures.push_back({{"slot", t.slot},
                          {"texture", t.texture},
                          {"image", t.image},
                          {"texCoord", t.texCoord},
                          {"usedByWrinkle", t.decoded}});
    }
    materials.push_back({{"name", m.name}, {"doubleSided", m.doubleSided}, {"textures", textures}});
  }
  j["materials"] = materials;
  Json images = Json::array();
  for (const GltfImageSummary& im : s.images) {
    images.push_back({{"name", im.name},
                      {"storage", im.storage},
                      {"bytes", im.bytes},
                      {"format", im.format ? Json(*im.format) : Json(nullptr)},
                      {"width", im.width},
                      {"height", im.height},
                      {"channels", im.channels},
                      {"bits", im.bits},
                      {"decodedByRender", im.decodedByRender}});
  }
  j["images"] = images;
  Json cameras = Json::array();
  for (const GltfCameraSummary& c : s.cameras) {
    Json cam = {{"name", c.name}, {"type", c.type}, {"znear", c.znear}, {"zfar", c.zfar}};
    if (c.type == "orthographic") {
      cam["xmag"] = c.xmag;
      cam["ymag"] = c.ymag;
    } else {
      cam["yfov"] = c.yfov;
      cam["aspectRatio"] = c.aspectRatio;
    }
    cameras.push_back(cam);
  }
  j["cameras"] = cameras;
  Json extensions = Json::array();
  for (const GltfExtensionSummary& e : s.extensions) {
    extensions.push_back(
        {{"name", e.name}, {"required", e.required}, {"support", e.support}, {"note", e.note}});
  }
  j["extensions"] = extensions;
  j["warnings"] = s.warnings;
  return j;
}

int runInfo(const InfoArgs& a) {
  if (Status s = checkInputFile("FILE", a.file); !s) return fail(s.error().message);
  Result<GltfSummary> summary = summarizeGltf(a.file);
  if (!summary) return fail(summary.error().message);
  if (a.json) {
    std::printf("%s\n", toJson(*summary).dump(2).c_str());
  } else {
    printText(*summary);
  }
  return kExitOk;
}

}  // namespace

Command addInfoCommand(CLI::App& app) {
  auto a = std::make_shared<InfoArgs>();
  CLI::App* cmd = app.add_subcommand(
      "info", "Describe a glTF file: meshes, materials, textures a render decodes, extensions");
  cmd->footer("\nExample:\n  wrinkle info model.glb\n  wrinkle info --json model.gltf");
  cmd->add_option("FILE", a->file, "A .gltf or .glb")->required();
  cmd->add_flag("--json", a->json, "Print JSON instead of text");
  return {cmd, [a] { return runInfo(*a); }};
}

}  // namespace wrinkle::cli
