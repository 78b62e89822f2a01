// Loads a glTF, renders it offscreen with the normal-map method through an installed wrinkle, and
// compares the image with a reference. Usage: render-compare SCENE.gltf REFERENCE.png OUT.png
#include <algorithm>
#include <cstdio>
#include <cstdlib>

#include "core/install_dirs.h"
#include "gltf/import.h"
#include "gpu/context.h"
#include "gpu/shader_compiler.h"
#include "image/image_data.h"
#include "render/renderer.h"

int fail(const std::string& message) {
  std::fprintf(stderr, "render-compare: %s\n", message.c_str());
  return 2;
}

int main(int argc, char** argv) {
  using namespace wrinkle;
  if (argc != 4) return fail("usage: render-compare SCENE.gltf REFERENCE.png OUT.png");
  auto module = imageIoModulePath();
  if (!module) return fail(module.error().message);
  std::printf("prefix %s\nshaders %s\nimage module %s\n", installPrefix().c_str(),
              defaultShaderDir().c_str(), module->c_str());

  auto scene = loadGltf(argv[1]);
  if (!scene) return fail(scene.error().message);
  for (SceneObject& object : scene->objects)
    if (object.material.normalMap) object.material.method = BumpMethod::NormalMap;
  scene->camera = orthographicCamera({0, 0, -5}, {0, 0, 0}, 1.3f, 1.0f);
  scene->light = {.position = {-0.4f, 0.5f, -1.0f}, .directional = true};

  auto ctx = Context::create({.validation = true});
  if (!ctx) return fail(ctx.error().message);
  ShaderCompiler compiler(ShaderCompilerOptions{});
  auto rendered = renderOffscreen(**ctx, compiler, *scene, {.width = 256, .height = 256});
  if (!rendered) return fail(rendered.error().message);
  if ((*ctx)->validationMessageCount() != 0) return fail("the validation layer reported messages");
  if (Status s = writeImage(argv[3], rendered->color); !s) return fail(s.error().message);

  auto reference = readImage(argv[2]);
  if (!reference) return fail(reference.error().message);
  const ImageData& image = rendered->color;
  if (reference->width != image.width || reference->height != image.height ||
      reference->channels != image.channels || reference->type != image.type)
    return fail("the reference is not a 256x256 RGBA8 image");
  int largest = 0;
  for (std::size_t i = 0; i < image.pixels.size(); ++i)
    largest = std::max(largest, std::abs(int(image.pixels[i]) - int(reference->pixels[i])));
  std::printf("largest difference from the reference: %d codes\n", largest);
  return largest <= 1 ? 0 : 1;
}
