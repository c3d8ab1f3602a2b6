#pragma once
// File-name helpers the readers, writers and figures share.
#include <string>

namespace sqe {

/// The extension of the file name in `path`, lower-case and without the dot ("obj" for
/// "dir.v2/Shape.OBJ"; "" when there is none). std::filesystem's rule: a leading dot
/// (".obj") is a name, not an extension.
std::string lowercase_extension(const std::string& path);

}  // namespace sqe
