// The renderer writes a PNG of the expected size that decodes, with the mesh drawn in the
// colour map, flipped triangles outlined in red and an SVG variant.
#include <cairo.h>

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

}  // namespace
}  // namespace sqe
