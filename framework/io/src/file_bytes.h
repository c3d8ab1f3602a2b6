#pragma once
// Internal to sqe::io: a whole input file in memory, read by line, by token or as raw bytes, for
// the readers of formats that mix text and binary (legacy VTK, VTU, STL). Messages name the file
// and the line ("FILE:LINE: ") or, once binary data has been met, the byte ("FILE: byte N: ").
#include <cstddef>
#include <string>
#include <vector>

namespace sqe::io_detail {

class FileBytes {
 public:
  /// Reads all of `path` (a regular file; ParseError otherwise, as every reader).
  explicit FileBytes(const std::string& path);

  const std::string& path() const { return path_; }
  const std::string& bytes() const { return bytes_; }
  /// Offset of the next byte to read, and the bytes after it.
  size_t offset() const { return offset_; }
  size_t left() const { return bytes_.size() - offset_; }
  /// Where reading is, to come back to after looking ahead.
  struct Mark {
    size_t offset;
    long line;
  };
  Mark mark() const { return {offset_, line_}; }
  void restore(const Mark& mark) {
    offset_ = mark.offset;
    line_ = mark.line;
    pending_.clear();
    cursor_ = 0;
  }
  /// 1-based line of what was read last (0 before the first line).
  long line() const { return line_; }

  /// The next line as it is, without its end (\n or \r\n); false at the end of the file.
  bool raw_line(std::string& text);
  /// The whitespace-separated tokens of the next line that has any; false at the end of the file.
  /// Tokens of the current line not yet taken by next_token are dropped: check at_line_end().
  bool next_line(std::vector<std::string>& tokens);
  /// The next token, across line ends.
  bool next_token(std::string& token);
  /// True when next_token has taken every token of the current line.
  bool at_line_end() const { return cursor_ >= pending_.size(); }
  /// Pointer to the next `count` bytes, which are then taken; nullptr when fewer are left.
  const char* take(size_t count);

  /// From now on messages give the byte offset instead of the line.
  void locate_by_bytes() { by_bytes_ = true; }
  /// Throws ParseError "FILE:LINE: what" or "FILE: byte N: what" (N: the offset of the next byte).
  [[noreturn]] void fail(const std::string& what) const;

 private:
  std::string path_, bytes_;
  size_t offset_ = 0;
  long line_ = 0;
  bool by_bytes_ = false;
  std::vector<std::string> pending_;
  size_t cursor_ = 0;
};

}  // namespace sqe::io_detail
