// Placement of a figure's texts: titles set smaller or shortened to fit their panel, the colour
// bar's numbers beside it and its label turned along it, measured with Cairo's text extents.
#include "figure_layout.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace sqe::render_detail {
namespace {

constexpr double kTextPad = 4;  // between a text and the edge of its box
constexpr const char* kWidestNumber = "-8.8888e-88";

/// A scratch context for measuring text (metrics are the same on every surface with hinting off).
struct Measurer {
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, 1, 1);
  cairo_t* cr = cairo_create(surface);
  ~Measurer() {
    cairo_destroy(cr);
    cairo_surface_destroy(surface);
  }
  cairo_text_extents_t extents(const std::string& text, double size, bool bold) {
    set_font(cr, size, bold);
    cairo_text_extents_t e;
    cairo_text_extents(cr, text.c_str(), &e);
    return e;
  }
};

double number_font(const RenderOptions& options) { return 0.75 * options.font_size; }

/// `text` at most `width` wide: the font shrunk down to half of `size`, then the text cut with "...".
TextPlacement fitted(Measurer& m, const std::string& text, double size, bool bold, double width) {
  TextPlacement t{text, 0, 0, size, bold, false, -1};
  const double full = m.extents(text, size, bold).x_advance;
  if (full <= width) return t;
  t.font_size = std::max(size / 2, size * width / full);
  std::string cut = text;
  while (!cut.empty() && m.extents(t.text, t.font_size, bold).x_advance > width) {
    cut.pop_back();
    t.text = cut + "...";
  }
  if (cut.empty()) t.text.clear();
  return t;
}

/// The colour bar's numbers: enough significant digits to tell the three apart.
std::string number(double value, const ColourScale& scale) {
  const double magnitude = std::max(std::abs(scale.low), std::abs(scale.high));
  const int extra = magnitude > 0 ? static_cast<int>(std::ceil(std::log10(magnitude / (scale.high - scale.low)))) : 0;
  std::ostringstream s;
  s.precision(std::clamp(3 + std::max(0, extra), 3, 10));
  s << value;
  return s.str();
}

}  // namespace

void set_font(cairo_t* cr, double size, bool bold) {
  cairo_font_options_t* font = cairo_font_options_create();
  cairo_font_options_set_hint_metrics(font, CAIRO_HINT_METRICS_OFF);
  cairo_font_options_set_hint_style(font, CAIRO_HINT_STYLE_NONE);
  cairo_set_font_options(cr, font);
  cairo_font_options_destroy(font);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
}

std::array<double, 4> ink_box(const TextPlacement& t) {
  Measurer m;
  const cairo_text_extents_t e = m.extents(t.text, t.font_size, t.bold);
  if (!t.vertical) return {t.x + e.x_bearing, t.y + e.y_bearing, t.x + e.x_bearing + e.width, t.y + e.y_bearing + e.height};
  // Turned by -90 degrees about (x, y): text x runs up the page, text y to the right.
  return {t.x + e.y_bearing, t.y - e.x_bearing - e.width, t.x + e.y_bearing + e.height, t.y - e.x_bearing};
}

void show_text(cairo_t* cr, const TextPlacement& t) {
  if (t.text.empty()) return;
  set_font(cr, t.font_size, t.bold);
  cairo_save(cr);
  cairo_move_to(cr, t.x, t.y);
  if (t.vertical) cairo_rotate(cr, -M_PI / 2);
  cairo_show_text(cr, t.text.c_str());
  cairo_restore(cr);
}

double colorbar_column_width(const RenderOptions& options) {
  Measurer m;
  const double numbers = m.extents(kWidestNumber, number_font(options), false).x_advance;
  const double label = m.extents("Mg()|_", number_font(options), false).height;
  return std::ceil(12 + 18 + kTextPad + numbers + 2 * kTextPad + label + kMargin / 2);
}

FigureLayout figure_layout(const std::vector<std::string>& titles, const RenderOptions& options, const ColourScale& scale) {
  Measurer m;
  FigureLayout layout;
  layout.pixels_per_point = options.dpi / 96.0;
  const double width = static_cast<double>(titles.size()) * options.panel_width + colorbar_column_width(options);
  layout.width_pixels = static_cast<int>(std::ceil(width * layout.pixels_per_point));
  layout.height_pixels = static_cast<int>(std::ceil(options.panel_height * layout.pixels_per_point));
  layout.title_height = title_band_height(options);
  for (size_t i = 0; i < titles.size(); ++i) {
    TextPlacement t = fitted(m, titles[i], options.font_size, true, options.panel_width - 2 * kTextPad);
    const cairo_text_extents_t e = m.extents(t.text, t.font_size, true);
    t.x = static_cast<double>(i) * options.panel_width + (options.panel_width - e.x_advance) / 2;
    t.y = layout.title_height / 2 + 0.35 * t.font_size;  // the cap height centred in the band
    t.panel = static_cast<int>(i);
    layout.texts.push_back(t);
  }
  layout.bar_left = static_cast<double>(titles.size()) * options.panel_width + 12;
  layout.bar_top = layout.title_height + kMargin / 2 + layout.arrow;
  layout.bar_bottom = options.panel_height - kMargin / 2 - layout.arrow;
  const double numbers_left = layout.bar_left + layout.bar_width + kTextPad;
  const double size = number_font(options);
  const double ys[3] = {layout.bar_top, (layout.bar_top + layout.bar_bottom) / 2, layout.bar_bottom};
  const double values[3] = {scale.high, (scale.low + scale.high) / 2, scale.low};
  double widest = 0;
  for (int k = 0; k < 3; ++k) {
    TextPlacement t{number(values[k], scale), numbers_left, 0, size, false, false, -1};
    const cairo_text_extents_t e = m.extents(t.text, size, false);
    t.y = ys[k] - e.y_bearing - e.height / 2;  // ink centred on the tick
    widest = std::max(widest, e.x_advance);
    layout.texts.push_back(t);
  }
  // The label reads upwards along the bar, centred on it, right of the numbers.
  const double length = layout.bar_bottom - layout.bar_top;
  TextPlacement label = fitted(m, options.colorbar_label, size, false, length);
  const cairo_text_extents_t e = m.extents(label.text, label.font_size, false);
  label.vertical = true;
  label.x = numbers_left + std::max(widest, m.extents(kWidestNumber, size, false).x_advance) + 2 * kTextPad - e.y_bearing;
  label.y = (layout.bar_top + layout.bar_bottom) / 2 + e.x_advance / 2;
  layout.texts.push_back(label);
  return layout;
}

}  // namespace sqe::render_detail
