#pragma once
// Contact peripheries among the Tactile-Image edges (not in the thesis; a project choice, docs/parts.md
// "Session 8"). Canny fires wherever the compression image steps to zero, which is an object edge only
// when the surface ends there: a pad lying on a face that ends at an edge is compressed about evenly up
// to the edge, while on a curved surface (a cylinder's side, a cone, a rim's neighbourhood) the contact
// ends where the surface curves away from the pad and the compression rises inward from the boundary.
// Measured on the 20 closed-loop sessions (bench_parts_edge_truth): of the edges on the round-rim
// objects 145 of 187 lie > 5 mm from every mesh edge (median 30 mm: the smooth sides), and the mean
// compression 3 sensels inward minus that at the edge is > 0.05 for 72 % of them against 14-21 % of the
// true edges.

#include <vector>

#include "core/sensor/sensor_types.hpp"
#include "core/sensor/tactile_edges.hpp"

namespace haptoscope::sensor {

// The mean, over the edge's sensels, of c(s + k u) - c(s): the compression `distance` sensels up the
// compression gradient u (Sobel 3x3 of `compression`, replicated border, rounded to the nearest
// sensel) minus the compression at the edge sensel s. Sensels with a zero gradient, or whose inward
// sample leaves the image, do not count; 0 when none counts. `compression`: rows x cols, row-major.
[[nodiscard]] double inward_compression_rise(const std::vector<double>& compression,
                                             const SensorLayout& layout, const TactileEdge2d& edge,
                                             int distance = 3);

// The edges whose inward_compression_rise is at most max_rise (order kept). max_rise >= 1 keeps every
// edge (compression lies in [0, 1]).
[[nodiscard]] std::vector<TactileEdge2d> drop_contact_peripheries(std::vector<TactileEdge2d> edges,
                                                                  const std::vector<double>& compression,
                                                                  const SensorLayout& layout,
                                                                  double max_rise);

// compression_image, detect_edges, then drop_contact_peripheries (the parts' edges, parts_engine.hpp).
[[nodiscard]] std::vector<TactileEdge2d> detect_edges_without_peripheries(const TactileImage& image,
                                                                          const SensorLayout& layout,
                                                                          const EdgeDetectionParams& params,
                                                                          double max_rise);

}  // namespace haptoscope::sensor
