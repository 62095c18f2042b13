#include "core/recording/recording_common.hpp"

#include <cmath>
#include <ctime>
#include <numbers>
#include <random>

#include "core/sensor/sensor_model.hpp"

namespace haptoscope::recording {

sim::Mesh transform_mesh(const sim::Mesh& mesh, const geometry::Pose& T) {
  sim::Mesh out = mesh;
  for (Eigen::Vector3d& v : out.vertices) v = T * v;
  return out;
}

geometry::Vec3 random_unit_vector(Rng& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  for (;;) {
    const geometry::Vec3 v(n(rng), n(rng), n(rng));
    if (v.norm() > 1e-9) return v.normalized();
  }
}

geometry::Pose random_object_pose(Rng& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double u1 = u(rng), u2 = u(rng), u3 = u(rng);
  const double two_pi = 2.0 * std::numbers::pi;
  const Eigen::Quaterniond q(std::sqrt(u1) * std::cos(two_pi * u3), std::sqrt(1 - u1) * std::sin(two_pi * u2),
                             std::sqrt(1 - u1) * std::cos(two_pi * u2),
                             std::sqrt(u1) * std::sin(two_pi * u3));
  std::uniform_real_distribution<double> offset(-0.02, 0.02);
  geometry::Pose T = geometry::Pose::Identity();
  T.linear() = q.normalized().toRotationMatrix();
  T.translation() = geometry::Vec3(offset(rng), offset(rng), offset(rng));
  return T;
}

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

int count_contacts(const sensor::TactileImage& image, const sensor::SensorLayout& layout, double threshold) {
  int n = 0;
  for (int j = 0; j < layout.rows * layout.cols; ++j)
    if (sensor::calibrated_signal(layout, image, j) > threshold * layout.e_max) ++n;
  return n;
}

}  // namespace haptoscope::recording
