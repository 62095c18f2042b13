#pragma once
// Deterministic random streams: every draw comes from a seed derived from (session seed, purpose,
// step), so the same inputs give the same results regardless of call order elsewhere (DESIGN.md).

#include <cstdint>
#include <random>

namespace haptoscope {

// SplitMix64 finaliser: mixes a 64-bit value into a well-distributed one.
constexpr std::uint64_t mix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// A seed for one purpose (a small constant naming what the stream is for) at one step.
constexpr std::uint64_t derive_seed(std::uint64_t session_seed, std::uint64_t purpose, std::uint64_t step) {
  return mix64(mix64(session_seed ^ mix64(purpose)) ^ step);
}

using Rng = std::mt19937_64;

}  // namespace haptoscope
