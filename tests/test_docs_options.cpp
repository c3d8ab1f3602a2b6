// docs/cli.md's option tables against the program's --help, read at test time: every option of
// every command's --help is in its table and every row is an option of the command, and every
// default the table gives (`VALUE` in the default column) is the one --help shows, "(default
// VALUE)" or "(MIN..MAX, default VALUE)", and the other way round.
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "test_cli_support.h"

namespace sqe {
namespace {

/// One option: its default as --help or the docs give it ("" when none).
using OptionDefaults = std::map<std::string, std::string>;

std::vector<std::string> lines_of_text(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

/// The subcommands `sqe --help` lists.
std::vector<std::string> commands_of_help(const std::string& help) {
  std::vector<std::string> commands;
  bool inside = false;
  for (const std::string& line : lines_of_text(help)) {
    if (line == "Subcommands:") inside = true;
    else if (inside && line.empty()) break;
    else if (inside) {
      std::smatch m;
      if (std::regex_search(line, m, std::regex("^  ([a-z][a-z0-9-]*)\\s"))) commands.push_back(m[1]);
    }
  }
  return commands;
}

/// The long options of one command's --help with the default each shows. A description may go
/// on over the following, deeper indented lines.
OptionDefaults options_of_help(const std::string& help) {
  OptionDefaults options;
  const std::vector<std::string> lines = lines_of_text(help);
  const std::regex option("^  (-[a-zA-Z],)?--([a-z0-9-]+)"), fallback("(\\(|, )default ([^):][^)]*)\\)");
  bool inside = false;
  for (size_t i = 0; i < lines.size(); ++i) {
    if (lines[i] == "Options:") inside = true;
    else if (inside && lines[i].empty()) break;
    std::smatch m;
    if (!inside || !std::regex_search(lines[i], m, option)) continue;
    std::string description = lines[i];
    for (size_t j = i + 1; j < lines.size() && lines[j].rfind("    ", 0) == 0; ++j) description += " " + lines[j];
    std::string value;
    for (auto it = std::sregex_iterator(description.begin(), description.end(), fallback); it != std::sregex_iterator(); ++it)
      value = (*it)[2];
    options[m[2]] = value;
  }
  return options;
}

/// The tables of docs/cli.md's "## Options" section, by heading: "### sqe NAME" (a command's
/// own options) and "### Every command" (those every command has). Rows are
/// "| `--name VALUE` | `DEFAULT` or words | meaning |".
std::map<std::string, OptionDefaults> documented_options(const std::string& path) {
  std::map<std::string, OptionDefaults> tables;
  bool in_section = false;
  std::string table;
  const std::regex row("^\\| `--([a-z0-9-]+)[^`]*` \\| *([^|]*?) *\\|"), exact("^`([^`]*)`$");
  for (const std::string& line : lines_of_text(read_text(path))) {
    if (line.rfind("## ", 0) == 0) in_section = line == "## Options";
    if (!in_section) continue;
    if (line.rfind("### ", 0) == 0) {
      table = line == "### Every command" ? "*" : line.rfind("### sqe ", 0) == 0 ? line.substr(8) : "";
      tables[table];
      continue;
    }
    std::smatch m;
    if (table.empty() || !std::regex_search(line, m, row)) continue;
    const std::string cell = m[2];
    std::smatch v;
    const std::string value = std::regex_match(cell, v, exact) ? std::string(v[1]) : "";
    EXPECT_FALSE(tables[table].count(m[1])) << path << ": --" << m[1] << " twice in the table of " << table;
    tables[table][m[1]] = value;
  }
  return tables;
}

bool same_default(const std::string& a, const std::string& b) {
  if (a == b) return true;
  char *end_a = nullptr, *end_b = nullptr;
  const double x = std::strtod(a.c_str(), &end_a), y = std::strtod(b.c_str(), &end_b);
  return !a.empty() && !b.empty() && !*end_a && !*end_b && x == y;
}

TEST(DocsOptions, EveryCommandsOptionsAndDefaultsAreDocumented) {
  const std::string docs = std::string(SQE_SOURCE_DIR) + "/docs/cli.md";
  const std::map<std::string, OptionDefaults> tables = documented_options(docs);
  ASSERT_TRUE(tables.count("*")) << docs << ": no \"### Every command\" table under \"## Options\"";
  const OptionDefaults& common = tables.at("*");
  const std::vector<std::string> commands = commands_of_help(run_cli("--help").output);
  ASSERT_GE(commands.size(), 5u);
  int compared = 0;
  std::set<std::string> used_common;  // rows of "Every command" that some command has
  for (const std::string& command : commands) {
    const CliRun help = run_cli(command + " --help");
    ASSERT_EQ(help.exit_code, 0) << command;
    const OptionDefaults program = options_of_help(help.output);
    ASSERT_FALSE(program.empty()) << command << " --help lists no options:\n" << help.output;
    const auto table = tables.find(command);
    ASSERT_NE(table, tables.end()) << docs << ": no \"### sqe " << command << "\" table under \"## Options\"";
    for (const auto& [name, value] : common)
      if (program.count(name)) used_common.insert(name);
    for (const auto& [name, value] : table->second) {
      EXPECT_TRUE(program.count(name)) << docs << ": --" << name << " is no option of sqe " << command;
      EXPECT_FALSE(common.count(name)) << docs << ": --" << name << " is in the table of every command and of " << command;
    }
    for (const auto& [name, value] : program) {
      const bool in_common = common.count(name) > 0;
      const auto row = in_common ? common.find(name) : table->second.find(name);
      if (row == (in_common ? common.end() : table->second.end())) {
        ADD_FAILURE() << docs << ": sqe " << command << " --" << name << " is not in the table of sqe " << command;
        continue;
      }
      EXPECT_TRUE(same_default(row->second, value) || (row->second.empty() && value.empty()))
          << "sqe " << command << " --" << name << ": docs/cli.md says the default is '" << row->second
          << "', --help '" << value << "'";
      compared += !value.empty();
    }
  }
  for (const auto& [name, value] : common)
    EXPECT_TRUE(used_common.count(name)) << docs << ": --" << name << " (every command) is no option of any command";
  EXPECT_GE(compared, 20) << "defaults compared";
}

TEST(DocsOptions, HelpParserReadsDefaultsAndContinuationLines) {
  const OptionDefaults options = options_of_help(
      "Options:\n"
      "  -h,--help                   Print this help message and exit\n"
      "  --beta NUMBER               smoothness (default 0.5)\n"
      "  --solver NAME[:key=value,...]\n"
      "                              linear solver (default auto)\n"
      "  --threads INT               threads (0..100, default 3)\n"
      "  --pins FILE                 pins (default: two far vertices)\n"
      "\n"
      "  --after                     not an option of this list\n");
  EXPECT_EQ(options, (OptionDefaults{{"help", ""}, {"beta", "0.5"}, {"solver", "auto"}, {"threads", "3"}, {"pins", ""}}));
  EXPECT_TRUE(same_default("1e-8", "1e-08"));
  EXPECT_FALSE(same_default("1e-8", "1e-7"));
  EXPECT_FALSE(same_default("", "0"));
}

}  // namespace
}  // namespace sqe
