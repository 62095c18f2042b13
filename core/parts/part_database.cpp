#include "core/parts/part_database.hpp"

namespace haptoscope::parts {

Result<PartDatabase> make_part_database(const database::Database& objects,
                                        std::vector<database::PartRecord> records) {
  PartDatabase out;
  out.of_object.resize(objects.objects.size());
  std::vector<features::Fpfh> all_features;
  std::vector<features::FeatureRef> refs;
  geometry::DistanceFieldParams field = objects.info.params.distance_field;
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
