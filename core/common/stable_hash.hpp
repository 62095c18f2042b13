#pragma once
// A stable 64-bit hash of text (FNV-1a) and its 16-digit hex form: the parameter hashes that key
// stored results (recognition::params_hash, parts::parts_params_hash) must not change between
// builds, platforms or standard libraries, so std::hash is not used.

#include <cstdint>
#include <cstdio>
#include <string>

namespace haptoscope {

inline std::uint64_t fnv1a64(const std::string& s) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (const unsigned char c : s) {
    h ^= c;
    h *= 0x100000001b3ull;
  }
  return h;
}

inline std::string hex64(std::uint64_t h) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

}  // namespace haptoscope
