// Which Tactile-Image edges (thesis §8.2) lie on a true edge of the object (issue 6, docs/parts.md
// "Session 8"): for every recorded session with ground truth, every 2-D edge of every image, one row
//   run step sensels on_edge c_edge c_near c_max  [name]
// on_edge: share of the edge's world points (Eq 3.3) within 5 mm of a part edge of the true object at
// the true pose (the part database's edge points: the mesh's sharp edges); c_edge: mean compression of
// the edge's sensels; c_near: mean compression of the contact sensels within 2 sensels of the edge
// (edge sensels excluded); c_max: the image's largest compression; median_mm: the median distance of
// its world points to the nearest true part edge; p0..p4: the mean compression k = 0..4 sensels up the
// compression gradient from the edge's sensels; ends: its end point count; rise:
// sensor::inward_compression_rise (what the parts' periphery test drops above part_edge_max_rise).
//
//   bench_parts_edge_truth --db DB SESSION...

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <set>
#include <string>
#include <vector>

#include "core/geometry/kd_tree.hpp"
#include "core/parts/part_database.hpp"
#include "core/sensor/edge_periphery.hpp"
#include "core/sensor/tactile_edges.hpp"
#include "core/session/session_store.hpp"

using namespace haptoscope;

int main(int argc, char** argv) {
  std::string db_path;
  std::vector<std::string> sessions;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--db" && i + 1 < argc)
      db_path = argv[++i];
    else
      sessions.push_back(a);
  }
  if (db_path.empty() || sessions.empty())
    return std::fprintf(stderr, "usage: bench_parts_edge_truth --db DB SESSION...\n"), 2;
  auto db = database::load_database(db_path);
  if (!db) return std::fprintf(stderr, "%s\n", db.error().message.c_str()), 1;
  auto part_db = parts::load_part_database(*db, db_path);
  if (!part_db) return std::fprintf(stderr, "%s\n", part_db.error().message.c_str()), 1;
  std::printf("run object step sensels on_edge c_edge c_near c_max median_mm p0 p1 p2 p3 p4 ends rise\n");
  for (std::size_t run = 0; run < sessions.size(); ++run) {
    auto session = session::read_session(sessions[run]);
    if (!session) return std::fprintf(stderr, "%s\n", session.error().message.c_str()), 1;
    if (!session->has_ground_truth || session->ground_truth.T_world_object.empty())
      return std::fprintf(stderr, "%s: no ground truth\n", sessions[run].c_str()), 1;
    const auto truth_index = db->find(session->ground_truth.object);
    if (!truth_index)
      return std::fprintf(stderr, "%s: object not in the database\n", sessions[run].c_str()), 1;
    geometry::Cloud true_edges;  // object frame
    for (int part : part_db->of_object[*truth_index]) {
      const auto& pi = part_db->info[static_cast<std::size_t>(part)];
      for (const auto& e : pi.edge_points) true_edges.push_back(pi.T_object_part * e);
    }
    const geometry::KdTree edge_tree(true_edges);
    sensor::EdgeDetectionParams detection;
    sensor::SensorModelParams model;
    model.contact_threshold = detection.contact_threshold;
    for (const session::Step& step : session->steps) {
      if (!step.valid) continue;
      const auto k =
          std::min(static_cast<std::size_t>(step.index), session->ground_truth.T_world_object.size() - 1);
      const geometry::Pose T_object_world = session->ground_truth.T_world_object[k].inverse(Eigen::Isometry);
      for (const sensor::TactileImage& image : step.images) {
        const session::SensorLayout* layout = nullptr;
        for (const auto& l : session->sensors)
          if (l.id == image.sensor_id) layout = &l;
        if (layout == nullptr || !layout->used_for_contact) continue;
        const std::vector<double> c = sensor::compression_image(image, *layout, detection.contact_threshold);
        const auto edges2 = sensor::detect_edges(c, *layout, detection);
        const auto edges3 = sensor::edges_to_world(edges2, image, *layout, model);
        const double c_max = c.empty() ? 0.0 : *std::max_element(c.begin(), c.end());
        const int rows = layout->rows, cols = layout->cols;
        for (std::size_t e = 0; e < edges2.size() && e < edges3.size(); ++e) {
          const std::set<int> own(edges2[e].sensels.begin(), edges2[e].sensels.end());
          double sum_edge = 0.0;
          for (int s : edges2[e].sensels) sum_edge += c[static_cast<std::size_t>(s)];
          std::set<int> near;
          for (int s : edges2[e].sensels)
            for (int dr = -2; dr <= 2; ++dr)
              for (int dc = -2; dc <= 2; ++dc) {
                const int r = s / cols + dr, col = s % cols + dc;
                if (r < 0 || r >= rows || col < 0 || col >= cols) continue;
                const int j = r * cols + col;
                if (!own.count(j) && c[static_cast<std::size_t>(j)] > 0.0) near.insert(j);
              }
          // The compression profile inward from the edge: k = 1..4 sensels up the Sobel gradient of
          // the raw compression image, averaged over the edge's sensels (0 outside the image).
          std::array<double, 5> prof{};
          std::array<int, 5> prof_n{};
          const auto at = [&](int r, int col) {
            r = std::clamp(r, 0, rows - 1);
            col = std::clamp(col, 0, cols - 1);
            return c[static_cast<std::size_t>(r * cols + col)];
          };
          for (int sidx : edges2[e].sensels) {
            const int r0 = sidx / cols, c0 = sidx % cols;
            const double g_r = (at(r0 + 1, c0 - 1) + 2 * at(r0 + 1, c0) + at(r0 + 1, c0 + 1)) -
                               (at(r0 - 1, c0 - 1) + 2 * at(r0 - 1, c0) + at(r0 - 1, c0 + 1));
            const double g_c = (at(r0 - 1, c0 + 1) + 2 * at(r0, c0 + 1) + at(r0 + 1, c0 + 1)) -
                               (at(r0 - 1, c0 - 1) + 2 * at(r0, c0 - 1) + at(r0 + 1, c0 - 1));
            const double g = std::hypot(g_r, g_c);
            if (!(g > 1e-9)) continue;
            for (int step_k = 0; step_k <= 4; ++step_k) {
              const int r = static_cast<int>(std::lround(r0 + step_k * g_r / g));
              const int col = static_cast<int>(std::lround(c0 + step_k * g_c / g));
              if (r < 0 || r >= rows || col < 0 || col >= cols) continue;
              prof[static_cast<std::size_t>(step_k)] += c[static_cast<std::size_t>(r * cols + col)];
              ++prof_n[static_cast<std::size_t>(step_k)];
            }
          }
          for (std::size_t j = 0; j < prof.size(); ++j) prof[j] = prof_n[j] > 0 ? prof[j] / prof_n[j] : 0.0;
          double sum_near = 0.0;
          for (int j : near) sum_near += c[static_cast<std::size_t>(j)];
          int on = 0;
          std::vector<double> dist;
          for (const auto& p : edges3[e].points) {
            const double d = true_edges.empty() ? 1.0 : edge_tree.nearest(T_object_world * p).distance;
            dist.push_back(d);
            on += d < 0.005 ? 1 : 0;
          }
          std::sort(dist.begin(), dist.end());
          const double median_mm = dist.empty() ? 0.0 : 1000.0 * dist[dist.size() / 2];
          std::printf("%zu %s %d %zu %.3f %.3f %.3f %.3f %.1f %.3f %.3f %.3f %.3f %.3f %d %.3f\n", run,
                      session->ground_truth.object.c_str(), step.index, edges2[e].sensels.size(),
                      edges3[e].points.empty() ? 0.0 : static_cast<double>(on) / edges3[e].points.size(),
                      sum_edge / std::max<std::size_t>(1, edges2[e].sensels.size()),
                      near.empty() ? 0.0 : sum_near / near.size(), c_max, median_mm, prof[0], prof[1],
                      prof[2], prof[3], prof[4], static_cast<int>(edges2[e].end_points.size()),
                      sensor::inward_compression_rise(c, *layout, edges2[e]));
        }
      }
    }
  }
  return 0;
}
