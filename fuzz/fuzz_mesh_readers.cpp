// libFuzzer target over every mesh reader and the handle-file parser. The first byte selects the
// format: below 252 its value mod 7 (OBJ, OFF, PLY, Medit, TetGen, Gmsh, handles), 252 legacy
// VTK, 253 VTU, 254 and 255 STL (the kept corpus predates these); the rest is the file (for
// TetGen: the .node text, a NUL byte, the .ele text). Handle files (regions and explicit lines) are parsed
// against a generated mesh that (first byte / 7) % 4 picks: a planar grid, a disk surface, a tet
// box, or the disk surface with 2D positions (pins).
// A mesh that reads is validated too (validate_mesh). A ParseError (MeshError from validation) is
// the expected answer to a bad file; anything else escaping, a crash, a sanitizer report, a hang
// or an allocation beyond -rss_limit_mb is a bug.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "sqe/errors.h"
#include "sqe/io/handle_regions.h"
#include "sqe/io/mesh_io.h"
#include "sqe/mesh_generators.h"
#include "sqe/mesh_validation.h"

namespace {

const char* const kExtensions[] = {"obj", "off", "ply", "mesh", "node", "msh", "handles"};
constexpr int kFormats = sizeof(kExtensions) / sizeof(kExtensions[0]);
/// Selected by the first bytes 252 to 255.
const char* const kLaterExtensions[] = {"vtk", "vtu", "stl", "stl"};
constexpr int kFirstLater = 252;

void write_file(const std::string& path, const char* data, size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(data, static_cast<std::streamsize>(size));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const char* ext = data[0] >= kFirstLater ? kLaterExtensions[data[0] - kFirstLater] : kExtensions[data[0] % kFormats];
  const char* body = reinterpret_cast<const char*>(data + 1);
  const size_t length = size - 1;
  if (std::string(ext) == "handles") {
    static const sqe::Mesh meshes[] = {sqe::planar_grid(4, 3), sqe::curved_patch(4, 0.3), sqe::tet_box(2, 2, 1)};
    const int pick = (data[0] / kFormats) % 4;
    const sqe::Mesh& mesh = meshes[pick % 3];
    std::istringstream in(std::string(body, length));
    try {
      sqe::parse_handles(in, "fuzz", mesh, pick == 3 ? 2 : mesh.dimension());
    } catch (const sqe::ParseError&) {
    }
    return 0;
  }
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
    sqe::validate_mesh(sqe::read_mesh(stem + "." + ext).mesh, "fuzz");
  } catch (const sqe::ParseError&) {
  } catch (const sqe::MeshError&) {
  }
  return 0;
}
