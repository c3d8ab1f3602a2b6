#pragma once
// The lexer shared by the text mesh readers (OBJ, OFF, PLY ascii, Medit, TetGen): lines split into
// whitespace-separated tokens, '#' comments stripped where the format has them, and strict number
// parsing. Failures are ParseErrors that start with "FILE:LINE:".
#include <cstddef>
#include <istream>
#include <string>
#include <vector>

namespace sqe {

/// Parses all of `token` as a base-10 integer: an optional sign and digits only, so "2.0", "1e3",
/// "0x10", "nan" and "" are not integers. False when it is not one or lies outside [min, max].
bool parse_integer(const std::string& token, long long min, long long max, long long& value);

/// Parses all of `token` as a double (strtod syntax, so "nan" and "inf" parse; "1e400" gives inf).
/// False on trailing characters or an empty token.
bool parse_double(const std::string& token, double& value);

/// `text` cut to at most `limit` characters and marked "..." when cut: messages quote tokens of
/// an input, and a token can be as long as a line.
std::string shortened(const std::string& text, size_t limit = 200);

/// The longest line a text input may have (a polygon of some 100 000 corners): a longer one is a
/// ParseError, so an endless line never grows without bound.
constexpr size_t kMaxLineBytes = 1u << 20;

/// Lines and tokens of one text file, with the number of the line read last.
/// Reads the stream up to each line end only, so a binary payload after a text header (PLY) can
/// be read from the same stream afterwards.
class TextTokenizer {
 public:
  /// `in` must outlive the tokenizer; `path` names the file in messages. With `strip_comments`,
  /// text from '#' to the end of a line is ignored.
  TextTokenizer(std::istream& in, std::string path, bool strip_comments = true);

  /// The tokens of the next line that has any; false at end of file. Throws ParseError
  /// "PATH:LINE: line longer than ..." for a line of more than kMaxLineBytes.
  bool next_line(std::vector<std::string>& tokens);
  /// The next token, across line ends (for formats where line breaks mean nothing: Medit).
  bool next_token(std::string& token);

  /// 1-based number of the last line read (0 before the first).
  long line() const { return line_; }
  const std::string& path() const { return path_; }

  /// Throws ParseError "PATH:LINE: what" (without ":LINE" before the first line).
  [[noreturn]] void fail(const std::string& what) const;
  /// `token` as an integer in [min, max]; otherwise throws ParseError
  /// "PATH:LINE: WHAT 'TOKEN' is not an integer" or "... is out of range [MIN, MAX]".
  long long integer(const std::string& token, long long min, long long max, const std::string& what) const;
  /// `token` as a finite double; otherwise throws ParseError "PATH:LINE: malformed WHAT 'TOKEN'" or
  /// "PATH:LINE: non-finite WHAT 'TOKEN'".
  double finite_double(const std::string& token, const std::string& what) const;

 private:
  std::istream& in_;
  std::string path_;
  bool strip_comments_;
  long line_ = 0;
  bool read_line(std::string& text);
  std::vector<std::string> pending_;  // tokens of the current line not yet taken by next_token
  size_t cursor_ = 0;
};

}  // namespace sqe
