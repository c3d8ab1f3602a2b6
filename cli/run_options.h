#pragma once
// One command's options, each declared once and then usable three ways: as a CLI11 flag (or
// positional), as a key of a JSON run file (`--config FILE`, same key as the long flag), and as
// an entry of the report's `config` object, which is itself a run file that reproduces the run.
//
// Precedence: command line > run file > the default in the bound variable. A run file that is a
// report (it has a top-level "config" object) is read through that object.
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "usage_error.h"

namespace sqe::cli {

using Json = nlohmann::ordered_json;  // keys stay in declaration order, so reports read well

/// The values an integer option accepts, on the command line and in a run file alike.
struct IntegerRange {
  int min, max;
};
/// The largest count an option accepts (iterations, steps, frames, threads).
constexpr int kMaxCount = 1000000;

class RunOptions {
 public:
  /// Registers --config, --verbose, --quiet and --time-limit on `command`. Without a command (a run built in
  /// code, e.g. by `sqe demo`) nothing is ever "given" and the bound variables are the values.
  explicit RunOptions(CLI::App* command = nullptr);
  RunOptions(const RunOptions&) = delete;  // CLI11 holds pointers into the entries
  RunOptions& operator=(const RunOptions&) = delete;

  /// "--key VALUE" (or, with `positional`, a positional argument named `key`) bound to `value`.
  /// `value_names` is what --help shows as the value, e.g. "asap|larap|arap|poisson".
  CLI::Option* add(const std::string& key, std::string& value, const std::string& help,
                   const std::string& value_names = "TEXT", bool positional = false);
  CLI::Option* add(const std::string& key, double& value, const std::string& help);
  /// An integer in `range` (both ends included); anything else is a UsageError naming the key
  /// (and the run file), from either source.
  CLI::Option* add(const std::string& key, int& value, const std::string& help, IntegerRange range);
  /// A number that may be one word instead: "--key NUMBER" or "--key WORD" (--beta auto); in a
  /// run file a number or the string WORD; config() writes WORD when it was given, else the
  /// number. `word_given` is set when WORD was given (and `value` keeps its default), cleared
  /// when a number was.
  CLI::Option* add_number_or_word(const std::string& key, double& value, bool& word_given, const std::string& word,
                                  const std::string& help);
  /// "--report PATH" (`value_name` in --help), the run's JSON report: one of its outputs, written
  /// last (CommandRun::commit).
  CLI::Option* add_report(std::string& path, const std::string& help = kReportHelp,
                          const std::string& value_name = "REPORT.json");
  /// The help of --report of a command whose report is a run file of it.
  static constexpr const char* kReportHelp = "JSON report, with the resolved configuration as \"config\"";
  /// "--key" without a value (true when present).
  CLI::Option* add_flag(const std::string& key, bool& value, const std::string& help);
  /// The remaining positionals, e.g. the result meshes of `sqe render`.
  CLI::Option* add_list(const std::string& key, std::vector<std::string>& values, const std::string& help);

  /// `first` and any of `others` cannot be given together on the command line (CLI11 refuses)
  /// or together in a run file (UsageError); one given on the command line drops the others of
  /// the run file (flags override the file).
  void exclusive(const std::string& first, const std::vector<std::string>& others);

  /// Merges the run file (if --config was given) and the command line into the bound variables,
  /// and sets the log level from --verbose / --quiet.
  /// Throws UsageError for an unknown key (naming it and the file), a value of the wrong type or
  /// out of its range, text that is not a number, arguments CLI11 left over, or exclusive options
  /// given together; InvalidArgument when the run file cannot be read (read_run_file in
  /// run_file.h). Messages quote at most a short excerpt of a value.
  void resolve();

  /// True when `key` was given on the command line or in the run file.
  bool given(const std::string& key) const;
  /// Throws UsageError "missing required option --key" unless `key` has a non-empty value.
  void require(const std::string& key) const;
  /// Throws InvalidArgument "--key does not apply <why>" when `key` was given; either way `key`
  /// is left out of config() (it plays no part in this run).
  void refuse(const std::string& key, const std::string& why);
  /// Leaves `key` out of config() (it plays no part in this run; given or not).
  void omit(const std::string& key);

  /// The resolved configuration: every option that takes part in the run, with the value it
  /// ran with (empty optional paths left out), in declaration order. `--config` of it
  /// reproduces the run.
  Json config() const;

 private:
  enum class Source { fallback, file, command_line };
  struct NumberOrWord {
    double* number;
    bool* word_given;
    std::string word;
  };
  struct Integer {
    int* value;
    IntegerRange range;
  };
  using Target = std::variant<std::string*, double*, Integer, bool*, std::vector<std::string>*, NumberOrWord>;
  struct Entry {
    std::string key;
    Target target;
    CLI::Option* option = nullptr;
    std::string text;  // the command line's value before conversion
    Source source = Source::fallback;
    bool in_config = true;
  };
  static std::unique_ptr<Entry> new_entry(const std::string& key, Target target);
  Entry& entry(const std::string& key);
  const Entry* find(const std::string& key) const;
  CLI::Option* attach(Entry& e, const std::string& help, const std::string& value_names, bool positional);
  void read_run_file(const std::string& path);
  void from_command_line(Entry& e);

  CLI::App* command_;
  std::vector<std::unique_ptr<Entry>> entries_;  // stable addresses: CLI11 binds to `text`
  std::vector<std::pair<std::string, std::vector<std::string>>> exclusive_;
  std::string config_path_;
  bool verbose_ = false, quiet_ = false;
  double time_limit_ = 0;  // --time-limit: not part of config() (it does not change a result)
};

}  // namespace sqe::cli
