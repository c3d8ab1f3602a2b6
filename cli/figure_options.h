#pragma once
// The options of a figure, shared by `render`, `deform --png`, `flow --png` and `compare`: panel
// size, resolution, font, colour clipping, camera and the rest outline.
#include <string>

#include "run_options.h"
#include "sqe/render/render.h"

namespace sqe::cli {

struct FigureRequest {
  int panel_width = 420;        // points (1/96 inch)
  int panel_height = 420;
  double dpi = 96;              // pixels per inch of a PNG
  double font_size = 15;        // titles; the colour bar's texts are 3/4 of it
  double clip_percentile = 99;  // the colour scale's automatic high end
  std::string view = "auto";    // surfaces: "auto" or "AZIMUTH,ELEVATION" degrees
  bool rest_outline = false;    // planar: the rest shape's boundary under each result
  /// The defaults with another default camera (deform's figure keeps azimuth 30, elevation 20).
  static FigureRequest seen_from(const std::string& view) {
    FigureRequest f;
    f.view = view;
    return f;
  }
};

/// The figure options' keys: they change the picture, not what a run computes (nor its run id).
inline constexpr const char* kFigureOptionKeys[] = {"panel-width", "panel-height", "dpi", "font-size",
                                                     "clip-percentile", "view", "rest-outline"};

/// Declares the figure options bound to `figure`; `figure_flag` names the option that asks for
/// the figure (for the help texts, e.g. "--png").
void bind_figure_options(RunOptions& options, FigureRequest& figure, const std::string& figure_flag);

/// Throws InvalidArgument when a figure option was given although `why` (no figure is drawn).
void refuse_figure_options(RunOptions& options, const std::string& why);

/// `base` with the figure's size, font, clipping and camera set; InvalidArgument for a --view
/// that is not 'auto' or two finite numbers.
RenderOptions render_options(const FigureRequest& figure, RenderOptions base = {});

}  // namespace sqe::cli
