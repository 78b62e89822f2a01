// What a batch of renders on one Context shares (wrinkle golden's cases, a test's series): the
// pipelines per variant, the textures per content and the offscreen targets per size. Give one to
// renderOffscreen() (RenderOptions::cache) or GpuScene::create(); each scene then creates only
// what no earlier scene of the batch has created. A scene built without one gets a cache of its
// own, so equal textures of its objects are uploaded once. Everything made stays until the cache
// goes (with each texture's source pixels, kept for the comparison): one cache per batch, not per
// process.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/error.h"
#include "gpu/descriptors.h"
#include "gpu/offscreen.h"
#include "gpu/pipeline.h"
#include "gpu/texture.h"
#include "image/image_data.h"

namespace wrinkle {

class Context;

/// A variant's pipeline with the descriptor set layout it was made with.
struct CachedPipeline {
  DescriptorSetLayout setLayout;
  Pipeline pipeline;
};

/// What the cache created and what it handed out again, by kind.
struct RenderCacheStats {
  int pipelinesCreated = 0, pipelinesReused = 0;
  int texturesCreated = 0, texturesReused = 0;
  int targetsCreated = 0, targetsReused = 0;
};

class RenderCache {
 public:
  RenderCache() = default;
  RenderCache(const RenderCache&) = delete;
  RenderCache& operator=(const RenderCache&) = delete;

  /// The pipeline made for `key`, which must name everything the pipeline depends on (the
  /// renderer's key: shader defines, stages, vertex streams, attachment formats, cull mode);
  /// `make` runs only when no pipeline has that key.
  Result<std::shared_ptr<const CachedPipeline>> pipeline(
      const std::string& key, const std::function<Result<CachedPipeline>()>& make);

  /// The texture made from `source` by `recipe` (everything but the pixels that decides the
  /// texture: format, mips, sampler, a derivation): the same pixels (compared byte for byte, not
  /// by hash alone) and recipe give the texture made before. `make` records its upload into the
  /// caller's UploadBatch: the entry is pending until commitPending() (after that batch's submit)
  /// and dropped by discardPending() (the submit failed), so no scene gets a texture whose upload
  /// never ran.
  Result<std::shared_ptr<const Texture>> texture(const std::shared_ptr<const ImageData>& source,
                                                 const std::string& recipe,
                                                 const std::function<Result<Texture>()>& make);
  void commitPending();
  void discardPending();

  /// Drops the entries still pending when it goes, unless commit() ran: GpuScene::create holds
  /// one over a scene's upload, so that no way out of it (an Error, or an exception such as a
  /// fill's bad_alloc) leaves a texture in the cache whose upload never ran.
  class PendingScope {
   public:
    explicit PendingScope(RenderCache& cache) : cache_(cache) {}
    PendingScope(const PendingScope&) = delete;
    PendingScope& operator=(const PendingScope&) = delete;
    ~PendingScope() {
      if (!committed_) cache_.discardPending();
    }
    void commit() {
      cache_.commitPending();
      committed_ = true;
    }

   private:
    RenderCache& cache_;
    bool committed_ = false;
  };

  /// An offscreen target of `desc`, the same one for every render of that size and attachments
  /// (each frame clears it). Shared: a frame that times out hands it to the context.
  std::shared_ptr<OffscreenTarget> target(const Context& ctx, const OffscreenDesc& desc);

  const RenderCacheStats& stats() const { return stats_; }

 private:
  struct TextureEntry {
    std::shared_ptr<const ImageData> source;  // kept to compare the pixels of a later request
    std::shared_ptr<const Texture> texture;
    std::optional<std::uint64_t> hash;  // of the pixels, taken when a request first needs it
  };
  using TextureMap = std::multimap<std::string, TextureEntry>;
  std::map<std::string, std::shared_ptr<const CachedPipeline>> pipelines_;
  // By the recipe and the pixels' size, channels and type. The pixels are hashed only when a
  // request meets an entry of the same key: a 2048^2 colour map's 12 MB cost ~4 ms to hash.
  TextureMap textures_;
  std::vector<TextureMap::iterator> pending_;
  std::map<std::string, std::shared_ptr<OffscreenTarget>> targets_;
  RenderCacheStats stats_;
};

}  // namespace wrinkle
