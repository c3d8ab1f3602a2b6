// The figure options of the program: `render` of tets (the boundary, a per-tet field), colour by
// a distortion field, --dpi and the panel size in the PNG's pixels, --view on deform, flow and
// compare, and the options refused where no figure is drawn.
#include <cairo.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "sqe/io/mesh_io.h"
#include "sqe/mesh_generators.h"
#include "sqe/render/render.h"
#include "test_cli_support.h"
#include "test_support.h"

namespace sqe {
namespace {

struct Png {
  cairo_surface_t* surface;
  explicit Png(const std::string& path) : surface(cairo_image_surface_create_from_png(path.c_str())) {
    cairo_surface_flush(surface);
  }
  ~Png() { cairo_surface_destroy(surface); }
  bool ok() const { return cairo_surface_status(surface) == CAIRO_STATUS_SUCCESS; }
  int width() const { return cairo_image_surface_get_width(surface); }
  int height() const { return cairo_image_surface_get_height(surface); }
  std::array<int, 3> at(int x, int y) const {
    const unsigned char* data = cairo_image_surface_get_data(surface);
    const uint32_t argb = *reinterpret_cast<const uint32_t*>(data + y * cairo_image_surface_get_stride(surface) + 4 * x);
    return {static_cast<int>((argb >> 16) & 0xff), static_cast<int>((argb >> 8) & 0xff), static_cast<int>(argb & 0xff)};
  }
};

// A tet box stretched by 1.5 along x: isometric distortion 1.5 in every tet, so with the scale
// from 1 the whole boundary is the top colour (yellow, shaded); energy colouring works too, and a
// .glb of the boundary is written.
TEST(FigureCli, RenderDrawsTetBoundariesByAField) {
  const std::string rest = test::temp_path("fig_box.mesh"), stretched = test::temp_path("fig_box_stretched.mesh");
  const Mesh box = tet_box(3, 2, 2);
  write_medit(rest, box);
  Mesh moved = box;
  moved.vertices.col(0) *= 1.5;
  write_medit(stretched, moved);
  const std::string png = test::temp_path("fig_tets.png");
  const CliRun run = run_cli("render " + png + " --rest " + rest + " " + stretched + " --field isometric --view 0,0");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const Png image(png);
  ASSERT_TRUE(image.ok());
  // The box seen face-on (the +z face, lit at |n . l| = 0.845): viridis(1) = (253, 231, 37) shaded.
  const auto centre = image.at(210, 34 + 16 + 177);
  EXPECT_GT(centre[0], 180);
  EXPECT_GT(centre[1], 170);
  EXPECT_LT(centre[2], 60);
  EXPECT_EQ(run_cli("render " + png + " --rest " + rest + " " + stretched).exit_code, 0);  // arap density by default
  const std::string glb = test::temp_path("fig_tets.glb");
  ASSERT_EQ(run_cli("render " + glb + " --rest " + rest + " " + stretched).exit_code, 0);
  std::ifstream in(glb, std::ios::binary);
  std::string magic(4, '\0');
  in.read(magic.data(), 4);
  EXPECT_EQ(magic, "glTF");
  const CliRun bad = run_cli("render " + png + " --rest " + rest + " " + stretched + " --field speed");
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.output.find("has no per-element field 'speed' (its fields: none; computed: energy, isometric, conformal)"),
            std::string::npos)
      << bad.output;
  // A field the result file stores: 'speed' = minus the height of each tet's centroid, so the top
  // face seen from above is the lowest colour, where the recomputed isometric distortion was the
  // top one.
  const std::string with_field = test::temp_path("fig_box_stretched.vtk");
  Eigen::VectorXd speed(moved.element_count());
  for (Index t = 0; t < moved.element_count(); ++t) {
    speed(t) = 0;
    for (int k = 0; k < 4; ++k) speed(t) -= moved.vertices(moved.elements(t, k), 2) / 4;
  }
  write_vtk(with_field, moved, {{"speed", speed}});
  const CliRun stored = run_cli("render " + png + " --rest " + rest + " " + with_field + " --field speed --view 0,0");
  ASSERT_EQ(stored.exit_code, 0) << stored.output;
  const auto low = Png(png).at(210, 34 + 16 + 177);  // viridis(0) = (68, 1, 84) shaded
  EXPECT_LT(low[0], 100);
  EXPECT_LT(low[1], 40);
  EXPECT_GT(low[2], 40);
  const CliRun outline = run_cli("render " + png + " --rest " + rest + " " + stretched + " --rest-outline");
  EXPECT_EQ(outline.exit_code, 1);
  EXPECT_NE(outline.output.find("--rest-outline is for planar meshes"), std::string::npos) << outline.output;
}

// --dpi 192 and --panel-width 300: the PNG has the pixels render_size says (twice those at 96).
TEST(FigureCli, DpiAndPanelSizeSetThePixels) {
  const std::string mesh = test::temp_path("fig_grid.obj"), handles = test::temp_path("fig_handles.txt");
  write_obj(mesh, planar_grid(8, 2, 4.0, 1.0));
  std::ofstream(handles) << "0 0 0\n18 0 1\n8 4 1\n26 4 2\n";
  const std::string out = test::temp_path("fig_out.obj"), png = test::temp_path("fig_dpi.png");
  const CliRun run = run_cli("deform " + mesh + " --handles " + handles + " --out " + out + " --png " + png +
                             " --dpi 192 --panel-width 300 --panel-height 200 --font-size 12 --rest-outline "
                             "--clip-percentile 90");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const Png image(png);
  ASSERT_TRUE(image.ok());
  RenderOptions options;
  options.panel_width = 300;
  options.panel_height = 200;
  options.font_size = 12;
  const auto [width, height] = render_size(1, options);
  EXPECT_NEAR(image.width(), 2 * width, 1);
  EXPECT_EQ(image.height(), 2 * height);
  const CliRun refused = run_cli("deform " + mesh + " --handles " + handles + " --out " + out + " --dpi 300");
  EXPECT_EQ(refused.exit_code, 1);
  EXPECT_NE(refused.output.find("--dpi does not apply without --png"), std::string::npos) << refused.output;
  const CliRun tiny = run_cli("deform " + mesh + " --handles " + handles + " --out " + out + " --png " + png +
                              " --panel-height 70");
  EXPECT_EQ(tiny.exit_code, 1);
  EXPECT_NE(tiny.output.find("too small"), std::string::npos) << tiny.output;
}

#ifdef SQE_TESTS_RENDER_MODULE
// Cairo is the drawing module's: a run without a figure does not load it (nor the module), a run
// with one does. The dynamic loader's own record of the files it opened (LD_DEBUG=files).
TEST(FigureCli, CairoIsLoadedOnlyForAFigure) {
  const std::string mesh = test::temp_path("fig_lazy_grid.obj"), handles = test::temp_path("fig_lazy_handles.txt");
  write_obj(mesh, planar_grid(4, 2, 2.0, 1.0));
  std::ofstream(handles) << "0 0 0\n14 2 1.5\n";
  const std::string out = test::temp_path("fig_lazy_out.obj"), png = test::temp_path("fig_lazy.png");
  const std::string deform = "deform " + mesh + " --handles " + handles + " --out " + out;
  const CliRun plain = run_program("LD_DEBUG=files " SQE_CLI_PATH, deform);
  ASSERT_EQ(plain.exit_code, 0) << plain.output;
  ASSERT_NE(plain.output.find("libsqe_program"), std::string::npos) << "no loader record:\n" << plain.output;
  EXPECT_EQ(plain.output.find("libcairo"), std::string::npos) << plain.output;
  EXPECT_EQ(plain.output.find("libsqe_render_cairo"), std::string::npos) << plain.output;
  const CliRun figure = run_program("LD_DEBUG=files " SQE_CLI_PATH, deform + " --png " + png);
  ASSERT_EQ(figure.exit_code, 0) << figure.output;
  EXPECT_NE(figure.output.find("libsqe_render_cairo"), std::string::npos) << figure.output;
  EXPECT_NE(figure.output.find("libcairo"), std::string::npos) << figure.output;
  EXPECT_TRUE(Png(png).ok());
}
#endif

// --view turns the camera of deform's surface figure: another view, other pixels; the same view,
// the same bytes.
TEST(FigureCli, ViewTurnsTheCameraOfDeformAndFlow) {
  const std::string patch = test::temp_path("fig_patch.obj"), handles = test::temp_path("fig_patch_handles.txt");
  write_obj(patch, curved_patch(8, 0.4));
  const Mesh p = curved_patch(8, 0.4);
  std::ofstream h(handles);
  h.precision(17);
  for (Index v : {Index(0), p.vertex_count() - 1}) h << v << " " << p.vertices(v, 0) << " " << p.vertices(v, 1) << " " << p.vertices(v, 2) + (v ? 0.3 : 0) << "\n";
  h.close();
  const std::string out = test::temp_path("fig_patch_out.obj");
  auto figure = [&](const std::string& view, const std::string& name) {
    const std::string png = test::temp_path(name);
    const CliRun run = run_cli("deform " + patch + " --handles " + handles + " --out " + out + " --png " + png + " --view " + view);
    EXPECT_EQ(run.exit_code, 0) << run.output;
    return read_text(png);
  };
  const std::string a = figure("30,20", "fig_view_a.png"), b = figure("0,80", "fig_view_b.png"), c = figure("30,20", "fig_view_c.png");
  EXPECT_EQ(a, c);
  EXPECT_NE(a, b);
  const std::string box = test::temp_path("fig_flow_box.mesh"), paths = test::temp_path("fig_flow_paths.txt");
  write_medit(box, tet_box(2, 2, 2));
  std::ofstream(paths) << "rigid 0-8 angle 0\nrigid 18-26 angle 30 axis 0 0 1 about 0.5 0.5 1\n";
  const std::string dir = test::temp_path("fig_flow");
  std::filesystem::remove_all(dir);
  const CliRun flow = run_cli("flow " + box + " --paths " + paths + " --steps 2 --png --view 45,30 --panel-width 200 --out-dir " + dir);
  ASSERT_EQ(flow.exit_code, 0) << flow.output;
  const Png image(dir + "/flow.png");
  ASSERT_TRUE(image.ok());
  RenderOptions options;
  options.panel_width = 200;
  EXPECT_EQ(image.width(), render_size(3, options).first);  // the rest and steps 1, 2 (s = 1/4 and 1/2 share step 1)
  const CliRun refused = run_cli("flow " + box + " --paths " + paths + " --steps 2 --view 45,30 --out-dir " + dir);
  EXPECT_EQ(refused.exit_code, 1);
  EXPECT_NE(refused.output.find("--view does not apply without --png"), std::string::npos) << refused.output;
}

}  // namespace
}  // namespace sqe
