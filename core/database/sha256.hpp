#pragma once
// SHA-256 (FIPS 180-4) for input and content hashes: stable across platforms and builds.

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

namespace haptoscope::database {

class Sha256 {
 public:
  Sha256();
  void update(std::span<const std::uint8_t> bytes);
  void update(std::string_view text);
  // Fixed-width little-endian encodings, so hashes of numbers do not depend on formatting.
  void update_u64(std::uint64_t v);
  void update_f64(double v);
  [[nodiscard]] std::array<std::uint8_t, 32> digest();  // finalises; the object is then spent
  [[nodiscard]] std::string hex();                      // digest() as 64 lowercase hex digits

 private:
  void block(const std::uint8_t* p);
  std::array<std::uint32_t, 8> h_;
  std::array<std::uint8_t, 64> buf_{};
  std::size_t used_ = 0;
  std::uint64_t total_ = 0;
};

[[nodiscard]] std::string sha256_hex(std::string_view text);

}  // namespace haptoscope::database
