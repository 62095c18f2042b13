// Thesis §4.1 feature study: regions of the nine primitives, dense surface samples, four descriptors
// per region, distance matrices.
#include "core/features/feature_study.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>

#include "core/common/rng.hpp"
#include "core/features/fpfh.hpp"

namespace haptoscope::features {

namespace {

constexpr std::uint64_t kSamplingPurpose = 0x4653'7475'6479ull;  // "FStudy"
constexpr double kShapeTolerance = 0.02;                         // relative, for "cube" and "cylinder"

struct Box {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Vector3d extent = Eigen::Vector3d::Zero();
};

Box bounding_box(const SurfaceMesh& mesh) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (const Eigen::Vector3d& v : mesh.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  if (mesh.vertices.empty()) return {};
  return {0.5 * (lo + hi), hi - lo};
}

std::string centimetres(double metres) {
  char text[32];
  std::snprintf(text, sizeof text, "%gcm", std::round(metres * 1000.0) / 10.0);
  return text;
}

bool close(double a, double b) {
  return std::abs(a - b) <= kShapeTolerance * std::max(std::abs(a), std::abs(b));
}

StudyRegion region(std::size_t object, RegionKind kind, double size, std::string name) {
  StudyRegion r;
  r.name = std::move(name);
  r.object = object;
  r.kind = kind;
  r.size = size;
  return r;
}

void add_anchor(StudyRegion& r, const Eigen::Vector3d& centre, const Eigen::Vector3d& offset,
                const Eigen::Vector3d& outward) {
  r.anchors.push_back(centre + offset);
  r.outward.push_back(outward.normalized());
}

std::vector<StudyRegion> cube_regions(std::size_t index, const Box& box, std::size_t n) {
  const double s = box.extent.mean(), h = 0.5 * s;
  const std::string prefix = "cube " + centimetres(s);
  StudyRegion face = region(index, RegionKind::cube_face, s, prefix + " face");
  StudyRegion edge = region(index, RegionKind::cube_edge, s, prefix + " edge");
  StudyRegion vertex = region(index, RegionKind::cube_vertex, s, prefix + " vertex");
  // Fixed orders that spread the anchors over different faces, edges and corners.
  const Eigen::Vector3d faces[] = {{0, 0, 1}, {0, 0, -1}, {1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}};
  const Eigen::Vector3d edges[] = {{1, 0, 1},  {-1, 0, -1}, {0, 1, 1},  {0, -1, -1}, {1, 1, 0},  {-1, -1, 0},
                                   {-1, 0, 1}, {1, 0, -1},  {0, -1, 1}, {0, 1, -1},  {-1, 1, 0}, {1, -1, 0}};
  const Eigen::Vector3d corners[] = {{1, 1, 1},  {-1, -1, -1}, {-1, 1, 1},  {1, -1, -1},
                                     {1, -1, 1}, {-1, 1, -1},  {-1, -1, 1}, {1, 1, -1}};
  for (std::size_t k = 0; k < std::min<std::size_t>(n, 6); ++k)
    add_anchor(face, box.centre, h * faces[k], faces[k]);
  for (std::size_t k = 0; k < std::min<std::size_t>(n, 12); ++k)
    add_anchor(edge, box.centre, h * edges[k], edges[k]);
  for (std::size_t k = 0; k < std::min<std::size_t>(n, 8); ++k)
    add_anchor(vertex, box.centre, h * corners[k], corners[k]);
  return {face, edge, vertex};
}

std::vector<StudyRegion> cylinder_regions(std::size_t index, const Box& box, std::size_t n) {
  const double r = 0.25 * (box.extent.x() + box.extent.y()), h = 0.5 * box.extent.z();
  const std::string prefix = "cyl r" + centimetres(r);
  StudyRegion curved = region(index, RegionKind::cylinder_curved, r, prefix + " curved");
  StudyRegion planar = region(index, RegionKind::cylinder_planar, r, prefix + " planar");
  StudyRegion edge = region(index, RegionKind::cylinder_edge, r, prefix + " edge");
  for (std::size_t k = 0; k < n; ++k) {
    const double a = 0.3 + 2.0 * std::numbers::pi * static_cast<double>(k) / static_cast<double>(n);
    const Eigen::Vector3d radial(std::cos(a), std::sin(a), 0.0);
    const double side = k % 2 == 0 ? 1.0 : -1.0;  // alternate top and bottom
    const Eigen::Vector3d axial(0.0, 0.0, side);
    add_anchor(curved, box.centre, r * radial, radial);
    // Face centres first, then points a quarter radius off centre (still away from the rim).
    add_anchor(planar, box.centre, h * axial + (k < 2 ? 0.0 : 0.25 * r) * radial, axial);
    add_anchor(edge, box.centre, r * radial + h * axial, radial + axial);
  }
  return {curved, planar, edge};
}

std::vector<StudyRegion> sphere_regions(std::size_t index, const Box& box, std::size_t n) {
  const double r = 0.5 * box.extent.mean();
  StudyRegion surface = region(index, RegionKind::sphere, r, "sphere r" + centimetres(r));
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  for (std::size_t k = 0; k < n; ++k) {  // Fibonacci directions, away from the mesh's poles
    const double z = 0.8 - 1.6 * (static_cast<double>(k) + 0.5) / static_cast<double>(n);
    const double rho = std::sqrt(1.0 - z * z), a = 0.5 + golden * static_cast<double>(k);
    const Eigen::Vector3d d(rho * std::cos(a), rho * std::sin(a), z);
    add_anchor(surface, box.centre, r * d, d);
  }
  return {surface};
}

struct Samples {
  geometry::Cloud points;
  geometry::Cloud outward;  // triangle normals as wound
};

// Area-weighted uniform samples, `count` of them, from a seeded stream.
Samples sample_surface(const SurfaceMesh& mesh, std::size_t count, std::uint64_t seed) {
  Samples s;
  std::vector<double> cumulative;
  cumulative.reserve(mesh.triangles.size());
  double total = 0.0;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3d& a = mesh.vertices[static_cast<std::size_t>(t.x())];
    const Eigen::Vector3d& b = mesh.vertices[static_cast<std::size_t>(t.y())];
    const Eigen::Vector3d& c = mesh.vertices[static_cast<std::size_t>(t.z())];
    total += 0.5 * (b - a).cross(c - a).norm();
    cumulative.push_back(total);
  }
  if (total <= 0.0) return s;
  Rng rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  s.points.reserve(count);
  s.outward.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    const double pick = u(rng) * total;
    const auto it = std::upper_bound(cumulative.begin(), cumulative.end(), pick);
    const std::size_t ti =
        std::min<std::size_t>(static_cast<std::size_t>(it - cumulative.begin()), mesh.triangles.size() - 1);
    const Eigen::Vector3i& t = mesh.triangles[ti];
    const Eigen::Vector3d& a = mesh.vertices[static_cast<std::size_t>(t.x())];
    const Eigen::Vector3d& b = mesh.vertices[static_cast<std::size_t>(t.y())];
    const Eigen::Vector3d& c = mesh.vertices[static_cast<std::size_t>(t.z())];
    const double r1 = std::sqrt(u(rng)), r2 = u(rng);
    s.points.push_back((1.0 - r1) * a + r1 * (1.0 - r2) * b + r1 * r2 * c);
    const Eigen::Vector3d n = (b - a).cross(c - a);
    s.outward.push_back(n.squaredNorm() > 0.0 ? Eigen::Vector3d(n.normalized()) : Eigen::Vector3d::Zero());
  }
  return s;
}

