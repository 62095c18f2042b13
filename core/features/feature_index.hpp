#pragma once
// One cumulative feature index over all database objects' FPFH features (Batch RANSAC pruning:
// the W nearest database features of an input feature, METHOD.md §4 step 2).
//
// Exact search by a blocked brute-force scan (features stored dimension-major in blocks of 64, so
// the distance loop vectorises), then selection of the w smallest. In 33-d a k-d tree prunes almost
// nothing for W = 3000 out of ~90k features; bench/features.cpp measures both (see the bench output).

#include <cstddef>
#include <memory>
#include <span>
#include <vector>

#include "core/features/fpfh.hpp"

namespace haptoscope::features {

struct FeatureRef {
  int object = -1;  // object index in the database
  int point = -1;   // index into that object's coarse cloud
};

struct FeatureMatch {
  FeatureRef ref;
  float distance = 0.0f;  // feature-space Euclidean distance
};

class FeatureIndex {
 public:
  FeatureIndex();  // empty
  // features[i] belongs to refs[i]; throws std::invalid_argument if the sizes differ.
  FeatureIndex(const std::vector<Fpfh>& features, std::vector<FeatureRef> refs);
  ~FeatureIndex();
  FeatureIndex(FeatureIndex&&) noexcept;
  FeatureIndex& operator=(FeatureIndex&&) noexcept;

  [[nodiscard]] std::size_t size() const;
  [[nodiscard]] const FeatureRef& ref(std::size_t i) const;  // in construction order
  // The min(w, size()) nearest features, sorted by (distance, construction order): exact search,
  // ties broken deterministically. Empty for w <= 0. Thread-safe (const, no shared scratch).
  [[nodiscard]] std::vector<FeatureMatch> nearest(const Fpfh& query, int w) const;
  // nearest(queries[i], w) for every query, from one pass over the index (each block of features is
  // read once for all queries: a Batch RANSAC triplet's three features cost one scan). Identical results.
  [[nodiscard]] std::vector<std::vector<FeatureMatch>> nearest(std::span<const Fpfh> queries, int w) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace haptoscope::features
