#include "method_spec.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <set>
#include <sstream>

#include <fmt/format.h>

#include "sqe/errors.h"

namespace sqe::cli {
namespace {

std::vector<std::string> split(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::stringstream stream(text);
  std::string part;
  while (std::getline(stream, part, separator)) parts.push_back(part);
  if (!text.empty() && text.back() == separator) parts.emplace_back();
  return parts;
}

double number(const std::string& spec, const std::string& key, const std::string& value) {
  size_t used = 0;
  double x = 0;
  try {
    x = std::stod(value, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (value.empty() || used != value.size() || !std::isfinite(x))
    throw InvalidArgument("method '" + spec + "': " + key + " needs a finite number, got '" + value + "'");
  return x;
}

}  // namespace

std::vector<std::string> compare_method_names() {
  std::vector<std::string> names = energy_names(MeshKind::planar);
  for (const char* name : {"ceres-arap", "ceres-injective", "lscm", "slim"})
    if (std::find(names.begin(), names.end(), name) == names.end()) names.emplace_back(name);
  return names;
}

bool is_planar_energy_method(const std::string& name) {
  const std::vector<std::string> names = energy_names(MeshKind::planar);
  return std::find(names.begin(), names.end(), name) != names.end();
}

std::vector<MethodSpec> parse_method_specs(const std::string& list) {
  std::vector<MethodSpec> specs;
  std::set<std::string> seen;
  for (const std::string& text : split(list, ',')) {
    if (text.empty()) throw InvalidArgument("--methods: empty method in '" + list + "'");
    const std::vector<std::string> parts = split(text, ':');
    MethodSpec spec;
    spec.text = text;
    spec.name = parts.front();
    const std::vector<std::string> names = compare_method_names();
    if (std::find(names.begin(), names.end(), spec.name) == names.end()) {
      std::string known;
      for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
      throw InvalidArgument("method '" + text + "': unknown method '" + spec.name + "'; known methods: " + known);
    }
    std::set<std::string> keys;
    const bool energy = is_planar_energy_method(spec.name);
    const std::optional<EnergyDescription> description =
        energy ? std::optional<EnergyDescription>(find_energy(spec.name, MeshKind::planar)) : std::nullopt;
    const bool iterates = (description && description->solve == EnergySolve::local_global) || spec.name == "slim" ||
                          spec.name.rfind("ceres-", 0) == 0;
    std::vector<std::string> option_keys;
    if (description)
      for (const EnergyOption& option : description->options) option_keys.push_back(option.key);
    for (size_t i = 1; i < parts.size(); ++i) {
      const size_t equals = parts[i].find('=');
      if (equals == std::string::npos) throw InvalidArgument("method '" + text + "': '" + parts[i] + "' is not key=value");
      const std::string key = parts[i].substr(0, equals), value = parts[i].substr(equals + 1);
      if (!keys.insert(key).second) throw InvalidArgument("method '" + text + "': '" + key + "' is given twice");
      if (key == "beta") {
        if (spec.name == "ceres-injective")
          throw InvalidArgument("method '" + text + "': beta does not apply to ceres-injective (no W_n in its energy)");
        spec.beta = number(text, key, value);
        if (!(spec.beta >= 0 && spec.beta < 1))
          throw InvalidArgument("method '" + text + "': beta must be in [0, 1), got " + value);
      } else if (key == "iterations") {
        if (!iterates)  // linear: asap, larap, poisson, lscm
          throw InvalidArgument("method '" + text + "': iterations does not apply to " + spec.name + " (a linear solve)");
        const double k = number(text, key, value);
        if (k < 1 || k != std::floor(k) || k > 1e7)
          throw InvalidArgument("method '" + text + "': iterations must be a whole number in [1, 1e7], got " + value);
        spec.iterations = static_cast<int>(k);
      } else if (std::find(option_keys.begin(), option_keys.end(), key) != option_keys.end()) {
        spec.parameters[key] = number(text, key, value);
      } else {
        std::vector<std::string> known{"beta", "iterations"};
        known.insert(known.end(), option_keys.begin(), option_keys.end());
        throw InvalidArgument("method '" + text + "': unknown key '" + key + "' (known: " + join_names(known) + ")");
      }
    }
    if (description) {
      try {
        resolve_energy_parameters(*description, spec.parameters);
      } catch (const InvalidArgument& e) {
        throw InvalidArgument("method '" + text + "': " + e.what());
      }
    }
    // The same method however it is spelled ("arap:beta=0.2" and "arap:beta=0.20").
    std::string canonical = fmt::format("{}:{:.17g}:{}", spec.name, spec.beta, spec.iterations);
    for (const auto& [key, number] : spec.parameters) canonical += fmt::format(":{}={:.17g}", key, number);
    if (!seen.insert(canonical).second) throw InvalidArgument("method '" + text + "' is given twice");
    specs.push_back(spec);
  }
  if (specs.empty()) throw InvalidArgument("--methods: no method given");
  return specs;
}

}  // namespace sqe::cli
