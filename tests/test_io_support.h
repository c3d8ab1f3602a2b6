#pragma once
// Hostile-file tests of the readers: write a file's text, read it back, get the refusal.
#include <fstream>
#include <string>

#include "sqe/errors.h"
#include "sqe/io/mesh_io.h"
#include "test_support.h"

namespace sqe::test {

/// Writes `text` (bytes as given) to the test's temporary `name`; returns its path.
inline std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = temp_path(name);
  std::ofstream out(path, std::ios::binary);
  out << text;
  return path;
}

/// The message of the ParseError read_mesh throws, "(accepted)" when it throws none.
inline std::string read_error(const std::string& path) {
  try {
    read_mesh(path);
  } catch (const ParseError& e) {
    return e.what();
  }
  return "(accepted)";
}

}  // namespace sqe::test
