#pragma once
// The part database loaded for recognition (thesis §9.2, §9.3.2): every part of every object as one
// "object" of a database::Database (dense cloud = fine cloud with its k-d tree built at load and the
// stored distance field, sparse cloud = coarse cloud with its features, one feature index over all
// parts),
// so that the region filters run the unchanged Batch RANSAC / BRICPSF machinery of core/recognition
// against parts; plus, per part, its object (an index into the object database) and T_object_part.
// A hypothesis of a region filter is (part, T_world_part). The sparse cloud's normals (part frame) are
// taken from the object's coarse normals at load (the sparse points are coarse points of the object).

#include <string>
#include <vector>

#include "core/common/result.hpp"
#include "core/database/database.hpp"
#include "core/database/part_store.hpp"

namespace haptoscope::parts {

struct PartInfo {
  int object = -1;     // index into the object database (database::Database::objects)
  int part_index = 0;  // the part's index within its object
  std::string name;    // "object#k"
  geometry::Pose T_object_part = geometry::Pose::Identity();
  geometry::Cloud edge_points;  // part frame
};

struct PartDatabase {
  database::Database parts;                 // one DatabaseObject per part (part frame)
  std::vector<PartInfo> info;               // same order as parts.objects
  std::vector<std::vector<int>> of_object;  // per object of the object database: its part indices
  [[nodiscard]] std::size_t size() const { return info.size(); }
};

// From part records (ordered by object, part index) of objects in `objects`; a record of an object
// not in `objects` is an error. A record's distance field is used as stored; a record without one
// (made in memory) gets one built with `objects.info.params.distance_field`.
[[nodiscard]] Result<PartDatabase> make_part_database(const database::Database& objects,
                                                      std::vector<database::PartRecord> records);

// read_parts(path) then make_part_database; a database without parts is an error that asks for
// `haptoscope db build ... --parts`.
[[nodiscard]] Result<PartDatabase> load_part_database(const database::Database& objects,
                                                      const std::string& path);

}  // namespace haptoscope::parts
