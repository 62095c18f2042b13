// haptoscope features edges: Canny + Sobel edges of a session's Tactile Images (thesis §8.2) as PNG
// figures (Fig. 8.3 style) and a per-step listing; the cumulative edges after each step (§8.3).

#include <cstdio>
#include <filesystem>

#include "app/cli_args.hpp"
#include "app/features_parts.hpp"
#include "core/features/tactile_edge_figure.hpp"
#include "core/mapping/cumulative_edges.hpp"
#include "core/sensor/tactile_edges.hpp"
#include "core/session/session_store.hpp"

namespace haptoscope::app {

namespace {

namespace fs = std::filesystem;

const std::vector<FlagSpec> kEdgeFlags = {
    {"session", true, "FILE: the .hsession to read (required)"},
    {"out", true, "DIR: where the PNG figures go (default: no figures, listing only)"},
    {"per-figure", true, "N: Tactile Images per PNG (default 8)"},
    {"help", false, "this text"},
};

constexpr const char* kEdgeSynopsis = "haptoscope features edges --session FILE [--out DIR] [--per-figure N]";

}  // namespace

int features_edges(const std::vector<std::string>& args) {
  auto a = parse_args(args, kEdgeFlags, "features edges");
  if (!a) {
    std::fprintf(stderr, "haptoscope: %s\n", a.error().message.c_str());
    return 2;
  }
  if (a->has("help")) {
    std::printf("%s", usage_of(kEdgeSynopsis, kEdgeFlags).c_str());
    return 0;
  }
  const auto session_path = a->get("session");
  if (!session_path) {
    std::fprintf(stderr, "haptoscope: features edges: --session FILE is required\n");
    return 2;
  }
  int per_figure = 8;
  if (auto s = a->get("per-figure")) {
    auto v = parse_integer(*s, "per-figure");
    if (!v || *v < 1 || *v > 64) {
      std::fprintf(stderr, "haptoscope: --per-figure: expected 1..64, got %s\n", s->c_str());
      return 2;
    }
    per_figure = static_cast<int>(*v);
  }
  const std::string out_dir = a->get("out").value_or("");
  auto session = session::read_session(*session_path);
  if (!session) {
    std::fprintf(stderr, "haptoscope: %s\n", session.error().message.c_str());
    return 1;
  }
  if (!out_dir.empty()) {
    std::error_code ec;
    fs::create_directories(out_dir, ec);
    if (ec) {
      std::fprintf(stderr, "haptoscope: %s: cannot create the directory: %s\n", out_dir.c_str(),
                   ec.message().c_str());
      return 1;
    }
  }
  const sensor::EdgeDetectionParams detection;
  sensor::SensorModelParams model;
  model.contact_threshold = detection.contact_threshold;
  mapping::CumulativeEdges cumulative;
  std::vector<features::TactileEdgePanel> panels;
  int figure = 0;
  auto flush = [&]() -> bool {
    if (panels.empty() || out_dir.empty()) return true;
    const std::string path = (fs::path(out_dir) / ("edges_" + std::to_string(figure++) + ".png")).string();
    if (Status s = features::write_tactile_edge_figure(path, panels); !s) {
      std::fprintf(stderr, "haptoscope: %s\n", s.error().message.c_str());
      return false;
    }
    std::printf("wrote %s\n", path.c_str());
    panels.clear();
    return true;
  };
  std::printf("%s: %zu steps\n", session_path->c_str(), session->steps.size());
  std::printf("%5s %6s %7s %6s %10s %12s  %s\n", "step", "sensor", "contact", "edges", "end points",
              "cumulative", "action");
  for (const session::Step& step : session->steps) {
    for (const sensor::TactileImage& image : step.images) {
      const session::SensorLayout* layout = nullptr;
      for (const auto& l : session->sensors)
        if (l.id == image.sensor_id) layout = &l;
      if (layout == nullptr) continue;
      features::TactileEdgePanel panel;
      panel.layout = *layout;
      panel.compression = sensor::compression_image(image, *layout, detection.contact_threshold);
      panel.edges = sensor::detect_edges(panel.compression, *layout, detection);
      cumulative.add(sensor::edges_to_world(panel.edges, image, *layout, model), step.index);
      int contact = 0, ends = 0;
      for (double c : panel.compression) contact += c > 0.0 ? 1 : 0;
      for (const auto& e : panel.edges) ends += static_cast<int>(e.end_points.size());
      std::printf("%5d %6d %7d %6zu %10d %12zu  %s\n", step.index, image.sensor_id, contact,
                  panel.edges.size(), ends, cumulative.edges().size(), step.action.c_str());
      panel.title = "step " + std::to_string(step.index) + " " + step.action.substr(0, step.action.find(';'));
      panels.push_back(std::move(panel));
      if (static_cast<int>(panels.size()) == per_figure && !flush()) return 1;
    }
  }
  if (!flush()) return 1;
  std::printf("cumulative edges: %zu\n", cumulative.edges().size());
  for (const mapping::CumulativeEdge& e : cumulative.edges()) {
    int unexplored = 0;
    for (const auto& x : e.end_points) unexplored += x.explored ? 0 : 1;
    std::printf("  edge %d: %zu points, %zu end points, steps %d-%d, %d observations\n", e.id,
                e.points.size(), e.end_points.size(), e.first_step, e.last_step, e.observations);
  }
  return 0;
}

}  // namespace haptoscope::app
