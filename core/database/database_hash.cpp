// Model and content hashes (database.hpp): SHA-256 over the stored bytes, so a hash computed at
// build time equals one recomputed from a loaded database.

#include <algorithm>

#include "core/database/blob_codec.hpp"
#include "core/database/database.hpp"
#include "core/database/sha256.hpp"

namespace haptoscope::database {

std::string model_hash(const ObjectModel& m) {
  Sha256 h;
  h.update("haptoscope-model/2");
  const auto blob = [&](const std::vector<std::uint8_t>& b) {
    h.update_u64(b.size());
    h.update(b);
  };
  blob(encode_points(m.fine_points));
  blob(encode_points(m.fine_normals));
  blob(encode_points(m.coarse_points));
  blob(encode_points(m.coarse_normals));
  blob(encode_features(m.features));
  const geometry::DistanceField& df = m.distance_field;
  h.update_f64(df.params().resolution);
  h.update_f64(df.params().margin);
  h.update_f64(df.params().max_distance);
  for (int i = 0; i < 3; ++i) h.update_f64(df.origin()[i]);
  for (int i = 0; i < 3; ++i) h.update_u64(static_cast<std::uint64_t>(df.dims()[i]));
  blob(encode_u16(df.values()));
  h.update_f64(m.coverage);
  h.update_f64(m.reachable);
  h.update_f64(m.coverage_of_reachable);
  return h.hex();
}

std::string content_hash(const std::vector<ObjectInfo>& objects) {
  std::vector<const ObjectInfo*> sorted;
  for (const auto& o : objects) sorted.push_back(&o);
  std::sort(sorted.begin(), sorted.end(),
            [](const ObjectInfo* a, const ObjectInfo* b) { return a->name < b->name; });
  Sha256 h;
  h.update("haptoscope-database-content/1");
  for (const ObjectInfo* o : sorted) {
    h.update_u64(o->name.size());
    h.update(o->name);
    h.update(o->model_hash);
  }
  return h.hex();
}

}  // namespace haptoscope::database
