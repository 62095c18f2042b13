// `haptoscope record --strategy edge-following --db DB`: the closed loop of thesis Fig. 9.5 — before
// every step the part recogniser (core/parts) runs on what the follower has measured so far (its
// cumulative edges and its contact cloud, voxel-filtered as PC_cum; no free space inside the loop)
// and its request (explore region r further / go to a point of a missing part) steers the step; the
// recorder writes each request into the step's action text.

#include <memory>

#include "app/record_parts_feedback.hpp"
#include "core/geometry/voxel_grid.hpp"
#include "core/parts/parts_recognizer.hpp"

namespace haptoscope::app {

Result<recording::RequestSource> parts_request_source(const std::string& db_path, std::uint64_t seed) {
  auto db = database::load_database(db_path);
  if (!db) return db.error();
  auto objects = std::make_shared<database::Database>(std::move(*db));
  auto part_db = parts::load_part_database(*objects, db_path);
  if (!part_db) return part_db.error();
  auto parts_db = std::make_shared<parts::PartDatabase>(std::move(*part_db));
  auto recognizer = std::make_shared<parts::PartsRecognizer>(*parts_db, parts::PartsParams{}, seed);
  return recording::RequestSource(
      [objects, parts_db, recognizer](
          int step, const mapping::CumulativeEdges& edges,
          const geometry::Cloud& believed_cloud) -> std::optional<exploration::ExplorationRequest> {
        const geometry::Cloud cloud =
            geometry::voxel_grid_filter(believed_cloud, recognizer->params().filter.voxel_leaf);
        return recognizer->step({step, &edges, &cloud, nullptr}).request;
      });
}

}  // namespace haptoscope::app
