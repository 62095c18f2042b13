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

std::vector<FeatureMatch> FeatureIndex::nearest(const Fpfh& query, int w) const {
  const std::size_t n = size();
  if (w <= 0 || n == 0) return {};
  const std::size_t k = std::min<std::size_t>(static_cast<std::size_t>(w), n);

  // Squared distances to everything (per-thread scratch: the index itself stays immutable).
  thread_local std::vector<float> dist;
  thread_local std::vector<std::uint32_t> order;
  dist.resize(impl_->n_blocks * kBlock);
  for (std::size_t b = 0; b < impl_->n_blocks; ++b) {
    block_distances(impl_->blocks.data() + b * kBlock * kFpfhSize, query, dist.data() + b * kBlock);
  }

  // Selection: the k-th smallest distance t (nth_element on a copy of the floats), then every index
  // with distance < t plus those == t in index order up to k; sort them by (distance, index).
  thread_local std::vector<float> scratch;
  scratch.assign(dist.begin(), dist.begin() + static_cast<std::ptrdiff_t>(n));
  std::nth_element(scratch.begin(), scratch.begin() + static_cast<std::ptrdiff_t>(k - 1), scratch.end());
  const float t = scratch[k - 1];
  order.clear();
  for (std::size_t i = 0; i < n; ++i) {
    if (dist[i] < t) order.push_back(static_cast<std::uint32_t>(i));
  }
  for (std::size_t i = 0; i < n && order.size() < k; ++i) {
    if (dist[i] == t) order.push_back(static_cast<std::uint32_t>(i));
  }
  const float* dd = dist.data();
  std::sort(order.begin(), order.end(),
            [dd](std::uint32_t a, std::uint32_t b) { return dd[a] < dd[b] || (dd[a] == dd[b] && a < b); });

  std::vector<FeatureMatch> out(k);
  for (std::size_t i = 0; i < k; ++i) out[i] = {impl_->refs[order[i]], std::sqrt(dist[order[i]])};
  return out;
}

}  // namespace haptoscope::features
