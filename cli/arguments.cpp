#include "arguments.h"

#include <cerrno>
#include <cstdlib>

namespace sqe::cli {

Arguments::Arguments(const std::vector<std::string>& args, const std::set<std::string>& valued,
                     const std::set<std::string>& flags) {
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a.rfind("--", 0) != 0) {
      positionals_.push_back(a);
      continue;
    }
    const std::string key = a.substr(2);
    if (flags.count(key)) {
      flags_.insert(key);
    } else if (valued.count(key)) {
      if (i + 1 >= args.size()) throw UsageError("option " + a + " needs a value");
      if (values_.count(key)) throw UsageError("option " + a + " given twice");
      values_[key] = args[++i];
    } else {
      throw UsageError("unknown option " + a);
    }
  }
}

std::string Arguments::get(const std::string& key, const std::string& fallback) const {
  const auto it = values_.find(key);
  return it == values_.end() ? fallback : it->second;
}

std::string Arguments::required(const std::string& key) const {
  const auto it = values_.find(key);
  if (it == values_.end()) throw UsageError("missing required option --" + key);
  return it->second;
}

double Arguments::get_double(const std::string& key, double fallback) const {
  const auto it = values_.find(key);
  if (it == values_.end()) return fallback;
  char* end = nullptr;
  const double v = std::strtod(it->second.c_str(), &end);
  if (end == it->second.c_str() || *end) throw UsageError("option --" + key + " needs a number, got '" + it->second + "'");
  return v;
}

int Arguments::get_int(const std::string& key, int fallback) const {
  const auto it = values_.find(key);
  if (it == values_.end()) return fallback;
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(it->second.c_str(), &end, 10);
  if (end == it->second.c_str() || *end || errno || v < -1000000 || v > 1000000)
    throw UsageError("option --" + key + " needs an integer, got '" + it->second + "'");
  return static_cast<int>(v);
}

}  // namespace sqe::cli
