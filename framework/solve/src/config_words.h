#pragma once
// The words of a config "NAME:key=value,...", shared by the solver and energy registries: which
// words can be a name or a key, and numbers written so that they read back as the same double.
#include <cstdio>
#include <cstdlib>
#include <string>

namespace sqe::detail {

/// Names and keys share the config syntax NAME:key=value,key=value.
inline bool usable_in_config(const std::string& word) {
  return !word.empty() && word.find_first_of(":,= ") == std::string::npos;
}

/// The shortest %g form of `value` with 15 to 17 digits that reads back as the same double.
inline std::string round_trip(double value) {
  char text[40];
  for (int precision = 15; precision <= 17; ++precision) {
    std::snprintf(text, sizeof text, "%.*g", precision, value);
    if (std::strtod(text, nullptr) == value) break;
  }
  return text;
}

}  // namespace sqe::detail