double mean_over_pairs(const std::vector<StudyRegion>& regions, const Eigen::MatrixXd& d,
                       bool (*take)(const StudyRegion&, const StudyRegion&,
                                    const std::vector<StudyRegion>&)) {
  double sum = 0.0;
  int count = 0;
  for (std::size_t i = 0; i < regions.size(); ++i) {
    for (std::size_t j = i + 1; j < regions.size(); ++j) {
      if (!take(regions[i], regions[j], regions) && !take(regions[j], regions[i], regions)) continue;
      sum += d(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j));
      ++count;
    }
  }
  return count == 0 ? std::numeric_limits<double>::quiet_NaN() : sum / count;
}

double largest_sphere(const std::vector<StudyRegion>& regions) {
  double r = 0.0;
  for (const StudyRegion& x : regions)
    if (x.kind == RegionKind::sphere) r = std::max(r, x.size);
  return r;
}

}  // namespace

Result<std::vector<StudyRegion>> study_regions(const StudyObject& object, std::size_t object_index,
                                               const FeatureStudyParams& params) {
  const Box box = bounding_box(object.mesh);
  const Eigen::Vector3d& e = box.extent;
  if (object.mesh.triangles.empty() || !(e.minCoeff() > 0.0))
    return Error{object.name + ": empty or flat mesh"};
  if (params.points_per_region < 1) return Error{"feature study: points_per_region must be >= 1"};
  const auto n = static_cast<std::size_t>(params.points_per_region);
  switch (object.shape) {
    case Primitive::cube:
      if (!close(e.x(), e.y()) || !close(e.y(), e.z()))
        return Error{object.name + ": not a cube (bounding box sides differ by more than 2 %)"};
      return cube_regions(object_index, box, n);
    case Primitive::cylinder:
      if (!close(e.x(), e.y()))
        return Error{object.name + ": not a cylinder along z (x and y extents differ by more than 2 %)"};
      return cylinder_regions(object_index, box, n);
    case Primitive::sphere:
      if (!close(e.x(), e.y()) || !close(e.y(), e.z()))
        return Error{object.name + ": not a sphere (bounding box sides differ by more than 2 %)"};
      return sphere_regions(object_index, box, n);
  }
  return Error{object.name + ": unknown primitive"};
}

