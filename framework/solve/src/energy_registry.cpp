#include "sqe/energy_registry.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <optional>
#include <sstream>
#include <utility>

#include "config_words.h"
#include "sqe/errors.h"

namespace sqe {
namespace {

using detail::round_trip;
using detail::usable_in_config;

struct Registry {
  std::mutex mutex;
  std::vector<EnergyDescription> entries;  // registration order
};

Registry& registry() {
  static Registry instance;
  return instance;
}

bool contains(const std::vector<std::string>& names, const std::string& name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

/// Empty when `value` is allowed for `option`, otherwise why not.
std::string out_of_range(const EnergyOption& option, double value) {
  if (!(value >= option.min && value <= option.max))
    return option.key + " must be in [" + round_trip(option.min) + ", " + round_trip(option.max) + "], got " +
           round_trip(value);
  if (option.integer && value != std::floor(value)) return option.key + " must be a whole number, got " + round_trip(value);
  return {};
}

std::string kind_names(const std::vector<MeshKind>& kinds) {
  std::string out;
  for (MeshKind k : kinds) out += (out.empty() ? "" : " and ") + to_string(k);
  return out;
}

}  // namespace

std::string to_string(MeshKind kind) {
  switch (kind) {
    case MeshKind::planar: return "planar";
    case MeshKind::surface: return "surface";
    case MeshKind::tet: return "tet";
  }
  return "?";
}

std::string to_string(Discretisation discretisation) {
  return discretisation == Discretisation::per_element ? "per-element" : "per-vertex";
}

std::string to_string(EnergySolve solve) { return solve == EnergySolve::linear ? "linear" : "local-global"; }

MeshKind mesh_kind_of(const Mesh& mesh) {
  if (mesh.is_tetrahedral()) return MeshKind::tet;
  return mesh.is_planar() ? MeshKind::planar : MeshKind::surface;
}

std::string EnergyOption::describe() const {
  return key + ": " + help + ", " + (integer ? "a whole number" : "a number") + " in [" + round_trip(min) + ", " +
         round_trip(max) + "], default " + round_trip(default_value);
}

void register_energy(EnergyDescription description) {
  const std::string& name = description.name;
  if (!usable_in_config(name))
    throw InvalidArgument("energy name '" + name + "' must be non-empty without ':', ',', '=' or spaces");
  if (!description.make) throw InvalidArgument("energy '" + name + "' needs a factory");
  std::vector<std::string> keys;
  for (const EnergyOption& option : description.options) {
    if (!usable_in_config(option.key) || option.key == "beta" || option.key == "iterations" || contains(keys, option.key))
      throw InvalidArgument("energy '" + name + "': option key '" + option.key +
                            "' must be non-empty, new, not beta or iterations, without ':', ',', '=' or spaces");
    const std::string why = out_of_range(option, option.default_value);
    if (!why.empty()) throw InvalidArgument("energy '" + name + "': the default of " + why);
    keys.push_back(option.key);
  }
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  for (EnergyDescription& entry : r.entries)
    if (entry.name == name && entry.mesh_kind == description.mesh_kind) {
      entry = std::move(description);
      return;
    }
  r.entries.push_back(std::move(description));
}

bool unregister_energy(const std::string& name, MeshKind kind) {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  const auto it = std::find_if(r.entries.begin(), r.entries.end(),
                               [&](const EnergyDescription& e) { return e.name == name && e.mesh_kind == kind; });
  if (it == r.entries.end()) return false;
  r.entries.erase(it);
  return true;
}

std::vector<EnergyDescription> registered_energies() {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  return r.entries;
}

std::vector<std::string> energy_names(MeshKind kind) {
  std::vector<std::string> out;
  for (const EnergyDescription& e : registered_energies())
    if (e.mesh_kind == kind) out.push_back(e.name);
  return out;
}

std::vector<std::string> energy_names() {
  std::vector<std::string> out;
  for (const EnergyDescription& e : registered_energies())
    if (!contains(out, e.name)) out.push_back(e.name);
  return out;
}

bool is_energy_name(const std::string& name) { return contains(energy_names(), name); }

EnergyDescription find_energy(const std::string& name, MeshKind kind) {
  std::vector<MeshKind> kinds;  // the kinds `name` is registered for
  for (EnergyDescription& e : registered_energies()) {
    if (e.name != name) continue;
    if (e.mesh_kind == kind) return std::move(e);
    kinds.push_back(e.mesh_kind);
  }
  if (kinds.empty()) throw InvalidArgument("unknown energy '" + name + "'; known energies: " + join_names(energy_names()));
  throw InvalidArgument("energy '" + name + "' is for " + kind_names(kinds) + " meshes, not " + to_string(kind) +
                        " meshes; " + to_string(kind) + " meshes take: " + join_names(energy_names(kind)));
}

std::string default_energy(MeshKind kind) { return kind == MeshKind::planar ? "asap" : "arap"; }

EnergyChoice parse_energy_choice(const std::string& text) {
  EnergyChoice choice;
  const size_t colon = text.find(':');
  choice.name = text.substr(0, colon);
  if (choice.name.empty()) throw InvalidArgument("energy '" + text + "': no name before the options");
  if (colon == std::string::npos) return choice;
  std::stringstream items(text.substr(colon + 1));
  std::string item;
  while (std::getline(items, item, ',')) {
    const size_t equals = item.find('=');
    if (equals == std::string::npos || equals == 0)
      throw InvalidArgument("energy '" + text + "': '" + item + "' is not key=value");
    const std::string key = item.substr(0, equals), value = item.substr(equals + 1);
    char* end = nullptr;
    const double x = std::strtod(value.c_str(), &end);
    if (value.empty() || *end != '\0' || !std::isfinite(x))
      throw InvalidArgument("energy '" + text + "': " + key + " needs a finite number, got '" + value + "'");
    if (!choice.given.emplace(key, x).second) throw InvalidArgument("energy '" + text + "': " + key + " is given twice");
  }
  if (text.back() == ',') throw InvalidArgument("energy '" + text + "': empty option after ','");
  return choice;
}

EnergyParameters resolve_energy_parameters(const EnergyDescription& description, const EnergyParameters& given) {
  EnergyParameters out;
  std::vector<std::string> keys;
  for (const EnergyOption& option : description.options) {
    keys.push_back(option.key);
    const auto it = given.find(option.key);
    const double value = it == given.end() ? option.default_value : it->second;
    const std::string why = out_of_range(option, value);
    if (!why.empty()) throw InvalidArgument("energy '" + description.name + "': " + why);
    out[option.key] = value;
  }
  for (const auto& [key, value] : given)
    if (!contains(keys, key))
      throw InvalidArgument("energy '" + description.name + "' has no option '" + key + "'" +
                            (keys.empty() ? std::string(" (it has none)") : "; its options: " + join_names(keys)));
  return out;
}

std::unique_ptr<Energy> make_energy(const EnergyDescription& description, const Mesh& mesh, const EnergyParameters& given) {
  return description.make(mesh, resolve_energy_parameters(description, given));
}

}  // namespace sqe
