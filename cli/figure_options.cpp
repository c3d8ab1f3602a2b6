// The figure options every command that draws shares, and their translation to RenderOptions.
#include "figure_options.h"

#include <cmath>

#include "sqe/errors.h"

namespace sqe::cli {
namespace {

/// "AZIMUTH,ELEVATION" in degrees, two finite numbers; "auto": the principal axes, then the
/// default turn (30, 20).
std::pair<double, double> parse_view(const std::string& text) {
  if (text == "auto") return {30.0, 20.0};
  const size_t comma = text.find(',');
  try {
    if (comma != std::string::npos) {
      size_t used_a = 0, used_e = 0;
      const std::string a = text.substr(0, comma), e = text.substr(comma + 1);
      const double azimuth = std::stod(a, &used_a), elevation = std::stod(e, &used_e);
      if (used_a == a.size() && used_e == e.size() && std::isfinite(azimuth) && std::isfinite(elevation))
        return {azimuth, elevation};
    }
  } catch (const std::exception&) {
  }
  throw InvalidArgument("--view needs 'auto' or AZIMUTH,ELEVATION in degrees (two finite numbers), got '" + text + "'");
}

}  // namespace

void bind_figure_options(RunOptions& o, FigureRequest& f, const std::string& flag) {
  const std::string of = flag.empty() ? "" : " (with " + flag + ")";
  o.add("panel-width", f.panel_width, "width of each panel in points, 1/96 inch" + of, {48, 20000});
  o.add("panel-height", f.panel_height, "height of each panel in points" + of, {64, 20000});
  o.add("dpi", f.dpi, "pixels per inch of the PNG (96: one pixel per point; 300 for print)" + of);
  o.add("font-size", f.font_size, "titles' size in points; the colour bar's texts are 3/4 of it" + of);
  o.add("clip-percentile", f.clip_percentile,
        "the colour scale's top: this percentile of the values, in (0, 100]; clipped ends get a triangle" + of);
  o.add("view", f.view,
        "surfaces and tets: the camera, 'auto' (the first panel's principal axes, then turned by 30, 20 degrees) "
        "or azimuth (turn about the y axis) and elevation (tilt) in degrees; one camera for every panel (default: " +
            f.view + ")" + of,
        "auto|AZIMUTH,ELEVATION");
  o.add_flag("rest-outline", f.rest_outline, "planar meshes: the rest shape's boundary, dashed, under each result" + of);
}

void refuse_figure_options(RunOptions& o, const std::string& why) {
  for (const char* key : kFigureOptionKeys) o.refuse(key, why);
}

RenderOptions render_options(const FigureRequest& f, RenderOptions base) {
  const auto [azimuth, elevation] = parse_view(f.view);
  base.panel_width = f.panel_width;
  base.panel_height = f.panel_height;
  base.dpi = f.dpi;
  base.font_size = f.font_size;
  base.clip_percentile = f.clip_percentile;
  base.azimuth_degrees = azimuth;
  base.elevation_degrees = elevation;
  base.principal_axes = f.view == "auto";
  return base;
}

}  // namespace sqe::cli
