#pragma once
// Internal to sqe::render (with cairo_figure.cpp, in the Cairo module): where a figure's parts and
// texts go, in points (1/96 inch; the drawing is scaled by dpi / 96), so that drawing and
// figure_texts agree and no text leaves its box.
#include <cairo.h>

#include <string>
#include <vector>

#include "figure_drawing.h"
#include "sqe/render/render.h"

namespace sqe::render_detail {

/// One line of text: its baseline start in points, font and direction.
struct TextPlacement {
  std::string text;
  double x = 0, y = 0;
  double font_size = 0;
  bool bold = false;
  bool vertical = false;  // turned by -90 degrees: reads upwards from (x, y)
  int panel = -1;
};

struct FigureLayout {
  double pixels_per_point = 1;
  int width_pixels = 0, height_pixels = 0;
  double title_height = 0;  // the band above each panel's mesh box
  double bar_left = 0, bar_top = 0, bar_bottom = 0, bar_width = 18, arrow = 12;
  std::vector<TextPlacement> texts;  // the titles, then the colour bar's numbers and label
};

/// Width in points of the colour bar's column (the bar, its numbers and its turned label).
double colorbar_column_width(const RenderOptions& options);

/// Where everything goes for `titles` (one per panel) on `scale`.
FigureLayout figure_layout(const std::vector<std::string>& titles, const RenderOptions& options, const ColourScale& scale);

/// Selects the figure's font (sans-serif, hinting off so that metrics do not depend on the surface).
void set_font(cairo_t* cr, double size, bool bold);
/// Ink box [left, top, right, bottom] of `text` in points.
std::array<double, 4> ink_box(const TextPlacement& text);
/// Draws `text` in the current source colour.
void show_text(cairo_t* cr, const TextPlacement& text);

}  // namespace sqe::render_detail
