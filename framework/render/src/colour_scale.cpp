// The colour map and the colour scale of a figure.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "sqe/errors.h"
#include "sqe/render/render.h"

namespace sqe {

std::array<double, 3> viridis(double t) {
  // Viridis at 9 evenly spaced stops (matplotlib's table), linearly interpolated.
  static const double stops[9][3] = {{0.267004, 0.004874, 0.329415}, {0.278826, 0.175490, 0.483397},
                                     {0.229739, 0.322361, 0.545706}, {0.172719, 0.448791, 0.557885},
                                     {0.127568, 0.566949, 0.550556}, {0.157851, 0.683765, 0.501686},
                                     {0.369214, 0.788888, 0.382914}, {0.678489, 0.863742, 0.189503},
                                     {0.993248, 0.906157, 0.143936}};
  if (!std::isfinite(t)) t = t > 0 ? 1.0 : 0.0;
  t = std::clamp(t, 0.0, 1.0) * 8.0;
  const int i = std::min(7, static_cast<int>(t));
  const double f = t - i;
  return {stops[i][0] + f * (stops[i + 1][0] - stops[i][0]), stops[i][1] + f * (stops[i + 1][1] - stops[i][1]),
          stops[i][2] + f * (stops[i + 1][2] - stops[i][2])};
}

ColourScale colour_scale(std::vector<double> values, double low, double high, double percentile,
                         double min_relative_range) {
  if (!(percentile > 0.0 && percentile <= 100.0))
    throw InvalidArgument("colour scale: the clipping percentile must be in (0, 100], got " + std::to_string(percentile));
  if (!(min_relative_range > 0.0 && min_relative_range < 1.0))
    throw InvalidArgument("colour scale: the minimum relative range must be in (0, 1), got " +
                          std::to_string(min_relative_range));
  values.erase(std::remove_if(values.begin(), values.end(), [](double v) { return !std::isfinite(v); }), values.end());
  if (std::isnan(low)) low = 0.0;
  if (std::isnan(high)) {
    if (values.empty()) {
      high = low + 1.0;
    } else {
      std::vector<double> sorted = values;
      const size_t k = static_cast<size_t>(std::floor(percentile / 100.0 * static_cast<double>(sorted.size() - 1)));
      std::nth_element(sorted.begin(), sorted.begin() + static_cast<long>(k), sorted.end());
      high = sorted[k];
    }
  }
  const double least = min_relative_range * std::max({1.0, std::abs(low), std::abs(high)});
  if (!(high - low >= least)) high = low + least;
  ColourScale scale{low, high, false, false};
  for (double v : values) {
    scale.clipped_low = scale.clipped_low || v < low;
    scale.clipped_high = scale.clipped_high || v > high;
  }
  return scale;
}

std::pair<double, double> colour_range(std::vector<double> values, double low, double high) {
  const ColourScale scale = colour_scale(std::move(values), low, high);
  return {scale.low, scale.high};
}

}  // namespace sqe
