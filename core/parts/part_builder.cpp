#include "core/parts/part_builder.hpp"

#include <Eigen/Eigenvalues>

#include "core/geometry/kd_tree.hpp"
#include "core/parts/mesh_edges.hpp"

namespace haptoscope::parts {

geometry::Pose principal_frame(const geometry::Cloud& points) {
  geometry::Pose T = geometry::Pose::Identity();
  if (points.empty()) return T;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : points) cov += (p - mean) * (p - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(cov);
  Eigen::Matrix3d R;  // eigenvalues ascending: columns 2, 1, 0 = largest variance first
  R.col(0) = solver.eigenvectors().col(2);
  R.col(1) = solver.eigenvectors().col(1);
  // Deterministic signs: each of the first two axes points towards the side with more spread.
  for (int k = 0; k < 2; ++k) {
    double third = 0.0;
    for (const auto& p : points) third += std::pow((p - mean).dot(R.col(k)), 3);
    if (third < 0.0) R.col(k) = -R.col(k);
  }
  R.col(2) = R.col(0).cross(R.col(1));
  T.linear() = R;
  T.translation() = mean;
  return T;
}

std::vector<database::PartRecord> build_parts(const std::string& object_name,
                                              const mapping::CumulativeEdges& edges,
                                              const database::ObjectModel& model,
                                              const PartBuildParams& params) {
  std::vector<database::PartRecord> out;
  for (const mapping::CumulativeEdge& edge : edges.edges()) {
    if (static_cast<int>(edge.points.size()) < params.min_edge_points) continue;
    const geometry::KdTree edge_tree(edge.points);
    geometry::Cloud dense, sparse;
    std::vector<Eigen::Vector3d> dense_normals, sparse_normals;
    for (std::size_t i = 0; i < model.fine_points.size(); ++i)
      if (edge_tree.nearest(model.fine_points[i]).distance <= params.surface_distance) {
        dense.push_back(model.fine_points[i]);
        dense_normals.push_back(i < model.fine_normals.size() ? model.fine_normals[i]
                                                              : Eigen::Vector3d::Zero());
      }
    for (std::size_t i = 0; i < model.coarse_points.size(); ++i)
      if (edge_tree.nearest(model.coarse_points[i]).distance <= params.surface_distance) {
        sparse.push_back(model.coarse_points[i]);
        sparse_normals.push_back(i < model.coarse_normals.size() ? model.coarse_normals[i]
                                                                 : Eigen::Vector3d::Zero());
      }
    if (static_cast<int>(sparse.size()) < params.min_sparse_points) continue;
    // FPFH of the sparse points with the dense part cloud (and the sparse points) as support.
    geometry::Cloud support = dense;
    std::vector<Eigen::Vector3d> support_normals = dense_normals;
    std::vector<int> queries;
    for (std::size_t i = 0; i < sparse.size(); ++i) {
      queries.push_back(static_cast<int>(support.size()));
      support.push_back(sparse[i]);
      support_normals.push_back(sparse_normals[i]);
    }
    database::PartRecord part;
    part.object_name = object_name;
    part.part_index = static_cast<int>(out.size());
    part.features = features::compute_fpfh(support, support_normals, params.features.feature_radius, queries,
                                           params.features.threads);
    part.T_object_part = principal_frame(dense);
    const geometry::Pose T_part_object = part.T_object_part.inverse(Eigen::Isometry);
    for (const auto& p : edge.points) part.edge_points.push_back(T_part_object * p);
    for (const auto& p : dense) part.dense_points.push_back(T_part_object * p);
    for (const auto& p : sparse) part.sparse_points.push_back(T_part_object * p);
    out.push_back(std::move(part));
  }
  return out;
}

std::vector<database::PartRecord> build_parts(const std::string& object_name, const sim::Mesh& mesh,
                                              const database::ObjectModel& model,
                                              const PartBuildParams& params) {
  return build_parts(object_name, object_edges(mesh, params), model, params);
}

}  // namespace haptoscope::parts
