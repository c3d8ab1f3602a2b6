#pragma once
// File-name helpers the readers, writers and figures share.
#include <string>

namespace sqe {

/// The extension of the file name in `path`, lower-case and without the dot ("obj" for
/// "dir.v2/Shape.OBJ"; "" when there is none). std::filesystem's rule: a leading dot
/// (".obj") is a name, not an extension.
std::string lowercase_extension(const std::string& path);

/// `text` as part of a file name that every file system and shell takes: ':' becomes '_', '='
/// is dropped, any other character outside [A-Za-z0-9._+-] becomes '_'
/// ("arap:beta=0.2:iterations=50" -> "arap_beta0.2_iterations50").
std::string file_name_part(const std::string& text);

}  // namespace sqe
