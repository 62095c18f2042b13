#include "core/database/blob_codec.hpp"

#include <bit>
#include <cmath>
#include <cstring>

namespace haptoscope::database {

// The in-memory layout is the file layout on little-endian machines (all targets of this project).
static_assert(std::endian::native == std::endian::little, "blob codec assumes a little-endian host");

std::vector<std::uint8_t> encode_points(const geometry::Cloud& points) {
  std::vector<std::uint8_t> out(points.size() * 24);
  for (std::size_t i = 0; i < points.size(); ++i) std::memcpy(out.data() + 24 * i, points[i].data(), 24);
  return out;
}

std::vector<std::uint8_t> encode_features(const std::vector<features::Fpfh>& features) {
  constexpr std::size_t kBytes = sizeof(float) * features::kFpfhSize;
  std::vector<std::uint8_t> out(features.size() * kBytes);
  for (std::size_t i = 0; i < features.size(); ++i)
    std::memcpy(out.data() + kBytes * i, features[i].data(), kBytes);
  return out;
}

std::vector<std::uint8_t> encode_u16(const std::vector<std::uint16_t>& values) {
  std::vector<std::uint8_t> out(values.size() * 2);
  if (!values.empty()) std::memcpy(out.data(), values.data(), out.size());
  return out;
}

std::optional<geometry::Cloud> decode_points(std::span<const std::uint8_t> bytes, std::size_t count) {
  if (bytes.size() != count * 24) return std::nullopt;
  geometry::Cloud out(count);
  for (std::size_t i = 0; i < count; ++i) {
    std::memcpy(out[i].data(), bytes.data() + 24 * i, 24);
    if (!out[i].allFinite()) return std::nullopt;
  }
  return out;
}

std::optional<std::vector<features::Fpfh>> decode_features(std::span<const std::uint8_t> bytes,
                                                           std::size_t count) {
  constexpr std::size_t kBytes = sizeof(float) * features::kFpfhSize;
  if (bytes.size() != count * kBytes) return std::nullopt;
  std::vector<features::Fpfh> out(count);
  for (std::size_t i = 0; i < count; ++i) {
    std::memcpy(out[i].data(), bytes.data() + kBytes * i, kBytes);
    for (float v : out[i])
      if (!std::isfinite(v)) return std::nullopt;
  }
  return out;
}

std::optional<std::vector<std::uint16_t>> decode_u16(std::span<const std::uint8_t> bytes, std::size_t count) {
  if (bytes.size() != count * 2) return std::nullopt;
  std::vector<std::uint16_t> out(count);
  if (count > 0) std::memcpy(out.data(), bytes.data(), bytes.size());
  return out;
}

}  // namespace haptoscope::database
