// libFuzzer target over the other text inputs of the program: handle path files (`sqe flow
// --paths`, parsed against a generated planar grid or tet box) and run files (`--config`, the
// reader with its size, nesting and repeated-key checks). The first byte selects: 0 paths on the
// grid, 1 paths on the tet box, 2 a run file; the rest is the file.
// A ParseError (paths) or InvalidArgument (run files) is the expected answer to a bad file;
// anything else escaping, a crash, a sanitizer report, a hang or an allocation beyond
// -rss_limit_mb is a bug. Run it with a large -max_len too (scripts/run-fuzz.sh, SQE_FUZZ_SLOW):
// the size limits are only reached by large inputs.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <string>

#include "run_file.h"
#include "sqe/errors.h"
#include "sqe/io/handle_paths_io.h"
#include "sqe/mesh_generators.h"

namespace {

void write_file(const std::string& path, const char* data, size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(data, static_cast<std::streamsize>(size));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const int kind = data[0] % 3;
  // One file per process, so parallel fuzzing jobs do not share files.
  static const std::string path = "/tmp/sqe_fuzz_text_" + std::to_string(getpid());
  write_file(path, reinterpret_cast<const char*>(data + 1), size - 1);
  if (kind < 2) {
    static const sqe::Mesh meshes[] = {sqe::planar_grid(4, 3), sqe::tet_box(2, 2, 1)};
    try {
      sqe::read_handle_paths(path, meshes[kind]);
    } catch (const sqe::ParseError&) {
    }
    return 0;
  }
  try {
    sqe::cli::read_run_file(path);
  } catch (const sqe::InvalidArgument&) {
  }
  return 0;
}
