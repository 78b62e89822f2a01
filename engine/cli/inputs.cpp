#include "cli/inputs.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace wrinkle {

Status checkInputFile(const std::string& option, const std::filesystem::path& path, bool allowEmpty) {
  const std::string where = option + " '" + path.string() + "': ";
  if (path.empty()) return Error{option + ": the file name is empty"};
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    return Error{where + (errno == ENOENT ? std::string("no such file") : std::strerror(errno))};
  if (S_ISDIR(st.st_mode)) return Error{where + "is a folder, not a file"};
  if (!S_ISREG(st.st_mode)) return Error{where + "is not a regular file (a pipe, socket or device)"};
  // O_NONBLOCK: never wait on the open itself; the file is regular, so reads are unaffected.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return Error{where + "cannot be read (" + std::strerror(errno) + ")"};
  ::close(fd);
  if (st.st_size == 0 && !allowEmpty) return Error{where + "is empty"};
  return {};
}

}  // namespace wrinkle
