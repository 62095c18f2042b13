#pragma once
// A loaded object database (METHOD.md §3, §4 "Initialization"): per object the fine cloud with its
// k-d tree (rebuilt at load) and distance field (stored), the coarse cloud with one FPFH per point;
// one cumulative feature index over all objects' features (built at load).

#include <optional>
#include <string>
#include <vector>

#include "core/common/result.hpp"
#include "core/database/database_params.hpp"
#include "core/database/object_model.hpp"
#include "core/features/feature_index.hpp"
#include "core/geometry/kd_tree.hpp"

namespace haptoscope::database {

// What `db info` shows of an object: everything but the blobs.
struct ObjectInfo {
  std::string name, source, licence, mesh_path, units;
  double fit_max_length = 0.0;
  std::vector<std::string> tags;
  std::string input_hash;  // SHA-256 of mesh bytes + units + fit + params hash + format
  std::string model_hash;  // SHA-256 of the stored model data (clouds, features, field)
  Eigen::Vector3d extent = Eigen::Vector3d::Zero();
  double surface_area = 0.0;
  std::size_t triangles = 0;
  double coverage = 0.0;               // share of the mesh area within 2 mm of a scanned point
  double reachable = 0.0;              // share of the mesh area an outside scanner can see
  double coverage_of_reachable = 0.0;  // share of the reachable area within 2 mm of a scanned point
  int scan_iterations = 0, scan_hits = 0;
  std::size_t fine_count = 0, coarse_count = 0, feature_count = 0;
  StageTimes times;
};

struct DatabaseInfo {
  std::string path;
  int format_version = 0;
  std::string params_json, params_hash, tool_version, content_hash;
  DatabaseParams params;
  std::vector<ObjectInfo> objects;  // sorted by name
};

struct DatabaseObject {
  ObjectInfo info;
  ObjectModel model;
  geometry::KdTree fine_tree{geometry::Cloud{}};  // over model.fine_points
};

struct Database {
  DatabaseInfo info;
  std::vector<DatabaseObject> objects;  // sorted by name; FeatureRef::object indexes this
  features::FeatureIndex feature_index;
  [[nodiscard]] std::optional<std::size_t> find(const std::string& name) const;
};

// Opens defensively (read-only, immutable, defensive mode, bounded sizes), checks every blob against
// its declared count, rebuilds the k-d trees and the feature index. Errors name file, object, field.
[[nodiscard]] Result<Database> load_database(const std::string& path);

// Metadata only (no blobs are read).
[[nodiscard]] Result<DatabaseInfo> read_database_info(const std::string& path);

// SHA-256 over a model's stored data (fixed-width little-endian): the per-object model hash.
[[nodiscard]] std::string model_hash(const ObjectModel& model);
// SHA-256 over (name, model_hash) of all objects sorted by name: the database content hash.
[[nodiscard]] std::string content_hash(const std::vector<ObjectInfo>& objects);

}  // namespace haptoscope::database
