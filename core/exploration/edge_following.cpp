#include "core/exploration/edge_following.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include <Eigen/Eigenvalues>

#include "core/sensor/edge_periphery.hpp"
#include "core/sim/grasp.hpp"
#include "core/sim/pad_motion.hpp"

namespace haptoscope::exploration {

namespace {

using geometry::Pose;
using geometry::Vec3;

Vec3 random_unit_vector(Rng& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  for (;;) {
    const Vec3 v(n(rng), n(rng), n(rng));
    if (v.norm() > 1e-9) return v.normalized();
  }
}

Vec3 centroid_of(const geometry::Cloud& cloud, const Vec3& fallback) {
  if (cloud.empty()) return fallback;
  Vec3 c = Vec3::Zero();
  for (const Vec3& p : cloud) c += p;
  return c / static_cast<double>(cloud.size());
}

// Pad orientation with normal `z` (towards the object) and its long axis x as close as possible to
// `x_hint` (projected into the pad plane; a deterministic x when the hint is along z).
Eigen::Matrix3d pad_frame(const Vec3& z, const Vec3& x_hint) {
  const Vec3 zn = z.normalized();
  Vec3 x = x_hint - x_hint.dot(zn) * zn;
  if (x.norm() < 1e-6) return geometry::frame_with_z_axis(zn);
  x.normalize();
  Eigen::Matrix3d R;
  R.col(0) = x;
  R.col(1) = zn.cross(x);
  R.col(2) = zn;
  return R;
}

// The pad turned so that its normal is the normal of the plane through its contact heights (pad
// frame points (x_j, y_j, h_j), h_j = (1 - c_j) z_max), about the centroid of the contact; nullopt when
// fewer than 6 sensels touch or they lie on a line (no plane), or the pad is already aligned.
std::optional<Pose> aligned_to_contact(const sensor::SensorLayout& layout, const Pose& pad,
                                       const sim::RayCaster& object) {
  const std::vector<double> c = sim::pad_compressions(layout, pad, object);
  std::vector<Vec3> pts;
  for (std::size_t j = 0; j < c.size(); ++j)
    if (c[j] > 0.05 && c[j] < 1.0)
      pts.emplace_back(layout.sensel_xy[j].x(), layout.sensel_xy[j].y(),
                       (1.0 - c[j]) * layout.foam_thickness);
  if (pts.size() < 6) return std::nullopt;
  Vec3 mean = Vec3::Zero();
  for (const Vec3& p : pts) mean += p;
  mean /= static_cast<double>(pts.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const Vec3& p : pts) scatter += (p - mean) * (p - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(scatter / static_cast<double>(pts.size()));
  const double pitch = std::min(layout.pitch_row, layout.pitch_col);
  if (eig.eigenvalues()(1) < pitch * pitch) return std::nullopt;  // a line of contact: no plane
  Vec3 n = eig.eigenvectors().col(0);
  if (n.z() < 0.0) n = -n;
  if (n.z() > std::cos(0.5 * std::numbers::pi / 180.0)) return std::nullopt;  // within 0.5 deg
  const Eigen::Matrix3d turn = Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), n).toRotationMatrix();
  const Vec3 pivot = pad * mean;
  Pose out = Pose::Identity();
  out.linear() = pad.linear() * turn;
  // Keep the contact centroid where it was in the pad plane: origin = pivot - R_new * mean.
  out.translation() = pivot - out.linear() * mean;
  return out;
}

}  // namespace

EdgeFollower::EdgeFollower(const sensor::SensorLayout& layout, EdgeFollowingParams params)
    : layout_(layout), params_(params), edges_(params.edges) {}

