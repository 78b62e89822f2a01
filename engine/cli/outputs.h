// A run's output files, the same way in every front end: each path is checked before any work
// (extension, folder, that a file can be created there), and the files are written all or none
// (each to a hidden temporary beside it, renamed into place only once every one is written).
#pragma once

#include <filesystem>
#include <initializer_list>
#include <string>
#include <utility>
#include <vector>

#include "core/error.h"
#include "core/temporaries.h"
#include "image/image_data.h"

namespace wrinkle {

/// `option 'path': ...` when `path` cannot be written: its extension (compared without case) is
/// none of `extensions` (".png"...; empty list: any), its folder does not exist, or a file cannot
/// be created there (the system's reason: read-only, permission denied...), or it names a folder.
/// Creates and removes a probe file: root passes permission bits, not a read-only file system.
/// Removes the temporaries a killed wrinkle left in that folder (core/temporaries.h).
Status checkOutputPath(const std::string& option, const std::filesystem::path& path,
                       std::initializer_list<const char*> extensions);

/// The same for a folder that a run creates or fills (bench --out-dir): its parent must exist
/// and take new files.
Status checkOutputFolder(const std::string& option, const std::filesystem::path& dir);

/// `option 'output': is inputOption 'input' ...` when the two name one file (also through links
/// or another spelling) and `force` is false: a typo must not replace what the run reads. With
/// --force the run may: inputs are read whole before any output is renamed into place.
Status checkNotInput(const std::string& option, const std::filesystem::path& output,
                     const std::string& inputOption, const std::filesystem::path& input, bool force);

/// Outputs written all or none. write() puts each into a temporary beside its path; commit()
/// renames them all into place. Without commit() (an error, an exception) the destructor removes
/// every temporary, so a failed run leaves none of its outputs.
class OutputBatch {
 public:
  OutputBatch() = default;
  OutputBatch(const OutputBatch&) = delete;
  OutputBatch& operator=(const OutputBatch&) = delete;

  Status writeImage(const std::filesystem::path& path, const ImageData& image);
  Status writeText(const std::filesystem::path& path, const std::string& content);
  /// How many outputs are staged (written, not yet renamed into place).
  std::size_t staged() const { return staged_.size(); }
  Status commit();

 private:
  std::vector<std::pair<Temporary, std::filesystem::path>> staged_;  // temporary, final
};

}  // namespace wrinkle
