#include "sqe/io/text_tokenizer.h"

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "sqe/errors.h"

namespace sqe {
namespace {

// The C locale's white space, without a call per character.
bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f'; }

}  // namespace

std::string shortened(const std::string& text, size_t limit) {
  return text.size() <= limit ? text : text.substr(0, limit) + "...";
}

bool parse_integer(const std::string& token, long long min, long long max, long long& value) {
  const char* begin = token.data();
  const char* end = begin + token.size();
  if (begin != end && *begin == '+') {  // from_chars takes '-' but not '+'
    ++begin;
    if (begin == end || *begin == '-') return false;
  }
  if (begin == end || !(std::isdigit(static_cast<unsigned char>(*begin)) || *begin == '-')) return false;
  long long parsed = 0;
  const auto [stop, error] = std::from_chars(begin, end, parsed);
  if (error != std::errc() || stop != end) return false;  // result_out_of_range lands here too
  if (parsed < min || parsed > max) return false;
  value = parsed;
  return true;
}

bool parse_double(const std::string& token, double& value) {
  const char* begin = token.c_str();
  char* end = nullptr;
  value = std::strtod(begin, &end);
  return end != begin && *end == '\0';
}

TextTokenizer::TextTokenizer(std::istream& in, std::string path, bool strip_comments)
    : in_(in), path_(std::move(path)), strip_comments_(strip_comments) {}

bool TextTokenizer::read_line(std::string& text) {
  text.clear();
  std::streambuf* buffer = in_.rdbuf();
  if (!buffer || !in_.good()) return false;
  for (;;) {
    const std::streambuf::int_type c = buffer->sbumpc();
    if (std::streambuf::traits_type::eq_int_type(c, std::streambuf::traits_type::eof())) {
      in_.setstate(std::ios::eofbit);
      return !text.empty();
    }
    if (c == '\n') return true;
    if (text.size() == kMaxLineBytes) {
      ++line_;
      fail("line longer than the " + std::to_string(kMaxLineBytes >> 20) + " MiB a line may be");
    }
    text.push_back(static_cast<char>(c));
  }
}

bool TextTokenizer::next_line(std::vector<std::string>& tokens) {
  std::string text;
  while (read_line(text)) {
    ++line_;
    if (strip_comments_) {
      const auto hash = text.find('#');
      if (hash != std::string::npos) text.resize(hash);
    }
    tokens.clear();
    size_t a = 0;
    while (a < text.size()) {
      while (a < text.size() && is_space(text[a])) ++a;
      size_t b = a;
      while (b < text.size() && !is_space(text[b])) ++b;
      if (b > a) tokens.emplace_back(text, a, b - a);
      a = b;
    }
    if (!tokens.empty()) return true;
  }
  return false;
}

bool TextTokenizer::next_token(std::string& token) {
  while (cursor_ >= pending_.size()) {
    if (!next_line(pending_)) return false;
    cursor_ = 0;
  }
  token = pending_[cursor_++];
  return true;
}

void TextTokenizer::fail(const std::string& what) const {
  throw ParseError(path_ + (line_ > 0 ? ":" + std::to_string(line_) : std::string()) + ": " + shortened(what));
}

long long TextTokenizer::integer(const std::string& token, long long min, long long max, const std::string& what) const {
  long long value = 0;
  if (parse_integer(token, min, max, value)) return value;
  // Tell "not an integer" from "an integer out of range" (a sign and digits, however many).
  const size_t digits = token.empty() || (token[0] != '+' && token[0] != '-') ? 0 : 1;
  if (token.size() > digits && token.find_first_not_of("0123456789", digits) == std::string::npos)
    fail(what + " '" + token + "' is out of range [" + std::to_string(min) + ", " + std::to_string(max) + "]");
  fail(what + " '" + token + "' is not an integer");
}

double TextTokenizer::finite_double(const std::string& token, const std::string& what) const {
  double value = 0.0;
  if (!parse_double(token, value)) fail("malformed " + what + " '" + token + "'");
  if (!std::isfinite(value)) fail("non-finite " + what + " '" + token + "'");
  return value;
}

}  // namespace sqe
