#include "core/mapping/session_mapper.hpp"

#include <algorithm>
#include <chrono>
#include <type_traits>

#include "core/mapping/contact_normals.hpp"
#include "core/mapping/step_contacts.hpp"

namespace haptoscope::mapping {
namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// §9.1.2: the FPFH of every Tactile Image of the step from its own points (the pad normal), fused into
// the cumulative points they went into by Eq 9.1. Returns the features per sample (zero on the border).
std::vector<features::Fpfh> fuse_image_features(const ContactSamples& samples,
                                                const std::vector<int>& point_index,
                                                const MappingParams& params,
                                                features::TactileFeatureFusion& fusion) {
  features::Fpfh zero;
  zero.fill(0.0f);
  std::vector<features::Fpfh> per_sample(samples.points.size(), zero);
  for (std::size_t begin = 0; begin < samples.points.size();) {
    std::size_t end = begin;
    while (end < samples.points.size() && samples.image[end] == samples.image[begin]) ++end;
    const auto range = [&](const auto& v) {
      using V = std::decay_t<decltype(v)>;
      return V(v.begin() + static_cast<std::ptrdiff_t>(begin), v.begin() + static_cast<std::ptrdiff_t>(end));
    };
    const geometry::Cloud points = range(samples.points);
    const std::vector<Eigen::Vector3d> normals =
        features::image_normals(points, range(samples.normals), params.tactile_image_normal_radius);
    const std::vector<features::Fpfh> f = features::image_features(points, normals, params.feature_radius);
    const std::vector<std::uint8_t> border = range(samples.image_border);
    fusion.add_image(range(point_index), f, border);  // Eq 9.1
    for (std::size_t k = 0; k < f.size(); ++k)
      if (border[k] == 0) per_sample[begin + k] = f[k];
    begin = end;
  }
  return per_sample;
}

}  // namespace

SessionMapper::SessionMapper(std::vector<session::SensorLayout> sensors, const MappingParams& params)
    : sensors_(std::move(sensors)), params_(params), contacts_(params.voxel_leaf), free_space_(params) {}

StepMaps SessionMapper::add(const session::Step& step) {
  StepMaps out;
  out.step = step.index;
  out.valid = step.valid;
  ++steps_;

  auto t0 = Clock::now();
  if (step.valid) {
    const ContactSamples samples = step_contact_samples(step, sensors_, params_);
    out.new_contact_points = static_cast<int>(samples.points.size());
    // Eq 3.3 fusion into PC_cum,t
    std::vector<int> point_index;
    out.new_voxels = contacts_.add(samples.points, step.index, samples.normals, samples.border, &point_index);
    if (params_.tactile_image_features) {
      tactile_features_.resize(contacts_.size());
      out.step_features = fuse_image_features(samples, point_index, params_, tactile_features_);
    }
  }
  out.fusion_ms = ms_since(t0);

  t0 = Clock::now();
  if (step.valid || params_.free_space_from_invalid_steps) {
    // Every touch is evidence of a surface, so all pads' contacts are occupied (underwater: the
    // pads not used for contact still keep their cells from being marked free).
    const geometry::Cloud touches = step_contact_points(step, sensors_, params_, /*contact_only=*/false);
    out.free_update = free_space_.update(touches, step.free_space);
  }
  out.octomap_ms = ms_since(t0);

  t0 = Clock::now();
  out.box = free_space_.box(contacts_.cloud());  // Eq 3.4
  out.free_space_cloud = free_space_.free_space_cloud(out.box);
  out.free_cloud_ms = ms_since(t0);

  out.cumulative_cloud = contacts_.cloud();
  out.acquired_step = contacts_.acquired_step();
  out.cumulative_normals = contacts_.normals();
  out.cumulative_boundary = contacts_.boundary();
  if (params_.tactile_image_features) {
    tactile_features_.resize(contacts_.size());
    out.cumulative_features = tactile_features_.features();
  }
  return out;
}

std::vector<StepMaps> map_session(const session::Session& session, const MappingParams& params,
                                  int last_step) {
  SessionMapper mapper(session.sensors, params);
  const std::size_t n = last_step < 0
                            ? session.steps.size()
                            : std::min(session.steps.size(), static_cast<std::size_t>(last_step) + 1);
  std::vector<StepMaps> out;
  out.reserve(n);
  for (std::size_t t = 0; t < n; ++t) out.push_back(mapper.add(session.steps[t]));
  return out;
}

}  // namespace haptoscope::mapping
