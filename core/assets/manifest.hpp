#pragma once
// The object manifest (assets/manifest.json): which meshes make up the default object set, where
// they come from, their licence and physical scale.

#include <string>
#include <vector>

#include "core/common/result.hpp"

namespace haptoscope::assets {

struct AssetEntry {
  std::string name;             // unique object name, e.g. "hex_nut"
  std::string file;             // mesh path, resolved against the manifest's folder
  std::string source;           // where it comes from (e.g. "OpenSCAD, this project")
  std::string licence;          // e.g. "CC0-1.0"
  std::string units = "m";      // m | cm | mm: the mesh file's units
  double fit_max_length = 0.0;  // > 0: rescale to this largest side (m)
  std::vector<std::string> tags;
};

struct Manifest {
  std::string path;
  std::vector<AssetEntry> objects;
};

// The manifest used when none is given: $HAPTOSCOPE_ASSETS/manifest.json, else the source tree's.
[[nodiscard]] std::string default_manifest_path();

// Reads and validates a manifest (fields, unique names, known units). OpenSCAD sources (.scad)
// resolve to their generated mesh assets/generated/<stem>.stl (made by scripts/build-assets).
[[nodiscard]] Result<Manifest> load_manifest(const std::string& path);

// The named object; an error when it is unknown or its mesh file does not exist.
[[nodiscard]] Result<AssetEntry> find_object(const Manifest& manifest, const std::string& name);

}  // namespace haptoscope::assets
