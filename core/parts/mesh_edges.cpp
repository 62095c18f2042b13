#include "core/parts/mesh_edges.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>

namespace haptoscope::parts {
namespace {

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int i) {
    while (parent[static_cast<std::size_t>(i)] != i)
      i = parent[static_cast<std::size_t>(i)] =
          parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(i)])];
    return i;
  }
  void unite(int a, int b) {
    a = find(a);
    b = find(b);
    if (a != b) parent[static_cast<std::size_t>(std::max(a, b))] = std::min(a, b);
  }
};

}  // namespace

std::vector<sensor::TactileEdge3d> sharp_edge_polylines(const sim::Mesh& mesh,
                                                        const PartBuildParams& params) {
  // Face normals and the faces of every undirected mesh edge.
  std::vector<Eigen::Vector3d> normals(mesh.triangles.size());
  std::map<std::pair<int, int>, std::vector<int>> faces_of;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Eigen::Vector3i& tri = mesh.triangles[t];
    const Eigen::Vector3d& a = mesh.vertices[static_cast<std::size_t>(tri[0])];
    const Eigen::Vector3d& b = mesh.vertices[static_cast<std::size_t>(tri[1])];
    const Eigen::Vector3d& c = mesh.vertices[static_cast<std::size_t>(tri[2])];
    const Eigen::Vector3d n = (b - a).cross(c - a);
    normals[t] = n.norm() > 0.0 ? Eigen::Vector3d(n.normalized()) : Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k) {
      const int u = tri[k], v = tri[(k + 1) % 3];
      faces_of[{std::min(u, v), std::max(u, v)}].push_back(static_cast<int>(t));
    }
  }
  const double cos_sharp = std::cos(params.sharp_angle);
  std::vector<std::pair<int, int>> sharp;
  for (const auto& [edge, faces] : faces_of) {
    bool is_sharp = faces.size() != 2;  // an open boundary (1) or a non-manifold edge (> 2)
    if (faces.size() == 2) {
      const Eigen::Vector3d& n0 = normals[static_cast<std::size_t>(faces[0])];
      const Eigen::Vector3d& n1 = normals[static_cast<std::size_t>(faces[1])];
      is_sharp = n0.squaredNorm() > 0.0 && n1.squaredNorm() > 0.0 && n0.dot(n1) < cos_sharp;
    }
    if (is_sharp && edge.first != edge.second) sharp.push_back(edge);
  }
  // Connected components of sharp edges (by shared vertex).
  UnionFind uf(mesh.vertices.size());
  std::vector<int> degree(mesh.vertices.size(), 0);
  std::vector<int> neighbour(mesh.vertices.size(), -1);
  for (const auto& [u, v] : sharp) {
    uf.unite(u, v);
    ++degree[static_cast<std::size_t>(u)];
    ++degree[static_cast<std::size_t>(v)];
    neighbour[static_cast<std::size_t>(u)] = v;
    neighbour[static_cast<std::size_t>(v)] = u;
  }
  std::map<int, std::size_t> component;  // root vertex -> output index (ascending root: deterministic)
  for (const auto& [u, v] : sharp) component.emplace(uf.find(u), 0);
  std::size_t next = 0;
  for (auto& [root, index] : component) index = next++;
  std::vector<sensor::TactileEdge3d> out(component.size());
  const double spacing = std::max(params.edge_spacing, 1e-5);
  for (const auto& [u, v] : sharp) {
    sensor::TactileEdge3d& e = out[component[uf.find(u)]];
    const Eigen::Vector3d& a = mesh.vertices[static_cast<std::size_t>(u)];
    const Eigen::Vector3d& b = mesh.vertices[static_cast<std::size_t>(v)];
    const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / spacing)));
    for (int i = 0; i <= n; ++i) e.points.push_back(a + (b - a) * (static_cast<double>(i) / n));
  }
  for (std::size_t vtx = 0; vtx < mesh.vertices.size(); ++vtx) {
    if (degree[vtx] != 1) continue;
    sensor::TactileEdge3d& e = out[component[uf.find(static_cast<int>(vtx))]];
    const Eigen::Vector3d d = mesh.vertices[vtx] - mesh.vertices[static_cast<std::size_t>(neighbour[vtx])];
    sensor::EdgeEndPoint3d end;
    end.position = mesh.vertices[vtx];
    end.direction = d.norm() > 0.0 ? Eigen::Vector3d(d.normalized()) : Eigen::Vector3d::UnitX();
    e.end_points.push_back(end);
  }
  for (sensor::TactileEdge3d& e : out) e.sensels.assign(e.points.size(), -1);
  return out;
}

mapping::CumulativeEdges object_edges(const sim::Mesh& mesh, const PartBuildParams& params) {
  mapping::CumulativeEdges edges(params.edges);
  edges.add(sharp_edge_polylines(mesh, params), 0);
  return edges;
}

}  // namespace haptoscope::parts
