#include "cli/outputs.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <fstream>

namespace fs = std::filesystem;

namespace wrinkle {
namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  return s;
}

// Whether a new file can be made in `dir`: the system's reason when not.
Status probeFolder(const fs::path& dir) {
  const fs::path probe = temporaryPath(dir / "probe");
  const int fd = ::open(probe.c_str(), O_CREAT | O_EXCL | O_WRONLY, 0600);
  if (fd < 0) return Error{std::strerror(errno)};
  ::close(fd);
  ::unlink(probe.c_str());
  return {};
}

fs::path folderOf(const fs::path& path) {
  return path.parent_path().empty() ? fs::path(".") : path.parent_path();
}

}  // namespace

Status checkOutputPath(const std::string& option, const fs::path& path,
                       std::initializer_list<const char*> extensions) {
  const std::string where = option + " '" + path.string() + "': ";
  if (extensions.size() > 0) {
    const std::string ext = lower(path.extension().string());
    std::string list;
    bool ok = false;
    for (const char* e : extensions) {
      ok |= ext == e;
      list += (list.empty() ? "" : " or ") + std::string(e);
    }
    if (!ok) return Error{where + "the file name must end in " + list};
  }
  const fs::path dir = folderOf(path);
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    return Error{where + "folder '" + dir.string() + "' does not exist"};
  if (fs::is_directory(path, ec)) return Error{where + "is a folder"};
  removeStaleTemporaries(dir);
  if (Status s = probeFolder(dir); !s)
    return Error{where + "cannot create files in folder '" + dir.string() + "' (" +
                 s.error().message + ")"};
  return {};
}

Status checkOutputFolder(const std::string& option, const fs::path& dir) {
  const std::string where = option + " '" + dir.string() + "': ";
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    return Error{where + "is a file, not a folder"};
  const fs::path target = fs::is_directory(dir, ec) ? dir : folderOf(dir);
  if (!fs::is_directory(target, ec))
    return Error{where + "folder '" + target.string() + "' does not exist"};
  removeStaleTemporaries(target);
  if (Status s = probeFolder(target); !s)
    return Error{where + "cannot create files in folder '" + target.string() + "' (" +
                 s.error().message + ")"};
  return {};
}

Status checkNotInput(const std::string& option, const fs::path& output, const std::string& inputOption,
                     const fs::path& input, bool force) {
  std::error_code ec;
  if (force || input.empty() || !fs::exists(output, ec) || !fs::equivalent(output, input, ec)) return {};
  return Error{option + " '" + output.string() + "': is " + inputOption + " '" + input.string() +
               "', which the run reads; give --force to replace it"};
}

Status OutputBatch::writeImage(const fs::path& path, const ImageData& image) {
  Temporary staged(temporaryPath(folderOf(path) / path.filename()));
  const fs::path& temp = staged.path();
  if (Status s = wrinkle::writeImage(temp, image); !s) {
    // The message names the user's path, not the temporary.
    std::string message = s.error().message;
    const std::string t = temp.string();
    for (std::size_t at; (at = message.find(t)) != std::string::npos;)
      message.replace(at, t.size(), path.string());
    return Error{message};
  }
  staged_.emplace_back(std::move(staged), path);
  return {};
}

Status OutputBatch::writeText(const fs::path& path, const std::string& content) {
  Temporary staged(temporaryPath(folderOf(path) / path.filename()));
  {
    std::ofstream out(staged.path(), std::ios::binary);
    out << content;
    if (!out.flush()) return Error{"cannot write '" + path.string() + "'"};
  }
  staged_.emplace_back(std::move(staged), path);
  return {};
}

Status OutputBatch::commit() {
  for (auto& [temp, final] : staged_) {
    std::error_code ec;
    fs::rename(temp.path(), final, ec);
    if (ec) return Error{final.string() + ": cannot move into place: " + ec.message()};
    temp.release();
  }
  staged_.clear();
  return {};
}

}  // namespace wrinkle
