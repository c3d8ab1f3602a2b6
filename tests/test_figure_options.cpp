// Figure options: sizes and resolution, texts inside the image, the colour bar's clipping marks,
// a field of round-off not stretched to a full scale, handle regions, the rest outline and SVGs of
// large meshes, checked on pixels and byte counts.
#include <cairo.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "sqe/errors.h"
#include "sqe/render/render.h"
#include "test_support.h"

namespace sqe {
namespace {

struct Rgb {
  int r, g, b;
};

/// A decoded PNG, freed on scope exit.
struct Image {
  cairo_surface_t* surface;
  explicit Image(const std::string& path) : surface(cairo_image_surface_create_from_png(path.c_str())) {
    cairo_surface_flush(surface);
  }
  ~Image() { cairo_surface_destroy(surface); }
  bool ok() const { return cairo_surface_status(surface) == CAIRO_STATUS_SUCCESS; }
  int width() const { return cairo_image_surface_get_width(surface); }
  int height() const { return cairo_image_surface_get_height(surface); }
  Rgb at(int x, int y) const {
    const unsigned char* data = cairo_image_surface_get_data(surface);
    const uint32_t argb =
        *reinterpret_cast<const uint32_t*>(data + y * cairo_image_surface_get_stride(surface) + 4 * x);
    return {static_cast<int>((argb >> 16) & 0xff), static_cast<int>((argb >> 8) & 0xff), static_cast<int>(argb & 0xff)};
  }
};

bool near(Rgb p, int r, int g, int b, int tolerance = 6) {
  return std::abs(p.r - r) <= tolerance && std::abs(p.g - g) <= tolerance && std::abs(p.b - b) <= tolerance;
}

RenderPanel grid_panel(const std::string& title, double value) {
  RenderPanel panel;
  panel.title = title;
  panel.mesh = planar_grid(10, 10, 1.0, 1.0);
  panel.values = Eigen::VectorXd::Constant(panel.mesh.element_count(), value);
  return panel;
}

// A long title and a long colour-bar label at twice the resolution and a large font: every text's
// ink box lies inside the image (a title inside its own panel), the image is twice as large, and
// no ink touches the image's border.
TEST(FigureOptions, TextsStayInsideTheImageAtAnySizeAndResolution) {
  RenderOptions options;
  options.panel_width = 200;
  options.panel_height = 260;
  options.dpi = 192;
  options.font_size = 20;
  options.colorbar_label = "isometric distortion of the deformation gradient, max(sigma1, 1/sigma2)";
  RenderPanel first = grid_panel("a title much too long for a panel two hundred points wide", 0.0);
  first.values = Eigen::VectorXd::LinSpaced(first.mesh.element_count(), 0.0, 12345.678);
  const std::vector<RenderPanel> panels{first, grid_panel("short", 1.0)};
  const auto [width, height] = render_size(2, options);
  RenderOptions plain = options;
  plain.dpi = 96;
  const auto [plain_width, plain_height] = render_size(2, plain);
  EXPECT_NEAR(width, 2 * plain_width, 1);
  EXPECT_EQ(height, 2 * plain_height);
  const std::vector<FigureText> texts = figure_texts(panels, options);
  ASSERT_EQ(texts.size(), 2u + 3u + 1u);  // titles, three numbers, the label
  for (const FigureText& t : texts) {
    SCOPED_TRACE(t.text);
    EXPECT_FALSE(t.text.empty());
    EXPECT_GE(t.left, 0.0);
    EXPECT_GE(t.top, 0.0);
    EXPECT_LE(t.right, width);
    EXPECT_LE(t.bottom, height);
    if (t.panel >= 0) {
      const double panel_pixels = options.panel_width * options.dpi / 96;
      EXPECT_GE(t.left, t.panel * panel_pixels);
      EXPECT_LE(t.right, (t.panel + 1) * panel_pixels);
    } else {
      EXPECT_GE(t.left, 2 * options.panel_width * options.dpi / 96);
    }
  }
  // The long title is set smaller and shortened; the short one keeps the font size.
  EXPECT_LT(texts[0].font_size, options.font_size);
  EXPECT_EQ(texts[0].text.substr(texts[0].text.size() - 3), "...");
  EXPECT_EQ(texts[1].text, "short");
  EXPECT_EQ(texts[1].font_size, options.font_size);
  EXPECT_LT(texts.back().text.size(), options.colorbar_label.size());  // the label, shortened to the bar
  const std::string path = test::temp_path("figure_texts.png");
  render_panels(path, panels, options);
  const Image image(path);
  ASSERT_TRUE(image.ok());
  EXPECT_EQ(image.width(), width);
  EXPECT_EQ(image.height(), height);
  for (int x = 0; x < width; ++x)
    for (int y : {0, height - 1}) ASSERT_TRUE(near(image.at(x, y), 255, 255, 255, 0)) << x << "," << y;
  for (int y = 0; y < height; ++y)
    for (int x : {0, width - 1}) ASSERT_TRUE(near(image.at(x, y), 255, 255, 255, 0)) << x << "," << y;
  // Ink where the layout puts each text: dark pixels inside every box.
  for (const FigureText& t : texts) {
    int dark = 0;
    for (int y = static_cast<int>(t.top); y < static_cast<int>(t.bottom); ++y)
      for (int x = static_cast<int>(t.left); x < static_cast<int>(t.right); ++x) dark += image.at(x, y).r < 100;
    EXPECT_GT(dark, 10) << t.text;
  }
}

/// Pixels: the middle of the colour bar's clipping mark above (dy < 0) or below its end, found
/// from the number at that end (the bar ends 4 points left of its numbers, the bar is 18 wide).
Rgb mark_pixel(const Image& image, const FigureText& number, double pixels_per_point, int direction) {
  const double x = number.left - (4 + 9) * pixels_per_point;
  const double y = (number.top + number.bottom) / 2 + direction * 7 * pixels_per_point;
  return image.at(static_cast<int>(x), static_cast<int>(y));
}

// Values beyond the scale get a triangle of the end's colour; a scale holding every value gets none.
TEST(FigureOptions, ColourBarMarksClippedEnds) {
  RenderPanel panel = grid_panel("ramp", 0.0);
  panel.values = Eigen::VectorXd::LinSpaced(panel.mesh.element_count(), 0.0, 1.0);
  const ColourScale at90 = colour_scale({panel.values.data(), panel.values.data() + panel.values.size()}, NAN, NAN, 90.0);
  EXPECT_NEAR(at90.high, std::floor(0.9 * 199) / 199, 1e-12);
  EXPECT_TRUE(at90.clipped_high);
  EXPECT_FALSE(at90.clipped_low);
  for (const auto& [percentile, low, clipped_high, clipped_low] :
       std::vector<std::tuple<double, double, bool, bool>>{{100.0, 0.0, false, false}, {90.0, 0.3, true, true}}) {
    RenderOptions options;
    options.clip_percentile = percentile;
    options.low = low;
    const std::string path = test::temp_path("figure_clipping.png");
    render_panels(path, {panel}, options);
    const Image image(path);
    ASSERT_TRUE(image.ok());
    const std::vector<FigureText> texts = figure_texts({panel}, options);
    const FigureText& top = texts[1];
    const FigureText& bottom = texts[3];
    const Rgb above = mark_pixel(image, top, 1.0, -1), below = mark_pixel(image, bottom, 1.0, +1);
    SCOPED_TRACE(percentile);
    EXPECT_EQ(near(above, 253, 231, 37, 12), clipped_high) << above.r << " " << above.g << " " << above.b;
    EXPECT_EQ(near(below, 68, 1, 84, 12), clipped_low) << below.r << " " << below.g << " " << below.b;
    if (!clipped_high) {
      EXPECT_TRUE(near(above, 255, 255, 255, 0));
    }
  }
  EXPECT_THROW(colour_scale({1.0}, NAN, NAN, 0.0), InvalidArgument);
  EXPECT_THROW(render_panels(test::temp_path("figure_bad.png"), {panel}, [] {
    RenderOptions o;
    o.clip_percentile = 101;
    return o;
  }()), InvalidArgument);
}

// A rest pose against itself: energy density 0 up to round-off, isometric distortion 1 up to
// round-off. The scale keeps a minimum range, so the mesh is painted in the low colour.
TEST(FigureOptions, RoundOffIsNotStretchedToAFullScale) {
  const ColourScale zero = colour_scale({1e-30, 0.0, 3e-31}, NAN, NAN);
  EXPECT_EQ(zero.low, 0.0);
  EXPECT_DOUBLE_EQ(zero.high, 1e-6);
  const ColourScale one = colour_scale({1.0 + 2e-16, 1.0, 1.0 + 4e-16}, 1.0, NAN);
  EXPECT_DOUBLE_EQ(one.high, 1.0 + 1e-6);
  const ColourScale large = colour_scale({5e6, 5e6}, 5e6, NAN);
  EXPECT_DOUBLE_EQ(large.high - large.low, 5.0);  // relative to the field's own scale
  RenderPanel panel = grid_panel("rest", 0.0);
  for (Index t = 0; t < panel.values.size(); ++t) panel.values(t) = 1e-30 * static_cast<double>(t % 7);
  RenderOptions options;
  options.draw_edges = false;
  const std::string path = test::temp_path("figure_rest.png");
  render_panels(path, {panel}, options);
  const Image image(path);
  ASSERT_TRUE(image.ok());
  // The unit square fills 354 points centred at (210, 227): sample its inside.
  for (double x : {0.2, 0.5, 0.8})
    for (double y : {0.2, 0.5, 0.8}) {
      const Rgb p = image.at(static_cast<int>(210 + 354 * (x - 0.5)), static_cast<int>(227 - 354 * (y - 0.5)));
      EXPECT_TRUE(near(p, 68, 1, 84)) << p.r << " " << p.g << " " << p.b;
    }
}

// Handles x <= 0.3 of a 10 x 10 grid make a region: its faces tinted, its boundary outlined; the
// isolated handle at (1, 1) is a dot; the faces outside keep their colour.
TEST(FigureOptions, HandleRegionsAreTintedAndOutlined) {
  RenderPanel panel = grid_panel("handles", 0.0);
  for (Index v = 0; v < panel.mesh.vertex_count(); ++v)
    if (panel.mesh.vertices(v, 0) <= 0.3 + 1e-9) panel.handles.push_back(v);
  Index corner = -1;
  for (Index v = 0; v < panel.mesh.vertex_count(); ++v)
    if ((panel.mesh.vertices.row(v) - Eigen::RowVector2d(1, 1)).norm() < 1e-12) corner = v;
  panel.handles.push_back(corner);
  RenderOptions options;
  options.draw_edges = false;
  options.high = 1;
  const std::string path = test::temp_path("figure_handles.png");
  render_panels(path, {panel}, options);
  const Image image(path);
  ASSERT_TRUE(image.ok());
  auto at = [&](double x, double y) { return image.at(static_cast<int>(210 + 354 * (x - 0.5)), static_cast<int>(227 - 354 * (y - 0.5))); };
  // Tint: 0.45 viridis(0) + 0.55 (0.95, 0.3, 0.1) = (164, 42, 52).
  const Rgb tinted = at(0.13, 0.42), plain = at(0.73, 0.42);  // off every edge
  EXPECT_TRUE(near(tinted, 164, 42, 52)) << tinted.r << " " << tinted.g << " " << tinted.b;
  EXPECT_TRUE(near(plain, 68, 1, 84)) << plain.r << " " << plain.g << " " << plain.b;
  // The outline along x = 0.3 (dark red), found in a few pixels across the line.
  int outline = 0;
  for (int dx = -2; dx <= 2; ++dx) {
    const Rgb p = image.at(static_cast<int>(210 + 354 * (0.3 - 0.5)) + dx, static_cast<int>(227 - 354 * (0.42 - 0.5)));
    outline += p.r > 110 && p.r < 180 && p.g < 45 && p.b < 30;  // the outline's (140, 31, 5), not the tint's blue
  }
  EXPECT_GE(outline, 1);
  // The corner's dot: handle orange (242, 77, 26) just inside the corner.
  EXPECT_TRUE(near(image.at(static_cast<int>(210 + 177) - 1, static_cast<int>(227 - 177) + 1), 242, 77, 26, 20));
  // No dots inside the region: its vertices are drawn as the tinted area only.
  int orange = 0;
  for (int y = 80; y < 380; ++y)
    for (int x = 40; x < 130; ++x) orange += near(image.at(x, y), 242, 77, 26, 20);
  EXPECT_EQ(orange, 0);
}

// The rest shape's boundary, dashed grey, where the deformed mesh (moved right by 0.5) is not;
// rest and result share one zoom, the union [0, 1.5] x [0, 1].
TEST(FigureOptions, RestOutlineIsDrawnUnderPlanarResults) {
  RenderPanel panel = grid_panel("moved", 0.0);
  panel.rest_outline = panel.mesh.vertices;
  panel.mesh.vertices.col(0).array() += 0.5;
  const std::string path = test::temp_path("figure_rest_outline.png");
  render_panels(path, {panel});
  const Image image(path);
  ASSERT_TRUE(image.ok());
  const double scale = 388.0 / 1.5;
  const int rest_left = static_cast<int>(210 - scale * 0.75);
  int grey = 0, mesh = 0;
  for (int y = 150; y < 300; ++y) {
    for (int x = rest_left - 2; x <= rest_left + 2; ++x) {
      const Rgb p = image.at(x, y);
      grey += p.r < 200 && std::abs(p.r - p.g) < 8 && std::abs(p.g - p.b) < 8;
    }
    mesh += near(image.at(static_cast<int>(210 + scale * 0.5), y), 68, 1, 84, 30);
  }
  EXPECT_GT(grey, 40);   // dashes: more than a quarter of 150 rows
  EXPECT_GT(mesh, 140);  // the mesh at x = 1.25
  RenderPanel wrong = panel;
  wrong.rest_outline = Eigen::MatrixXd::Zero(3, 2);
  EXPECT_THROW(render_panels(test::temp_path("figure_bad.png"), {wrong}), InvalidArgument);
}

// A 100k-triangle surface as SVG: the mesh is an embedded image under vector text, a file far
// smaller than one path per triangle.
TEST(FigureOptions, SvgOfALargeMeshIsSmall) {
  RenderPanel panel;
  panel.title = "sphere";
  panel.mesh = uv_sphere(160, 320, 1.0);
  ASSERT_GT(panel.mesh.element_count(), 100000);
  panel.values.resize(panel.mesh.element_count());
  for (sqe::Index t = 0; t < panel.mesh.element_count(); ++t) panel.values(t) = std::abs(panel.mesh.vertices(panel.mesh.elements(t, 0), 2));
  const std::string path = test::temp_path("figure_large.svg");
  render_panels(path, {panel});
  const auto bytes = std::filesystem::file_size(path);
  EXPECT_LT(bytes, 2'000'000u);
  std::ifstream in(path);
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  EXPECT_NE(text.find("<image"), std::string::npos);
  EXPECT_NE(text.find("<svg"), std::string::npos);
  // A small mesh stays vector paths.
  RenderPanel small = grid_panel("small", 0.5);
  render_panels(path, {small});
  std::ifstream again(path);
  const std::string vector_text((std::istreambuf_iterator<char>(again)), {});
  EXPECT_EQ(vector_text.find("<image"), std::string::npos);
}

TEST(FigureOptions, BadSizesAreRefusedWithTheirNumbers) {
  const RenderPanel panel = grid_panel("p", 0.0);
  RenderOptions options;
  options.panel_height = 40;
  try {
    render_panels(test::temp_path("figure_bad.png"), {panel}, options);
    FAIL() << "no error";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("420 x 40"), std::string::npos) << e.what();
  }
  options = {};
  options.dpi = 0;
  EXPECT_THROW(render_panels(test::temp_path("figure_bad.png"), {panel}, options), InvalidArgument);
  options = {};
  options.font_size = 1000;
  EXPECT_THROW(render_panels(test::temp_path("figure_bad.png"), {panel}, options), InvalidArgument);
  EXPECT_FALSE(std::filesystem::exists(test::temp_path("figure_bad.png")));
}

}  // namespace
}  // namespace sqe
