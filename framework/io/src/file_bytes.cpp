#include "file_bytes.h"

#include <iterator>
#include <sstream>

#include "raw_mesh.h"
#include "sqe/errors.h"

namespace sqe::io_detail {

FileBytes::FileBytes(const std::string& path) : path_(path) {
  std::ifstream in = open_or_throw(path, std::ios::in | std::ios::binary);
  std::ostringstream all;
  all << in.rdbuf();
  bytes_ = all.str();
}

bool FileBytes::raw_line(std::string& text) {
  if (offset_ >= bytes_.size()) return false;
  const size_t end = bytes_.find('\n', offset_);
  const size_t stop = end == std::string::npos ? bytes_.size() : end;
  text.assign(bytes_, offset_, stop - offset_);
  if (!text.empty() && text.back() == '\r') text.pop_back();
  offset_ = end == std::string::npos ? bytes_.size() : end + 1;
  ++line_;
  pending_.clear();
  cursor_ = 0;
  return true;
}

bool FileBytes::next_line(std::vector<std::string>& tokens) {
  std::string text;
  while (raw_line(text)) {
    tokens.clear();
    std::istringstream words(text);
    for (std::string word; words >> word;) tokens.push_back(word);
    if (!tokens.empty()) return true;
  }
  return false;
}

bool FileBytes::next_token(std::string& token) {
  while (cursor_ >= pending_.size()) {
    std::vector<std::string> tokens;
    if (!next_line(tokens)) return false;
    pending_ = std::move(tokens);
    cursor_ = 0;
  }
  token = pending_[cursor_++];
  return true;
}

const char* FileBytes::take(size_t count) {
  if (count > left()) return nullptr;
  const char* at = bytes_.data() + offset_;
  offset_ += count;
  pending_.clear();
  cursor_ = 0;
  return at;
}

void FileBytes::fail(const std::string& what) const {
  if (by_bytes_) throw ParseError(path_ + ": byte " + std::to_string(offset_) + ": " + shortened(what));
  throw ParseError(path_ + (line_ > 0 ? ":" + std::to_string(line_) : std::string()) + ": " + shortened(what));
}

}  // namespace sqe::io_detail
