// SHA-256 against the FIPS 180-4 example digests and against coreutils' sha256sum (an
// independent implementation), across the block boundaries where padding changes.
#include <cstdio>
#include <fstream>
#include <random>

#include <gtest/gtest.h>

#include "sqe/errors.h"
#include "sqe/io/atomic_file.h"
#include "sqe/io/sha256.h"
#include "test_support.h"

namespace sqe {
namespace {

TEST(Sha256, MatchesTheStandardsExampleDigests) {
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  Sha256 million;
  const std::string a(1000, 'a');
  for (int k = 0; k < 1000; ++k) million.update(a);
  EXPECT_EQ(million.size(), 1000000u);
  EXPECT_EQ(million.hex_digest(), "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

/// sha256sum's digest of `path`, or "" when coreutils is not there.
std::string coreutils_sha256(const std::string& path) {
  FILE* pipe = popen(("sha256sum '" + path + "' 2>/dev/null").c_str(), "r");
  if (!pipe) return "";
  char digest[65] = {0};
  const size_t n = fread(digest, 1, 64, pipe);
  pclose(pipe);
  return n == 64 ? std::string(digest, 64) : "";
}

TEST(Sha256, AgreesWithSha256sumAcrossBlockBoundariesAndInPieces) {
  std::mt19937 random(7);
  for (const size_t length : {1, 55, 56, 57, 63, 64, 65, 119, 120, 128, 1000, 70001}) {
    std::string bytes(length, '\0');
    for (char& c : bytes) c = static_cast<char>(random() & 0xff);
    const std::string path = test::temp_path("bytes_" + std::to_string(length));
    std::ofstream(path, std::ios::binary) << bytes;
    const std::string expected = coreutils_sha256(path);
    if (expected.empty()) GTEST_SKIP() << "sha256sum (coreutils) not found";
    EXPECT_EQ(sha256_hex(bytes), expected) << length;
    EXPECT_EQ(sha256_of_file(path), expected) << length;
    Sha256 pieces;  // uneven pieces: the buffering must not matter
    for (size_t at = 0; at < length;) {
      const size_t take = std::min<size_t>(length - at, 1 + random() % 97);
      pieces.update(bytes.data() + at, take);
      at += take;
    }
    EXPECT_EQ(pieces.hex_digest(), expected) << length;
  }
}

TEST(OutputFilesHashes, ListTheBytesWrittenAndNameTheRunByItsInputs) {
  const std::string input = test::temp_path("hash_input.txt"), out = test::temp_path("hash_out.txt");
  std::ofstream(input) << "the input";
  std::string first_id;
  {
    OutputFiles files;
    files.add_input(input, "mesh");
    first_id = files.name_run("deform beta=0.2");
    EXPECT_EQ(first_id.size(), 16u);
    EXPECT_EQ(files.run_id(), first_id);
    files.write(out, [](std::ostream& o) { o << "first try"; });
    files.write(out, [](std::ostream& o) { o << "the output"; });  // a rewrite: hashed afresh
    ASSERT_EQ(files.written().size(), 1u);
    EXPECT_EQ(files.written()[0].sha256, sha256_hex("the output"));
    EXPECT_EQ(files.written()[0].bytes, 10u);
    files.commit();
  }
  EXPECT_EQ(sha256_of_file(out), sha256_hex("the output"));
  OutputFiles same, other_options, other_input;
  same.add_input(input, "mesh");
  EXPECT_EQ(same.name_run("deform beta=0.2"), first_id);
  other_options.add_input(input, "mesh");
  EXPECT_NE(other_options.name_run("deform beta=0.3"), first_id);
  std::ofstream(input) << "another input";
  other_input.add_input(input, "mesh");
  EXPECT_NE(other_input.name_run("deform beta=0.2"), first_id);
  EXPECT_THROW(sha256_of_file(test::temp_path("no_such_file")), Error);
}

}  // namespace
}  // namespace sqe
