#include "core/database/reachability.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "core/geometry/kd_tree.hpp"

namespace haptoscope::database {

std::vector<Eigen::Vector3d> viewpoint_directions(int count) {
  // R2 sequence (Roberts): alpha = (1/g, 1/g^2) with g the plastic number.
  constexpr double g = 1.32471795724474602596;
  constexpr double a1 = 1.0 / g, a2 = 1.0 / (g * g);
  std::vector<Eigen::Vector3d> out;
  out.reserve(static_cast<std::size_t>(std::max(count, 0)));
  for (int i = 0; i < count; ++i) {
    const double u = std::fmod(0.5 + a1 * static_cast<double>(i), 1.0);
    const double v = std::fmod(0.5 + a2 * static_cast<double>(i), 1.0);
    const double z = 2.0 * u - 1.0, r = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double phi = 2.0 * std::numbers::pi * v;
    out.emplace_back(r * std::cos(phi), r * std::sin(phi), z);
  }
  return out;
}

std::optional<Eigen::Vector3d> Reachability::clear_along(const sim::RayCaster& caster, std::size_t sample,
                                                         const Eigen::Vector3d& d) const {
  // Where points_[sample] + t d leaves the scanner sphere (t > 0; the sample is inside the sphere).
  const Eigen::Vector3d o = points_[sample] - sphere_.centre;
  const double b = o.dot(d), c = o.squaredNorm() - sphere_.distance * sphere_.distance;
  const double disc = b * b - c;
  if (disc < 0.0) return std::nullopt;
  const double t = -b + std::sqrt(disc);
  if (!(t > tolerance_)) return std::nullopt;
  ++rays_;
  if (caster.occluded(points_[sample], d, t, tolerance_)) return std::nullopt;
  return Eigen::Vector3d((o + t * d).normalized());
}

bool Reachability::clear_to(const sim::RayCaster& caster, std::size_t sample, std::size_t v) const {
  const Eigen::Vector3d to = sphere_.centre + directions_[v] * sphere_.distance - points_[sample];
  const double t = to.norm();
  if (!(t > tolerance_)) return false;
  ++rays_;
  return !caster.occluded(points_[sample], to / t, t, tolerance_);
}

Reachability::Reachability(const sim::RayCaster& caster, const std::vector<sim::SurfaceSample>& samples,
                           const ScanSphere& sphere, int viewpoints, int coarse_viewpoints,
                           int local_viewpoints, double tolerance, double grow_radius)
    : directions_(viewpoint_directions(viewpoints)), sphere_(sphere), tolerance_(tolerance) {
  points_.reserve(samples.size());
  normals_.reserve(samples.size());
  for (const auto& s : samples) {
    points_.push_back(s.point);
    normals_.push_back(s.normal);
  }
  reachable_.assign(samples.size(), 0);
  witness_.assign(samples.size(), Eigen::Vector3d::Zero());
  const std::size_t coarse =
      std::min(directions_.size(), static_cast<std::size_t>(std::max(coarse_viewpoints, 0)));
  const auto mark = [&](std::size_t i, const Eigen::Vector3d& u) {
    reachable_[i] = 1;
    witness_[i] = u;
    ++reachable_count_;
  };
  // Tier 1: +-normal and the coarse viewpoints.
  std::vector<std::size_t> queue;
  for (std::size_t i = 0; i < points_.size(); ++i) {
    std::optional<Eigen::Vector3d> seen;
    if (normals_[i].allFinite() && normals_[i].norm() > 0.5) {
      seen = clear_along(caster, i, normals_[i]);
      if (!seen) seen = clear_along(caster, i, -normals_[i]);
    }
    for (std::size_t v = 0; !seen && v < coarse; ++v)
      if (clear_to(caster, i, v)) seen = directions_[v];
    if (seen) {
      mark(i, *seen);
      queue.push_back(i);
    }
  }
  if (coarse >= directions_.size() || reachable_count_ == points_.size()) return;
  // Tier 2: the remaining viewpoints for the unseen samples next to reachable ones, growing outwards
  // from the reachable region (FIFO in sample order: deterministic; the final set does not depend on
  // the order, since a sample is tested exactly when it lies near some reachable sample).
  const geometry::KdTree tree(points_);
  // The `local` viewpoints nearest to each viewpoint (by angle; ties by index), built on first use.
  const std::size_t local =
      std::min(directions_.size(), static_cast<std::size_t>(std::max(local_viewpoints, 1)));
  std::vector<std::vector<std::uint32_t>> around(directions_.size());
  const auto nearest_viewpoint = [&](const Eigen::Vector3d& u) {
    std::size_t best = 0;
    double best_dot = -2.0;
    for (std::size_t v = 0; v < directions_.size(); ++v) {
      const double d = directions_[v].dot(u);
      if (d > best_dot) {
        best_dot = d;
        best = v;
      }
    }
    return best;
  };
  const auto neighbourhood = [&](std::size_t v) -> const std::vector<std::uint32_t>& {
    std::vector<std::uint32_t>& list = around[v];
    if (!list.empty()) return list;
    std::vector<std::pair<double, std::uint32_t>> by_angle;
    by_angle.reserve(directions_.size());
    for (std::size_t w = 0; w < directions_.size(); ++w)
      by_angle.emplace_back(-directions_[v].dot(directions_[w]), static_cast<std::uint32_t>(w));
    std::partial_sort(by_angle.begin(), by_angle.begin() + static_cast<std::ptrdiff_t>(local),
                      by_angle.end());
    for (std::size_t i = 0; i < local; ++i) list.push_back(by_angle[i].second);
    return list;
  };
  std::vector<std::uint8_t> tested(points_.size(), 0), tried(directions_.size(), 0);
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const std::size_t j = queue[head];
    std::optional<std::size_t> centre_view;
    for (const geometry::Neighbour& n : tree.within_radius(points_[j], grow_radius)) {
      const auto k = static_cast<std::size_t>(n.index);
      if (reachable_[k] != 0 || tested[k] != 0) continue;
      // Along the surface, not across a wall: the step from j to k lies within ~45 degrees of j's
      // tangent plane and at most grow_radius / 8 (0.5 mm) off it. The other side of a thin wall or a
      // doubled wall (an inner shell 1-2 mm under the visible one) lies right behind j: testing those
      // samples against every viewpoint would only confirm that they are hidden. Surface curving
      // away is still followed in short steps (a 2 mm step on a 5 mm radius leaves the plane by 0.4 mm).
      const Eigen::Vector3d step = points_[k] - points_[j];
      const double off_plane = std::abs(normals_[j].dot(step));
      if (off_plane > 0.7 * step.norm() || off_plane > grow_radius / 8.0) continue;
      tested[k] = 1;
      // The viewpoints around the one that sees j first (neighbours see out in similar directions),
      // then all the others.
      if (!centre_view) centre_view = nearest_viewpoint(witness_[j]);
      std::optional<std::size_t> seen;
      const std::vector<std::uint32_t>& first = neighbourhood(*centre_view);
      for (std::uint32_t v : first) {
        tried[v] = 1;
        if (!seen && v >= coarse && clear_to(caster, k, v)) seen = v;
      }
      for (std::size_t v = coarse; !seen && v < directions_.size(); ++v)
        if (tried[v] == 0 && clear_to(caster, k, v)) seen = v;
      for (std::uint32_t v : first) tried[v] = 0;
      if (seen) {
        mark(k, directions_[*seen]);
        queue.push_back(k);
      }
    }
  }
}

