// load_mesh: formats, units, rescaling, centring, node transforms, and rejection of broken files.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "core/sim/mesh.hpp"

namespace haptoscope::sim {
namespace {

namespace fs = std::filesystem;

// Cube of side 2h (file units) as 8 vertices and 12 outward triangles, 0-based.
const double kCube[8][3] = {{-1, -1, -1}, {1, -1, -1}, {-1, 1, -1}, {1, 1, -1},
                            {-1, -1, 1},  {1, -1, 1},  {-1, 1, 1},  {1, 1, 1}};
const int kFaces[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                           {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};

class MeshLoader : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("haptoscope_mesh_test_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write(const std::string& name, const std::string& text) const {
    const fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }

  // OBJ cube of half side h, offset by (ox, 0, 0); `skip_top` drops the two +z triangles.
  static std::string obj_cube(double h, double ox = 0.0, int base = 1, bool skip_top = false) {
    std::string s;
    for (const auto& v : kCube) {
      s += "v " + std::to_string(v[0] * h + ox) + " " + std::to_string(v[1] * h) + " " +
           std::to_string(v[2] * h) + "\n";
    }
    for (int f = 0; f < 12; ++f) {
      if (skip_top && (f == 2 || f == 3)) continue;
      s += "f " + std::to_string(kFaces[f][0] + base) + " " + std::to_string(kFaces[f][1] + base) + " " +
           std::to_string(kFaces[f][2] + base) + "\n";
    }
    return s;
  }

  // assimp stores vertices as float: relative tolerance 1e-6.
  static void expect_cube(const LoadedMesh& m, double side) {
    EXPECT_NEAR(m.report.surface_area, 6 * side * side, 6e-6 * side * side);
    EXPECT_NEAR(surface_area(m.mesh), 6 * side * side, 6e-6 * side * side);
    EXPECT_LT((m.report.extent - Eigen::Vector3d::Constant(side)).norm(), 2e-6 * side);
    EXPECT_EQ(m.mesh.triangles.size(), 12u);
    EXPECT_EQ(m.mesh.vertices.size(), 8u);
    EXPECT_EQ(m.report.parts, 1u);
    EXPECT_EQ(m.report.open_edges, 0u);
    EXPECT_TRUE(m.report.warnings.empty());
  }

  fs::path dir_;
};

MeshLoadOptions mm() {
  MeshLoadOptions o;
  o.units = Units::mm;
  return o;
}

TEST_F(MeshLoader, ObjCubeInMillimetres) {
  const auto r = load_mesh(write("cube.obj", obj_cube(20.0)), mm());
  ASSERT_TRUE(r.ok()) << r.error().message;
  expect_cube(*r, 0.04);
}

TEST_F(MeshLoader, StlAsciiCubeIsWelded) {
  std::string s = "solid cube\n";
  for (const auto& f : kFaces) {
    s += " facet normal 0 0 0\n  outer loop\n";
    for (int k = 0; k < 3; ++k) {
      const auto& v = kCube[f[k]];
      s += "   vertex " + std::to_string(v[0] * 30) + " " + std::to_string(v[1] * 30) + " " +
           std::to_string(v[2] * 30) + "\n";
    }
    s += "  endloop\n endfacet\n";
  }
  s += "endsolid cube\n";
  const auto r = load_mesh(write("cube.stl", s), mm());
  ASSERT_TRUE(r.ok()) << r.error().message;
  expect_cube(*r, 0.06);
}

TEST_F(MeshLoader, PlyAsciiCubeInCentimetres) {
  std::string s =
      "ply\nformat ascii 1.0\nelement vertex 8\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 12\nproperty list uchar int vertex_indices\nend_header\n";
  for (const auto& v : kCube) {
    s += std::to_string(v[0] * 5) + " " + std::to_string(v[1] * 5) + " " + std::to_string(v[2] * 5) + "\n";
  }
  for (const auto& f : kFaces) {
    s += "3 " + std::to_string(f[0]) + " " + std::to_string(f[1]) + " " + std::to_string(f[2]) + "\n";
  }
  MeshLoadOptions o;
  o.units = Units::cm;
  const auto r = load_mesh(write("cube.ply", s), o);
  ASSERT_TRUE(r.ok()) << r.error().message;
  expect_cube(*r, 0.10);
}

TEST_F(MeshLoader, OffCubeWithQuadsIsTriangulated) {
  // Six quads: Triangulate must give 12 triangles.
  std::string s = "OFF\n8 6 0\n";
  for (const auto& v : kCube) {
    s += std::to_string(v[0] * 0.05) + " " + std::to_string(v[1] * 0.05) + " " + std::to_string(v[2] * 0.05) +
         "\n";
  }
  s += "4 0 2 3 1\n4 4 5 7 6\n4 0 1 5 4\n4 2 6 7 3\n4 0 4 6 2\n4 1 3 7 5\n";
  const auto r = load_mesh(write("cube.off", s), MeshLoadOptions{});
  ASSERT_TRUE(r.ok()) << r.error().message;
  expect_cube(*r, 0.10);
}

TEST_F(MeshLoader, GltfEmbeddedBufferWithNodeTransform) {
  const std::string path = std::string(HAPTOSCOPE_TEST_DATA_DIR) + "/meshes/cube_5cm_node_transform.gltf";
  MeshLoadOptions o;
  o.center = false;
  const auto r = load_mesh(path, o);
  ASSERT_TRUE(r.ok()) << r.error().message;
  expect_cube(*r, 0.05);
  const Aabb box = bounding_box(r->mesh);
  EXPECT_LT(((box.lo + box.hi) / 2 - Eigen::Vector3d(1, 0, 0)).norm(), 1e-6);  // node translation applied
  const auto centred = load_mesh(path, MeshLoadOptions{});
  ASSERT_TRUE(centred.ok());
  const Aabb cbox = bounding_box(centred->mesh);
  EXPECT_LT(((cbox.lo + cbox.hi) / 2).norm(), 1e-12);
}

TEST_F(MeshLoader, GltfInstancedMeshesAreMergedAsTwoParts) {
  const auto r = load_mesh(std::string(HAPTOSCOPE_TEST_DATA_DIR) + "/meshes/two_cubes_instanced.gltf", {});
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->mesh.triangles.size(), 24u);
  EXPECT_EQ(r->report.parts, 2u);
  EXPECT_NEAR(r->report.extent.x(), 0.14, 1e-6);
  EXPECT_NEAR(r->report.surface_area, 2 * 6 * 0.04 * 0.04, 1e-8);
}

TEST_F(MeshLoader, FitMaxLengthRescalesEvenAbsurdSizes) {
  MeshLoadOptions o;
  o.fit_max_length = 0.2;
  const auto r = load_mesh(write("huge.obj", obj_cube(5000.0)), o);  // a 10 km cube, explicitly fitted
  ASSERT_TRUE(r.ok()) << r.error().message;
  expect_cube(*r, 0.2);
}

TEST_F(MeshLoader, TwoPartsWarn) {
  const std::string s = obj_cube(0.02, -0.05, 1) + obj_cube(0.02, 0.05, 9);
  const auto r = load_mesh(write("two.obj", s), {});
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->report.parts, 2u);
  ASSERT_EQ(r->report.warnings.size(), 1u);
  EXPECT_NE(r->report.warnings[0].find("2 separate parts"), std::string::npos) << r->report.warnings[0];
}

