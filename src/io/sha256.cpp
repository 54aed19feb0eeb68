#include "io/sha256.h"

#include <openssl/evp.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <memory>
#include <stdexcept>

namespace cmgatlas::io {
namespace {

struct Digest {
  std::unique_ptr<EVP_MD_CTX, decltype(&EVP_MD_CTX_free)> ctx{EVP_MD_CTX_new(), &EVP_MD_CTX_free};
  Digest() {
    if (!ctx || EVP_DigestInit_ex(ctx.get(), EVP_sha256(), nullptr) != 1)
      throw std::runtime_error("sha256: OpenSSL could not start a digest");
  }
  void add(const void* data, size_t n) {
    if (EVP_DigestUpdate(ctx.get(), data, n) != 1) throw std::runtime_error("sha256: OpenSSL digest update failed");
  }
  std::string hex() {
    std::array<unsigned char, EVP_MAX_MD_SIZE> md{};
    unsigned int n = 0;
    if (EVP_DigestFinal_ex(ctx.get(), md.data(), &n) != 1)
      throw std::runtime_error("sha256: OpenSSL digest final failed");
    static constexpr char kHex[] = "0123456789abcdef";
    std::string s;
    for (unsigned int i = 0; i < n; ++i) s += kHex[md[i] >> 4], s += kHex[md[i] & 15];
    return s;
  }
};

}  // namespace

struct Sha256::Impl {
  Digest d;
};
Sha256::Sha256() : impl_(new Impl) {}
Sha256::~Sha256() { delete impl_; }
void Sha256::add(const void* data, size_t n) { impl_->d.add(data, n); }
std::string Sha256::hex() { return impl_->d.hex(); }

std::string sha256_hex(std::string_view data) {
  Digest d;
  d.add(data.data(), data.size());
  return d.hex();
}

std::string sha256_of_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot be read");
  Digest d;
  std::array<char, 1 << 16> buf{};
  while (in) {
    in.read(buf.data(), buf.size());
    if (in.gcount() > 0) d.add(buf.data(), static_cast<size_t>(in.gcount()));
  }
  if (in.bad()) throw std::runtime_error(path + ": read error");
  return d.hex();
}

}  // namespace cmgatlas::io
