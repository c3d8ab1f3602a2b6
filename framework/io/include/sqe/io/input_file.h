#pragma once
// Opening an input: every reader goes through here, so an input is always a regular file and a
// device, pipe or socket (which may never end: /dev/zero, a FIFO) is refused before any byte.
#include <fstream>
#include <string>

namespace sqe {

/// Opens `path` for reading as a `kind` file ("mesh", "handle", "handle path"). Throws ParseError
/// "PATH: is a folder, not a KIND file", "PATH: is not a regular file (...)" or
/// "PATH: cannot open: REASON". A symlink to a regular file is a regular file.
std::ifstream open_input_file(const std::string& path, const std::string& kind,
                              std::ios::openmode mode = std::ios::in);

/// Throws ParseError (as open_input_file) when `path` names a folder or anything but a regular
/// file; a path that does not exist is left to the reader, which says why.
void check_regular_input(const std::string& path, const std::string& kind);

}  // namespace sqe
