#include <algorithm>
#include <cstdint>
#include <cstring>
#include <numeric>
#include <unordered_map>

#include "core/sim/mesh.hpp"

namespace haptoscope::sim {

bool parse_units(const std::string& text, Units& out) {
  if (text == "m") {
    out = Units::m;
  } else if (text == "cm") {
    out = Units::cm;
  } else if (text == "mm") {
    out = Units::mm;
  } else {
    return false;
  }
  return true;
}

double metres_per_unit(Units units) {
  switch (units) {
    case Units::m:
      return 1.0;
    case Units::cm:
      return 0.01;
    case Units::mm:
      return 0.001;
  }
  return 1.0;
}

double triangle_area(const Mesh& mesh, std::size_t triangle) {
  const Eigen::Vector3i& f = mesh.triangles[triangle];
  const Eigen::Vector3d& a = mesh.vertices[static_cast<std::size_t>(f[0])];
  const Eigen::Vector3d& b = mesh.vertices[static_cast<std::size_t>(f[1])];
  const Eigen::Vector3d& c = mesh.vertices[static_cast<std::size_t>(f[2])];
  return 0.5 * (b - a).cross(c - a).norm();
}

double surface_area(const Mesh& mesh) {
  double area = 0.0;
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) area += triangle_area(mesh, i);
  return area;
}

Aabb bounding_box(const Mesh& mesh) {
  Aabb box;
  if (mesh.vertices.empty()) return box;
  box.lo = box.hi = mesh.vertices.front();
  for (const auto& v : mesh.vertices) {
    box.lo = box.lo.cwiseMin(v);
    box.hi = box.hi.cwiseMax(v);
  }
  return box;
}

Eigen::Vector3d bounding_box_extent(const Mesh& mesh) {
  const Aabb box = bounding_box(mesh);
  return box.hi - box.lo;
}

Mesh transformed(const Mesh& mesh, const Eigen::Isometry3d& T) {
  Mesh out;
  out.triangles = mesh.triangles;
  out.vertices.reserve(mesh.vertices.size());
  for (const auto& v : mesh.vertices) out.vertices.push_back(T * v);
  return out;
}

namespace {

int find_root(std::vector<int>& parent, int v) {
  while (parent[static_cast<std::size_t>(v)] != v) {
    parent[static_cast<std::size_t>(v)] =
        parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(v)])];
    v = parent[static_cast<std::size_t>(v)];
  }
  return v;
}

struct PositionHash {
  std::size_t operator()(const Eigen::Vector3d& v) const {
    std::uint64_t h = 0;
    for (int k = 0; k < 3; ++k) {
      std::uint64_t bits;
      const double c = v[k] == 0.0 ? 0.0 : v[k];  // -0 and +0 weld
      std::memcpy(&bits, &c, sizeof bits);
      h = (h ^ bits) * 0x100000001B3ull + 0x9E3779B97F4A7C15ull;
    }
    return static_cast<std::size_t>(h ^ (h >> 29));
  }
};

}  // namespace

std::size_t count_parts(const Mesh& mesh) {
  std::vector<int> parent(mesh.vertices.size());
  std::iota(parent.begin(), parent.end(), 0);
  std::vector<char> used(mesh.vertices.size(), 0);
  for (const auto& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) used[static_cast<std::size_t>(t[k])] = 1;
    const int a = find_root(parent, t[0]);
    parent[static_cast<std::size_t>(find_root(parent, t[1]))] = a;
    parent[static_cast<std::size_t>(find_root(parent, t[2]))] = a;
  }
  std::size_t parts = 0;
  for (std::size_t v = 0; v < parent.size(); ++v) {
    if (used[v] && find_root(parent, static_cast<int>(v)) == static_cast<int>(v)) ++parts;
  }
  return parts;
}

std::size_t count_open_edges(const Mesh& mesh) {
  std::vector<std::uint64_t> edges;
  edges.reserve(mesh.triangles.size() * 3);
  for (const auto& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      const auto a = static_cast<std::uint32_t>(std::min(t[k], t[(k + 1) % 3]));
      const auto b = static_cast<std::uint32_t>(std::max(t[k], t[(k + 1) % 3]));
      edges.push_back((static_cast<std::uint64_t>(a) << 32) | b);
    }
  }
  std::sort(edges.begin(), edges.end());
  std::size_t open = 0;
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    while (j < edges.size() && edges[j] == edges[i]) ++j;
    if (j - i == 1) ++open;
    i = j;
  }
  return open;
}

void weld_vertices(Mesh& mesh) {
  std::unordered_map<Eigen::Vector3d, int, PositionHash> index;
  index.reserve(mesh.vertices.size());
  std::vector<int> remap(mesh.vertices.size());
  std::vector<Eigen::Vector3d> vertices;
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
    Eigen::Vector3d p = mesh.vertices[v];
    for (int k = 0; k < 3; ++k) p[k] = p[k] == 0.0 ? 0.0 : p[k];
    const auto [it, inserted] = index.emplace(p, static_cast<int>(vertices.size()));
    if (inserted) vertices.push_back(p);
    remap[v] = it->second;
  }
  std::vector<Eigen::Vector3i> triangles;
  triangles.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3i r(remap[static_cast<std::size_t>(t[0])], remap[static_cast<std::size_t>(t[1])],
                            remap[static_cast<std::size_t>(t[2])]);
    if (r[0] != r[1] && r[1] != r[2] && r[0] != r[2]) triangles.push_back(r);
  }
  // Drop unused vertices (keeps first-use order of the survivors).
  std::vector<int> compact(vertices.size(), -1);
  Mesh out;
  for (auto& t : triangles) {
    for (int k = 0; k < 3; ++k) {
      int& c = compact[static_cast<std::size_t>(t[k])];
      if (c < 0) {
        c = static_cast<int>(out.vertices.size());
        out.vertices.push_back(vertices[static_cast<std::size_t>(t[k])]);
      }
      t[k] = c;
    }
  }
  out.triangles = std::move(triangles);
  mesh = std::move(out);
}

}  // namespace haptoscope::sim
