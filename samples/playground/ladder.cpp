// The playground's scenes: the user's height (HeightFunction::Shader) on the shape, with the
// method of a request, built by the engine exactly as `wrinkle render` builds its procedural
// scenes; and the exact reference each method's normals are measured against.
#include <sstream>

#include "playground.h"

namespace wrinkle::playground {

Result<std::vector<BumpMethod>> parseMethodList(const std::string& list) {
  if (list == "all") return std::vector<BumpMethod>(std::begin(kLadder), std::end(kLadder));
  std::vector<BumpMethod> methods;
  std::istringstream in(list);
  for (std::string name; std::getline(in, name, ',');) {
    auto m = parseBumpMethod(name);
    if (!m) return Error{"--compare: " + m.error().message};
    methods.push_back(*m);
  }
  return methods;
}

ProceduralSceneDesc sceneDesc(const RenderRequest& r, const std::filesystem::path& file) {
  ProceduralSceneDesc d;
  d.shape = ShapeKind(r.shape);
  d.method = BumpMethod(r.method);
  d.height = {.function = HeightFunction::Shader,
              .shaderFile = file,
              .step = r.step,
              .referenceStep = r.referenceStep};
  d.normalMapSize = int(r.normalMapSize);
  d.normalMapFormat = NormalMapFormat(r.normalMapFormat);
  d.displacedSegments = int(r.displacedSegments);
  d.displacement = Displacement::Tessellation;  // the CPU cannot evaluate the user's height
  d.heightFilter = HeightFilter(r.heightFilter);
  d.bumpSampling = TextureSampling(r.bumpSampling);
  d.precision = ShadingPrecision(r.precision);
  d.aspect = float(r.width) / float(r.height);
  return d;
}

ProceduralSceneDesc referenceDesc(ProceduralSceneDesc desc) {
  // The displaced method's pixels see the displaced geometry: its reference is the exact normal
  // at the same (u, v) on that same geometry, so both rasterize alike.
  desc.displaceMesh = desc.method == BumpMethod::Displaced;
  desc.method = BumpMethod::Exact;
  desc.precision = ShadingPrecision::Fp32;
  desc.bakedNormalMap.reset();
  return desc;
}

bool readsNormalMap(BumpMethod m) {
  return m == BumpMethod::NormalMap || m == BumpMethod::NormalMapCotangent;
}

}  // namespace wrinkle::playground
