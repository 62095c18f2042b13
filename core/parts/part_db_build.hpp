#pragma once
// `haptoscope db build --parts`: the parts of every object of a built database (thesis §9.2), from the
// object's mesh (loaded as the database build loads it: units, fit length, centred) and its stored
// model, with the distance field over each part's dense cloud (the database's distance-field
// parameters), written into the database's parts tables (database::write_parts, one transaction).

#include <functional>
#include <string>
#include <vector>

#include "core/common/result.hpp"
#include "core/database/database_build.hpp"
#include "core/parts/part_params.hpp"

namespace haptoscope::parts {

struct PartsBuildReport {
  std::string object;
  std::size_t parts = 0, edges = 0;   // parts kept, independent cumulative edges found
  std::size_t dense = 0, sparse = 0;  // points over its parts
  double seconds = 0.0;
};

// For every object of the database at `db_path` that has an input in `inputs` (by name); objects
// without an input are an error naming them. `progress` is called after each object.
[[nodiscard]] Result<std::vector<PartsBuildReport>> build_database_parts(
    const std::string& db_path, const std::vector<database::BuildInput>& inputs,
    const PartBuildParams& params, const std::function<void(const PartsBuildReport&)>& progress = {});

}  // namespace haptoscope::parts
