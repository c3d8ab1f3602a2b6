#include "run_file.h"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <set>
#include <vector>

#include <sys/stat.h>

#include <fmt/format.h>

#include "sqe/errors.h"
#include "sqe/io/text_tokenizer.h"

namespace sqe::cli {
namespace {

/// The run file's bytes: a regular file of at most kMaxRunFileBytes (InvalidArgument otherwise).
std::string run_file_text(const std::string& path) {
  struct stat st;
  if (::stat(path.c_str(), &st) != 0) throw InvalidArgument(fmt::format("{}: cannot open: {}", path, std::strerror(errno)));
  if (S_ISDIR(st.st_mode)) throw InvalidArgument(path + ": is a folder, not a run file");
  if (!S_ISREG(st.st_mode)) throw InvalidArgument(path + ": is not a regular file (a run file is a JSON file)");
  const auto too_large = [&] {
    return InvalidArgument(fmt::format("{}: larger than the {} MB a run file may be", path, kMaxRunFileBytes >> 20));
  };
  if (static_cast<unsigned long long>(st.st_size) > kMaxRunFileBytes) throw too_large();
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InvalidArgument(path + ": cannot open");
  std::string text;
  char buffer[1 << 16];
  while (in.read(buffer, sizeof buffer) || in.gcount() > 0) {
    text.append(buffer, static_cast<size_t>(in.gcount()));
    if (text.size() > kMaxRunFileBytes) throw too_large();  // it grew since stat
  }
  if (in.bad()) throw InvalidArgument(path + ": cannot read");
  return text;
}

/// Checks a run file's JSON before it is built into a value: nesting at most kMaxRunFileDepth
/// deep and no key twice in one object (JSON leaves both open; a run file must say one thing).
class RunFileShape : public nlohmann::json_sax<nlohmann::json> {
 public:
  explicit RunFileShape(const std::string& path) : path_(path) {}
  bool null() override { return true; }
  bool boolean(bool) override { return true; }
  bool number_integer(number_integer_t) override { return true; }
  bool number_unsigned(number_unsigned_t) override { return true; }
  bool number_float(number_float_t, const string_t&) override { return true; }
  bool string(string_t&) override { return true; }
  bool binary(binary_t&) override { return true; }
  bool start_object(std::size_t) override { return open(); }
  bool end_object() override { return close(); }
  bool start_array(std::size_t) override { return open(); }
  bool end_array() override { return close(); }
  bool key(string_t& key) override {
    if (!levels_.back().keys.insert(key).second)
      throw InvalidArgument(fmt::format("{}: key '{}' given twice in one object", path_, shortened(key, 40)));
    return true;
  }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception& e) override {
    throw InvalidArgument(fmt::format("{}: not a JSON run file: {}", path_, shortened(e.what(), 160)));
  }

 private:
  struct Level {
    std::set<std::string> keys;
  };
  bool open() {
    if (static_cast<int>(levels_.size()) >= kMaxRunFileDepth)
      throw InvalidArgument(fmt::format("{}: nested deeper than the {} levels a run file may be", path_, kMaxRunFileDepth));
    levels_.push_back({});
    return true;
  }
  bool close() {
    levels_.pop_back();
    return true;
  }
  const std::string& path_;
  std::vector<Level> levels_;
};

}  // namespace

std::string value_excerpt(const nlohmann::json& value) {
  if (value.is_object()) return fmt::format("an object of {} keys", value.size());
  if (value.is_array()) return fmt::format("an array of {} items", value.size());
  return shortened(value.dump(), 40);
}

nlohmann::json read_run_file(const std::string& path) {
  const std::string text = run_file_text(path);
  RunFileShape shape(path);
  nlohmann::json::sax_parse(text, &shape);
  nlohmann::json file = nlohmann::json::parse(text);
  // A report is a run file through its "config" object.
  if (file.is_object() && file.contains("config") && file["config"].is_object()) file = nlohmann::json(file["config"]);
  if (!file.is_object()) throw InvalidArgument(path + ": a run file is one JSON object");
  return file;
}

}  // namespace sqe::cli
