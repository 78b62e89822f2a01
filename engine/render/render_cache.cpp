#include "render/render_cache.h"

#include <cstring>
#include <span>

namespace wrinkle {
namespace {

// A 64-bit hash of the bytes, eight at a time (a multiply-xorshift mix): only to find candidates;
// a match is confirmed by comparing the bytes.
std::uint64_t hashBytes(const std::byte* data, std::size_t size, std::uint64_t h) {
  constexpr std::uint64_t k = 0x9e3779b97f4a7c15ull;
  std::size_t i = 0;
  for (; i + 8 <= size; i += 8) {
    std::uint64_t w;
    std::memcpy(&w, data + i, 8);
    h = (h ^ w) * k;
    h ^= h >> 29;
  }
  for (; i < size; ++i) h = (h ^ std::uint64_t(data[i])) * k;
  return h ^ (h >> 32);
}

// What an image's texture is made from: its pixels, or its encoded bytes where the decoding waits
// for the texture (ImageData::encoded; such an image is not matched with a decoded one).
std::span<const std::byte> contentOf(const ImageData& image) {
  return image.encoded ? std::span<const std::byte>(image.encoded->bytes)
                       : std::span<const std::byte>(image.pixels);
}

bool samePixels(const ImageData& a, const ImageData& b) {
  const std::span<const std::byte> ca = contentOf(a), cb = contentOf(b);
  return a.width == b.width && a.height == b.height && a.channels == b.channels &&
         a.type == b.type && bool(a.encoded) == bool(b.encoded) && ca.size() == cb.size() &&
         std::memcmp(ca.data(), cb.data(), ca.size()) == 0;
}

}  // namespace

Result<std::shared_ptr<const CachedPipeline>> RenderCache::pipeline(
    const std::string& key, const std::function<Result<CachedPipeline>()>& make) {
  if (auto it = pipelines_.find(key); it != pipelines_.end()) {
    ++stats_.pipelinesReused;
    return it->second;
  }
  auto made = make();
  if (!made) return made.error();
  ++stats_.pipelinesCreated;
  auto entry = std::make_shared<const CachedPipeline>(std::move(*made));
  pipelines_.emplace(key, entry);
  return entry;
}

Result<std::shared_ptr<const Texture>> RenderCache::texture(
    const std::shared_ptr<const ImageData>& source, const std::string& recipe,
    const std::function<Result<Texture>()>& make) {
  const std::string key = recipe + "|" + std::to_string(source->width) + "x" + std::to_string(source->height) +
                          "x" + std::to_string(source->channels) + "/" + std::to_string(int(source->type));
  const auto hashOf = [](const ImageData& image) {
    const std::span<const std::byte> content = contentOf(image);
    return hashBytes(content.data(), content.size(), image.encoded ? 1 : 0);
  };
  std::optional<std::uint64_t> h;
  for (auto [it, end] = textures_.equal_range(key); it != end; ++it) {
    TextureEntry& e = it->second;
    if (!h) h = hashOf(*source);
    if (!e.hash) e.hash = hashOf(*e.source);
    if (*e.hash == *h && samePixels(*e.source, *source)) {
      ++stats_.texturesReused;
      return e.texture;
    }
  }
  auto made = make();
  if (!made) return made.error();
  ++stats_.texturesCreated;
  auto texture = std::make_shared<const Texture>(std::move(*made));
  pending_.push_back(textures_.emplace(key, TextureEntry{source, texture, h}));
  return texture;
}

void RenderCache::commitPending() { pending_.clear(); }

void RenderCache::discardPending() {
  for (auto it : pending_) textures_.erase(it);
  pending_.clear();
}

std::shared_ptr<OffscreenTarget> RenderCache::target(const Context& ctx,
                                                     const OffscreenDesc& desc) {
  const std::string key = std::to_string(desc.width) + "x" + std::to_string(desc.height) +
                          (desc.normalAov ? "+aov" : "");
  if (auto it = targets_.find(key); it != targets_.end()) {
    ++stats_.targetsReused;
    return it->second;
  }
  ++stats_.targetsCreated;
  auto target = std::make_shared<OffscreenTarget>(ctx, desc);
  targets_.emplace(key, target);
  return target;
}

}  // namespace wrinkle
