#include "widgets/object_mesh_cache.hpp"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <unordered_map>

#include "core/assets/manifest.hpp"
#include "core/sim/mesh.hpp"

namespace haptoscope::widgets {

namespace fs = std::filesystem;

std::vector<std::string> mesh_path_candidates(const database::ObjectInfo& info,
                                              const std::string& database_path) {
  std::vector<std::string> out;
  if (info.mesh_path.empty()) return out;
  const fs::path recorded(info.mesh_path);
  out.push_back(recorded.string());
  if (recorded.is_absolute()) return out;
  const fs::path source_tree = fs::path(assets::default_manifest_path()).parent_path().parent_path();
  out.push_back((source_tree / recorded).string());
  if (!database_path.empty()) out.push_back((fs::path(database_path).parent_path() / recorded).string());
  return out;
}

Result<TriangleMesh> load_object_mesh(const database::ObjectInfo& info, const std::string& database_path) {
  const std::vector<std::string> candidates = mesh_path_candidates(info, database_path);
  if (candidates.empty())
    return make_error(database_path, "object \"" + info.name + "\": mesh_path", "empty: no mesh recorded");
  sim::MeshLoadOptions options;  // as database_build.cpp loads it: the stored clouds' object frame
  if (!sim::parse_units(info.units, options.units))
    return make_error(database_path, "object \"" + info.name + "\": units",
                      "expected m, cm or mm, got \"" + info.units + "\"");
  options.fit_max_length = info.fit_max_length;
  std::string tried;
  for (const std::string& path : candidates) {
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) {
      tried += (tried.empty() ? "" : ", ") + path;
      continue;
    }
    auto loaded = sim::load_mesh(path, options);
    if (!loaded) return loaded.error();
    return TriangleMesh{std::move(loaded->mesh.vertices), std::move(loaded->mesh.triangles)};
  }
  return make_error(database_path, "object \"" + info.name + "\": mesh_path",
                    "mesh file not found (tried " + tried + ")");
}

TriangleMesh refined(TriangleMesh mesh, double max_edge, std::size_t max_triangles) {
  const auto longest_edge = [&] {
    double longest = 0.0;
    for (const Eigen::Vector3i& t : mesh.triangles)
      for (int e = 0; e < 3; ++e)
        longest = std::max(longest, (mesh.vertices[static_cast<std::size_t>(t[e])] -
                                     mesh.vertices[static_cast<std::size_t>(t[(e + 1) % 3])])
                                        .norm());
    return longest;
  };
  while (!mesh.triangles.empty() && 4 * mesh.triangles.size() <= max_triangles && longest_edge() > max_edge) {
    std::unordered_map<std::uint64_t, int> midpoint;  // edge (lo, hi) -> new vertex
    const auto mid = [&](int a, int b) {
      const auto lo = static_cast<std::uint64_t>(std::min(a, b)),
                 hi = static_cast<std::uint64_t>(std::max(a, b));
      auto [it, fresh] = midpoint.try_emplace((lo << 32) | hi, static_cast<int>(mesh.vertices.size()));
      if (fresh)
        mesh.vertices.push_back(
            0.5 * (mesh.vertices[static_cast<std::size_t>(a)] + mesh.vertices[static_cast<std::size_t>(b)]));
      return it->second;
    };
    std::vector<Eigen::Vector3i> next;
    next.reserve(4 * mesh.triangles.size());
    for (const Eigen::Vector3i& t : mesh.triangles) {
      const int ab = mid(t[0], t[1]), bc = mid(t[1], t[2]), ca = mid(t[2], t[0]);
      next.emplace_back(t[0], ab, ca);
      next.emplace_back(ab, t[1], bc);
      next.emplace_back(ca, bc, t[2]);
      next.emplace_back(ab, bc, ca);
    }
    mesh.triangles = std::move(next);
  }
  return mesh;
}

const TriangleMesh* ObjectMeshCache::get(const database::Database& db, const std::string& database_path,
                                         std::size_t object, bool wait) {
  if (object >= db.objects.size()) return nullptr;
  if (db.info.content_hash != database_hash_) {
    for (auto& [index, entry] : entries_)
      if (entry.pending.valid()) entry.pending.wait();  // the task reads nothing of the old database
    entries_.clear();
    database_hash_ = db.info.content_hash;
  }
  Entry& e = entries_[object];
  if (!e.ready && !e.pending.valid())
    e.pending = std::async(std::launch::async, [info = db.objects[object].info, database_path] {
      auto mesh = load_object_mesh(info, database_path);
      if (!mesh) return mesh;
      return Result<TriangleMesh>(refined(std::move(*mesh), 0.004, 200000));  // 4 mm edges, <= 200k triangles
    });
  if (!e.ready && e.pending.valid() &&
      (wait || e.pending.wait_for(std::chrono::seconds(0)) == std::future_status::ready))
    e.ready = std::make_shared<Result<TriangleMesh>>(e.pending.get());
  return e.ready && e.ready->ok() ? &**e.ready : nullptr;
}

std::string ObjectMeshCache::problem(std::size_t object) const {
  const auto it = entries_.find(object);
  if (it == entries_.end() || !it->second.ready || it->second.ready->ok()) return {};
  return it->second.ready->error().message;
}

bool ObjectMeshCache::loading() const {
  return std::any_of(entries_.begin(), entries_.end(),
                     [](const auto& kv) { return !kv.second.ready && kv.second.pending.valid(); });
}

}  // namespace haptoscope::widgets