Result<FeatureStudyResult> run_feature_study(const std::vector<StudyObject>& objects,
                                             const FeatureStudyParams& params) {
  if (!(params.normal_radius > 0.0) || !(params.feature_radius > 0.0) || !(params.sample_spacing > 0.0))
    return Error{"feature study: normal radius, feature radius and sample spacing must be > 0"};
  FeatureStudyResult result;
  std::vector<std::vector<std::vector<double>>> samples_of(std::size(kAllDescriptors));  // [d][anchor]
  std::vector<std::size_t> region_of;  // per anchor, over all objects
  for (std::size_t oi = 0; oi < objects.size(); ++oi) {
    const StudyObject& object = objects[oi];
    auto regions = study_regions(object, oi, params);
    if (!regions) return regions.error();

    double area = 0.0;
    for (const Eigen::Vector3i& t : object.mesh.triangles) {
      const auto& v = object.mesh.vertices;
      area += 0.5 * (v[static_cast<std::size_t>(t.y())] - v[static_cast<std::size_t>(t.x())])
                        .cross(v[static_cast<std::size_t>(t.z())] - v[static_cast<std::size_t>(t.x())])
                        .norm();
    }
    const auto count =
        static_cast<std::size_t>(std::ceil(area / (params.sample_spacing * params.sample_spacing)));
    if (count > 20'000'000)
      return Error{object.name + ": too many surface samples (sample spacing too small?)"};
    const Samples all = sample_surface(object.mesh, count, derive_seed(params.seed, kSamplingPurpose, oi));

    // Support: the samples within normal_radius + 2 feature_radius of an anchor, then the anchors.
    geometry::Cloud anchors, anchor_outward;
    std::vector<std::size_t> anchor_region;
    for (std::size_t ri = 0; ri < regions->size(); ++ri) {
      const StudyRegion& r = (*regions)[ri];
      for (std::size_t k = 0; k < r.anchors.size(); ++k) {
        anchors.push_back(r.anchors[k]);
        anchor_outward.push_back(r.outward[k]);
        anchor_region.push_back(result.regions.size() + ri);
      }
    }
    const double crop = params.normal_radius + 2.0 * params.feature_radius + params.sample_spacing;
    geometry::Cloud points, viewpoints;
    for (std::size_t i = 0; i < all.points.size(); ++i) {
      bool near = false;
      for (const Eigen::Vector3d& a : anchors)
        near = near || (all.points[i] - a).squaredNorm() <= crop * crop;
      if (!near) continue;
      points.push_back(all.points[i]);
      viewpoints.push_back(all.points[i] + all.outward[i]);  // flip normals to the outward side
    }
    std::vector<int> queries;
    for (std::size_t k = 0; k < anchors.size(); ++k) {
      queries.push_back(static_cast<int>(points.size()));
      points.push_back(anchors[k]);
      viewpoints.push_back(anchors[k] + anchor_outward[k]);
    }
    result.support_points += points.size();

    const std::vector<Eigen::Vector3d> normals =
        estimate_normals(points, params.normal_radius, viewpoints, params.threads);
    for (int q : queries) {
      if (normals[static_cast<std::size_t>(q)].squaredNorm() == 0.0)
        return Error{object.name + ": an anchor has fewer than 3 neighbours within the normal radius"};
    }
    for (std::size_t d = 0; d < std::size(kAllDescriptors); ++d) {
      const auto start = std::chrono::steady_clock::now();
      const std::vector<std::vector<float>> f = compute_descriptor(
          kAllDescriptors[d], points, normals, params.feature_radius, queries, params.threads);
      if (result.descriptors.size() <= d) result.descriptors.push_back({kAllDescriptors[d], {}, {}, {}, 0.0});
      result.descriptors[d].seconds +=
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      for (const std::vector<float>& v : f) samples_of[d].emplace_back(v.begin(), v.end());
    }
    region_of.insert(region_of.end(), anchor_region.begin(), anchor_region.end());
    result.regions.insert(result.regions.end(), regions->begin(), regions->end());
  }

  const std::size_t n_regions = result.regions.size();
  for (std::size_t d = 0; d < result.descriptors.size(); ++d) {
    DescriptorStudy& study = result.descriptors[d];
    const auto size = static_cast<std::size_t>(descriptor_size(study.descriptor));
    study.region_means.assign(n_regions, std::vector<double>(size, 0.0));
    std::vector<int> counts(n_regions, 0);
    for (std::size_t a = 0; a < region_of.size(); ++a) {
      for (std::size_t k = 0; k < size; ++k) study.region_means[region_of[a]][k] += samples_of[d][a][k];
      ++counts[region_of[a]];
    }
    for (std::size_t r = 0; r < n_regions; ++r)
      for (double& x : study.region_means[r]) x /= std::max(1, counts[r]);
    study.region_spread.assign(n_regions, 0.0);
    for (std::size_t a = 0; a < region_of.size(); ++a) {
      double s = 0.0;
      for (std::size_t k = 0; k < size; ++k) {
        const double diff = samples_of[d][a][k] - study.region_means[region_of[a]][k];
        s += diff * diff;
      }
      study.region_spread[region_of[a]] += std::sqrt(s) / std::max(1, counts[region_of[a]]);
    }
    study.distances = distance_matrix(study.region_means);
  }
  return result;
}

