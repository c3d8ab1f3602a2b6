// Readers and writers: round trips, the OBJ face forms, binary PLY, Medit, TetGen, atomic writes.
#include <cstdio>
#include <fstream>

#include "sqe/io/atomic_file.h"
#include "sqe/errors.h"
#include "sqe/io/mesh_io.h"
#include "test_support.h"

namespace sqe {
namespace {

void write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

template <typename F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

class RoundTrip : public ::testing::TestWithParam<std::string> {};

TEST_P(RoundTrip, TriangleMeshSurvivesWriteAndRead) {
  Mesh mesh = test::jittered_grid(4, 3);
  mesh.vertices.conservativeResize(Eigen::NoChange, 3);
  mesh.vertices.col(2).setLinSpaced(-1.0, 1.0);
  const std::string path = test::temp_path("round." + GetParam());
  write_mesh(path, mesh, {{"energy", Eigen::VectorXd::LinSpaced(mesh.element_count(), 0.0, 1.0)}});
  const Mesh back = read_mesh(path).mesh;
  EXPECT_EQ(back.elements, mesh.elements);
  EXPECT_LT((back.vertices - mesh.vertices).cwiseAbs().maxCoeff(), 1e-15);
}

INSTANTIATE_TEST_SUITE_P(Formats, RoundTrip, ::testing::Values("obj", "off", "ply", "mesh"));

TEST(MeshIo, ObjUvRoundTripAndTetMedit) {
  Mesh mesh = planar_grid(2, 2);
  mesh.uv = 2.0 * mesh.vertices;
  write_obj(test::temp_path("uv.obj"), mesh);
  const Mesh back = read_mesh(test::temp_path("uv.obj")).mesh;
  EXPECT_EQ(back.uv, mesh.uv);
  const Mesh box = tet_box(2, 1, 1);
  write_medit(test::temp_path("box.mesh"), box);
  const Mesh box_back = read_mesh(test::temp_path("box.mesh")).mesh;
  EXPECT_TRUE(box_back.is_tetrahedral());
  EXPECT_EQ(box_back.elements, box.elements);
  EXPECT_EQ(box_back.vertices, box.vertices);
}

TEST(MeshIo, ObjBytesAreThoseOfPrintfOverManyBlocksOfLines) {
  // More lines than the writer formats at once (16 blocks of 4096), numbers of every kind.
  Mesh mesh = jittered_planar_grid(270, 250, 3.0, 2.0, 0.3, 7);
  mesh.vertices.conservativeResize(Eigen::NoChange, 3);
  mesh.vertices.col(2).setLinSpaced(-1e-300, 1e300);
  mesh.vertices(5, 2) = -0.0;
  mesh.vertices(6, 2) = 0.1;
  mesh.uv = mesh.vertices.leftCols(2) * (1.0 / 3.0);
  const std::string path = test::temp_path("printf.obj");
  write_obj(path, mesh);
  std::string expected = "# written by sqe\n";
  char line[256];
  for (Index v = 0; v < mesh.vertex_count(); ++v) {
    std::snprintf(line, sizeof line, "v %.17g %.17g %.17g\n", mesh.vertices(v, 0), mesh.vertices(v, 1), mesh.vertices(v, 2));
    expected += line;
  }
  for (Index v = 0; v < mesh.vertex_count(); ++v) {
    std::snprintf(line, sizeof line, "vt %.17g %.17g\n", mesh.uv(v, 0), mesh.uv(v, 1));
    expected += line;
  }
  for (Index t = 0; t < mesh.element_count(); ++t) {
    const int a = mesh.elements(t, 0) + 1, b = mesh.elements(t, 1) + 1, c = mesh.elements(t, 2) + 1;
    std::snprintf(line, sizeof line, "f %d/%d %d/%d %d/%d\n", a, a, b, b, c, c);
    expected += line;
  }
  EXPECT_EQ(read_text(path), expected);
}

TEST(MeshIo, ObjFaceFormsNegativeIndicesAndComments) {
  const std::string path = test::temp_path("forms.obj");
  write_text(path,
             "# a comment\n"
             "v 0 0 0\nv 1 0 0\nv 1 1 0   # trailing comment\nv 0 1 0\n"
             "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
             "vn 0 0 1\n"
             "g group\ns off\n"
             "f 1/1/1 2/2/1 3/3/1\n"
             "f -4//-1 -2//-1 -1//-1\n");
  const ReadResult r = read_mesh(path);
  ASSERT_EQ(r.mesh.element_count(), 2);
  EXPECT_EQ(r.mesh.elements.row(0), Eigen::RowVector3i(0, 1, 2));
  EXPECT_EQ(r.mesh.elements.row(1), Eigen::RowVector3i(0, 2, 3));
  EXPECT_EQ(r.mesh.uv.rows(), 0);  // second face has no texture coordinates
  EXPECT_EQ(r.notes.size(), 1u);
}

TEST(MeshIo, ObjErrorsNameLine) {
  const std::string path = test::temp_path("bad.obj");
  write_text(path, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n");
  EXPECT_EQ(error_of([&] { read_mesh(path); }),
            path + ":4: vertex index 4 out of range: the file defines 3 vertices before this line");
  write_text(path, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n");
  EXPECT_EQ(error_of([&] { read_mesh(path); }), path + ":4: vertex index 0 (OBJ indices start at 1)");
  write_text(path, "v 0 zero 0\n");
  EXPECT_EQ(error_of([&] { read_mesh(path); }), path + ":1: malformed coordinate 'zero'");
  EXPECT_NE(error_of([&] { read_mesh(test::temp_path("missing.obj")); }).find("cannot open"), std::string::npos);
  EXPECT_NE(error_of([&] { read_mesh(test::temp_path("mesh.xyz")); }).find("unknown mesh format"), std::string::npos);
}

TEST(MeshIo, PolygonsRefusedOrTriangulated) {
  const std::string path = test::temp_path("quad.obj");
  write_text(path, "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0.5 0.2 0\nf 1 2 3 4\n");
  EXPECT_NE(error_of([&] { read_mesh(path); }).find(":6: face 0 is a polygon with 4 vertices"), std::string::npos);
  ReadOptions options;
  options.triangulate_polygons = true;
  const ReadResult r = read_mesh(path, options);
  EXPECT_EQ(r.mesh.element_count(), 2);
  ASSERT_EQ(r.notes.size(), 1u);
  EXPECT_EQ(r.notes[0], "fan-triangulated 1 convex polygons");
  write_text(path, "v 0 0 0\nv 1 0 0\nv 0.5 0.2 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4 5\n");  // dent at vertex 3
  EXPECT_NE(error_of([&] { read_mesh(path, options); }).find("non-convex polygon"), std::string::npos);
}

TEST(MeshIo, OffWithCommentsAndColours) {
  const std::string path = test::temp_path("c.off");
  write_text(path, "COFF\n# comment\n4 2 0\n0 0 0 255 0 0 255\n1 0 0 1 1 1 1\n1 1 0 1 1 1 1\n0 1 0 1 1 1 1\n"
                   "3 0 1 2 128 128 128\n3 0 2 3\n");
  const Mesh m = read_mesh(path).mesh;
  EXPECT_EQ(m.element_count(), 2);
  EXPECT_EQ(m.vertices(2, 1), 1.0);
}

void put_float(std::string& s, float f, bool big) {
  char b[4];
  std::memcpy(b, &f, 4);
  if (big) std::reverse(b, b + 4);
  s.append(b, 4);
}
void put_int(std::string& s, int v, bool big) {
  char b[4];
  std::memcpy(b, &v, 4);
  if (big) std::reverse(b, b + 4);
  s.append(b, 4);
}

TEST(MeshIo, BinaryPlyBothEndians) {
  for (bool big : {false, true}) {
    std::string s = std::string("ply\nformat ") + (big ? "binary_big_endian" : "binary_little_endian") +
                    " 1.0\ncomment x\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
                    "property uchar red\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n";
    const float p[4][2] = {{0, 0}, {2, 0}, {2, 1}, {0, 1}};
    for (auto& v : p) {
      put_float(s, v[0], big);
      put_float(s, v[1], big);
      put_float(s, 0.0f, big);
      s.push_back(static_cast<char>(200));
    }
    for (auto face : {std::array<int, 3>{0, 1, 2}, std::array<int, 3>{0, 2, 3}}) {
      s.push_back(3);
      for (int v : face) put_int(s, v, big);
    }
    const std::string path = test::temp_path(big ? "big.ply" : "little.ply");
    write_text(path, s);
    const Mesh m = read_mesh(path).mesh;
    ASSERT_EQ(m.element_count(), 2);
    EXPECT_EQ(m.elements.row(1), Eigen::RowVector3i(0, 2, 3));
    EXPECT_EQ(m.vertices(1, 0), 2.0);
    EXPECT_EQ(m.vertices(2, 1), 1.0);
    write_text(path, s.substr(0, s.size() - 3));  // cut inside the last face
    EXPECT_NE(error_of([&] { read_mesh(path); }).find("truncated binary data"), std::string::npos);
  }
}

TEST(MeshIo, TetGenPairWithOneBasedIndices) {
  write_text(test::temp_path("t.node"), "5 3 0 0\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n5 1 1 1\n");
  write_text(test::temp_path("t.ele"), "2 4 0\n1 1 2 3 4\n2 2 3 4 5\n");
  const Mesh m = read_mesh(test::temp_path("t.ele")).mesh;
  ASSERT_TRUE(m.is_tetrahedral());
  EXPECT_EQ(m.elements.row(0), Eigen::RowVector4i(0, 1, 2, 3));
  EXPECT_EQ(m.elements.row(1), Eigen::RowVector4i(1, 2, 3, 4));
  EXPECT_EQ(read_mesh(test::temp_path("t.node")).mesh.elements, m.elements);
}

TEST(MeshIo, MeditTwoDimensional) {
  write_text(test::temp_path("p.mesh"),
             "MeshVersionFormatted 1\nDimension 2\nVertices\n3\n0 0 1\n1 0 1\n0 1 1\nEdges\n1\n1 2 0\n"
             "Triangles\n1\n1 2 3 0\nEnd\n");
  const Mesh m = read_mesh(test::temp_path("p.mesh")).mesh;
  EXPECT_TRUE(m.is_planar());
  EXPECT_EQ(m.element_count(), 1);
}

TEST(MeshIo, VtkHasCellsAndFields) {
  const Mesh box = tet_box(1, 1, 1);
  write_vtk(test::temp_path("box.vtk"), box, {{"volume", element_measures(box)}});
  const std::string text = read_text(test::temp_path("box.vtk"));
  EXPECT_NE(text.find("CELLS 6 30"), std::string::npos);
  EXPECT_NE(text.find("CELL_DATA 6\nSCALARS volume double 1"), std::string::npos);
  EXPECT_THROW(write_vtk(test::temp_path("bad.vtk"), box, {{"short", Eigen::VectorXd::Ones(2)}}), InvalidArgument);
}

TEST(MeshIo, UvSurvivesPlyAndVtk) {
  Mesh mesh = planar_grid(2, 2);
  mesh.uv = 0.5 * mesh.vertices;
  mesh.uv(4, 1) = 1.0 / 3.0;  // full precision, not a short decimal
  write_ply(test::temp_path("uv.ply"), mesh);
  const Mesh back = read_mesh(test::temp_path("uv.ply")).mesh;
  EXPECT_EQ(back.uv, mesh.uv);
  write_vtk(test::temp_path("uv.vtk"), mesh);
  const std::string vtk = read_text(test::temp_path("uv.vtk"));
  EXPECT_NE(vtk.find("POINT_DATA 9\nTEXTURE_COORDINATES uv 2 double\n0 0\n"), std::string::npos) << vtk;
  EXPECT_EQ(read_mesh(test::temp_path("uv.vtk")).mesh.uv, mesh.uv);
}

TEST(MeshIo, PlyReaderTakesTheUsualTextureCoordinateNames) {
  for (const auto& names : {std::pair<std::string, std::string>{"s", "t"}, {"u", "v"}, {"texture_u", "texture_v"}}) {
    const std::string path = test::temp_path("st.ply");
    write_text(path, "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float " +
                         names.first + "\nproperty float " + names.second +
                         "\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                         "0 0 0.5 0.25\n1 0 1 0\n0 1 0 1\n3 0 1 2\n");
    const Mesh m = read_mesh(path).mesh;
    ASSERT_EQ(m.uv.rows(), 3) << names.first;
    EXPECT_EQ(m.uv.row(0), Eigen::RowVector2d(0.5, 0.25)) << names.first;
  }
}

TEST(MeshIo, FormatsWithoutUvRefuseToDropThemUnlessTold) {
  Mesh mesh = planar_grid(1, 1);
  mesh.uv = mesh.vertices;
  const std::string off = test::temp_path("uv.off");
  EXPECT_EQ(error_of([&] { write_off(off, mesh); }),
            off + ": OFF cannot store the mesh's texture coordinates (uv); write .obj, .ply, .vtk or .vtu to keep them");
  EXPECT_THROW(write_mesh(off, mesh, {}, UnstorableUv::refuse), InvalidArgument);
  EXPECT_THROW(write_medit(test::temp_path("uv.mesh"), mesh), InvalidArgument);
  write_mesh(off, mesh);  // default: a deformed copy of a textured input keeps its geometry
  EXPECT_EQ(read_mesh(off).mesh.elements, mesh.elements);
  write_off(off, mesh, UnstorableUv::drop);
  mesh.uv.resize(0, 0);
  write_off(off, mesh);
}

TEST(AtomicFile, FailureLeavesTargetUntouchedAndNoTemporary) {
  const std::string path = test::temp_path("atomic.txt");
  write_text(path, "old");
  EXPECT_THROW(write_file_atomically(path, [](std::ostream& out) {
                 out << "half";
                 throw Error("interrupted");
               }),
               Error);
  EXPECT_EQ(read_text(path), "old");
  for (const auto& entry : std::filesystem::directory_iterator(test::temp_path("")))
    EXPECT_EQ(entry.path().filename().string().find(".sqe-"), std::string::npos) << entry.path();  // no temporary left
  EXPECT_THROW(write_obj(test::temp_path("no/such/dir/x.obj"), planar_grid(1, 1)), Error);
}

TEST(AtomicFile, OutputFilesAreCommittedTogetherOrNotAtAll) {
  const std::string first = test::temp_path("first.txt"), second = test::temp_path("second.txt");
  write_text(first, "old 1");
  write_text(second, "old 2");
  {
    OutputFiles files;
    files.add_output(first, "--first");
    files.add_output(second, "--second");
    files.write(first, [](std::ostream& out) { out << "new 1"; });
    EXPECT_THROW(files.write(second, [](std::ostream&) { throw Error("the second output failed"); }), Error);
  }
  EXPECT_EQ(read_text(first), "old 1");
  EXPECT_EQ(read_text(second), "old 2");
  {
    OutputFiles files;
    files.add_output(first, "--first");
    files.add_output(second, "--second");
    files.write(first, [](std::ostream& out) { out << "new 1"; });
    EXPECT_THROW(files.commit(), Error);  // --second never written
  }
  EXPECT_EQ(read_text(first), "old 1");
  OutputFiles files;
  files.add_input(first, "input");
  EXPECT_THROW(files.add_output(test::temp_path("./first.txt"), "--out"), InvalidArgument);
  files.add_output(second, "--second");
  EXPECT_THROW(files.add_output(second, "--again"), InvalidArgument);
  files.write(second, [](std::ostream& out) { out << "new 2"; });
  files.commit();
  EXPECT_EQ(read_text(second), "new 2");
  EXPECT_EQ(read_text(first), "old 1");
  for (const auto& entry : std::filesystem::directory_iterator(test::temp_path("")))
    EXPECT_EQ(entry.path().filename().string().find(".sqe-"), std::string::npos) << entry.path();
}

/// The names in `dir` that are temporaries or kept old files of a commit (".NAME.sqe-...").
std::vector<std::string> commit_litter(const std::string& dir) {
  std::vector<std::string> found;
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    if (entry.path().filename().string().find(".sqe-") != std::string::npos) found.push_back(entry.path().string());
  return found;
}

TEST(AtomicFile, ASetIsPutBackWhenOneOfItsRenamesFails) {
  const std::string dir = test::temp_path("set");
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string first = dir + "/a.txt", second = dir + "/b.txt", stale = dir + "/stale.txt";
  write_text(first, "old a");
  write_text(second, "old b");
  write_text(stale, "old stale");
  {
    OutputFiles files;
    files.add_output(first, "--a");
    files.add_output(second, "--b");
    files.remove_at_commit(stale, "stale");
    files.write(first, [](std::ostream& out) { out << "new a"; });
    files.write(second, [](std::ostream& out) { out << "new b"; });
    // Between the claim and the commit, b becomes a folder that is not empty: its rename fails
    // after a's succeeded.
    std::filesystem::remove(second);
    std::filesystem::create_directories(second + "/inside");
    try {
      files.commit();
      ADD_FAILURE() << "commit over a folder succeeded";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("b.txt (--b): cannot rename the temporary file into place"), std::string::npos)
          << e.what();
      EXPECT_NE(std::string(e.what()).find("every output of the run was left as it was"), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(read_text(first), "old a");
  EXPECT_EQ(read_text(stale), "old stale");
  EXPECT_TRUE(std::filesystem::is_directory(second + "/inside"));
  EXPECT_EQ(commit_litter(dir), std::vector<std::string>());
  // The same set commits once the way is clear; the stale file goes with it.
  std::filesystem::remove_all(second);
  OutputFiles files;
  files.add_output(first, "--a");
  files.add_output(second, "--b");
  files.remove_at_commit(stale, "stale");
  files.write(first, [](std::ostream& out) { out << "new a"; });
  files.write(second, [](std::ostream& out) { out << "new b"; });
  files.commit();
  EXPECT_EQ(read_text(first), "new a");
  EXPECT_EQ(read_text(second), "new b");
  EXPECT_FALSE(std::filesystem::exists(stale));
  EXPECT_EQ(commit_litter(dir), std::vector<std::string>());
}

/// Open descriptors of this process.
size_t open_descriptors() {
  size_t count = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator("/proc/self/fd")) ++count;
  return count;
}

TEST(AtomicFile, OutputsHoldNoDescriptorBetweenClaimAndCommit) {
  const std::string dir = test::temp_path("many");
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const size_t before = open_descriptors();
  OutputFiles files;
  for (int k = 0; k < 1500; ++k) files.add_output(dir + "/f" + std::to_string(k) + ".txt", "");
  EXPECT_LE(open_descriptors(), before + 1);
  for (int k = 0; k < 1500; ++k) files.write(dir + "/f" + std::to_string(k) + ".txt", [&](std::ostream& out) { out << k; });
  EXPECT_LE(open_descriptors(), before + 1);
  files.commit();
  EXPECT_EQ(read_text(dir + "/f1499.txt"), "1499");
  EXPECT_EQ(commit_litter(dir), std::vector<std::string>());
}

TEST(AtomicFile, FoldersAreRemovedAgainWithoutACommit) {
  const std::string root = test::temp_path("folders");
  std::filesystem::remove_all(root);
  std::filesystem::create_directories(root);
  {
    OutputFiles files;
    files.add_folder(root + "/a/b/c", "--out-dir");
    EXPECT_TRUE(std::filesystem::is_directory(root + "/a/b/c"));
    files.add_output(root + "/a/b/c/x.txt", "--out");
  }
  EXPECT_FALSE(std::filesystem::exists(root + "/a"));
  {
    OutputFiles files;
    files.add_folder(root + "/a/b", "--out-dir");
    files.write(root + "/a/b/x.txt", [](std::ostream& out) { out << "x"; });
    files.commit();
  }
  EXPECT_EQ(read_text(root + "/a/b/x.txt"), "x");
  write_text(root + "/file", "not a folder");
  OutputFiles files;
  try {
    files.add_folder(root + "/file/sub", "--out-dir");
    ADD_FAILURE() << "a folder under a file";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("file/sub (--out-dir): '" + root + "/file' is not a folder"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace sqe
