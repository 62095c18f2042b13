#include "widgets/contact_layer.hpp"

#include <algorithm>

namespace haptoscope::widgets {

ContactSplit split_contacts(const engine::StepResult& snapshot, bool by_height) {
  const geometry::Cloud& cloud = snapshot.cumulative_cloud;
  ContactSplit out;
  out.older.reserve(cloud.size());
  out.older_colours.reserve(cloud.size());
  const double last = std::max(1, snapshot.steps - 1);
  double z_low = 0.0, z_high = 0.0;
  if (!cloud.empty()) z_low = z_high = cloud.front().z();
  for (const auto& p : cloud) {
    z_low = std::min(z_low, p.z());
    z_high = std::max(z_high, p.z());
  }
  std::vector<Rgb> by_step;  // one colour per acquisition step (most points share a few steps)
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const int acquired = i < snapshot.acquired_step.size() ? snapshot.acquired_step[i] : 0;
    if (acquired == snapshot.step) {
      out.current.push_back(i);
      continue;
    }
    out.older.push_back(cloud[i]);
    if (by_height) {
      const double z = cloud[i].z();
      out.older_colours.push_back(viridis(z_high > z_low ? (z - z_low) / (z_high - z_low) : 0.0));
    } else if (acquired >= 0 && acquired < 4096) {
      const auto k = static_cast<std::size_t>(acquired);
      while (by_step.size() <= k) by_step.push_back(viridis(static_cast<double>(by_step.size()) / last));
      out.older_colours.push_back(by_step[k]);
    } else {
      out.older_colours.push_back(viridis(acquired / last));
    }
  }
  return out;
}

ContactSplit ContactLayer::update(const engine::StepResult& snapshot, bool by_height, std::size_t stride) {
  ContactSplit split = split_contacts(snapshot, by_height);
  stride = std::max<std::size_t>(1, stride);
  geometry::Cloud sparse;  // every stride-th older point (stride > 1 only)
  std::vector<Rgb> sparse_colours;
  if (stride > 1) {
    sparse.reserve(split.older.size() / stride + 1);
    sparse_colours.reserve(split.older.size() / stride + 1);
    for (std::size_t i = 0; i < split.older.size(); i += stride) {
      sparse.push_back(split.older[i]);
      sparse_colours.push_back(split.older_colours[i]);
    }
  }
  const geometry::Cloud& older = stride > 1 ? sparse : split.older;
  const std::vector<Rgb>& colours = stride > 1 ? sparse_colours : split.older_colours;
  std::size_t same = 0;  // the first point (or colour) that differs from what is shown
  const std::size_t n = std::min(shown_.size(), older.size());
  while (same < n && shown_[same] == older[same] && shown_colours_[same] == colours[same]) ++same;
  kept_ = same;
  layer_.set_points_from(same, older, colours, {});
  shown_.resize(same);
  shown_.insert(shown_.end(), older.begin() + static_cast<std::ptrdiff_t>(same), older.end());
  shown_colours_.resize(same);
  shown_colours_.insert(shown_colours_.end(), colours.begin() + static_cast<std::ptrdiff_t>(same),
                        colours.end());
  return split;
}

void ContactLayer::clear() {
  layer_.set_points({}, {}, {});
  shown_.clear();
  shown_colours_.clear();
  kept_ = 0;
}

}  // namespace haptoscope::widgets