Eigen::MatrixXd distance_matrix(const std::vector<std::vector<double>>& vectors) {
  const auto n = static_cast<Eigen::Index>(vectors.size());
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto& a = vectors[static_cast<std::size_t>(i)];
    for (Eigen::Index j = i + 1; j < n; ++j) {
      const auto& b = vectors[static_cast<std::size_t>(j)];
      if (a.size() != b.size())
        throw std::invalid_argument("distance_matrix: vectors of sizes " + std::to_string(a.size()) +
                                    " and " + std::to_string(b.size()));
      double s = 0.0;
      for (std::size_t k = 0; k < a.size(); ++k) s += (a[k] - b[k]) * (a[k] - b[k]);
      d(i, j) = d(j, i) = std::sqrt(s);
    }
  }
  return d;
}

std::size_t nearest_other(const Eigen::MatrixXd& distances, std::size_t i) {
  std::size_t best = i;
  double best_d = std::numeric_limits<double>::infinity();
  for (Eigen::Index j = 0; j < distances.cols(); ++j) {
    if (static_cast<std::size_t>(j) == i) continue;
    const double d = distances(static_cast<Eigen::Index>(i), j);
    if (d < best_d) {
      best_d = d;
      best = static_cast<std::size_t>(j);
    }
  }
  return best;
}

