#include "sqe/io/input_file.h"

#include <cerrno>
#include <cstring>

#include <sys/stat.h>

#include "sqe/errors.h"

namespace sqe {

void check_regular_input(const std::string& path, const std::string& kind) {
  struct stat st;
  if (::stat(path.c_str(), &st) != 0) return;  // the open says why
  if (S_ISDIR(st.st_mode)) throw ParseError(path + ": is a folder, not a " + kind + " file");
  if (!S_ISREG(st.st_mode))
    throw ParseError(path + ": is not a regular file (a device, pipe or socket is never read as a " + kind + " file)");
}

std::ifstream open_input_file(const std::string& path, const std::string& kind, std::ios::openmode mode) {
  check_regular_input(path, kind);
  std::ifstream in(path, mode);
  if (!in) throw ParseError(path + ": cannot open: " + std::strerror(errno));
  return in;
}

}  // namespace sqe
