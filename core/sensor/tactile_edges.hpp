#pragma once
// Edges on Tactile Images (METHOD.md §1, thesis §8.2, §8.3): the Tactile Image as a gray image of
// sensel compressions, Canny + Sobel (OpenCV, inside tactile_edges.cpp only), and per 2-D edge its
// sensels, its end points and the 2-D propagation direction of each end point; then the same edge in
// the world frame through the sensor model (Eq 3.1-3.3).
//
// These structs are plain values for the viewer (drawn over Tactile Images) and the explorer.
// Image coordinates: sensel j = row * cols + col; in the pad frame row runs along +x and col along +y
// (sensor_layouts.hpp), so a 2-D direction (dx, dy) is in pad-frame metres, not in sensel steps.

#include <Eigen/Core>
#include <vector>

#include "core/geometry/pose.hpp"
#include "core/sensor/sensor_model.hpp"
#include "core/sensor/sensor_types.hpp"

namespace haptoscope::sensor {

// The thesis names Canny and Sobel but gives no thresholds; these are this project's (Decision,
// docs/parts.md). Gradients are Sobel gradients of the smoothed compression image (compression in
// [0, 1] per sensel, 0 for sensels under the contact threshold): without smoothing a clean step of
// height d gives magnitude 4 d. The defaults find a 0.45 step in > 99 % of hi-res images under the
// ground preset's 20 % noise (sigma_z 0.8 mm = 0.2 compression) with < 0.1 spurious edges per image.
struct EdgeDetectionParams {
  double contact_threshold = 0.1;  // sensel in contact iff e_j > contact_threshold * e_max (§1)
  double canny_low = 0.75;         // Canny hysteresis low threshold on the Sobel magnitude
  double canny_high = 1.5;         // Canny hysteresis high threshold on the Sobel magnitude
  double blur_sigma = 0.8;         // Gaussian smoothing (sensels) before Sobel, Canny's first stage; 0 = off
  int sobel_aperture = 3;          // Sobel kernel size (3, 5 or 7) for Canny and the gradient direction
  int min_edge_sensels = 4;        // an edge with fewer sensels is dropped as noise
  int direction_mask = 3;          // half size (sensels) of the square mask around an end point whose
                                   // edge sensels give its propagation direction (§8.2 "mask filters")
};

// An end point: an edge sensel with exactly one 8-connected edge neighbour (§8.2).
struct EdgeEndPoint2d {
  int sensel = 0;
  Eigen::Vector2d direction = Eigen::Vector2d::Zero();  // unit, pad-frame (x, y): where the edge goes on
  bool on_border = false;  // the end sensel is within one sensel of the image border: the edge
                           // likely continues beyond the pad
};

struct TactileEdge2d {
  std::vector<int> sensels;                // edge sensels (all in contact), breadth-first from the first
                                           // end point (along the edge for a simple edge)
  std::vector<EdgeEndPoint2d> end_points;  // 0 for a closed edge, 2 for a simple one, more if branched
};

// Compression per sensel as the robot infers it (Eq 3.1 on the rising part: c = e_j / e_max, at most 1),
// 0 for sensels with e_j <= contact_threshold * e_max. Row-major, rows * cols values.
[[nodiscard]] std::vector<double> compression_image(const TactileImage& image, const SensorLayout& layout,
                                                    double contact_threshold);

// Edges of a compression image (rows x cols, row-major, values in [0, 1], 0 = no contact):
//  1. Gaussian smoothing (blur_sigma, 3x3 or 5x5) and Sobel gradients, both with a replicated border:
//     the image border itself is never an edge;
//  2. Canny non-maximum suppression and hysteresis on those gradients;
//  3. an edge sensel not in contact is replaced by its 8-neighbours in contact that lie up its Sobel
//     gradient (within 67.5 deg of it), so that edge sensels always carry a contact point;
//  4. Zhang-Suen thinning to one-sensel-wide curves, then 8-connected components = edges;
//  5. end points (exactly one connected edge neighbour); the direction of an end point (the "mask
//     filter" of §8.2) is the principal axis of the edge's sensels inside the direction_mask square
//     around it (metric positions), signed from their mean towards the end point.
// `layout` gives the sensel positions for metric directions (only rows, cols and sensel_xy are used).
[[nodiscard]] std::vector<TactileEdge2d> detect_edges(const std::vector<double>& compression,
                                                      const SensorLayout& layout,
                                                      const EdgeDetectionParams& params = {});

// compression_image then detect_edges.
[[nodiscard]] std::vector<TactileEdge2d> detect_edges(const TactileImage& image, const SensorLayout& layout,
                                                      const EdgeDetectionParams& params = {});

struct EdgeEndPoint3d {
  int sensel = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();   // world: the end sensel's contact point (Eq 3.3)
  Eigen::Vector3d direction = Eigen::Vector3d::Zero();  // world unit vector: R_world_sensor (dx, dy, 0)
  bool on_border = false;
};

struct TactileEdge3d {
  std::vector<int> sensels;  // as in TactileEdge2d
  geometry::Cloud points;    // world contact point of each sensel, same order (Eq 3.1-3.3)
  std::vector<EdgeEndPoint3d> end_points;
};

// Each 2-D edge of `image` in the world frame: contact points of its sensels through the sensor model
// and image.T_world_sensor (Eq 3.3), end point directions rotated into the world. Sensels that give no
// contact point under `model` are skipped; an edge left with no point is dropped.
[[nodiscard]] std::vector<TactileEdge3d> edges_to_world(const std::vector<TactileEdge2d>& edges,
                                                        const TactileImage& image, const SensorLayout& layout,
                                                        const SensorModelParams& model,
                                                        unsigned long long noise_seed = 0);

}  // namespace haptoscope::sensor
