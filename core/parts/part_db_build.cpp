#include "core/parts/part_db_build.hpp"

#include <chrono>

#include "core/database/part_store.hpp"
#include "core/parts/mesh_edges.hpp"
#include "core/parts/part_builder.hpp"

namespace haptoscope::parts {

Result<std::vector<PartsBuildReport>> build_database_parts(
    const std::string& db_path, const std::vector<database::BuildInput>& inputs,
    const PartBuildParams& params, const std::function<void(const PartsBuildReport&)>& progress) {
  auto db = database::load_database(db_path);
  if (!db) return db.error();
  std::vector<database::PartRecord> all;
  std::vector<PartsBuildReport> reports;
  for (const database::DatabaseObject& object : db->objects) {
    const auto t0 = std::chrono::steady_clock::now();
    const database::BuildInput* input = nullptr;
    for (const auto& in : inputs)
      if (in.name == object.info.name) input = &in;
    if (input == nullptr)
      return make_error(db_path, "object \"" + object.info.name + "\"",
                        "no mesh given for it (the parts are built from the object's mesh)");
    sim::MeshLoadOptions options;
    if (!sim::parse_units(input->units, options.units))
      return make_error(input->mesh_path, "units", "expected m, cm or mm, got \"" + input->units + "\"");
    options.fit_max_length = input->fit_max_length;
    auto mesh = sim::load_mesh(input->mesh_path, options);
    if (!mesh) return mesh.error();
    const mapping::CumulativeEdges edges = object_edges(mesh->mesh, params);
    std::vector<database::PartRecord> parts = build_parts(object.info.name, edges, object.model, params);
    // The distance field over each dense cloud (part frame), stored so that loading builds none.
    for (auto& p : parts)
      p.distance_field = geometry::DistanceField(p.dense_points, db->info.params.distance_field);
    PartsBuildReport r;
    r.object = object.info.name;
    r.edges = edges.edges().size();
    r.parts = parts.size();
    for (const auto& p : parts) {
      r.dense += p.dense_points.size();
      r.sparse += p.sparse_points.size();
    }
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    for (auto& p : parts) all.push_back(std::move(p));
    if (progress) progress(r);
    reports.push_back(std::move(r));
  }
  if (Status s = database::write_parts(db_path, all, part_params_json(params)); !s) return s.error();
  return reports;
}

}  // namespace haptoscope::parts
