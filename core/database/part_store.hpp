#pragma once
// The parts table of a database file (thesis §9.2, docs/database.md, docs/parts.md): per object its
// parts, each with T_object_part, its edge points and its dense and sparse clouds (part frame) and one
// FPFH per sparse point; and the part_fields table: per part the distance field over its dense cloud
// (part frame), so that loading the part database builds no field. Database format 2 reserved the
// parts table; filling it is no database format change: a file without parts simply has none
// (read_parts returns an empty list and the part recogniser refuses it with a request to run
// `haptoscope db build --parts`).
//
// Parts format (meta.parts_format, independent of the database format: the objects table is
// unchanged, so object databases stay valid): 2 = parts + part_fields. Parts written before it
// (no meta.parts_format: "parts format 1", fields rebuilt at every load, 10-17 s for 67 parts) are
// refused by read_parts with a request to rebuild them with `haptoscope db build ... --parts`; a
// newer parts format is refused with a request to update Haptoscope.
//
// Blobs (blob_codec.hpp): T_object_part 16 float64 row-major; points N x 3 float64; features N x 33
// float32; N is the blob size over the record size (no count column; a size that is not a whole
// number of records is a damaged file); df_values nx*ny*nz uint16 (as the objects' fields).

#include <string>
#include <vector>

#include "core/common/result.hpp"
#include "core/features/fpfh.hpp"
#include "core/geometry/distance_field.hpp"
#include "core/geometry/pose.hpp"

namespace haptoscope::database {

struct PartRecord {
  std::string object_name;
  int part_index = 0;
  std::string kind = "edge";  // "edge": defined by one independent cumulative edge (§9.2)
  geometry::Pose T_object_part = geometry::Pose::Identity();
  geometry::Cloud edge_points;    // part frame
  geometry::Cloud dense_points;   // part frame: edge points' surface neighbourhood at the fine leaf
  geometry::Cloud sparse_points;  // part frame: the same at the coarse leaf, one feature per point
  std::vector<features::Fpfh> features;
  geometry::DistanceField distance_field;  // part frame, over dense_points (stored since parts format 2)
};

inline constexpr int kPartsFormat = 2;  // meta.parts_format written by write_parts

// Replaces every row of the parts table of the database at `path` (opened read-write, one
// transaction: on any error the file keeps its old parts) with their distance fields, and stores
// `params_json` under the meta key "parts_params" and kPartsFormat under "parts_format". Parts of
// objects the database does not hold, and parts without a distance field, are refused.
[[nodiscard]] Status write_parts(const std::string& path, const std::vector<PartRecord>& parts,
                                 const std::string& params_json);

// Every part with its distance field, ordered by (object_name, part_index), read defensively (bounded
// sizes, finite values, known objects, features.size() == sparse_points.size(), a consistent field
// for every part). Empty for a database without parts; parts of another parts format are an error.
[[nodiscard]] Result<std::vector<PartRecord>> read_parts(const std::string& path);

struct PartsSummary {
  std::string params_json;  // meta.parts_params ("" when the database has no parts)
  int parts_format = 0;     // meta.parts_format (1 when parts were written before it, 0 without parts)
  struct Row {
    std::string object_name;
    int part_index = 0;
    std::string kind;
    std::size_t edge_points = 0, dense_points = 0, sparse_points = 0;
  };
  std::vector<Row> rows;  // ordered by (object_name, part_index)
};
// What `db info` shows (blob sizes only, no blob is decoded).
[[nodiscard]] Result<PartsSummary> read_parts_summary(const std::string& path);

}  // namespace haptoscope::database
