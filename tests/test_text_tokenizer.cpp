// The tokenizer the text mesh readers share: strict integers, finite doubles, lines and tokens
// with their numbers, comments.
#include <sstream>

#include "sqe/errors.h"
#include "sqe/io/text_tokenizer.h"
#include "test_support.h"

namespace sqe {
namespace {

TEST(MeshIoTokenizer, IntegersAreWrittenAsIntegers) {
  long long value = 0;
  for (const char* good : {"0", "12", "+12", "-12", "007", "9223372036854775807"})
    EXPECT_TRUE(parse_integer(good, std::numeric_limits<long long>::min(), std::numeric_limits<long long>::max(), value))
        << good;
  for (const char* bad : {"", "+", "-", "+-5", "1e3", "2.0", "0x10", "nan", "inf", " 1", "1 ", "12a", "9223372036854775808"})
    EXPECT_FALSE(parse_integer(bad, std::numeric_limits<long long>::min(), std::numeric_limits<long long>::max(), value))
        << bad;
  EXPECT_TRUE(parse_integer("3", 0, 3, value));
  EXPECT_EQ(value, 3);
  EXPECT_FALSE(parse_integer("4", 0, 3, value));
  EXPECT_FALSE(parse_integer("-1", 0, 3, value));
}

TEST(MeshIoTokenizer, LinesTokensAndMessages) {
  std::istringstream in("a b # comment\n\n  c\td\r\n# only a comment\ne");
  TextTokenizer text(in, "f.txt");
  std::vector<std::string> tokens;
  ASSERT_TRUE(text.next_line(tokens));
  EXPECT_EQ(tokens, (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(text.line(), 1);
  std::string token;
  ASSERT_TRUE(text.next_token(token));
  EXPECT_EQ(token, "c");
  EXPECT_EQ(text.line(), 3);
  ASSERT_TRUE(text.next_token(token));
  EXPECT_EQ(token, "d");  // the '\r' of a CRLF line is white space
  ASSERT_TRUE(text.next_token(token));
  EXPECT_EQ(token, "e");
  EXPECT_EQ(text.line(), 5);
  EXPECT_FALSE(text.next_token(token));
  auto message = [](auto&& f) {
    try {
      f();
    } catch (const ParseError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_EQ(message([&] { text.integer("12345678901234567890", 0, 10, "count"); }),
            "f.txt:5: count '12345678901234567890' is out of range [0, 10]");
  EXPECT_EQ(message([&] { text.integer("-3", 0, 10, "count"); }), "f.txt:5: count '-3' is out of range [0, 10]");
  EXPECT_EQ(message([&] { text.integer("1.5", 0, 10, "count"); }), "f.txt:5: count '1.5' is not an integer");
  EXPECT_EQ(message([&] { text.finite_double("1e400", "weight"); }), "f.txt:5: non-finite weight '1e400'");
  EXPECT_EQ(message([&] { text.finite_double("1,5", "weight"); }), "f.txt:5: malformed weight '1,5'");
  EXPECT_EQ(text.finite_double("-2.5e-3", "weight"), -2.5e-3);
}

}  // namespace
}  // namespace sqe
