// libFuzzer target over every mesh reader. The first byte selects the format (OBJ, OFF, PLY,
// Medit, TetGen, Gmsh); the rest is the file (for TetGen: the .node text, a NUL byte, the .ele text).
// A ParseError is the expected answer to a bad file; anything else escaping read_mesh, a crash, a
// sanitizer report, a hang or an allocation beyond -rss_limit_mb is a bug.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>

#include "sqe/errors.h"
#include "sqe/io/mesh_io.h"

namespace {

const char* const kExtensions[] = {"obj", "off", "ply", "mesh", "node", "msh"};
constexpr int kFormats = sizeof(kExtensions) / sizeof(kExtensions[0]);

void write_file(const std::string& path, const char* data, size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(data, static_cast<std::streamsize>(size));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const char* ext = kExtensions[data[0] % kFormats];
  const char* body = reinterpret_cast<const char*>(data + 1);
  const size_t length = size - 1;
  // One folder per process, so parallel fuzzing jobs do not share files.
  static const std::string stem = "/tmp/sqe_fuzz_" + std::to_string(getpid()) + "_input";
  if (std::string(ext) == "node") {
    const std::string text(body, length);
    const size_t split = text.find('\0');
    write_file(stem + ".node", body, split == std::string::npos ? length : split);
    write_file(stem + ".ele", split == std::string::npos ? "" : body + split + 1,
               split == std::string::npos ? 0 : length - split - 1);
  } else {
    write_file(stem + "." + ext, body, length);
  }
  try {
    sqe::read_mesh(stem + "." + ext);
  } catch (const sqe::ParseError&) {
  }
  return 0;
}
