// The renderer writes a PNG of the expected size that decodes, with the mesh drawn in the
// colour map, flipped triangles outlined in red and an SVG variant.
#include <cairo.h>

#include <Eigen/LU>
#include <fstream>

#include "sqe/errors.h"
#include "sqe/render/render.h"
#include "test_support.h"

namespace sqe {
namespace {

struct Pixel {
  int r, g, b;
};

Pixel pixel(cairo_surface_t* s, int x, int y) {
  const unsigned char* data = cairo_image_surface_get_data(s);
  const int stride = cairo_image_surface_get_stride(s);
  const uint32_t argb = *reinterpret_cast<const uint32_t*>(data + y * stride + 4 * x);
  return {static_cast<int>((argb >> 16) & 0xff), static_cast<int>((argb >> 8) & 0xff), static_cast<int>(argb & 0xff)};
}

TEST(Render, PngDecodesWithExpectedSizeAndContent) {
  RenderPanel panel;
  panel.title = "grid";
  panel.mesh = planar_grid(10, 10, 1.0, 1.0);
  panel.values = Eigen::VectorXd::LinSpaced(panel.mesh.element_count(), 0.0, 1.0);
  panel.flipped = {199};
  panel.handles = {0, 120};
  RenderPanel second = panel;
  second.title = "second";
  second.flipped.clear();
  const std::string path = test::temp_path("render.png");
  RenderOptions options;
  options.draw_edges = false;
  render_panels(path, {panel, second}, options);
  cairo_surface_t* image = cairo_image_surface_create_from_png(path.c_str());
  ASSERT_EQ(cairo_surface_status(image), CAIRO_STATUS_SUCCESS);
  const auto [width, height] = render_size(2, options);
  EXPECT_EQ(cairo_image_surface_get_width(image), width);
  EXPECT_EQ(cairo_image_surface_get_height(image), height);
  cairo_surface_flush(image);
  const Pixel corner = pixel(image, 2, height - 2);
  EXPECT_EQ(corner.r + corner.g + corner.b, 3 * 255);  // white background
  // Low values (viridis dark purple) near the bottom-left of the first panel's mesh.
  const Pixel low = pixel(image, 40, height - 40);
  EXPECT_LT(low.g, 60);
  EXPECT_GT(low.b, low.g);
  // Some red outline pixels from the flipped triangle in the first panel only.
  int red_first = 0, red_second = 0;
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < 2 * options.panel_width; ++x) {
      const Pixel p = pixel(image, x, y);
      if (p.r > 200 && p.g < 60 && p.b < 60) ++(x < options.panel_width ? red_first : red_second);
    }
  EXPECT_GT(red_first, 20);
  EXPECT_EQ(red_second, 0);
  cairo_surface_destroy(image);
}

TEST(Render, SvgAndErrors) {
  RenderPanel panel;
  panel.mesh = planar_grid(2, 2);
  render_panels(test::temp_path("render.svg"), {panel});
  std::ifstream in(test::temp_path("render.svg"));
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  EXPECT_NE(text.find("<svg"), std::string::npos);
  EXPECT_THROW(render_panels(test::temp_path("render.bmp"), {panel}), InvalidArgument);
  EXPECT_THROW(render_panels(test::temp_path("render.png"), {}), InvalidArgument);
  panel.values = Eigen::VectorXd::Ones(3);
  EXPECT_THROW(render_panels(test::temp_path("render.png"), {panel}), InvalidArgument);
  const auto c0 = viridis(0.0), c1 = viridis(1.0);
  EXPECT_NEAR(c0[0], 0.267004, 1e-6);
  EXPECT_NEAR(c1[1], 0.906157, 1e-6);
}

// Surfaces: painted far to near (the near hemisphere hides the far one) and Lambert-shaded (a
// face turned to the light is brighter than one turned away from it).
TEST(Render, SurfaceIsDepthSortedAndShaded) {
  RenderPanel panel;
  panel.mesh = uv_sphere(24, 48, 1.0);
  ASSERT_TRUE(is_drawn_as_surface(panel.mesh));
  const Index triangles = panel.mesh.element_count();
  panel.values.resize(triangles);
  for (Index t = 0; t < triangles; ++t) {
    double z = 0;
    for (int j = 0; j < 3; ++j) z += panel.mesh.vertices(panel.mesh.elements(t, j), 2);
    panel.values(t) = z > 0 ? 1.0 : 0.0;  // near hemisphere yellow, far one purple
  }
  RenderOptions options;
  options.azimuth_degrees = 0;
  options.elevation_degrees = 0;
  options.draw_edges = false;
  options.low = 0;
  options.high = 1;
  const std::string path = test::temp_path("render_sphere.png");
  render_panels(path, {panel}, options);
  cairo_surface_t* image = cairo_image_surface_create_from_png(path.c_str());
  ASSERT_EQ(cairo_surface_status(image), CAIRO_STATUS_SUCCESS);
  cairo_surface_flush(image);
  // Panel geometry: 34 px title, 16 px margins; the unit sphere spans 2 * 177 px.
  const int cx = options.panel_width / 2, cy = 34 + 16 + (options.panel_height - 34 - 32) / 2;
  const double radius = 177;
  const Pixel centre = pixel(image, cx, cy);
  EXPECT_GT(centre.r, 180);  // viridis(1) = (253, 231, 37) times the shade 0.90 of a face-on triangle
  EXPECT_GT(centre.g, 160);
  EXPECT_LT(centre.b, 80);
  // The light comes from the upper left (-0.4, 0.5, 1): at 0.6 radius towards it the normal faces
  // the light (shade ~1), at 0.6 radius the other way it makes |n . l| ~ 0.35 (shade ~0.58).
  const Eigen::Vector2d towards = Eigen::Vector2d(-0.4, 0.5).normalized() * 0.6 * radius;
  const Pixel lit = pixel(image, cx + static_cast<int>(towards.x()), cy - static_cast<int>(towards.y()));
  const Pixel dim = pixel(image, cx - static_cast<int>(towards.x()), cy + static_cast<int>(towards.y()));
  EXPECT_GT(lit.r, 230);
  EXPECT_GT(lit.r, 1.5 * dim.r);
  EXPECT_LT(dim.r, 170);
  cairo_surface_destroy(image);
}

// An elongated cloud along (1, 1, 0) with its thinnest spread along z: the principal frame puts
// the long axis across the picture and z towards the viewer, as a right-handed rotation.
TEST(Render, PrincipalFrameFacesTheWidestSide) {
  Eigen::MatrixXd points(8, 3);
  int row = 0;
  for (double a : {-4.0, 4.0})
    for (double b : {-1.0, 1.0})
      for (double c : {-0.1, 0.1}) points.row(row++) = a * Eigen::RowVector3d(1, 1, 0) / std::sqrt(2.0) +
                                                          b * Eigen::RowVector3d(-1, 1, 0) / std::sqrt(2.0) +
                                                          c * Eigen::RowVector3d(0, 0, 1);
  const Eigen::Matrix3d frame = principal_frame(points);
  EXPECT_LT((frame.row(0).transpose() - Eigen::Vector3d(1, 1, 0) / std::sqrt(2.0)).norm(), 1e-12);
  EXPECT_LT((frame.row(1).transpose() - Eigen::Vector3d(-1, 1, 0) / std::sqrt(2.0)).norm(), 1e-12);
  EXPECT_LT((frame.row(2).transpose() - Eigen::Vector3d::UnitZ()).norm(), 1e-12);
  EXPECT_NEAR(frame.determinant(), 1.0, 1e-12);
}

TEST(Render, ViewRotationTurnsThenTilts) {
  RenderOptions options;
  options.azimuth_degrees = 90;
  options.elevation_degrees = 0;
  EXPECT_LT((view_rotation(options) * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitZ()).norm(), 1e-15);
  options.azimuth_degrees = 0;
  options.elevation_degrees = 90;  // from above: +y faces the viewer
  EXPECT_LT((view_rotation(options) * Eigen::Vector3d::UnitY() - Eigen::Vector3d::UnitZ()).norm(), 1e-15);
  Mesh flat = planar_grid(2, 2);
  flat.vertices.conservativeResize(Eigen::NoChange, 3);
  flat.vertices.col(2).setZero();
  EXPECT_FALSE(is_drawn_as_surface(flat));
}

}  // namespace
}  // namespace sqe
