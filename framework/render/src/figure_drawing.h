#pragma once
// What sqe::render draws figures with: Cairo, in cairo_figure.cpp. A shared build puts that file
// (with figure_layout.cpp) in the module libsqe_render_cairo beside libsqe_render and loads it on
// the first figure, so that the library's other users and the sqe program do not load Cairo and
// the ~18 libraries it brings (X11, fontconfig, freetype, pixman, png). Private to sqe::render.
#include <cmath>
#include <string>
#include <vector>

#include "sqe/render/render.h"

namespace sqe::render_detail {

/// Margin in points round each panel's mesh box (and the colour bar's column).
constexpr double kMargin = 16;

/// Height in points of the title band above each panel.
inline double title_band_height(const RenderOptions& options) { return std::ceil(1.6 * options.font_size + 10); }

/// The drawing functions, as the module hands them over (checked against the library that loads
/// it: the same sqe version, since the types above cross between the two).
struct FigureDrawing {
  int layout;
  const char* version;
  /// The encoded image (PNG, or SVG when `svg`) of `width` x `height` pixels of checked `panels`;
  /// throws Error naming `path` when Cairo fails.
  std::string (*encode)(const std::string& path, const std::vector<RenderPanel>& panels, const RenderOptions& options,
                        bool svg, int width, int height);
  /// figure_texts of render.h for checked panels.
  std::vector<FigureText> (*texts)(const std::vector<RenderPanel>& panels, const RenderOptions& options);
  /// Width in points of the colour bar's column (the bar, its numbers and its turned label).
  double (*colorbar_column_width)(const RenderOptions& options);
};
constexpr int kFigureDrawingLayout = 1;

/// Cairo's drawing functions (cairo_figure.cpp).
const FigureDrawing& cairo_figure_drawing();

/// The drawing functions libsqe_render uses: cairo_figure_drawing(), from the module in a shared
/// build (loaded once; throws Error when it is missing or from another version).
const FigureDrawing& figure_drawing();

}  // namespace sqe::render_detail

/// The module's entry (shared builds).
extern "C" const sqe::render_detail::FigureDrawing* sqe_render_cairo_module();
