// haptoscope features study: the thesis's §4.1 comparison of FPFH, PFH, SHOT and Spin Images on the
// 19 basic shapes of nine primitives, written as heat-map PNGs and CSV matrices.

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "app/cli_args.hpp"
#include "app/commands.hpp"
#include "app/features_parts.hpp"
#include "core/assets/manifest.hpp"
#include "core/features/feature_study.hpp"
#include "core/features/heatmap_figure.hpp"
#include "core/sim/mesh.hpp"

namespace haptoscope::app {

namespace {

namespace fs = std::filesystem;
using features::Descriptor;

const std::vector<FlagSpec> kStudyFlags = {
    {"manifest", true, "FILE: the nine primitives (default assets/feature_study_manifest.json)"},
    {"out", true, "DIR: where the PNG figures and CSV matrices go (default docs/figures/feature_study)"},
    {"normal-radius", true, "M: normal estimation radius in metres (default 0.01, thesis §4.1)"},
    {"feature-radius", true, "M: feature radius in metres (default 0.015, thesis §4.1)"},
    {"seed", true, "S: surface sampling seed (default 1)"},
    {"help", false, "this text"},
};

constexpr const char* kStudySynopsis =
    "haptoscope features study [--manifest FILE] [--out DIR] [--normal-radius M] [--feature-radius M] "
    "[--seed S]";

std::string default_study_manifest() {
  return (fs::path(assets::default_manifest_path()).parent_path() / "feature_study_manifest.json").string();
}

Result<features::Primitive> primitive_of(const assets::AssetEntry& e) {
  for (const std::string& tag : e.tags) {
    if (tag == "cube") return features::Primitive::cube;
    if (tag == "cylinder") return features::Primitive::cylinder;
    if (tag == "sphere") return features::Primitive::sphere;
  }
  return Error{e.name + ": no \"cube\", \"cylinder\" or \"sphere\" tag in the manifest"};
}

Result<std::vector<features::StudyObject>> load_objects(const std::string& manifest_path) {
  auto manifest = assets::load_manifest(manifest_path);
  if (!manifest) return manifest.error();
  std::vector<features::StudyObject> objects;
  for (const assets::AssetEntry& e : manifest->objects) {
    auto shape = primitive_of(e);
    if (!shape) return shape.error();
    sim::MeshLoadOptions options;
    if (!sim::parse_units(e.units, options.units))
      return Error{manifest_path + ": " + e.name + ": bad units"};
    options.fit_max_length = e.fit_max_length;
    options.center = true;
    if (!fs::exists(e.file))
      return Error{e.file +
                   ": mesh file does not exist (OpenSCAD sources are built by scripts/build-assets)"};
    auto loaded = sim::load_mesh(e.file, options);
    if (!loaded) return loaded.error();
    objects.push_back(
        {e.name, *shape, {std::move(loaded->mesh.vertices), std::move(loaded->mesh.triangles)}});
  }
  return objects;
}

Result<double> positive_metres(const ParsedArgs& a, const std::string& flag, double fallback) {
  const auto text = a.get(flag);
  if (!text) return fallback;
  auto v = parse_double(*text, flag);
  if (!v) return v.error();
  if (!(*v > 0.0) || *v > 0.5) return Error{"--" + flag + ": expected metres in (0, 0.5], got " + *text};
  return *v;
}

Status write_csv(const std::string& path, const std::vector<features::StudyRegion>& regions,
                 const Eigen::MatrixXd& d) {
  std::ofstream out(path);
  if (!out) return make_error(path, "", "cannot write");
  out << "shape";
  for (const auto& r : regions) out << ',' << r.name;
  out << '\n';
  char value[32];
  for (Eigen::Index i = 0; i < d.rows(); ++i) {
    out << regions[static_cast<std::size_t>(i)].name;
    for (Eigen::Index j = 0; j < d.cols(); ++j) {
      std::snprintf(value, sizeof value, ",%.6g", d(i, j));
      out << value;
    }
    out << '\n';
  }
  if (!out) return make_error(path, "", "write failed");
  return ok_status();
}

void print_summary(const features::FeatureStudyResult& result, const features::DescriptorStudy& s) {
  const double max = s.distances.maxCoeff();
  std::printf("\n%s (%d dimensions): max distance %.4g, %.2f s\n",
              std::string(features::descriptor_name(s.descriptor)).c_str(),
              features::descriptor_size(s.descriptor), max, s.seconds);
  std::printf("  %-18s  %-18s  %s\n", "shape", "nearest other", "distance / max");
  for (std::size_t i = 0; i < result.regions.size(); ++i) {
    const std::size_t j = features::nearest_other(s.distances, i);
    std::printf(
        "  %-18s  %-18s  %.3f\n", result.regions[i].name.c_str(), result.regions[j].name.c_str(),
        max > 0.0 ? s.distances(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) / max : 0.0);
  }
}

void print_comparisons(const features::FeatureStudyResult& result) {
  std::vector<features::ThesisComparisons> c;
  std::printf("\nthesis §4.1 comparisons: mean distance / max of each map (0 = alike, 1 = most distinct)\n");
  std::printf("  %-42s", "");
  for (const auto& s : result.descriptors) {
    std::printf("  %11s", std::string(features::descriptor_name(s.descriptor)).c_str());
    c.push_back(features::thesis_comparisons(result.regions, s));
  }
  std::printf("\n");
  const auto row = [&](const char* name, double features::ThesisComparisons::*field) {
    std::printf("  %-42s", name);
    for (const auto& x : c) std::printf("  %11.3f", x.*field);
    std::printf("\n");
  };
  row("cylinder curved surfaces, different radii", &features::ThesisComparisons::cylinder_curved_radii);
  row("cylinder edges, different radii", &features::ThesisComparisons::cylinder_edge_radii);
  row("spheres, different radii", &features::ThesisComparisons::sphere_radii);
  row("largest sphere vs planar faces", &features::ThesisComparisons::large_sphere_vs_plane);
  row("cylinder edges vs cube edges", &features::ThesisComparisons::cylinder_vs_cube_edges);
  row("within one shape (sample spread)", &features::ThesisComparisons::within_region);
  std::printf("  %-42s", "time (s)");
  for (const auto& s : result.descriptors) std::printf("  %11.2f", s.seconds);
  std::printf("\n");
  const auto& d = result.descriptors;
  for (std::size_t k = 1; k < d.size(); ++k) {
    std::printf("  correlation of the FPFH and %s maps: %.3f\n",
                std::string(features::descriptor_name(d[k].descriptor)).c_str(),
                features::matrix_correlation(d[0].distances, d[k].distances));
  }
}

int study(const std::vector<std::string>& args) {
  auto a = parse_args(args, kStudyFlags, "features study");
  if (!a) {
    std::fprintf(stderr, "haptoscope %s\n", a.error().message.c_str());
    return 2;
  }
  if (a->has("help") || !a->positional.empty()) {
    std::printf("%s", usage_of(kStudySynopsis, kStudyFlags).c_str());
    return a->has("help") ? 0 : 2;
  }
  features::FeatureStudyParams params;
  auto normal_radius = positive_metres(*a, "normal-radius", params.normal_radius);
  auto feature_radius = positive_metres(*a, "feature-radius", params.feature_radius);
  for (const auto* r : {&normal_radius, &feature_radius}) {
    if (!*r) {
      std::fprintf(stderr, "haptoscope: %s\n", r->error().message.c_str());
      return 2;
    }
  }
  params.normal_radius = *normal_radius;
  params.feature_radius = *feature_radius;
  if (auto s = a->get("seed")) {
    auto v = parse_integer(*s, "seed");
    if (!v || *v < 0) {
      std::fprintf(stderr, "haptoscope: --seed: expected a non-negative integer, got \"%s\"\n", s->c_str());
      return 2;
    }
    params.seed = static_cast<std::uint64_t>(*v);
  }
  const std::string manifest = a->get("manifest").value_or(default_study_manifest());
  const std::string out_dir = a->get("out").value_or("docs/figures/feature_study");

  auto objects = load_objects(manifest);
  if (!objects) {
    std::fprintf(stderr, "haptoscope: %s\n", objects.error().message.c_str());
    return 1;
  }
  std::printf("feature study: %zu objects from %s, normal radius %.4g m, feature radius %.4g m, seed %llu\n",
              objects->size(), manifest.c_str(), params.normal_radius, params.feature_radius,
              static_cast<unsigned long long>(params.seed));
  auto result = features::run_feature_study(*objects, params);
  if (!result) {
    std::fprintf(stderr, "haptoscope: %s\n", result.error().message.c_str());
    return 1;
  }
  std::printf("%zu basic shapes, %d points each, %zu surface points in all\n", result->regions.size(),
              params.points_per_region, result->support_points);

  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) {
    std::fprintf(stderr, "haptoscope: %s: %s\n", out_dir.c_str(), ec.message().c_str());
    return 1;
  }
  features::HeatmapFigure figure;
  for (const auto& r : result->regions) {
    figure.labels.push_back(r.name);
    figure.groups.push_back(static_cast<int>(r.object));
  }
  for (const features::DescriptorStudy& s : result->descriptors) {
    print_summary(*result, s);
    const std::string id(features::descriptor_id(s.descriptor));
    const double max = s.distances.maxCoeff();
    char line[256];
    std::snprintf(line, sizeof line, "%s (%d dimensions): distances between the %zu basic shapes",
                  std::string(features::descriptor_name(s.descriptor)).c_str(),
                  features::descriptor_size(s.descriptor), result->regions.size());
    figure.title = {line};
    std::snprintf(
        line, sizeof line,
        "Euclidean distance of mean descriptors / this map's max (%.4g); normal r %.3g m, feature r %.3g m",
        max, params.normal_radius, params.feature_radius);
    figure.title.emplace_back(line);
    figure.title.emplace_back("bright yellow = alike, dull red = distinct");
    figure.colorbar_label = "distance / max";
    figure.values = s.distances;
    const std::string png = (fs::path(out_dir) / (id + ".png")).string();
    const std::string csv = (fs::path(out_dir) / (id + ".csv")).string();
    for (const Status& st : {write_heatmap_png(figure, png), write_csv(csv, result->regions, s.distances)}) {
      if (!st) {
        std::fprintf(stderr, "haptoscope: %s\n", st.error().message.c_str());
        return 1;
      }
    }
  }
  print_comparisons(*result);
  std::printf("\nwrote %s/{fpfh,pfh,shot,spin_images}.{png,csv}\n", out_dir.c_str());
  return 0;
}

}  // namespace

int run_features(const std::vector<std::string>& args) {
  if (!args.empty() && args[0] == "study") return study({args.begin() + 1, args.end()});
  if (!args.empty() && args[0] == "edges") return features_edges({args.begin() + 1, args.end()});
  if (!args.empty() && args[0] == "rank") return features_rank({args.begin() + 1, args.end()});
  std::fprintf(stderr, "usage: haptoscope features study|edges|rank [--help]\n");
  return 2;
}

}  // namespace haptoscope::app
