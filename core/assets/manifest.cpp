#include "core/assets/manifest.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

namespace haptoscope::assets {

namespace fs = std::filesystem;

namespace {

Result<std::string> string_field(const nlohmann::json& object, const char* key, const std::string& path,
                                 const std::string& where, bool required) {
  auto it = object.find(key);
  if (it == object.end()) {
    if (required) return make_error(path, where, std::string("missing field \"") + key + "\"");
    return std::string();
  }
  if (!it->is_string()) return make_error(path, where, std::string("field \"") + key + "\" must be a string");
  return it->get<std::string>();
}

// OpenSCAD sources resolve to the mesh scripts/build-assets generates from them.
std::string resolve_mesh_file(const fs::path& manifest_dir, const std::string& file) {
  const fs::path p = manifest_dir / file;
  if (p.extension() == ".scad") return (manifest_dir / "generated" / (p.stem().string() + ".stl")).string();
  return p.string();
}

}  // namespace

std::string default_manifest_path() {
  if (const char* env = std::getenv("HAPTOSCOPE_ASSETS"); env && *env)
    return (fs::path(env) / "manifest.json").string();
  return (fs::path(HAPTOSCOPE_DEFAULT_ASSETS_DIR) / "manifest.json").string();
}

Result<Manifest> load_manifest(const std::string& path) {
  std::ifstream in(path);
  if (!in) return make_error(path, "", "cannot open the object manifest");
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    return make_error(path, "", std::string("not valid JSON: ") + e.what());
  }
  if (!doc.is_object() || !doc.contains("objects") || !doc["objects"].is_array())
    return make_error(path, "", "expected an object with an \"objects\" array");

  Manifest manifest;
  manifest.path = path;
  const fs::path dir = fs::path(path).parent_path();
  std::set<std::string> names;
  int index = 0;
  for (const nlohmann::json& item : doc["objects"]) {
    const std::string where = "objects[" + std::to_string(index++) + "]";
    if (!item.is_object()) return make_error(path, where, "expected an object");
    AssetEntry entry;
    auto name = string_field(item, "name", path, where, true);
    if (!name) return name.error();
    entry.name = *name;
    const std::string here = where + " (" + entry.name + ")";
    if (!names.insert(entry.name).second) return make_error(path, here, "duplicate object name");
    auto file = string_field(item, "file", path, here, true);
    if (!file) return file.error();
    entry.file = resolve_mesh_file(dir, *file);
    for (auto [key, target] : {std::pair{"source", &entry.source}, std::pair{"licence", &entry.licence}}) {
      auto value = string_field(item, key, path, here, false);
      if (!value) return value.error();
      *target = *value;
    }
    auto units = string_field(item, "units", path, here, false);
    if (!units) return units.error();
    if (!units->empty()) entry.units = *units;
    if (entry.units != "m" && entry.units != "cm" && entry.units != "mm")
      return make_error(path, here, "units must be m, cm or mm, got \"" + entry.units + "\"");
    if (auto it = item.find("fit_max_length"); it != item.end()) {
      if (!it->is_number() || it->get<double>() < 0.0 || it->get<double>() > 1.0)
        return make_error(path, here, "fit_max_length must be a number of metres in [0, 1]");
      entry.fit_max_length = it->get<double>();
    }
    if (auto it = item.find("tags"); it != item.end()) {
      if (!it->is_array()) return make_error(path, here, "tags must be an array of strings");
      for (const auto& tag : *it) {
        if (!tag.is_string()) return make_error(path, here, "tags must be an array of strings");
        entry.tags.push_back(tag.get<std::string>());
      }
    }
    manifest.objects.push_back(std::move(entry));
  }
  return manifest;
}

Result<AssetEntry> find_object(const Manifest& manifest, const std::string& name) {
  for (const AssetEntry& entry : manifest.objects) {
    if (entry.name != name) continue;
    if (!fs::exists(entry.file)) {
      const bool generated = fs::path(entry.file).parent_path().filename() == "generated";
      return make_error(manifest.path, name,
                        "mesh file " + entry.file + " does not exist" +
                            (generated ? " (run scripts/build-assets to generate it)" : ""));
    }
    return entry;
  }
  std::string known;
  for (const AssetEntry& entry : manifest.objects) known += (known.empty() ? "" : ", ") + entry.name;
  return make_error(manifest.path, "", "no object named \"" + name + "\" (known: " + known + ")");
}

}  // namespace haptoscope::assets
