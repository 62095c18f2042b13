#include "core/mapping/contact_normals.hpp"

#include "core/features/tactile_feature_fusion.hpp"

namespace haptoscope::mapping {

std::vector<std::uint8_t> patch_border(const std::vector<sensor::ContactPoint>& points,
                                       const session::SensorLayout& layout) {
  std::vector<std::uint8_t> border(points.size(), 1);
  if (points.empty() || layout.rows <= 0 || layout.cols <= 0) return border;
  std::vector<std::uint8_t> contact(
      static_cast<std::size_t>(layout.rows) * static_cast<std::size_t>(layout.cols), 0);
  for (const sensor::ContactPoint& p : points)
    if (p.sensel >= 0 && static_cast<std::size_t>(p.sensel) < contact.size())
      contact[static_cast<std::size_t>(p.sensel)] = 1;
  const auto in_contact = [&](int r, int c) {
    return r >= 0 && c >= 0 && r < layout.rows && c < layout.cols &&
           contact[static_cast<std::size_t>(r * layout.cols + c)] != 0;
  };
  for (std::size_t i = 0; i < points.size(); ++i) {
    const int r = points[i].sensel / layout.cols, c = points[i].sensel % layout.cols;
    const bool interior =
        in_contact(r - 1, c) && in_contact(r + 1, c) && in_contact(r, c - 1) && in_contact(r, c + 1);
    border[i] = interior ? 0 : 1;
  }
  return border;
}

ContactSamples step_contact_samples(const session::Step& step,
                                    const std::vector<session::SensorLayout>& sensors,
                                    const MappingParams& params) {
  sensor::SensorModelParams model;
  model.contact_threshold = params.contact_threshold;
  model.sigma_sensel = params.sigma_sensel;
  ContactSamples out;
  for (std::size_t slot = 0; slot < step.images.size(); ++slot) {
    const sensor::TactileImage& image = step.images[slot];
    const session::SensorLayout* layout = nullptr;
    for (const auto& l : sensors)
      if (l.id == image.sensor_id) layout = &l;
    if (layout == nullptr || !layout->used_for_contact) continue;
    // The same seed as step_contact_points, so the points are identical.
    const unsigned long long seed =
        (static_cast<unsigned long long>(step.index) << 16U) ^ static_cast<unsigned long long>(slot);
    const std::vector<sensor::ContactPoint> local = sensor::contact_points_local(image, *layout, model, seed);
    const std::vector<std::uint8_t> border = patch_border(local, *layout);
    std::vector<int> sensels;
    for (const sensor::ContactPoint& p : local) sensels.push_back(p.sensel);
    const std::vector<std::uint8_t> on_image_border =
        features::image_border(sensels, layout->rows, layout->cols);
    const Eigen::Vector3d normal =
        (image.T_world_sensor.linear() * Eigen::Vector3d(0.0, 0.0, -1.0)).normalized();
    for (std::size_t i = 0; i < local.size(); ++i) {
      out.points.push_back(image.T_world_sensor * local[i].p_sensor);  // Eq 3.3
      out.normals.push_back(normal);
      out.border.push_back(border[i]);
      out.image.push_back(static_cast<int>(slot));
      out.image_border.push_back(on_image_border[i]);
    }
  }
  return out;
}

}  // namespace haptoscope::mapping