ThesisComparisons thesis_comparisons(const std::vector<StudyRegion>& regions, const DescriptorStudy& study) {
  ThesisComparisons c;
  const double max = study.distances.size() == 0 ? 0.0 : study.distances.maxCoeff();
  const Eigen::MatrixXd d = max > 0.0 ? Eigen::MatrixXd(study.distances / max) : study.distances;
  using R = const StudyRegion&;
  using V = const std::vector<StudyRegion>&;
  c.cylinder_curved_radii = mean_over_pairs(regions, d, [](R a, R b, V) {
    return a.kind == RegionKind::cylinder_curved && b.kind == RegionKind::cylinder_curved;
  });
  c.cylinder_edge_radii = mean_over_pairs(regions, d, [](R a, R b, V) {
    return a.kind == RegionKind::cylinder_edge && b.kind == RegionKind::cylinder_edge;
  });
  c.sphere_radii = mean_over_pairs(
      regions, d, [](R a, R b, V) { return a.kind == RegionKind::sphere && b.kind == RegionKind::sphere; });
  c.large_sphere_vs_plane = mean_over_pairs(regions, d, [](R a, R b, V all) {
    return a.kind == RegionKind::sphere && a.size == largest_sphere(all) &&
           (b.kind == RegionKind::cube_face || b.kind == RegionKind::cylinder_planar);
  });
  c.cylinder_vs_cube_edges = mean_over_pairs(regions, d, [](R a, R b, V) {
    return a.kind == RegionKind::cylinder_edge && b.kind == RegionKind::cube_edge;
  });
  double spread = 0.0;
  for (double s : study.region_spread) spread += s;
  c.within_region = study.region_spread.empty() || max <= 0.0
                        ? std::numeric_limits<double>::quiet_NaN()
                        : spread / static_cast<double>(study.region_spread.size()) / max;
  return c;
}

double matrix_correlation(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  if (a.rows() != b.rows() || a.cols() != b.cols() || a.rows() != a.cols() || a.rows() < 3) return kNaN;
  std::vector<double> x, y;
  for (Eigen::Index i = 0; i < a.rows(); ++i)
    for (Eigen::Index j = i + 1; j < a.cols(); ++j) {
      x.push_back(a(i, j));
      y.push_back(b(i, j));
    }
  const auto n = static_cast<double>(x.size());
  double mx = 0.0, my = 0.0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    mx += x[k] / n;
    my += y[k] / n;
  }
  double sxy = 0.0, sxx = 0.0, syy = 0.0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    sxy += (x[k] - mx) * (y[k] - my);
    sxx += (x[k] - mx) * (x[k] - mx);
    syy += (y[k] - my) * (y[k] - my);
  }
  if (sxx <= 0.0 || syy <= 0.0) return kNaN;
  return sxy /
         std::sqrt(sxx * syy);  // Pearson's r is scale invariant: dividing by the maxima changes nothing
}

}  // namespace haptoscope::features
