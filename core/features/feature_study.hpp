#pragma once
// The thesis's feature study (§4.1): FPFH, PFH, SHOT and Spin Images of the 19 basic shapes of nine
// primitives (cubes of 5 and 10 cm; cylinders of radii 3, 5, 10 cm and height 5 cm; spheres of radii
// 3, 5, 10, 15 cm), compared by the Euclidean distances between the shapes' mean feature vectors.
// Plain interface: meshes come in as vertices and triangles (the app loads them), no PCL here.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "core/common/result.hpp"
#include "core/features/descriptors.hpp"

namespace haptoscope::features {

struct SurfaceMesh {
  std::vector<Eigen::Vector3d> vertices;   // metres
  std::vector<Eigen::Vector3i> triangles;  // counter-clockwise = outward
};

enum class Primitive { cube, cylinder, sphere };

// One primitive, centred at the origin (bounding-box centre); a cylinder's axis is z (OpenSCAD's).
// Its dimensions are read from the mesh's bounding box.
struct StudyObject {
  std::string name;  // e.g. "cube_5cm" (manifest name)
  Primitive shape = Primitive::cube;
  SurfaceMesh mesh;
};

enum class RegionKind {
  cube_face,
  cube_edge,
  cube_vertex,
  cylinder_curved,
  cylinder_planar,
  cylinder_edge,
  sphere
};

// A basic shape: a few exact surface points of one kind on one object, where the descriptor is taken.
struct StudyRegion {
  std::string name;        // e.g. "cube 5cm edge", "cyl r3cm curved", "sphere r15cm"
  std::size_t object = 0;  // index into the objects given to the study
  RegionKind kind = RegionKind::cube_face;
  double size = 0.0;                     // cube side or cylinder / sphere radius (m)
  std::vector<Eigen::Vector3d> anchors;  // points on the surface (object frame)
  std::vector<Eigen::Vector3d> outward;  // unit outward direction at each anchor (normal orientation)
};

struct FeatureStudyParams {
  double normal_radius = 0.010;   // 1 cm (§4.1)
  double feature_radius = 0.015;  // 1.5 cm (§4.1): the largest expected contact patch radius
  int points_per_region = 5;      // anchors per basic shape (cubes have at most 6 faces / 8 vertices)
  double sample_spacing = 0.001;  // surface samples: area / spacing^2 points, area-weighted random
  std::uint64_t seed = 1;         // sampling seed: same seed, same result
  int threads = 0;                // OpenMP threads for normals, FPFH and SHOT (0 = all cores)
};

// The regions of one object, in the order face, edge, vertex (cube); curved, planar, edge (cylinder);
// surface (sphere). Error when the mesh does not look like its primitive (e.g. a "cube" whose sides
// differ by more than 2 %, a cylinder whose x and y extents differ) or is too small for the radii.
[[nodiscard]] Result<std::vector<StudyRegion>> study_regions(const StudyObject& object,
                                                             std::size_t object_index,
                                                             const FeatureStudyParams& params);

struct DescriptorStudy {
  Descriptor descriptor = Descriptor::fpfh;
  std::vector<std::vector<double>> region_means;  // mean feature vector per region
  std::vector<double> region_spread;  // mean distance of a region's samples to its mean (noise level)
  Eigen::MatrixXd distances;          // Euclidean distances between region means (regions x regions)
  double seconds = 0.0;               // wall time of the descriptor over all regions (not deterministic)
};

struct FeatureStudyResult {
  std::vector<StudyRegion> regions;
  std::vector<DescriptorStudy> descriptors;  // in kAllDescriptors order
  std::size_t support_points = 0;            // surface points used (sum over objects)
};

// For every object: samples the mesh surface, keeps the points within normal_radius + 2 feature_radius
// of an anchor (all that FPFH's two-ring support and the normals need), adds the anchors themselves,
// estimates normals (PCA within normal_radius, oriented outward by the mesh winding / the anchors'
// outward directions), computes every descriptor at the anchors within feature_radius and averages
// them per region. Then the distance matrix per descriptor. Deterministic for a given seed.
[[nodiscard]] Result<FeatureStudyResult> run_feature_study(const std::vector<StudyObject>& objects,
                                                           const FeatureStudyParams& params = {});

// Euclidean distances between all pairs of equally long vectors (symmetric, zero diagonal).
// Throws std::invalid_argument when the lengths differ.
[[nodiscard]] Eigen::MatrixXd distance_matrix(const std::vector<std::vector<double>>& vectors);

// The other region nearest to region i (i itself when there is no other).
[[nodiscard]] std::size_t nearest_other(const Eigen::MatrixXd& distances, std::size_t i);

// The comparisons §4.1 discusses, as mean distances divided by the matrix maximum (the heat-map colour
// value: 0 = bright yellow = alike, 1 = dull red = most distinct). NaN when the regions are missing.
struct ThesisComparisons {
  double cylinder_curved_radii = 0.0;   // curved cylinder surfaces of different radii, pairwise
  double cylinder_edge_radii = 0.0;     // cylinder rim edges of different radii, pairwise
  double sphere_radii = 0.0;            // spheres of different radii, pairwise
  double large_sphere_vs_plane = 0.0;   // the largest sphere vs every planar face (cube, cylinder)
  double cylinder_vs_cube_edges = 0.0;  // cylinder rim edges vs straight cube edges
  double within_region = 0.0;           // mean region spread / max: differences below this are noise
};
[[nodiscard]] ThesisComparisons thesis_comparisons(const std::vector<StudyRegion>& regions,
                                                   const DescriptorStudy& study);

// Pearson correlation of the upper triangles of two equally sized distance matrices (each divided by
// its maximum first); NaN for fewer than 2 pairs or a constant matrix.
[[nodiscard]] double matrix_correlation(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b);

}  // namespace haptoscope::features