namespace {

// Mean and principal direction of a world point set (nullopt below 3 points).
std::optional<std::pair<Vec3, Vec3>> principal_line(const geometry::Cloud& points) {
  if (points.size() < 3) return std::nullopt;
  Vec3 mean = Vec3::Zero();
  for (const Vec3& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const Vec3& p : points) scatter += (p - mean) * (p - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(scatter);
  return std::pair{mean, Vec3(eig.eigenvectors().col(2).normalized())};
}

}  // namespace

std::vector<int> EdgeFollower::observe(const sensor::TactileImage& image, int step) {
  sensor::SensorModelParams model;
  model.contact_threshold = params_.detection.contact_threshold;
  const std::vector<double> c =
      sensor::compression_image(image, layout_, params_.detection.contact_threshold);
  const std::vector<sensor::TactileEdge2d> all = sensor::detect_edges(c, layout_, params_.detection);
  std::vector<sensor::TactileEdge2d> kept =
      sensor::drop_contact_peripheries(all, c, layout_, params_.edge_max_rise);
  periphery_.reset();
  if (params_.end_approach && kept.empty() && !all.empty()) {
    // Every edge was a periphery: remember the longest one's line for an end approach.
    const auto world = sensor::edges_to_world(all, image, layout_, model);
    const sensor::TactileEdge3d* longest = nullptr;
    for (const auto& e : world)
      if (longest == nullptr || e.points.size() > longest->points.size()) longest = &e;
    if (longest != nullptr)
      if (auto line = principal_line(longest->points)) periphery_ = Periphery{line->first, line->second};
  }
  return edges_.add(sensor::edges_to_world(kept, image, layout_, model), step);
}

namespace {

// The pad pose that approaches `target` along -`along` (from outside), its long axis along `across`.
Pose end_approach_start(const Vec3& target, const Vec3& along, const Vec3& across, double distance) {
  Pose start = Pose::Identity();
  start.linear() = pad_frame(-along, across);
  start.translation() = target + along * distance;
  return start;
}

}  // namespace

std::optional<EdgeFollower::Target> EdgeFollower::closest_unexplored(const Vec3& sensor_position) const {
  std::optional<Target> best;
  double best_distance = std::numeric_limits<double>::infinity();
  // The edge being followed has priority (§8.4); otherwise every cumulative edge competes.
  for (int pass = 0; pass < 2 && !best; ++pass) {
    for (const mapping::CumulativeEdge& e : edges_.edges()) {
      if (pass == 0 && e.id != edges_.resolve(current_edge_)) continue;
      for (std::size_t k = 0; k < e.end_points.size(); ++k) {
        if (e.end_points[k].explored) continue;
        const double d = (e.end_points[k].position - sensor_position).norm();
        if (d < best_distance) {
          best_distance = d;
          best = Target{e.id, k};
        }
      }
    }
  }
  return best;
}

EdgeFollowingMove EdgeFollower::press_or_jitter(const sim::RayCaster& object, const Pose& start,
                                                const std::string& action) const {
  const double travel = 3.0 * params_.back_off;
  const int sensels = layout_.rows * layout_.cols;
  EdgeFollowingMove best;
  best.action = action + "-missed";
  best.T_world_pad = start;
  int best_contacts = 0;
  auto try_pose = [&](const Pose& from) {
    const auto press = sim::press_pad(layout_, from, object, travel, params_.target_compression);
    if (!press) return;
    const int contacts = sim::pad_contact_sensels(layout_, press->T_world_pad, object);
    if (contacts > best_contacts) {
      best_contacts = contacts;
      best.T_world_pad = press->T_world_pad;
      best.touched = true;
    }
  };
  try_pose(start);
  if (best.touched) best.action = action;
  // Maximise the contact area (§8.4, the low-level controller's part of Jitter): turn the pad onto the
  // plane of its contact and press again, a few times.
  for (int k = 0; k < params_.align_iterations && best.touched; ++k) {
    const auto aligned = aligned_to_contact(layout_, best.T_world_pad, object);
    if (!aligned) break;
    Pose from = *aligned;
    from.translation() -= from.linear().col(2) * params_.back_off;
    const int before = best_contacts;
    try_pose(from);
    if (best_contacts <= before) break;
  }
  if (best_contacts >= params_.jitter_below * sensels) return best;
  // Jitter (§8.4): back off, rotate about the pad's in-plane axes (about the point the pad centre
  // faces), approach again; the pose with the most contact sensels wins.
  const bool touched_before = best.touched;
  const Vec3 pivot = start * Vec3(0, 0, params_.back_off);
  for (int axis = 0; axis < 2; ++axis) {
    for (int k = -params_.jitter_increments; k <= params_.jitter_increments; ++k) {
      if (k == 0) continue;
      const double angle = params_.jitter_max * k / params_.jitter_increments;
      const Eigen::Matrix3d R =
          Eigen::AngleAxisd(angle, start.linear().col(axis)).toRotationMatrix() * start.linear();
      Pose from = Pose::Identity();
      from.linear() = R;
      from.translation() = pivot - R.col(2) * params_.back_off;
      try_pose(from);
    }
  }
  if (best.touched && (!touched_before || best.T_world_pad.linear() != start.linear()))
    best.action = action + "+jitter";
  return best;
}

EdgeFollowingMove EdgeFollower::approach(const sim::RayCaster& object, const Vec3& centroid,
                                         const Vec3& direction, const std::string& action) const {
  // Start 2 s_objmax out along `direction`, contact plane facing the centroid, then straight in.
  const Vec3 u = direction.normalized();
  Pose start = Pose::Identity();
  start.linear() = geometry::frame_with_z_axis(-u);
  start.translation() = centroid + u * 2.0 * params_.s_objmax;
  const auto press =
      sim::press_pad(layout_, start, object, 4.0 * params_.s_objmax, params_.target_compression);
  EdgeFollowingMove move;
  move.action = action + "-missed";
  move.T_world_pad = start;
  if (!press) return move;
  // Jitter from a back-off distance at the touching pose.
  Pose touch = press->T_world_pad;
  touch.translation() -= touch.linear().col(2) * params_.back_off;
  return press_or_jitter(object, touch, action);
}

EdgeFollowingMove EdgeFollower::next(const sim::RayCaster& object, const geometry::Cloud& believed_cloud,
                                     const Vec3& approximate_centroid,
                                     const std::optional<ExplorationRequest>& request, Rng& rng) {
  const Vec3 centroid = centroid_of(believed_cloud, approximate_centroid);
  EdgeFollowingMove move;
  if (request && request->kind == ExplorationRequest::Kind::go_to_point) {
    // A new region (§8.5): along the line from the point to the centroid, facing the centroid.
    Vec3 u = request->point - centroid;
    if (u.norm() < 1e-9) u = random_unit_vector(rng);
    current_edge_ = -1;
    move = approach(object, centroid, u, "go-to-point");
  } else {
    if (request && request->kind == ExplorationRequest::Kind::explore_region) current_edge_ = request->region;
    const Vec3 sensor_position = last_pad_ ? last_pad_->translation() : centroid;
    const std::optional<Target> target = last_pad_ ? closest_unexplored(sensor_position) : std::nullopt;
    if (target) {
      // Follow (§8.4): the pad centre goes past the end point along its direction, the pad's long
      // axis along the edge, approached along the pad normal from the back-off distance.
      edges_.mark_explored(target->edge, target->end);
      current_edge_ = target->edge;
      const mapping::CumulativeEndPoint& end = edges_.find(target->edge)->end_points[target->end];
      const Vec3 normal = last_pad_->linear().col(2);
      Pose start = Pose::Identity();
      start.linear() = pad_frame(normal, end.direction);
      start.translation() = end.position + end.direction * params_.follow_advance - normal * params_.back_off;
      move = press_or_jitter(object, start, "follow-edge");
      move.followed_edge = target->edge;
    } else if (last_pad_ && periphery_) {
      // End approach (EdgeFollowingParams::end_approach): along the peripheries' straight direction
      // from outside the object, aiming end_inset inside the periphery, the pad's long axis across it.
      const Vec3 normal = last_pad_->linear().col(2);  // into the object
      const Vec3 along = end_sign_ * periphery_->direction;
      end_sign_ = -end_sign_;
      const Vec3 aim = periphery_->point + normal * params_.end_inset;
      const Pose start = end_approach_start(aim, along, normal, 2.0 * params_.s_objmax);
      const auto press =
          sim::press_pad(layout_, start, object, 4.0 * params_.s_objmax, params_.target_compression);
      if (press) {
        Pose touch = press->T_world_pad;
        touch.translation() -= touch.linear().col(2) * params_.back_off;
        move = press_or_jitter(object, touch, "end-approach");
      }
      current_edge_ = -1;
    }
    if (!move.touched && !target && last_pad_) {
      // Slide-Along-Surface (§8.5): back off along (sensor centre - centroid), translate in a random
      // direction of the pad plane, approach along the pad normal.
      const Pose& pad = *last_pad_;
      std::uniform_real_distribution<double> angle(-std::numbers::pi, std::numbers::pi);
      const double a = angle(rng);
      const Vec3 slide = pad.linear() * Vec3(std::cos(a), std::sin(a), 0.0);
      Vec3 away = pad.translation() - centroid;
      away = away.norm() > 1e-9 ? away.normalized() : Vec3(-pad.linear().col(2));
      Pose start = pad;
      start.translation() += away * params_.back_off + slide * params_.slide_distance;
      // Approach from back_off in front of the surface along the pad normal.
      const double along = (start.translation() - pad.translation()).dot(pad.linear().col(2));
      start.translation() -= pad.linear().col(2) * (params_.back_off + along);
      move = press_or_jitter(object, start, "slide");
      current_edge_ = -1;
    }
  }
  // No contact yet, or the move lost it: approach from random directions through the centroid (§8.5).
  for (int attempt = 0; !move.touched && attempt < params_.approach_attempts; ++attempt)
    move = approach(object, centroid, random_unit_vector(rng), "approach");
  if (move.touched) last_pad_ = move.T_world_pad;
  return move;
}

}  // namespace haptoscope::exploration
