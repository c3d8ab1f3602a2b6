#pragma once
// Command-line parsing: "--key value" options and flags after a subcommand and positionals.
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace sqe::cli {

/// Thrown for usage errors (exit code 2).
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class Arguments {
 public:
  /// `valued`: options that take a value; `flags`: options without one. Anything else starting
  /// with "--" is a UsageError naming it.
  Arguments(const std::vector<std::string>& args, const std::set<std::string>& valued, const std::set<std::string>& flags);
  const std::vector<std::string>& positionals() const { return positionals_; }
  bool has(const std::string& key) const { return values_.count(key) || flags_.count(key); }
  std::string get(const std::string& key, const std::string& fallback = "") const;
  std::string required(const std::string& key) const;
  double get_double(const std::string& key, double fallback) const;
  int get_int(const std::string& key, int fallback) const;

 private:
  std::vector<std::string> positionals_;
  std::map<std::string, std::string> values_;
  std::set<std::string> flags_;
};

}  // namespace sqe::cli
