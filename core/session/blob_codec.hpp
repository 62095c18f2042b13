#pragma once
// Little-endian fixed-width blob encoding (sessions/FORMAT.md "Blob layouts"). Decoders take the
// exact element count the caller expects, so a blob's size is checked before anything is allocated.

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "core/geometry/pose.hpp"

namespace haptoscope::session::detail {

using Bytes = std::vector<std::uint8_t>;

[[nodiscard]] Bytes encode_f64(std::span<const double> values);
[[nodiscard]] Bytes encode_f32(std::span<const float> values);
[[nodiscard]] Bytes encode_pose(const geometry::Pose& T);                   // 16 x f64, row-major
[[nodiscard]] Bytes encode_vec2d(const std::vector<Eigen::Vector2d>& xy);   // n x (x, y) f64
[[nodiscard]] Bytes encode_vec3f(const std::vector<Eigen::Vector3f>& xyz);  // n x (x, y, z) f32

// Decoders write exactly bytes.size() / element_size values; callers check the size first with
// element_count(). They never allocate more than bytes.size() allows.
[[nodiscard]] std::vector<double> decode_f64(std::span<const std::uint8_t> bytes);
[[nodiscard]] std::vector<float> decode_f32(std::span<const std::uint8_t> bytes);
[[nodiscard]] std::array<double, 16> decode_pose_values(std::span<const std::uint8_t> bytes);  // needs 128
[[nodiscard]] std::vector<Eigen::Vector2d> decode_vec2d(std::span<const std::uint8_t> bytes);
[[nodiscard]] std::vector<Eigen::Vector3f> decode_vec3f(std::span<const std::uint8_t> bytes);

// Number of whole elements of element_size bytes, or nullopt when the size is not a multiple.
[[nodiscard]] std::optional<std::size_t> element_count(std::size_t bytes, std::size_t element_size);

inline constexpr std::size_t kPoseBytes = 16 * sizeof(double);

}  // namespace haptoscope::session::detail
