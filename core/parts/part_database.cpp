#include "core/parts/part_database.hpp"

#include <map>
#include <memory>

namespace haptoscope::parts {
namespace {

// The sparse points' normals from their object's coarse cloud (each sparse point is one of its
// coarse points), rotated into the part frame; zero where the object has no normals.
std::vector<Eigen::Vector3d> sparse_normals(const database::DatabaseObject& object,
                                            const geometry::KdTree& coarse_tree,
                                            const geometry::Pose& T_object_part,
                                            const geometry::Cloud& sparse) {
  std::vector<Eigen::Vector3d> out(sparse.size(), Eigen::Vector3d::Zero());
  if (object.model.coarse_normals.size() != object.model.coarse_points.size() ||
      object.model.coarse_points.empty())
    return out;
  const Eigen::Matrix3d R_part_object = T_object_part.linear().transpose();
  for (std::size_t i = 0; i < sparse.size(); ++i) {
    const geometry::Neighbour nn = coarse_tree.nearest(T_object_part * sparse[i]);
    if (nn.index >= 0)
      out[i] = R_part_object * object.model.coarse_normals[static_cast<std::size_t>(nn.index)];
  }
  return out;
}

}  // namespace

Result<PartDatabase> make_part_database(const database::Database& objects,
                                        std::vector<database::PartRecord> records) {
  PartDatabase out;
  out.of_object.resize(objects.objects.size());
  std::vector<features::Fpfh> all_features;
  std::vector<features::FeatureRef> refs;
  geometry::DistanceFieldParams field = objects.info.params.distance_field;
  std::map<std::size_t, std::unique_ptr<geometry::KdTree>> coarse_trees;  // per object, built once
  for (database::PartRecord& r : records) {
    const std::optional<std::size_t> object = objects.find(r.object_name);
    if (!object)
      return make_error(objects.info.path, "part " + r.object_name + "#" + std::to_string(r.part_index),
                        "its object is not in the database");
    const int index = static_cast<int>(out.info.size());
    PartInfo info;
    info.object = static_cast<int>(*object);
    info.part_index = r.part_index;
    info.name = r.object_name + "#" + std::to_string(r.part_index);
    info.T_object_part = r.T_object_part;
    info.edge_points = r.edge_points;
    database::DatabaseObject part;
    part.info.name = info.name;
    part.info.fine_count = r.dense_points.size();
    part.info.coarse_count = r.sparse_points.size();
    part.info.feature_count = r.features.size();
    part.model.fine_points = std::move(r.dense_points);
    part.model.coarse_points = std::move(r.sparse_points);
    auto& tree = coarse_trees[*object];
    if (!tree) tree = std::make_unique<geometry::KdTree>(objects.objects[*object].model.coarse_points);
    part.model.coarse_normals =
        sparse_normals(objects.objects[*object], *tree, r.T_object_part, part.model.coarse_points);
    part.model.features = std::move(r.features);
    part.fine_tree = geometry::KdTree(part.model.fine_points);
    // The stored field (parts format 2); records made in memory get one built here.
    part.model.distance_field = r.distance_field.empty() ? geometry::DistanceField(part.fine_tree, field)
                                                         : std::move(r.distance_field);
    for (std::size_t i = 0; i < part.model.features.size(); ++i) {
      all_features.push_back(part.model.features[i]);
      refs.push_back({index, static_cast<int>(i)});
    }
    out.of_object[*object].push_back(index);
    out.parts.info.objects.push_back(part.info);
    out.parts.objects.push_back(std::move(part));
    out.info.push_back(std::move(info));
  }
  out.parts.info.path = objects.info.path;
  out.parts.info.params = objects.info.params;
  out.parts.feature_index = features::FeatureIndex(std::move(all_features), std::move(refs));
  return out;
}

Result<PartDatabase> load_part_database(const database::Database& objects, const std::string& path) {
  auto records = database::read_parts(path);
  if (!records) return records.error();
  if (records->empty())
    return make_error(
        path, "parts",
        "the database has no parts; build them with haptoscope db build ... --out " + path + " --parts");
  return make_part_database(objects, std::move(*records));
}

}  // namespace haptoscope::parts
