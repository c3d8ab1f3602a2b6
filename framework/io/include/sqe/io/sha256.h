#pragma once
// SHA-256 (FIPS 180-4): the content hash a report names its outputs by, and the run id the
// outputs' headers carry, so a mesh and a report from different runs are never taken as a pair.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

namespace sqe {

/// Incremental SHA-256: update() any number of times, then hex_digest() once.
class Sha256 {
 public:
  Sha256();
  void update(const void* data, size_t bytes);
  void update(const std::string& text) { update(text.data(), text.size()); }
  /// The 64 lowercase hex digits of the digest. Ends the hash: update() after it is not allowed.
  std::string hex_digest();
  /// Bytes hashed so far.
  uint64_t size() const { return length_; }

 private:
  /// The portable rounds of one 64-byte block.
  void compress(const uint8_t* block);
  /// `blocks` consecutive 64-byte blocks: the x86 SHA extensions where the processor has them,
  /// compress() otherwise.
  void compress_blocks(const uint8_t* data, size_t blocks);
  std::array<uint32_t, 8> state_;
  std::array<uint8_t, 64> block_{};
  size_t filled_ = 0;
  uint64_t length_ = 0;
};

/// SHA-256 of `text`, 64 hex digits.
std::string sha256_hex(const std::string& text);

/// SHA-256 of a file's bytes, 64 hex digits. Throws Error naming `path` when it cannot be read or
/// is not a regular file (a device or pipe may never end).
std::string sha256_of_file(const std::string& path);

}  // namespace sqe
