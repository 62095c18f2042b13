// One Batch RANSAC call (METHOD.md §4) with the thesis parameters (N = 15, R = 200, W = 3000) on a
// database of ~10 manifest objects and a 300-point input patch of one of them; per-stage breakdown
// (features, pruning, registration, evaluation) and the recognition outcome are printed.
//
//   bench_batch_ransac [--db FILE.hdb] [--objects K] [--repeats N] [--threads T]
// Without --db the first K (10) manifest objects are built once into
// $TMPDIR/haptoscope_bench_batch_ransac_K.hdb (reused while the inputs are unchanged).

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "core/assets/manifest.hpp"
#include "core/database/database.hpp"
#include "core/database/database_build.hpp"
#include "core/geometry/voxel_grid.hpp"
#include "core/recognition/batch_ransac.hpp"

namespace {

using namespace haptoscope;
using geometry::Cloud;
using geometry::Pose;
using geometry::Vec3;

double pose_error(const Cloud& pts, const Pose& a, const Pose& b) {  // METHOD.md §11
  double s = 0.0;
  for (const Vec3& p : pts) s += (a * p - b * p).norm();
  return s / static_cast<double>(pts.size());
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  std::string db_path;
  int objects = 10, repeats = 5, threads = 2;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--db")
      db_path = argv[i + 1];
    else if (a == "--objects")
      objects = std::atoi(argv[i + 1]);
    else if (a == "--repeats")
      repeats = std::atoi(argv[i + 1]);
    else if (a == "--threads")
      threads = std::atoi(argv[i + 1]);
  }
  if (db_path.empty()) {
    db_path = (std::filesystem::temp_directory_path() /
               ("haptoscope_bench_batch_ransac_" + std::to_string(objects) + ".hdb"))
                  .string();
    auto inputs = database::inputs_from_manifest(assets::default_manifest_path());
    if (!inputs) {
      std::fprintf(stderr, "manifest: %s\n", inputs.error().message.c_str());
      return 1;
    }
    auto list = inputs.value();
    if (static_cast<int>(list.size()) > objects) list.resize(static_cast<std::size_t>(objects));
    const auto t0 = std::chrono::steady_clock::now();
    auto built = database::build_database(list, database::DatabaseParams{}, db_path);
    if (!built) {
      std::fprintf(stderr, "build: %s\n", built.error().message.c_str());
      return 1;
    }
    std::printf("database %s: %zu built, %zu unchanged (%.1f s)\n", db_path.c_str(), built.value().built,
                built.value().unchanged,
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  auto loaded = database::load_database(db_path);
  if (!loaded) {
    std::fprintf(stderr, "load: %s\n", loaded.error().message.c_str());
    return 1;
  }
  const database::Database& db = loaded.value();
  std::printf("database: %zu objects, %zu features\n", db.objects.size(), db.feature_index.size());
  if (db.objects.empty()) return 1;

  // Input: the 300 points nearest to a surface point of the middle object, at the 5 mm PC_cum leaf.
  const int truth_object = static_cast<int>(db.objects.size() / 2);
  const database::ObjectModel& model = db.objects[static_cast<std::size_t>(truth_object)].model;
  const Cloud voxels = geometry::voxel_grid_filter(model.fine_points, 0.005);
  const Vec3 seed_point = voxels.front();
  std::vector<std::pair<double, int>> by_distance;
  for (int i = 0; i < static_cast<int>(voxels.size()); ++i)
    by_distance.emplace_back((voxels[static_cast<std::size_t>(i)] - seed_point).norm(), i);
  std::sort(by_distance.begin(), by_distance.end());
  const Pose truth = geometry::pose_from_xyz_rpy(0.45, -0.05, 0.2, 0.4, -0.3, 1.2);
  Cloud input;
  for (std::size_t i = 0; i < std::min<std::size_t>(300, by_distance.size()); ++i)
    input.push_back(truth * voxels[static_cast<std::size_t>(by_distance[i].second)]);
  const Cloud free;

  recognition::RecognitionParams params;  // thesis defaults: N = 15, R = 200, W = 3000
  std::printf("input: %zu points of \"%s\"; N = %d, R = %d, W = %d, threads = %d\n", input.size(),
              db.objects[static_cast<std::size_t>(truth_object)].info.name.c_str(), params.num_triplets,
              params.registrations_per_triplet, params.pruning_neighbours, threads);

  std::vector<double> total, feat, prune, reg, eval;
  for (int r = 0; r < repeats; ++r) {
    recognition::BatchRansacStats st;
    const auto hyps = recognition::batch_ransac({input, free}, db, params, static_cast<std::uint64_t>(r + 1),
                                                nullptr, &st, threads);
    total.push_back(st.total_s);
    feat.push_back(st.features_s);
    prune.push_back(st.pruning_s);
    reg.push_back(st.registration_s);
    eval.push_back(st.evaluation_s);
    int rank = -1;
    for (std::size_t i = 0; i < hyps.size() && rank < 0; ++i)
      if (hyps[i].object == truth_object) rank = static_cast<int>(i);
    std::printf(
        "run %d: %.1f ms, %zu hypotheses (%d failed samples), top-1 \"%s\" w=%.4f, first correct at rank %d, "
        "pose "
        "error of top correct %.1f mm\n",
        r, 1e3 * st.total_s, hyps.size(), st.failed_registrations,
        hyps.empty() ? "-" : db.objects[static_cast<std::size_t>(hyps.front().object)].info.name.c_str(),
        hyps.empty() ? 0.0 : hyps.front().weight(), rank,
        rank < 0 ? -1.0
                 : 1e3 * pose_error(model.fine_points, truth,
                                    hyps[static_cast<std::size_t>(rank)].T_world_object));
  }
  std::printf(
      "\nmedian of %d runs (ms): total %.1f (wall) | features %.1f (wall) | pruning %.1f | registration %.1f "
      "| evaluation %.1f (CPU, summed over threads)\n",
      repeats, 1e3 * median(total), 1e3 * median(feat), 1e3 * median(prune), 1e3 * median(reg),
      1e3 * median(eval));
  return 0;
}
