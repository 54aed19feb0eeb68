#include <doctest/doctest.h>

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "io/base64.h"
#include "io/text_file.h"
#include "test_support.h"

using namespace cmgatlas;

namespace {

std::string fresh_dir(const std::string& name) {
  const std::string d = std::string(CMGATLAS_TEST_TMP) + "/io/" + name;
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

// Every byte value once, then seeded random bytes.
std::string binary_bytes(size_t n) {
  std::string bytes;
  for (size_t i = 0; i < n; ++i)
    bytes += static_cast<char>(i < 256 ? i : std::uniform_int_distribution<int>(0, 255)(test::rng()));
  return bytes;
}

// What coreutils' `base64 -w0` (one line, no line breaks) prints for a file.
std::string coreutils_base64(const std::string& path) {
  const std::string out = path + ".b64";
  const int raw = std::system(("base64 -w0 " + path + " > " + out).c_str());
  REQUIRE((WIFEXITED(raw) && WEXITSTATUS(raw) == 0));
  return test::read_text(out);
}

std::string message_of(const std::string& path) {
  try {
    io::base64_of_file(path);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("base64_encode gives the RFC 4648 test vectors") {
  CHECK(io::base64_encode("") == "");
  CHECK(io::base64_encode("f") == "Zg==");
  CHECK(io::base64_encode("fo") == "Zm8=");
  CHECK(io::base64_encode("foo") == "Zm9v");
  CHECK(io::base64_encode("foob") == "Zm9vYg==");
  CHECK(io::base64_encode("fooba") == "Zm9vYmE=");
  CHECK(io::base64_encode("foobar") == "Zm9vYmFy");
}

TEST_CASE("base64 of binary data equals coreutils' base64 -w0, on one line") {
  const std::string dir = fresh_dir("base64");
  // 1000 bytes: longer than libb64's 72-character lines. 3000001 bytes: across the encoder's 1 MiB chunks, whose
  // boundaries fall inside 3-byte groups.
  for (size_t n : {size_t{1000}, size_t{3000001}}) {
    const std::string bytes = binary_bytes(n);
    const std::string path = dir + "/bytes" + std::to_string(n) + ".bin";
    std::ofstream(path, std::ios::binary) << bytes;
    const std::string expected = coreutils_base64(path);
    REQUIRE(expected.size() == (n + 2) / 3 * 4);
    const std::string encoded = io::base64_encode(bytes);
    CHECK(encoded.size() == expected.size());
    CHECK(encoded == expected);
    CHECK(io::base64_of_file(path) == expected);
  }
}

TEST_CASE("base64_of_file names a file it cannot read, and an empty file encodes as empty") {
  const std::string dir = fresh_dir("base64_errors");
  CHECK(message_of(dir + "/missing.glb") == dir + "/missing.glb: cannot be read for base64 encoding");
  CHECK(message_of(dir) == dir + ": cannot be read for base64 encoding");  // a directory opens but does not read
  CHECK_FALSE(io::read_text_file(dir).has_value());
  std::ofstream(dir + "/empty.bin").close();
  CHECK(io::base64_of_file(dir + "/empty.bin") == "");
  CHECK(io::read_text_file(dir + "/empty.bin") == std::string());
}
