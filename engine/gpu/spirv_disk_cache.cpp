#include "gpu/spirv_disk_cache.h"

#include <algorithm>
#include <chrono>
#include <string>
#include <system_error>
#include <vector>

namespace wrinkle {
namespace {

namespace fs = std::filesystem;

// A temporary this old belongs to a process that died mid-write (a write takes milliseconds).
constexpr auto kStaleTemporary = std::chrono::hours(1);

struct CacheFile {
  fs::path path;
  std::uint64_t bytes = 0;
  fs::file_time_type used;
};

// The folder's .spv files; stale temporaries removed on the way. Entries that vanish or cannot
// be read while listing are left out.
std::vector<CacheFile> listCacheFiles(const fs::path& dir) {
  std::vector<CacheFile> files;
  std::error_code ec;
  const auto now = fs::file_time_type::clock::now();
  for (auto it = fs::directory_iterator(dir, ec); !ec && it != fs::directory_iterator();
       it.increment(ec)) {
    std::error_code fileEc;
    if (!it->is_regular_file(fileEc)) continue;
    const fs::file_time_type used = it->last_write_time(fileEc);
    if (fileEc) continue;
    const std::string name = it->path().filename().string();
    if (name.find(".spv.tmp-") != std::string::npos) {
      if (now - used > kStaleTemporary) fs::remove(it->path(), fileEc);
      continue;
    }
    if (it->path().extension() != ".spv") continue;
    const std::uintmax_t bytes = it->file_size(fileEc);
    if (fileEc) continue;
    files.push_back({it->path(), std::uint64_t(bytes), used});
  }
  return files;
}

}  // namespace

SpirvCachePrune pruneSpirvCache(const fs::path& dir, std::uint64_t keepBytes) {
  std::vector<CacheFile> files = listCacheFiles(dir);
  SpirvCachePrune result;
  for (const CacheFile& f : files) result.bytesBefore += f.bytes;
  result.bytesAfter = result.bytesBefore;
  if (result.bytesBefore <= keepBytes) return result;
  std::sort(files.begin(), files.end(),
            [](const CacheFile& a, const CacheFile& b) { return a.used < b.used; });
  for (const CacheFile& f : files) {
    if (result.bytesAfter <= keepBytes) break;
    std::error_code ec;
    // false without an error: another process removed it first; it is gone either way.
    if (fs::remove(f.path, ec)) ++result.filesRemoved;
    if (!ec) result.bytesAfter -= f.bytes;
  }
  return result;
}

void touchSpirvCacheFile(const fs::path& path) {
  std::error_code ec;
  fs::last_write_time(path, fs::file_time_type::clock::now(), ec);
}

}  // namespace wrinkle
