// load_mesh: assimp import (OBJ, STL, PLY, OFF, glTF, ...), all meshes of the scene merged with their
// node transforms, vertices welded by position, units and rescaling, and validation with messages
// that name the file.

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/sim/mesh.hpp"

namespace haptoscope::sim {

namespace {

constexpr double kMinSide = 0.005;  // m: smaller is a units mistake (or a speck)
constexpr double kMaxSide = 5.0;    // m: larger is a units mistake (or a building)
constexpr std::size_t kManyTriangles = 2000000;

void collect(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent, Mesh& out) {
  const aiMatrix4x4 T = parent * node.mTransformation;
  for (unsigned m = 0; m < node.mNumMeshes; ++m) {
    const aiMesh& mesh = *scene.mMeshes[node.mMeshes[m]];
    const int base = static_cast<int>(out.vertices.size());
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D p = T * mesh.mVertices[v];
      out.vertices.emplace_back(p.x, p.y, p.z);
    }
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines are not surface
      out.triangles.emplace_back(base + static_cast<int>(face.mIndices[0]),
                                 base + static_cast<int>(face.mIndices[1]),
                                 base + static_cast<int>(face.mIndices[2]));
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c) collect(scene, *node.mChildren[c], T, out);
}

std::string metres(double v) {
  std::ostringstream s;
  s.precision(4);
  s << v << " m";
  return s.str();
}

}  // namespace

Result<LoadedMesh> load_mesh(const std::string& path, const MeshLoadOptions& options) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return make_error(path, "", "cannot open mesh: no such file");
  if (!std::filesystem::is_regular_file(path, ec))
    return make_error(path, "", "cannot open mesh: not a file");
  if (!std::ifstream(path, std::ios::binary).good())
    return make_error(path, "", "cannot open mesh: not readable");
  if (!(options.fit_max_length >= 0.0) || !std::isfinite(options.fit_max_length)) {
    return make_error(path, "fit_max_length", "expected a finite length >= 0 (m)");
  }

  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices);
  if (scene == nullptr) {
    return make_error(path, "", std::string("cannot parse mesh: ") + importer.GetErrorString());
  }
  if (scene->mRootNode == nullptr) return make_error(path, "", "cannot parse mesh: no scene graph");

  LoadedMesh loaded;
  Mesh& mesh = loaded.mesh;
  collect(*scene, *scene->mRootNode, aiMatrix4x4(), mesh);
  if (mesh.triangles.empty()) return make_error(path, "", "mesh is empty: no triangles");
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
    if (!mesh.vertices[v].allFinite()) {
      return make_error(path, "vertex " + std::to_string(v), "coordinate is NaN or infinite");
    }
  }
  // Per-corner normals/UVs keep assimp from joining coincident vertices; topology is by position.
  weld_vertices(mesh);
  if (mesh.triangles.empty())
    return make_error(path, "", "mesh has zero surface area (all triangles degenerate)");

  const double scale = metres_per_unit(options.units);
  for (auto& v : mesh.vertices) v *= scale;
  const double area = surface_area(mesh);
  if (!(area > 0.0)) return make_error(path, "", "mesh has zero surface area (all triangles degenerate)");
  const double side = bounding_box_extent(mesh).maxCoeff();
  if (options.fit_max_length > 0.0) {
    const double fit = options.fit_max_length / side;
    for (auto& v : mesh.vertices) v *= fit;
  } else if (side < kMinSide || side > kMaxSide) {
    return make_error(path, "",
                      "absurd size: largest side is " + metres(side) +
                          " (expected 5 mm to 5 m); units mistake? try " +
                          (side > kMaxSide ? "--units mm" : "--units m") + " or --fit");
  }
  if (options.center) {
    const Aabb box = bounding_box(mesh);
    const Eigen::Vector3d c = (box.lo + box.hi) / 2.0;
    for (auto& v : mesh.vertices) v -= c;
  }

  MeshReport& report = loaded.report;
  report.parts = count_parts(mesh);
  report.open_edges = count_open_edges(mesh);
  report.surface_area = surface_area(mesh);
  report.extent = bounding_box_extent(mesh);
  if (report.parts > 1) {
    report.warnings.push_back(path + ": " + std::to_string(report.parts) +
                              " separate parts (connected components); treated as one rigid object");
  }
  if (report.open_edges > 0) {
    report.warnings.push_back(path + ": " + std::to_string(report.open_edges) +
                              " open edges (used by one triangle): the surface is not closed");
  }
  if (mesh.triangles.size() > kManyTriangles) {
    report.warnings.push_back(path + ": " + std::to_string(mesh.triangles.size()) +
                              " triangles (> 2M): simulation will be slow; consider decimating");
  }
  return loaded;
}

}  // namespace haptoscope::sim
