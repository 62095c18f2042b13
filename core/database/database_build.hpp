#pragma once
// Building a database file from meshes (thesis §4.2): objects are loaded, scanned and modelled in
// parallel; objects whose input hash is unchanged are copied from the existing file; the new file is
// written aside (OUT.tmp-<pid>) and renamed over OUT only when complete.

#include <functional>
#include <string>
#include <vector>

#include "core/common/result.hpp"
#include "core/database/database.hpp"
#include "core/sim/mesh.hpp"

namespace haptoscope::database {

struct BuildInput {
  std::string name;         // unique; the file stem for plain meshes
  std::string mesh_path;    // as given (resolved): the file that is read
  std::string stored_path;  // recorded in the database (empty: mesh_path); manifests store it relative
  std::string source, licence;
  std::string units = "m";
  double fit_max_length = 0.0;
  std::vector<std::string> tags;
};

// Manifest objects (assets::load_manifest), in manifest order.
[[nodiscard]] Result<std::vector<BuildInput>> inputs_from_manifest(const std::string& manifest_path);
// Mesh files and directories of meshes (sorted; .obj .stl .ply .off .gltf .glb), name = file stem.
[[nodiscard]] Result<std::vector<BuildInput>> inputs_from_paths(const std::vector<std::string>& paths,
                                                                const std::string& units,
                                                                double fit_max_length);

enum class ObjectStatus { built, unchanged, failed };
[[nodiscard]] const char* to_string(ObjectStatus status);

struct ObjectReport {
  std::string name, mesh_path;
  ObjectStatus status = ObjectStatus::failed;
  std::string error;  // failed: the reason, naming the file
  std::size_t fine = 0, coarse = 0, features = 0;
  double coverage = 0.0, reachable = 0.0, coverage_of_reachable = 0.0;
  int scan_iterations = 0;
  double seconds = 0.0;  // wall-clock time of this object's build (0 when unchanged)
  StageTimes times;
};

struct BuildProgress {
  std::size_t object = 0;  // index into the inputs
  std::string name;
  std::string stage;  // "hash", "load", "reachability", "scan", "merge", "normals", "features",
                      // "distance field", "write", "done"
  const ObjectReport* report = nullptr;  // set with stage "done"
};

struct BuildOptions {
  int jobs = 2;  // objects built in parallel
  // Called (serialised, from any thread) as objects move through the stages.
  std::function<void(const BuildProgress&)> progress;
  // Test hook: called after the n-th object row has been written into the temporary file.
  std::function<void(std::size_t written)> after_write;
};

struct BuildSummary {
  std::string path;
  std::vector<ObjectReport> objects;  // input order
  std::string content_hash;
  std::size_t built = 0, unchanged = 0, failed = 0, dropped = 0;  // dropped: in the old file, not in inputs
  double seconds = 0.0;
  StageTimes times;  // summed over built objects
};

// The input hash of one object: SHA-256 over the mesh file bytes, units, fit length, the params hash
// and the format version. An error when the file cannot be read.
[[nodiscard]] Result<std::string> input_hash(const BuildInput& input, const DatabaseParams& params);

// Builds `out_path`. Fails as a whole only for errors of the output (cannot write, the existing file
// is not a Haptoscope database, duplicate names); per-object failures are reported in the summary and
// those objects are left out.
[[nodiscard]] Result<BuildSummary> build_database(const std::vector<BuildInput>& inputs,
                                                  const DatabaseParams& params, const std::string& out_path,
                                                  const BuildOptions& options = {});

}  // namespace haptoscope::database
