#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace cmgatlas::io {

/// SHA-256 (OpenSSL's libcrypto) as 64 lower-case hex digits: the stage cache's keys and checksums.
std::string sha256_hex(std::string_view data);

/// SHA-256 over bytes given in pieces (a file read once while it is copied).
class Sha256 {
 public:
  Sha256();
  ~Sha256();
  Sha256(const Sha256&) = delete;
  Sha256& operator=(const Sha256&) = delete;
  void add(const void* data, size_t n);
  /// The digest as 64 lower-case hex digits; call once.
  std::string hex();

 private:
  struct Impl;
  Impl* impl_;
};

/// The SHA-256 of a file's bytes; throws std::runtime_error naming the file when it cannot be read.
std::string sha256_of_file(const std::string& path);

}  // namespace cmgatlas::io