double Reachability::share() const {
  return reachable_.empty() ? 0.0
                            : static_cast<double>(reachable_count_) / static_cast<double>(reachable_.size());
}

Eigen::Vector3d Reachability::sight_direction(const sim::RayCaster& caster, std::size_t sample, int tries,
                                              Rng& rng) const {
  Eigen::Vector3d best = witness_[sample];
  if (directions_.empty() || tries <= 0) return best;
  const Eigen::Vector3d p = points_[sample], n = normals_[sample];
  const auto facing = [&](const Eigen::Vector3d& u) {
    const Eigen::Vector3d to = sphere_.centre + u * sphere_.distance - p;
    return std::abs(n.dot(to.normalized()));
  };
  double best_facing = facing(best);
  std::uniform_int_distribution<std::size_t> pick(0, directions_.size() - 1);
  const std::size_t start = pick(rng);
  // A stride coprime to nothing in particular: the sequence is spread, any contiguous run is too.
  const auto count = std::min(static_cast<std::size_t>(tries), directions_.size());
  for (std::size_t k = 0; k < count; ++k) {
    const std::size_t v = (start + k) % directions_.size();
    const double f = facing(directions_[v]);
    if (f <= best_facing) continue;  // cheap test first: only better-facing views need a ray
    if (clear_to(caster, sample, v)) {
      best = directions_[v];
      best_facing = f;
    }
  }
  return best;
}

}  // namespace haptoscope::database
