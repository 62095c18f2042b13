#include "core/session/blob_codec.hpp"

#include <bit>
#include <cstring>

namespace haptoscope::session::detail {
namespace {

static_assert(sizeof(double) == 8 && sizeof(float) == 4, "IEEE 754 binary64/binary32 expected");
static_assert(std::endian::native == std::endian::little || std::endian::native == std::endian::big,
              "mixed-endian platforms are not supported");

template <class Uint>
Uint to_little(Uint v) {
  if constexpr (std::endian::native == std::endian::little) {
    return v;
  } else {
    Uint out = 0;
    for (std::size_t i = 0; i < sizeof(Uint); ++i) {
      out = static_cast<Uint>((out << 8) | (v & 0xFF));
      v = static_cast<Uint>(v >> 8);
    }
    return out;
  }
}

template <class Float, class Uint>
void put(Bytes& out, Float value) {
  const Uint bits = to_little(std::bit_cast<Uint>(value));
  const std::size_t at = out.size();
  out.resize(at + sizeof(Uint));
  std::memcpy(out.data() + at, &bits, sizeof(Uint));
}

template <class Float, class Uint>
Float get(const std::uint8_t* p) {
  Uint bits = 0;
  std::memcpy(&bits, p, sizeof(Uint));
  return std::bit_cast<Float>(to_little(bits));  // the swap is its own inverse
}

double get_f64(const std::uint8_t* p) { return get<double, std::uint64_t>(p); }
float get_f32(const std::uint8_t* p) { return get<float, std::uint32_t>(p); }
void put_f64(Bytes& out, double v) { put<double, std::uint64_t>(out, v); }
void put_f32(Bytes& out, float v) { put<float, std::uint32_t>(out, v); }

}  // namespace

Bytes encode_f64(std::span<const double> values) {
  Bytes out;
  out.reserve(values.size() * 8);
  for (double v : values) put_f64(out, v);
  return out;
}

Bytes encode_f32(std::span<const float> values) {
  Bytes out;
  out.reserve(values.size() * 4);
  for (float v : values) put_f32(out, v);
  return out;
}

Bytes encode_pose(const geometry::Pose& T) {
  const std::array<double, 16> m = geometry::to_row_major(T);
  return encode_f64(m);
}

Bytes encode_vec2d(const std::vector<Eigen::Vector2d>& xy) {
  Bytes out;
  out.reserve(xy.size() * 16);
  for (const Eigen::Vector2d& p : xy) {
    put_f64(out, p.x());
    put_f64(out, p.y());
  }
  return out;
}

Bytes encode_vec3f(const std::vector<Eigen::Vector3f>& xyz) {
  Bytes out;
  out.reserve(xyz.size() * 12);
  for (const Eigen::Vector3f& p : xyz) {
    put_f32(out, p.x());
    put_f32(out, p.y());
    put_f32(out, p.z());
  }
  return out;
}

std::vector<double> decode_f64(std::span<const std::uint8_t> bytes) {
  std::vector<double> out(bytes.size() / 8);
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = get_f64(bytes.data() + 8 * i);
  return out;
}

std::vector<float> decode_f32(std::span<const std::uint8_t> bytes) {
  std::vector<float> out(bytes.size() / 4);
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = get_f32(bytes.data() + 4 * i);
  return out;
}

std::array<double, 16> decode_pose_values(std::span<const std::uint8_t> bytes) {
  std::array<double, 16> m{};
  if (bytes.size() != kPoseBytes) return m;
  for (std::size_t i = 0; i < 16; ++i) m[i] = get_f64(bytes.data() + 8 * i);
  return m;
}

std::vector<Eigen::Vector2d> decode_vec2d(std::span<const std::uint8_t> bytes) {
  std::vector<Eigen::Vector2d> out(bytes.size() / 16);
  for (std::size_t i = 0; i < out.size(); ++i)
    out[i] = Eigen::Vector2d(get_f64(bytes.data() + 16 * i), get_f64(bytes.data() + 16 * i + 8));
  return out;
}

std::vector<Eigen::Vector3f> decode_vec3f(std::span<const std::uint8_t> bytes) {
  std::vector<Eigen::Vector3f> out(bytes.size() / 12);
  for (std::size_t i = 0; i < out.size(); ++i) {
    const std::uint8_t* p = bytes.data() + 12 * i;
    out[i] = Eigen::Vector3f(get_f32(p), get_f32(p + 4), get_f32(p + 8));
  }
  return out;
}

std::optional<std::size_t> element_count(std::size_t bytes, std::size_t element_size) {
  if (element_size == 0 || bytes % element_size != 0) return std::nullopt;
  return bytes / element_size;
}

}  // namespace haptoscope::session::detail
