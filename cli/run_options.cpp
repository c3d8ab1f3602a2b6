#include "run_options.h"

#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdlib>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "allocator_policy.h"
#include "progress.h"
#include "run_file.h"
#include "sqe/errors.h"
#include "sqe/io/text_tokenizer.h"

namespace sqe::cli {
namespace {

double number_from_text(const std::string& key, const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end) throw UsageError(fmt::format("option --{} needs a number, got '{}'", key, text));
  return v;
}

std::string range_text(IntegerRange range) { return fmt::format("an integer in [{}, {}]", range.min, range.max); }

int integer_from_text(const std::string& key, const std::string& text, IntegerRange range) {
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(text.c_str(), &end, 10);
  if (text.empty() || *end || errno || v < range.min || v > range.max)
    throw UsageError(fmt::format("option --{} needs {}, got '{}'", key, range_text(range), shortened(text, 40)));
  return static_cast<int>(v);
}

}  // namespace

std::unique_ptr<RunOptions::Entry> RunOptions::new_entry(const std::string& key, Target target) {
  auto e = std::make_unique<Entry>();
  e->key = key;
  e->target = target;
  return e;
}

RunOptions::RunOptions(CLI::App* command) : command_(command) {
  if (!command_) return;
  command_->add_option("--config", config_path_,
                       "JSON run file with the same keys as the long options (a report's \"config\" object is one); "
                       "options given here override it")
      ->type_name("FILE");
  command_->add_flag("--verbose", verbose_, "notes, stage timings and per-iteration progress on stderr");
  command_->add_flag("--quiet", quiet_, "warnings and errors only on stderr");
  command_->add_option("--time-limit", time_limit_,
                       "a run still iterating this many seconds after it started stops with an error and writes "
                       "nothing (0: no limit) (default 0)")
      ->type_name("SECONDS");
}

CLI::Option* RunOptions::attach(Entry& e, const std::string& help, const std::string& value_names, bool positional) {
  if (!command_) return nullptr;
  if (std::holds_alternative<bool*>(e.target)) {
    e.option = command_->add_flag("--" + e.key, help);
  } else if (std::holds_alternative<std::vector<std::string>*>(e.target)) {
    e.option = command_->add_option(e.key, *std::get<std::vector<std::string>*>(e.target), help);
  } else {
    e.option = command_->add_option(positional ? e.key : "--" + e.key, e.text, help)->type_name(value_names);
  }
  return e.option;
}

CLI::Option* RunOptions::add(const std::string& key, std::string& value, const std::string& help,
                             const std::string& value_names, bool positional) {
  entries_.push_back(new_entry(key, &value));
  // A value bound before declaration is the default: --help shows it (docs/cli.md lists the same).
  const std::string shown = positional || value.empty() ? help : fmt::format("{} (default {})", help, value);
  return attach(*entries_.back(), shown, value_names, positional);
}

CLI::Option* RunOptions::add(const std::string& key, double& value, const std::string& help) {
  entries_.push_back(new_entry(key, &value));
  return attach(*entries_.back(), fmt::format("{} (default {})", help, value), "NUMBER", false);
}

CLI::Option* RunOptions::add(const std::string& key, int& value, const std::string& help, IntegerRange range) {
  entries_.push_back(new_entry(key, Integer{&value, range}));
  // A default outside the range means "not given" (e.g. --iterations of a run to a tolerance).
  const bool has_default = value >= range.min && value <= range.max;
  return attach(*entries_.back(),
                has_default ? fmt::format("{} ({}..{}, default {})", help, range.min, range.max, value)
                            : fmt::format("{} ({}..{})", help, range.min, range.max),
                "INT", false);
}

CLI::Option* RunOptions::add_number_or_word(const std::string& key, double& value, bool& word_given,
                                            const std::string& word, const std::string& help) {
  entries_.push_back(new_entry(key, NumberOrWord{&value, &word_given, word}));
  return attach(*entries_.back(), fmt::format("{} (default {})", help, value), "NUMBER|" + word, false);
}

