// A run's input files, checked the same way in every front end before any work: the one-line
// refusal says which of the usual mistakes it is (no such file, a folder, not a regular file,
// unreadable, empty) instead of the decoder's reaction to it.
#pragma once

#include <filesystem>
#include <string>

#include "core/error.h"

namespace wrinkle {

/// `option 'path': ...` unless `path` names a regular file (or a link to one) that this process
/// can open for reading and that is not empty (unless `allowEmpty`: the playground's shader, whose
/// compiler says what an empty one lacks). The file is opened and closed, nothing is read.
Status checkInputFile(const std::string& option, const std::filesystem::path& path, bool allowEmpty = false);

}  // namespace wrinkle
