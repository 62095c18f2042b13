#pragma once
// The meshes of a database's objects for the 3-D views, loaded once per object and cached, off the
// per-frame path: a mesh is loaded (sim::load_mesh with the units, fit length and centring the
// database was built with, so it lies in the object frame of the stored clouds) and refined for
// per-vertex colouring in a background task; get() returns nullptr until it is ready. Headless
// renders wait for it (wait = true). The database records where each mesh came from (ObjectInfo::
// mesh_path: absolute, or relative to the source tree for manifest objects; docs/database.md).

#include <future>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/common/result.hpp"
#include "core/database/database.hpp"
#include "widgets/mesh_layer.hpp"

namespace haptoscope::widgets {

// Where ObjectInfo::mesh_path may be, in order: as recorded (absolute, or relative to the working
// directory), the source tree that holds the default manifest's assets/, the database file's folder.
[[nodiscard]] std::vector<std::string> mesh_path_candidates(const database::ObjectInfo& info,
                                                            const std::string& database_path);

// The object's mesh in its object frame (see above); an error names the object and the paths tried.
[[nodiscard]] Result<TriangleMesh> load_object_mesh(const database::ObjectInfo& info,
                                                    const std::string& database_path);

// Midpoint subdivision until no edge is longer than max_edge (m) or the mesh would pass
// max_triangles: per-vertex colours (distance to the contacts) then vary across large faces.
[[nodiscard]] TriangleMesh refined(TriangleMesh mesh, double max_edge, std::size_t max_triangles);

class ObjectMeshCache {
 public:
  // The mesh of db.objects[object]; nullptr while it loads (wait = false) or when it cannot be
  // loaded (problem() says why). A database with another content hash empties the cache.
  const TriangleMesh* get(const database::Database& db, const std::string& database_path, std::size_t object,
                          bool wait);
  [[nodiscard]] std::string problem(std::size_t object) const;
  [[nodiscard]] bool loading() const;  // some mesh is still being loaded

 private:
  struct Entry {
    std::future<Result<TriangleMesh>> pending;
    std::shared_ptr<Result<TriangleMesh>> ready;
  };
  std::string database_hash_;
  std::map<std::size_t, Entry> entries_;
};

}  // namespace haptoscope::widgets