CLI::Option* RunOptions::add_report(std::string& path, const std::string& help, const std::string& value_name) {
  return add("report", path, help, value_name);
}

CLI::Option* RunOptions::add_flag(const std::string& key, bool& value, const std::string& help) {
  entries_.push_back(new_entry(key, &value));
  return attach(*entries_.back(), help, "", false);
}

CLI::Option* RunOptions::add_list(const std::string& key, std::vector<std::string>& values, const std::string& help) {
  entries_.push_back(new_entry(key, &values));
  return attach(*entries_.back(), help, "", true);
}

void RunOptions::exclusive(const std::string& first, const std::vector<std::string>& others) {
  for (const auto& other : others)
    if (command_) entry(first).option->excludes(entry(other).option);
  exclusive_.emplace_back(first, others);
}

RunOptions::Entry& RunOptions::entry(const std::string& key) {
  for (auto& e : entries_)
    if (e->key == key) return *e;
  throw std::logic_error("no option '" + key + "'");  // a typo in the program, not in the input
}

const RunOptions::Entry* RunOptions::find(const std::string& key) const {
  for (const auto& e : entries_)
    if (e->key == key) return e.get();
  return nullptr;
}

void RunOptions::read_run_file(const std::string& path) {
  const nlohmann::json file = sqe::cli::read_run_file(path);
  std::vector<std::string> known;
  for (const auto& e : entries_) known.push_back(e->key);
  for (const auto& [key, value] : file.items()) {
    const Entry* found = find(key);
    if (!found)
      throw UsageError(fmt::format("{}: unknown key '{}'; known keys: {}", path, shortened(key, 40), join_names(known)));
    Entry& e = entry(key);
    const auto wrong = [&](const std::string& wanted) {
      return UsageError(fmt::format("{}: key '{}' needs {}, got {}", path, key, wanted, value_excerpt(value)));
    };
    if (auto* s = std::get_if<std::string*>(&e.target)) {
      if (!value.is_string()) throw wrong("a string");
      **s = value.get<std::string>();
      if ((*s)->find('\0') != std::string::npos) throw wrong("a string without NUL characters");
    } else if (auto* d = std::get_if<double*>(&e.target)) {
      if (!value.is_number()) throw wrong("a number");
      **d = value.get<double>();
    } else if (auto* i = std::get_if<Integer>(&e.target)) {
      // An unsigned value above the largest long long is out of any range (and must not wrap).
      const bool integer = value.is_number_integer() &&
                           !(value.is_number_unsigned() && value.get<unsigned long long>() > LLONG_MAX);
      const long long v = integer ? value.get<long long>() : 0;
      if (!integer || v < i->range.min || v > i->range.max) throw wrong(range_text(i->range));
      *i->value = static_cast<int>(v);
    } else if (auto* b = std::get_if<bool*>(&e.target)) {
      if (!value.is_boolean()) throw wrong("true or false");
      **b = value.get<bool>();
    } else if (auto* either = std::get_if<NumberOrWord>(&e.target)) {
      if (value.is_number()) {
        *either->number = value.get<double>();
        *either->word_given = false;
      } else if (value.is_string() && value.get<std::string>() == either->word) {
        *either->word_given = true;
      } else {
        throw wrong(fmt::format("a number or \"{}\"", either->word));
      }
    } else if (auto* list = std::get_if<std::vector<std::string>*>(&e.target)) {
      if (!value.is_array()) throw wrong("an array of strings");
      (*list)->clear();
      for (const auto& item : value) {
        if (!item.is_string()) throw wrong("an array of strings");
        (*list)->push_back(item.get<std::string>());
      }
    }
    e.source = Source::file;
  }
}