TEST_F(MeshLoader, OpenBoxWarnsOpenEdges) {
  const auto r = load_mesh(write("open.obj", obj_cube(0.03, 0, 1, true)), {});
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->report.open_edges, 4u);
  ASSERT_EQ(r->report.warnings.size(), 1u);
  EXPECT_NE(r->report.warnings[0].find("4 open edges"), std::string::npos) << r->report.warnings[0];
  EXPECT_NEAR(r->report.surface_area, 5 * 0.06 * 0.06, 1e-9);
}

// Every rejection names the file and says what is wrong.
void expect_rejected(const Result<LoadedMesh>& r, const std::string& path, const std::string& what) {
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find(path), std::string::npos) << r.error().message;
  EXPECT_NE(r.error().message.find(what), std::string::npos) << r.error().message;
}

TEST_F(MeshLoader, RejectsMissingFile) {
  const std::string p = (dir_ / "nope.obj").string();
  expect_rejected(load_mesh(p, {}), p, "no such file");
}

TEST_F(MeshLoader, RejectsGarbageWithAssimpError) {
  std::string bytes;
  for (int i = 0; i < 4096; ++i) bytes.push_back(static_cast<char>((i * 7919 + 13) % 251));
  const std::string p = write("garbage.stl", bytes);
  const auto r = load_mesh(p, {});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find(p), std::string::npos) << r.error().message;
  EXPECT_GT(r.error().message.size(), p.size() + 15) << r.error().message;
}

TEST_F(MeshLoader, RejectsEmptyFile) {
  const std::string p = write("empty.obj", "");
  const auto r = load_mesh(p, {});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find(p), std::string::npos) << r.error().message;
}

TEST_F(MeshLoader, RejectsObjWithoutFaces) {
  const std::string p = write("points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n");
  const auto r = load_mesh(p, {});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find(p), std::string::npos) << r.error().message;
}

TEST_F(MeshLoader, RejectsNanVertex) {
  std::string s = obj_cube(0.02);
  s.replace(s.find("v ") + 2, s.find(' ', s.find("v ") + 2) - s.find("v ") - 2, "nan");
  const std::string p = write("nan.obj", s);
  expect_rejected(load_mesh(p, {}), p, "NaN");
}

TEST_F(MeshLoader, RejectsZeroArea) {
  std::string s;
  for (int i = 0; i < 4; ++i) s += "v 0.1 0.2 0.3\n";
  s += "f 1 2 3\nf 2 3 4\n";
  const std::string p = write("flat.obj", s);
  expect_rejected(load_mesh(p, {}), p, "zero surface area");
}

TEST_F(MeshLoader, RejectsTenKilometreCubeAsUnitsMistake) {
  const std::string p = write("km.obj", obj_cube(5000.0));
  expect_rejected(load_mesh(p, {}), p, "units mistake? try --units mm");
}

TEST_F(MeshLoader, RejectsSpeckAsUnitsMistake) {
  const std::string p = write("speck.obj", obj_cube(0.001));  // 2 mm read as metres... or mm read as mm
  expect_rejected(load_mesh(p, mm()), p, "units mistake?");
}

TEST(MeshUnits, ParseAndScale) {
  Units u = Units::m;
  EXPECT_TRUE(parse_units("mm", u));
  EXPECT_EQ(u, Units::mm);
  EXPECT_TRUE(parse_units("cm", u));
  EXPECT_EQ(u, Units::cm);
  EXPECT_FALSE(parse_units("inch", u));
  EXPECT_EQ(u, Units::cm);
  EXPECT_DOUBLE_EQ(metres_per_unit(Units::mm), 0.001);
}

}  // namespace
}  // namespace haptoscope::sim
