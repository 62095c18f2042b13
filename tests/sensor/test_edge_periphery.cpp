// Contact peripheries among Tactile-Image edges (core/sensor/edge_periphery.hpp, docs/parts.md
// "Session 8"): the inward compression rise of a face that ends at an object edge (flat: 0) and of a
// contact that ends where a cylinder curves away from the pad (analytic parabola), and the filter.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/sensor/edge_periphery.hpp"
#include "core/sensor/sensor_layouts.hpp"
#include "core/sensor/tactile_edges.hpp"

namespace haptoscope::sensor {
namespace {

// 27 rows x 12 cols; row r runs along pad x, col c along pad y.
SensorLayout hi_res() { return make_pad_layout(PadKind::hi_res, 0, "pad"); }

// Compression that depends on the column only: f(col) for every row.
std::vector<double> by_column(const SensorLayout& l, auto&& f) {
  std::vector<double> c(static_cast<std::size_t>(l.rows * l.cols), 0.0);
  for (int r = 0; r < l.rows; ++r)
    for (int col = 0; col < l.cols; ++col) c[static_cast<std::size_t>(r * l.cols + col)] = f(col);
  return c;
}

TactileEdge2d column_edge(const SensorLayout& l, int col) {
  TactileEdge2d e;
  for (int r = 0; r < l.rows; ++r) e.sensels.push_back(r * l.cols + col);
  return e;
}

// A pad on a face that ends at an edge: columns 0..5 pressed evenly, nothing beyond.
double face(int col) { return col <= 5 ? 0.6 : 0.0; }
// A pad on a cylinder (axis along the rows, over column 0): the compression falls off as the surface
// curves away from the pad, c = 0.9 - 0.02 col^2 (a parabola), until the contact threshold cuts it
// after column 5 (c(5) = 0.4, then 0).
double cylinder(int col) { return col <= 5 ? 0.9 - 0.02 * col * col : 0.0; }

TEST(EdgePeriphery, AFaceEndingAtAnEdgeDoesNotRiseInward) {
  const SensorLayout l = hi_res();
  const auto c = by_column(l, face);
  // The gradient at column 5 points exactly along -col (constant rows): 3 sensels in is column 2.
  EXPECT_DOUBLE_EQ(inward_compression_rise(c, l, column_edge(l, 5)), face(2) - face(5));
  EXPECT_DOUBLE_EQ(inward_compression_rise(c, l, column_edge(l, 5)), 0.0);
}

TEST(EdgePeriphery, AContactEndingOnACurvedSurfaceRisesInwardAsTheParabola) {
  const SensorLayout l = hi_res();
  const auto c = by_column(l, cylinder);
  const double expected = cylinder(2) - cylinder(5);  // 0.02 (25 - 4) = 0.42
  EXPECT_NEAR(inward_compression_rise(c, l, column_edge(l, 5)), expected, 1e-12);
  EXPECT_NEAR(expected, 0.42, 1e-12);
  // Another distance: column 5 - k.
  EXPECT_NEAR(inward_compression_rise(c, l, column_edge(l, 5), 1), cylinder(4) - cylinder(5), 1e-12);
}

TEST(EdgePeriphery, SamplesOutsideTheImageAndFlatSenselsDoNotCount) {
  const SensorLayout l = hi_res();
  // Column 1's inward sample (3 sensels along -col) is column -2: outside the image, nothing counts.
  EXPECT_DOUBLE_EQ(inward_compression_rise(by_column(l, cylinder), l, column_edge(l, 1)), 0.0);
  // A uniform image has no gradient anywhere.
  EXPECT_DOUBLE_EQ(inward_compression_rise(by_column(l, [](int) { return 0.5; }), l, column_edge(l, 4)), 0.0);
  // Mixed: rows 0..13 on the face, rows 14..26 on the cylinder; the edge takes column 5's sensels away
  // from the seam (rows 0..11 and 16..26, whose Sobel windows and inward samples see one image only):
  // the mean of the two rises, weighted by their sensel counts.
  std::vector<double> c = by_column(l, face);
  for (int r = 14; r < l.rows; ++r)
    for (int col = 0; col < l.cols; ++col) c[static_cast<std::size_t>(r * l.cols + col)] = cylinder(col);
  TactileEdge2d mixed;
  for (int r = 0; r < l.rows; ++r)
    if (r <= 11 || r >= 16) mixed.sensels.push_back(r * l.cols + 5);
  const double by_hand = (12 * (face(2) - face(5)) + 11 * (cylinder(2) - cylinder(5))) / 23.0;
  EXPECT_NEAR(inward_compression_rise(c, l, mixed), by_hand, 1e-12);
  // A wrong-sized image gives 0, not an out-of-range read.
  EXPECT_DOUBLE_EQ(inward_compression_rise(std::vector<double>(5, 0.5), l, column_edge(l, 5)), 0.0);
}

TEST(EdgePeriphery, TheFilterDropsThePeripheryAndKeepsTheObjectEdge) {
  const SensorLayout l = hi_res();
  const auto face_image = by_column(l, face), cyl_image = by_column(l, cylinder);
  const auto face_edges = detect_edges(face_image, l);
  const auto cyl_edges = detect_edges(cyl_image, l);
  ASSERT_EQ(face_edges.size(), 1u);
  ASSERT_EQ(cyl_edges.size(), 1u);  // Canny finds the periphery: 0.4 -> 0 is a step
  EXPECT_EQ(drop_contact_peripheries(face_edges, face_image, l, 0.05).size(), 1u);
  EXPECT_TRUE(drop_contact_peripheries(cyl_edges, cyl_image, l, 0.05).empty());
  // max_rise >= 1 keeps every edge (the behaviour without the test); order and content unchanged.
  const auto kept = drop_contact_peripheries(cyl_edges, cyl_image, l, 1.0);
  ASSERT_EQ(kept.size(), 1u);
  EXPECT_EQ(kept[0].sensels, cyl_edges[0].sensels);
  // The rise is the decision: a threshold just above it keeps the edge.
  const double rise = inward_compression_rise(cyl_image, l, cyl_edges[0]);
  EXPECT_GT(rise, 0.3);
  EXPECT_EQ(drop_contact_peripheries(cyl_edges, cyl_image, l, rise + 1e-9).size(), 1u);
  EXPECT_TRUE(drop_contact_peripheries(cyl_edges, cyl_image, l, rise - 1e-9).empty());
}

}  // namespace
}  // namespace haptoscope::sensor