void RunOptions::from_command_line(Entry& e) {
  if (!e.option || e.option->count() == 0) return;
  if (auto* s = std::get_if<std::string*>(&e.target)) **s = e.text;
  else if (auto* d = std::get_if<double*>(&e.target)) **d = number_from_text(e.key, e.text);
  else if (auto* i = std::get_if<Integer>(&e.target)) *i->value = integer_from_text(e.key, e.text, i->range);
  else if (auto* b = std::get_if<bool*>(&e.target)) **b = true;
  else if (auto* either = std::get_if<NumberOrWord>(&e.target)) {
    *either->word_given = e.text == either->word;
    if (!*either->word_given) {
      char* end = nullptr;
      const double v = std::strtod(e.text.c_str(), &end);
      if (e.text.empty() || *end)
        throw UsageError(fmt::format("option --{} needs a number or '{}', got '{}'", e.key, either->word, e.text));
      *either->number = v;
    }
  }
  // lists are bound directly
  e.source = Source::command_line;
}

void RunOptions::resolve() {
  if (command_) {
    for (const auto& extra : command_->remaining()) {
      if (extra.rfind("-", 0) == 0 && extra.size() > 1) throw UsageError("unknown option " + extra);
      throw UsageError(fmt::format("unexpected argument '{}' for {}", extra, command_->get_name()));
    }
  }
  if (verbose_ && quiet_) throw UsageError("--verbose and --quiet exclude each other");
  spdlog::set_level(verbose_ ? spdlog::level::debug : quiet_ ? spdlog::level::warn : spdlog::level::info);
  spdlog::debug("allocator: {}", allocator_policy_note());
  if (!(std::isfinite(time_limit_) && time_limit_ >= 0))
    throw UsageError(fmt::format("--time-limit needs a finite number of seconds >= 0, got {}", time_limit_));
  if (command_) set_time_limit(time_limit_);  // a run built in code keeps its program's limit
  if (!config_path_.empty()) read_run_file(config_path_);
  for (auto& e : entries_) from_command_line(*e);
  for (const auto& [first, others] : exclusive_) {
    Entry& a = entry(first);
    for (const auto& other : others) {
      Entry& b = entry(other);
      if (a.source == Source::fallback || b.source == Source::fallback) continue;
      if (a.source == b.source)  // both in the file (CLI11 refused both on the command line)
        throw UsageError(fmt::format("{}: '{}' and '{}' exclude each other", config_path_, first, other));
      // The command line wins; the file's value goes back to "not given" (for an integer: -1,
      // the "not set" of --iterations).
      Entry& dropped = a.source == Source::file ? a : b;
      dropped.source = Source::fallback;
      if (auto* i = std::get_if<Integer>(&dropped.target)) *i->value = -1;
    }
  }
}

bool RunOptions::given(const std::string& key) const {
  const Entry* e = find(key);
  return e && e->source != Source::fallback;
}

void RunOptions::require(const std::string& key) const {
  const Entry* e = find(key);
  const auto* s = e ? std::get_if<std::string*>(&e->target) : nullptr;
  if (s && (*s)->empty()) throw UsageError("missing required option --" + key);
}

void RunOptions::refuse(const std::string& key, const std::string& why) {
  Entry& e = entry(key);
  if (e.source != Source::fallback) {
    if (auto* s = std::get_if<std::string*>(&e.target); !s || !(*s)->empty())
      throw InvalidArgument(fmt::format("--{} does not apply {}", key, why));
  }
  e.in_config = false;
}

void RunOptions::omit(const std::string& key) { entry(key).in_config = false; }

Json RunOptions::config() const {
  Json out = Json::object();
  for (const auto& e : entries_) {
    if (!e->in_config) continue;
    if (auto* s = std::get_if<std::string*>(&e->target)) {
      if (!(*s)->empty()) out[e->key] = **s;
    } else if (auto* d = std::get_if<double*>(&e->target)) {
      out[e->key] = **d;
    } else if (auto* i = std::get_if<Integer>(&e->target)) {
      out[e->key] = *i->value;
    } else if (auto* b = std::get_if<bool*>(&e->target)) {
      out[e->key] = **b;
    } else if (auto* either = std::get_if<NumberOrWord>(&e->target)) {
      if (*either->word_given) out[e->key] = either->word;
      else out[e->key] = *either->number;
    } else if (auto* list = std::get_if<std::vector<std::string>*>(&e->target)) {
      out[e->key] = **list;
    }
  }
  return out;
}

}  // namespace sqe::cli
