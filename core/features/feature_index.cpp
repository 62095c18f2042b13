#include "core/features/feature_index.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace haptoscope::features {

namespace {

constexpr std::size_t kBlock = 64;  // features per block; a block is kFpfhSize rows of kBlock floats

// Squared distances of `query` to the kBlock features of one block (dimension-major layout).
void block_distances(const float* block, const Fpfh& query, float* out) {
  float acc[kBlock] = {};
  for (std::size_t d = 0; d < static_cast<std::size_t>(kFpfhSize); ++d) {
    const float q = query[d];
    const float* row = block + d * kBlock;
    for (std::size_t j = 0; j < kBlock; ++j) {
      const float diff = row[j] - q;
      acc[j] += diff * diff;
    }
  }
  std::copy(acc, acc + kBlock, out);
}

}  // namespace

struct FeatureIndex::Impl {
  std::vector<FeatureRef> refs;
  std::vector<float> blocks;  // ceil(n / kBlock) blocks; padding lanes hold +inf-distance features
  std::size_t n_blocks = 0;
};

FeatureIndex::FeatureIndex() : impl_(std::make_unique<Impl>()) {}

FeatureIndex::FeatureIndex(const std::vector<Fpfh>& features, std::vector<FeatureRef> refs)
    : impl_(std::make_unique<Impl>()) {
  if (features.size() != refs.size()) {
    throw std::invalid_argument("FeatureIndex: " + std::to_string(features.size()) + " features but " +
                                std::to_string(refs.size()) + " refs");
  }
  impl_->refs = std::move(refs);
  impl_->n_blocks = (features.size() + kBlock - 1) / kBlock;
  // Padding lanes get a huge value so their distance never ranks; they are skipped anyway.
  impl_->blocks.assign(impl_->n_blocks * kBlock * kFpfhSize, 1e18f);
  for (std::size_t i = 0; i < features.size(); ++i) {
    float* block = impl_->blocks.data() + (i / kBlock) * kBlock * kFpfhSize;
    for (std::size_t d = 0; d < static_cast<std::size_t>(kFpfhSize); ++d)
      block[d * kBlock + i % kBlock] = features[i][d];
  }
}

FeatureIndex::~FeatureIndex() = default;
FeatureIndex::FeatureIndex(FeatureIndex&&) noexcept = default;
FeatureIndex& FeatureIndex::operator=(FeatureIndex&&) noexcept = default;

std::size_t FeatureIndex::size() const { return impl_ ? impl_->refs.size() : 0; }

const FeatureRef& FeatureIndex::ref(std::size_t i) const { return impl_->refs.at(i); }

namespace {

// The k nearest of the squared distances dist[0, n) to matches, sorted by (distance, index): the k-th
// smallest distance t (nth_element on a copy), then every index with distance < t plus those == t in
// index order up to k.
std::vector<FeatureMatch> select_nearest(const float* dist, std::size_t n, std::size_t k,
                                         const std::vector<FeatureRef>& refs) {
  thread_local std::vector<float> scratch;
  thread_local std::vector<std::uint32_t> order;
  scratch.assign(dist, dist + n);
  std::nth_element(scratch.begin(), scratch.begin() + static_cast<std::ptrdiff_t>(k - 1), scratch.end());
  const float t = scratch[k - 1];
  order.clear();
  for (std::size_t i = 0; i < n; ++i) {
    if (dist[i] < t) order.push_back(static_cast<std::uint32_t>(i));
  }
  for (std::size_t i = 0; i < n && order.size() < k; ++i) {
    if (dist[i] == t) order.push_back(static_cast<std::uint32_t>(i));
  }
  std::sort(order.begin(), order.end(), [dist](std::uint32_t a, std::uint32_t b) {
    return dist[a] < dist[b] || (dist[a] == dist[b] && a < b);
  });
  std::vector<FeatureMatch> out(k);
  for (std::size_t i = 0; i < k; ++i) out[i] = {refs[order[i]], std::sqrt(dist[order[i]])};
  return out;
}

}  // namespace

std::vector<FeatureMatch> FeatureIndex::nearest(const Fpfh& query, int w) const {
  auto all = nearest(std::span<const Fpfh>(&query, 1), w);
  return all.empty() ? std::vector<FeatureMatch>{} : std::move(all.front());
}

std::vector<std::vector<FeatureMatch>> FeatureIndex::nearest(std::span<const Fpfh> queries, int w) const {
  const std::size_t n = size();
  std::vector<std::vector<FeatureMatch>> out(queries.size());
  if (w <= 0 || n == 0 || queries.empty()) return out;
  const std::size_t k = std::min<std::size_t>(static_cast<std::size_t>(w), n);

  // Squared distances of every query to everything (per-thread scratch: the index stays immutable).
  const std::size_t stride = impl_->n_blocks * kBlock;
  thread_local std::vector<float> dist;
  dist.resize(stride * queries.size());
  for (std::size_t b = 0; b < impl_->n_blocks; ++b) {
    const float* block = impl_->blocks.data() + b * kBlock * kFpfhSize;
    for (std::size_t q = 0; q < queries.size(); ++q)
      block_distances(block, queries[q], dist.data() + q * stride + b * kBlock);
  }
  for (std::size_t q = 0; q < queries.size(); ++q)
    out[q] = select_nearest(dist.data() + q * stride, n, k, impl_->refs);
  return out;
}

}  // namespace haptoscope::features
