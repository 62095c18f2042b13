#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>

#include "core/assets/manifest.hpp"

namespace fs = std::filesystem;
using haptoscope::assets::find_object;
using haptoscope::assets::load_manifest;

namespace {

class ManifestTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("haptoscope_manifest_" + std::to_string(::getpid()));
    fs::create_directories(dir_ / "generated");
    std::ofstream(dir_ / "box.stl") << "solid x\nendsolid x\n";
    std::ofstream(dir_ / "generated" / "nut.stl") << "solid x\nendsolid x\n";
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& text) {
    const fs::path p = dir_ / "manifest.json";
    std::ofstream(p) << text;
    return p.string();
  }
  fs::path dir_;
};

TEST_F(ManifestTest, ResolvesFilesAndScadSources) {
  auto m = load_manifest(write(R"({"objects": [
    {"name": "box", "file": "box.stl", "units": "cm", "licence": "CC0-1.0", "tags": ["a"]},
    {"name": "nut", "file": "scad/nut.scad", "units": "mm", "fit_max_length": 0.05},
    {"name": "ghost", "file": "scad/ghost.scad"}]})"));
  ASSERT_TRUE(m.ok()) << m.error().message;
  ASSERT_EQ(m->objects.size(), 3u);
  EXPECT_EQ(m->objects[0].units, "cm");
  EXPECT_EQ(m->objects[0].tags, std::vector<std::string>{"a"});
  auto nut = find_object(*m, "nut");
  ASSERT_TRUE(nut.ok()) << nut.error().message;
  EXPECT_EQ(fs::path(nut->file), dir_ / "generated" / "nut.stl");
  EXPECT_DOUBLE_EQ(nut->fit_max_length, 0.05);
  auto ghost = find_object(*m, "ghost");
  ASSERT_FALSE(ghost.ok());
  EXPECT_NE(ghost.error().message.find("scripts/build-assets"), std::string::npos) << ghost.error().message;
  auto unknown = find_object(*m, "teapot");
  ASSERT_FALSE(unknown.ok());
  EXPECT_NE(unknown.error().message.find("known: box, nut, ghost"), std::string::npos)
      << unknown.error().message;
}

TEST_F(ManifestTest, RejectsBadManifestsNamingTheEntry) {
  auto bad_json = load_manifest(write("{\"objects\": [ {\"name\": }"));
  ASSERT_FALSE(bad_json.ok());
  EXPECT_NE(bad_json.error().message.find("not valid JSON"), std::string::npos);

  auto duplicate = load_manifest(
      write(R"({"objects": [{"name": "a", "file": "box.stl"}, {"name": "a", "file": "box.stl"}]})"));
  ASSERT_FALSE(duplicate.ok());
  EXPECT_NE(duplicate.error().message.find("objects[1] (a): duplicate"), std::string::npos)
      << duplicate.error().message;

  auto units = load_manifest(write(R"({"objects": [{"name": "a", "file": "box.stl", "units": "inch"}]})"));
  ASSERT_FALSE(units.ok());
  EXPECT_NE(units.error().message.find("units must be m, cm or mm"), std::string::npos);

  auto no_file = load_manifest(write(R"({"objects": [{"name": "a"}]})"));
  ASSERT_FALSE(no_file.ok());
  EXPECT_NE(no_file.error().message.find("missing field \"file\""), std::string::npos);

  EXPECT_FALSE(load_manifest((dir_ / "absent.json").string()).ok());
}

TEST(DefaultManifest, ListsTheProjectObjects) {
  auto m = load_manifest(haptoscope::assets::default_manifest_path());
  ASSERT_TRUE(m.ok()) << m.error().message;
  for (const char* name : {"cuboid", "hex_nut", "sphere_r5", "beer_bottle", "martini_glass"}) {
    bool found = false;
    for (const auto& o : m->objects) found = found || o.name == name;
    EXPECT_TRUE(found) << name;
  }
}

// Every object of the shipped manifests: unique name, a source and licence, units the loader knows,
// a file that exists. Committed meshes (assets/meshes) must always exist; meshes generated from
// OpenSCAD sources are checked once scripts/build-assets has run (skipped on a tree without any).
void check_shipped_manifest(const std::string& path, std::size_t min_objects, double max_fit_length) {
  auto m = load_manifest(path);
  ASSERT_TRUE(m.ok()) << m.error().message;
  EXPECT_GE(m->objects.size(), min_objects) << path;
  const fs::path generated = fs::path(path).parent_path() / "generated";
  const bool built = fs::is_directory(generated) && !fs::is_empty(generated);
  std::set<std::string> names;
  int skipped = 0;
  for (const auto& o : m->objects) {
    EXPECT_TRUE(names.insert(o.name).second) << "duplicate name " << o.name;
    EXPECT_FALSE(o.source.empty()) << o.name << ": no source";
    EXPECT_FALSE(o.licence.empty()) << o.name << ": no licence";
    EXPECT_TRUE(o.units == "mm" || o.units == "cm") << o.name << ": units " << o.units;
    EXPECT_LE(o.fit_max_length, max_fit_length) << o.name;
    const bool is_generated = fs::path(o.file).parent_path() == generated;
    if (is_generated && !built) {
      ++skipped;
      continue;
    }
    auto found = find_object(*m, o.name);
    EXPECT_TRUE(found.ok()) << (found.ok() ? "" : found.error().message);
  }
  if (skipped > 0) std::cout << "[ note ] " << skipped << " generated meshes not checked: run scripts/build-assets\n";
}

TEST(DefaultManifest, EveryObjectResolvesToAFile) {
  // The default set: >= 45 graspable objects, none rescaled beyond s_objmax = 0.20 m.
  check_shipped_manifest(haptoscope::assets::default_manifest_path(), 45, 0.20);
}

TEST(DefaultManifest, ContainsTheThesisExperimentObjects) {
  auto m = load_manifest(haptoscope::assets::default_manifest_path());
  ASSERT_TRUE(m.ok()) << m.error().message;
  for (const char* name : {"pitcher", "cuboid", "hex_nut", "sphere_r5", "teapot", "beer_bottle", "martini_glass",
                           "ice_cream_glass", "cylinder_r3_h10"}) {
    bool found = false;
    for (const auto& o : m->objects) found = found || o.name == name;
    EXPECT_TRUE(found) << name;
  }
}

TEST(FeatureStudyManifest, HasTheNinePrimitives) {
  const std::string path =
      (fs::path(haptoscope::assets::default_manifest_path()).parent_path() / "feature_study_manifest.json").string();
  check_shipped_manifest(path, 9, 0.0);
  auto m = load_manifest(path);
  ASSERT_TRUE(m.ok()) << m.error().message;
  std::vector<std::string> names;
  for (const auto& o : m->objects) names.push_back(o.name);
  EXPECT_EQ(names, (std::vector<std::string>{"cube_5cm", "cube_10cm", "cylinder_r3_h5", "cylinder_r5_h5",
                                             "cylinder_r10_h5", "sphere_r3", "sphere_r5", "sphere_r10",
                                             "sphere_r15"}));
}

}  // namespace
