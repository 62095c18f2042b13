#pragma once
// Blob layouts of the database file (docs/database.md): little-endian, fixed width, no header.
//   points / normals: N x 3 float64 (x, y, z), 24 bytes per point
//   features:         N x 33 float32 (FPFH bins), 132 bytes per point
//   df_values:        nx*ny*nz uint16 (distance / max_distance * 65535), x fastest

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "core/features/fpfh.hpp"
#include "core/geometry/pose.hpp"

namespace haptoscope::database {

[[nodiscard]] std::vector<std::uint8_t> encode_points(const geometry::Cloud& points);
[[nodiscard]] std::vector<std::uint8_t> encode_features(const std::vector<features::Fpfh>& features);
[[nodiscard]] std::vector<std::uint8_t> encode_u16(const std::vector<std::uint16_t>& values);

// nullopt when the size is not `count` records or a value is not finite.
[[nodiscard]] std::optional<geometry::Cloud> decode_points(std::span<const std::uint8_t> bytes,
                                                           std::size_t count);
[[nodiscard]] std::optional<std::vector<features::Fpfh>> decode_features(std::span<const std::uint8_t> bytes,
                                                                         std::size_t count);
[[nodiscard]] std::optional<std::vector<std::uint16_t>> decode_u16(std::span<const std::uint8_t> bytes,
                                                                   std::size_t count);

}  // namespace haptoscope::database
